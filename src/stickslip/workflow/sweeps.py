"""The general parameter sweep: grids, the table of outputs, chunks and the reduce to a grid.

A ``sweep`` scene names a grid over the model's parameters and start state
(:data:`SWEEPABLE`) and the per-point outputs it wants (:data:`OUTPUTS`); only
those are computed and stored.  Its dataset has one dimension per swept
parameter, named as in the grid, in the fixed order of :data:`SWEEPABLE` (so
the order of the keys in the YAML file does not matter); parameters given as
one number become scalar coordinates.

Adding an output means adding one :class:`Output` to :data:`OUTPUTS`: its
name, what it needs computed (``classify``: the classifier with exact tangent
propagation; ``slide_ends``, ``strobe``, ``counts``: the batch kernel's
records; ``grid``: nothing but the coordinates), the variables it stores and,
for the kernel's records, the function that builds them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["SWEEPABLE", "EXTENDED", "OUTPUTS", "Output", "grid_axes", "flat_grid",
           "swept_dims", "compute_points", "reduce_points", "check_sweep", "sweep_schema",
           "ONE_D_OUTPUTS", "SLIDE_END_KINDS"]

#: Sweepable parameters, in the order of the dataset's dimensions:
#: name -> (JSON schema of one value, CF attributes, default when absent or None).
SWEEPABLE = {
    "eta": ({"type": "number", "minimum": 0, "maximum": 1},
            {"long_name": "kinetic/static friction ratio F_k/F_s", "units": "1"}, None),
    "a": ({"type": "number", "minimum": 0},
          {"long_name": "dimensionless base amplitude A/x_s", "units": "1"}, None),
    "Omega": ({"type": "number", "exclusiveMinimum": 0},
              {"long_name": "frequency ratio omega_b/omega", "units": "1"}, None),
    "x0": ({"type": "number"}, {"long_name": "initial position x(0)/x_s", "units": "1"}, 0.0),
    "v0": ({"type": "number"}, {"long_name": "initial velocity v(0)/(omega x_s)", "units": "1"},
           0.0),
    "phase0": ({"type": "number", "minimum": 0, "exclusiveMaximum": 2 * math.pi},
               {"long_name": "forcing phase at tau = 0", "units": "rad"}, None),
    # the extended model of eq. (1): a dashpot and the moving spring support A
    "zeta": ({"type": "number", "minimum": 0},
             {"long_name": "damping ratio c/(2 sqrt(k m))", "units": "1"}, None),
    "a_A": ({"type": "number", "minimum": 0},
            {"long_name": "spring support amplitude A_A/x_s", "units": "1"},
            None),
    "Omega_A": ({"type": "number", "exclusiveMinimum": 0},
                {"long_name": "spring support frequency ratio omega_A/omega",
                 "units": "1"}, None),
    "phi_A": ({"type": "number", "minimum": 0, "exclusiveMaximum": 2 * math.pi},
              {"long_name": "spring support phase at tau = 0", "units": "rad"}, None),
}
#: Passed to the solver as keywords only when the grid names them, so the base
#: model's kernels are the only ones compiled unless these are asked for.
EXTENDED = ("phase0", "zeta", "a_A", "Omega_A", "phi_A")
REQUIRED = ("a", "Omega", "eta")


@dataclass(frozen=True)
class Output:
    """One per-point output of a sweep (see the module docs)."""

    name: str
    needs: tuple                     # of "classify", "slide_ends", "strobe", "counts", "grid"
    variables: tuple                 # the dataset variables it stores
    description: str
    build: Callable | None = None    # (run, settings) -> {var: (extra dims, values, attrs)}


def _stick_fraction(r, s, om):
    """Sticking time over the recorded time, from the kernel's per-period counts.

    A stick phase counts in the period in which it ends; the endless phase of a
    run that sticks for ever counts from the start of the period in which it
    began (the whole record when it began before), so the fraction is exact
    for endless sticking and within one period of sticking time otherwise.
    """
    from stickslip.kernels import engine as eng

    T = 2 * np.pi / om
    N = r["stick_time"].shape[1]
    total = r["stick_time"].sum(axis=1)
    stuck = r["status"] == eng.RUN_STUCK_FOREVER
    starts = r["stick_starts"] > 0
    last = np.where(starts.any(axis=1), N - 1 - np.argmax(starts[:, ::-1], axis=1), -1)
    total = np.where(stuck, total + (N - np.maximum(last, 0)) * T, total)
    frac = np.minimum(total / (N * T), 1.0)
    return {"stick_fraction": ((), frac, {"long_name": "fraction of the recorded time spent "
                                                       "sticking", "units": "1"})}


def _poincare(r, s, om):
    return {"poincare_x": (("record",), r["strobe_x"],
                           {"long_name": "position x/x_s at the stroboscopic samples",
                            "units": "1"}),
            "poincare_v": (("record",), r["strobe_v"],
                           {"long_name": "velocity v/(omega x_s) at the stroboscopic samples",
                            "units": "1"}),
            "poincare_stick_starts": (("record",), r["stick_starts"].astype(np.int32),
                                      {"long_name": "stick starts in the forcing period ending "
                                                    "at the sample", "units": "1"}),
            "poincare_reversals": (("record",), r["reversals"].astype(np.int32),
                                   {"long_name": "reversals in the forcing period ending at the "
                                                 "sample", "units": "1"})}


SLIDE_END_KINDS = {-1: "no_slide_end", 0: "keeps_sliding", 1: "sticking_starts",
                   2: "sticks_for_ever"}
#: Fill values of integer variables for rows padded when points with fewer
#: slide ends are combined (floats pad with NaN): "no slide end".
PAD_VALUES = {"slide_end_kind": -1}


def _slide_ends(r, s, om):
    from stickslip.kernels import engine as eng

    n_se = r["n_slide_ends"]
    width = int(min(max(n_se.max(initial=0), 1), r["slide_x"].shape[1]))
    x = r["slide_x"][:, :width].copy()
    kind = r["slide_sticks"][:, :width].copy()
    # a run that sticks for ever before the window has no slide end in it: store
    # where it stuck, with its own kind (never drawn as a stick start of a cycle)
    stuck = (r["status"] == eng.RUN_STUCK_FOREVER) & (n_se == 0)
    x[stuck, 0] = r["final"][stuck, eng.FINAL_LAST_SLIDE_END_X]
    kind[stuck, 0] = 2
    return {
        "slide_end_x": (("slide_end",), x,
                        {"long_name": "position x/x_s where a sliding phase ends (v_rel = 0) "
                                      "in the recorded periods", "units": "1"}),
        "slide_end_kind": (("slide_end",), kind.astype(np.int8),
                           {"long_name": "outcome at the slide end",
                            "flag_values": np.array(sorted(SLIDE_END_KINDS), dtype=np.int8),
                            "flag_meanings": " ".join(SLIDE_END_KINDS[k] for k in
                                                      sorted(SLIDE_END_KINDS))}),
        "n_slide_ends": ((), n_se.astype(np.int32),
                         {"long_name": "slide ends in the recorded periods", "units": "1"}),
        "slide_ends_truncated": ((), r["slide_truncated"].astype(np.int8),
                                 {"long_name": "more slide ends than stored",
                                  "flag_values": np.array([0, 1], dtype=np.int8),
                                  "flag_meanings": "false true"}),
    }


#: The outputs a sweep may ask for.
OUTPUTS = {o.name: o for o in (
    Output("response", ("classify",), ("response",), "long-term response (CF flags)"),
    Output("period", ("classify",), ("period",), "period in forcing periods (0: not periodic)"),
    Output("lyapunov", ("classify",), ("lyapunov",),
           "largest Lyapunov exponent of the stroboscopic map, per forcing period"),
    Output("converged", ("classify",), ("converged",),
           "the response is settled within the periods/events budget"),
    Output("settled_by", ("classify",), ("settled_by",),
           "how the response was settled (CF flags: unsettled, stuck_forever, recurrence, "
           "newton, exponents, run_failed)"),
    Output("periods_simulated", ("classify",), ("periods_simulated", "events_simulated"),
           "forcing periods and events the adaptive settling simulated"),
    Output("n_stick_per_period", ("classify",), ("n_stick_per_period",),
           "stick phases per orbit period (periodic only)"),
    Output("n_reversals_per_period", ("classify",), ("n_reversals_per_period",),
           "reversals per orbit period (periodic only)"),
    Output("multipliers", ("classify",), ("max_multiplier",),
           "largest |Floquet multiplier| of the periodic orbit"),
    Output("poincare_statistics", ("classify",), ("n_distinct", "spread",
                                               "correlation_dimension"),
           "distinct Poincare points, their extent and correlation dimension"),
    Output("max_abs_slide_end_x", ("classify",), ("max_abs_slide_end_x",),
           "largest |x| where a sliding phase ended in the record"),
    Output("stick_fraction", ("counts",), ("stick_fraction",),
           "fraction of the recorded time spent sticking", _stick_fraction),
    Output("poincare", ("strobe", "counts"), ("poincare_x", "poincare_v",
                                              "poincare_stick_starts", "poincare_reversals"),
           "x and v of the recorded stroboscopic samples (one per forcing period), with the "
           "stick starts and reversals of each period (what stickslip.classify_dataset "
           "relabels from)", _poincare),
    Output("slide_end_x", ("slide_ends",), ("slide_end_x", "slide_end_kind", "n_slide_ends",
                                         "slide_ends_truncated"),
           "bifurcation-diagram points: x where sliding phases end, and their kind",
           _slide_ends),
    Output("analytic", ("grid",), ("sticking_possible", "sticking_stable", "sliding_possible",
                                "region", "locus_a"),
           "the paper's analytic conditions (11), (12), (17) and the locus (22)"),
)}
#: Every 1-D sweep stores these too (the diagram's companion strips).
ONE_D_OUTPUTS = ("response", "lyapunov")


# ---------------------------------------------------------------------------
# settings
# ---------------------------------------------------------------------------

def _value_schema(one):
    pair = {"type": "array", "minItems": 2, "maxItems": 2, "items": one}
    n = {"type": "integer", "minimum": 1, "maximum": 10000000}
    return {"oneOf": [
        one,
        {"type": "array", "minItems": 1, "items": one},
        {"type": "object", "additionalProperties": False, "required": ["lin", "n"],
         "properties": {"lin": pair, "n": n}},
        {"type": "object", "additionalProperties": False, "required": ["log", "n"],
         "properties": {"log": pair, "n": n}},
    ]}


def sweep_schema():
    """Settings of the ``sweep`` kind (JSON-schema properties with their defaults)."""
    return {
        "grid": {"type": "object", "additionalProperties": False, "required": list(REQUIRED),
                 "description": "one number, a list, {lin: [lo, hi], n: N} or "
                                "{log: [lo, hi], n: N} per parameter",
                 "properties": {k: _value_schema(v[0]) for k, v in SWEEPABLE.items()}},
        "outputs": {"type": "array", "uniqueItems": True, "minItems": 1,
                    "items": {"enum": sorted(OUTPUTS)},
                    "default": ["response", "period", "lyapunov"],
                    "description": "per-point outputs (1-D sweeps add response, lyapunov)"},
        "n_transient": {"type": "integer", "minimum": 0, "maximum": 10000000, "default": 500,
                        "description": "forcing periods discarded"},
        "n_record": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 100,
                     "description": "forcing periods recorded"},
        "strobe_phase": {"type": "number", "minimum": 0, "exclusiveMaximum": 2 * math.pi,
                         "default": 0.0, "description": "forcing phase of the Poincare "
                                                        "section"},
        "tol": {"type": "number", "exclusiveMinimum": 0,
                "description": "period detection tolerance (classifier's default if absent)"},
        "lyap_tol": {"type": "number", "exclusiveMinimum": 0,
                     "description": "|exponent| below this counts as 0 (classifier's default)"},
        "p_max": {"type": "integer", "minimum": 1, "maximum": 100000,
                  "description": "longest period looked for (classifier's default)"},
        "max_periods": {"type": "integer", "minimum": 0, "maximum": 10000000,
                        "description": "budget of forcing periods per point for the "
                                       "adaptive settling (classifier's default if absent; "
                                       "n_transient + n_record: no extension)"},
        "max_events": {"type": "integer", "minimum": 1, "maximum": 1000000000000,
                       "description": "budget of events per point for the adaptive settling "
                                      "(classifier's default if absent)"},
        "max_slide_ends_per_period": {"type": "integer", "minimum": 1, "maximum": 100000,
                                      "description": "slide ends stored per recorded period "
                                                     "(kernel's default if absent)"},
        "plot": {"type": "object", "additionalProperties": False, "default": {},
                 "description": "what the figure draws (figure only)",
                 "properties": {"x": {"type": "string"}, "y": {"type": "string"},
                                "facet": {"type": "string"},
                                "variable": {"type": "string"}}},
    }


SWEEP_OPTIONAL = ("tol", "lyap_tol", "p_max", "max_slide_ends_per_period", "max_periods",
                  "max_events")
CLASSIFY_KEYS = ("tol", "lyap_tol", "p_max", "max_periods", "max_events")


def _axis(spec):
    """Values of one grid entry: None for a scalar, else a 1-D array."""
    if isinstance(spec, dict):
        lo, hi = spec["lin"] if "lin" in spec else spec["log"]
        n = int(spec["n"])
        return np.linspace(lo, hi, n) if "lin" in spec else np.geomspace(lo, hi, n)
    if isinstance(spec, list):
        return np.asarray(spec, dtype=float)
    return None


def grid_axes(s):
    """``{name: values}`` of the swept parameters, in the dataset's dimension order."""
    out = {}
    for name in SWEEPABLE:
        if name in s["grid"]:
            v = _axis(s["grid"][name])
            if v is not None:
                out[name] = v
    return out


