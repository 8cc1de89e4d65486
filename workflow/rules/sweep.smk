# Chunked sweeps: one job per chunk of (a, Omega, eta) points, then the reduce.


rule sweep_chunk:
    input:
        f"{RESULTS}/.numba_warm",
    output:
        f"{RESULTS}/data/chunks/{{scene}}/{{part}}_{{idx}}.nc",
    log:
        f"{RESULTS}/logs/chunks/{{scene}}/{{part}}_{{idx}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/chunks/{{scene}}/{{part}}_{{idx}}.tsv"
    conda:
        "../../environment.yml"
    threads: config.get("threads", 2)
    resources:
        runtime=60,
        mem_mb=2000,
    script:
        "../scripts/sweep_chunk.py"


rule reduce_sweep:
    input:
        lambda wc: chunk_files(wc.scene, "main"),
    output:
        f"{RESULTS}/data/sweeps/{{scene}}.nc",
    log:
        f"{RESULTS}/logs/reduce/{{scene}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/reduce/{{scene}}.tsv"
    conda:
        "../../environment.yml"
    threads: config.get("dask", {}).get("workers", 2)
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        part="main",
    script:
        "../scripts/reduce.py"


rule reduce_locus:
    input:
        lambda wc: chunk_files(wc.scene, "locus"),
    output:
        f"{RESULTS}/data/sweeps/{{scene}}_locus.nc",
    log:
        f"{RESULTS}/logs/reduce/{{scene}}_locus.log",
    benchmark:
        f"{RESULTS}/benchmarks/reduce/{{scene}}_locus.tsv"
    conda:
        "../../environment.yml"
    threads: config.get("dask", {}).get("workers", 2)
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        part="locus",
    script:
        "../scripts/reduce.py"
