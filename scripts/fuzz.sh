#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for a bounded time
# (FUZZ_SECONDS, default 60) from the corpora in fuzz/corpus. A crash leaves its input in
# build-fuzz/crash-*; turn each into a regression test (tests/regressions/).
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
seconds=${FUZZ_SECONDS:-60}
run() {
  local target=$1 corpus=$2
  local work="$build/corpus-$target"
  mkdir -p "$work"
  echo "== $target for ${seconds}s"
  (cd "$build" && "./$target" -max_total_time="$seconds" -max_len=65536 "$work" "$repo_root/fuzz/corpus/$corpus" 2>&1 | tail -3)
}
run fuzz_telemetry_csv csv
run fuzz_log_text logs
run fuzz_mcap mcap
run fuzz_db3 db3
run fuzz_ros1 ros1
run fuzz_track_json json
run fuzz_limits limits
run fuzz_firmware_params json
