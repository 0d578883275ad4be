#!/usr/bin/env bash
# The main job: install what is missing, build, and regenerate everything into out/ (or
# the folder given as the first argument): the paper's two runs, its figures (PNG + SVG),
# Table I, the videos of both runs, the two runs' report page (report.html), the robustness
# sweeps, the validation (Table I as a prediction with uncertainty, MAGNAV_VALIDATION_SAMPLES
# sets), the studies beyond the paper (MAGNAV_SKIP_STUDIES=1 skips them) and the tracks'
# geometry.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# Each stage's wall time, printed at the end (bench/README.md keeps the breakdown).
stages=()
t_last=$EPOCHREALTIME
mark() {
  stages+=("$(awk -v a="$t_last" -v b="$EPOCHREALTIME" -v n="$1" 'BEGIN { printf "%-48s %6.1f s", n, b - a }')")
  t_last=$EPOCHREALTIME
}
"$repo_root/scripts/setup.sh"
mark "install what is missing, configure, build"
out=${1:-"$repo_root/out"}
magnav="${MAGNAV_BUILD_DIR:-"$repo_root/build"}/magnav"
scenarios="$repo_root/scenarios"

"$magnav" figures --scenarios "$scenarios" --out "$out"
mark "figures, Table I, the two runs, videos"

# The paper's comparison as one page, out/report.html: its two runs analysed as Table I
# scores them (the IR column on the physical error, the magnetic on the robot's own
# estimate: paper/table_columns.hpp), their figures, tables and videos.
"$magnav" analyze "$out/runs/paper-ir/telemetry.csv" "$out/runs/paper-magnetic/telemetry.csv" \
  --name "IR Optical (Control)" --name "Magnetic (Proposed)" --channel true --channel estimated \
  --track "$scenarios/tracks/paper.json" --figures --out "$out/report-runs" > /dev/null
videos=()
for v in paper-comparison paper-ir paper-magnetic; do
  if [ -f "$out/videos/$v.mp4" ]; then videos+=(--video "$out/videos/$v.mp4"); fi
done
"$magnav" report "$out/report-runs" --title "MagNav: the paper's two runs, IR vs magnetic" "${videos[@]}" --out "$out/report.html"
mark "the two runs analysed, their report page"

for sweep in robustness-magnetic robustness-ir; do
  "$magnav" sweep "$scenarios/sweeps/$sweep.json" --jobs "${MAGNAV_JOBS:-2}" --out "$out/sweeps/$sweep"
done
mark "robustness sweeps"

# Table I as a prediction: the two calibrations, then the cells' bands over the priors.
for cal in calibrate-magnetic calibrate-ir; do
  "$magnav" sweep "$scenarios/validation/$cal.json" --jobs "${MAGNAV_JOBS:-2}" --out "$out/validation/$cal"
done
"$magnav" validate --spec "$scenarios/validation/paper-validation.json" --scenarios "$scenarios" \
  --samples "${MAGNAV_VALIDATION_SAMPLES:-1000}" --jobs "${MAGNAV_JOBS:-2}" --out "$out/validation" > /dev/null
mark "validation: calibrations, then the bands"

if [ "${MAGNAV_SKIP_STUDIES:-0}" != 1 ]; then
  "$magnav" studies --scenarios "$scenarios" --out "$out/studies" --seeds "${MAGNAV_STUDY_SEEDS:-30}" \
    --jobs "${MAGNAV_JOBS:-2}" > /dev/null
fi
mark "studies"

mkdir -p "$out/tracks"
for track in "$scenarios"/tracks/*.json; do
  name=$(basename "$track" .json)
  "$magnav" track info "$track" > "$out/tracks/$name.info.json.tmp"
  mv "$out/tracks/$name.info.json.tmp" "$out/tracks/$name.info.json"
done
mark "every bundled track's geometry"
echo "figures: wrote $out" >&2
echo "== main job stages" >&2
printf '  %s\n' "${stages[@]}" >&2
