#!/usr/bin/env bash
# Brings up a one-node Slurm on this machine (Debian's slurm-wlm and munge: munged,
# slurmctld and slurmd on localhost, as root), runs a quick study through
# `sbatch --wait studies/slurm/sweep.sbatch` with 3 tasks (rank 0 and two workers), checks
# that every run is done, and stops the daemons it started. Not part of ctest: it needs
# root and installs a slurm.conf.
#
#   apt-get install -y slurm-wlm munge     (once)
#   tests/slurm/one_node_slurm.sh [STUDY.json]      from the repository root, after the build
set -euo pipefail
cd "$(dirname "$0")/../.."
repo=$(pwd)
study=${1:-$repo/tests/slurm/slurm-quick.json}
sweep=${SWEEP:-$repo/build/sweep}
[ "$(id -u)" = 0 ] || { echo "error: run as root (it starts munged, slurmctld, slurmd)" >&2; exit 2; }
for tool in munged slurmctld slurmd sbatch; do
  command -v "$tool" >/dev/null || { echo "error: $tool missing: apt-get install -y slurm-wlm munge" >&2; exit 2; }
done
[ -x "$sweep" ] || { echo "error: $sweep missing: build first" >&2; exit 2; }

work=$(mktemp -d /tmp/sweep-slurm-XXXXXX)
host=$(hostname -s)
# Three tasks (rank 0 and two workers) on a 2-core machine: the node is declared with at
# least 4 CPUs (config_overrides lets slurmd accept that), and the tasks share cores.
cpus=$(( $(nproc) < 4 ? 4 : $(nproc) ))
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do while kill -0 "$pid" 2>/dev/null; do sleep 0.2; done; done
}
trap cleanup EXIT

# munge: a key, and munged in the foreground (our child, so we can stop it by its pid).
mkdir -p /etc/munge /var/log/munge /var/lib/munge /run/munge
[ -s /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
chown -R munge:munge /etc/munge /var/log/munge /var/lib/munge /run/munge
chmod 0400 /etc/munge/munge.key
runuser -u munge -- munged --foreground --force > "$work/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.2; done
munge -n | unmunge >/dev/null

# One node, one partition; no cgroups (containers), no accounting.
mkdir -p /etc/slurm "$work/ctld" "$work/slurmd"
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=sweep-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/ctld
SlurmdSpoolDir=$work/slurmd
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmdParameters=config_overrides
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
KillWait=30
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE
CONF
slurmctld -D -i > "$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D > "$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -q -E '^(idle|mixed)' && break
  sleep 0.3
done
sinfo

# The study through the example script: 3 tasks (rank 0 + 2 workers) on this node's cores.
cd "$work"
echo "sbatch --wait $repo/studies/slurm/sweep.sbatch $study $work/slurm.db"
set +e
SWEEP=$sweep sbatch --wait --nodes=1 --ntasks-per-node=3 --cpus-per-task=1 \
  --time=10 --output="$work/sweep-%j.out" \
  "$repo/studies/slurm/sweep.sbatch" "$study" "$work/slurm.db"
code=$?
set -e
cat "$work"/sweep-*.out
echo "sbatch exit code: $code"
"$sweep" status --db "$work/slurm.db"
[ "$code" = 0 ] || { tail -20 "$work/slurmctld.log" "$work/slurmd.log"; exit 1; }
left=$("$sweep" query --csv --db "$work/slurm.db" "SELECT COUNT(*) FROM runs WHERE status <> 'done'" | tail -1)
[ "$left" = 0 ] || { echo "error: $left runs not done" >&2; exit 1; }
echo "one-node Slurm: study done through sbatch --wait"
