# Datasets computed by one job each (analytic maps, time histories, studies).


rule scene_dataset:
    input:
        lambda wc: warm_marker(SINGLE[wc.single]),
    output:
        f"{RESULTS}/data/{{group}}/{{single}}.nc",
    log:
        f"{RESULTS}/logs/{{group}}/{{single}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{group}}/{{single}}.tsv"
    # before the chunks: a study (the claims ledger, ~12 s) is the longest single job, and
    # started last it would run alone on one core at the end
    priority: 20
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=60,
        mem_mb=4000,
    params:
        scene=lambda wc: SINGLE[wc.single].scene,
        part=lambda wc: SINGLE[wc.single].part,
        settings=lambda wc: SINGLE[wc.single].settings,
    shell:
        "python -m stickslip.workflow.job scene_dataset --scene {params.scene:q} --part {params.part:q}"
        " --log {log:q} --output {output:q}"
