# SLURM via snakemake-executor-plugin-slurm (pip install 'stickslip[cluster]').
#   snakemake --profile workflow/profiles/slurm
# Each chunk is one SLURM job; `chunk_size` in config/config.yaml is the batching
# knob (bigger chunks, fewer jobs), so no group jobs are needed.
executor: slurm
jobs: 200
retries: 2
rerun-incomplete: true
latency-wait: 60
printshellcmds: true
show-failed-logs: true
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
