# Workflow profile of stickslip.  Snakemake applies it to every run of this workflow
# by itself (it looks for profiles/default/ next to the Snakefile); a compute profile
# given with --profile (workflow/profiles/slurm, your own) stacks on it.  Only
# workflow settings live here: a key set here wins over the same key of a --profile,
# so compute settings (executor, jobs, latency-wait, resources) belong in those.
cores: all
retries: 1
rerun-incomplete: true
# no printshellcmds: every job is one long command (`python -m stickslip.workflow.job
# RULE ...`); `snakemake -p` shows them, to rerun one by hand
show-failed-logs: true
