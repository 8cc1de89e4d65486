"""Scene kinds of the paper's own figures: ``stick_map`` (Fig. 5), ``reference_maps``
(Fig. 6) and ``map_comparison`` (the analytic maps against the classified response)."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register)
from .sweeps import _sweep_grid, _sweep_points, _sweep_reduce

# --- stick_map (Fig. 5) ----------------------------------------------------

def _stick_map_compute(scene, s, part, log):
    from stickslip.paper import scenes

    return scenes.stick_duration_map(tuple(s["alpha"]), tuple(s["lam"]), s["n_alpha"],
                                     s["n_lam"])


def _stick_map_check(key, s):
    _check_pair(f"{key}.alpha", s["alpha"])
    _check_pair(f"{key}.lam", s["lam"])


def _plot_fig05(datasets, s):
    from stickslip.paper import plotting

    return plotting.fig05(_one(datasets))


register(SceneKind(
    name="stick_map",
    description="Fig. 5: sticking durations and the regions of (8)/(9) in (alpha, lambda)",
    settings={"alpha": _pair("alpha = a(1 - Omega^2) range", [-3.0, 3.0]),
              "lam": _pair("sticking offset lambda = C/x_s range", [-1.5, 1.5]),
              "n_alpha": _n(601), "n_lam": _n(301)},
    group="analytic", needs_solver=False,
    caption="Fig. 5 (Sec. 2.3, eqs. 8-9): left, the duration (in forcing periods) of a "
            "sticking phase with offset lambda that begins at forcing phase 0 (the support at "
            "its centre, x_B = 0, as the paper's lambda = C/x_s implies); right, which "
            "equation ends it in the (alpha, lambda) plane; the central diamond abs(alpha) + "
            "abs(lambda) <= 1 sticks for ever, abs(lambda) > 1 cannot stick.",
    required_variables=frozenset({"region", "duration"}),
    compute=_stick_map_compute, check=_stick_map_check,
    figures=(FigureSpec(plot=_plot_fig05),)))


# --- reference_maps (Fig. 6) -----------------------------------------------

def _reference_maps_compute(scene, s, part, log):
    from stickslip.paper import scenes

    return scenes.reference_maps(tuple(s["a"]), tuple(s["Omega"]), s["n_a"], s["n_Omega"],
                                 s["eta"])


def _check_a_omega_eta(key, s):
    _check_pair(f"{key}.a", s["a"], lo=0, lo_open=True)
    _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)


def _plot_fig06(datasets, s):
    from stickslip.paper import plotting

    return plotting.fig06(_one(datasets))


register(SceneKind(
    name="reference_maps", description="Fig. 6: conditions (11), (12), (17) and the locus (22)",
    settings={"a": _pair("a range (log axis)", item=_A_POS),
              "Omega": _pair("Omega range (log axis)", item=_OMEGA),
              "n_a": _n(300), "n_Omega": _n(400),
              "eta": {"type": "array", "minItems": 1, "items": _ETA,
                      "description": "eta values, one panel each"}},
    required=("a", "Omega", "eta"), group="analytic", needs_solver=False,
    caption="Fig. 6 (Sec. 3.3): partition of the a-Omega plane; blue where endless sticking "
            "is possible (11), pink where the symmetric sliding cycle exists (17)-(20), "
            "dashed green the locus a Omega^2 = c(eta) of eq. (22).",
    required_variables=frozenset({"sticking_possible", "sliding_possible", "region", "g",
                                  "locus_a"}),
    compute=_reference_maps_compute, check=_check_a_omega_eta,
    figures=(FigureSpec(plot=_plot_fig06),)))


# --- map_comparison ----------------------------------------------------------

def _map_comparison_parts(s):
    return ("main", "locus") if s["locus_eta"] else ("main",)


#: what the classified maps store: every classifier output and the analytic maps
_MAP_OUTPUTS = ["response", "period", "lyapunov", "converged", "settled_by",
                "periods_simulated", "n_stick_per_period", "n_reversals_per_period",
                "multipliers", "poincare_statistics", "max_abs_slide_end_x", "analytic"]


def _map_comparison_as_sweep(s, part):
    """The (eta, a, Omega) sweep of one part (``main`` or the ``locus`` study)."""
    if part == "main":
        grid = {"eta": list(s["eta"]), "a": {"log": list(s["a"]), "n": s["n_a"]},
                "Omega": {"log": list(s["Omega"]), "n": s["n_Omega"]}}
    else:
        grid = {"eta": list(s["locus_eta"]), "a": {"log": list(s["a"]), "n": s["locus_n_a"]},
                "Omega": {"log": list(s["locus_Omega"]), "n": s["locus_n_Omega"]}}
    return {"kind": "sweep", "grid": grid, "outputs": list(_MAP_OUTPUTS),
            "n_transient": s["n_transient"], "n_record": s["n_record"], "strobe_phase": 0.0,
            "max_periods": s["max_periods"], "max_events": s["max_events"], "plot": {}}


def _map_comparison_grid(s, part):
    return _sweep_grid(_map_comparison_as_sweep(s, part), part)


def _map_comparison_points(scene, s, part, points, threads):
    return _sweep_points(scene, _map_comparison_as_sweep(s, part), part, points, threads)


def _map_comparison_reduce(scene, s, part, ds):
    return _sweep_reduce(scene, _map_comparison_as_sweep(s, part), part, ds)


def _map_comparison_check(key, s):
    _check_a_omega_eta(key, s)
    _check_pair(f"{key}.locus_Omega", s["locus_Omega"], lo=0, lo_open=True, hi=1.0)


def _plot_map_comparison(datasets, s):
    from stickslip.paper import plotting

    return plotting.map_comparison(_one(datasets))


def _plot_locus_fit(datasets, s):
    from stickslip.paper import plotting
    from stickslip.paper.comparison import fit_locus

    return plotting.locus_fit(fit_locus(datasets["locus"]) if "locus" in datasets else None)


def _map_comparison_tables(scene, s, datasets, out_dir, log):
    from stickslip.model import io
    from stickslip.paper.comparison import compare_maps, tables_to_csv

    from ..scene_kind import data_settings as _data_settings

    tables, checks, fit = compare_maps(datasets["main"], datasets.get("locus"))
    tables_to_csv(tables, checks, fit, out_dir)
    merged = tables.merge(checks)
    if fit is not None:
        merged = merged.merge(fit.rename({"eta": "locus_eta", "Omega": "locus_Omega"}))
    merged.attrs.update(io.cf_attrs(f"stickslip {scene}: comparison with the analytic maps",
                                    scene=scene, config=_data_settings(s),
                                    history="compare_maps"))
    io.write_netcdf(merged, out_dir / "comparison.nc")
    for name in checks.data_vars:
        log(f"{name}: {checks[name].values.tolist()}")


register(SceneKind(
    name="map_comparison",
    description="classified a-Omega grids per eta against the analytic maps, and the locus fit",
    settings={"a": _pair("a range (log axis)", item=_A_POS),
              "Omega": _pair("Omega range (log axis)", item=_OMEGA),
              "n_a": _n(160), "n_Omega": _n(160),
              "eta": {"type": "array", "minItems": 1, "items": _ETA},
              "n_transient": {**_PERIODS, "default": 100,
                              "description": "minimum transient (forcing periods)"},
              "n_record": {"type": "integer", "minimum": 16, "maximum": 1000000,
                           "default": 100},
              "max_periods": {**_PERIODS, "default": 10000,
                              "description": "budget of forcing periods per point (adaptive "
                                             "settling)"},
              "max_events": {"type": "integer", "minimum": 1, "maximum": 1000000000000,
                             "default": 5000000,
                             "description": "budget of events per point (adaptive settling)"},
              "locus_eta": {"type": "array", "items": _ETA, "default": [],
                            "description": "eta values of the locus study (none: no study)"},
              "locus_n_a": _n(120), "locus_n_Omega": _n(60, lo=1),
              "locus_Omega": _pair("Omega range of the locus study", [0.1, 1.0],
                                   item=_OMEGA)},
    required=("a", "Omega", "eta"), group="sweeps", parts=_map_comparison_parts,
    caption="Simulated long-term responses on the a-Omega grid for each eta (pixels) with "
            "the analytic boundaries of (11) and (17) and the locus (22).",
    tables_caption="Simulated long-term responses against the analytic regions of Fig. 6 "
                   "(conditions (11), (12), (17)): confusion counts per eta, the hard checks "
                   "(no endless stick outside (11), no symmetric two-reversal sliding cycle "
                   "outside (17); both must be 0), and the fit of the simulated lower "
                   "boundary of sliding to a Omega^2 = c(eta) against the paper's "
                   "c = 9 eta/8 - 1/8 (Sec. 3.3, eq. 22). Comparison with the analytic maps.",
    required_variables=frozenset({"response", "period", "lyapunov", "sticking_possible",
                                  "sliding_possible", "region", "converged"}),
    grid=_map_comparison_grid, compute_points=_map_comparison_points,
    reduce=_map_comparison_reduce, check=_map_comparison_check,
    tables=_map_comparison_tables,
    figures=(FigureSpec(plot=_plot_map_comparison),
             FigureSpec(plot=_plot_locus_fit, suffix="_locus_fit",
                        parts=lambda s: ("locus",),
                        caption="Lower boundary of simulated sliding against a Omega^2 = "
                                "c(eta): the fitted c, its tight lower bound and the "
                                "paper's c = 9 eta/8 - 1/8 (Sec. 3.3, eq. 22)."))))
