#!/usr/bin/env bash
# Quick start, second command: installs what is missing, checks the formatting, builds,
# and runs every test with ctest — in the Release build, then in the sanitizer build
# (ASan + UBSan) — and runs each libFuzzer target briefly (scripts/fuzz.sh, clang-14,
# ASan + UBSan).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/format.sh --check  # clang-format-14 --dry-run -Werror over src/ tests/ bench/
bash scripts/build.sh release
(cd build && ctest --output-on-failure -j "$(nproc)")
# The sanitizer build includes the benchmarks and the study (AEOSS_BENCH=ON), so their
# smoke runs and the reduced study (ctest -R 'bench|study') run under ASan + UBSan too.
bash scripts/build.sh sanitize
# intercept_tls_get_addr=0: with the interception, the sanitizer runtime of GCC 12 here
# recorded garbage bounds for a dynamic TLS block (LSAN_OPTIONS=verbosity=1:log_threads=1
# showed "DTLS 20 at 0x000000001eb9-0x002c00002fbb"), and LeakSanitizer's tracer crashed
# at the process's exit scanning it ("Tracer caught signal 11 ... LeakSanitizer has
# encountered a fatal error", google/sanitizers#1353): in one test now and then, and in
# another every time after the truth ids became runs. Without the interception,
# dynamic TLS is not scanned for pointers; fewer roots can only add leak reports, never
# hide one. Should the tracer crash still, and only when that is in the log and no
# sanitizer finding is, the failed tests are run once more; any other failure fails the
# run.
asan_log=$(mktemp)
trap 'rm -f "$asan_log"' EXIT
asan_ctest() {
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1:intercept_tls_get_addr=0 \
    UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure "$@")
}
if ! asan_ctest -j "$(nproc)" 2>&1 | tee "$asan_log"; then
  if grep -q "LeakSanitizer has encountered a fatal error" "$asan_log" &&
     ! grep -qE "ERROR: (AddressSanitizer|LeakSanitizer: detected)|runtime error:" "$asan_log"; then
    echo "test.sh: LeakSanitizer's tracer crashed at exit; the failed tests once more"
    asan_ctest --rerun-failed
  else
    exit 1
  fi
fi
# The libFuzzer targets, 10 s each (9 targets; with the clang-14 build of the libraries
# they need: see docs/fuzzing.md for the time this step takes). A finding fails the run.
bash scripts/fuzz.sh 10