def swept_dims(s):
    return tuple(grid_axes(s))


def scalars(s):
    """The parameters given as one number, and the defaults of the start state."""
    out = {k: float(v) for k, v in s["grid"].items() if not isinstance(v, (list, dict))}
    for k, (_, _, default) in SWEEPABLE.items():
        if k not in s["grid"] and default is not None:
            out[k] = default
    return out


def flat_grid(s, part="main"):
    """The flattened grid (``{name: array}`` of the swept parameters, C order)."""
    axes = grid_axes(s)
    mesh = np.meshgrid(*axes.values(), indexing="ij")
    return {k: m.ravel() for k, m in zip(axes, mesh)}


def effective_outputs(s):
    outs = list(s["outputs"])
    if len(swept_dims(s)) == 1:
        outs += [o for o in ONE_D_OUTPUTS if o not in outs]
    return [o for o in OUTPUTS if o in outs]  # table order


def check_sweep(key, s):
    """Semantic checks of a sweep's settings, naming the key (raises ConfigError)."""
    from .errors import ConfigError

    def need(cond, k, msg):
        if not cond:
            raise ConfigError(f"config key {key}.{k}: {msg}")

    for name, spec in s["grid"].items():
        k = f"grid.{name}"
        lo_open = "exclusiveMinimum" in SWEEPABLE[name][0]
        if isinstance(spec, dict):
            rng = spec["lin"] if "lin" in spec else spec["log"]
            which = "lin" if "lin" in spec else "log"
            need(rng[0] < rng[1], f"{k}.{which}",
                 f"range must be increasing [low, high], got {rng}")
            if which == "log":
                need(rng[0] > 0, f"{k}.log", f"a log range needs low > 0, got {rng}")
        vals = _axis(spec)
        vals = np.atleast_1d(float(spec)) if vals is None else vals
        need(np.all(np.isfinite(vals)), k, "values must be finite")
        if isinstance(spec, list):
            need(np.unique(vals).size == vals.size, k, f"values must be distinct, got {spec}")
        if name in ("a", "zeta", "a_A"):
            need(np.all(vals >= 0), k, f"must be >= 0, got {spec}")
        if lo_open:
            need(np.all(vals > 0), k, f"must be > 0, got {spec}")
        if name == "eta":
            need(np.all((vals >= 0) & (vals <= 1)), k, f"must lie in [0, 1], got {spec}")
        if name == "phase0":
            need(np.all((vals >= 0) & (vals < 2 * math.pi)), k,
                 f"must lie in [0, 2 pi), got {spec}")
    dims = swept_dims(s)
    need(len(dims) >= 1, "grid", "at least one parameter must be swept (a list or a range)")
    need(len(dims) <= 3, "grid", f"at most 3 parameters can be swept (x, y and facets of the "
                                 f"figure), got {list(dims)}")
    outs = effective_outputs(s)
    if any("classify" in OUTPUTS[o].needs for o in outs):
        need(s["n_record"] >= 8, "n_record", f"classifying needs n_record >= 8, got "
                                             f"{s['n_record']}")
    if "analytic" in outs:
        need(all(k in dims or k in s["grid"] for k in REQUIRED), "outputs",
             "analytic needs a, Omega and eta")
    plot = s.get("plot") or {}
    for role in ("x", "y", "facet"):
        if role in plot:
            need(plot[role] in dims, f"plot.{role}",
                 f"must be a swept parameter ({', '.join(dims)}), got {plot[role]!r}")
    if "variable" in plot:
        names = [v for o in outs for v in OUTPUTS[o].variables]
        need(plot["variable"] in names, "plot.variable",
             f"must be a stored variable ({', '.join(names)}), got {plot['variable']!r}")


