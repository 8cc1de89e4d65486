"""Scene kinds of the hysteretic spring (the paper's future work): bifurcation diagrams
against Omega, u_y, alpha or z0, and the map of settled responses over (u_y, Omega)."""

from __future__ import annotations

from ..scene_kind import (_A, _DASHPOT, _PAPER_POINT, _PERIODS, FigureSpec, SceneKind,
                          _check_pair, _draw, _n, _need, _pair, _run_lengths, register)

#: (lower bound, open, upper bound) of each swept parameter's range (z0: |z0| <= u_y,
#: checked against the scene's u_y)
_SWEPT_RANGES = {"Omega": (0.0, True, None), "u_y": (0.0, True, None),
                 "alpha": (0.0, False, 1.0), "z0": (None, False, None)}

_ALPHA = {"type": "number", "minimum": 0, "maximum": 1, "default": 0.1,
          "description": "post-yield stiffness ratio of the spring"}
_Z0 = {"type": "number", "default": 0.0,
       "description": "initial state z(0)/x_s of the elasto-plastic part, |z0| <= u_y"}
_MAX_PERIODS = {**_PERIODS, "minimum": 1, "default": 5000,
                "description": "the classifier's budget of forcing periods per point "
                               "(response and exponent)"}


def _check_z0(key, z0, u_y_low, where):
    """|z0| <= u_y at the smallest u_y of the scene (``where`` names that u_y)."""
    _need(abs(z0) <= u_y_low, key, f"|z0| must be <= u_y ({where} = {u_y_low!r}), got "
                                   f"{z0!r}")


def _bifurcation_compute(scene, s, part, log):
    import numpy as np

    from stickslip.paper.hysteretic import hysteretic_bifurcation

    values = np.linspace(*s["range"], s["n"])
    ds = hysteretic_bifurcation(s["swept"], values, a=s["a"], Omega=s["Omega"], eta=s["eta"],
                                zeta=s["zeta"], alpha=s["alpha"], u_y=s["u_y"], z0=s["z0"],
                                n_transient=s["n_transient"], n_record=s["n_record"],
                                max_periods=s["max_periods"])
    log(f"{values.size} points, {int(ds.n_yield_starts.sum())} yield starts recorded, "
        f"largest exponent {float(ds.lyapunov.max()):.4g}")
    return ds


def _bifurcation_check(key, s):
    sw = s["swept"]
    lo, lo_open, hi = _SWEPT_RANGES[sw]
    _check_pair(f"{key}.range", s["range"], lo=lo, lo_open=lo_open, hi=hi)
    if sw == "z0":
        _check_pair(f"{key}.range", s["range"], lo=-s["u_y"], hi=s["u_y"])
    elif sw == "u_y":
        _check_z0(f"{key}.z0", s["z0"], s["range"][0], "the low end of range")
    else:
        _check_z0(f"{key}.z0", s["z0"], s["u_y"], "u_y")


register(SceneKind(
    name="hysteretic_bifurcation",
    kernels=lambda s: frozenset({"pwl"}),
    description="slide-end positions of the block on a bilinear hysteretic spring against "
                "Omega, u_y, alpha or z0 (Fig. 7's layout)",
    settings={**_PAPER_POINT, "alpha": _ALPHA,
              "u_y": {"type": "number", "exclusiveMinimum": 0, "default": 1.0,
                      "description": "yield displacement u_y/x_s"},
              "z0": _Z0,
              "swept": {"enum": sorted(_SWEPT_RANGES), "default": "Omega",
                        "description": "the parameter along the horizontal axis (its fixed "
                                       "value is then ignored)"},
              "range": _pair("range of the swept parameter", [0.05, 1.0]), "n": _n(96),
              **_run_lengths(150, 30, record_min=1), "max_periods": _MAX_PERIODS},
    group="studies",
    caption="Beyond the paper (its future work): the block on a bilinear hysteretic spring "
            "(post-yield ratio alpha, yield displacement u_y), slide-end positions in the "
            "recorded periods (red: keeps sliding, blue: sticking starts), from x = v = 0 "
            "with the plastic part at z0. Below: the classified long-term response and the "
            "largest Lyapunov exponent (per forcing period) of each point on the section of "
            "(x, v, z), and the spring's yield starts per period.",
    required_variables=frozenset({"x_tilde", "sticks", "n_slide_ends", "n_yield_starts",
                                  "status", "response", "lyapunov"}),
    compute=_bifurcation_compute, check=_bifurcation_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.hysteretic",
                                   "plot_hysteretic_bifurcation")),)))


