#!/usr/bin/env bash
# Quick start, second command: installs what is missing, builds, and runs every test
# with ctest — in the Release build, then in the sanitizer build (ASan + UBSan).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
(cd build && ctest --output-on-failure -j "$(nproc)")
# The sanitizer build is configured with AEOSS_BENCH=OFF (scripts/build.sh), so the
# benchmark smoke runs and the reduced study (ctest -R 'bench|study') do not run under
# ASan + UBSan: building the benchmark targets (Google Benchmark and the OpenCV and
# OpenImageIO peers) there and timing those runs under the sanitizers has not been done,
# and nothing is enabled in CI unmeasured. The library code they drive (the renderer,
# both Embree casters, the comparisons) does run there, through the unit and catalog
# tests; bench/*.cpp and bench/study.cpp themselves do not.
bash scripts/build.sh sanitize
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$(nproc)")
