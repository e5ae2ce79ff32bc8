#!/usr/bin/env bash
# Applies the repository's .clang-format to every C++ file that git tracks.
#   scripts/format.sh          reformat in place
#   scripts/format.sh --check  change nothing; list the files that differ and fail if any do
# (.ci/run runs the check.)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp')
if [ "${1:-}" = --check ]; then
  clang-format --dry-run --Werror "${files[@]}"
  echo "format.sh: ${#files[@]} files are clang-format clean" >&2
else
  clang-format -i "${files[@]}"
fi
