"""Adapter: bundle the run into results/archive/<name>.tar.gz."""
from stickslip.workflow.support import run


def body(log):
    from stickslip.workflow.archive import make_archive

    sm = snakemake  # noqa: F821
    out = make_archive(sm.config, None, sm.output[0],
                       environment_file="environment.yml")
    log.info("wrote %s", out)


run(snakemake, body)  # noqa: F821
