#!/usr/bin/env bash
# OpenImageIO is loaded on use (src/output/image_codec.hpp): a render to PNG, the
# default, loads neither it nor its module; a TIFF render, a tape and `aeoss compare`
# load both, and write what they wrote before. The loader's own record (LD_DEBUG=files)
# tells which shared objects a run opened.
set -euo pipefail
aeoss=$1 source=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
flight=$source/tests/cases/tiny/fly-in.toml
status=0

# Runs "$@" with the loader's record in $scratch/loaded.
run() { LD_DEBUG=files LD_DEBUG_OUTPUT="$scratch/ld" "$aeoss" "$@" >/dev/null;
        cat "$scratch"/ld.* > "$scratch/loaded"; rm -f "$scratch"/ld.*; }
opened() { grep -q "file=[^ ]*$1" "$scratch/loaded"; }

run render "$flight" --frames 1-2 --out "$scratch/png" --quiet
for lib in libOpenImageIO.so aeoss_image_codec; do
  if opened "$lib"; then echo "FAIL: a PNG render loaded $lib"; status=1; fi
done
if ! opened libembree3.so; then
  echo "FAIL: the loader's record is empty (LD_DEBUG not honoured?)"; status=1
fi

run render "$flight" --frames 1-2 --format tiff --tape --out "$scratch/tiff" --quiet
for lib in libOpenImageIO.so aeoss_image_codec; do
  if ! opened "$lib"; then echo "FAIL: a TIFF render did not load $lib"; status=1; fi
done
for f in "$scratch"/tiff/fly-in/frame_0001.tif "$scratch"/tiff/fly-in/tape/frame_0002.exr; do
  [ -s "$f" ] || { echo "FAIL: $f not written"; status=1; }
done

run compare "$scratch/png/fly-in/frame_0001.png" "$scratch/png/fly-in/frame_0002.png"
if ! opened aeoss_image_codec; then echo "FAIL: aeoss compare did not load the codec"; status=1; fi

[ "$status" -eq 0 ] && echo "image codec loaded on use only"
exit "$status"
