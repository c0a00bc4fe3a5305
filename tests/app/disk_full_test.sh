#!/usr/bin/env bash
# A real full disk: a 3 MiB tmpfs (needs root to mount; exit 77, reported as skipped,
# otherwise). Rendering 100 frames into it must stop with exit 4 and one line naming
# the frame and "No space left on device"; every frame file left is complete (the same
# bytes as a run on a roomy disk); no temporary file is left; --resume on the full
# disk fails the same way and never keeps a broken frame. 8-bit and 16-bit PNG.
set -uo pipefail
aeoss=$1 source=$2
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: mounting a tmpfs needs root"; exit 77; fi
scratch=$(mktemp -d)
disk=$scratch/disk
mkdir -p "$disk"
cleanup() { umount "$disk" 2>/dev/null; rm -rf "$scratch"; }
trap cleanup EXIT
mount -t tmpfs -o size=3m tmpfs "$disk" ||
  { echo "FAIL: running as root but cannot mount a tmpfs (the machine forbids it?)"; exit 1; }
flight=$source/flightpaths/missile-complex-fly-in.toml
seq=missile-complex-fly-in
failures=0
for format in png png16; do
  "$aeoss" render "$flight" --frames 1-100 --threads 2 --format $format --out "$scratch/roomy-$format" --quiet
  for attempt in first resume; do
    extra=""; [ $attempt = resume ] && extra=--resume
    "$aeoss" render "$flight" --frames 1-100 --threads 2 --format $format --out "$disk/$format" --quiet $extra \
      2>"$scratch/stderr"
    code=$?
    message=$(cat "$scratch/stderr")
    present=$(find "$disk/$format/$seq" -name 'frame_*.png' | wc -l)
    name="$format $attempt run"
    if [ $code -ne 4 ]; then
      echo "FAIL $name: exit $code, expected 4 ($message)"; failures=$((failures + 1)); continue
    fi
    if [ "$(printf '%s\n' "$message" | wc -l)" -ne 1 ] ||
       ! printf '%s' "$message" | grep -Eq "^aeoss: frame [0-9]+: $disk/$format/$seq/frame_[0-9]{4}\.png: cannot write: write failed: No space left on device$"; then
      echo "FAIL $name: message: $message"; failures=$((failures + 1)); continue
    fi
    if [ "$(find "$disk/$format" -name '.*' | wc -l)" -ne 0 ]; then
      echo "FAIL $name: temporary files left"; failures=$((failures + 1)); continue
    fi
    broken=0
    for f in "$disk/$format/$seq"/frame_*.png; do
      [ -e "$f" ] || continue
      cmp -s "$f" "$scratch/roomy-$format/$seq/$(basename "$f")" || { echo "  incomplete: $(basename "$f")"; broken=$((broken + 1)); }
    done
    if [ $broken -ne 0 ]; then
      echo "FAIL $name: $broken of $present frames are not the complete frame"; failures=$((failures + 1)); continue
    fi
    echo "ok   $name: exit 4 with $present complete frames: $message"
  done
  rm -rf "${disk:?}/$format"
done
[ $failures -eq 0 ] || { echo "$failures failed"; exit 1; }
