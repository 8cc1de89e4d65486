#!/usr/bin/env bash
# A minimal local "batch system": run the job script in the background, detached,
# and print a job id (its PID) as a real submit command would.
set -euo pipefail
jobscript="${@: -1}"
mkdir -p .snakemake/local-cluster
log=".snakemake/local-cluster/$(basename "$jobscript").out"
nohup bash "$jobscript" >"$log" 2>&1 </dev/null &
echo "$!"
