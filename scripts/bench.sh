#!/usr/bin/env bash
# Builds and runs the benchmarks (not part of the test command), then prints one table of
# what a user sees, every figure measured in this run on this machine:
#   - in process (Google Benchmark): a paper run, log parsing, alignment and metrics (apart
#     and together), the renderer; each prints vs_target, the measured rate over its target
#     (>= 1: met);
#   - simulation at equal accuracy: magnav's plant and MuJoCo's (bench/twip_manoeuvre.hpp: the
#     same manoeuvre and controller on both) each swept over steps against its own 0.1 ms
#     run, then timed at the largest step within the declared tolerance, MuJoCo by each of
#     its integrators euler and rk4, also at its default 2 ms and magnav's 5 ms; in process
#     (the median of the same number of warm runs on both sides) and as whole processes;
#     the two engines' paths compared;
#   - whole processes, medians of several runs (a peer's run by turns with MagNav's, the
#     speed-up the median of the pairs' ratios): start-up of a command that does not render,
#     `magnav simulate` of the paper run, `magnav analyze` of a million-row log beside pandas +
#     scipy doing the same work (bench/pandas_peer.py: the track's projection, the regions'
#     max, RMSE and IAE, the deviation CSV; its agreement with magnav's numbers is printed),
#     a 1,000-run sweep on 1 and 2 jobs, the main job's figures. Ratios are MagNav's speed
#     over the peer's (> 1: MagNav faster);
#   - a ROS 2 bag of the million-row log's poses (bench/bench_bag.cpp: nav_msgs/msg/Odometry
#     in zstd chunks with their indexes) analysed beside its CSV twin as whole processes, by
#     turns, with each one's peak memory; in process, the bag's read beside its chunks' zstd
#     decompression alone (the floor under any reader of it); and the same poses beside
#     1 GiB of camera frames in shared chunks (zstd and uncompressed), against the poses
#     alone: time and peak memory;
#   - the limits under them: a process that does nothing (/bin/true), the ceiling of any
#     whole-process ratio; the log's bytes read from the page cache, the floor under any
#     reader of it.
# Extra arguments go to each Google Benchmark binary, e.g. --benchmark_filter=Parse.
# MAGNAV_BENCH_RUNS sets the sweep's size (default 1000); MAGNAV_BENCH_REPEAT the runs per
# whole-process median (default 5); MAGNAV_BENCH_WARM the warm runs per in-process median
# (default 21).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
MAGNAV_SETUP_EXTRA_PACKAGES="python3-pandas python3-numpy python3-scipy time" "$repo_root/scripts/setup.sh"
build="${MAGNAV_BUILD_DIR:-"$repo_root/build"}"
for b in "$build"/bench/magnav_bench_{sim,analysis,render}; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" "$@"
done

runs="${MAGNAV_BENCH_RUNS:-1000}" repeat="${MAGNAV_BENCH_REPEAT:-5}" warm="${MAGNAV_BENCH_WARM:-21}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sc="$repo_root/scenarios"
python=/usr/bin/python3  # Debian's, where python3-pandas installs

