# Fig. 11-16: dense closed-form samples of one run per case (shared by its two figures).


rule history_data:
    input:
        f"{RESULTS}/.numba_warm",
    output:
        f"{RESULTS}/data/histories/{{case}}.nc",
    log:
        f"{RESULTS}/logs/histories/{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/histories/{{case}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    script:
        "../scripts/history.py"
