"""Scene kinds of single runs: ``time_history`` and ``phase_portrait`` (Fig. 11-16)."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register)

# --- time_history / phase_portrait (Fig. 11-16) ----------------------------

def _history_case(scene, s, part):
    """One dataset per case, shared by the time-history and phase-portrait figures."""
    return (f"a{s['a']:g}_Omega{s['Omega']:g}_eta{s['eta']:.6g}_t{s['t_end']:g}"
            f"_dt{s['dt']:g}")


def _history_compute(scene, s, part, log):
    from stickslip.paper import scenes

    ds = scenes.history_dataset(s["a"], s["Omega"], s["eta"], t_end=s["t_end"], dt=s["dt"])
    log(f"{ds.sizes['t']} samples")
    return ds


def _history_check(key, s):
    _need(s["dt"] < s["t_end"], f"{key}.dt", "must be smaller than t_end")
    _need(s["last"] <= s["t_end"], f"{key}.last", "must not exceed t_end")
    n = s["t_end"] / s["dt"]
    _need(n <= 5e7, f"{key}.dt", f"asks for {n:.3g} samples; the limit is 5e7")


def _plot_time_history(datasets, s):
    from stickslip.paper import plotting

    return plotting.time_history(_one(datasets), last=s["last"])


def _plot_phase_portrait(datasets, s):
    from stickslip.paper import plotting

    return plotting.phase_portrait(_one(datasets), last=s["last"])


_HISTORY_SETTINGS = {
    "a": _A, "Omega": _OMEGA, "eta": _ETA,
    "t_end": _num("horizon in tau", exclusiveMinimum=0, default=1000.0),
    "dt": _num("sampling step in tau", exclusiveMinimum=0, default=0.02),
    "last": _num("time units drawn at the end (figure only)", exclusiveMinimum=0,
                 default=60.0),
}

#: (kind, description, caption, required variables, figure) of the two single-run kinds
_HISTORY_KINDS = (
    ("time_history", "Fig. 11/13/15: position and velocity against time",
     "Time history (Sec. 4): the last time units of position and velocity, with the "
     "support's motion dashed and sticking phases shaded.",
     {"x", "v", "sticking", "x_base", "v_base"}, _plot_time_history),
    ("phase_portrait", "Fig. 12/14/16: phase portrait and a 3-D view",
     "Phase portrait (Sec. 4): the whole run from t = 0 and a 3-D view (t, x, v) of "
     "its last time units.",
     {"x", "v", "sticking"}, _plot_phase_portrait),
)

for _name, _description, _caption, _variables, _plot in _HISTORY_KINDS:
    register(SceneKind(
        name=_name, description=_description, settings=_HISTORY_SETTINGS,
        required=("a", "Omega", "eta"), group="histories", dataset_id=_history_case,
        plot_keys=("kind", "last"), caption=_caption, required_variables=frozenset(_variables),
        compute=_history_compute, check=_history_check, figures=(FigureSpec(plot=_plot),)))
