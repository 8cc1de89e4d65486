# Simulated responses against the analytic maps: confusion tables, hard checks, locus fit.


rule compare_maps:
    input:
        grid=f"{RESULTS}/data/sweeps/{{scene}}.nc",
        locus=locus_input,
    output:
        confusion=report(
            f"{RESULTS}/tables/{{scene}}/map_comparison_confusion.csv",
            caption="../report/table.rst",
            category="Comparison with the analytic maps",
            labels={"table": "confusion"},
        ),
        checks=report(
            f"{RESULTS}/tables/{{scene}}/map_comparison_checks.csv",
            caption="../report/table.rst",
            category="Comparison with the analytic maps",
            labels={"table": "hard checks"},
        ),
        nc=f"{RESULTS}/tables/{{scene}}/comparison.nc",
        locus_png=report(
            f"{RESULTS}/figures/{{scene}}_locus_fit.png",
            caption="../report/table.rst",
            category="Comparison with the analytic maps",
            labels={"table": "locus fit"},
        ),
        locus_pdf=f"{RESULTS}/figures/{{scene}}_locus_fit.pdf",
    log:
        f"{RESULTS}/logs/compare/{{scene}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/compare/{{scene}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=4000,
    params:
        caption=(
            "Simulated long-term responses against the analytic regions of Fig. 6 "
            "(conditions (11), (12), (17)): confusion counts per eta, the hard checks "
            "(no endless stick outside (11), no symmetric two-reversal sliding cycle "
            "outside (17); both must be 0), and the fit of the simulated lower "
            "boundary of sliding to a Omega^2 = c(eta) against the paper's "
            "c = 9 eta/8 - 1/8 (Sec. 3.3, eq. 22)."
        ),
    script:
        "../scripts/compare.py"
