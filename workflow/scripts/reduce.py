"""Adapter: combine a sweep's chunks (xarray.open_mfdataset on dask) -> the scene's NetCDF."""
from stickslip import io, pipeline
from stickslip.workflow_support import run


def body(log):
    ds = pipeline.reduce_chunks(snakemake.config, snakemake.wildcards.scene,  # noqa: F821
                                list(snakemake.input), part=snakemake.params.part)  # noqa: F821
    io.write_netcdf(ds, snakemake.output[0])  # noqa: F821
    log.info("reduced %d chunks into %s", len(snakemake.input), snakemake.output[0])  # noqa: F821


run(snakemake, body)  # noqa: F821
