#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for a bounded time
# (FUZZ_SECONDS, default 60) from the corpora in fuzz/corpus. A crash leaves its input in
# build-fuzz/crash-*; turn each into a regression test (tests/regressions/).
#   scripts/fuzz.sh --build-only   builds the targets and runs none (the test command builds
#                                  them beside CTest, then runs them)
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
[ -f "$build/build.ninja" ] || cmake -S "$repo_root/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" --parallel "${MAGNAV_JOBS:-2}"
[ "${1:-}" = --build-only ] && exit 0
seconds=${FUZZ_SECONDS:-60}
# The targets run MAGNAV_JOBS at a time (2 by default), each one's last lines printed in
# order once all are done; a target that finds a crash fails the script.
run() {
  local target=$1 corpus=$2
  local work="$build/corpus-$target" rc=0
  mkdir -p "$work"
  (cd "$build" && "./$target" -max_total_time="$seconds" -max_len=65536 "$work" "$repo_root/fuzz/corpus/$corpus" \
    >"$build/$target.log" 2>&1) || rc=$?
  echo "$rc" >"$build/$target.rc"
}
targets=(fuzz_telemetry_csv:csv fuzz_log_text:logs fuzz_mcap:mcap fuzz_db3:db3 fuzz_ros1:ros1 fuzz_track_json:json
         fuzz_limits:limits fuzz_firmware_params:json)
for entry in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= ${MAGNAV_JOBS:-2})); do wait -n || true; done
  run "${entry%%:*}" "${entry#*:}" &
done
wait
failed=0
for entry in "${targets[@]}"; do
  target=${entry%%:*}
  echo "== $target for ${seconds}s"
  tail -3 "$build/$target.log"
  [ "$(cat "$build/$target.rc")" = 0 ] || { echo "fuzz: $target failed (its input is in $build/crash-*)" >&2; failed=1; }
done
exit "$failed"
