# Tables of the kinds that have them (comparison with the analytic maps, trade study).


rule scene_tables:
    input:
        lambda wc: scene_dataset_files(wc.scene),
    output:
        report(
            directory(f"{RESULTS}/tables/{{scene}}"),
            patterns=["{name}.csv"],
            caption="../report/table.rst",
            category="Tables",
        ),
    log:
        f"{RESULTS}/logs/tables/{{scene}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/tables/{{scene}}.tsv"
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=4000,
    params:
        settings=lambda wc: PLAN.tables[wc.scene].settings,
        caption=lambda wc: PLAN.tables[wc.scene].caption,
    shell:
        "python -m stickslip.workflow.job scene_tables --scene {wildcards.scene:q} --log {log:q}"
        " --output {output:q} --input {input:q}"
