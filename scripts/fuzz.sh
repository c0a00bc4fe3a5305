#!/usr/bin/env bash
# Builds the libFuzzer targets (build-fuzz/, clang-14, ASan + UBSan) and runs them one
# after another, one process at a time, at the lowest priority (nice 19).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]    (default 600 s; every target)
# Runs of 60 s or more use libFuzzer's fork mode with one worker (-fork=1) and keep going
# after a finding (-ignore_crashes/-ignore_timeouts/-ignore_ooms), so that one finding
# does not end a long run; shorter runs (CI), and any run with AEOSS_FUZZ_FORK=0, stop at
# the first. Every run appends a line to build-fuzz/logs/summary.tsv (UTC time, target,
# seconds asked, CPU seconds, executions, coverage, exit status).
# Targets: scene flight_path grid csv_track kml_track dem footprints mesh toml.
# New inputs go to build-fuzz/corpus/<target>/ (seeded from tests/fuzz/corpus/<target>/,
# for toml the scene and flight-path corpora, and tests/fuzz/regressions/<target>/); a
# finding is written to build-fuzz/findings/<target>/ and makes the script exit 1. Prints,
# per target, the CPU seconds (user + system, from /usr/bin/time), libFuzzer's executions
# and its coverage.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
all=(scene flight_path grid csv_track kml_track dem footprints mesh toml)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAEOSS_FUZZ=ON -DAEOSS_BENCH=OFF \
  -DBUILD_TESTING=OFF -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 >/dev/null
cmake --build build-fuzz -j "${AEOSS_JOBS:-$(nproc)}" --target aeoss_fuzzers >/dev/null

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
for t in "${targets[@]}"; do
  work=build-fuzz/corpus/$t findings=build-fuzz/findings/$t log=build-fuzz/logs/$t.log
  seeds=("tests/fuzz/corpus/$t") dict=tests/fuzz/dict/$t.dict
  mkdir -p "$work" "$findings" build-fuzz/logs
  if [ "$t" = toml ]; then  # the TOML reader's pieces: seeded with scenes and flight paths
    seeds=(tests/fuzz/corpus/scene tests/fuzz/corpus/flight_path)
    dict=build-fuzz/dict-toml.dict
    cat tests/fuzz/dict/toml.dict tests/fuzz/dict/scene.dict >"$dict"
  fi
  # -timeout: one input over 30 s (wall clock: at nice 19 on a busy machine an input can
  # wait seconds for a core) is a finding; -malloc_limit_mb: so is one allocation
  # over 1 GiB; -rss_limit_mb: so is a process over 2 GiB.
  mode=()
  if [ "$seconds" -ge 60 ] && [ "${AEOSS_FUZZ_FORK:-1}" = 1 ]; then
    mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  fi
  status=0
  /usr/bin/time -f "cpu %U %S" -o "build-fuzz/logs/$t.time" \
    nice -n 19 "build-fuzz/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=30 \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 "${mode[@]}" \
      -dict="$dict" -artifact_prefix="$findings/" \
      "$work" "${seeds[@]}" "tests/fuzz/regressions/$t" >"$log" 2>&1 || status=$?
  # The last line: /usr/bin/time writes "Command exited with non-zero status N" before it.
  read -r _ user sys < <(tail -n 1 "build-fuzz/logs/$t.time") || true
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  # Fork mode prints no final stats; its progress lines start with "#<executions>:".
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\): cov.*/\1/p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  cpu=$(awk -v u="${user:-0}" -v s="${sys:-0}" 'BEGIN { print u + s }')
  printf 'fuzz %-12s %6.0f s CPU  %10s executions  %s  exit %d\n' "$t" "$cpu" "${execs:-?}" "${cov:-}" "$status"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$t" "$seconds" "$cpu" "${execs:-?}" \
    "${cov#cov: }" "$status" >>build-fuzz/logs/summary.tsv
  # slow-unit-* files are libFuzzer's notes of inputs over 10 s (start-up included; at
  # nice 19 on a busy machine), not findings; crash-, leak-, timeout- and oom- files are.
  if [ "$status" -ne 0 ] || [ -n "$(ls -A "$findings" | grep -v '^slow-unit-')" ]; then
    echo "fuzz $t: finding(s) in $findings (log: $log):" >&2
    grep -m5 -E 'ERROR|runtime error|fuzz:|Test unit written' "$log" >&2 || true
    failed=1
  fi
done
exit "$failed"
