"""Scene kinds of continued orbits (issue 26): ``orbit_branch`` (a branch diagram) and
``boundary_curves`` (existence boundaries in (a, Omega) over the Fig. 6 maps)."""

from __future__ import annotations

import math

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register, _draw)

#: Continuation parameters a scene may name: (lower bound, included, upper bound).
#: (The same ranges as stickslip.continuation.orbit.PARAMETERS, which imports numba.)
_RANGES = {"a": (0.0, True, math.inf), "Omega": (0.0, False, math.inf),
           "eta": (0.0, True, 1.0), "zeta": (0.0, True, math.inf),
           "a_A": (0.0, True, math.inf)}


def _check_value(key, name, value):
    lo, lo_in, hi = _RANGES[name]
    ok = math.isfinite(value) and (value >= lo if lo_in else value > lo) and value <= hi
    rng = (f"in [{lo:g}, {hi:g}]" if hi < math.inf else
           (f">= {lo:g}" if lo_in else f"> {lo:g}"))
    _need(ok, key, f"a value of {name} must be {rng}, got {value!r}")


def _check_steps(key, s, names):
    lo, mid, hi = (s.get(n) for n in names)
    if None in (lo, mid, hi):
        return
    _need(lo <= mid <= hi, f"{key}.{names[1]}", f"need {names[0]} <= {names[1]} <= {names[2]}, got "
          f"{lo!r}, {mid!r}, {hi!r}")


_POS = {"type": "number", "exclusiveMinimum": 0}
_CONT_OPTIONS = {
    "step": {**_POS, "maximum": 1.0, "default": 0.01,
             "description": "initial pseudo-arclength step in (x, v, parameter)"},
    "max_step": {**_POS, "maximum": 1.0, "default": 0.05, "description": "largest step"},
    "min_step": {**_POS, "maximum": 1.0, "default": 1e-7, "description": "smallest step"},
    "max_steps": {"type": "integer", "minimum": 1, "maximum": 100000, "default": 2000,
                  "description": "bound on continuation steps (accepted or refused)"},
}


# --- orbit_branch ----------------------------------------------------------------

def _branch_check(key, s):
    par = s["parameter"]
    _check_value(f"{key}.stop", par, s["stop"])
    start = s.get(par, 0.0)
    _need(s["stop"] != start, f"{key}.stop", f"must differ from the start value {par} = "
          f"{start!r}")
    _need(("x0" in s) == ("v0" in s), f"{key}.x0",
          "x0 and v0 must be given together (or neither: the settled response)")
    _check_steps(key, s, ("min_step", "step", "max_step"))


def _branch_compute(scene, s, part, log):
    from stickslip.continuation.studies import branch_study

    model = {k: s[k] for k in ("zeta", "a_A", "phi_A") if s.get(k)}
    ds = branch_study(s["a"], s["Omega"], s["eta"], parameter=s["parameter"], stop=s["stop"],
                      x0=s.get("x0"), v0=s.get("v0"), period=s.get("period"),
                      double_at_period_doubling=s["double_at_period_doubling"],
                      max_doublings=s["max_doublings"], step=s["step"],
                      max_step=s["max_step"], min_step=s["min_step"],
                      max_steps=s["max_steps"], **model)
    for b, reason in zip(ds["branch_id"].values, ds["branch_end_reason"].values):
        log(f"branch {int(b)} (period {int(ds['branch_period'][int(b)])}): {reason}")
    if ds.attrs["doubling_failures"]:
        log(f"no doubled orbit: {ds.attrs['doubling_failures']}")
    log(f"{ds.sizes['step']} points, {ds.attrs['kernel_runs']} kernel runs, "
        f"{ds.attrs['wall_time_s']:.2f} s")
    return ds


