"""The scene kinds: what each kind of scene computes, stores, draws and archives.

This module is the only place where a kind's settings and their defaults live.
A *scene* is an entry of the config's ``scenes`` mapping; its name is free (any
identifier) and its ``kind`` decides what it is.  Each :class:`SceneKind` states

* ``settings`` -- a JSON-schema fragment per setting, each with its default
  unless it is ``required``; the config schema is generated from these
  (:func:`config_schema`) and resolved configs carry every default
  (:func:`resolve_config`);
* ``group`` and ``dataset_id`` -- the datasets it writes,
  ``{results}/data/{group}/{dataset_id}.nc`` (one per ``part``);
* how it computes them: ``compute`` (one job per dataset) or ``grid`` +
  ``compute_points`` + ``reduce`` (chunked sweeps, one job per chunk);
* ``figures`` -- how each figure is drawn from the datasets alone;
* ``tables`` -- optional tables written next to the figures;
* ``caption``, ``required_variables`` (what ``stickslip verify`` checks) and
  ``plot_keys`` (settings that change only the figures; every other setting
  is part of the data's settings hash, :func:`settings_hash`).

Adding a kind means adding one :class:`SceneKind` to :data:`KINDS` (with
:func:`register`); the Snakemake rules, the config schema, the archive and
``verify`` read everything from here.  Nothing in this module imports numba:
the plot rules and ``verify`` stay light.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["ConfigError", "StaleDatasetError", "SceneKind", "FigureSpec", "KINDS", "register",
           "GLOBAL_SETTINGS", "config_schema", "resolve_config", "scene_settings",
           "data_settings", "settings_hash", "check_settings_hash", "kind_of", "canonical"]

SCENE_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


from ..params import ParameterError  # noqa: E402,F401  (light: numpy only; re-exported)
from .errors import ConfigError  # noqa: E402  (defined below the kind families)


class StaleDatasetError(ConfigError):
    """A dataset was computed from other settings than its scene's current ones."""


# ---------------------------------------------------------------------------
# the declaration of a kind
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class FigureSpec:
    """One figure of a scene: ``{results}/figures/{scene}{suffix}.png`` and ``.pdf``.

    ``plot(datasets, settings)`` gets the scene's datasets (``{part: Dataset}``,
    only the parts in ``parts(settings)``) and returns a matplotlib figure.
    """

    plot: Callable
    suffix: str = ""
    parts: Callable = lambda settings: ("main",)
    caption: str | None = None


@dataclass(frozen=True)
class SceneKind:
    """Everything the workflow knows about one kind of scene (see the module docs)."""

    name: str
    description: str
    settings: dict
    group: str
    caption: str
    required_variables: frozenset
    figures: tuple
    required: tuple = ()
    optional: tuple = ()                     # settings without a default that may be absent
    compute: Callable | None = None          # (scene, settings, part, log) -> Dataset
    grid: Callable | None = None             # (settings, part) -> {name: flat array}
    compute_points: Callable | None = None   # (scene, settings, part, points, threads) -> ds
    reduce: Callable | None = None           # (scene, settings, part, ds along point) -> ds
    parts: Callable = lambda settings: ("main",)
    dataset_id: Callable = None              # (scene, settings, part) -> str
    tables: Callable | None = None           # (scene, settings, datasets, out_dir, log)
    tables_caption: str | None = None
    check: Callable | None = None            # (key, settings) -> None or raise ConfigError
    plot_keys: tuple = ()
    needs_solver: bool = True
    extra: dict = field(default_factory=dict)

    @property
    def chunked(self) -> bool:
        return self.grid is not None

    def dataset_name(self, scene, settings, part="main"):
        if self.dataset_id is not None:
            return self.dataset_id(scene, settings, part)
        return scene if part == "main" else f"{scene}_{part}"

    def schema(self):
        props = {"kind": {"const": self.name}}
        props.update(self.settings)
        return {"type": "object", "additionalProperties": False, "description": self.description,
                "required": ["kind", *self.required], "properties": props}

    def defaults(self):
        return {k: copy.deepcopy(v["default"]) for k, v in self.settings.items() if "default" in v}


KINDS: dict[str, SceneKind] = {}


