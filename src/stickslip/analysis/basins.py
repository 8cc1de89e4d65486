"""Coexisting attractors and their basins, from a grid of initial conditions.

Each initial condition (x0, v0) at forcing phase 0 is settled by
:mod:`stickslip.analysis.classification` (adaptive blocks, Newton on the stroboscopic
map, exponents over independent segments).  Settled starts are then grouped
into distinct attractors:

* periodic orbits (``slide``, ``stick-slip``): the same period and the same set
  of ``p`` stroboscopic points within ``match_tol * (1 + max|P|)`` -- a set,
  so a period-p orbit reached at a different point of its cycle is one
  attractor;
* endless sticking (``stick``): every stuck start lies on the one segment of
  sticking states ``|lambda| <= 1 - |alpha|`` (a continuum of neutral
  orbits), counted as one attractor;
* non-periodic sets (``quasi-periodic``, ``chaotic``): the same label and
  Poincare clouds that cover each other (90 % of either cloud within 5 % of
  the larger extent of the other's points).

Unsettled starts belong to no attractor (basin id -1).
"""

from __future__ import annotations

import math

import numpy as np

from .classification import DEFAULTS, RESPONSE_CODES, _run_and_analyse, _threads_for
from stickslip.model.params import ParameterError
from stickslip.solve.strobe_map import StrobeMap
from stickslip.model.system import as_system, common_periods

from .attractor_groups import ATTRACTOR_DEFAULTS, _detail_dataset, _group, _ic_grid

__all__ = ["attractors", "count_attractors", "attractor_count_map", "symmetric_cycle_state",
           "overlap_comparison", "ATTRACTOR_DEFAULTS"]


def symmetric_cycle_state(a, Omega, eta):
    """State (x, v) at forcing phase 0 on the symmetric sliding cycle of eq. (16).

    The cycle reverses at x = 0 with ``v = a Omega cos(phi)`` at the forcing
    phase ``phi`` of (16) whose half-period slides backwards (``sin phi < 0``);
    phase 0 (= 2 pi) comes ``s = (2 pi - phi) / Omega < pi / Omega`` later,
    inside that half-period, where the sliding closed form (7) with
    ``sigma = -1`` gives ``x = eta (1 - cos s) + v_r sin s``,
    ``v = eta sin s + v_r cos s``.

    Raises
    ------
    ParameterError
        Where (16) has no root (``eta |T| > a Omega``).
    """
    from . import maps

    phi1, phi2 = maps.phase_shift(a, Omega, eta)
    if not np.isfinite(phi2):
        raise ParameterError(f"no symmetric cycle root of (16) at a={a}, Omega={Omega}, "
                             f"eta={eta}")
    vr = a * Omega * math.cos(float(phi2))
    s = (2 * math.pi - float(phi2)) / Omega
    return eta * (1 - math.cos(s)) + vr * math.sin(s), eta * math.sin(s) + vr * math.cos(s)


def _to_phase_zero(a, Omega, eta, x0, v0, phase0):
    """States at the next forcing phase 0 of starts given at forcing phase ``phase0``.

    Each start runs exactly (``simulate``) until ``tau = (2 pi - phase0) / Omega``;
    a state that ends sticking gets ``v = a Omega`` exactly and one that ends
    sliding at ``v_rel = 0`` is moved one ulp in its sliding direction, so the
    phase-0 run continues it (see ``classification._continuation``).
    """
    from stickslip.solve.trajectory import simulate

    x, v = x0.copy(), v0.copy()
    for i in np.flatnonzero(phase0 > 0):
        tr = simulate(a[i], Omega[i], eta[i], (2 * math.pi - phase0[i]) / Omega[i], x0=x0[i],
                      v0=v0[i], phase0=phase0[i], outputs=())
        fs = tr.final_state
        x[i], v[i] = fs["x"], fs["v"]
        if tr.stuck_forever or fs["phase"] == "stick":
            v[i] = a[i] * Omega[i]
        elif v[i] - a[i] * Omega[i] == 0.0:
            v[i] = np.nextafter(v[i], v[i] + fs["sign"])
    return x, v


