"""Adapter: one chunk of a sweep scene -> NetCDF (written atomically)."""
from stickslip.workflow.support import run


def body(log):
    from stickslip.model import io
    from stickslip.workflow import pipeline

    sm, wc = snakemake, snakemake.wildcards  # noqa: F821
    ds = pipeline.compute_chunk(sm.config, wc.scene, int(wc.idx), part=wc.part,
                                threads=sm.threads, log=log.info)
    io.write_netcdf(ds, sm.output[0])
    log.info("wrote %s", sm.output[0])


run(snakemake, body)  # noqa: F821
