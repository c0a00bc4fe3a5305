#!/usr/bin/env bash
# The Slurm script's chunk commands, run locally one after the other (in reverse order,
# as an array may finish), then its assembly: the frames must be byte-identical to one
# run, and the manifest must list every frame.
set -euo pipefail
aeoss=$1 source=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
flight=$source/tests/cases/tiny/fly-in.toml
export AEOSS=$aeoss

"$aeoss" render "$flight" --out "$scratch/single" --quiet
mapfile -t commands < <("$source/scripts/slurm-render.sh" commands "$flight" 4 -- --out "$scratch/farm")
[ ${#commands[@]} -eq 3 ] || { echo "FAIL: expected 2 chunks and the assembly, got ${#commands[@]} commands"; exit 1; }
bash -c "${commands[1]}"
bash -c "${commands[0]}"
[ "$(ls "$scratch/farm/fly-in"/frame_*.png | wc -l)" -eq 6 ] || { echo "FAIL: chunks did not write 6 frames"; exit 1; }
bash -c "${commands[2]}"
for f in "$scratch/single/fly-in"/frame_*.png; do
  cmp "$f" "$scratch/farm/fly-in/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs"; exit 1; }
done
count=$(grep -c '"file": "frame_' "$scratch/farm/fly-in/manifest.json")
[ "$count" -eq 6 ] || { echo "FAIL: the manifest lists $count frames"; exit 1; }
echo "chunked render matches the single run"
