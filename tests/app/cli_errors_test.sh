#!/usr/bin/env bash
# For each tests/data/bad/*.toml with a first line "# expect: MESSAGE": `aeoss render`
# must print exactly "aeoss: MESSAGE" on stderr (one line, paths relative to the data
# folder), exit with code 3 (input error), print nothing on stdout, and create no
# output folder. A file there that is no case starts "# used by: CASE.toml" (a file a
# case reads, such as its scene); any other first line fails the test. Also a missing
# file, errors found while forming frames (frames beyond the sequence, a look-at point
# at the camera), and a bad command line (exit code 2).
set -u
aeoss=$1
tests=$2
cd "$tests/data" || exit 1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0

check() {  # check NAME EXPECTED_CODE EXPECTED_STDERR -- ARGS...
  local name=$1 code=$2 expected=$3
  shift 4
  "$aeoss" "$@" --out "$scratch/out" >"$scratch/stdout" 2>"$scratch/stderr"
  local got=$?
  local err
  err=$(cat "$scratch/stderr")
  if [ "$got" -ne "$code" ]; then
    echo "FAIL $name: exit code $got, expected $code"; failures=$((failures + 1))
  elif [ -n "$expected" ] && [ "$err" != "$expected" ]; then
    printf 'FAIL %s:\n  got:      %s\n  expected: %s\n' "$name" "$err" "$expected"; failures=$((failures + 1))
  elif [ -e "$scratch/out" ]; then
    echo "FAIL $name: an output folder was created"; failures=$((failures + 1))
  elif [ -s "$scratch/stdout" ]; then
    echo "FAIL $name: printed on stdout"; failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
  rm -rf "$scratch/out"
}

for f in bad/*.toml; do
  expected=$(sed -n '1s/^# expect: //p' "$f")
  if [ -z "$expected" ]; then
    user=$(sed -n '1s/^# used by: //p' "$f")
    if [ -n "$user" ] && [ -e "bad/$user" ] && grep -q "$(basename "$f")" "bad/$user"; then
      echo "ok   $f (read by bad/$user)"
    else
      echo "FAIL $f: no '# expect: MESSAGE' (or '# used by: CASE.toml' naming a case that reads it) on its first line"
      failures=$((failures + 1))
    fi
    continue
  fi
  check "$f" 3 "aeoss: $expected" -- render "$f"
done
check missing-file 3 "aeoss: bad/no-such-file.toml: cannot open file" -- render bad/no-such-file.toml
check bad-frames 3 "aeoss: --frames: 9-12: frame 9 is beyond the sequence's 6 frames" -- \
  render ../cases/tiny/fly-in.toml --frames 9-12
check bad-frames-crosscheck 3 "aeoss: --frames: 7: frame 7 is beyond the sequence's 6 frames" -- \
  crosscheck ../cases/tiny/fly-in.toml --frames 7
check look-at-camera-frames 3 "aeoss: bad/look-at-camera.toml:10:11: camera.look_at: the look-at point is at the camera's position at frame 4" -- \
  render bad/look-at-camera.toml --frames 2-5
check look-at-camera-crosscheck 3 "aeoss: bad/look-at-camera.toml:10:11: camera.look_at: the look-at point is at the camera's position at frame 4" -- \
  crosscheck bad/look-at-camera.toml
check usage 2 "" -- render
check unknown-preset 2 'aeoss: --preset: unknown sensor preset "radar" (known: visual, flir, llltv)' -- \
  render ../cases/tiny/fly-in.toml --preset radar
check unknown-format 2 'aeoss: --format: "jpeg" is not one of png, png16, tiff, exr' -- \
  render ../cases/tiny/fly-in.toml --format jpeg
check bad-set 3 "aeoss: --set 1:1:9: noise: value -5 is out of range: must be at least 0" -- \
  render ../cases/tiny/fly-in.toml --set noise=-5
check bad-set-bits 3 "aeoss: --set 1:1:8: bits: value 17 is out of range: must be between 1 and 16" -- \
  render ../cases/tiny/fly-in.toml --set bits=17
check bad-set-kernel 3 "aeoss: --set 1:1:17: kernel.width: kernel width must be odd, from 1 to 99" -- \
  render ../cases/tiny/fly-in.toml --set 'kernel={width=4,height=1,weights=[1,1,1,1]}'
check no-tape 3 "" -- sensor bad/no-such-tape

# A write failure: exit code 4 and a message naming the path.
"$aeoss" render ../cases/tiny/fly-in.toml --out /proc/aeoss-cannot-write --quiet 2>"$scratch/stderr"
got=$?
if [ "$got" -eq 4 ] && grep -q "/proc/aeoss-cannot-write/fly-in: cannot create" "$scratch/stderr"; then
  echo "ok   unwritable"
else
  echo "FAIL unwritable: exit code $got, $(cat "$scratch/stderr")"; failures=$((failures + 1))
fi

[ "$failures" -eq 0 ] && echo "all bad inputs rejected" || { echo "$failures failed"; exit 1; }