def _orbit_points(a, Omega, eta, out, P, threads, model=None):
    """The stroboscopic points (phase 0) of each periodic settled start's orbit: one per
    map step of the common forcing period (``p`` points for the paper's model)."""
    n = out["response"].size
    q = 1 if model is None else max(int(common_periods(model["a_A"], Omega[:1],
                                                       model["Omega_A"][:1])[0]), 1)
    smap = StrobeMap(a, Omega, eta, model, q, 0.0)
    pts = [None] * n
    periodic = np.isin(out["response"], [RESPONSE_CODES["slide"], RESPONSE_CODES["stick-slip"]])
    periodic &= out["converged"] & (out["period"] > 0)
    for p in np.unique(out["period"][periodic]):
        idx = np.flatnonzero(periodic & (out["period"] == p))
        # from the located orbit (Newton) or the record's last point (recurrence)
        x = np.where(np.isfinite(out["orbit_x"][idx]), out["orbit_x"][idx], P[idx, -1, 0])
        v = np.where(np.isfinite(out["orbit_v"][idx]), out["orbit_v"][idx], P[idx, -1, 1])
        r = smap.sweep(idx, x, v, 0, int(p) // q, ("strobe",),
                       threads=_threads_for(idx.size, int(p), threads))
        for k, i in enumerate(idx):
            pts[i] = np.stack([r["strobe_x"][k], r["strobe_v"][k]], axis=-1)
    return pts


def _settle_starts(a, Omega, eta, x0, v0, kw, threads, model=None):
    opts = {k: kw.pop(k, DEFAULTS[k]) for k in ("n_transient", "n_record", "tol", "p_max",
                                                 "lyap_tol")}
    root_tol = kw.pop("root_tol", None)
    if kw and set(kw) - {"max_periods", "max_events", "newton_iters", "exp_rtol"}:
        raise ParameterError(f"unknown settling options {sorted(kw)}")
    out, P, r = _run_and_analyse(a, Omega, eta, x0, v0, opts["n_transient"], opts["n_record"],
                                 0.0, opts["tol"], opts["p_max"], opts["lyap_tol"], threads,
                                 root_tol, model=model, **kw)
    return out, P, r


def attractors(a, Omega=None, eta=None, *, ics=None, starts=None,
               match_tol=ATTRACTOR_DEFAULTS["match_tol"], threads=None, **settle):
    """Distinct long-term responses of one parameter point and their basins.

    Parameters
    ----------
    a, Omega, eta : float
        Model parameters -- or a :class:`stickslip.System` as ``a`` alone (the
        extended model's ``zeta``, ``a_A``, ``Omega_A``, ``phi_A`` are keywords
        too; its starts are at forcing phase 0).
    ics : (array_like, array_like), optional
        Initial positions and velocities at forcing phase 0; their grid
        (all pairs) is settled.  Default: 9 x 9 over [-4, 4]^2.
    starts : (n, 2) or (n, 3) array_like, optional
        Explicit starts (x0, v0) at forcing phase 0, or (x0, v0, phase) at a
        forcing phase in [0, 2 pi), instead of a grid; the basin is then along
        ``start`` (``x0``, ``v0`` as given).
    match_tol : float
        Two periodic orbits are one when their stroboscopic point sets agree
        within ``match_tol * (1 + max|P|)``.
    threads : int, optional
        numba threads.
    **settle
        Settling options of :func:`stickslip.classify` (``n_transient``,
        ``n_record``, ``max_periods``, ``max_events``, ``tol``, ...).  The
        hysteretic spring's ``alpha``, ``u_y``, ``z0`` (or a hysteretic system):
        the starts are settled on the section of ``(x, v, z)``
        (:mod:`stickslip.analysis.hysteretic_basins`; ``starts`` may then be
        ``(n, 3)`` of ``(x0, v0, z0)``, and the dataset gains ``attractor_z``).

    Returns
    -------
    xarray.Dataset
        Along ``attractor``: ``attractor_response`` (flags), ``attractor_period``,
        ``attractor_x``/``attractor_v`` (a representative state at phase 0),
        ``attractor_max_multiplier``, ``attractor_lyapunov``, ``basin_size``;
        on the (``v0``, ``x0``) grid: ``basin`` (attractor id, -1 unsettled,
        flags naming each attractor), ``response`` and ``settled_by``.

    Raises
    ------
    ParameterError
        Parameters outside the model, malformed ``ics`` or unknown options.
    """
    for name, val in (("a", a), ("Omega", Omega), ("eta", eta)):
        if np.ndim(val) != 0:
            raise ParameterError(f"{name} must be a scalar (use count_attractors for many "
                                 f"points)")
    model = {k: settle.pop(k) for k in ("zeta", "a_A", "Omega_A", "phi_A", "alpha", "u_y", "z0")
             if k in settle}
    system = as_system(a, Omega, eta, **model, hysteretic=True)
    if system.is_hysteretic:  # the section of (x, v, z): analysis/hysteretic_basins
        from .hysteretic_basins import attractors_hysteretic
        return attractors_hysteretic(system, ics=ics, starts=starts, match_tol=match_tol,
                                     threads=threads, **settle)
    return count_attractors(system.a, system.Omega, system.eta, ics=ics, starts=starts,
                            match_tol=match_tol, threads=threads, _detail=True,
                            _model=None if system.is_paper_model else system, **settle)


