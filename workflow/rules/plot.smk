# Figures are drawn from NetCDF only, so an archived dataset remakes them without solving.


rule plot_figure:
    input:
        lambda wc: at_results(
            PLAN.datasets[i].path for i in PLAN.figures[wc.figure].datasets
        ),
    output:
        **figure_outputs(),
    log:
        f"{RESULTS}/logs/plot/{{figure}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/plot/{{figure}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        settings=lambda wc: PLAN.figures[wc.figure].settings,
        caption=lambda wc: PLAN.figures[wc.figure].caption,
    shell:
        "python -m stickslip.workflow.job plot_figure --figure {wildcards.figure:q} --log {log:q}"
        " --output {output:q} --input {input:q}"
