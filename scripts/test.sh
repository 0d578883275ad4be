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
  echo "== test command stages" >&2
  printf '  %s\n' "${stages[@]}" >&2
  ((rc == 0)) || echo "  (stopped in the stage after these, exit $rc)" >&2
}
trap report_stages EXIT
MAGNAV_SETUP_EXTRA_PACKAGES="clang-format chromium chromium-driver python3-pytest python3-pandas python3-matplotlib python3-venv ${MAGNAV_SETUP_EXTRA_PACKAGES:-}" \
  stage "install what is missing, configure, build" "$repo_root/scripts/setup.sh"
stage "format check" "$repo_root/scripts/format-check.sh"
export MAGNAV_REQUIRE_BROWSER=1
stage "CTest (the whole suite)" \
  bash -c 'cd "$1" && ctest --output-on-failure --parallel "$2"' _ "${MAGNAV_BUILD_DIR:-"$repo_root/build"}" "${MAGNAV_JOBS:-2}"
FUZZ_SECONDS=${MAGNAV_FUZZ_SMOKE_SECONDS:-3} stage "fuzz targets: build, run each a few seconds" "$repo_root/scripts/fuzz.sh"
stage "input libraries' tests under ASan + UBSan" "$repo_root/scripts/sanitize.sh" --inputs
