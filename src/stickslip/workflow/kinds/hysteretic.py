"""Scene kinds of the hysteretic spring (the paper's future work): bifurcation diagrams."""

from __future__ import annotations

from ..scene_kind import (_PAPER_POINT, FigureSpec, SceneKind, _check_pair, _draw, _n, _pair,
                          _run_lengths, register)

#: (lower bound, open, upper bound) of each swept parameter's range
_SWEPT_RANGES = {"Omega": (0.0, True, None), "u_y": (0.0, True, None), "alpha": (0.0, False, 1.0)}


def _bifurcation_compute(scene, s, part, log):
    import numpy as np

    from stickslip.paper.hysteretic import hysteretic_bifurcation

    values = np.linspace(*s["range"], s["n"])
    ds = hysteretic_bifurcation(s["swept"], values, a=s["a"], Omega=s["Omega"], eta=s["eta"],
                                zeta=s["zeta"], alpha=s["alpha"], u_y=s["u_y"],
                                n_transient=s["n_transient"], n_record=s["n_record"])
    log(f"{values.size} points, {int(ds.n_yield_starts.sum())} yield starts recorded")
    return ds


def _bifurcation_check(key, s):
    lo, lo_open, hi = _SWEPT_RANGES[s["swept"]]
    _check_pair(f"{key}.range", s["range"], lo=lo, lo_open=lo_open, hi=hi)


register(SceneKind(
    name="hysteretic_bifurcation",
    kernels=lambda s: frozenset({"pwl"}),
    description="slide-end positions of the block on a bilinear hysteretic spring against "
                "Omega, u_y or alpha (Fig. 7's layout)",
    settings={**_PAPER_POINT,
              "alpha": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.1,
                        "description": "post-yield stiffness ratio of the spring"},
              "u_y": {"type": "number", "exclusiveMinimum": 0, "default": 1.0,
                      "description": "yield displacement u_y/x_s"},
              "swept": {"enum": sorted(_SWEPT_RANGES), "default": "Omega",
                        "description": "the parameter along the horizontal axis"},
              "range": _pair("range of the swept parameter", [0.05, 1.0]), "n": _n(96),
              **_run_lengths(150, 30, record_min=1)},
    group="studies",
    caption="Beyond the paper (its future work): the block on a bilinear hysteretic spring "
            "(post-yield ratio alpha, yield displacement u_y), slide-end positions in the "
            "recorded periods (red: keeps sliding, blue: sticking starts), from rest with "
            "z = 0; the strip below counts the spring's yield starts per period.",
    required_variables=frozenset({"x_tilde", "sticks", "n_slide_ends", "n_yield_starts",
                                  "status"}),
    compute=_bifurcation_compute, check=_bifurcation_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.hysteretic",
                                   "plot_hysteretic_bifurcation")),)))
