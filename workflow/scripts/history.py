"""Adapter: dense time history of one case (Fig. 11-16) -> NetCDF."""
from stickslip import io, pipeline
from stickslip.workflow_support import run


def body(log):
    ds = pipeline.compute_history(snakemake.config, snakemake.wildcards.case)  # noqa: F821
    io.write_netcdf(ds, snakemake.output[0])  # noqa: F821
    log.info("wrote %s (%d samples)", snakemake.output[0], ds.sizes["t"])  # noqa: F821


run(snakemake, body)  # noqa: F821