def register(kind: SceneKind) -> SceneKind:
    """Add a kind to :data:`KINDS` (its name must be new)."""
    if kind.name in KINDS:
        raise ValueError(f"scene kind {kind.name!r} is registered twice")
    for key, prop in kind.settings.items():
        if key not in kind.required + kind.optional and "default" not in prop:
            raise ValueError(f"kind {kind.name}: setting {key!r} needs a default or must be "
                             f"required")
    KINDS[kind.name] = kind
    return kind


# ---------------------------------------------------------------------------
# global settings and the config schema
# ---------------------------------------------------------------------------

GLOBAL_SETTINGS = {
    "results": {"type": "string", "default": "results", "description": "output root"},
    "chunk_size": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 250,
                   "description": "parameter points per chunk job"},
    "threads": {"type": "integer", "minimum": 1, "maximum": 1024, "default": 1,
                "description": "numba threads per compute job (1: one job per core keeps the "
                               "classifier's numpy part parallel as well)"},
    "numba_cache_dir": {"type": "string", "default": ".numba_cache"},
    "dask": {
        "type": "object", "additionalProperties": False,
        "default": {"scheduler": "threads", "workers": 2},
        "properties": {
            "scheduler": {"type": "string", "default": "threads",
                          "description": '"threads", "synchronous", "processes", '
                                         '"local_cluster" or a scheduler address'},
            "workers": {"type": "integer", "minimum": 1, "maximum": 1024, "default": 2}}},
}


def config_schema():
    """The JSON schema of a config (``workflow/schemas/config.schema.yaml`` is this, dumped)."""
    _load_kinds()
    defs = {name: k.schema() for name, k in sorted(KINDS.items())}
    scene = {"type": "object", "required": ["kind"],
             "properties": {"kind": {"enum": sorted(KINDS)}},
             "allOf": [{"if": {"properties": {"kind": {"const": n}}},
                        "then": {"$ref": f"#/$defs/{n}"}} for n in sorted(KINDS)]}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "description": "stickslip pipeline configuration (all parameters dimensionless); "
                       "generated from stickslip.workflow.registry -- do not edit by hand",
        "type": "object", "additionalProperties": False, "required": ["scenes"],
        "properties": {**copy.deepcopy(GLOBAL_SETTINGS),
                       "scenes": {"type": "object", "minProperties": 1,
                                  "propertyNames": {"pattern": SCENE_NAME.pattern},
                                  "additionalProperties": scene}},
        "$defs": defs,
    }


def _path(prefix, error):
    parts = [prefix] + [str(p) for p in error.absolute_path]
    return ".".join(p for p in parts if p)


def _validate(instance, schema, prefix):
    import jsonschema

    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(instance),
                    key=lambda e: (list(map(str, e.absolute_path)), e.message))
    if errors:
        e = jsonschema.exceptions.best_match(errors)
        key = _path(prefix, e)
        if e.validator == "additionalProperties":
            extra = sorted(set(e.instance) - set(e.schema.get("properties", {})))
            key = ".".join(x for x in (key, extra[0] if extra else "") if x)
            allowed = ", ".join(sorted(e.schema.get("properties", {})))
            raise ConfigError(f"config key {key}: unknown setting; allowed: {allowed}")
        if e.validator == "oneOf":
            inst = e.instance
            branch = [c for c in e.context if isinstance(inst, dict) and any(
                k in e.schema["oneOf"][c.relative_schema_path[0]].get("required", ())
                for k in inst if k != "n")]
            if branch:
                c = branch[0]
                raise ConfigError(f"config key {_path(prefix, c)}: {c.message}")
            raise ConfigError(f"config key {key}: must be one number, a list of numbers, "
                              f"{{lin: [low, high], n: N}} or {{log: [low, high], n: N}}; "
                              f"got {inst!r}")
        raise ConfigError(f"config key {key or '(top level)'}: {e.message}")


def _coerce(value, schema):
    """Numbers declared ``number`` become floats, so ``10`` and ``10.0`` hash alike."""
    t = schema.get("type")
    if t == "number" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if t == "array" and isinstance(value, list) and isinstance(schema.get("items"), dict):
        return [_coerce(v, schema["items"]) for v in value]
    return value


def canonical(obj):
    """A copy with every mapping's keys sorted (its ``repr`` and JSON are order-free)."""
    if isinstance(obj, dict):
        return {k: canonical(obj[k]) for k in sorted(obj)}
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    return obj


