#!/usr/bin/env bash
# Resident memory of one `aeoss render` over 20 000 frames: the tiny scene's fly-in
# (tests/cases/tiny) stretched to 20 s at 1000 frames/s, 160×120, PNG, 2 threads.
# Samples VmRSS (and the frames on disk) every 0.5 s; prints the samples nearest to
# 1 000, 2 000, 5 000, 10 000, 15 000 and 20 000 frames, and VmHWM (the peak) at the end.
# Usage: bench/rss_over_frames.sh [AEOSS]   (default build/src/app/aeoss)
set -euo pipefail
source=$(cd "$(dirname "$0")/.." && pwd)
aeoss=${1:-$source/build/src/app/aeoss}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp "$source/tests/cases/tiny/scene.toml" "$scratch/"
sed -e 's/^fps = 3$/fps = 1000/' -e 's/^duration = 2.0$/duration = 20.0/' -e 's/^time = 2.0$/time = 20.0/' \
  "$source/tests/cases/tiny/fly-in.toml" >"$scratch/long.toml"
grep -q '^fps = 1000$' "$scratch/long.toml" && grep -q '^duration = 20.0$' "$scratch/long.toml" ||
  { echo "rss_over_frames: the tiny fly-in changed; update the edits" >&2; exit 1; }
"$aeoss" render "$scratch/long.toml" --out "$scratch/out" --threads 2 --quiet &
pid=$!
: >"$scratch/samples"
hwm=0
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  h=$(awk '/^VmHWM/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  [ -n "$h" ] && hwm=$h
  frames=$( (find "$scratch/out" -name 'frame_*.png' 2>/dev/null || true) | wc -l)
  [ -n "$rss" ] && echo "$frames $rss" >>"$scratch/samples"
  sleep 0.5
done
wait "$pid"
echo "frames  VmRSS (KiB)"
for want in 1000 2000 5000 10000 15000 20000; do
  awk -v w="$want" 'BEGIN { best = -1 } { d = $1 - w; if (d < 0) d = -d; if (best < 0 || d < best) { best = d; line = $0 } } END { print line }' "$scratch/samples"
done
echo "peak (VmHWM) $hwm KiB over $(find "$scratch/out" -name 'frame_*.png' | wc -l) frames"
