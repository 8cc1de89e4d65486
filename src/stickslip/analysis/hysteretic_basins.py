"""Coexisting attractors of the hysteretic spring and their basins, on the section of (x, v, z).

Each start (x0, v0, z0) at forcing phase 0 is settled by
:func:`~stickslip.analysis.hysteretic_classification.settle_hysteretic`, and the settled
starts are grouped as :mod:`stickslip.analysis.basins` groups them, on 3-vectors:
periodic orbits by their set of section points, non-periodic sets by their clouds, the
stuck starts as one attractor.  One more continuum: an orbit with no yield start is one
of a family of orbits, one per plastic offset ``w = z - u`` (the force is
``u + (1 - alpha) w``, so the family's members are one orbit of ``x + (1 - alpha) w``
and ``v``, shifted); the members a grid reaches are one attractor, flagged
``attractor_elastic_family``, as the linear model's stuck states are one.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError
from stickslip.model.system import System
from stickslip.solve.pwl_tangent import run_sections, section_times, system_parameters

from .attractor_groups import ATTRACTOR_DEFAULTS, _detail_dataset, _group, _ic_grid
from .classification import DEFAULTS
from .hysteretic_classification import (_check_options, _worker_count, settle_each,
                                        settle_hysteretic)
from .responses import RESPONSE_CODES

__all__ = ["attractors_hysteretic", "hysteretic_count_plan", "count_hysteretic"]

_SETTLE_DEFAULTS = {**DEFAULTS, "root_tol": None}


def _starts(system, ics, starts):
    """``(x0, v0, z0, explicit)`` of the grid or the explicit starts, validated."""
    if starts is None:
        xs, vs = _ic_grid(ics)
        V, X = np.meshgrid(vs, xs, indexing="ij")
        return X.ravel(), V.ravel(), np.full(X.size, system.z0), False, (xs, vs)
    if ics is not None:
        raise ParameterError("give ics (a grid) or starts (explicit), not both")
    st = np.asarray(starts, dtype=float)
    if st.ndim != 2 or st.shape[1] not in (2, 3) or st.shape[0] < 1 \
            or not np.all(np.isfinite(st)):
        raise ParameterError("starts must be a finite (n, 2) array of (x0, v0) or (n, 3) of "
                             "(x0, v0, z0) at forcing phase 0 (a yielding spring)")
    z0 = st[:, 2] if st.shape[1] == 3 else np.full(st.shape[0], system.z0)
    bad = np.abs(z0) > system.u_y
    if bad.any():
        raise ParameterError(f"z0 (initial plastic state) must satisfy |z0| <= u_y = "
                             f"{system.u_y!r}, got {z0[bad][0]!r}")
    return st[:, 0], st[:, 1], z0, True, (st[:, 0], st[:, 1])


def _orbit_points(system, o, out):
    """The section points (phase 0) of a settled periodic start's orbit, as grouped.

    An orbit from the elastic family is given as ``(x + (1 - alpha) w, v, 0, 1)`` (one
    point set for the whole family), any other as ``(x, v, z, 0)``.
    """
    if not (out["converged"] and out["period"] > 0 and out["response"] in (
            RESPONSE_CODES["slide"], RESPONSE_CODES["stick-slip"])):
        return None
    p = int(out["period"])
    if np.all(np.isfinite(out["orbit"])):
        r = run_sections(system_parameters(system), out["orbit"], 0.0, 0.0,
                         p * 2 * math.pi / system.Omega,
                         section_times(system.Omega, 0, p, 0.0), root_tol=o["root_tol"],
                         tangent=False)
        pts = r.strobe
    else:
        pts = out["P"][-p:]
    if not out["family"]:
        return np.column_stack([pts, np.zeros(p)])
    w = pts[:, 2] - pts[:, 0]
    return np.column_stack([pts[:, 0] + (1.0 - system.alpha) * w, pts[:, 1], np.zeros(p),
                            np.ones(p)])


def _settings(settle, threads):
    """The settling options (validated, a dict) and the thread count checked.

    Raises
    ------
    ParameterError
        An unknown or out-of-range option, or ``threads`` not a whole number.
    """
    unknown = set(settle) - set(_SETTLE_DEFAULTS)
    if unknown:
        raise ParameterError(f"unknown settling options {sorted(unknown)}")
    _worker_count(threads)
    return _check_options({**_SETTLE_DEFAULTS, **settle, "strobe_phase": 0.0})


def _settle_grouped(system, x0, v0, z0, match_tol, o, threads):
    """Settle every start (``threads`` at once) and group them into attractors.

    Returns ``(outs, res, P, pts, ids, reps)``: each start's results, their arrays,
    the records, the orbits' section points, each start's attractor id (-1:
    unsettled) and the representative start of each attractor.
    """
    spring = {k: getattr(system, k) for k in ("zeta", "a_A", "Omega_A", "phi_A", "alpha",
                                               "u_y")}

    def one(i):
        s = System(system.a, system.Omega, system.eta, z0=float(z0[i]), **spring)
        out = settle_hysteretic(s, float(x0[i]), float(v0[i]), 0.0, o)
        return out, _orbit_points(s, o, out)

    pairs = settle_each(one, range(x0.size), threads)
    outs, pts = [q[0] for q in pairs], [q[1] for q in pairs]
    n = len(outs)
    res = {k: np.array([q[k] for q in outs]) for k in (
        "converged", "response", "period", "lyapunov", "settled_by", "periods_simulated")}
    res["multipliers"] = np.array([q["multipliers"] for q in outs], dtype=complex).reshape(n, 3)
    N = max(q["P"].shape[0] for q in outs)
    P = np.full((n, N, 3), np.nan)
    for i, q in enumerate(outs):
        P[i, N - q["P"].shape[0]:] = q["P"]
    ids, reps = _group(res, P, pts, np.arange(n), match_tol, ATTRACTOR_DEFAULTS["cloud_cover"],
                       ATTRACTOR_DEFAULTS["cloud_radius"])
    return outs, res, P, pts, ids, reps


def attractors_hysteretic(system, *, ics=None, starts=None,
                          match_tol=ATTRACTOR_DEFAULTS["match_tol"], threads=None, **settle):
    """:func:`stickslip.attractors` of a hysteretic :class:`~stickslip.System`.

    Starts: the grid ``ics`` (x0 values, v0 values) at the system's ``z0``, or
    explicit ``starts`` ``(n, 2)`` of (x0, v0) at the system's ``z0`` or ``(n, 3)`` of
    (x0, v0, z0), all at forcing phase 0, settled ``threads`` at once
    (:func:`~stickslip.analysis.hysteretic_classification.settle_each`; the result
    does not depend on it).  The dataset is the linear spring's
    (:func:`stickslip.attractors`) with ``attractor_z``, ``attractor_elastic_family``
    and, for ``(n, 3)`` starts, ``z0`` along ``start``.

    Raises
    ------
    ParameterError
        Malformed starts, a ``z0`` outside ``[-u_y, u_y]``, unknown or out-of-range
        settling options, ``threads`` not a whole number, before any run.
    """
    o = _settings(settle, threads)
    x0, v0, z0, explicit, (xs, vs) = _starts(system, ics, starts)
    outs, res, P, pts, ids, reps = _settle_grouped(system, x0, v0, z0, match_tol, o, threads)
    ds = _detail_dataset(system.a, system.Omega, system.eta, xs, vs, res, P, pts, ids, reps,
                         match_tol, explicit=explicit)
    rep = np.array([_representative(outs[j]) for j in reps]).reshape(len(reps), 3)
    for k, name in enumerate(("x", "v", "z")):
        ds[f"attractor_{name}"] = ("attractor", rep[:, k],
                                   {"long_name": f"representative {name} at forcing phase 0",
                                    "units": "1"})
    ds["attractor_elastic_family"] = (
        "attractor", np.array([outs[j]["family"] for j in reps], dtype=np.int8),
        {"long_name": "a family of elastic orbits, one per plastic offset z - u (1) or not "
                      "(0)", "flag_values": np.array([0, 1], dtype=np.int8),
         "flag_meanings": "no yes", "units": "1"})
    if explicit:
        ds = ds.assign_coords(z0=("start", z0, {"long_name": "initial plastic state at forcing "
                                                             "phase 0", "units": "1"}))
    ds.attrs.update(alpha=system.alpha, u_y=system.u_y, z0=system.z0)
    return ds


def hysteretic_count_plan(systems, ics, starts, threads, settle):
    """Every point's starts and the settling options, validated before any run.

    Returns the plan that :func:`count_hysteretic` runs.

    Raises
    ------
    ParameterError
        As :func:`attractors_hysteretic`, at the first point that fails.
    """
    o = _settings(settle, threads)
    return [(s, _starts(s, ics, starts)[:3]) for s in systems], o


def count_hysteretic(plan, match_tol, threads):
    """:func:`stickslip.count_attractors`' counts of each planned hysteretic point.

    Returns
    -------
    numpy.ndarray
        ``(n_points, 4)`` integers: attractors, unsettled starts, endless sticking
        among the attractors (0/1), a sliding cycle among them (0/1).
    """
    points, o = plan
    rows = np.zeros((len(points), 4), dtype=np.int64)
    for k, (s, (x0, v0, z0)) in enumerate(points):
        _, res, _, _, ids, reps = _settle_grouped(s, x0, v0, z0, match_tol, o, threads)
        labs = res["response"][reps] if reps else np.zeros(0, int)
        rows[k] = (len(reps), int((ids < 0).sum()), np.any(labs == RESPONSE_CODES["stick"]),
                   np.any(labs == RESPONSE_CODES["slide"]))
    return rows


def _representative(out):
    """A state at forcing phase 0 of the attractor a start reached."""
    if np.all(np.isfinite(out["orbit"])):
        return out["orbit"]
    return out["P"][-1] if out["P"].shape[0] else np.full(3, np.nan)