def count_attractors(a, Omega, eta, *, ics=None, starts=None,
                     match_tol=ATTRACTOR_DEFAULTS["match_tol"], threads=None, _detail=False,
                     _model=None, **settle):
    """Number of distinct attractors reached from the start grid, for many parameter points.

    Parameters as in :func:`attractors`; ``a``, ``Omega``, ``eta`` broadcast to
    one set of points.  The model's keywords: ``zeta``, ``a_A``, ``Omega_A``,
    ``phi_A`` (one value for every point) and the hysteretic spring's ``alpha``,
    ``u_y``, ``z0`` (broadcast with the points).  Where the spring yields
    (``alpha < 1`` and ``u_y`` finite) a point's starts are settled on the section
    of ``(x, v, z)`` and grouped as :func:`attractors` groups them there
    (:mod:`stickslip.analysis.hysteretic_basins`); the other points as the linear
    spring's.  With these keywords ``starts`` of shape ``(n, 3)`` are
    ``(x0, v0, z0)`` at forcing phase 0 (``z0 = 0`` where the spring is linear).

    Returns
    -------
    xarray.Dataset
        Along ``point``: ``n_attractors``, ``n_unsettled_starts``, ``has_stick``
        and ``has_sliding_cycle`` (a settled ``slide`` attractor among them); with
        the spring's keywords also ``alpha``, ``u_y``, ``z0`` as coordinates.

    Raises
    ------
    ParameterError
        As :func:`attractors`; a model keyword outside its range or an extended
        model's keyword that is not one value, before any run.
    """
    model = {k: settle.pop(k) for k in (*_EXTENDED, *_SPRING) if k in settle}
    if model and _model is None:
        return _count_with_model(a, Omega, eta, model, ics, starts, match_tol, threads, settle)
    return _count_linear(a, Omega, eta, ics, starts, match_tol, threads, _detail, _model,
                         settle)


#: the extended model's keywords (one value for all points) and the spring's (broadcast)
_EXTENDED = ("zeta", "a_A", "Omega_A", "phi_A")
_SPRING = ("alpha", "u_y", "z0")


