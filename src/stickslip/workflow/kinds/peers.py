"""Scene kind ``trade_study``: stickslip and its peers, error against cost."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register)

# --- trade_study ---------------------------------------------------------------

def _trade_study_compute(scene, s, part, log):
    from stickslip.peers import trade_study

    quick = s["quick"]
    ds = trade_study.run_trade_study(cases=trade_study.CASES[1:2] if quick else None,
                                     settings=trade_study.QUICK_SETTINGS if quick else None,
                                     repeats=s["repeats"], log=log)
    knobs = trade_study.map_knobs(n_coarse=8, n_fine=12, n_transient=60, n_record=20) \
        if quick else trade_study.map_knobs()
    for k, v in knobs.items():
        ds[k] = ((), v, {"long_name": k.replace("_", " "), "units": "1"})
    return ds


def _trade_study_tables(scene, s, datasets, out_dir, log):
    from stickslip.peers import trade_study

    trade_study.to_csv(datasets["main"], out_dir / "trade_study.csv")
    for row in trade_study.speedups(datasets["main"]):
        log(f"speedup {row}")


def _plot_pareto(datasets, s):
    from stickslip.paper import plotting

    return plotting.pareto(_one(datasets))


register(SceneKind(
    name="trade_study", description="speed against accuracy of the exact solver and baselines",
    kernels=lambda s: frozenset({"baselines"}),
    settings={"repeats": {"type": "integer", "minimum": 1, "maximum": 100, "default": 3,
                          "description": "timing repeats (median)"},
              "quick": {"type": "boolean", "default": False,
                        "description": "one case and few settings (the test config)"}},
    group="studies",
    caption="Speed against accuracy: error at the stroboscopic points against CPU time "
            "(log-log), one line per method, for each case.",
    tables_caption="Errors against the exact solver at root_tol = 1e-15 and CPU seconds "
                   "(median of repeats) for every method and accuracy setting.",
    required_variables=frozenset({"method", "case", "cpu_seconds", "strobe_error", "ok"}),
    compute=_trade_study_compute, tables=_trade_study_tables,
    figures=(FigureSpec(plot=_plot_pareto),)))
