#!/usr/bin/env bash
# The speed-against-accuracy study, from scratch: builds the release tree, runs the
# study driver (every variant timed and measured in one process; about 4 minutes on
# two shared cores), and turns out/study/results.json into the charts under docs/performance/
# and docs/performance.md.
#   bash scripts/study.sh [--repetitions N]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "${AEOSS_JOBS:-$(nproc)}" --target aeoss_study
mkdir -p out/study && rm -f out/study/results.json
# A failed check (exit 1) still writes its results; the page lists the failures.
status=0
build/bench/aeoss_study --out out/study "$@" || status=$?
[ -f out/study/results.json ] || exit "$status"
# Debian's matplotlib: /usr/bin/python3, not whatever python3 is first on PATH.
/usr/bin/python3 scripts/study_charts.py --results out/study/results.json \
  --charts docs/performance --doc docs/performance.md
exit "$status"