def _count_with_model(a, Omega, eta, model, ics, starts, match_tol, threads, settle):
    """:func:`count_attractors` with model keywords: each point on its own section.

    Every point's system, starts and options are checked before any run; the linear
    spring's points go through :func:`count_attractors` itself, the yielding ones
    through :func:`~stickslip.analysis.hysteretic_basins.count_hysteretic`.
    """
    from stickslip.model.system import System

    from .hysteretic_basins import count_hysteretic, hysteretic_count_plan

    for k in _EXTENDED:
        if k in model and np.ndim(model[k]) != 0:
            raise ParameterError(f"{k} must be one value for every point here, got an array "
                                 f"of shape {np.shape(model[k])}")
    ext = {k: model[k] for k in _EXTENDED if k in model}
    cols = np.broadcast_arrays(*(np.atleast_1d(np.asarray(q, dtype=float)) for q in (
        a, Omega, eta, model.get("alpha", 1.0), model.get("u_y", math.inf),
        model.get("z0", 0.0))))
    a_, om_, eta_, al_, uy_, z0_ = (np.ascontiguousarray(c.ravel()) for c in cols)
    systems = [System(float(a_[i]), float(om_[i]), float(eta_[i]), alpha=float(al_[i]),
                      u_y=float(uy_[i]), z0=float(z0_[i]), **ext) for i in range(a_.size)]
    hyst = np.array([s.is_hysteretic for s in systems], dtype=bool)
    lin_starts = starts
    if starts is not None and not hyst.all():
        st = np.asarray(starts, dtype=float)
        if st.ndim == 2 and st.shape[1] == 3:  # (x0, v0, z0): no plastic state there
            if np.any(st[:, 2] != 0):
                raise ParameterError("z0 must be 0 for a linear spring (alpha = 1 or u_y = "
                                     "inf): the starts' third column is z0 with the spring's "
                                     "keywords")
            lin_starts = st[:, :2]
    plan = hysteretic_count_plan([systems[i] for i in np.flatnonzero(hyst)], ics, starts,
                                 threads, dict(settle)) if hyst.any() else None
    rows = np.zeros((a_.size, 4), dtype=np.int64)
    attrs = {}
    lin = np.flatnonzero(~hyst)
    if lin.size:
        s0 = systems[lin[0]]
        ds = _count_linear(a_[lin], om_[lin], eta_[lin], ics, lin_starts, match_tol, threads,
                           False, None if s0.is_paper_model else s0, dict(settle))
        rows[lin] = np.column_stack([ds[k].values for k in _COUNTS])
        attrs = dict(ds.attrs)
    if hyst.any():
        rows[hyst] = count_hysteretic(plan, match_tol, threads)
        attrs = {"n_starts": int(plan[0][0][1][0].size), "match_tol": float(match_tol)}
    ds = _counts_dataset(a_, om_, eta_, rows, attrs)
    spring = {"alpha": ("point", al_, {"long_name": "post-yield stiffness ratio", "units": "1"}),
              "u_y": ("point", uy_, {"long_name": "yield displacement u_y/x_s (inf: linear "
                                                  "spring)", "units": "1"}),
              "z0": ("point", z0_, {"long_name": "initial plastic state z0/x_s", "units": "1"})}
    ds = ds.assign_coords(spring)
    ds.attrs.update({k: float(v) for k, v in ext.items()})
    return ds


#: count_attractors' variables, in the order of count_hysteretic's columns
_COUNTS = ("n_attractors", "n_unsettled_starts", "has_stick", "has_sliding_cycle")


def _count_linear(a, Omega, eta, ics, starts, match_tol, threads, _detail, _model, settle):
    """:func:`count_attractors` of the linear spring (``_model``: the extended model)."""
    phases = None
    if starts is not None:
        st = np.asarray(starts, dtype=float)
        if st.ndim != 2 or st.shape[1] not in (2, 3) or st.shape[0] < 1 \
                or not np.all(np.isfinite(st)):
            raise ParameterError("starts must be a finite (n, 2) array of (x0, v0) or (n, 3) "
                                 "of (x0, v0, forcing phase)")
        if ics is not None:
            raise ParameterError("give ics (a grid) or starts (explicit), not both")
        xs, vs = st[:, 0], st[:, 1]
        X, V = xs, vs
        if st.shape[1] == 3:
            phases = st[:, 2]
            if np.any((phases < 0) | (phases >= 2 * math.pi)):
                raise ParameterError("the forcing phase of each start must lie in [0, 2 pi)")
    else:
        xs, vs = _ic_grid(ics)
        V, X = np.meshgrid(vs, xs, indexing="ij")
    a_, om_, eta_ = (q.ravel() for q in np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(q, dtype=float)) for q in (a, Omega, eta))))
    n_pt, n_ic = a_.size, X.size
    A = np.repeat(a_, n_ic)
    OM = np.repeat(om_, n_ic)
    E = np.repeat(eta_, n_ic)
    X0 = np.tile(X.ravel(), n_pt)
    V0 = np.tile(V.ravel(), n_pt)
    model = None
    if _model is not None:
        if phases is not None:
            raise ParameterError("starts at a forcing phase other than 0 are not supported "
                                 "for the extended model: give (n, 2) starts at phase 0")
        model = {"zeta": np.full(A.size, _model.zeta), "a_A": np.full(A.size, _model.a_A),
                 "Omega_A": np.full(A.size, _model.omega_a),
                 "phi_A": np.full(A.size, _model.phi_A)}
    if phases is not None:
        X0, V0 = _to_phase_zero(A, OM, E, X0, V0, np.tile(phases, n_pt))
    out, P, r = _settle_starts(A, OM, E, X0, V0, dict(settle), threads, model)
    pts = _orbit_points(A, OM, E, out, P, threads, model)
    n_att = np.zeros(n_pt, dtype=np.int32)
    n_uns = np.zeros(n_pt, dtype=np.int32)
    has_stick = np.zeros(n_pt, dtype=np.int8)
    has_slide = np.zeros(n_pt, dtype=np.int8)
    cover, radius = ATTRACTOR_DEFAULTS["cloud_cover"], ATTRACTOR_DEFAULTS["cloud_radius"]
    for k in range(n_pt):
        sel = np.arange(k * n_ic, (k + 1) * n_ic)
        ids, reps = _group(out, P, pts, sel, match_tol, cover, radius)
        n_att[k] = len(reps)
        n_uns[k] = int((ids < 0).sum())
        labs = out["response"][reps] if reps else np.zeros(0, int)
        has_stick[k] = np.any(labs == RESPONSE_CODES["stick"])
        has_slide[k] = np.any(labs == RESPONSE_CODES["slide"])
        if _detail:
            return _detail_dataset(a_[0], om_[0], eta_[0], xs, vs, out, P, pts, ids, reps,
                                   match_tol, explicit=starts is not None)
    return _counts_dataset(a_, om_, eta_, np.column_stack([n_att, n_uns, has_stick, has_slide]),
                           {"n_starts": int(n_ic), "match_tol": float(match_tol)})


