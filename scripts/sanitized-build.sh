#!/usr/bin/env bash
# The one clang build (build-fuzz/) the test command's two harnesses share: the libraries
# that read outside input (core, analysis, firmware) compiled once under ASan + UBSan with
# libFuzzer's coverage, then linked into the fuzz targets (scripts/fuzz.sh) and into those
# libraries' test programs (scripts/sanitize.sh --inputs), whose own code is not
# instrumented. Builds the targets named on its command line; installs clang first if it is
# missing.
#   scripts/sanitized-build.sh TARGET...
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh" >/dev/null
need=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || need+=("$p")
done
if ((${#need[@]})); then
  sudo_cmd=(); [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq && "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
build="$repo_root/build-fuzz"
# A build-fuzz/ configured from fuzz/ alone (before this script) is made anew.
if [ -f "$build/CMakeCache.txt" ] && ! grep -qx "CMAKE_HOME_DIRECTORY:INTERNAL=$repo_root" "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
# -O1: the sanitizers' usual level; line tables only: a crash's stack names its lines.
[ -f "$build/build.ninja" ] || cmake -S "$repo_root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DMAGNAV_FUZZ=ON -DMAGNAV_SANITIZE_TEST_CODE=OFF \
  -DMAGNAV_WITH_RENDER=OFF -DMAGNAV_WITH_MUJOCO=OFF -DMAGNAV_WITH_PYTHON=OFF -DMAGNAV_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --parallel "${MAGNAV_JOBS:-2}" --target "$@"