def resolve_config(config):
    """Validate a config and return a copy with every default filled in.

    Parsing only: nothing is read from or written to disk.

    Raises
    ------
    ConfigError
        Naming the first offending key (``scenes.<name>.<setting>``) and what is allowed.
    """
    _load_kinds()
    if not isinstance(config, dict):
        raise ConfigError("config: must be a mapping")
    glob = {k: v for k, v in config.items() if k != "scenes"}
    _validate(glob, {"type": "object", "additionalProperties": False,
                     "properties": {**GLOBAL_SETTINGS, "scenes": {}}}, "")
    out = {}
    for key, prop in GLOBAL_SETTINGS.items():
        val = copy.deepcopy(config.get(key, prop.get("default")))
        if prop.get("type") == "object" and isinstance(val, dict):
            val = {**{k: p["default"] for k, p in prop["properties"].items()}, **val}
        out[key] = val
    scenes = config.get("scenes")
    if not isinstance(scenes, dict) or not scenes:
        raise ConfigError("config key scenes: at least one scene is required")
    out["scenes"] = {}
    for name, s in scenes.items():
        key = f"scenes.{name}"
        if not SCENE_NAME.match(str(name)):
            raise ConfigError(f"config key {key}: a scene name must be an identifier "
                              f"(letters, digits, _), got {name!r}")
        if not isinstance(s, dict) or "kind" not in s:
            raise ConfigError(f"config key {key}.kind: required; one of {sorted(KINDS)}")
        if s["kind"] not in KINDS:
            raise ConfigError(f"config key {key}.kind: unknown kind {s['kind']!r}; "
                              f"known kinds: {', '.join(sorted(KINDS))}")
        kind = KINDS[s["kind"]]
        _validate(s, kind.schema(), key)
        res = kind.defaults()
        res.update(copy.deepcopy(s))
        res = {k: _coerce(v, kind.settings.get(k, {})) for k, v in res.items()}
        if kind.check is not None:
            kind.check(key, res)
        out["scenes"][name] = canonical(res)
    return out


def kind_of(settings) -> SceneKind:
    _load_kinds()
    return KINDS[settings["kind"]]


def scene_settings(config, scene):
    """The resolved settings of one scene (``config`` may be raw or resolved)."""
    scenes = config.get("scenes") or {}
    if scene not in scenes:
        raise ConfigError(f"config key scenes.{scene}: no such scene; the config has "
                          f"{', '.join(sorted(scenes)) or 'none'}")
    return resolve_config(config)["scenes"][scene]


def data_settings(settings):
    """The settings a scene's datasets depend on (every setting but the kind's plot keys)."""
    kind = kind_of(settings)
    return canonical({k: v for k, v in settings.items() if k not in kind.plot_keys})


def settings_hash(settings) -> str:
    """Hash of a scene's data settings; stored as ``config_hash`` in each of its datasets."""
    from ..io import config_hash

    return config_hash(data_settings(settings))


def check_settings_hash(attrs, scene, settings, what):
    """Refuse a dataset whose settings hash is not the scene's current one.

    Raises
    ------
    StaleDatasetError
        Naming the scene, the file and both hashes.
    """
    want = settings_hash(settings)
    got = attrs.get("config_hash")
    if got != want:
        raise StaleDatasetError(
            f"scene {scene}: {what} was computed with settings hash {got}, but the scene's "
            f"current settings hash is {want}; recompute it (snakemake reruns it when its "
            f"params changed)")


def _load_kinds():
    """Kinds are registered at import (below); kept as a hook for kinds defined elsewhere."""


# ===========================================================================
# the built-in kinds
# ===========================================================================
# Each adapter imports what it needs when called, so reading this module (the
# config schema, verify, the plot rules) never loads the solver.

def _num(desc, **kw):
    return {"type": "number", "description": desc, **kw}


def _pair(desc, default=None, item=None):
    p = {"type": "array", "minItems": 2, "maxItems": 2, "items": item or {"type": "number"},
         "description": desc}
    if default is not None:
        p["default"] = default
    return p


_A = {"type": "number", "minimum": 0, "description": "a = A/x_s, >= 0"}
_A_POS = {"type": "number", "exclusiveMinimum": 0, "description": "a > 0 (log axis)"}
_OMEGA = {"type": "number", "exclusiveMinimum": 0, "description": "Omega = omega_b/omega, > 0"}
_ETA = {"type": "number", "minimum": 0, "maximum": 1, "description": "eta = F_k/F_s in [0, 1]"}
_PERIODS = {"type": "integer", "minimum": 0, "maximum": 10000000}


