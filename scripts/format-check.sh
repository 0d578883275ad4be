#!/usr/bin/env bash
# Fails, naming them, on C++ files of the repository that clang-format (the project's
# .clang-format) would change; run by scripts/test.sh. To format them:
#   git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang-format >/dev/null || { echo "format-check: clang-format is not installed (Debian: clang-format)" >&2; exit 2; }
# One clang-format over every file; each place it would change is a "FILE:LINE:COL: error" line.
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
mapfile -t unformatted < <(clang-format --dry-run --Werror "${files[@]}" 2>&1 | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error:.*/\1/p' | sort -u)
if ((${#unformatted[@]})); then
  printf 'format-check: not formatted as .clang-format says: %s\n' "${unformatted[@]}" >&2
  echo "format-check: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i" >&2
  exit 1
fi
echo "format-check: ${#files[@]} C++ files formatted as .clang-format says"
