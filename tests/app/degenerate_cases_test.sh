#!/usr/bin/env bash
# The exactly degenerate catalog cases: in `edge-on` and `eye-plane` the eye must be at
# ENU (0, 0, 0) exactly in every frame (`aeoss path`), the point their scenes' roof,
# wall and eye planes are built through (their scene.toml says how).
set -u
aeoss=$1
cases=$2
failures=0
for c in edge-on eye-plane; do
  "$aeoss" path "$cases/$c/flight.toml" --csv | python3 -c '
import csv, sys
rows = list(csv.DictReader(sys.stdin))
assert rows, "no frames"
for r in rows:
    where = tuple(float(r[k]) for k in ("east", "north", "up"))
    assert where == (0.0, 0.0, 0.0), "frame %s: the eye is at %r, not exactly (0, 0, 0)" % (r["frame"], where)
print("ok   %s: the eye at (0, 0, 0) exactly in %d frames" % (sys.argv[1], len(rows)))
' "$c" || failures=$((failures + 1))
done
exit "$failures"
