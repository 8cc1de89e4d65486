"""Branches and boundary curves gathered into one CF dataset each (the workflow's scenes).

* :func:`branch_study` -- one branch of :func:`continue_orbit` and, on request, the
  doubled orbit at each of its period doublings (:func:`continue_doubled`), along
  one ``step`` dimension with a ``branch`` index;
* :func:`boundary_study` -- several :func:`continue_boundary` curves in the
  ``(a, Omega)`` plane of one ``eta``, along one ``point`` dimension with a
  ``curve`` index.

Every point keeps its independent :func:`stickslip.simulate` residual, so the
datasets can be checked without the solver that made them.
"""

from __future__ import annotations

import time

import numpy as np
import xarray as xr

from stickslip.model.params import ParameterError
from .boundary import continue_boundary
from .branch import ContinuationError, continue_orbit
from .switch import continue_doubled

__all__ = ["branch_study", "boundary_study", "CURVE_KEYS"]

_MODEL = ("zeta", "a_A", "Omega_A", "phi_A")


def _strings(values):
    return np.array([str(v) for v in values], dtype=object)


def branch_study(a, Omega, eta, *, parameter, stop, x0=None, v0=None, period=None,
                 double_at_period_doubling=False, max_doublings=2, **options):
    """A branch of :func:`continue_orbit` and, on request, its doubled orbits.

    Parameters
    ----------
    a, Omega, eta, parameter, stop, x0, v0, period
        As :func:`continue_orbit`.
    double_at_period_doubling : bool
        At each located period doubling (at most ``max_doublings``) switch to the
        doubled orbit and continue it (:func:`continue_doubled`) towards whichever
        of the branch's start value and ``stop`` lies on its side.
    **options
        ``step``, ``max_step``, ``min_step``, ``max_steps``, ``tol`` and the
        extended model's ``zeta``, ``a_A``, ``Omega_A``, ``phi_A``.

    Returns
    -------
    xarray.Dataset
        :func:`continue_orbit`'s variables along ``step`` (``x_orbit``/``v_orbit``
        padded with NaN beyond each orbit's period), plus ``branch`` (which branch
        a step belongs to) and, along ``branch``, ``branch_period``,
        ``branch_end_reason``, ``branch_switched_from`` and ``branch_doubling``.
        A period doubling at which no doubled orbit was found is named, with the
        reason, in the attribute ``doubling_failures``.

    Raises
    ------
    ParameterError, ContinuationError
        As :func:`continue_orbit` for the continued orbit.
    """
    t0 = time.perf_counter()
    model = {k: options.pop(k) for k in _MODEL if k in options}
    main = continue_orbit(a, Omega, eta, parameter=parameter, stop=stop, x0=x0, v0=v0,
                          period=period, **model, **options)
    start_value = {"a": a, "Omega": Omega, "eta": eta, **model}.get(parameter)
    branches = [main]
    failures = []
    if double_at_period_doubling:
        pds = np.flatnonzero(main["bifurcation"].values == 2)[:int(max_doublings)]
        for k in pds:
            got = None
            for target in (start_value, stop):
                try:
                    got = continue_doubled(main, index=int(k), stop=target, **options)
                    break
                except ContinuationError as exc:
                    err = str(exc)
                except ParameterError as exc:
                    err = str(exc)
            if got is None:
                failures.append(f"step {int(k)}: {err}")
            else:
                branches.append(got)
    ds = _concat(branches, parameter)
    ds.attrs.update({k: v for k, v in main.attrs.items()
                     if k not in ("end_reason", "rejected_steps", "kernel_runs",
                                  "wall_time_s", "title")})
    ds.attrs["title"] = f"period-{int(main['period'][0])} orbit continued in {parameter}" + (
        f", with {len(branches) - 1} doubled branch(es)" if len(branches) > 1 else "")
    ds.attrs["kernel_runs"] = int(sum(int(b.attrs["kernel_runs"]) for b in branches))
    ds.attrs["doubling_failures"] = "; ".join(failures)
    ds.attrs["wall_time_s"] = time.perf_counter() - t0
    return ds