def _n(default, lo=2, desc="grid size"):
    return {"type": "integer", "minimum": lo, "maximum": 100000, "default": default,
            "description": desc}


def _need(cond, key, msg):
    if not cond:
        raise ConfigError(f"config key {key}: {msg}")


def _check_pair(key, pair, lo=None, lo_open=False, hi=None):
    _need(pair[0] < pair[1], key, f"range must be increasing [low, high], got {pair}")
    for v in pair:
        if lo is not None:
            ok = v > lo if lo_open else v >= lo
            _need(ok, key, f"values must be {'>' if lo_open else '>='} {lo}, got {pair}")
        if hi is not None:
            _need(v <= hi, key, f"values must be <= {hi}, got {pair}")


def _one(datasets):
    return datasets["main"]


# --- stick_map (Fig. 5) ----------------------------------------------------

def _stick_map_compute(scene, s, part, log):
    from .. import scenes

    return scenes.stick_duration_map(tuple(s["alpha"]), tuple(s["lam"]), s["n_alpha"],
                                     s["n_lam"])


def _stick_map_check(key, s):
    _check_pair(f"{key}.alpha", s["alpha"])
    _check_pair(f"{key}.lam", s["lam"])


def _plot_fig05(datasets, s):
    from .. import plotting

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
    from .. import scenes

    return scenes.reference_maps(tuple(s["a"]), tuple(s["Omega"]), s["n_a"], s["n_Omega"],
                                 s["eta"])


def _check_a_omega_eta(key, s):
    _check_pair(f"{key}.a", s["a"], lo=0, lo_open=True)
    _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)


def _plot_fig06(datasets, s):
    from .. import plotting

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


# --- sweep: the general parameter study -------------------------------------

def _sweep_grid(s, part):
    from . import sweeps

    return sweeps.flat_grid(s, part)


def _sweep_points(scene, s, part, points, threads):
    from . import sweeps

    return sweeps.compute_points(scene, s, part, points, threads)


def _sweep_reduce(scene, s, part, ds):
    from . import sweeps

    return sweeps.reduce_points(scene, s, part, ds)


def _sweep_check(key, s):
    from . import sweeps

    sweeps.check_sweep(key, s)


def _plot_sweep(datasets, s):
    from .. import plotting

    return plotting.sweep_figure(_one(datasets), **(s.get("plot") or {}))


_SWEEP_CAPTION = ("Parameter sweep: a 1-D sweep draws the bifurcation-style diagram (slide "
                  "ends: red keeps sliding, blue sticking starts, black crosses sticks for "
                  "ever) above a strip of the classified response and the largest Lyapunov "
                  "exponent; a 2-D sweep draws a map of the chosen variable, a third swept "
                  "parameter becomes facets.")