register(SceneKind(
    name="orbit_branch",
    description="a periodic orbit continued in one parameter (stickslip.continue_orbit): "
                "branch diagram with stability and the located bifurcations",
    settings={"a": _A, "Omega": _OMEGA, "eta": _ETA,
              "zeta": {"type": "number", "minimum": 0, "default": 0.0,
                       "description": "dashpot ratio zeta (extended model)"},
              "a_A": {"type": "number", "minimum": 0, "default": 0.0,
                      "description": "spring-support amplitude (extended model, Omega_A = "
                                     "Omega)"},
              "phi_A": {"type": "number", "minimum": 0, "exclusiveMaximum": 2 * math.pi,
                        "default": 0.0, "description": "spring-support phase"},
              "parameter": {"enum": sorted(_RANGES),
                            "description": "the continuation parameter"},
              "stop": {"type": "number", "description": "end value of the parameter"},
              "x0": {"type": "number", "description": "guess of the orbit's position at "
                                                      "forcing phase 0 (default: the "
                                                      "response settled from rest)"},
              "v0": {"type": "number", "description": "guess of its velocity"},
              "period": {"type": "integer", "minimum": 1, "maximum": 64,
                         "description": "period in forcing periods (default: the "
                                        "classifier's, or 1 with x0, v0)"},
              **_CONT_OPTIONS,
              "double_at_period_doubling": {
                  "type": "boolean", "default": False,
                  "description": "switch to the doubled orbit at each located period "
                                 "doubling and continue it too"},
              "max_doublings": {"type": "integer", "minimum": 1, "maximum": 8, "default": 2,
                                "description": "at most this many doubled branches"}},
    required=("a", "Omega", "eta", "parameter", "stop"), optional=("x0", "v0", "period"),
    group="continuation",
    caption="A periodic orbit continued in one parameter (pseudo-arclength on the phase-0 "
            "stroboscopic map, exact monodromy through every event; docs/continuation.md): "
            "the orbit's points on the section x against the parameter, stable solid, "
            "unstable dashed, every located bifurcation marked with its parameter value "
            "(folds, period doublings, grazings and other event-structure boundaries "
            "solved for, not stepped over); below, the largest multiplier modulus. Every "
            "point is a fixed point verified by an independent simulation.",
    required_variables=frozenset({"x", "v", "period", "x_orbit", "max_multiplier", "stable",
                                  "signature", "bifurcation", "residual", "branch"}),
    compute=_branch_compute, check=_branch_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.continuation_figures", "branch_diagram")),)))


# --- boundary_curves -----------------------------------------------------------------

_CURVE = {
    "type": "object", "additionalProperties": False,
    "required": ["a", "Omega", "parameter", "toward", "stop"],
    "properties": {
        "a": {**_A, "description": "a of a point on the orbit's branch"},
        "Omega": {**_OMEGA, "description": "Omega of that point"},
        "parameter": {"enum": ["a", "Omega"],
                      "description": "the parameter the boundary is located in at each "
                                     "curve point (the other one is stepped)"},
        "toward": {"type": "number", "description": "the orbit is continued in parameter "
                                                    "towards this value to its boundary"},
        "stop": {"type": "number", "description": "end value of the other parameter"},
        "kind": {"enum": ["event", "fold", "branch_point", "period_doubling",
                          "neimark_sacker"], "default": "event",
                 "description": "the boundary followed: the first event-structure end "
                                "(event) or a smooth bifurcation"},
        "x0": {"type": "number"}, "v0": {"type": "number"},
        "period": {"type": "integer", "minimum": 1, "maximum": 64},
        "step": {**_POS, "default": 0.01,
                 "description": "initial step in parameter while the orbit is continued "
                                "to its boundary (smaller for a narrow window)"},
        "step2": {**_POS, "description": "initial step in the curve parameter"},
        "min_step2": {**_POS}, "max_step2": {**_POS},
        "max_points": {"type": "integer", "minimum": 1, "maximum": 100000},
        "label": {"type": "string", "description": "legend text"}},
}


def _curves_check(key, s):
    _check_pair(f"{key}.a", s["a"], lo=0, lo_open=True)
    _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)
    for i, c in enumerate(s["curves"]):
        k = f"{key}.curves.{i}"
        par = c["parameter"]
        other = "Omega" if par == "a" else "a"
        _check_value(f"{k}.toward", par, c["toward"])
        _need(c["toward"] != c[par], f"{k}.toward", f"must differ from the start value "
              f"{par} = {c[par]!r}")
        _check_value(f"{k}.stop", other, c["stop"])
        _need(c["stop"] != c[other], f"{k}.stop", f"must differ from the start value "
              f"{other} = {c[other]!r}")
        _need(("x0" in c) == ("v0" in c), f"{k}.x0", "x0 and v0 must be given together "
              "(or neither: the settled response)")
        _check_steps(k, c, ("min_step2", "step2", "max_step2"))
    if s["zoom"]:
        _need(set(s["zoom"]) == {"a", "Omega"}, f"{key}.zoom",
              f"needs both a and Omega ranges, got {sorted(s['zoom'])}")
        _check_pair(f"{key}.zoom.a", s["zoom"]["a"], lo=0, lo_open=True)
        _check_pair(f"{key}.zoom.Omega", s["zoom"]["Omega"], lo=0, lo_open=True)


def _curves_compute(scene, s, part, log):
    from stickslip.continuation.studies import boundary_study
    from stickslip.paper import scenes

    ds = boundary_study(s["eta"], [dict(c) for c in s["curves"]])
    for i in ds["curve_id"].values:
        log(f"curve {int(i)} ({ds['curve_label'].values[i]}): "
            f"{int((ds['curve'] == i).sum())} points, {int(ds['curve_kernel_runs'][i])} "
            f"kernel runs, {float(ds['curve_wall_time'][i]):.2f} s; "
            f"{ds['curve_end_reason'].values[i]}")
    # Fig. 6's maps of this eta in the same file, on their own (map_a, map_Omega) grid
    maps = scenes.reference_maps(tuple(s["a"]), tuple(s["Omega"]), s["n_a"], s["n_Omega"],
                                 [s["eta"]]).isel(eta=0, drop=True)
    maps = maps.rename({"a": "map_a", "Omega": "map_Omega"})
    return ds.merge(maps, combine_attrs="override")


def _curves_links(scene, s, config):
    """The classified map the figure draws over: ``{"classified": (scene, "main")}``."""
    name = s["classified_map"]
    if not name:
        return {}
    key = f"config key scenes.{scene}.classified_map"
    others = config["scenes"]
    maps = sorted(n for n, o in others.items() if o["kind"] == "map_comparison")
    if name not in others or others[name]["kind"] != "map_comparison":
        raise ConfigError(f"{key}: no map_comparison scene {name!r}; the config has "
                          f"{', '.join(maps) or 'none'}")
    etas = others[name]["eta"]
    if not any(abs(e - s["eta"]) <= 1e-12 for e in etas):
        raise ConfigError(f"{key}: scene {name} has no panel at eta = {s['eta']!r} (its "
                          f"eta: {etas})")
    return {"classified": (name, "main")}


def _plot_curves(datasets, s):
    from stickslip.paper.continuation_figures import boundary_curves

    return boundary_curves(datasets["main"], classified=datasets.get("classified"),
                           zoom=s["zoom"] or None)


register(SceneKind(
    name="boundary_curves",
    description="existence boundaries of periodic orbits continued in (a, Omega) for one "
                "eta (stickslip.continue_boundary), over the Fig. 6 maps",
    settings={"eta": _ETA,
              "curves": {"type": "array", "minItems": 1, "maxItems": 32, "items": _CURVE,
                         "description": "the curves, each from a point on an orbit's branch"},
              "a": _pair("a range of the maps (log axis)", [0.1, 100.0], item=_A_POS),
              "Omega": _pair("Omega range of the maps (log axis)", [0.05, 10.0],
                             item=_OMEGA),
              "n_a": _n(300), "n_Omega": _n(400),
              "classified_map": {"type": "string", "default": "",
                                 "description": "a map_comparison scene of this config "
                                                "whose classified responses the curves "
                                                "are drawn over too (empty: none)"},
              "zoom": {"type": "object", "default": {}, "additionalProperties": False,
                       "properties": {"a": _pair("a range", item=_A_POS),
                                      "Omega": _pair("Omega range", item=_OMEGA)},
                       "description": "a further panel over this window (linear axes); "
                                      "empty: none"}},
    required=("eta", "curves"), group="continuation",
    plot_keys=("classified_map", "zoom"),
    caption="Existence boundaries of periodic orbits in the a-Omega plane, continued "
            "(each point solved for to 1e-10 in the parameter, docs/continuation.md), over "
            "the analytic maps of Fig. 6 (blue: endless sticking possible (11), pink: the "
            "symmetric sliding cycle (17), dashed green: the locus (22)) and, where the "
            "config names a map_comparison scene, over its classified responses.",
    required_variables=frozenset({"a", "Omega", "x", "v", "boundary", "bifurcation",
                                  "residual", "curve", "curve_label", "curve_end_reason",
                                  "sticking_possible", "sliding_possible", "locus_a"}),
    compute=_curves_compute, check=_curves_check,
    figures=(FigureSpec(plot=_plot_curves),),
    extra={"figure_inputs": _curves_links}))