def _concat(branches, parameter):
    parts = []
    for i, b in enumerate(branches):
        b = b.assign(branch=("step", np.full(b.sizes["step"], i, np.int32)))
        parts.append(b.drop_vars("step"))
    ds = xr.concat(parts, dim="step", data_vars="minimal", coords="minimal",
                   compat="override", join="outer", combine_attrs="drop")
    ds = ds.assign_coords(step=("step", np.arange(ds.sizes["step"]),
                                {"long_name": "continuation step (all branches)",
                                 "units": "1"}))
    for v in ("x_orbit", "v_orbit"):
        ds[v].attrs = dict(branches[0][v].attrs)
    ds["section"].attrs = dict(branches[0]["section"].attrs)
    ds["branch"].attrs = {"long_name": "branch index (0: the continued orbit; k >= 1: the "
                                       "doubled orbit of its k-th switched period doubling)",
                          "units": "1"}
    n = len(branches)
    ds["branch_period"] = ("branch_id", np.array([int(b["period"][0]) for b in branches],
                                              np.int32),
                           {"long_name": "period of the branch's orbit in forcing periods",
                            "units": "1"})
    ds["branch_end_reason"] = ("branch_id", _strings(b.attrs.get("end_reason", "")
                                                  for b in branches),
                               {"long_name": "why the branch's continuation stopped"})
    ds["branch_switched_from"] = ("branch_id", _strings(b.attrs.get("switched_from", "")
                                                     for b in branches),
                                  {"long_name": "the period doubling the branch was switched "
                                                "from (empty: the continued orbit)"})
    ds["branch_doubling"] = ("branch_id", _strings(b.attrs.get("doubling", "")
                                                for b in branches),
                             {"long_name": "supercritical (the doubled orbit exists where the "
                                           "orbit it doubles is unstable) or subcritical"})
    ds = ds.assign_coords(branch_id=("branch_id", np.arange(n),
                                     {"long_name": "branch index", "units": "1"}))
    for name in (parameter, "multiplier"):
        ds[name].attrs = dict(branches[0][name].attrs)
    for name in branches[0].data_vars:
        if name in ds:
            ds[name].attrs = dict(branches[0][name].attrs)
    return ds


#: Keys of one curve of :func:`boundary_study` (required first).
CURVE_KEYS = ("a", "Omega", "parameter", "toward", "stop", "kind", "x0", "v0", "period",
              "step", "step2", "min_step2", "max_step2", "max_points", "label")


