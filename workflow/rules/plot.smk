# Figures are drawn from NetCDF only, so an archived dataset remakes them without solving.


rule plot_scene:
    input:
        data_of,
    output:
        png=report(
            f"{RESULTS}/figures/{{scene}}.png",
            caption="../report/figure.rst",
            category="Figures",
            labels=lambda wc: {"scene": wc.scene},
        ),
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
    params:
        caption=lambda wc: caption_of(wc.scene),
    script:
        "../scripts/plot.py"
