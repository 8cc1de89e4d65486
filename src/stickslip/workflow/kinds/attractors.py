"""Scene kinds of coexisting attractors and their basins."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register, _draw)

# --- coexisting attractors (issue 11) ---------------------------------------------

_SETTLE_SETTINGS = {
    "starts": _n(9, desc="starts per axis on the (x0, v0) grid at forcing phase 0"),
    "start_range": _pair("x0 and v0 range of the start grid", [-4.0, 4.0],
                         item={"type": "number"}),
    "n_transient": {**_PERIODS, "default": 100, "description": "minimum transient"},
    "n_record": {"type": "integer", "minimum": 16, "maximum": 1000000, "default": 100},
    "max_periods": {**_PERIODS, "default": 5000,
                    "description": "budget of forcing periods per start"},
}


def _starts(s):
    import numpy as np

    g = np.linspace(*s["start_range"], s["starts"])
    return (g, g)


def _settle_of(s):
    return {k: s[k] for k in ("n_transient", "n_record", "max_periods")}


def _basins_compute(scene, s, part, log):
    from stickslip.analysis.basins import attractors

    ds = attractors(s["a"], s["Omega"], s["eta"], ics=_starts(s), **_settle_of(s))
    log(f"{ds.sizes['attractor']} attractors, basin sizes {ds['basin_size'].values.tolist()}")
    return ds


register(SceneKind(
    name="basins", description="coexisting attractors of one point and their basins",
    settings={"a": _A, "Omega": _OMEGA, "eta": _ETA, **_SETTLE_SETTINGS},
    required=("a", "Omega", "eta"), group="studies",
    caption="Basins of attraction over the start grid (x0, v0) at forcing phase 0: each "
            "start settled adaptively and grouped into distinct attractors (stars: a "
            "representative state of each; white: unsettled).",
    required_variables=frozenset({"basin", "attractor_response", "attractor_period",
                                  "basin_size"}),
    compute=_basins_compute,
    figures=(FigureSpec(plot=_draw("stickslip.paper.attractor_plots", "basins_figure")),)))


def _attractor_map_compute(scene, s, part, log):
    from stickslip.analysis.basins import attractor_count_map

    ds = attractor_count_map(tuple(s["a"]), tuple(s["Omega"]), s["n_a"], s["n_Omega"],
                             s["eta"], ics=_starts(s), **_settle_of(s))
    log(f"{int(ds['n_unsettled_starts'].sum())} unsettled starts")
    return ds


def _attractor_map_tables(scene, s, datasets, out_dir, log):
    from stickslip.analysis.basins import overlap_comparison

    table = overlap_comparison(datasets["main"])
    from stickslip.model.io import write_text_atomic

    write_text_atomic(out_dir / f"{scene}_overlap.csv", table.to_dataframe().to_csv())
    for name in table.data_vars:
        log(f"{name}: {table[name].values.tolist()}")


register(SceneKind(
    name="attractor_map",
    description="number of coexisting attractors over the Fig. 6 plane, against the overlap",
    settings={"a": _pair("a range (log axis)", [0.1, 100.0], item=_A_POS),
              "Omega": _pair("Omega range (log axis)", [0.05, 10.0], item=_OMEGA),
              "n_a": _n(40), "n_Omega": _n(40),
              "eta": {"type": "array", "minItems": 1, "items": _ETA,
                      "default": [1 / 3, 1.0]},
              **{**_SETTLE_SETTINGS, "starts": _n(4, desc="starts per axis")}},
    required=(), group="studies",
    caption="Number of distinct attractors reached from a grid of starts, per (a, Omega) and "
            "eta, with the analytic overlap region ((11) and (17) at once) outlined.",
    tables_caption="Overlap points found bistable and bistable points outside the analytic "
                   "overlap, per eta.",
    required_variables=frozenset({"n_attractors", "overlap"}),
    compute=_attractor_map_compute, tables=_attractor_map_tables,
    figures=(FigureSpec(plot=_draw("stickslip.paper.attractor_plots", "attractor_count_figure")),)))
