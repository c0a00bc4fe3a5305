#!/usr/bin/env bash
# `aeoss compile`: every shipped scene compiles (exit 0, a summary; --json parses), and
# for each tests/scene/data/bad/*.toml with a first line "# expect: MESSAGE" the verb
# prints exactly "aeoss: MESSAGE" on stderr (paths relative to the data folder), exits
# with code 3 and prints nothing on stdout.
set -u
aeoss=$(realpath "$1")
root=$2
failures=0
for scene in "$root"/terrain/*/scene.toml; do
  if out=$("$aeoss" compile "$scene") && echo "$out" | grep -q "^  faces " &&
     "$aeoss" compile "$scene" --json | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["faces"] > 0'; then
    echo "ok   $scene"
  else
    echo "FAIL $scene"; failures=$((failures + 1))
  fi
done
cd "$root/tests/scene/data" || exit 1
for f in bad/*.toml; do
  expected=$(sed -n '1s/^# expect: //p' "$f")
  [ -n "$expected" ] || continue
  "$aeoss" compile "$f" >stdout.tmp 2>stderr.tmp
  code=$?
  err=$(cat stderr.tmp)
  if [ "$code" -ne 3 ]; then
    echo "FAIL $f: exit code $code, expected 3"; failures=$((failures + 1))
  elif [ "$err" != "aeoss: $expected" ]; then
    printf 'FAIL %s:\n  got:      %s\n  expected: aeoss: %s\n' "$f" "$err" "$expected"; failures=$((failures + 1))
  elif [ -s stdout.tmp ]; then
    echo "FAIL $f: printed on stdout"; failures=$((failures + 1))
  else
    echo "ok   $f"
  fi
done
rm -f stdout.tmp stderr.tmp
exit $((failures > 0))
