#!/usr/bin/env bash
# Start a single-node SLURM cluster on this machine from Debian's packages, for
# tests/cluster/test_slurm.py (stop it with tests/cluster/stop-slurm.sh).
#
# Installs slurm-wlm and munge with apt-get when missing (root, or sudo without a
# password), writes /etc/slurm/slurm.conf for this host (node = `hostname -s`, its
# CPUs and memory from `slurmd -C`; no cgroups, no accounting: the workflow profile
# uses `squeue` for job status) and starts munged, slurmctld and slurmd directly (no
# systemd needed).  Exits 0 once the node is idle, non-zero with the reason otherwise.
# An existing SLURM that answers `sinfo` is used as it is; an existing slurm.conf not
# written by this script is never overwritten.
set -euo pipefail

MARK="# written by stickslip tests/cluster/start-slurm.sh"
CONF=/etc/slurm/slurm.conf
die() { echo "start-slurm: $*" >&2; exit 1; }

if command -v sinfo >/dev/null && sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    echo "start-slurm: a SLURM cluster is already running; using it"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null && sudo -n true 2>/dev/null \
        || die "needs root (or password-less sudo) to install and start SLURM"
    SUDO="sudo -n"
fi

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    command -v apt-get >/dev/null || die "slurm-wlm and munge are missing and there is no apt-get"
    echo "start-slurm: installing slurm-wlm and munge (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get install -y -qq slurm-wlm munge >/dev/null 2>&1 \
        || { $SUDO apt-get update -qq >/dev/null && \
             $SUDO apt-get install -y -qq slurm-wlm munge >/dev/null; } \
        || die "apt-get install slurm-wlm munge failed"
fi

if [ -e "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this script; not touching it"
fi

HOST=$(hostname -s)
NODE=$(slurmd -C 2>/dev/null | head -1)  # NodeName=... CPUs=... RealMemory=...
case "$NODE" in NodeName=*) ;; *) die "slurmd -C did not describe this node" ;; esac
MEM=$(awk '/^Mem:/ {print int($2 * 0.9)}' <(free -m))   # below what the OS reports
NODE=$(echo "$NODE" | sed -E "s/^NodeName=[^ ]+/NodeName=$HOST/; s/RealMemory=[0-9]+/RealMemory=$MEM/")

$SUDO mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
$SUDO chown slurm:slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
$SUDO chown munge:munge /run/munge
$SUDO tee "$CONF" >/dev/null <<CONF
$MARK
ClusterName=stickslip
SlurmctldHost=$HOST
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
SchedulerType=sched/backfill
MinJobAge=300
KillWait=5
$NODE State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF

# stale pid files (slurmctld leaves its own behind) would stop the daemons starting
for f in /run/slurmctld.pid /run/slurmd.pid; do
    if [ -f "$f" ] && ! kill -0 "$(cat "$f")" 2>/dev/null; then $SUDO rm -f "$f"; fi
done
pgrep -u munge -x munged >/dev/null || $SUDO runuser -u munge -- /usr/sbin/munged \
    || die "munged did not start"
[ -f /run/slurmctld.pid ] || $SUDO slurmctld || die "slurmctld did not start (see /var/log/slurm)"
[ -f /run/slurmd.pid ] || $SUDO slurmd || die "slurmd did not start (see /var/log/slurm)"

for _ in $(seq 1 60); do   # ~1.6 s from cold on a 2-core machine
    if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed)'; then
        echo "start-slurm: node $HOST idle ($(sinfo -h -o '%c CPUs, %m MB'))"
        exit 0
    fi
    sleep 0.5
done
die "the node did not become idle within 30 s: $(sinfo -h -o '%T %E' 2>&1)"
