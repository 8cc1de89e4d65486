# Speed against accuracy (trade_study): the exact solver against solve_ivp, Moreau-Jean
# time stepping and smoothed friction, on the paper's cases.


rule trade_study_data:
    input:
        f"{RESULTS}/.numba_warm",
    output:
        nc=f"{RESULTS}/data/studies/{{scene}}.nc",
        csv=report(
            f"{RESULTS}/tables/{{scene}}/trade_study.csv",
            caption="../report/table.rst",
            category="Speed against accuracy",
        ),
    log:
        f"{RESULTS}/logs/studies/{{scene}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/{{scene}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=60,
        mem_mb=4000,
    params:
        caption=(
            "Errors against the exact solver at root_tol = 1e-15 and CPU seconds "
            "(median of repeats) for every method and accuracy setting."
        ),
    script:
        "../scripts/trade_study.py"
