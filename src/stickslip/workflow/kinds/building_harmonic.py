"""Scene kind of the building under the paper's harmonic base: the two-mass model's
bifurcation diagram against Omega (Fig. 7's layout), per storey frequency ratio."""

from __future__ import annotations

from ..scene_kind import (_A, _ETA, FigureSpec, SceneKind, _check_pair, _draw, _n, _need,
                          _pair, _run_lengths, register)


def _compute(scene, s, part, log):
    import numpy as np

    from stickslip.paper.building_bifurcation import building_bifurcation

    Omega = np.linspace(*s["range"], s["n"])
    ds = building_bifurcation(Omega, s["ratios"], a=s["a"], eta=s["eta"],
                              damping=s["damping"], mass_ratio=s["mass_ratio"],
                              n_transient=s["n_transient"], n_record=s["n_record"],
                              samples_per_period=s["samples_per_period"],
                              max_periods=s["max_periods"], paper=s["paper_row"])
    log(f"{Omega.size} frequencies x {ds.sizes['row']} rows, "
        f"{int(ds.n_slide_ends.sum())} slide ends recorded, largest exponent "
        f"{float(ds.lyapunov.max()):.4g}")
    return ds


def _check(key, s):
    _check_pair(f"{key}.range", s["range"], lo=0, lo_open=True)
    for i, r in enumerate(s["ratios"]):
        _need(r > 0, f"{key}.ratios.{i}", f"must be a frequency ratio > 0, got {r!r}")


register(SceneKind(
    name="building_bifurcation",
    kernels=lambda s: frozenset({"pwl"}),
    description="the two-mass building (base slab + one storey) on the paper's friction base "
                "under its harmonic ground: the base's slide ends against Omega, with the "
                "classified response and largest exponent, per storey frequency ratio, the "
                "rigid building and the paper's Fig. 7 model",
    settings={
        "a": {**_A, "default": 10.0}, "eta": {**_ETA, "default": 0.3333333333333333},
        "ratios": {"type": "array", "minItems": 0, "maxItems": 8,
                   "items": {"type": "number", "exclusiveMinimum": 0},
                   "default": [3.0, 10.0],
                   "description": "storey-to-base frequency ratios omega_s/omega_b of the "
                                  "flexible rows (the rigid row is always drawn)"},
        "damping": {"type": "number", "minimum": 0, "exclusiveMaximum": 1, "default": 0.02,
                    "description": "the storey's damping ratio"},
        "mass_ratio": {"type": "number", "exclusiveMinimum": 0, "default": 1.0,
                       "description": "storey mass over the base slab's"},
        "range": _pair("Omega range", [0.05, 1.5]), "n": _n(146),
        **_run_lengths(300, 60, record_min=8),
        "samples_per_period": {"type": "integer", "minimum": 1, "maximum": 10000,
                               "default": 64,
                               "description": "samples per recorded period of the peaks"},
        "max_periods": {"type": "integer", "minimum": 1, "maximum": 10000000, "default": 2000,
                        "description": "the classifier's budget of forcing periods per point"},
        "paper_row": {"type": "boolean", "default": True,
                      "description": "add the paper's Fig. 7 model (spring on a fixed "
                                     "support) as a row"},
    },
    group="studies",
    caption="Beyond the paper: the two-mass building (a base slab and one storey; by "
            "default of equal mass, storey damping 2 %) on the paper's friction base (the "
            "paper's spring is the base spring, on the ground; eta = mu/mu_static), under "
            "the ground "
            "displacement a x_s sin(Omega omega_b t), from rest. Per row: the base's "
            "displacement relative to the ground where its sliding phases end in the recorded "
            "periods (red: keeps sliding, blue: sticking starts), the classified long-term "
            "response and largest Lyapunov exponent (per forcing period) on the section of "
            "the whole state (q, v), and the storey's sampled peak drift (blue, right axis), "
            "for storey-to-base frequency ratios omega_s/omega_b, the rigid building and, "
            "last, the paper's own Fig. 7 model (spring on a fixed support) in the same "
            "relative coordinate.",
    required_variables=frozenset({"u_tilde", "sticks", "response", "lyapunov", "period",
                                  "peak_drift", "status"}),
    compute=_compute, check=_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.building_bifurcation",
                                   "plot_building_bifurcation")),)))
