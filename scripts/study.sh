#!/usr/bin/env bash
# The speed-against-accuracy study, from scratch, in one command: builds the release
# tree, runs the study driver (every variant timed and measured in one process), writes
# its data to docs/performance/results.json (committed beside the page, so the page can
# be checked against it) and turns it into the charts under docs/performance/ and
# docs/performance.md, checking every finding's premise (study_charts.py --check; a
# finding its numbers no longer support is printed as such and the script exits 1).
#   bash scripts/study.sh [--repetitions N]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "${AEOSS_JOBS:-$(nproc)}" --target aeoss_study
mkdir -p out/study docs/performance && rm -f out/study/results.json
# A failed check (exit 1) still writes its results; the page lists the failures.
status=0
build/bench/aeoss_study --out out/study "$@" || status=$?
[ -f out/study/results.json ] || exit "$status"
cp out/study/results.json docs/performance/results.json
# Debian's matplotlib: /usr/bin/python3, not whatever python3 is first on PATH.
/usr/bin/python3 scripts/study_charts.py --results docs/performance/results.json \
  --charts docs/performance --doc docs/performance.md --check || status=$?
exit "$status"