def _counts_dataset(a_, om_, eta_, rows, attrs):
    """:func:`count_attractors`' dataset of the counts ``rows`` (columns :data:`_COUNTS`)."""
    import xarray as xr

    from stickslip.model.metadata import BOOL_FLAGS, PARAM_ATTRS, flag_attrs

    n_att, n_uns = rows[:, 0].astype(np.int32), rows[:, 1].astype(np.int32)
    has_stick, has_slide = rows[:, 2].astype(np.int8), rows[:, 3].astype(np.int8)
    n_pt = a_.size
    return xr.Dataset(
        {"n_attractors": ("point", n_att, {"long_name": "distinct attractors reached from the "
                                                        "start grid", "units": "1"}),
         "n_unsettled_starts": ("point", n_uns, {"long_name": "starts not settled within the "
                                                              "budget", "units": "1"}),
         "has_stick": ("point", has_stick, flag_attrs(BOOL_FLAGS, "endless sticking is one of "
                                                                  "the attractors")),
         "has_sliding_cycle": ("point", has_slide,
                               flag_attrs(BOOL_FLAGS, "a sliding cycle is one of the "
                                                      "attractors"))},
        coords={"point": ("point", np.arange(n_pt), {"long_name": "point index", "units": "1"}),
                "a": ("point", a_, PARAM_ATTRS["a"]),
                "Omega": ("point", om_, PARAM_ATTRS["Omega"]),
                "eta": ("point", eta_, PARAM_ATTRS["eta"])},
        attrs=dict(attrs))


