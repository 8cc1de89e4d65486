# Out-of-process execution on one machine through snakemake-executor-plugin-cluster-generic:
# every job is handed to submit.sh, which starts it as a separate background process,
# exactly as a batch system would.  Used by the test suite; stacks on profiles/default.
executor: cluster-generic
cluster-generic-submit-cmd: "workflow/profiles/local-cluster/submit.sh"
jobs: 4
latency-wait: 10
max-status-checks-per-second: 10
seconds-between-status-checks: 1
