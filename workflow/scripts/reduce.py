"""Adapter: combine a sweep's chunks (xarray.open_mfdataset on dask) -> the scene's NetCDF."""
from stickslip.workflow.support import run, sized_dask


def body(log):
    from stickslip.model import io
    from stickslip.workflow import pipeline

    sm = snakemake  # noqa: F821
    cfg = sized_dask(sm.config, sm.threads, log)  # never more dask workers than threads
    ds = pipeline.reduce_chunks(cfg, sm.params.scene, list(sm.input), part=sm.params.part,
                                log=log.info)
    io.write_netcdf(ds, sm.output[0])
    log.info("reduced %d chunks into %s", len(sm.input), sm.output[0])


run(snakemake, body)  # noqa: F821