def boundary_study(eta, curves, **model):
    """Boundary curves of :func:`continue_boundary` in the ``(a, Omega)`` plane of one ``eta``.

    Parameters
    ----------
    eta : float
    curves : list of dict
        Each: ``a``, ``Omega`` (a point on the orbit's branch), ``parameter`` (``"a"``
        or ``"Omega"``: the one the boundary is located in; the other is the curve
        parameter), ``toward``, ``stop`` and optionally ``kind``, ``x0``, ``v0``,
        ``period``, ``step``, ``step2``, ``min_step2``, ``max_step2``, ``max_points``,
        ``label``.
    **model
        ``zeta``, ``a_A``, ``Omega_A``, ``phi_A``.

    Returns
    -------
    xarray.Dataset
        Along ``point``: ``a``, ``Omega``, ``x``, ``v``, ``boundary``, ``bifurcation``,
        ``margin``, ``max_multiplier``, ``signature``, ``residual`` and ``curve``
        (which curve); along ``curve_id``: ``curve_label``, ``curve_kind``,
        ``curve_parameter``, ``curve_end_reason``, ``curve_kernel_runs``,
        ``curve_wall_time``.

    Raises
    ------
    ParameterError
        A curve's setting outside its range (named with the curve's index).
    """
    if not curves:
        raise ParameterError("curves must hold at least one curve")
    t0 = time.perf_counter()
    parts, meta = [], []
    for i, c in enumerate(curves):
        unknown = set(c) - set(CURVE_KEYS)
        if unknown:
            raise ParameterError(f"curves[{i}]: unknown key(s) {sorted(unknown)}; allowed: "
                                 f"{list(CURVE_KEYS)}")
        if c.get("parameter") not in ("a", "Omega"):
            raise ParameterError(f"curves[{i}].parameter must be 'a' or 'Omega' (the curve "
                                 f"lies in the (a, Omega) plane), got {c.get('parameter')!r}")
        p2 = "Omega" if c["parameter"] == "a" else "a"
        kw = {k: c[k] for k in ("kind", "x0", "v0", "period", "step", "step2", "min_step2",
                                "max_step2", "max_points") if c.get(k) is not None}
        try:
            ds = continue_boundary(c["a"], c["Omega"], eta, parameter=c["parameter"],
                                   toward=c["toward"], parameter2=p2, stop=c["stop"],
                                   progress=False, **kw, **model)
        except ParameterError as exc:
            raise ParameterError(f"curves[{i}]: {exc}") from None
        ds = ds.reset_coords(p2).drop_vars("point")
        ds = ds.assign(curve=("point", np.full(ds.sizes["point"], i, np.int32)))
        parts.append(ds)
        meta.append((c.get("label") or f"{c.get('kind', 'event')} of the orbit at a = "
                     f"{c['a']:g}, Omega = {c['Omega']:g}", c.get("kind", "event"),
                     c["parameter"], ds.attrs["end_reason"], int(ds.attrs["kernel_runs"]),
                     float(ds.attrs["wall_time_s"]), int(ds.attrs["period"])))
    out = xr.concat(parts, dim="point", data_vars="minimal", coords="minimal",
                    compat="override", join="outer", combine_attrs="drop")
    for name in parts[0].data_vars:
        out[name].attrs = dict(parts[0][name].attrs)
    for name, desc in (("a", "dimensionless base amplitude A/x_s at the boundary"),
                       ("Omega", "frequency ratio omega_b/omega at the boundary")):
        out[name].attrs = {"units": "1", "long_name": desc}
    out = out.assign_coords(point=("point", np.arange(out.sizes["point"]),
                                   {"long_name": "curve point (all curves)", "units": "1"}),
                            curve_id=("curve_id", np.arange(len(meta)),
                                      {"long_name": "curve index", "units": "1"}))
    out["curve"].attrs = {"long_name": "index of the curve the point belongs to", "units": "1"}
    cols = list(zip(*meta))
    out["curve_label"] = ("curve_id", _strings(cols[0]), {"long_name": "what the curve is"})
    out["curve_kind"] = ("curve_id", _strings(cols[1]),
                         {"long_name": "boundary continued: event (the first event-structure "
                                       "boundary), fold, branch_point, period_doubling, "
                                       "neimark_sacker"})
    out["curve_parameter"] = ("curve_id", _strings(cols[2]),
                              {"long_name": "the parameter the boundary is located in at "
                                            "each point (the other one is stepped)"})
    out["curve_end_reason"] = ("curve_id", _strings(cols[3]),
                               {"long_name": "why the curve's continuation stopped"})
    out["curve_kernel_runs"] = ("curve_id", np.array(cols[4], np.int64),
                                {"long_name": "batch-kernel runs of the curve", "units": "1"})
    out["curve_wall_time"] = ("curve_id", np.array(cols[5], float),
                              {"long_name": "wall time of the curve's continuation",
                               "units": "s"})
    out["curve_period"] = ("curve_id", np.array(cols[6], np.int32),
                           {"long_name": "period of the orbit in forcing periods",
                            "units": "1"})
    out.attrs.update({"Conventions": "CF-1.10", "title": f"boundary curves in (a, Omega) at "
                      f"eta = {eta:g}", "eta": float(eta),
                      "wall_time_s": time.perf_counter() - t0,
                      **{k: float(v) for k, v in model.items() if v is not None}})
    return out
