#!/usr/bin/env bash
# Builds and runs the benchmarks (not part of the test command). Extra arguments go to
# each Google Benchmark binary, e.g. --benchmark_filter=Parse.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh"
build="${MAGNAV_BUILD_DIR:-"$repo_root/build"}"
for b in "$build"/bench/magnav_bench_*; do
  echo "== $(basename "$b")"
  "$b" "$@"
done
