# Chunked sweeps: one job per chunk of the flattened grid, then the reduce.


rule sweep_chunk:
    input:
        f"{RESULTS}/.numba_warm",
    output:
        f"{RESULTS}/data/chunks/{{scene}}/{{part}}_{{idx}}.nc",
    log:
        f"{RESULTS}/logs/chunks/{{scene}}/{{part}}_{{idx}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/chunks/{{scene}}/{{part}}_{{idx}}.tsv"
    # the longest jobs first: figures and tables fill the cores at the end
    priority: 10
    conda:
        "../../environment.yml"
    threads: CFG["threads"]
    resources:
        runtime=60,
        mem_mb=2000,
    params:
        settings=lambda wc: chunk_dataset(wc).settings,
        chunk_size=CFG["chunk_size"],
    shell:
        "python -m stickslip.workflow.job sweep_chunk --scene {wildcards.scene:q} --part {wildcards.part:q}"
        " --idx {wildcards.idx} --threads {threads} --log {log:q} --output {output:q}"


rule reduce_sweep:
    input:
        lambda wc: at_results(PLAN.chunk_files(wc.swept)),
    output:
        f"{RESULTS}/data/{{group}}/{{swept}}.nc",
    log:
        f"{RESULTS}/logs/reduce/{{group}}/{{swept}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/reduce/{{group}}/{{swept}}.tsv"
    # on the critical path: every figure of the scene waits for it
    priority: 10
    conda:
        "../../environment.yml"
    threads: CFG["dask"]["workers"]
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        scene=lambda wc: CHUNKED[wc.swept].scene,
        part=lambda wc: CHUNKED[wc.swept].part,
        settings=lambda wc: CHUNKED[wc.swept].settings,
    shell:
        "python -m stickslip.workflow.job reduce_sweep --scene {params.scene:q} --part {params.part:q}"
        " --threads {threads} --log {log:q} --output {output:q} --input {input:q}"
