#!/usr/bin/env bash
# Formats every C++ file under src/, tests/ and bench/ in place with clang-format-14 and
# the committed .clang-format (the check scripts/test.sh runs: scripts/format.sh --check).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files -- 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
                                       'bench/*.cpp' 'bench/*.hpp')
if [ "${1:-}" = "--check" ]; then
  clang-format-14 --dry-run -Werror "${files[@]}"
  echo "format: ${#files[@]} files formatted as .clang-format says"
else
  clang-format-14 -i "${files[@]}"
fi
