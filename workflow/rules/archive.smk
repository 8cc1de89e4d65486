# `make archive`: one file with every scene's datasets, tables, figures, the resolved
# config, the environment and SHA-256 sums.


rule archive:
    input:
        all_targets(),
    output:
        f"{RESULTS}/archive/{ARCHIVE_NAME}.tar.gz",
    log:
        f"{RESULTS}/logs/archive.log",
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    shell:
        "python -m stickslip.workflow.job archive --log {log:q} --output {output:q}"
