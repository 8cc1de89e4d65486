"""Adapter: simulated map vs analytic maps -> CSV and NetCDF tables, locus fit figure."""
from pathlib import Path

from stickslip import io, pipeline, plotting
from stickslip.workflow_support import run


def body(log):
    sm = snakemake  # noqa: F821
    grid = io.open_checked(sm.input.grid).load()
    locus = io.open_checked(sm.input.locus[0]).load() if sm.input.locus else None
    tables, checks, fit = pipeline.compare_maps(grid, locus)
    out_dir = Path(sm.output.confusion).parent
    pipeline.tables_to_csv(tables, checks, fit, out_dir)
    merged = tables.merge(checks)
    if fit is not None:
        merged = merged.merge(fit.rename({"eta": "locus_eta", "Omega": "locus_Omega"}))
    merged.attrs.update(io.cf_attrs(f"stickslip {sm.wildcards.scene}: comparison with the "
                                    "analytic maps", scene=sm.wildcards.scene,
                                    config=sm.config["scenes"][sm.wildcards.scene],
                                    history="compare_maps"))
    io.write_netcdf(merged, sm.output.nc)
    plotting.save(plotting.locus_fit(fit), Path(sm.output.locus_png).with_suffix(""))
    for name in checks.data_vars:
        log.info("%s: %s", name, checks[name].values.tolist())
    if fit is not None:
        log.info("locus fit c(eta): %s", dict(zip(fit.eta.values.round(4).tolist(),
                                                    fit.c_fit.values.round(4).tolist())))


run(snakemake, body)  # noqa: F821
