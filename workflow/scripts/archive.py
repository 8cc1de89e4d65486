"""Adapter: bundle the run into results/archive/<name>.tar.gz."""
from stickslip.archive import make_archive
from stickslip.workflow_support import run


def body(log):
    sm = snakemake  # noqa: F821
    out = make_archive(sm.config, sm.params.scene_data, sm.config.get("results", "results"),
                       sm.output[0], environment_file="environment.yml")
    log.info("wrote %s", out)


run(snakemake, body)  # noqa: F821
