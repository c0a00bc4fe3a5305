#!/usr/bin/env bash
# `aeoss crosscheck`: --fail-below not met gives exit code 1 and one line naming the
# frames, after writing the reports; met, exit 0; a bad --frames exit 3 and no folder.
set -u
aeoss=$1
cases=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

"$aeoss" crosscheck "$cases/shared-edges/flight.toml" --out "$scratch/a" --fail-below 0.9999 --quiet \
  2>"$scratch/err"
code=$?
[ "$code" -eq 1 ] || fail "below threshold: exit code $code, expected 1"
grep -q '^aeoss: crosscheck: 3 of 3 frames have agreement below --fail-below 0.9999' "$scratch/err" ||
  fail "below threshold: message: $(cat "$scratch/err")"
[ -s "$scratch/a/shared-edges/crosscheck.csv" ] || fail "below threshold: no CSV written"
[ -s "$scratch/a/shared-edges/crosscheck.json" ] || fail "below threshold: no JSON written"

"$aeoss" crosscheck "$cases/pole-through-roof/flight.toml" --out "$scratch/b" --fail-below 0.99 --quiet
code=$?
[ "$code" -eq 0 ] || fail "above threshold: exit code $code, expected 0"

"$aeoss" crosscheck "$cases/pole-through-roof/flight.toml" --out "$scratch/c" --frames 7 --quiet 2>"$scratch/err"
code=$?
[ "$code" -eq 3 ] || fail "bad --frames: exit code $code, expected 3"
[ -e "$scratch/c" ] && fail "bad --frames: an output folder was created"

"$aeoss" crosscheck "$cases/pole-through-roof/flight.toml" --fail-below 1.5 >/dev/null 2>&1
code=$?
[ "$code" -eq 2 ] || fail "--fail-below 1.5: exit code $code, expected 2"

# --antialiased: the anti-aliased frames against 4x4 rays per element, in the JSON, the
# same for any thread count; sunk-building's full priority leaves no interior
# disagreement in either mode.
for t in 1 2; do
  "$aeoss" crosscheck "$cases/sunk-building/flight.toml" --out "$scratch/aa$t" --antialiased \
    --threads $t --quiet || fail "--antialiased --threads $t: exit code $?"
done
python3 - "$scratch/aa1/sunk-building/crosscheck.json" "$scratch/aa2/sunk-building/crosscheck.json" <<'PY' || fail "--antialiased report"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
aa = a["antialiased"]
assert aa["supersample"] == 4, aa
assert aa["interior_disagreement"] == 0 and aa["edge_disagreement"] > 0, aa
assert 0 < aa["tone_rmse"] < 5 and 0 < aa["lowest_agreement"] < 1, aa
assert all("antialiased" in f for f in a["frames"]) and len(a["frames"]) == 3
assert aa == b["antialiased"], (aa, b["antialiased"])
assert [f["antialiased"] for f in a["frames"]] == [f["antialiased"] for f in b["frames"]]
PY
"$aeoss" crosscheck "$cases/sunk-building/flight.toml" --out "$scratch/aa0" --antialiased --supersample 1 \
  >/dev/null 2>&1
code=$?
[ "$code" -eq 2 ] || fail "--supersample 1: exit code $code, expected 2"

[ "$failures" -eq 0 ] && echo "ok   crosscheck command line"
exit "$failures"
