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
# CPUs per job follow each rule's `threads` (the config's `threads` for the chunks),
# which the plugin passes as --cpus-per-task; set cpus_per_task only to override.
default-resources:
  slurm_partition: ""        # set your partition, or leave empty for the default
  runtime: 30                # minutes
  mem_mb: 2000
set-resources:
  sweep_chunk:
    runtime: 60
  reduce_sweep:
    mem_mb: 8000
  reduce_locus:
    mem_mb: 8000
