#!/usr/bin/env bash
# The main job: install what is missing, build, and regenerate the outputs into out/
# (or the folder given as the first argument).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh"
out=${1:-"$repo_root/out"}
magnav="${MAGNAV_BUILD_DIR:-"$repo_root/build"}/magnav"
mkdir -p "$out/tracks"
for track in "$repo_root"/scenarios/tracks/*.json; do
  name=$(basename "$track" .json)
  "$magnav" track info "$track" > "$out/tracks/$name.info.json.tmp"
  mv "$out/tracks/$name.info.json.tmp" "$out/tracks/$name.info.json"
done
echo "figures: wrote $out" >&2
