# Simulated responses against the analytic maps: confusion tables, hard checks, locus fit.


rule compare_maps:
    input:
        grid=f"{RESULTS}/data/sweeps/{{scene}}.nc",
        locus=locus_input,
    output:
        confusion=f"{RESULTS}/tables/{{scene}}/map_comparison_confusion.csv",
        checks=f"{RESULTS}/tables/{{scene}}/map_comparison_checks.csv",
        nc=f"{RESULTS}/tables/{{scene}}/comparison.nc",
        locus_png=f"{RESULTS}/figures/{{scene}}_locus_fit.png",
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
    script:
        "../scripts/compare.py"