# median_ms N COMMAND...: the median wall time of N runs, in milliseconds, output discarded.
# The clock is bash's own $EPOCHREALTIME: no `date` process in the measured interval.
median_ms() {
  local n=$1 t0 t1
  shift
  for ((i = 0; i < n; i++)); do
    t0=$EPOCHREALTIME
    "$@" >/dev/null 2>&1 || { echo "bench: failed: $*" >&2; return 1; }
    t1=$EPOCHREALTIME
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", (b - a) * 1000 }'
  done | sort -n | awk '{ v[NR] = $1 } END { printf "%.1f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# pair_medians FORMAT: from lines "A_MS B_MS" (one a pair), prints with FORMAT the median
# of A's, the median of B's, the median of the pairs' ratios B / A, and A's fastest and
# slowest (FORMAT may use the first three only).
pair_medians() {
  awk -v format="$1" '
    function median(v, n,   i, j, t) {
      for (i = 2; i <= n; i++) for (j = i; j > 1 && v[j - 1] > v[j]; j--) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
      return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
    }
    { a[NR] = $1; b[NR] = $2; r[NR] = $2 / $1; lo = NR == 1 || $1 < lo ? $1 : lo; hi = NR == 1 || $1 > hi ? $1 : hi }
    END { printf format, median(a, NR), median(b, NR), median(r, NR), lo, hi }'
}

# paired_ms N: runs the commands in the arrays A and B by turns, N times each (A, B, A, B,
# ...: each pair sees the machine as it is then; a shared virtual machine's speed drifts by
# up to 2x within minutes, which a block of A's runs and then a block of B's would read as
# a difference between them) and prints the median of A's wall times and of B's, in
# milliseconds, and the median of the N ratios B / A (> 1: A faster).
paired_ms() {
  local n=$1 t0 t1 t2
  for ((i = 0; i < n; i++)); do
    t0=$EPOCHREALTIME
    "${A[@]}" >/dev/null 2>&1 || { echo "bench: failed: ${A[*]}" >&2; return 1; }
    t1=$EPOCHREALTIME
    "${B[@]}" >/dev/null 2>&1 || { echo "bench: failed: ${B[*]}" >&2; return 1; }
    t2=$EPOCHREALTIME
    awk -v t0="$t0" -v t1="$t1" -v t2="$t2" 'BEGIN { printf "%.3f %.3f\n", (t1 - t0) * 1000, (t2 - t1) * 1000 }'
  done | pair_medians "%.1f %.1f %.3f"
}

# paired_inproc N: as paired_ms, but each command reports its own in-process time, the
# work alone (no start-up, no imports): the last number on its last line, in milliseconds.
# Prints A's median, B's median, the median of B / A, and A's fastest and slowest.
last_number() { tail -n 1 | awk '{ for (i = NF; i > 0; i--) if ($i + 0 == $i) { print $i; exit } }'; }
paired_inproc() {
  local n=$1 a b
  for ((i = 0; i < n; i++)); do
    a=$("${A[@]}" 2>/dev/null | last_number) || { echo "bench: failed: ${A[*]}" >&2; return 1; }
    b=$("${B[@]}" 2>/dev/null | last_number) || { echo "bench: failed: ${B[*]}" >&2; return 1; }
    echo "$a $b"
  done | pair_medians "%.3f %.3f %.3f %.3f %.3f"
}

# Simulation at equal accuracy (bench/twip_manoeuvre.hpp). Each engine's sweep prints its
# steps, errors and equal-accuracy step; then each is timed there.
t_true=$(median_ms 21 /bin/true)
plant="$build/bench/magnav_bench_plant" mujoco="$build/bench/magnav_bench_mujoco_plant"
equal_step() { awk '/^equal-accuracy step:/ { print $3 }' "$1"; }
if [ -x "$mujoco" ]; then
  echo "== simulation at equal accuracy: one manoeuvre, each engine against its own 0.1 ms run"
  "$plant" sweep | tee "$work/sweep-magnav.txt"
  for integrator in euler rk4; do
    echo "MuJoCo, integrator $integrator:"
    "$mujoco" --integrator "$integrator" sweep | tee "$work/sweep-$integrator.txt"
  done
  h_magnav=$(equal_step "$work/sweep-magnav.txt")
  # The engines' paths at their references, sample by sample (the same physics, modelled
  # two ways: magnav's rolling constraint, MuJoCo's soft contact).
  "$plant" trace 0.1 >"$work/trace-magnav.txt"
  "$mujoco" trace 0.1 >"$work/trace-mujoco.txt"
  paste "$work/trace-magnav.txt" "$work/trace-mujoco.txt" | awk '
    NR > 1 { len += sqrt(($2 - x) ^ 2 + ($3 - y) ^ 2) }
    { x = $2; y = $3; d = 1000 * sqrt(($2 - $6) ^ 2 + ($3 - $7) ^ 2); p = $4 - $8; p = p < 0 ? -p : p
      if (d > dmax) dmax = d; if (p > pmax) pmax = p }
    END { printf "engines agree: pitch within %.3f deg; positions within %.1f mm, %.2f %% of the %.0f mm path (MuJoCo'"'"'s wheels sink into its soft floor and roll less far a turn)\n", pmax, dmax, 100 * dmax / (1000 * len), 1000 * len }'
  sim_rows=()
  for integrator in euler rk4; do
    h=$(equal_step "$work/sweep-$integrator.txt")
    A=("$plant" run "$h_magnav" "$warm") B=("$mujoco" --integrator "$integrator" run "$h" "$warm")
    read -r a b r _ _ <<<"$(paired_inproc "$repeat")"
    A=("$plant" run "$h_magnav" 0) B=("$mujoco" --integrator "$integrator" run "$h" 0)
    read -r pa pb pr <<<"$(paired_ms "$repeat")"
    sim_rows+=("$integrator at $h ms;$a;$b;$r;$pa;$pb;$pr")
  done
  # MuJoCo at its default step and at magnav's, whatever their accuracy (printed above).
  for h in 2 5; do
    A=("$plant" run "$h_magnav" "$warm") B=("$mujoco" run "$h" "$warm")
    read -r a b r _ _ <<<"$(paired_inproc "$repeat")"
    sim_rows+=("euler at $h ms ($([ "$h" = 2 ] && echo "its default" || echo "magnav's step"));$a;$b;$r;NaN;NaN;NaN")
  done
  printf '%-58s %12s %12s %10s\n' "simulation, magnav at ${h_magnav} ms, beside MuJoCo" "magnav" "MuJoCo" "speed-up"
  for row in "${sim_rows[@]}"; do
    IFS=';' read -r name a b r pa pb pr <<<"$row"
    printf '%-58s %10.3fms %10.1fms %9.1fx\n' "  $name, in process (median of $warm)" "$a" "$b" "$r"
    [ "$pa" = NaN ] || printf '%-58s %10.1fms %10.1fms %9.1fx   goal 20x: %s\n' "  $name, whole process" "$pa" "$pb" "$pr" \
      "$(awk -v r="$pr" 'BEGIN { print (r >= 20 ? "met" : sprintf("missed by %.1fx", 20 / r)) }')"
  done
  printf '%-58s %10.1fms   (the ceiling of a whole-process ratio: MuJoCo'"'"'s process over this)\n' "  a process that does nothing (/bin/true)" "$t_true"
fi

echo "== whole processes ($(nproc) cores, medians of $repeat; against a peer, $repeat runs of each by turns)"
"$build/bench/magnav_bench_analysis" --write-log "$work/million.csv"
cat "$work/million.csv" >/dev/null  # both readers start from the page cache
t_version=$(median_ms 21 "$build/magnav" --version)
t_info=$(median_ms 21 "$build/magnav" track info "$sc/tracks/paper.json")
t_sim=$(median_ms "$repeat" "$build/magnav" simulate "$sc/paper-magnetic.json" --out "$work/sim")
read -r log_bytes t_read <<<"$("$build/bench/magnav_bench_analysis" --read-ms "$work/million.csv")"
A=("$build/magnav" analyze "$work/million.csv" --track "$sc/tracks/paper.json" --out "$work/an")
t_pandas=NaN r_pandas=NaN
"$build/magnav" track info "$sc/tracks/paper.json" > "$work/track-info.json"
peer=("$python" "$repo_root/bench/pandas_peer.py" "$work/million.csv" "$work/track-info.json" "$work/peer-deviation.csv")
if "$python" -c "import pandas, numpy, scipy" 2>/dev/null; then
  # The same work, checked: both project the log, score its regions and write its deviation.
  "${A[@]}" >/dev/null 2>&1
  echo "analysis peer: $("${peer[@]}" "$work/an/metrics.json")"
  B=("${peer[@]}")
  read -r t_analyze t_pandas r_pandas <<<"$(paired_ms "$repeat")"
else
  t_analyze=$(median_ms "$repeat" "${A[@]}")
fi

# In process: a paper run (the median of 20 in one process); one analysis of the log (read,
# align, metrics: all but the writing) by turns with the peer's read, projection and numbers
# (its imports and writing not counted).
t_run_in=NaN t_an_in=NaN t_pandas_in=NaN r_pandas_in=NaN
[ -x "$build/bench/magnav_bench_sim" ] && t_run_in=$("$build/bench/magnav_bench_sim" --paper-run-ms 20)
if "$python" -c "import pandas, numpy, scipy" 2>/dev/null; then
  A=("$build/bench/magnav_bench_analysis" --analyze-ms "$work/million.csv")
  B=("${peer[@]}")
  read -r t_an_in t_pandas_in r_pandas_in _ _ <<<"$(paired_inproc "$repeat")"
fi

# From Python: magnav.analyze on the log as a DataFrame beside the peer's same work on the
# same DataFrame, both in one process (bench/python_analyze.py; goal >= 8x).
# Then as whole processes, as their users run them: a script that reads the log's three
# columns with pandas and analyses them, by turns with the peer's; each one's peak memory.
if "$python" -c "import pandas, numpy, scipy" 2>/dev/null && [ -f "$build/python/magnav/__init__.py" ]; then
  py=(env PYTHONPATH="$build/python" "$python" "$repo_root/bench/python_analyze.py")
  files=("$work/million.csv" "$sc/tracks/paper.json" "$work/track-info.json")
  echo "== from Python ($("${py[@]}" "${files[@]}" "$repeat"); goal 8x)"
  A=("${py[@]}" --once magnav "${files[@]}")
  B=("${py[@]}" --once peer "${files[@]}")
  read -r t_py t_py_peer r_py <<<"$(paired_ms "$repeat")"
  printf '%-58s %10.1fms %10.1fms %9.2fx   (%s, %s)\n' "  the same as whole processes (pandas' read of the CSV in both)" \
    "$t_py" "$t_py_peer" "$r_py" "$("${A[@]}")" "$("${B[@]}")"
fi

# A ROS 2 bag of the same poses beside its CSV twin (the same figures: metrics.json equal),
# as whole processes by turns (goal: the bag at most 1.5x the CSV); peak memory of each
# (GNU time's maximum resident set); in process, the poses read from the bag over the zstd
# decompression of its chunks alone.
echo "== a ROS 2 bag ($(nproc) cores, $repeat runs of each by turns)"
"$build/bench/magnav_bench_bag" --write "$work/million.csv" "$work/million.mcap" "$work/million-twin.csv"
A=("$build/magnav" analyze "$work/million-twin.csv" --track "$sc/tracks/paper.json" --out "$work/twin")
B=("$build/magnav" analyze "$work/million.mcap" --track "$sc/tracks/paper.json" --out "$work/bag")
read -r t_twin t_bag r_bag <<<"$(paired_ms "$repeat")"
peak_mib() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -n 1 | awk '{ printf "%.1f", $1 / 1024 }'; }
read -r t_bag_read t_zstd <<<"$("$build/bench/magnav_bench_bag" --read-ms "$work/million.mcap")"
printf '%-58s %10.1fms %10.1fms %9.2fx   goal <= 1.5x: %s\n' "  analyze: 1 M Odometry as CSV, as an MCAP bag (bag/CSV)" \
  "$t_twin" "$t_bag" "$r_bag" "$(awk -v r="$r_bag" 'BEGIN { print (r <= 1.5 ? "met" : sprintf("missed by %.2fx", r / 1.5)) }')"
printf '%-58s %9.1fMiB %9.1fMiB\n' "  peak memory: the CSV's analyze, the bag's" "$(peak_mib "${A[@]}")" "$(peak_mib "${B[@]}")"
printf '%-58s %10.1fms %10.1fms %9.2fx\n' "  in process: zstd alone, the bag's poses read (read/zstd)" "$t_zstd" "$t_bag_read" \
  "$(awk -v a="$t_zstd" -v b="$t_bag_read" 'BEGIN { printf "%.2f", b / a }')"

# A robot's bag is mostly camera frames: 1 GiB of sensor_msgs/msg/CompressedImage at 30 Hz
# beside the same /odom, in the chunks the poses share (as a recorder interleaves topics),
# zstd-compressed and uncompressed (rosbag2's default for MCAP). Each against the pose-only
# bag chunked the same way, by turns; peak memory of each. Goal: time and memory that follow
# the pose topic, not the file (shared zstd chunks must be decompressed whole: their time
# follows the file).
echo "== a bag with 1 GiB of camera frames beside the poses ($repeat runs of each by turns)"
"$build/bench/magnav_bench_bag" --write "$work/million.csv" "$work/camera-zstd.mcap" "$work/camera-twin.csv" \
  --camera-mb 1024
"$build/bench/magnav_bench_bag" --write "$work/million.csv" "$work/camera-none.mcap" "$work/camera-twin.csv" \
  --camera-mb 1024 --chunks none
"$build/bench/magnav_bench_bag" --write "$work/million.csv" "$work/poses-none.mcap" "$work/camera-twin.csv" \
  --chunks none
for codec in zstd none; do
  poses="$work/million.mcap"
  [ "$codec" = none ] && poses="$work/poses-none.mcap"
  A=("$build/magnav" analyze "$poses" --track "$sc/tracks/paper.json" --out "$work/poses")
  B=("$build/magnav" analyze "$work/camera-$codec.mcap" --track "$sc/tracks/paper.json" --out "$work/camera")
  read -r t_poses t_cam r_cam <<<"$(paired_ms "$repeat")"
  printf '%-58s %10.1fms %10.1fms %9.2fx   files %s / %s MiB\n' \
    "  $codec chunks: the poses alone, beside the camera (camera/poses)" "$t_poses" "$t_cam" "$r_cam" \
    "$(du -m "$poses" | cut -f1)" "$(du -m "$work/camera-$codec.mcap" | cut -f1)"
  printf '%-58s %9.1fMiB %9.1fMiB\n' "  $codec chunks: peak memory, the poses alone, beside the camera" \
    "$(peak_mib "${A[@]}")" "$(peak_mib "${B[@]}")"
done
rm -f "$work/camera-zstd.mcap" "$work/camera-none.mcap" "$work/poses-none.mcap"

cat >"$work/sweep.json" <<JSON
{"name": "bench", "scenario": "$sc/paper-magnetic.json",
 "seeds": {"first": 1, "count": $runs}, "columns": ["status", "overall.rmse_mm"]}
JSON
t_j1=$(median_ms 1 "$build/magnav" sweep "$work/sweep.json" --jobs 1 --out "$work/j1")
t_j2=$(median_ms 1 "$build/magnav" sweep "$work/sweep.json" --jobs 2 --out "$work/j2")
t_fig=$(median_ms 1 "$build/magnav" figures --scenarios "$sc" --out "$work/figures")

awk -v tv="$t_version" -v ti="$t_info" -v ts="$t_sim" -v ta="$t_analyze" \
  -v tp="$t_pandas" -v rp="$r_pandas" -v tri="$t_run_in" -v bytes="$log_bytes" -v trd="$t_read" -v tt="$t_true" \
  -v tai="$t_an_in" -v tpi="$t_pandas_in" -v rpi="$r_pandas_in" \
  -v n="$runs" -v t1="$t_j1" -v t2="$t_j2" -v tf="$t_fig" 'BEGIN {
  printf "%-46s %12s %12s %10s\n", "figure", "value", "target", "vs_target"
  printf "%-46s %10.1fms %10.0fms %10.2f\n", "start-up: magnav --version", tv, 10, 10 / tv
  printf "%-46s %10.1fms %10.0fms %10.2f\n", "start-up: magnav track info", ti, 10, 10 / ti
  printf "%-46s %10.1fms %12s %10s\n", "magnav simulate (paper run, whole process)", ts, "", ""
  printf "%-46s %10.1fms %12s %10s\n", "magnav analyze (1 M rows, whole process)", ta, "", ""
  if (tp == tp + 0) {
    printf "%-46s %10.1fms %12s %10s\n", "pandas + scipy, the same work (process)", tp, "", ""
    printf "%-46s %11.2fx %11.0fx %10.2f\n", "  analyze speed-up over it (paired)", rp, 8, rp / 8
  }
  if (tri == tri + 0) printf "%-46s %10.2fms %10.0fms %10.2f\n", "in process: paper run (median of 20)", tri, 5, 5 / tri
  if (tai == tai + 0) {
    printf "%-46s %10.1fms %12s %10s\n", "in process: analysis (read, align, metrics)", tai, "", ""
    printf "%-46s %10.1fms %12s %10s\n", "in process: peer read, projection, numbers", tpi, "", ""
    printf "%-46s %11.2fx %12s %10s\n", "  analysis speed-up over that (paired)", rpi, "", ""
  }
  printf "%-46s %10.1fms %12s %10s\n", sprintf("  floor: reading the %.0f MB log from page cache", bytes / 1e6), trd, "", ""
  printf "%-46s %10.1fms %12s %10s\n", "  floor: a process that does nothing", tt, "", ""
  printf "%-46s %10.1f/s %12s %10s\n", "sweep --jobs 1 (" n " runs)", n / t1 * 1000, "", ""
  printf "%-46s %10.1f/s %12s %10s\n", "sweep --jobs 2 (" n " runs)", n / t2 * 1000, "", ""
  printf "%-46s %11.2fx %11.1fx %10.2f\n", "sweep scaling, 2 jobs over 1", t1 / t2, 1.8, (t1 / t2) / 1.8
  printf "%-46s %11.1fs %11.0fs %10.2f\n", "magnav figures (videos included)", tf / 1000, 20, 20000 / tf
}'
