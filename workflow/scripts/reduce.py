"""Adapter: combine a sweep's chunks (xarray.open_mfdataset on dask) -> the scene's NetCDF."""
from stickslip import io, pipeline
from stickslip.workflow_support import run


def body(log):
    sm = snakemake  # noqa: F821
    # dask workers sized from the job's threads, never more (no oversubscription)
    cfg = dict(sm.config)
    dask_cfg = dict(cfg.get("dask") or {})
    dask_cfg["workers"] = max(1, min(int(dask_cfg.get("workers", sm.threads)), sm.threads))
    cfg["dask"] = dask_cfg
    log.info("dask scheduler %s with %d workers", dask_cfg.get("scheduler", "threads"),
             dask_cfg["workers"])
    ds = pipeline.reduce_chunks(cfg, sm.wildcards.scene, list(sm.input), part=sm.params.part)
    io.write_netcdf(ds, snakemake.output[0])  # noqa: F821
    log.info("reduced %d chunks into %s", len(snakemake.input), snakemake.output[0])  # noqa: F821


run(snakemake, body)  # noqa: F821
