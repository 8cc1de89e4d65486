# Local execution: all cores, one retry of a failed job, incomplete outputs redone.
cores: all
retries: 1
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
latency-wait: 5
