#!/usr/bin/env bash
# The model's own regression: runs the commands of the main job (small) with BINARY and
# prints one "sha256  file" line per output, paths and folders normalised, so that a
# refactoring can show its outputs are byte-for-byte unchanged. Parts drawn by Mesa
# (the filmstrip frames of fig9/fig10, the robot render of fig2, the videos) depend on
# the CPU llvmpipe JITs for and are left out: their SVG is hashed with the <image>
# elements removed.
#   tests/golden/outputs.sh BINARY > tests/golden/outputs.sha256   (record)
#   tests/golden/check.sh BINARY                                   (compare)
set -euo pipefail
bin=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
sc="$src/scenarios"
"$bin" figures --scenarios "$sc" --out out --no-videos >/dev/null 2>&1
"$bin" sweep "$here/sweep-ir-lux.json" --jobs 2 --out sweeps/ir >/dev/null 2>&1
"$bin" sweep "$here/sweep-magnetic-kp.json" --jobs 2 --out sweeps/magnetic >/dev/null 2>&1
"$bin" analyze out/runs/paper-ir/telemetry.csv out/runs/paper-magnetic/telemetry.csv --track "$sc/tracks/paper.json" \
  --name IR --name magnetic --report --out analyze >/dev/null 2>&1
"$bin" simulate "$sc/paper-magnetic.json" --seed 2 --out simulate >/dev/null 2>&1
"$bin" tune "$sc/paper-magnetic.json" --param robot.firmware.steering.kp_mm_s_per_mm=8:30 --objective rmse \
  --seeds 2 --held-out 2 --evaluations 6 --out tune >/dev/null 2>&1
"$bin" studies --scenarios "$sc" --seeds 1 --out studies >/dev/null 2>&1
"$bin" track info "$sc/tracks/figure-eight.json" >track-info.json
rm -rf sweeps/*/runs studies/*/runs-*
find . -type f | LC_ALL=C sort | while read -r f; do
  f=${f#./}
  case "$f" in
    out/figures/fig2.png | out/figures/fig9.png | out/figures/fig10.png) continue ;;
    *.png) sha256sum "$f" ;;
    *.svg) sed -e 's|<image [^>]*/>||g' "$f" | sha256sum | sed "s|-\$|$f|" ;;
    *) sed -e "s|$work/||g" -e "s|$src|@SRC@|g" "$f" | sha256sum | sed "s|-\$|$f|" ;;
  esac
done
