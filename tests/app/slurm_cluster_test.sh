#!/usr/bin/env bash
# A real one-node Slurm on localhost: munged, slurmctld and slurmd (Debian's packages)
# started with every file, socket and port of their own under a temporary folder;
# `scripts/slurm-render.sh submit` sends the tiny fly-in (6 frames) as an array of 3
# tasks of 2 frames plus the assembly job; the test waits for them and compares the
# frames byte for byte, and the manifest byte for byte apart from the documented per-run
# fields (faces, timings_ms, crosscheck), with one single run into the same folder name.
#
# Exit 0: identical. Exit 1: a failure (including a missing Slurm or munge program:
# scripts/install-deps.sh installs them). Exit 77, which ctest reports as Skipped: the
# machine would not let the daemons run; the reason and the daemons' logs are printed.
set -euo pipefail
aeoss=$1 source=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
for p in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$p" >/dev/null || fail "$p is not installed (scripts/install-deps.sh: munge slurmctld slurmd slurm-client)"
done

# A short path: Unix socket names are limited to 108 bytes.
scratch=$(mktemp -d /tmp/aeoss-slurm.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
  rm -rf "$scratch"
}
trap cleanup EXIT
logs() {
  for f in "$scratch"/log/*; do echo "--- $f" >&2; tail -n 15 "$f" >&2 || true; done
}
skip() { echo "SKIP: $* (the machine does not let a Slurm run here)" >&2; logs; exit 77; }

user=$(id -un)
host=$(hostname -s)
mkdir -p "$scratch"/{key,munge,state,spool,log,run,jobs}
chmod 700 "$scratch/key"
chmod 755 "$scratch" "$scratch/munge"
head -c 1024 /dev/urandom >"$scratch/key/munge.key"
chmod 400 "$scratch/key/munge.key"
socket=$scratch/munge/socket
munged --foreground --force --socket="$socket" --key-file="$scratch/key/munge.key" \
  --pid-file="$scratch/run/munged.pid" --log-file="$scratch/log/munged.log" \
  --seed-file="$scratch/key/seed" >"$scratch/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do [ -S "$socket" ] && break; sleep 0.05; done
[ -S "$socket" ] || skip "munged did not start"

free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctld_port=$(free_port) slurmd_port=$(free_port)
node=$(slurmd -C | head -n1 | sed "s/^NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/")
export SLURM_CONF=$scratch/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=aeoss-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/run/slurmctld.pid
SlurmdPidFile=$scratch/run/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=600
$node
PartitionName=aeoss Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -i -f "$SLURM_CONF" >"$scratch/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$scratch/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 1 150); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then up=1; break; fi
  kill -0 "${pids[1]}" 2>/dev/null || skip "slurmctld exited"
  kill -0 "${pids[2]}" 2>/dev/null || skip "slurmd exited"
  sleep 0.2
done
[ "$up" = 1 ] || skip "the node did not become idle within 30 s ($(sinfo -h -o '%T %E' 2>&1))"

flight=$source/tests/cases/tiny/fly-in.toml
cd "$scratch/jobs"
# The single run, into the same folder name the cluster writes to (the manifest holds it).
"$aeoss" render "$flight" --out "$scratch/out" --quiet
mv "$scratch/out" "$scratch/single"

export AEOSS=$aeoss
export SBATCH_OPTIONS="--output=$scratch/jobs/%x-%A_%a.out --chdir=$scratch/jobs"
started=$(date +%s)
assembly=$("$source/scripts/slurm-render.sh" submit "$flight" 2 -- --out "$scratch/out")
assembly=${assembly%%;*}
array=$(squeue -h -o '%F %j' | awk '$2 == "aeoss-chunks" { print $1; exit }')
[ -n "$array" ] || fail "no job array aeoss-chunks in the queue"
while squeue -h -j "$assembly,$array" 2>/dev/null | grep -q .; do
  [ $(($(date +%s) - started)) -lt 240 ] || { logs; fail "the jobs did not finish within 240 s"; }
  sleep 0.5
done
tasks=$(scontrol show job "$array" -o | grep -c "ArrayJobId=$array " || true)
[ "$tasks" -ge 3 ] || fail "expected an array of 3 tasks, scontrol lists $tasks"
states=$(scontrol show job "$array" -o | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort | uniq -c | tr -s ' ')
final=$(scontrol show job "$assembly" -o | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
echo "array $array: $tasks tasks,$states; assembly $assembly: $final; $(($(date +%s) - started)) s"
[ "$final" = COMPLETED ] || { cat "$scratch"/jobs/*.out >&2 || true; logs; fail "the assembly job ended $final"; }
[ "$(echo "$states" | tr -d ' 0-9')" = COMPLETED ] || { cat "$scratch"/jobs/*.out >&2 || true; fail "array tasks ended:$states"; }

seq=fly-in
diff <(cd "$scratch/single/$seq" && ls -A) <(cd "$scratch/out/$seq" && ls -A) >&2 ||
  fail "the cluster's folder holds other files than the single run's"
for f in "$scratch/single/$seq"/frame_*.png; do
  cmp "$f" "$scratch/out/$seq/$(basename "$f")" || fail "$(basename "$f") differs"
done
strip() {  # the manifest's bytes without the per-run fields of each record
  /usr/bin/python3 - "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for f in m["frames"]:
    for k in ("faces", "timings_ms", "crosscheck"):
        f.pop(k, None)
sys.stdout.write(json.dumps(m, indent=2))
PY
}
cmp <(strip "$scratch/single/$seq/manifest.json") <(strip "$scratch/out/$seq/manifest.json") ||
  fail "the manifests differ beyond the per-run fields"
# Every frame came from an array task: the assembly (`--resume`) renders only missing or
# broken frames, and only the frames a run renders carry timings in its manifest.
rendered_by_assembly=$(/usr/bin/python3 -c 'import json, sys; print(sum("timings_ms" in f for f in json.load(open(sys.argv[1]))["frames"]))' "$scratch/out/$seq/manifest.json")
[ "$rendered_by_assembly" -eq 0 ] || fail "the assembly rendered $rendered_by_assembly frames the array should have"
frames=$(ls "$scratch/out/$seq"/frame_*.png | wc -l)
[ "$frames" -eq 6 ] || fail "$frames frames, expected 6"
echo "Slurm array of $tasks tasks + assembly: $frames frames and the manifest equal the single run's"
