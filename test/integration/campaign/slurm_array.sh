#!/usr/bin/env bash
# CMP-13 through Slurm: a one-node Slurm (munged, slurmctld, slurmd on 127.0.0.1, configured in
# a scratch folder, ports 16817/16818) runs sim/campaigns/campaign.sbatch as a 2-task array;
# the merged shards must equal the one-process run byte for byte. Needs root (the daemons run
# as root) and Debian's slurmctld, slurmd, slurm-client, munge; skipped (77) without them.
# Usage: slurm_array.sh SPINHOLD SOURCE_DIR WORK_DIR
set -euo pipefail
spinhold=$1; src=$2; work=$3
for b in munged slurmctld slurmd sbatch; do
  command -v "$b" >/dev/null || { echo "slurm_array: SKIPPED: $b not installed"; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "slurm_array: SKIPPED: needs root for the daemons"; exit 77; }
[ -r /etc/munge/munge.key ] || { echo "slurm_array: SKIPPED: no /etc/munge/munge.key"; exit 77; }
rm -rf "$work"; mkdir -p "$work"/{spool,state,log}
work=$(cd "$work" && pwd)
host=$(hostname -s)
conf=$work/slurm.conf
cat > "$conf" <<CONF
ClusterName=spinhold-ci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
ReturnToService=2
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmdSpoolDir=$work/spool
StateSaveLocation=$work/state
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmUser=root
SlurmdUser=root
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
stop() {
  for p in slurmd slurmctld munged; do
    [ -s "$work/$p.pid" ] && kill "$(cat "$work/$p.pid")" 2>/dev/null || true
  done
}
trap stop EXIT
munged --socket="$work/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/log/munged.log" --seed-file="$work/munge.seed" --force  # root-run daemon, key owned by munge
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 1 30); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %t | grep -q idle || { cat "$work"/log/*.log >&2; echo "slurm_array: FAIL: node not idle"; exit 1; }

robust=$src/sim/campaigns/robust.toml
export SPINHOLD_CAMPAIGN_ARGS="--runs 8"
sbatch --wait --array=0-1 --cpus-per-task=1 --output="$work/task-%a.log" \
  "$src/sim/campaigns/campaign.sbatch" "$robust" "$work/out" "$spinhold" >/dev/null
"$spinhold" campaign merge "$work/out/shard-0" "$work/out/shard-1" --no-plots --out "$work/merged" >/dev/null
"$spinhold" campaign "$robust" --runs 8 --jobs 2 --no-plots --out "$work/one" >/dev/null 2>&1
for f in runs.csv runs.jsonl summary.json campaign.json; do
  cmp "$work/one/$f" "$work/merged/$f" || { echo "slurm_array: FAIL: $f differs"; exit 1; }
done
echo "slurm_array: sbatch --array 2 tasks, merged = one process, byte for byte"