# ---------------------------------------------------------------------------
# computing a chunk of points
# ---------------------------------------------------------------------------

def compute_points(scene, s, part, points, threads):
    """The requested outputs at flat ``points`` (``{swept name: array}``); Dataset on ``point``.

    The classifier (:func:`stickslip.classify_batch`) runs only when a
    ``classify`` output is asked for (it propagates the exact tangent map); the
    batch kernel's records (slide ends, stroboscopic samples, counts) come from
    one :func:`stickslip.solve.sweep.run_sweep` call with only those records.
    """
    import xarray as xr

    n = int(next(iter(points.values())).size)
    p = {k: np.full(n, v) for k, v in scalars(s).items()}
    p.update({k: np.asarray(v, dtype=float) for k, v in points.items()})
    ext = {k: p[k] for k in EXTENDED if k in p}
    outs = effective_outputs(s)
    data = {}
    status = None
    if any("classify" in OUTPUTS[o].needs for o in outs):
        from stickslip.analysis.classification import classify_batch

        kw = {k: s[k] for k in CLASSIFY_KEYS if k in s}
        c = classify_batch(p["a"], p["Omega"], p["eta"], x0=p["x0"], v0=p["v0"],
                           n_transient=s["n_transient"], n_record=s["n_record"],
                           strobe_phase=s["strobe_phase"], threads=threads, progress=False,
                           **kw, **ext)  # the chunk's own bar reports progress
        for o in outs:
            if "classify" in OUTPUTS[o].needs:
                for v in OUTPUTS[o].variables:
                    data[v] = (("point",), c[v].values, dict(c[v].attrs))
        status = (c["status"].values, dict(c["status"].attrs))
    records = {n for o in outs for n in OUTPUTS[o].needs} & {"slide_ends", "strobe", "counts"}
    if records:
        from stickslip.solve.sweep import run_sweep

        kw = {k: s[k] for k in ("max_slide_ends_per_period",) if k in s}
        r = run_sweep(p["a"], p["Omega"], p["eta"], x0=p["x0"], v0=p["v0"],
                      n_transient=s["n_transient"], n_record=s["n_record"],
                      outputs=tuple(sorted(records)), strobe_phase=s["strobe_phase"],
                      threads=threads, **kw, **ext)
        for o in outs:
            if OUTPUTS[o].build is not None:
                for v, (dims, vals, attrs) in OUTPUTS[o].build(r, s, p["Omega"]).items():
                    data[v] = (("point", *dims), vals, attrs)
        if status is None:
            from stickslip.solve.trajectory import RUN_STATUS
            from stickslip.model.metadata import flag_attrs

            status = (r["status"].astype(np.int8), flag_attrs(RUN_STATUS, "outcome of the run"))
    if status is None:  # only grid outputs: nothing to run
        status = (np.zeros(n, dtype=np.int8), {"long_name": "outcome of the run (not run)",
                                                "flag_values": np.array([0], dtype=np.int8),
                                                "flag_meanings": "not_run"})
    data["status"] = (("point",), status[0], status[1])
    coords = {k: ("point", points[k], SWEEPABLE[k][1]) for k in points}
    if "slide_end_x" in data:  # indexed, so chunks of different widths join (NaN-padded)
        coords["slide_end"] = ("slide_end", np.arange(data["slide_end_x"][1].shape[1]),
                               {"long_name": "index of a slide end in the recorded periods",
                                "units": "1"})
    ds = xr.Dataset(data, coords=coords)
    return ds


