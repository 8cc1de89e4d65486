# `make archive`: one file with the final datasets, config, environment, figures and sums.


rule archive:
    input:
        all_targets(),
    output:
        f"{RESULTS}/archive/{ARCHIVE_NAME}.tar.gz",
    log:
        f"{RESULTS}/logs/archive.log",
    conda:
        "../../environment.yml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scene_data=scene_data_map(),
    script:
        "../scripts/archive.py"
