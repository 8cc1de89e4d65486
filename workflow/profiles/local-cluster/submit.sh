#!/usr/bin/env bash
# A minimal local "batch system": run the job script in the background, detached,
# and print a job id (its PID) as a real submit command would.
set -euo pipefail
jobscript="${@: -1}"
# STICKSLIP_SUBMIT_LOG_DIR: where the job logs go (the tests give each run a fresh one)
log_dir="${STICKSLIP_SUBMIT_LOG_DIR:-.snakemake/local-cluster}"
mkdir -p "$log_dir"
log="$log_dir/$(basename "$jobscript").out"
nohup bash "$jobscript" >"$log" 2>&1 </dev/null &
echo "$!"
