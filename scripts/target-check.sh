#!/usr/bin/env bash
# The firmware on a microcontroller: records the HAL stream of the paper's magnetic run on
# the host (`magnav simulate --record-hal`: every IMU read, ADC conversion, digital read
# and tick time), cross-builds the unchanged firmware/ sources for a Cortex-M4F
# (cmake/toolchain-cortex-m4f.cmake: hard float, no exceptions, no RTTI, newlib-nano, a
# link that fails if malloc or operator new is referenced) with the stream in flash, runs
# it under qemu-system-arm's mps2-an386, replays the same stream through the host build
# (magnav_firmware_replay) and compares the commands tick by tick: built without fused
# multiply-adds they must be identical; as a robot would run it (fused), the open-loop
# differences are reported (they grow: see firmware/README.md), the fused host build must
# replay as the fused target does, bit for bit, and flies both paper runs closed loop over
# seeds beside the default build: the headline metrics must not move systematically.
# Writes BUILD-TARGET/report.md (flash and RAM, stack per task and painted, instructions
# per tick against the 5 ms and 20 ms periods at the ESP32's 240 MHz); the last line is
#   target: N ticks compared, max |Δ| ...
#   scripts/target-check.sh                 installs what is missing, builds, checks
#   scripts/target-check.sh --from-ctest BUILD   the test suite's call: no set-up; skips (77)
#                                           without the toolchain or QEMU
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${1:-}" = --from-ctest ]; then
  build=$2
  for p in arm-none-eabi-g++ arm-none-eabi-size qemu-system-arm; do
    command -v "$p" >/dev/null || { echo "SKIPPED: $p not installed (Debian: gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib, qemu-system-arm; scripts/setup.sh installs them)" >&2; exit 77; }
  done
else
  "$repo_root/scripts/setup.sh"
  build="${MAGNAV_BUILD_DIR:-"$repo_root/build"}"
fi
target_build="${MAGNAV_TARGET_BUILD_DIR:-"$build/target"}"
scenario="$repo_root/scenarios/paper-magnetic.json"
mkdir -p "$target_build"
"$build/magnav" simulate "$scenario" --record-hal --out "$target_build/run" >/dev/null 2>&1 ||
  { echo "target-check: recording the paper run failed" >&2; exit 1; }
stream="$target_build/run/hal-stream.bin"

# build_and_run DIR [CMAKE_ARGS...]: cross-builds into DIR and runs the replay under QEMU
# into DIR/target.log. -icount shift=6: every instruction takes 64 ns of virtual time, so
# the SysTick (the board's 25 MHz clock, 40 ns a count) measures instructions.
build_and_run() {
  local dir=$1
  shift
  if [ ! -f "$dir/build.ninja" ]; then
    cmake -S "$repo_root/firmware/target" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$repo_root/cmake/toolchain-cortex-m4f.cmake" -DMAGNAV_STREAM_FILE="$stream" "$@" >/dev/null
  fi
  cmake --build "$dir" >/dev/null
  timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -semihosting-config enable=on,target=native \
    -icount shift=6 -kernel "$dir/magnav_firmware_target.elf" >"$dir/target.log" 2>&1 ||
    { echo "target-check: the target run failed:" >&2; tail -5 "$dir/target.log" >&2; exit 1; }
}
build_and_run "$target_build/fma"
build_and_run "$target_build/no-fma" -DMAGNAV_TARGET_NO_FMA=ON
elf="$target_build/fma/magnav_firmware_target.elf"
log="$target_build/fma/target.log"
replay="$build/firmware/magnav_firmware_replay"
# Rounding as the host does: identical, tick by tick (this gates). As built for a robot
# (fused multiply-adds): reported.
exact=$("$replay" --stream "$stream" --compare "$target_build/no-fma/target.log" --exact) && ok=0 || ok=$?
compare=$("$replay" --stream "$stream" --compare "$log" || true)

# The robot's arithmetic on the host: the same sources fused with x86-64's FMA
# (firmware/CMakeLists.txt). Its replay must equal the fused target's bit for bit; then it
# is the robot's firmware, and flying the paper runs closed loop with it beside the default
# build bounds what fusing changes in a run (the open-loop replay cannot: see above).
# closed_loop_table SCENARIO: 24 seeds with each build; per metric the seed-to-seed spread,
# the largest paired difference and the paired mean difference in standard errors. Fails
# when a headline metric (distance, overall RMSE and max, pitch spread) moves by more than
# 3 standard errors: chaos gives zero-mean differences, a systematic effect would not.
closed_loop_seeds=24
closed_loop_table() {
  local name=$1 dir="$target_build/closed-loop/$1"
  mkdir -p "$dir"
  printf '{"scenario": "%s", "seeds": {"first": 1, "count": %d}}\n' "$repo_root/scenarios/$name.json" \
    "$closed_loop_seeds" >"$dir/sweep.json"
  "$build/magnav" sweep "$dir/sweep.json" -j 2 --out "$dir/default" >/dev/null 2>&1 &&
    "$fused_magnav" sweep "$dir/sweep.json" -j 2 --out "$dir/fused" >/dev/null 2>&1 ||
    { echo "target-check: the closed-loop sweeps of $name failed" >&2; return 2; }
  paste -d, "$dir/default/runs.csv" "$dir/fused/runs.csv" | awk -F, -v name="$name" '
    NR == 1 { n = NF / 2; for (i = 4; i <= n; i++) head[i] = $i; next }
    { k++; for (i = 4; i <= n; i++) { a = $i; d = $(i + n) - a; s[i] += a; ss[i] += a * a; sd[i] += d; sdd[i] += d * d
                                      if (d < 0) d = -d; if (d > big[i]) big[i] = d } }
    END {
      printf "| %s, %d seeds | seed-to-seed sd | largest paired |Δ| | paired mean Δ | in standard errors |\n", name, k
      print "|---|---|---|---|---|"
      bad = 0
      for (i = 4; i <= n; i++) {
        m = s[i] / k; sd_run = sqrt((ss[i] - k * m * m) / (k - 1))
        md = sd[i] / k; se = sqrt((sdd[i] - k * md * md) / (k - 1) / k); t = se > 0 ? md / se : 0
        gate = head[i] ~ /^(distance_mm|overall\.rmse_mm|overall\.max_abs_mm|pitch\.std_deg)$/
        printf "| %s%s | %.4g | %.4g | %+.4g | %+.2f |\n", head[i], gate ? " (gated)" : "", sd_run, big[i], md, t
        if (gate && (t > 3 || t < -3)) bad = 1
      }
      exit bad
    }'
}
fused_replay="$build/firmware/magnav_firmware_replay_fused"
fused_magnav="$build/apps/magnav/magnav-fused-firmware"
closed_ok=0
if [ ! -x "$fused_replay" ] || [ ! -x "$fused_magnav" ]; then
  closed="not run: no fused host build (it needs GCC on x86-64; firmware/CMakeLists.txt)"
