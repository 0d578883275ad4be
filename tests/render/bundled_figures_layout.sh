#!/usr/bin/env bash
# The main job's figures, small: the paper's figures and Table I, the studies, the
# validation and the analysis figures of the two paper runs. Every label must have found a
# place clear of the data and of the other labels: the jobs report any that did not as
# "layout: FIGURE: ..." (render/plot.hpp), and this test fails on such a line.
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
} >log.txt 2>&1 || { tail -5 log.txt >&2; echo "bundled_figures_layout: a job failed" >&2; exit 1; }
figures=$(find . -name '*.png' | wc -l)
[ "$figures" -ge 20 ] || { echo "bundled_figures_layout: only $figures figures written" >&2; exit 1; }
if grep -E '(^|: )layout: ' log.txt >&2; then
  echo "bundled_figures_layout: the labels above have no place clear of the data or of each other" >&2
  exit 1
fi
echo "bundled_figures_layout: $figures figures, every label clear of the data and of the other labels"