def attractor_count_map(a_range, Omega_range, n_a, n_Omega, etas, *, ics=None,
                        match_tol=ATTRACTOR_DEFAULTS["match_tol"], threads=None, **settle):
    """Number of coexisting attractors on a log (a, Omega) grid per eta, with the overlap.

    Parameters
    ----------
    a_range, Omega_range : (float, float)
        Grid ends (geometric spacing, as in Fig. 6).
    n_a, n_Omega : int
        Grid sizes.
    etas : sequence of float
        Friction ratios (one panel each).
    ics, match_tol, threads, **settle
        As :func:`count_attractors` (its model keywords, the yielding spring's
        ``alpha``, ``u_y``, ``z0`` included, one value each for the whole map, kept
        as attributes).

    Returns
    -------
    xarray.Dataset
        ``n_attractors``, ``n_unsettled_starts``, ``has_stick``,
        ``has_sliding_cycle`` and the analytic ``overlap`` ((11) and (17)) on
        (``eta``, ``a``, ``Omega``).

    Raises
    ------
    ParameterError
        Grid sizes below 1, parameters outside the model or a model keyword that is
        not one value.
    """
    import xarray as xr

    from . import maps
    from stickslip.model.metadata import BOOL_FLAGS, PARAM_ATTRS, flag_attrs

    if int(n_a) < 1 or int(n_Omega) < 1:
        raise ParameterError(f"n_a and n_Omega must be >= 1, got {n_a}, {n_Omega}")
    for k in (*_EXTENDED, *_SPRING):
        if k in settle and np.ndim(settle[k]) != 0:
            raise ParameterError(f"{k} must be one value for the whole map, got an array of "
                                 f"shape {np.shape(settle[k])}")
    spring = {k: float(settle[k]) for k in (*_EXTENDED, *_SPRING) if k in settle}
    a = np.geomspace(*a_range, int(n_a))
    om = np.geomspace(*Omega_range, int(n_Omega))
    etas = np.atleast_1d(np.asarray(etas, dtype=float))
    E, AA, OM = np.meshgrid(etas, a, om, indexing="ij")
    flat = count_attractors(AA.ravel(), OM.ravel(), E.ravel(), ics=ics, match_tol=match_tol,
                            threads=threads, **settle)
    shape = E.shape
    dims = ("eta", "a", "Omega")
    data = {k: (dims, flat[k].values.reshape(shape), dict(flat[k].attrs))
            for k in ("n_attractors", "n_unsettled_starts", "has_stick", "has_sliding_cycle")}
    overlap = maps.sticking_possible(AA, OM) & maps.sliding_possible(AA, OM, E)
    data["overlap"] = (dims, overlap.astype(np.int8),
                       flag_attrs(BOOL_FLAGS, "endless sticking (11) and the symmetric sliding "
                                              "cycle (17) both possible"))
    return xr.Dataset(data, coords={"eta": ("eta", etas, PARAM_ATTRS["eta"]),
                                    "a": ("a", a, PARAM_ATTRS["a"]),
                                    "Omega": ("Omega", om, PARAM_ATTRS["Omega"])},
                      attrs={**flat.attrs, **spring})


def overlap_comparison(counts):
    """The simulated attractor count against the analytic overlap region, per eta.

    Parameters
    ----------
    counts : xarray.Dataset
        ``n_attractors`` with coordinates ``a``, ``Omega``, ``eta`` (along
        ``point`` as :func:`count_attractors` returns, or on a grid).

    Returns
    -------
    xarray.Dataset
        Along ``eta``: ``overlap_points`` (where (11) and (17) hold at once),
        ``overlap_bistable`` (of those, with >= 2 attractors),
        ``bistable_points`` and ``bistable_outside_overlap``, and
        ``unsettled_starts``.

    Raises
    ------
    ParameterError
        When ``counts`` lacks ``n_attractors``.
    """
    import xarray as xr

    from . import maps
    from stickslip.model.metadata import PARAM_ATTRS

    if "n_attractors" not in counts:
        raise ParameterError("counts must hold n_attractors (from count_attractors)")
    flat = counts.stack(_p=[d for d in counts["n_attractors"].dims]) \
        if counts["n_attractors"].ndim > 1 else counts
    a, om, eta = (np.broadcast_to(flat[k].values, flat["n_attractors"].shape)
                  for k in ("a", "Omega", "eta"))
    n = flat["n_attractors"].values
    overlap = maps.sticking_possible(a, om) & maps.sliding_possible(a, om, eta)
    bi = n >= 2
    etas = np.unique(eta)
    rows = {k: [] for k in ("overlap_points", "overlap_bistable", "bistable_points",
                            "bistable_outside_overlap", "unsettled_starts")}
    uns = flat["n_unsettled_starts"].values if "n_unsettled_starts" in flat else np.zeros_like(n)
    for e in etas:
        m = eta == e
        rows["overlap_points"].append(int((overlap & m).sum()))
        rows["overlap_bistable"].append(int((overlap & bi & m).sum()))
        rows["bistable_points"].append(int((bi & m).sum()))
        rows["bistable_outside_overlap"].append(int((bi & ~overlap & m).sum()))
        rows["unsettled_starts"].append(int(uns[m].sum()))
    names = {"overlap_points": "points where (11) and (17) hold (analytic overlap)",
             "overlap_bistable": "overlap points with two or more attractors",
             "bistable_points": "points with two or more attractors",
             "bistable_outside_overlap": "points with two or more attractors outside the "
                                         "overlap",
             "unsettled_starts": "starts not settled within the budget"}
    return xr.Dataset({k: ("eta", np.array(v, dtype=np.int64), {"long_name": names[k],
                                                                 "units": "1"})
                       for k, v in rows.items()},
                      coords={"eta": ("eta", etas, PARAM_ATTRS["eta"])})

