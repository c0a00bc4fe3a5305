#!/usr/bin/env bash
# A render killed part-way (SIGKILL: no clean-up of any kind), then resumed with
# --resume, gives the same frames as an uninterrupted run; no final name is ever a
# partial file. The test fails if the kill did not land while the run was rendering
# (the process already gone, or every frame already written), and checks, before
# --resume repairs anything, that each final name the killed run left is byte for byte
# the uninterrupted run's file (so none is partial) and that a manifest, if there is
# one, is whole JSON.
set -euo pipefail
aeoss=$1 source=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
flight=$source/flightpaths/missile-complex-fly-in.toml
frames=1-40

"$aeoss" render "$flight" --frames $frames --threads 1 --out "$scratch/whole" --quiet
"$aeoss" render "$flight" --frames $frames --threads 1 --out "$scratch/killed" --quiet &
pid=$!
# Kill once some frames, but not all, are there.
for _ in $(seq 1 400); do
  n=$( (find "$scratch/killed" -name 'frame_*.png' 2>/dev/null || true) | wc -l)
  [ "$n" -ge 8 ] && break
  sleep 0.01
done
if ! kill -9 "$pid" 2>/dev/null; then
  echo "FAIL: the run had ended before the kill (the test needs a slower run)"; exit 1
fi
status=0
wait "$pid" 2>/dev/null || status=$?
if [ "$status" -ne 137 ]; then
  echo "FAIL: the killed run exited with $status, not by SIGKILL (137)"; exit 1
fi
done_before=$(find "$scratch/killed" -name 'frame_*.png' | wc -l)
echo "killed with $done_before of 40 frames written"
if [ "$done_before" -ge 40 ]; then
  echo "FAIL: every frame was written before the kill: it did not land mid-run"; exit 1
fi
# Before any repair: every final name is a whole file, the uninterrupted run's.
for f in "$scratch/killed/missile-complex-fly-in"/frame_*.png; do
  [ -e "$f" ] || continue
  cmp -s "$f" "$scratch/whole/missile-complex-fly-in/$(basename "$f")" ||
    { echo "FAIL: $(basename "$f") after the kill is not the whole frame"; exit 1; }
done
manifest=$scratch/killed/missile-complex-fly-in/manifest.json
if [ -e "$manifest" ] && ! python3 -m json.tool "$manifest" >/dev/null 2>&1; then
  echo "FAIL: manifest.json after the kill is not whole JSON"; exit 1
fi
"$aeoss" render "$flight" --frames $frames --threads 2 --out "$scratch/killed" --resume --quiet
for f in "$scratch/whole/missile-complex-fly-in"/frame_*.png; do
  cmp "$f" "$scratch/killed/missile-complex-fly-in/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs"; exit 1; }
done
echo "resumed run matches the uninterrupted one"
