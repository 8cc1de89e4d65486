"""Adapter: one single-job dataset of a scene (maps, time histories, studies) -> NetCDF."""
from stickslip.workflow.support import run


def body(log):
    from stickslip.model import io
    from stickslip.workflow import pipeline

    sm = snakemake  # noqa: F821
    ds = pipeline.compute_dataset(sm.config, sm.params.scene, sm.params.part, log=log.info)
    io.write_netcdf(ds, sm.output[0])
    log.info("wrote %s", sm.output[0])


run(snakemake, body)  # noqa: F821
