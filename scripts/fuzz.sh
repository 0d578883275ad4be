#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/, scripts/sanitized-build.sh) and runs each for a bounded time
# (FUZZ_SECONDS, default 60) from the corpora in fuzz/corpus. A crash leaves its input in
# build-fuzz/crash-*; turn each into a regression test (tests/regressions/).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$repo_root/build-fuzz"  # its targets in fuzz/, a crash input beside them
targets=(fuzz_telemetry_csv:csv fuzz_log_text:logs fuzz_mcap:mcap fuzz_db3:db3 fuzz_ros1:ros1 fuzz_track_json:json
         fuzz_limits:limits fuzz_firmware_params:json)
"$repo_root/scripts/sanitized-build.sh" "${targets[@]%%:*}"
seconds=${FUZZ_SECONDS:-60}
# The targets run MAGNAV_JOBS at a time (2 by default), each one's last lines printed in
# order once all are done; a target that finds a crash fails the script.
run() {
  local target=$1 corpus=$2
  local work="$build/corpus-$target" rc=0
  mkdir -p "$work"
  (cd "$build/fuzz" && "./$target" -max_total_time="$seconds" -max_len=65536 "$work" "$repo_root/fuzz/corpus/$corpus" \
    >"$build/$target.log" 2>&1) || rc=$?
  echo "$rc" >"$build/$target.rc"
}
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
