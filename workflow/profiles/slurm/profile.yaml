# SLURM via snakemake-executor-plugin-slurm (pip install 'stickslip[cluster]'):
#   snakemake --profile workflow/profiles/slurm
# It stacks on the workflow profile profiles/default (retries, rerun-incomplete).
# Each chunk is one SLURM job; `chunk_size` in config/config.yaml is the batching
# knob (bigger chunks, fewer jobs), so no group jobs are needed.  Tested against a
# real single-node SLURM 22.05 (Debian 12) by tests/cluster.
executor: slurm
jobs: 200
latency-wait: 60
# squeue answers without SLURM accounting; sacct needs slurmdbd (and, without it,
# a cancelled job is never reported and the run waits for ever).  Drop this line to
# use sacct where accounting is set up.
slurm-status-command: squeue
default-resources:
  slurm_partition: ""        # set your partition, or leave empty for the default
  runtime: 30                # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  sweep_chunk:
    runtime: 60
    mem_mb: 2000
    cpus_per_task: 2         # keep equal to `threads` in the config
  reduce_sweep:
    runtime: 30
    mem_mb: 8000
    cpus_per_task: 2
  reduce_locus:
    runtime: 30
    mem_mb: 8000
    cpus_per_task: 2
