# Fig. 5 and Fig. 6: closed-form maps, no simulation.


rule analytic_data:
    output:
        f"{RESULTS}/data/analytic/{{scene}}.nc",
    log:
        f"{RESULTS}/logs/analytic/{{scene}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/analytic/{{scene}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    script:
        "../scripts/analytic.py"