# ---------------------------------------------------------------------------
# the reduce: flat points -> one dimension per swept parameter
# ---------------------------------------------------------------------------

def reduce_points(scene, s, part, ds):
    """Reshape a (possibly lazy) dataset along ``point`` to the sweep's grid.

    Adds the analytic maps when asked for and stores the grid's parameters as
    dimension or scalar coordinates.  Written with :func:`stickslip.model.io.write_netcdf`
    (compressed, hence chunked on disk), ``xarray.open_dataset(path, chunks={})``
    reads the result lazily.
    """
    import xarray as xr

    from stickslip.model.metadata import flag_attrs

    axes = grid_axes(s)
    dims = tuple(axes)
    shape = tuple(v.size for v in axes.values())
    outs = effective_outputs(s)
    work = ds.drop_vars([k for k in ds.coords if k != "point"] + ["point"], errors="ignore")
    computed = work.compute()  # one (dask) pass over every chunk file
    out = {}
    for name, var in computed.data_vars.items():
        rest = var.dims[1:]
        vals = var.values
        if name == "slide_end_kind":
            vals = np.where(np.isfinite(vals), vals, -1).astype(np.int8)
        out[name] = (dims + rest, vals.reshape(shape + vals.shape[1:]), dict(ds[name].attrs))
    coords = {k: (k, v, SWEEPABLE[k][1]) for k, v in axes.items()}
    for k, v in scalars(s).items():
        coords[k] = ((), v, SWEEPABLE[k][1])
    if "record" in computed.dims:
        coords["record"] = ("record", s["n_transient"] + np.arange(computed.sizes["record"]),
                            {"long_name": "forcing period of the stroboscopic sample",
                             "units": "1"})
    if "slide_end" in computed.dims:
        coords["slide_end"] = ("slide_end", np.arange(computed.sizes["slide_end"]),
                               {"long_name": "index of a slide end in the recorded periods",
                                "units": "1"})
    res = xr.Dataset(out, coords=coords)
    if "analytic" in outs:
        _add_analytic(res, flag_attrs)
    res.attrs.update({"swept": " ".join(dims), "n_transient": s["n_transient"],
                      "n_record": s["n_record"], "strobe_phase": s["strobe_phase"],
                      "outputs": " ".join(outs),
                      "log_axes": " ".join(k for k in dims if isinstance(s["grid"][k], dict)
                                           and "log" in s["grid"][k])})
    return res


