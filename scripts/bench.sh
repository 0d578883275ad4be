#!/usr/bin/env bash
# Builds and runs the benchmarks (not part of the test command): the Google Benchmark
# programs (simulation, analysis, rendering and encoding; each prints vs_target, the
# measured rate over the target, >= 1 met), then the whole-program figures: a 1,000-run
# sweep with --jobs 1 and --jobs 2 (runs/s and the scaling ratio) and `magnav figures`.
# Extra arguments go to each Google Benchmark binary, e.g. --benchmark_filter=Parse.
# MAGNAV_BENCH_RUNS sets the sweep's size (default 1000).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh"
build="${MAGNAV_BUILD_DIR:-"$repo_root/build"}"
for b in "$build"/bench/magnav_bench_*; do
  echo "== $(basename "$b")"
  "$b" "$@"
done

runs="${MAGNAV_BENCH_RUNS:-1000}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/sweep.json" <<EOF
{"name": "bench", "scenario": "$repo_root/scenarios/paper-magnetic.json",
 "seeds": {"first": 1, "count": $runs}, "columns": ["status", "overall.rmse_mm"]}
EOF

seconds() {  # seconds COMMAND...: wall time of one run, output discarded
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}

echo "== whole program ($(nproc) cores)"
t1=$(seconds "$build/magnav" sweep "$work/sweep.json" --jobs 1 --out "$work/j1")
t2=$(seconds "$build/magnav" sweep "$work/sweep.json" --jobs 2 --out "$work/j2")
tf=$(seconds "$build/magnav" figures --scenarios "$repo_root/scenarios" --out "$work/figures")
awk -v n="$runs" -v t1="$t1" -v t2="$t2" -v tf="$tf" 'BEGIN {
  printf "%-34s %10s %12s %10s\n", "figure", "value", "target", "vs_target"
  printf "%-34s %8.1f/s %12s %10s\n", "sweep --jobs 1 (" n " runs)", n / t1, "", ""
  printf "%-34s %8.1f/s %12s %10s\n", "sweep --jobs 2 (" n " runs)", n / t2, "", ""
  printf "%-34s %9.2fx %11.1fx %10.2f\n", "sweep scaling, 2 jobs over 1", t1 / t2, 1.8, (t1 / t2) / 1.8
  printf "%-34s %9.1fs %11.0fs %10.2f\n", "magnav figures (videos included)", tf, 20, 20 / tf
}'
