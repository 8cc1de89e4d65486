#!/usr/bin/env bash
# Stop the SLURM started by tests/cluster/start-slurm.sh: the three daemons by the
# PIDs in their pid files (nothing else), then remove the stale pid files.
set -uo pipefail
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo -n"
if [ -f /etc/slurm/slurm.conf ] && ! grep -qF "written by stickslip" /etc/slurm/slurm.conf; then
    echo "stop-slurm: this SLURM was not started by start-slurm.sh; leaving it running"
    exit 0
fi
for f in /run/slurmd.pid /run/slurmctld.pid /run/munge/munged.pid; do
    if [ -f "$f" ]; then
        pid=$(cat "$f")
        if kill -0 "$pid" 2>/dev/null; then
            $SUDO kill "$pid"
            for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        fi
        $SUDO rm -f "$f"
    fi
done
echo "stop-slurm: stopped"
