"""What a scene kind is: :class:`SceneKind`, :class:`FigureSpec`, :data:`KINDS` and the
setting-schema fragments the kind families share.

The kinds themselves are declared in :mod:`stickslip.workflow.kinds` (one module per
family); :mod:`stickslip.workflow.registry` loads them all and resolves configs.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass, field

from stickslip.model.params import ParameterError  # noqa: F401  (light: numpy only; re-exported)

from .errors import ConfigError

__all__ = ["ConfigError", "StaleDatasetError", "SceneKind", "FigureSpec", "KINDS", "register",
           "keys_sorted", "kind_of", "data_settings", "settings_hash", "check_settings_hash"]

class StaleDatasetError(ConfigError):
    """A dataset was computed from other settings than its scene's current ones."""


# ---------------------------------------------------------------------------
# the declaration of a kind
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class FigureSpec:
    """One figure of a scene: ``{results}/figures/{scene}{suffix}.png`` and/or ``.pdf``
    (the config's ``figure_formats``).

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
    # (settings) -> the kernel families beyond the base model's that the kind's jobs
    # run ('extended', 'baselines', 'records'): the warm-up job compiles them first
    kernels: Callable = lambda settings: frozenset()
    # (settings) -> the input files' sources: .provenance() (JSON-able identity), .path
    # (the file read), .origin (as the config names it); archives bundle the files
    inputs: Callable | None = None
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


def keys_sorted(obj):
    """A copy with every mapping's keys sorted (its ``repr`` and JSON are order-free)."""
    if isinstance(obj, dict):
        return {k: keys_sorted(obj[k]) for k in sorted(obj)}
    if isinstance(obj, (list, tuple)):
        return [keys_sorted(v) for v in obj]
    return obj


def kind_of(settings) -> SceneKind:
    return KINDS[settings["kind"]]


def data_settings(settings):
    """The settings a scene's datasets depend on (every setting but the kind's plot keys).

    A kind that reads input files (``inputs``: a ground-motion record) adds their
    identity (name, path, SHA-256) as ``input_files``: a changed file changes the
    settings hash, so its datasets are recomputed and old ones refused as stale.
    """
    kind = kind_of(settings)
    out = {k: v for k, v in settings.items() if k not in kind.plot_keys}
    if kind.inputs is not None:
        out["input_files"] = [src.provenance() for src in kind.inputs(settings)]
    return keys_sorted(out)


def settings_hash(settings) -> str:
    """Hash of a scene's data settings; stored as ``config_hash`` in each of its datasets."""
    from stickslip.model.io import config_hash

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


# ---------------------------------------------------------------------------
# setting fragments and checks shared by the kind families
# ---------------------------------------------------------------------------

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
_DASHPOT = {"type": "number", "minimum": 0, "description": "dashpot ratio zeta = c/(2 sqrt(km))"}
#: the paper's point of Fig. 7 (a = 10, Omega = 0.6, eta = 1/3), undamped, as defaults
_PAPER_POINT = {"a": {**_A, "default": 10.0}, "Omega": {**_OMEGA, "default": 0.6},
                "eta": {**_ETA, "default": 0.3333333333333333},
                "zeta": {**_DASHPOT, "default": 0.0}}


def _run_lengths(transient, record, record_min=16):
    """The settings ``n_transient`` and ``n_record`` (forcing periods) with these defaults."""
    return {"n_transient": {**_PERIODS, "default": transient},
            "n_record": {"type": "integer", "minimum": record_min, "maximum": 1000000,
                         "default": record}}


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


def _draw(module, function):
    """A figure's ``plot``: ``module.function`` of the scene's one dataset.

    The module is imported when the figure is drawn, so declaring a kind loads no
    plotting code.
    """

    def plot(datasets, s):
        import importlib

        return getattr(importlib.import_module(module), function)(_one(datasets))

    plot.__qualname__ = f"draw:{module}.{function}"
    return plot


def _one(datasets):
    return datasets["main"]

