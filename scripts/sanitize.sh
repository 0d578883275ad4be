#!/usr/bin/env bash
# AddressSanitizer and UndefinedBehaviorSanitizer builds.
#   scripts/sanitize.sh           the whole suite in build-asan/, through CTest (several minutes on
#                                 two cores; run it before calling hardening work done)
#   scripts/sanitize.sh --inputs  only the test programs of the libraries that read outside input
#                                 (core, analysis, firmware) in build-fuzz/, by clang: what the README's
#                                 test command runs on every change, so undefined behaviour cannot land
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh" >/dev/null
flags=(-DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
       -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DMAGNAV_BUILD_BENCH=OFF
       -DMAGNAV_WITH_PYTHON=OFF)  # an ASan module cannot load into a Python built without it
# Mesa's llvmpipe keeps its JIT and thread pools until exit: those are not our leaks.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$repo_root/scripts/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}

if [ "${1:-}" = --inputs ]; then
  # The clang build the fuzz targets share (scripts/sanitized-build.sh): the libraries
  # instrumented, the test code that drives them plain.
  programs=(magnav_core_tests magnav_analysis_tests magnav_firmware_tests)
  "$repo_root/scripts/sanitized-build.sh" "${programs[@]}"
  # All at once (each is one process), each one's report printed in order.
  for p in "${programs[@]}"; do
    ("$repo_root/build-fuzz/tests/$p" --gtest_brief=1 >"$repo_root/build-fuzz/$p.log" 2>&1; echo $? >"$repo_root/build-fuzz/$p.rc") &
  done
  wait
  failed=0
  for p in "${programs[@]}"; do
    echo "== $p under ASan + UBSan"
    cat "$repo_root/build-fuzz/$p.log"
    [ "$(cat "$repo_root/build-fuzz/$p.rc")" = 0 ] || failed=1
  done
  exit "$failed"
fi

build="$repo_root/build-asan"
[ -f "$build/build.ninja" ] || cmake -S "$repo_root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${flags[@]}" >/dev/null
cmake --build "$build" --parallel "${MAGNAV_JOBS:-2}"
cd "$build"
ctest --output-on-failure --parallel "${MAGNAV_JOBS:-2}"