def _on_grid(res, names):
    """Open-mesh arrays of the named parameters over the swept dims among them.

    Each array varies along its own axis only (``np.ix_``), so functions that
    broadcast evaluate per-axis work (such as ``g(Omega)``) once per value.
    """
    dims = tuple(d for d in SWEEPABLE if d in names and d in res.dims)
    mesh = dict(zip(dims, np.ix_(*(res[d].values for d in dims)))) if dims else {}
    shape = tuple(res.sizes[d] for d in dims)
    out = [mesh[k] if k in mesh else np.full((1,) * len(dims), float(res[k])) for k in names]
    return dims, shape, out


def _add_analytic(res, flag_attrs):
    from stickslip.analysis import maps

    bool_flags = {0: "false", 1: "true"}
    dims, shape, (a, om, eta) = _on_grid(res, ("a", "Omega", "eta"))

    def full(v):
        return np.broadcast_to(v, shape).astype(np.int8)

    res["sticking_possible"] = (dims, full(maps.sticking_possible(a, om)),
                                flag_attrs(bool_flags, "endless sticking possible (11)"))
    res["sticking_stable"] = (dims, full(maps.sticking_stable(a, om, eta)),
                              flag_attrs(bool_flags, "endless sticking stable (12)"))
    res["sliding_possible"] = (dims, full(maps.sliding_possible(a, om, eta)),
                               flag_attrs(bool_flags, "symmetric sliding cycle possible (17)"))
    res["region"] = (dims, full(maps.response_regions(a, om, eta)),
                     flag_attrs(maps.ANALYTIC_REGIONS, "analytic region of Fig. 6"))
    ldims, lshape, (om2, eta2) = _on_grid(res, ("Omega", "eta"))
    res["locus_a"] = (ldims, np.broadcast_to(maps.locus_a(om2, eta2), lshape).copy(),
                      {"long_name": "a on the locus (22) with the paper's c(eta)", "units": "1"})
