#!/usr/bin/env bash
# The main job: install what is missing, build, and regenerate the outputs into out/
# (or the folder given as the first argument): both paper runs, their Table I, the
# robustness sweeps and the tracks' geometry.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh"
out=${1:-"$repo_root/out"}
magnav="${MAGNAV_BUILD_DIR:-"$repo_root/build"}/magnav"
scenarios="$repo_root/scenarios"

mkdir -p "$out/tracks"
for track in "$scenarios"/tracks/*.json; do
  name=$(basename "$track" .json)
  "$magnav" track info "$track" > "$out/tracks/$name.info.json.tmp"
  mv "$out/tracks/$name.info.json.tmp" "$out/tracks/$name.info.json"
done

for run in paper-ir paper-magnetic; do
  "$magnav" simulate "$scenarios/$run.json" --out "$out/runs/$run"
done
"$magnav" analyze "$out/runs/paper-ir/telemetry.csv" "$out/runs/paper-magnetic/telemetry.csv" \
  --track "$scenarios/tracks/paper.json" \
  --name "IR Optical (Control)" --name "Magnetic (Proposed)" --out "$out/table1"

for sweep in robustness-magnetic robustness-ir; do
  "$magnav" sweep "$scenarios/sweeps/$sweep.json" --jobs "${MAGNAV_JOBS:-2}" --out "$out/sweeps/$sweep"
done
echo "figures: wrote $out" >&2