def _register_sweep():
    from . import sweeps

    register(SceneKind(
        name="sweep", description="a grid over a, Omega, eta, x0, v0, ... with chosen outputs",
        settings=sweeps.sweep_schema(), required=("grid",), optional=sweeps.SWEEP_OPTIONAL,
        group="sweeps", plot_keys=("plot",), caption=_SWEEP_CAPTION,
        required_variables=frozenset({"status"}),
        grid=_sweep_grid, compute_points=_sweep_points, reduce=_sweep_reduce,
        check=_sweep_check, figures=(FigureSpec(plot=_plot_sweep),),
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
    from . import sweeps

    return sweeps.PAD_VALUES


def _bifurcation_check(key, s):
    sw = s["swept"]
    other = "Omega" if sw == "a" else "a"
    _need(sw not in s, f"{key}.{sw}", "the swept parameter must not also be fixed")
    _need(other in s, f"{key}.{other}", f"required when swept is {sw!r}")
    _check_pair(f"{key}.range", s["range"], lo=0, lo_open=sw == "Omega")
    _sweep_check(key, _bifurcation_as_sweep(s))


def _plot_bifurcation(datasets, s):
    from .. import plotting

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


# --- time_history / phase_portrait (Fig. 11-16) ----------------------------

def _history_case(scene, s, part):
    """One dataset per case, shared by the time-history and phase-portrait figures."""
    return (f"a{s['a']:g}_Omega{s['Omega']:g}_eta{s['eta']:.6g}_t{s['t_end']:g}"
            f"_dt{s['dt']:g}")


def _history_compute(scene, s, part, log):
    from .. import scenes

    ds = scenes.history_dataset(s["a"], s["Omega"], s["eta"], t_end=s["t_end"], dt=s["dt"])
    log(f"{ds.sizes['t']} samples")
    return ds


def _history_check(key, s):
    _need(s["dt"] < s["t_end"], f"{key}.dt", "must be smaller than t_end")
    _need(s["last"] <= s["t_end"], f"{key}.last", "must not exceed t_end")
    n = s["t_end"] / s["dt"]
    _need(n <= 5e7, f"{key}.dt", f"asks for {n:.3g} samples; the limit is 5e7")


def _plot_time_history(datasets, s):
    from .. import plotting

    return plotting.time_history(_one(datasets), last=s["last"])


def _plot_phase_portrait(datasets, s):
    from .. import plotting

    return plotting.phase_portrait(_one(datasets), last=s["last"])


_HISTORY_SETTINGS = {
    "a": _A, "Omega": _OMEGA, "eta": _ETA,
    "t_end": _num("horizon in tau", exclusiveMinimum=0, default=1000.0),
    "dt": _num("sampling step in tau", exclusiveMinimum=0, default=0.02),
    "last": _num("time units drawn at the end (figure only)", exclusiveMinimum=0,
                 default=60.0),
}

register(SceneKind(
    name="time_history", description="Fig. 11/13/15: position and velocity against time",
    settings=_HISTORY_SETTINGS, required=("a", "Omega", "eta"), group="histories",
    dataset_id=_history_case, plot_keys=("kind", "last"),
    caption="Time history (Sec. 4): the last time units of position and velocity, with the "
            "support's motion dashed and sticking phases shaded.",
    required_variables=frozenset({"x", "v", "sticking", "x_base", "v_base"}),
    compute=_history_compute, check=_history_check,
    figures=(FigureSpec(plot=_plot_time_history),)))

register(SceneKind(
    name="phase_portrait", description="Fig. 12/14/16: phase portrait and a 3-D view",
    settings=_HISTORY_SETTINGS, required=("a", "Omega", "eta"), group="histories",
    dataset_id=_history_case, plot_keys=("kind", "last"),
    caption="Phase portrait (Sec. 4): the whole run from t = 0 and a 3-D view (t, x, v) of "
            "its last time units.",
    required_variables=frozenset({"x", "v", "sticking"}),
    compute=_history_compute, check=_history_check,
    figures=(FigureSpec(plot=_plot_phase_portrait),)))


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
    from .. import plotting

    return plotting.map_comparison(_one(datasets))


def _plot_locus_fit(datasets, s):
    from .. import plotting
    from ..comparison import fit_locus

    return plotting.locus_fit(fit_locus(datasets["locus"]) if "locus" in datasets else None)


def _map_comparison_tables(scene, s, datasets, out_dir, log):
    from .. import io
    from ..comparison import compare_maps, tables_to_csv

    tables, checks, fit = compare_maps(datasets["main"], datasets.get("locus"))
    tables_to_csv(tables, checks, fit, out_dir)
    merged = tables.merge(checks)
    if fit is not None:
        merged = merged.merge(fit.rename({"eta": "locus_eta", "Omega": "locus_Omega"}))
    merged.attrs.update(io.cf_attrs(f"stickslip {scene}: comparison with the analytic maps",
                                    scene=scene, config=data_settings(s),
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


# --- trade_study ---------------------------------------------------------------

def _trade_study_compute(scene, s, part, log):
    from .. import trade_study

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
    from .. import trade_study

    trade_study.to_csv(datasets["main"], out_dir / "trade_study.csv")
    for row in trade_study.speedups(datasets["main"]):
        log(f"speedup {row}")


def _plot_pareto(datasets, s):
    from .. import plotting

    return plotting.pareto(_one(datasets))


register(SceneKind(
    name="trade_study", description="speed against accuracy of the exact solver and baselines",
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


# --- beyond the paper: dashpot and moving spring support (eq. 1) ---------------

_ZETA = {"type": "number", "minimum": 0, "description": "dashpot ratio zeta = c/(2 sqrt(km))"}


def _den_hartog_grid(s, part):
    import numpy as np

    Z, AA, OM = np.meshgrid(np.asarray(s["zeta"], dtype=float), np.geomspace(*s["a"], s["n_a"]),
                            np.geomspace(*s["Omega"], s["n_Omega"]), indexing="ij")
    return {"a": AA.ravel(), "Omega": OM.ravel(), "zeta": Z.ravel()}


def _den_hartog_points(scene, s, part, points, threads):
    from ..damped_studies import classify_viscous_points

    return classify_viscous_points(points["a"], points["Omega"], s["eta"], points["zeta"],
                                   n_transient=s["n_transient"], n_record=s["n_record"],
                                   threads=threads)


def _den_hartog_reduce(scene, s, part, ds):
    import numpy as np

    from ..damped_studies import viscous_maps_from_points

    ds = ds.load()
    ds.attrs.update({"n_transient": s["n_transient"], "n_record": s["n_record"]})
    return viscous_maps_from_points(ds, np.asarray(s["zeta"], dtype=float),
                                    np.geomspace(*s["a"], s["n_a"]),
                                    np.geomspace(*s["Omega"], s["n_Omega"]), s["eta"],
                                    Omega_range=tuple(s["Omega"]))


def _den_hartog_check(key, s):
    _check_pair(f"{key}.a", s["a"], lo=0, lo_open=True)
    _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)


def _plot_den_hartog(datasets, s):
    from ..damped_studies import plot_viscous_maps

    return plot_viscous_maps(_one(datasets))


def _den_hartog_tables(scene, s, datasets, out_dir, log):
    from ..damped_studies import den_hartog_disagreements, den_hartog_summary

    summary = den_hartog_summary(datasets["main"])
    summary.to_csv(out_dir / "den_hartog_summary.csv", index=False)
    den_hartog_disagreements(datasets["main"]).to_csv(out_dir / "den_hartog_disagreements.csv",
                                                      index=False)
    for row in summary.to_dict("records"):
        log(f"{row}")


register(SceneKind(
    name="den_hartog_viscous",
    description="responses over (a, Omega) for several dashpot ratios zeta with Den Hartog's "
                "combined Coulomb + viscous non-stop boundary",
    settings={"a": _pair("a range (log axis)", item=_A_POS),
              "Omega": _pair("Omega range (log axis)", item=_OMEGA),
              "n_a": _n(60), "n_Omega": _n(60), "eta": _ETA,
              "zeta": {"type": "array", "minItems": 1, "items": _ZETA,
                       "description": "dashpot ratios, one panel each"},
              "n_transient": {**_PERIODS, "default": 500},
              "n_record": {"type": "integer", "minimum": 16, "maximum": 1000000,
                           "default": 200}},
    required=("a", "Omega", "eta", "zeta"), group="sweeps",
    caption="Beyond the paper (eq. 1 with a dashpot, A fixed): simulated long-term responses "
            "from rest over (a, Omega) for each damping ratio zeta, with Den Hartog's "
            "combined Coulomb + viscous non-stop boundary a = eta g_zeta(Omega) (black; "
            "docs/physics.md) drawn over them.",
    tables_caption="Points where the simulation and Den Hartog's non-stop boundary disagree: "
                   "counts per zeta (summary) and the list (sliding below the boundary, or "
                   "not ending on the cycle above it).",
    required_variables=frozenset({"response", "nonstop_predicted", "a_boundary"}),
    grid=_den_hartog_grid, compute_points=_den_hartog_points, reduce=_den_hartog_reduce,
    check=_den_hartog_check, tables=_den_hartog_tables,
    figures=(FigureSpec(plot=_plot_den_hartog),)))


_SPRING_BASE = {"a": {**_A, "default": 10.0}, "Omega": {**_OMEGA, "default": 0.6},
                "eta": {**_ETA, "default": 0.3333333333333333},
                "zeta": {**_ZETA, "default": 0.0}}


def _no_undamped_resonance(key, s, omega_a):
    import numpy as np

    if s["zeta"] == 0:
        oa = np.atleast_1d(np.asarray(omega_a, dtype=float))
        _need(np.all(np.abs((1 - oa) * (1 + oa)) >= 1e-6), key,
              "with zeta = 0 Omega_A must stay 1e-6 away from 1 (undamped resonance of the "
              "spring support)")


def _spring_grid_omega_a(s):
    import numpy as np

    return np.unique(np.r_[np.geomspace(*s["Omega_A"], s["n_Omega_A"]), s["Omega"]])


def _spring_compute(scene, s, part, log):
    import numpy as np

    from .. import damped_studies

    return damped_studies.spring_support_study(
        a=s["a"], Omega=s["Omega"], eta=s["eta"], zeta=s["zeta"],
        a_A=np.linspace(*s["a_A"], s["n_a_A"]), Omega_A=_spring_grid_omega_a(s),
        n_transient=s["n_transient"], n_record=s["n_record"], threads=None)


def _spring_check(key, s):
    _check_pair(f"{key}.a_A", s["a_A"], lo=0)
    _check_pair(f"{key}.Omega_A", s["Omega_A"], lo=0, lo_open=True)
    _no_undamped_resonance(f"{key}.Omega_A", s, _spring_grid_omega_a(s))


def _plot_spring(datasets, s):
    from ..damped_studies import plot_spring_support_study

    return plot_spring_support_study(_one(datasets))


register(SceneKind(
    name="spring_support",
    description="long-term response against the spring support's amplitude a_A and "
                "frequency Omega_A (x_A = a_A sin(Omega_A tau))",
    settings={**_SPRING_BASE,
              "a_A": _pair("a_A range (linear axis)", [0.0, 8.0]), "n_a_A": _n(33),
              "Omega_A": _pair("Omega_A range (log axis; Omega is added)", [0.1, 2.0],
                               item=_OMEGA),
              "n_Omega_A": _n(39),
              "n_transient": {**_PERIODS, "default": 300},
              "n_record": {"type": "integer", "minimum": 16, "maximum": 1000000,
                           "default": 100}},
    group="studies",
    caption="Beyond the paper (eq. 1 with a moving spring support): long-term response from "
            "rest at a = 10, Omega = 0.6, eta = 1/3 against the amplitude a_A and frequency "
            "Omega_A of the spring support (dashed: Omega_A = Omega); right, the fraction of "
            "time spent sticking. Incommensurate Omega_A gives attracting two-frequency "
            "(quasi-periodic) responses.",
    required_variables=frozenset({"response", "lyapunov", "stick_fraction"}),
    compute=_spring_compute, check=_spring_check,
    figures=(FigureSpec(plot=_plot_spring),)))


def _spring_bifurcation_compute(scene, s, part, log):
    import numpy as np

    from .. import damped_studies

    return damped_studies.spring_support_bifurcation(
        np.linspace(*s["a_A"], s["n"]), a=s["a"], Omega=s["Omega"], eta=s["eta"],
        zeta=s["zeta"], Omega_A=s["Omega_A"], n_transient=s["n_transient"],
        n_record=s["n_record"], threads=None)


def _spring_bifurcation_check(key, s):
    _check_pair(f"{key}.a_A", s["a_A"], lo=0)
    _no_undamped_resonance(f"{key}.Omega_A", s, s["Omega_A"])


def _plot_spring_bifurcation(datasets, s):
    from ..damped_studies import plot_spring_support_bifurcation

    return plot_spring_support_bifurcation(_one(datasets))


register(SceneKind(
    name="spring_support_bifurcation",
    description="slide-end positions against the spring support's amplitude a_A",
    settings={**_SPRING_BASE,
              "Omega_A": {**_OMEGA, "default": 0.85},
              "a_A": _pair("a_A range", [0.0, 6.0]), "n": _n(241),
              "n_transient": {**_PERIODS, "default": 300},
              "n_record": {"type": "integer", "minimum": 1, "maximum": 1000000,
                           "default": 60}},
    group="studies",
    caption="Beyond the paper (eq. 1 with a moving spring support): slide-end positions in "
            "the recorded periods against the spring support's amplitude a_A at fixed "
            "Omega_A (red: keeps sliding, blue: sticking starts), a = 10, Omega = 0.6, "
            "eta = 1/3, from rest.",
    required_variables=frozenset({"x_tilde", "sticks", "n_slide_ends", "status"}),
    compute=_spring_bifurcation_compute, check=_spring_bifurcation_check,
    figures=(FigureSpec(plot=_plot_spring_bifurcation),)))
# --- claims_ledger -------------------------------------------------------------

def _claims_compute(scene, s, part, log):
    from .. import claims

    return claims.compute_ledger(s["level"], seed=s["seed"], log=log)


def _claims_tables(scene, s, datasets, out_dir, log):
    from .. import claims

    for path in claims.write_ledger_tables(datasets["main"], out_dir):
        log(f"wrote {path}")


def _plot_claims(datasets, s):
    from .. import claims

    return claims.plot_ledger(_one(datasets))


register(SceneKind(
    name="claims_ledger",
    description="every claim of the paper's Sec. 3-5 with its computed evidence and verdict",
    settings={"level": {"enum": ["quick", "full"], "default": "full",
                        "description": "claims.LEDGER_SETTINGS: quick (tests) or full (paper)"},
              "seed": {"type": "integer", "minimum": 0, "default": 20240503,
                       "description": "seed of the random sample points"}},
    group="studies",
    caption="Claims ledger (docs/claims.md): (a) largest Floquet multiplier modulus of the "
            "symmetric sliding cycle over the region of (17), with the simulated check "
            "points; (b) classified response and largest Lyapunov exponent along Omega at "
            "a = 10 with the (11), (12), (17) boundaries; (c) the same along a at "
            "Omega = 1/3, to large a.",
    tables_caption="Every claim of Sec. 3-5 with its verdict (confirmed / refined / not "
                   "reproduced) derived from the computed evidence (claims.csv, claims.md), "
                   "and the analytic boundaries at a = 10 next to the simulated changes of "
                   "response (claims_boundaries.csv).",
    required_variables=frozenset({"verdict", "evidence_value", "floquet_max",
                                  "omega_sweep_response", "a_sweep_lyapunov"}),
    compute=_claims_compute, tables=_claims_tables,
    figures=(FigureSpec(plot=_plot_claims),)))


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
    from ..basins import attractors

    ds = attractors(s["a"], s["Omega"], s["eta"], ics=_starts(s), **_settle_of(s))
    log(f"{ds.sizes['attractor']} attractors, basin sizes {ds['basin_size'].values.tolist()}")
    return ds


def _plot_basins(datasets, s):
    from ..attractor_plots import basins_figure

    return basins_figure(_one(datasets))


register(SceneKind(
    name="basins", description="coexisting attractors of one point and their basins",
    settings={"a": _A, "Omega": _OMEGA, "eta": _ETA, **_SETTLE_SETTINGS},
    required=("a", "Omega", "eta"), group="studies",
    caption="Basins of attraction over the start grid (x0, v0) at forcing phase 0: each "
            "start settled adaptively and grouped into distinct attractors (stars: a "
            "representative state of each; white: unsettled).",
    required_variables=frozenset({"basin", "attractor_response", "attractor_period",
                                  "basin_size"}),
    compute=_basins_compute, figures=(FigureSpec(plot=_plot_basins),)))


def _attractor_map_compute(scene, s, part, log):
    from ..basins import attractor_count_map

    ds = attractor_count_map(tuple(s["a"]), tuple(s["Omega"]), s["n_a"], s["n_Omega"],
                             s["eta"], ics=_starts(s), **_settle_of(s))
    log(f"{int(ds['n_unsettled_starts'].sum())} unsettled starts")
    return ds


def _attractor_map_tables(scene, s, datasets, out_dir, log):
    from ..basins import overlap_comparison

    table = overlap_comparison(datasets["main"])
    from ..io import write_text_atomic

    write_text_atomic(out_dir / f"{scene}_overlap.csv", table.to_dataframe().to_csv())
    for name in table.data_vars:
        log(f"{name}: {table[name].values.tolist()}")


def _plot_attractor_map(datasets, s):
    from ..attractor_plots import attractor_count_figure

    return attractor_count_figure(_one(datasets))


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
    figures=(FigureSpec(plot=_plot_attractor_map),)))


def schema_yaml():
    """The config schema as YAML text (what ``workflow/schemas/config.schema.yaml`` holds)."""
    import yaml

    return ("# generated by `python -m stickslip.workflow.registry`; do not edit\n"
            + yaml.safe_dump(json.loads(json.dumps(config_schema())), sort_keys=False,
                             width=100))


if __name__ == "__main__":  # python -m stickslip.workflow.registry > workflow/schemas/...
    import sys

    sys.stdout.write(schema_yaml())
