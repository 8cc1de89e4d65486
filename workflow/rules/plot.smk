# Figures are drawn from NetCDF only, so an archived dataset remakes them without solving.


rule plot_scene:
    input:
        data_of,
    output:
        png=f"{RESULTS}/figures/{{scene}}.png",
        pdf=f"{RESULTS}/figures/{{scene}}.pdf",
    log:
        f"{RESULTS}/logs/plot/{{scene}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/plot/{{scene}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    script:
        "../scripts/plot.py"
