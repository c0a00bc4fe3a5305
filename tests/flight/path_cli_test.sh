#!/usr/bin/env bash
# `aeoss path` on the command line: CSV by default, a bad flight path gives one line
# naming file:line:column with exit code 3 and writes nothing, conflicting flags exit
# with 2, and a camera below the ground is a warning on stderr with exit code 0.
set -u
aeoss=$1
source_dir=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

"$aeoss" path "$source_dir/flightpaths/house-24h.toml" --frames 1-3 >"$scratch/out" 2>"$scratch/err"
[ $? -eq 0 ] || fail "good path: exit code"
head -1 "$scratch/out" | grep -q '^frame,time,flight_time,lat,lon,height,east,north,up,' || fail "good path: CSV header"
[ "$(wc -l <"$scratch/out")" -eq 4 ] || fail "good path: 3 frames"
[ -s "$scratch/err" ] && fail "good path: printed on stderr"

cd "$source_dir/tests/data" || exit 1
"$aeoss" path bad/latitude.toml --kml "$scratch/never.kml" >"$scratch/out" 2>"$scratch/err"
[ $? -eq 3 ] || fail "bad path: exit code"
[ "$(cat "$scratch/err")" = "aeoss: bad/latitude.toml:23:7: waypoint[2].lat: value 91 is out of range: must be between -90 and 90" ] ||
  fail "bad path: message $(cat "$scratch/err")"
[ -s "$scratch/out" ] && fail "bad path: printed on stdout"
[ -e "$scratch/never.kml" ] && fail "bad path: wrote the KML"

"$aeoss" path "$source_dir/flightpaths/house-24h.toml" --csv --json >/dev/null 2>&1
[ $? -eq 2 ] || fail "--csv with --json: exit code"

# The tiny scene's ground is at the origin's height (20 m): a path descending to a waypoint at −50 m passes below it.
sed 's/^height = 150.0/height = -50.0/' "$source_dir/tests/cases/tiny/fly-in.toml" >"$scratch/low.toml"
cp "$source_dir/tests/cases/tiny/scene.toml" "$scratch/scene.toml"
"$aeoss" path "$scratch/low.toml" --kml "$scratch/low.kml" >"$scratch/out" 2>"$scratch/err"
[ $? -eq 0 ] || fail "below ground: exit code"
grep -q "^aeoss: warning: $scratch/low.toml:15:1: waypoint\[1\]: the camera is below the terrain in frame 6 (at most 11.7 m below)$" "$scratch/err" ||
  fail "below ground: warning $(cat "$scratch/err")"
grep -q "<gx:Track>" "$scratch/low.kml" || fail "below ground: KML written"

[ "$failures" -eq 0 ] && echo "aeoss path command line ok" || { echo "$failures failed"; exit 1; }
