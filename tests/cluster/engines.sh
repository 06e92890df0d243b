#!/usr/bin/env bash
# `compare --plan` under the two engines a researcher would use, for real: GNU parallel, and a
# one-node Slurm cluster (munged, slurmctld, slurmd) started here as root with a generated
# slurm.conf under a temporary folder, running docs/slurm.sbatch as an array job. Each engine's
# gathered summary must equal the one a local `compare` of the same request writes. The daemons
# this script started are stopped on exit, whatever happens.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-$PWD/target/release/maddpg-e}
T=$(mktemp -d /tmp/maddpg-e-engines.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$T"
}
trap cleanup EXIT
export RAYON_NUM_THREADS=1
export PATH=$PATH:/usr/sbin:/sbin
REQ=(--preset touch --experiment fixed1 --episodes 120 --seeds 1,2 --algos maddpg-e,maddpg
     --set train.batch_size=32 --set train.learning_starts=64 --set train.update_every=10)
passed=0; failed=0
check() { # name, dir
  if cmp -s "$T/local/summary.csv" "$2/summary.csv"; then
    echo "ok: $1 gives the local summary"; passed=$((passed + 1))
  else
    echo "FAIL: $1's summary differs from the local one"; diff "$T/local/summary.csv" "$2/summary.csv" || true
    failed=$((failed + 1))
  fi
}

"$BIN" compare "${REQ[@]}" --jobs 2 --out "$T/local" > /dev/null 2>&1

# GNU parallel: one plan line per job.
"$BIN" compare "${REQ[@]}" --plan --out "$T/parallel" > "$T/parallel.txt"
parallel --will-cite -j 2 < "$T/parallel.txt" > /dev/null
"$BIN" compare --gather "$T/parallel" > /dev/null 2>&1
check "GNU parallel" "$T/parallel"

# Slurm: a one-node cluster on this machine.
host=$(hostname -s)
mkdir -p "$T/slurm/state" "$T/slurm/spool" "$T/munge"
chmod 700 "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged --force --key-file="$T/munge/munge.key" --socket="$T/munge/munge.sock" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" --seed-file="$T/munge/munge.seed"
pids+=("$(cat "$T/munge/munged.pid")")
cat > "$T/slurm/slurm.conf" <<CONF
ClusterName=maddpg-e-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.sock
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$T/slurm/state
SlurmdSpoolDir=$T/slurm/spool
SlurmctldPidFile=$T/slurm/slurmctld.pid
SlurmdPidFile=$T/slurm/slurmd.pid
SlurmctldLogFile=$T/slurm/slurmctld.log
SlurmdLogFile=$T/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=4096 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm/slurm.conf
slurmctld -D -f "$SLURM_CONF" > /dev/null 2>&1 & pids+=($!)
slurmd -D -f "$SLURM_CONF" > /dev/null 2>&1 & pids+=($!)
for _ in $(seq 120); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.5
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || {
  echo "FAIL: the Slurm node did not come up"; tail -5 "$T/slurm/slurmctld.log" "$T/slurm/slurmd.log" || true; exit 1; }
"$BIN" compare "${REQ[@]}" --plan --out "$T/slurmruns" > "$T/slurm.txt"
n=$(wc -l < "$T/slurm.txt")
sbatch --wait --quiet --array=1-"$n" --mem=500M --chdir="$T/slurm" docs/slurm.sbatch "$T/slurm.txt"
"$BIN" compare --gather "$T/slurmruns" > /dev/null 2>&1
check "Slurm array job ($n tasks)" "$T/slurmruns"

echo "cluster engines: $passed passed, $failed failed"
[ "$failed" = 0 ]
