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

Adding a kind means adding one :class:`SceneKind` (with :func:`register`) to its
family's module in :mod:`stickslip.workflow.kinds`; the Snakemake rules, the config
schema, the archive and ``verify`` read everything from here.  Nothing in this module imports numba:
the plot rules and ``verify`` stay light.
"""

from __future__ import annotations

import copy
import json
import re

from stickslip.model.params import ParameterError  # noqa: F401  (light: numpy only; re-exported)

from . import kinds  # noqa: F401  (registers every built-in kind)
from .errors import ConfigError
from .scene_kind import (KINDS, FigureSpec, SceneKind, StaleDatasetError, keys_sorted,
                         check_settings_hash, data_settings, kind_of, register, settings_hash)

__all__ = ["ConfigError", "StaleDatasetError", "SceneKind", "FigureSpec", "KINDS", "register",
           "GLOBAL_SETTINGS", "FIGURE_FORMATS", "config_schema", "resolve_config",
           "scene_settings", "load_config_file",
           "data_settings", "settings_hash", "check_settings_hash", "kind_of", "keys_sorted"]

SCENE_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


# ---------------------------------------------------------------------------
# global settings and the config schema
# ---------------------------------------------------------------------------

#: the formats a figure can be written in, in the order they are drawn
FIGURE_FORMATS = ("png", "pdf")

GLOBAL_SETTINGS = {
    "results": {"type": "string", "default": "results", "description": "output root"},
    "chunk_size": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 250,
                   "description": "parameter points per chunk job"},
    "threads": {"type": "integer", "minimum": 1, "maximum": 1024, "default": 1,
                "description": "numba threads per compute job (1: one job per core keeps the "
                               "classifier's numpy part parallel as well)"},
    "numba_cache_dir": {"type": "string", "default": ".numba_cache"},
    "figure_formats": {"type": "array", "items": {"enum": list(FIGURE_FORMATS)},
                       "minItems": 1, "uniqueItems": True, "default": list(FIGURE_FORMATS),
                       "description": "files drawn per figure: PNG (200 dpi; the report shows "
                                      "it) and PDF (vector, Type 42 fonts); leaving PDF out "
                                      "halves a figure job"},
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
        # an unknown key first: a misspelt required key (``Omgea``) is also a missing one,
        # and the typo is what the message must name
        unknown = [err for err in errors if err.validator == "additionalProperties"]
        e = unknown[0] if unknown else jsonschema.exceptions.best_match(errors)
        key = _path(prefix, e)
        if e.validator == "additionalProperties":
            props = e.schema.get("properties", {})
            extra = sorted(set(e.instance) - set(props), key=str)
            key = ".".join(x for x in (key, str(extra[0]) if extra else "") if x)
            allowed = ", ".join(sorted(props))
            hint = _did_you_mean(extra[0], props) if extra else ""
            raise ConfigError(f"config key {key}: unknown setting{hint}; allowed: {allowed}")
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


def _did_you_mean(key, known):
    """`` 'Omgea' (did you mean 'Omega'?)`` for a key close to a known one, else ``'Omgea'``."""
    import difflib

    close = difflib.get_close_matches(str(key), [str(k) for k in known], n=1, cutoff=0.6)
    return f" {str(key)!r}" + (f" (did you mean {close[0]!r}?)" if close else "")


def _coerce(value, schema):
    """Numbers declared ``number`` become floats, so ``10`` and ``10.0`` hash alike."""
    t = schema.get("type")
    if t == "number" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if t == "array" and isinstance(value, list) and isinstance(schema.get("items"), dict):
        return [_coerce(v, schema["items"]) for v in value]
    return value




def resolve_config(config):
    """Validate a config and return a copy with every default filled in.

    Parsing only: nothing is read from or written to disk.

    Raises
    ------
    ConfigError
        Naming the first offending key (``scenes.<name>.<setting>``) and what is allowed.
    """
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
    # the formats in drawing order, so [pdf, png] and [png, pdf] are one config
    out["figure_formats"] = [f for f in FIGURE_FORMATS if f in out["figure_formats"]]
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
        out["scenes"][name] = keys_sorted(res)
    return out




def load_config_file(path):
    """The contents of a YAML config file, not yet validated (:func:`resolve_config` does).

    The one reader of a config file for the command line and ``make study`` (which
    checks the file with it before Snakemake, whose own message has no line number).

    Raises
    ------
    ConfigError
        The file cannot be read, or is not valid YAML: the message names the file,
        the line and column, and what the parser expected there.
    """
    import yaml

    try:
        with open(path, encoding="utf-8") as fh:
            return yaml.safe_load(fh)
    except OSError as exc:
        raise ConfigError(f"{path}: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ConfigError(f"{path}: not valid YAML{where} ({exc})") from exc


def scene_settings(config, scene):
    """The resolved settings of one scene (``config`` may be raw or resolved)."""
    scenes = config.get("scenes") or {}
    if scene not in scenes:
        raise ConfigError(f"config key scenes.{scene}: no such scene; the config has "
                          f"{', '.join(sorted(scenes)) or 'none'}")
    return resolve_config(config)["scenes"][scene]








def schema_yaml():
    """The config schema as YAML text (what ``workflow/schemas/config.schema.yaml`` holds)."""
    import yaml

    return ("# generated by `python -m stickslip.workflow.registry`; do not edit\n"
            + yaml.safe_dump(json.loads(json.dumps(config_schema())), sort_keys=False,
                             width=100))


if __name__ == "__main__":  # python -m stickslip.workflow.registry > workflow/schemas/...
    import sys

    sys.stdout.write(schema_yaml())
