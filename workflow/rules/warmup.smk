# Compile the numba kernels once, serially, before any parallel job can race on
# the cache (concurrent first compilations into one cache are a known numba crash).


rule warm_numba_cache:
    output:
        touch(f"{RESULTS}/.numba_warm"),
    log:
        f"{RESULTS}/logs/warm_numba_cache.log",
    benchmark:
        f"{RESULTS}/benchmarks/warm_numba_cache.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    shell:
        "python -m stickslip.workflow.job warm_numba_cache --log {log:q} --output {output:q}"
