#!/usr/bin/env bash
# Runs a sweep on a Slurm cluster as a job array: N tasks, task i running
#   magnav sweep SWEEP --shard i/N --jobs CPUS --out OUT/shard-i
# on the CPUs Slurm gives it, then a merge job that starts once every task succeeded
# (--dependency=afterok) and writes OUT/runs.csv, OUT/summary.json and OUT/shard.json: the
# bytes one `magnav sweep SWEEP` would have written. A task that is cut short (preempted,
# out of time) keeps its finished runs in OUT/shard-i/runs/ and resumes when resubmitted.
#
#   scripts/slurm-sweep.sh SWEEP.json N [--out DIR] [--cpus C] [--wait] [-- SBATCH_ARGS...]
#
# OUT defaults to out/slurm/<sweep file name>; CPUS (per task) to 1. Everything after --
# goes to both sbatch calls (partition, account, time limit: --partition=short --time=1:00:00).
# MAGNAV_BIN names the magnav program (default: build/magnav of this checkout); it and the
# sweep must be on a file system the compute nodes share. --wait returns when the merge
# has run, with its exit status.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

usage() { sed -n '2,/^[^#]/{/^#/p}' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }
die() { echo "slurm-sweep: $*" >&2; exit 2; }

[ $# -ge 1 ] && { [ "$1" = -h ] || [ "$1" = --help ]; } && usage 0
[ $# -ge 2 ] || usage 2
sweep=$1 n=$2
shift 2
[ -f "$sweep" ] || die "$sweep: no such sweep file"
[[ "$n" =~ ^[1-9][0-9]*$ ]] || die "N must be a positive number of tasks, got '$n'"
sweep=$(realpath "$sweep")
out="out/slurm/$(basename "$sweep" .json)" cpus=1 wait=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --wait) wait=(--wait); shift ;;
    --) shift; break ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus must be a positive number, got '$cpus'"
magnav=$(realpath "${MAGNAV_BIN:-$repo_root/build/magnav}")
[ -x "$magnav" ] || die "$magnav: not built (run scripts/setup.sh, or set MAGNAV_BIN)"
command -v sbatch >/dev/null || die "sbatch not found: this needs a Slurm client (Debian: slurm-client)"
mkdir -p "$out/logs"
out=$(realpath "$out")

# Refuse a bad sweep here, not in N failed tasks.
"$magnav" sweep "$sweep" --shard 0/"$n" --dry-run >/dev/null 2>"$out/logs/check.err" ||
  die "$(cat "$out/logs/check.err")"

q() { printf '%q' "$1"; }
task="$(q "$magnav") sweep $(q "$sweep") --shard \$SLURM_ARRAY_TASK_ID/$n --jobs $cpus --out $(q "$out")/shard-\$SLURM_ARRAY_TASK_ID"
array=$(sbatch --parsable --job-name=magnav-sweep --array=0-$((n - 1)) --cpus-per-task="$cpus" \
  --output="$out/logs/shard-%a.log" "$@" --wrap="$task")
array=${array%%;*}
shards=""
for ((i = 0; i < n; i++)); do shards+=" $(q "$out/shard-$i")"; done
merge=$(sbatch --parsable --job-name=magnav-merge --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
  --output="$out/logs/merge.log" "${wait[@]}" "$@" --wrap="$(q "$magnav") sweep merge$shards --out $(q "$out")")
echo "slurm-sweep: array job ${array} ($n tasks x $cpus CPUs), merge job ${merge%%;*} after it; results in $out"