# --- the map of settled responses over (u_y, Omega) -----------------------------------

def _map_axes(s):
    """The grid's axes: u_y log-spaced, Omega evenly spaced."""
    import numpy as np

    return np.geomspace(*s["u_y"], s["n_u_y"]), np.linspace(*s["Omega"], s["n_Omega"])


def _map_grid(s, part):
    import numpy as np

    UY, OM = np.meshgrid(*_map_axes(s), indexing="ij")
    return {"u_y": UY.ravel(), "Omega": OM.ravel()}


def _map_run(s):
    return {k: s[k] for k in ("a", "eta", "zeta", "alpha", "z0", "n_transient", "n_record",
                              "p_max", "tol", "samples_per_tau", "exponents", "max_periods")}


def _map_points(scene, s, part, points, threads):
    from stickslip.paper.hysteretic_map import hysteretic_response_points

    return hysteretic_response_points(points["u_y"], points["Omega"], **_map_run(s))


def _map_reduce(scene, s, part, ds):
    from stickslip.paper.hysteretic_map import hysteretic_map_from_points

    return hysteretic_map_from_points(ds.load(), *_map_axes(s))


def _map_check(key, s):
    _check_pair(f"{key}.u_y", s["u_y"], lo=0, lo_open=True)
    _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)
    _check_z0(f"{key}.z0", s["z0"], s["u_y"][0], "the low end of u_y")
    _need(s["n_record"] >= 2 * s["p_max"], f"{key}.n_record",
          f"must be >= 2 p_max = {2 * s['p_max']} (each period confirmed over p_max "
          f"samples at least), got {s['n_record']}")


def _map_settings():
    from stickslip.paper.hysteretic_map import MAP_DEFAULTS as D
    from stickslip.paper.hysteretic_map import P_MAX_LIMIT

    return {
        "a": {**_A, "default": 10.0}, "eta": _PAPER_POINT["eta"],
        "zeta": {**_DASHPOT, "default": 0.0}, "alpha": _ALPHA, "z0": _Z0,
        "u_y": _pair("u_y range (log axis)", [0.2, 5.0],
                     item={"type": "number", "exclusiveMinimum": 0}),
        "Omega": _pair("Omega range (linear axis)", [0.05, 1.0],
                       item={"type": "number", "exclusiveMinimum": 0}),
        "n_u_y": _n(40), "n_Omega": _n(60),
        "n_transient": {**_PERIODS, "default": D["n_transient"]},
        "n_record": {"type": "integer", "minimum": 2, "maximum": 100000,
                     "default": D["n_record"],
                     "description": "recorded forcing periods (>= 2 p_max)"},
        "p_max": {"type": "integer", "minimum": 1, "maximum": P_MAX_LIMIT,
                  "default": D["p_max"], "description": "the largest period looked for"},
        "tol": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1,
                "default": D["tol"],
                "description": "the section repeats within tol (1 + max |(x, v, z)|)"},
        "samples_per_tau": {"type": "number", "minimum": 1, "maximum": 10000,
                            "default": D["samples_per_tau"],
                            "description": "samples of x per unit of tau for the peak |x|"},
        "exponents": {"type": "boolean", "default": False,
                      "description": "also classify every point (response, largest "
                                     "Lyapunov exponent; about doubles the cost)"},
        "max_periods": _MAX_PERIODS,
    }


register(SceneKind(
    name="hysteretic_response_map",
    kernels=lambda s: frozenset({"pwl"}),
    description="settled responses of the block on a bilinear hysteretic spring over "
                "(u_y, Omega): the section's period, yields per period, stick fraction, "
                "peak |x|",
    settings=_map_settings(), group="studies",
    caption="Beyond the paper (its future work): the block on a bilinear hysteretic spring "
            "(post-yield ratio alpha) over the yield displacement u_y (log axis) and the "
            "frequency ratio Omega, from x = v = 0 with the plastic part at z0. Left: the "
            "smallest period of the section (x, v, z) at forcing phase 0 within the "
            "record (none: not periodic within it); then the spring's yield starts per "
            "forcing period and, with exponents, the largest Lyapunov exponent per "
            "forcing period from the classification on the section of (x, v, z).",
    required_variables=frozenset({"period", "yields_per_period", "stick_fraction",
                                  "peak_abs_x", "status"}),
    grid=_map_grid, compute_points=_map_points, reduce=_map_reduce, check=_map_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.hysteretic_map",
                                   "plot_hysteretic_response_map")),)))
