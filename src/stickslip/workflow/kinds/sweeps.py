"""Scene kinds of parameter sweeps: ``sweep`` (1-D or 2-D, chunked) and ``bifurcation``
(Fig. 7-10)."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register)

# --- sweep: the general parameter study -------------------------------------

def _sweep_grid(s, part):
    from .. import sweeps

    return sweeps.flat_grid(s, part)


def _sweep_points(scene, s, part, points, threads):
    from .. import sweeps

    return sweeps.compute_points(scene, s, part, points, threads)


def _sweep_reduce(scene, s, part, ds):
    from .. import sweeps

    return sweeps.reduce_points(scene, s, part, ds)


def _sweep_check(key, s):
    from .. import sweeps

    sweeps.check_sweep(key, s)


def _sweep_kernels(s):
    """The extended model's kernels where the grid names one of its parameters."""
    from .. import sweeps

    return frozenset({"extended"}) if set(s["grid"]) & set(sweeps.EXTENDED) else frozenset()


def _plot_sweep(datasets, s):
    from stickslip.paper import plotting

    return plotting.sweep_figure(_one(datasets), **(s.get("plot") or {}))


_SWEEP_CAPTION = ("Parameter sweep: a 1-D sweep draws the bifurcation-style diagram (slide "
                  "ends: red keeps sliding, blue sticking starts, black crosses sticks for "
                  "ever) above a strip of the classified response and the largest Lyapunov "
                  "exponent; a 2-D sweep draws a map of the chosen variable, a third swept "
                  "parameter becomes facets.")


def _register_sweep():
    from .. import sweeps

    register(SceneKind(
        name="sweep", description="a grid over a, Omega, eta, x0, v0, ... with chosen outputs",
        settings=sweeps.sweep_schema(), required=("grid",), optional=sweeps.SWEEP_OPTIONAL,
        group="sweeps", plot_keys=("plot",), caption=_SWEEP_CAPTION,
        required_variables=frozenset({"status"}),
        grid=_sweep_grid, compute_points=_sweep_points, reduce=_sweep_reduce,
        check=_sweep_check, kernels=_sweep_kernels, figures=(FigureSpec(plot=_plot_sweep),),
        extra={"fill_values": sweeps.PAD_VALUES}))


_register_sweep()


# --- bifurcation (Fig. 7-10): a 1-D sweep ---------------------------------------

def _bifurcation_as_sweep(s):
    """The sweep a bifurcation scene is: its swept parameter over ``range``, ``n`` values."""
    grid = {k: s[k] for k in ("a", "Omega", "eta") if k in s}
    grid[s["swept"]] = {"lin": list(s["range"]), "n": s["n"]}
    return {"kind": "sweep", "grid": grid, "outputs": ["slide_end_x", "response", "lyapunov"],
            "n_transient": s["n_transient"], "n_record": s["n_record"], "strobe_phase": 0.0,
            "plot": {}}


def _pad_values():
    from .. import sweeps

    return sweeps.PAD_VALUES


def _bifurcation_check(key, s):
    sw = s["swept"]
    other = "Omega" if sw == "a" else "a"
    _need(sw not in s, f"{key}.{sw}", "the swept parameter must not also be fixed")
    _need(other in s, f"{key}.{other}", f"required when swept is {sw!r}")
    _check_pair(f"{key}.range", s["range"], lo=0, lo_open=sw == "Omega")
    _sweep_check(key, _bifurcation_as_sweep(s))


def _plot_bifurcation(datasets, s):
    from stickslip.paper import plotting

    return plotting.bifurcation(_one(datasets))


register(SceneKind(
    name="bifurcation", description="Fig. 7-10: slide-end positions against a or Omega "
                                    "(a 1-D sweep with slide_end_x, response, lyapunov)",
    settings={"swept": {"enum": ["a", "Omega"], "description": "the swept parameter"},
              "range": _pair("range of the swept parameter"),
              "n": {"type": "integer", "minimum": 1, "maximum": 10000000,
                    "description": "values of the swept parameter"},
              "a": _A, "Omega": _OMEGA, "eta": _ETA,
              "n_transient": {**_PERIODS, "default": 500},
              "n_record": {"type": "integer", "minimum": 8, "maximum": 1000000, "default": 100}},
    required=("swept", "range", "n", "eta"), optional=("a", "Omega"), group="sweeps",
    caption="Bifurcation diagram (Sec. 3.4): positions x/x_s where sliding phases end in the "
            "recorded periods after the transient; blue where sticking starts, red where the "
            "block keeps sliding, black crosses where it sticks for ever; homogeneous initial "
            "conditions. Below: the classified long-term response and the largest Lyapunov "
            "exponent of each point, so chaos shows where it is and nowhere else.",
    required_variables=frozenset({"slide_end_x", "slide_end_kind", "n_slide_ends", "status",
                                  "response", "lyapunov"}),
    grid=lambda s, part: _sweep_grid(_bifurcation_as_sweep(s), part),
    compute_points=lambda scene, s, part, points, threads: _sweep_points(
        scene, _bifurcation_as_sweep(s), part, points, threads),
    reduce=lambda scene, s, part, ds: _sweep_reduce(scene, _bifurcation_as_sweep(s), part, ds),
    check=_bifurcation_check, figures=(FigureSpec(plot=_plot_bifurcation),),
    extra={"fill_values": _pad_values()}))
