"""Adapter: run the trade study -> NetCDF + CSV."""
from stickslip import io, trade_study
from stickslip.workflow_support import run


def body(log):
    sm = snakemake  # noqa: F821
    s = sm.config["scenes"][sm.wildcards.scene]
    quick = bool(s.get("quick", False))
    settings = trade_study.QUICK_SETTINGS if quick else None
    cases = trade_study.CASES[1:2] if quick else None
    ds = trade_study.run_trade_study(cases=cases, settings=settings,
                                     repeats=int(s.get("repeats", 3)), log=log.info)
    knobs = trade_study.map_knobs(n_coarse=8, n_fine=12, n_transient=60, n_record=20) \
        if quick else trade_study.map_knobs()
    for k, v in knobs.items():
        ds[k] = ((), v, {"long_name": k.replace("_", " "), "units": "1"})
    ds.attrs.update(io.cf_attrs(f"stickslip {sm.wildcards.scene}: speed against accuracy",
                                scene=sm.wildcards.scene, config=s, history="trade_study"))
    io.write_netcdf(ds, sm.output.nc)
    trade_study.to_csv(ds, sm.output.csv)
    for row in trade_study.speedups(ds):
        log.info("speedup %s", row)


run(snakemake, body)  # noqa: F821
