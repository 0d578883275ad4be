#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite through CTest.
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo_root/scripts/setup.sh"
cd "${MAGNAV_BUILD_DIR:-"$repo_root/build"}"
ctest --output-on-failure --parallel "${MAGNAV_JOBS:-2}"
