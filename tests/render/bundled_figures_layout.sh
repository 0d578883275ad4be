#!/usr/bin/env bash
# The main job's figures, small: the paper's figures and Table I, the studies, the
# validation and the analysis figures of the two paper runs; and the figures of a circuit of
# kilometres (tests/fixtures/circuit*.csv, twenty segments a lap, two laps). Every label must
# have found a place clear of the data and of the other labels, and no text may overlap
# another (render/canvas.hpp counts them, whoever drew them): the jobs report any as
# "layout: FIGURE: ...", and this test fails on such a line. The circuit's lengths are drawn
# in metres.
#   tests/render/bundled_figures_layout.sh BINARY
set -euo pipefail
bin=$(realpath "$1")
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
sc="$src/scenarios"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
{
  "$bin" figures --scenarios "$sc" --out out --no-videos
  "$bin" studies --scenarios "$sc" --seeds 1 --out studies
  "$bin" validate --spec "$sc/validation/paper-validation.json" --scenarios "$sc" --samples 8 --out validation
  "$bin" analyze out/runs/paper-ir/telemetry.csv out/runs/paper-magnetic/telemetry.csv --track "$sc/tracks/paper.json" \
    --name IR --name magnetic --figures --out analyze
  # Segments of tens to hundreds of metres: windows and thresholds a thousand times the strip's.
  "$bin" analyze "$src/tests/fixtures/circuit-run.csv" --track "$src/tests/fixtures/circuit.csv" --figures --out circuit \
    --max-speed-mm-s 100000 --segment-window-mm 30000 --segment-straight-radius-mm 1500000 \
    --segment-corner-length-mm 40000 --segment-corner-before-mm 50000 --segment-corner-after-mm 150000
} >log.txt 2>&1 || { tail -5 log.txt >&2; echo "bundled_figures_layout: a job failed" >&2; exit 1; }
figures=$(find . -name '*.png' | wc -l)
[ "$figures" -ge 20 ] || { echo "bundled_figures_layout: only $figures figures written" >&2; exit 1; }
if grep -E '(^|: )layout: ' log.txt >&2; then
  echo "bundled_figures_layout: the labels above have no place clear of the data or of each other" >&2
  exit 1
fi
for f in circuit/error-vs-distance.svg circuit/overlay.svg; do
  grep -q '(m)</text>' "$f" || { echo "bundled_figures_layout: $f: lengths not in metres" >&2; exit 1; }
  if grep -oE '>[−-]?[0-9]{6,}</text>' "$f" >&2; then
    echo "bundled_figures_layout: $f: tick labels of six digits (a kilometre course in millimetres)" >&2
    exit 1
  fi
done
segments=$(($(wc -l <circuit/regions.csv) - 1))
[ "$segments" -ge 30 ] || { echo "bundled_figures_layout: the circuit has only $segments segments over two laps" >&2; exit 1; }
echo "bundled_figures_layout: $figures figures, every label clear of the data and of the other labels, the circuit in metres"
