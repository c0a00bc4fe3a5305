#!/usr/bin/env bash
# SIGINT and SIGTERM part-way through a batch run — `render`, then `sensor` on a tape
# (both through FrameBatch): exit 130 / 143, "interrupted after N of M frames", no
# temporary file left, a manifest listing exactly the complete frames (each valid);
# then --resume (after planting a stale temporary of a dead process) gives the
# uninterrupted run's frames byte for byte and its manifest apart from the per-run
# fields (faces, timings_ms, crosscheck).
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

# interrupted VERB_NAME OUT_ROOT SEQ_DIR_NAME WHOLE_DIR -- COMMAND...: the checks above
# for one verb's run, interrupted by each signal and then resumed.
interrupted() {
  local verb=$1 root=$2 dir=$3 whole=$4
  shift 5
  for sig in INT TERM; do
    expected=$([ $sig = INT ] && echo 130 || echo 143)
    out=$root/$sig
    "$@" --out "$out" --quiet 2>"$scratch/stderr" &
    pid=$!
    for _ in $(seq 1 1000); do
      n=$( (find "$out" -name 'frame_*.png' 2>/dev/null || true) | wc -l)
      [ "$n" -ge 6 ] && break
      sleep 0.005
    done
    kill -$sig "$pid"
    set +e; wait "$pid"; code=$?; set -e
    message=$(cat "$scratch/stderr")
    present=$(find "$out/$dir" -name 'frame_*.png' | wc -l)
    [ "$code" -eq "$expected" ] || { echo "FAIL $verb SIG$sig: exit $code, expected $expected ($message)"; exit 1; }
    [ "$message" = "aeoss: interrupted after $present of 60 frames" ] ||
      { echo "FAIL $verb SIG$sig: message \"$message\" with $present frames present"; exit 1; }
    [ "$present" -lt 60 ] || { echo "FAIL $verb SIG$sig: the run was not interrupted"; exit 1; }
    leftovers=$(find "$out" -name '.*' | wc -l)
    [ "$leftovers" -eq 0 ] || { echo "FAIL $verb SIG$sig: temporary files left: $(find "$out" -name '.*')"; exit 1; }
    listed=$(/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(m['frames_present'], len(m['frames']))" "$out/$dir/manifest.json")
    [ "$listed" = "$present $present" ] || { echo "FAIL $verb SIG$sig: manifest lists $listed, $present present"; exit 1; }
    for f in "$out/$dir"/frame_*.png; do
      cmp -s "$f" "$whole/$(basename "$f")" || { echo "FAIL $verb SIG$sig: $(basename "$f") differs"; exit 1; }
    done
    echo "ok   $verb SIG$sig: exit $code, $message"

    # A stale temporary of a process that is gone (pid above pid_max), and a hidden file
    # of the user's that only looks similar: --resume removes the first only.
    stale="$out/$dir/.frame_0003.4194304-0.tmp.png"
    echo partial >"$stale"
    echo mine >"$out/$dir/.frame_0003.notes"
    "$@" --out "$out" --resume --quiet
    [ ! -e "$stale" ] || { echo "FAIL $verb SIG$sig: --resume kept the stale temporary"; exit 1; }
    [ -e "$out/$dir/.frame_0003.notes" ] || { echo "FAIL $verb SIG$sig: --resume removed a user's file"; exit 1; }
    rm "$out/$dir/.frame_0003.notes"
    for f in "$whole"/frame_*.png; do
      cmp -s "$f" "$out/$dir/$(basename "$f")" || { echo "FAIL $verb SIG$sig: resumed $(basename "$f") differs"; exit 1; }
    done
    [ "$(strip "$out/$dir/manifest.json")" = "$(strip "$whole/manifest.json")" ] ||
      { echo "FAIL $verb SIG$sig: the resumed manifest differs from the uninterrupted one"; exit 1; }
    echo "ok   $verb SIG$sig: resumed run matches the uninterrupted one (frames and manifest)"
  done
}

interrupted render "$scratch/render" $seq "$scratch/whole/$seq" -- \
  "$aeoss" render "$flight" --frames $frames --threads 2

# sensor: Frame 4 again from the tape of the same 60 frames.
"$aeoss" render "$flight" --frames $frames --threads 2 --tape --out "$scratch/taped" --quiet
tape=$scratch/taped/$seq/tape
"$aeoss" sensor "$tape" --preset flir --threads 2 --out "$scratch/sensor-whole" --quiet
interrupted sensor "$scratch/sensor" $seq-flir "$scratch/sensor-whole/$seq-flir" -- \
  "$aeoss" sensor "$tape" --preset flir --threads 2
