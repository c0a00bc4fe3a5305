#!/usr/bin/env bash
# A render killed part-way (SIGKILL: no clean-up of any kind), then resumed with
# --resume, gives the same frames as an uninterrupted run; no final name is ever a
# partial file.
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
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
done_before=$(find "$scratch/killed" -name 'frame_*.png' | wc -l)
echo "killed with $done_before of 40 frames written"
[ "$done_before" -lt 40 ] || echo "note: the run finished before it was killed"
"$aeoss" render "$flight" --frames $frames --threads 2 --out "$scratch/killed" --resume --quiet
for f in "$scratch/whole/missile-complex-fly-in"/frame_*.png; do
  cmp "$f" "$scratch/killed/missile-complex-fly-in/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs"; exit 1; }
done
echo "resumed run matches the uninterrupted one"
