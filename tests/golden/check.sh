#!/usr/bin/env bash
# Compares the outputs of BINARY with the recorded hashes (tests/golden/outputs.sha256);
# prints the files that differ. After an intended change of the outputs, record anew:
#   tests/golden/outputs.sh build/magnav > tests/golden/outputs.sha256
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if diff <("$here/outputs.sh" "$1") "$here/outputs.sha256"; then
  echo "golden: all $(wc -l <"$here/outputs.sha256") outputs unchanged"
else
  echo "golden: outputs differ from tests/golden/outputs.sha256 (< now, > recorded)" >&2
  exit 1
fi
