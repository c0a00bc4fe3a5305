#!/usr/bin/env bash
# SIGINT and SIGTERM part-way through a render: exit 130 / 143, "interrupted after N
# of M frames", no temporary file left, a manifest listing exactly the complete
# frames (each valid); then --resume (after planting a stale temporary of a dead
# process) gives the uninterrupted run's frames byte for byte and its manifest apart
# from the per-run fields (faces, timings_ms, crosscheck).
set -euo pipefail
set -m  # job control: a background job does not start with SIGINT ignored
aeoss=$1 source=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
flight=$source/flightpaths/missile-complex-fly-in.toml
seq=missile-complex-fly-in
frames=1-60

"$aeoss" render "$flight" --frames $frames --threads 2 --out "$scratch/whole" --quiet

strip() {  # a manifest without per-run fields and header paths
  /usr/bin/python3 - "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for f in m["frames"]:
    for k in ("faces", "timings_ms", "crosscheck"):
        f.pop(k, None)
print(json.dumps(m, sort_keys=True))
PY
}

for sig in INT TERM; do
  expected=$([ $sig = INT ] && echo 130 || echo 143)
  out=$scratch/$sig
  "$aeoss" render "$flight" --frames $frames --threads 2 --out "$out" --quiet 2>"$scratch/stderr" &
  pid=$!
  for _ in $(seq 1 1000); do
    n=$( (find "$out" -name 'frame_*.png' 2>/dev/null || true) | wc -l)
    [ "$n" -ge 6 ] && break
    sleep 0.005
  done
  kill -$sig "$pid"
  set +e; wait "$pid"; code=$?; set -e
  message=$(cat "$scratch/stderr")
  present=$(find "$out/$seq" -name 'frame_*.png' | wc -l)
  [ "$code" -eq "$expected" ] || { echo "FAIL SIG$sig: exit $code, expected $expected ($message)"; exit 1; }
  [ "$message" = "aeoss: interrupted after $present of 60 frames" ] ||
    { echo "FAIL SIG$sig: message \"$message\" with $present frames present"; exit 1; }
  [ "$present" -lt 60 ] || { echo "FAIL SIG$sig: the run was not interrupted"; exit 1; }
  leftovers=$(find "$out" -name '.*' | wc -l)
  [ "$leftovers" -eq 0 ] || { echo "FAIL SIG$sig: temporary files left: $(find "$out" -name '.*')"; exit 1; }
  listed=$(/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(m['frames_present'], len(m['frames']))" "$out/$seq/manifest.json")
  [ "$listed" = "$present $present" ] || { echo "FAIL SIG$sig: manifest lists $listed, $present present"; exit 1; }
  for f in "$out/$seq"/frame_*.png; do
    cmp -s "$f" "$scratch/whole/$seq/$(basename "$f")" || { echo "FAIL SIG$sig: $(basename "$f") differs"; exit 1; }
  done
  echo "ok   SIG$sig: exit $code, $message"

  # A stale temporary of a process that is gone (pid above pid_max), and a hidden file
  # of the user's that only looks similar: --resume removes the first only.
  stale="$out/$seq/.frame_0003.4194304-0.tmp.png"
  echo partial >"$stale"
  echo mine >"$out/$seq/.frame_0003.notes"
  "$aeoss" render "$flight" --frames $frames --threads 2 --out "$out" --resume --quiet
  [ ! -e "$stale" ] || { echo "FAIL SIG$sig: --resume kept the stale temporary"; exit 1; }
  [ -e "$out/$seq/.frame_0003.notes" ] || { echo "FAIL SIG$sig: --resume removed a user's file"; exit 1; }
  rm "$out/$seq/.frame_0003.notes"
  for f in "$scratch/whole/$seq"/frame_*.png; do
    cmp -s "$f" "$out/$seq/$(basename "$f")" || { echo "FAIL SIG$sig: resumed $(basename "$f") differs"; exit 1; }
  done
  [ "$(strip "$out/$seq/manifest.json")" = "$(strip "$scratch/whole/$seq/manifest.json")" ] ||
    { echo "FAIL SIG$sig: the resumed manifest differs from the uninterrupted one"; exit 1; }
  echo "ok   SIG$sig: resumed run matches the uninterrupted one (frames and manifest)"
done
