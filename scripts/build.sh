#!/usr/bin/env bash
# Configures and builds aeoss. Usage: scripts/build.sh [release|sanitize]
#   release   build/        Release, tests and benchmarks (the default)
#   sanitize  build-asan/   RelWithDebInfo with AddressSanitizer + UBSan
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
jobs=${AEOSS_JOBS:-$(nproc)}
case "$kind" in
  release)  dir=build;      flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  sanitize) dir=build-asan; flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DAEOSS_SANITIZE=ON -DAEOSS_BENCH=ON) ;;
  *) echo "usage: scripts/build.sh [release|sanitize]" >&2; exit 2 ;;
esac
cmake -S . -B "$dir" "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$jobs"
