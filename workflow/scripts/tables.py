"""Adapter: a scene's datasets -> its tables folder (CSV, NetCDF)."""
from stickslip.workflow.support import run


def body(log):
    from stickslip.workflow import pipeline

    sm = snakemake  # noqa: F821
    pipeline.write_tables(sm.config, sm.wildcards.scene, list(sm.input), sm.output[0],
                          log=log.info)
    log.info("wrote %s", sm.output[0])


run(snakemake, body)  # noqa: F821
