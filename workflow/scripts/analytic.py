"""Adapter: analytic scene dataset (Fig. 5, Fig. 6) -> NetCDF."""
from stickslip import io, pipeline
from stickslip.workflow_support import run


def body(log):
    ds = pipeline.compute_analytic(snakemake.config, snakemake.wildcards.scene)  # noqa: F821
    io.write_netcdf(ds, snakemake.output[0])  # noqa: F821
    log.info("wrote %s", snakemake.output[0])  # noqa: F821


run(snakemake, body)  # noqa: F821