elif ! grep -qw fma /proc/cpuinfo; then
  closed="not run: this CPU has no FMA instructions"
else
  fused_same=$("$fused_replay" --stream "$stream" --compare "$log" --exact) || closed_ok=$?
  closed="the fused host build against the fused target: ${fused_same##*$'\n'}"
  if [ "$closed_ok" = 0 ]; then
    tables=$(closed_loop_table paper-magnetic && echo && closed_loop_table paper-ir) || closed_ok=$?
    closed="$closed"$'\n\n'"$tables"
  fi
fi

read -r text data bss < <(arm-none-eabi-size "$elf" | awk 'NR == 2 { print $1, $2, $3 }')
stack_bytes=$(awk '/^# stack_bytes/ { print $3 }' "$log")
stack_fn() { grep -h "$1" $(find "$target_build" -name '*.su') | awk '{ print $(NF-1) }' | sort -n | tail -1; }
report="$target_build/report.md"
{
  echo "# The firmware on a Cortex-M4F (QEMU mps2-an386), replaying the HAL stream of $(basename "$scenario" .json)"
  echo
  echo "| | bytes |"
  echo "|---|---|"
  stream_bytes=$(stat -c %s "$stream")
  echo "| flash, the firmware and harness (text + data, the stream left out) | $((text + data - stream_bytes)) |"
  echo "| flash, the recorded stream | $stream_bytes |"
  echo "| RAM, static (data + bss, the 16 KiB stack included) | $((data + bss)) |"
  echo "| stack used by the run (painted) | $stack_bytes |"
  echo "| stack frame of BalanceTask::tick (-fstack-usage) | $(stack_fn 'BalanceTask::tick') |"
  echo "| stack frame of NavigationTask::tick (-fstack-usage) | $(stack_fn 'NavigationTask::tick') |"
  echo
  echo "| task | ticks | instructions per tick, mean | max | period | share of the period at 240 MHz, 1 instruction a cycle |"
  echo "|---|---|---|---|---|---|"
  awk '/^# cost/ {
    period = ($3 == "balance") ? 5 : 20
    mean = $9 * 40 / 64; max = $7 * 40 / 64
    printf "| %s | %d | %.0f | %.0f | %d ms | %.3f %% |\n", $3, $5, mean, max, period, 100 * max / (240e6 * period / 1000)
  }' "$log"
  echo
  echo "Instructions from the SysTick under -icount (one count = 40/64 instruction); the"
  echo "computation only: a real board adds the I2C read of the MPU6050 and the ADC's"
  echo "conversions, which the replay answers at once."
  echo
  echo "As a robot would run it (GCC for Arm fuses a*b+c into one vfma; the replay is open"
  echo "loop, so the last-bit differences grow through the firmware's speed loop):"
  echo '```'
  echo "$compare"
  echo '```'
  echo "Built without fused multiply-adds (rounding as the host's x86-64 build does):"
  echo '```'
  echo "$exact" | tail -1
  echo '```'
  echo
  echo "Closed loop, the robot's arithmetic: the firmware fused on the host (x86-64 FMA) must"
  echo "replay as the fused target does, bit for bit; then each paper run is flown with it and"
  echo "with the default build over the same seeds (magnav-fused-firmware beside magnav). A"
  echo "last-bit difference makes another noise path, so a run's numbers move by about as much"
  echo "as from one seed to the next, with a zero mean; the gated metrics must stay within 3"
  echo "standard errors of zero:"
  echo
  echo "$closed"
} >"$report"
cat "$report"
[ "$closed_ok" = 0 ] || { echo "target-check: closed loop: the fused firmware differs systematically, or its host build is not the target's (see $report)" >&2; exit 1; }
summary=$(echo "$exact" | tail -1)
case $closed in
  "not run"*) summary="$summary; fused, closed loop: $closed" ;;
  *) summary="$summary; fused: identical to the fused host build, closed loop within 3 standard errors over $closed_loop_seeds seeds a paper run" ;;
esac
echo "$summary"
exit "$ok"
