"""Adapter: one chunk of a sweep scene -> NetCDF (written atomically)."""
from stickslip import io, pipeline
from stickslip.workflow_support import run


def body(log):
    wc = snakemake.wildcards  # noqa: F821
    ds = pipeline.compute_chunk(snakemake.config, wc.scene, int(wc.idx), part=wc.part,  # noqa: F821
                                threads=snakemake.threads, log=log.info)  # noqa: F821
    io.write_netcdf(ds, snakemake.output[0])  # noqa: F821
    log.info("wrote %s", snakemake.output[0])  # noqa: F821


run(snakemake, body)  # noqa: F821
