#!/usr/bin/env bash
# Install what is missing (with Chromium, pytest, matplotlib and venv for the tests), check
# that every C++ file is formatted as .clang-format says (scripts/format-check.sh), build, and run the
# whole test suite through CTest; then the harnesses, so that they cannot rot unseen: every
# fuzz target built and run a few seconds on its corpus (scripts/fuzz.sh; FUZZ_SECONDS=60
# there is the long run), and the test programs of the libraries that read outside input
# under ASan + UBSan (scripts/sanitize.sh --inputs).
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# The report's browser tests (tests/report) open its pages in Debian's Chromium, and the
# Python package's tests (tests/python) run under pytest with pandas: installed here; a
# missing browser then fails those tests instead of skipping them. The docs' examples
# (tests/docs) plot with matplotlib and make a venv, as a reader would.
# Each stage's wall time, printed at the end (and where the test command stopped, if it did).
stages=()
stage() {
  local name=$1 t0=$EPOCHREALTIME
  shift
  "$@"
  stages+=("$(awk -v t0="$t0" -v t1="$EPOCHREALTIME" -v n="$name" 'BEGIN { printf "%-44s %6.0f s", n, t1 - t0 }')")
}
report_stages() {
  local rc=$?
  if [ -n "${beside:-}" ] && kill -0 "$beside" 2>/dev/null; then kill -- "-$beside" 2>/dev/null || true; fi
  echo "== test command stages" >&2
  printf '  %s\n' "${stages[@]}" >&2
  ((rc == 0)) || echo "  (stopped in the stage after these, exit $rc)" >&2
}
trap report_stages EXIT
MAGNAV_SETUP_EXTRA_PACKAGES="clang-format chromium chromium-driver python3-pytest python3-pandas python3-matplotlib python3-venv ${MAGNAV_SETUP_EXTRA_PACKAGES:-}" \
  stage "install what is missing, configure, build" "$repo_root/scripts/setup.sh"
stage "format check" "$repo_root/scripts/format-check.sh"
export MAGNAV_REQUIRE_BROWSER=1
# CTest keeps about one and a half of two cores busy (its long tests wait on a browser, a
# scheduler, an emulator): the fuzz targets and the sanitized tests are built beside it, at
# a lower priority, their output kept in a log that is shown if the build fails.
# In a process group of its own, so that a test command stopped early stops it too.
beside_log=$(mktemp)
setsid bash -c 'nice -n 10 "$1/scripts/fuzz.sh" --build-only && nice -n 10 "$1/scripts/sanitize.sh" --inputs --build-only' \
  _ "$repo_root" >"$beside_log" 2>&1 &
beside=$!
stage "CTest (the whole suite; fuzz and ASan builds beside it)" \
  bash -c 'cd "$1" && ctest --output-on-failure --parallel "$2"' _ "${MAGNAV_BUILD_DIR:-"$repo_root/build"}" "${MAGNAV_JOBS:-2}"
finish_beside() {
  wait "$beside" || { cat "$beside_log" >&2; echo "test: the fuzz or sanitizer build failed" >&2; return 1; }
}
stage "the rest of the fuzz and ASan builds" finish_beside
rm -f "$beside_log"
FUZZ_SECONDS=${MAGNAV_FUZZ_SMOKE_SECONDS:-3} stage "fuzz targets: each run a few seconds" "$repo_root/scripts/fuzz.sh"
stage "input libraries' tests under ASan + UBSan" "$repo_root/scripts/sanitize.sh" --inputs
