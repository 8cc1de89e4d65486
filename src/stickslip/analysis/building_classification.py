"""Long-term responses of the building under the harmonic base, on the section of (q, v).

The paper's classifier (:mod:`stickslip.analysis.classification`) settles the block on
the Poincare section of ``(x, v)`` at forcing phase 0; the building
(:class:`stickslip.solve.building_harmonic.HarmonicBuilding`) has the whole state
``(q, v)`` of its ``N`` degrees of freedom (the base slab first, relative to the
ground), and this module settles it on that ``2 N``-dimensional section by the same
rules, as the hysteretic spring's classifier does on ``(x, v, z)``:

* a first run of ``n_transient`` periods, then records of ``n_record`` periods at
  forcing phase 0, continued exactly in blocks while the budget (``max_periods``)
  allows;
* the minimal period ``p <= p_max`` at which the record's points recur within
  ``tol (1 + max |P|)``;
* the exact one-period Jacobians rebuilt from each period's events: each phase's flow
  ``exp(M s)`` of the augmented state ``(q, v, a sin theta, a cos theta, 1)`` and, at
  each event, the saltation matrix ``I + (f+ - f-) c^T / (c . f-)`` of its event row
  ``c`` (a slide end: ``g_e . v``; a stick end: the stuck force ``lambda_e``); a section
  point inside a stuck phase has ``g_e . dv`` projected out (the mass-metric projection
  onto the constraint), as the run's start does;
* the largest Lyapunov exponent of the record's maps (whole record and both halves);
* Newton's method on the ``p``-fold map with that Jacobian, where a record contracts
  but has not yet recurred, while every iterate has the first one's events (the same
  branch of the piecewise-smooth map), accepted when the residual is within ``tol (1 +
  max|P|)``, every multiplier lies inside the unit circle and the record's distance to
  the orbit (point by point, phase by phase) is smaller over its last quarter than over
  its first (the trajectory approaches this orbit, not a coexisting one).

A record whose points move away at every period (a resonance the friction cannot
bound: the rigid building at ``Omega = 1`` slides further each period when ``eta < pi a
Omega^2 / 4``) has no long-term state to label: ``undetermined``, unsettled.

Labels (:data:`~stickslip.analysis.responses.RESPONSES`) are the base's: ``stick``
(the base stuck through the whole record and the record periodic: the superstructure
rings down to the ground's forced response on a stuck base), ``slide`` (periodic, the
base never sticks), ``stick-slip`` (periodic with base stick phases), ``chaotic`` /
``quasi-periodic`` (not periodic; the exponent above or within ``lyap_tol``), as the
paper's classifier has them.

Each rebuilt period is checked against the run: its end state must be the run's next
section point to ``1e-7 (1 + max |P|)`` and its phases the run's.  A period that fails
the check has no Jacobian, and the exponent is then NaN (never a guess).
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError
from stickslip.solve.building_harmonic import HarmonicBuilding, run_harmonic

from .responses import (LYAPUNOV_START, RESPONSE_CODES, RESPONSES, Classification,
                        _candidate_period, _correlation_dimension, _period)

__all__ = ["classify_building", "classify_building_batch", "phase_matrix",
           "period_jacobian"]

_REBUILD_TOL = 1e-7  # a rebuilt period's end against the run's section point (relative)
_EV_STICK_START, _EV_STICK_END, _EV_REVERSAL = 0, 1, 2


def phase_matrix(mat, Omega, ph):
    """The phase's flow matrix on ``(q, v, P, Q, 1)`` and its stuck forces' rows.

    Parameters
    ----------
    mat : tuple
        ``(mass, K, C, G, f_kin, f_static)`` (:meth:`HarmonicBuilding.matrices`).
    Omega : float
        The forcing's frequency: ``P = a sin theta``, ``Q = a cos theta``.
    ph : sequence of int
        Per contact: 0 stuck, +-1 the sign of its sliding velocity (a contact with
        ``f_static = 0`` is no element and ignored).

    Returns
    -------
    M : numpy.ndarray (2N + 3, 2N + 3)
        ``Y' = M Y``.
    lam : dict
        Contact -> the row ``r`` of its stuck force, ``lambda_e = r . Y``.
    """
    mass, K, C, G, fk, fs = mat
    N = mass.size
    d = 2 * N + 3
    iP, iQ, i1 = 2 * N, 2 * N + 1, 2 * N + 2
    F = np.zeros((N, d))  # the forces besides the stuck ones: F = row . Y
    F[:, :N] = -K
    F[:, N:2 * N] = -C
    F[:, iP] = mass * Omega ** 2  # -mass a_g with a_g = -Omega^2 a sin theta
    stuck = []
    for e in range(G.shape[0]):
        if fs[e] <= 0:
            continue
        if ph[e] == 0:
            stuck.append(e)
        else:
            F[:, i1] -= G[e] * fk[e] * np.sign(ph[e])
    Mi = np.diag(1.0 / mass)
    lam = {}
    if stuck:
        Gs = G[stuck]
        X = np.linalg.solve(Gs @ Mi @ Gs.T, Gs @ Mi)
        Pp = Mi - Mi @ Gs.T @ X
        rows = -X @ F
        lam = {e: rows[a] for a, e in enumerate(stuck)}
    else:
        Pp = Mi
    M = np.zeros((d, d))
    M[:N, N:2 * N] = np.eye(N)
    M[N:2 * N] = Pp @ F
    M[iP, iQ], M[iQ, iP] = Omega, -Omega
    return M, lam


def _expm(A):
    """``exp(A)`` by scaling and squaring a Taylor series (plain numpy on small matrices:
    scipy's Pade form calls threaded LAPACK, 300x slower on a loaded machine)."""
    norm = float(np.abs(A).sum(axis=1).max())
    s = max(0, math.ceil(math.log2(norm / 0.25))) if norm > 0.25 else 0
    B = A / 2.0 ** s
    E = np.eye(A.shape[0])
    term = np.eye(A.shape[0])
    for j in range(1, 17):  # ||B|| <= 1/4: the tail is below 0.25^17 / 17! ~ 1e-24
        term = term @ B / j
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


def _velocity_projection(mat, ph):
    """``I - Mi G_S^T (G_S Mi G_S^T)^-1 G_S``: velocities onto the stuck set's constraint."""
    mass, G, fs = mat[0], mat[3], mat[5]
    stuck = [e for e in range(G.shape[0]) if fs[e] > 0 and ph[e] == 0]
    N = mass.size
    if not stuck:
        return np.eye(N)
    Mi = np.diag(1.0 / mass)
    Gs = G[stuck]
    return np.eye(N) - Mi @ Gs.T @ np.linalg.solve(Gs @ Mi @ Gs.T, Gs)


def period_jacobian(mat, Omega, amp, x0, ph0, t0, t1, events, phase0=0.0):
    """The exact Jacobian of the flow from ``t0`` to ``t1`` through the given events.

    Parameters
    ----------
    mat : tuple
        The model's matrices (:meth:`HarmonicBuilding.matrices`).
    Omega, amp, phase0 : float
        The ground ``amp sin(Omega tau + phase0)``.
    x0 : array (2N,)
        ``(q, v)`` at ``t0``.
    ph0 : sequence of int
        The contacts' phases at ``t0`` (0 stuck, +-1 sliding).
    t0, t1 : float
        The interval.
    events : numpy structured array
        The run's events in ``(t0, t1)`` (fields ``t``, ``element``, ``kind``), in order.

    Returns
    -------
    J : numpy.ndarray (2N, 2N)
        ``d x(t1) / d x(t0)``; ``g_e . dv`` of a contact stuck at ``t0`` projected out.
    x1 : numpy.ndarray (2N,)
        The rebuilt state at ``t1``.
    ph1 : numpy.ndarray
        The rebuilt phases at ``t1``.
    """
    N = mat[0].size
    n2 = 2 * N
    ph = np.array(ph0, dtype=np.int64)
    th = Omega * t0 + phase0
    Y = np.concatenate((x0, [amp * math.sin(th), amp * math.cos(th), 1.0]))
    J = np.eye(n2)
    J[N:, N:] = _velocity_projection(mat, ph)
    M, lam = phase_matrix(mat, Omega, ph)
    t = t0
    for ev in events:
        E = _expm(M * (float(ev["t"]) - t))
        Y = E @ Y
        J = E[:n2, :n2] @ J
        e, kind = int(ev["element"]), int(ev["kind"])
        c = np.zeros(Y.size)
        if kind == _EV_STICK_END:
            if e not in lam:
                raise ValueError(f"a stick end of contact {e}, which is not stuck")
            c = lam[e]
            ph[e] = -1 if c @ Y > 0 else 1  # it slides against the force that held it
        else:
            if ph[e] == 0:
                raise ValueError(f"a slide end of contact {e}, which is stuck")
            c[N:n2] = mat[3][e]
            ph[e] = 0 if kind == _EV_STICK_START else -ph[e]
        f_minus = M @ Y
        M, lam = phase_matrix(mat, Omega, ph)
        if kind == _EV_STICK_START:  # onto the constraint, as the run's law sets it
            Y[N:n2] = _velocity_projection(mat, ph) @ Y[N:n2]
        f_plus = M @ Y
        den = c @ f_minus
        if not abs(den) > 0:
            raise ValueError("a tangential event: the saltation matrix is undefined")
        J = (np.eye(n2) + np.outer((f_plus - f_minus)[:n2], c[:n2]) / den) @ J
        t = float(ev["t"])
    E = _expm(M * (t1 - t))
    Y = E @ Y
    return E[:n2, :n2] @ J, Y[:n2], ph


class _Record:
    """A run of ``n`` periods from a section point: its points, phases and Jacobians."""

    def __init__(self, model, x0, n, opts, tangent=True):
        N = model.n_dof
        T = model.period
        times = T * np.arange(n + 1)
        r = run_harmonic(model, n * T, q0=x0[:N], v0=x0[N:], sample_times=times,
                         root_tol=opts["root_tol"], max_events=opts["max_events"])
        self.ok = r.status == 0
        self.status_name = r.status_name
        self.n_events = int(r.events.size)
        self.events = r.events
        if not self.ok:
            return
        self.P = np.hstack((r.dense["q"], r.dense["v"]))
        self.ph = np.rint(r.dense["phase"]).astype(np.int64)
        self.times = times
        ev = r.events
        self.cut = np.searchsorted(ev["t"], times[1:-1], side="left")
        self.jac = None
        if tangent:
            self.jac = self._jacobians(model, n)

    def period_events(self, k):
        """The events of period ``k``."""
        lo = 0 if k == 0 else self.cut[k - 1]
        hi = self.events.size if k == len(self.cut) else self.cut[k]
        return self.events[lo:hi]

    def _jacobians(self, model, n):
        mat = model._mat
        scale = 1.0 + np.abs(self.P).max()
        out = np.full((n, self.P.shape[1], self.P.shape[1]), np.nan)
        for k in range(n):
            ev = self.period_events(k)
            try:
                J, x1, ph1 = period_jacobian(mat, model.Omega, model.a, self.P[k], self.ph[k],
                                             self.times[k], self.times[k + 1], ev)
            except (ValueError, np.linalg.LinAlgError):
                continue
            if (np.abs(x1 - self.P[k + 1]).max() <= _REBUILD_TOL * scale
                    and np.array_equal(ph1 * (mat[5] > 0), self.ph[k + 1] * (mat[5] > 0))):
                out[k] = J
        return out

    def base_counts(self, lo, hi):
        """The base's (stick starts, reversals, events) in periods ``lo <= k < hi``."""
        t0, t1 = self.times[lo], self.times[hi]
        ev = self.events[(self.events["t"] >= t0) & (self.events["t"] < t1)]
        base = ev["element"] == 0
        return (int(np.count_nonzero(base & (ev["kind"] == _EV_STICK_START))),
                int(np.count_nonzero(base & (ev["kind"] == _EV_REVERSAL))),
                int(np.count_nonzero(base)))


def _exponent(jac, u0):
    """Mean log stretch of ``u0`` through the maps ``jac`` (the first a warm-up); NaN if
    any map is missing."""
    if len(jac) < 2 or not np.all(np.isfinite(jac)):
        return math.nan
    u = jac[0] @ u0
    nu = np.linalg.norm(u)
    if not nu > 0:
        return -math.inf
    u = u / nu
    total = 0.0
    for J in jac[1:]:
        w = J @ u
        nw = np.linalg.norm(w)
        if not nw > 0:
            return -math.inf
        total += math.log(nw)
        u = w / nw
    return total / (len(jac) - 1)


def _start_vector(n2):
    """The tangent iteration's start: the paper classifier's on (x, v) for one degree of
    freedom (so a rigid building's exponent is the paper's, map for map), else a fixed
    unit vector off every coordinate plane."""
    if n2 == 2:
        return np.array(LYAPUNOV_START, dtype=float)
    u = np.cos(0.7 + 1.3 * np.arange(n2)) + 1.5
    return u / np.linalg.norm(u)


def _grows(P):
    """The record's points move away for good: ``|P_n|`` increases at every period and by
    more than 5 % over the record (a resonance whose friction cannot bound it, such as
    the rigid building's at ``Omega = 1``: Den Hartog's ``eta < pi a Omega^2 / 4``)."""
    r = np.abs(P).max(axis=1)
    return bool(np.all(np.diff(r) > 0) and r[-1] > 1.05 * r[0])


def _monodromy(jac):
    M = np.eye(jac.shape[1])
    for J in jac:
        M = J @ M
    return M


_DEFAULTS = {"n_transient": 500, "n_record": 200, "tol": 1e-7, "p_max": 50,
             "lyap_tol": 0.02, "max_periods": 2000, "newton_iters": 8, "exp_rtol": 0.25,
             "root_tol": 1e-13, "max_events": None}


def _options(kw):
    o = dict(_DEFAULTS)
    unknown = set(kw) - set(o)
    if unknown:
        raise ParameterError(f"unknown settings {sorted(unknown)}; allowed: {sorted(o)}")
    o.update({k: v for k, v in kw.items()})
    for name in ("n_transient", "n_record", "p_max", "max_periods", "newton_iters"):
        v = o[name]
        lo = {"n_record": 8, "p_max": 1}.get(name, 0)
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ParameterError(f"{name} must be an integer >= {lo}, got {v!r}")
    for name in ("tol", "lyap_tol", "exp_rtol", "root_tol"):
        v = o[name]
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{name} must be a finite number > 0, got {v!r}")
    o["max_periods"] = max(o["max_periods"], o["n_transient"] + o["n_record"])
    return o


def _newton(model, x, p, scale, opts):
    """Newton's method on the p-fold map from ``x``: ``(orbit point, monodromy, periods
    run)``, the point None when it was not located."""
    used = 0
    seq0 = None
    for _ in range(opts["newton_iters"]):
        rec = _Record(model, x, p, opts)
        used += p
        if not rec.ok or not np.all(np.isfinite(rec.jac)):
            return None, None, used
        seq = (rec.events["element"].tolist(), rec.events["kind"].tolist())
        if seq0 is None:
            seq0 = seq
        elif seq != seq0:
            return None, None, used  # another branch of the piecewise-smooth map
        M = _monodromy(rec.jac)
        resid = rec.P[p] - rec.P[0]
        if np.abs(resid).max() <= opts["tol"] * scale:
            return rec.P[0], M, used
        A = M - np.eye(M.shape[0])
        try:
            x = rec.P[0] + np.linalg.solve(A, -resid)
        except np.linalg.LinAlgError:
            return None, None, used
    return None, None, used


def _approaches(P, xo, model, p, opts):
    """Whether the record ``P`` approaches the period-p orbit through ``xo`` (not a
    coexisting one): its largest distance to the orbit over the last quarter is below
    that over the first (each point against the orbit's point of the same phase)."""
    orbit = _Record(model, xo, p, opts, tangent=False)
    if not orbit.ok:
        return False
    pts = orbit.P[:p]  # the orbit's p section points, from xo on
    n = P.shape[0]
    # record point j is at the orbit phase (j - (n - 1)) mod p, xo being the last's
    ph = np.mod(np.arange(n) - (n - 1), p)
    d = np.abs(P - pts[ph]).max(axis=1)
    q = max(n // 4, 1)
    return bool(d[-q:].max() < d[:q].max())


#: How near the p-orbit's point a stable fixed point of the d-fold map must lie (in
#: tol (1 + max |P|)) to be the same orbit: a slowly contracting orbit whose multiplier
#: nearly turns back on itself after p periods recurs best at p, and its record's points
#: are then only that near the orbit.
_SAME_ORBIT = 1000.0


def _minimal_period(model, x, p, scale, opts):
    """``(d, point, periods run)``: the smallest divisor d of p with a stable fixed point of
    the d-fold map (Newton from ``x``) within ``_SAME_ORBIT`` tolerances of ``x``; ``(p, x,
    periods)`` when there is none."""
    used = 0
    for d in range(1, p):
        if p % d:
            continue
        xd, M, u = _newton(model, x, d, scale, opts)
        used += u
        if (xd is not None and np.abs(np.linalg.eigvals(M)).max() < 1.0
                and np.abs(xd - x).max() <= _SAME_ORBIT * opts["tol"] * scale):
            return d, xd, used
    return p, x, used


def classify_building(model, *, q0=None, v0=None, **settings):
    """Classify the building's long-term response under the harmonic base.

    Parameters
    ----------
    model : HarmonicBuilding
        The building and the ground's ``a``, ``Omega`` (the paper's units).
    q0, v0 : array (n_dof,), optional
        The start at ``tau = 0``, relative to the ground (default rest).
    **settings
        ``n_transient`` (500), ``n_record`` (200, >= 8; the paper classifier's), ``tol``
        (1e-7), ``p_max`` (50, capped at ``n_record // 2``), ``lyap_tol`` (0.02 per forcing period),
        ``max_periods`` (2000, Newton's runs included), ``newton_iters`` (8),
        ``exp_rtol`` (0.25), ``root_tol`` (1e-13), ``max_events`` (None).

    Returns
    -------
    Classification
        As :func:`stickslip.classify`, on the section of ``(q, v)``: ``multipliers`` has
        ``2 n_dof`` entries, ``strobe`` holds the last record's ``q(n, dof)`` and
        ``v(n, dof)``; ``n_stick_per_period`` and ``n_reversals_per_period`` count the
        base's.

    Raises
    ------
    ParameterError
        ``model`` not a HarmonicBuilding, a start or setting out of range.
    """

    from stickslip.solve.building_harmonic import _start

    if not isinstance(model, HarmonicBuilding):
        raise ParameterError(f"model must be a HarmonicBuilding, got {type(model).__name__}")
    o = _options(settings)
    N = model.n_dof
    x = np.concatenate((_start("q0", q0, N), _start("v0", v0, N)))
    n_rec = o["n_record"]
    p_max = max(min(o["p_max"], n_rec // 2), 1)
    T = model.period
    # the transient: one run without samples, ended at forcing phase 0
    periods = events = 0
    if o["n_transient"]:
        r = run_harmonic(model, o["n_transient"] * T, q0=x[:N], v0=x[N:],
                         root_tol=o["root_tol"], max_events=o["max_events"])
        periods, events = o["n_transient"], int(r.events.size)
        x = np.concatenate((r.q, r.v))
        if r.status != 0:
            return _result(model, "undetermined", 0, math.nan, None, None, 0, 0, False,
                           "run_failed", periods, events, np.full(2 * N, np.nan))
    u0 = _start_vector(2 * N)
    verdict = None
    for _ in range(o["max_periods"] // n_rec + 1):
        if periods + n_rec > o["max_periods"] and verdict is not None:
            break
        rec = _Record(model, x, n_rec, o)
        periods += n_rec
        events += rec.n_events
        if not rec.ok:
            return _result(model, "undetermined", 0, math.nan, None, None, 0, 0, False,
                           "run_failed", periods, events, np.full(2 * N, np.nan))
        P = rec.P
        scale = 1.0 + np.abs(P).max()
        x = P[-1].copy()
        # the paper classifier's windows: maps 1 .. n - 1 (its first a warm-up), halves
        h = n_rec // 2
        lyap = _exponent(rec.jac[1:], u0)
        lam1, lam2 = _exponent(rec.jac[1:h], u0), _exponent(rec.jac[h:], u0)
        p = int(_period(P[None], scale, o["tol"], p_max)[0])
        if p > 1:  # it may be a period-d orbit still converging (a divisor d of p)
            d, xd, used = _minimal_period(model, P[-1], p, scale, o)
            periods += used
            if d < p:
                orbit = _Record(model, xd, d, o)
                periods += d
                verdict = _periodic(model, orbit, d, lyap, "newton", periods, events, rec)
                break
        if p > 0:
            verdict = _periodic(model, rec, p, lyap, "recurrence", periods, events)
            break
        located = None
        if lyap < 0 and o["newton_iters"]:  # contracting: try Newton at the candidate period
            pc = int(_candidate_period(P[None], scale, p_max)[0])
            if pc > 0:
                xo, M, used = _newton(model, P[-1], pc, scale, o)
                periods += used
                if (xo is not None and np.abs(np.linalg.eigvals(M)).max() < 1.0
                        and _approaches(P, xo, model, pc, o)):
                    located = (xo, pc, M)
        if located is not None:
            xo, pc, M = located
            d, xo, used = _minimal_period(model, xo, pc, scale, o)
            periods += used
            orbit = _Record(model, xo, d, o)
            periods += d
            verdict = _periodic(model, orbit, d, lyap, "newton", periods, events, rec)
            break
        if _grows(P):  # a resonance the friction cannot bound: no long-term state
            verdict = _result(model, "undetermined", 0, lyap, rec, P, 0, 0, False, "unsettled",
                              periods, events, np.full(2 * N, np.nan + 0j))
            break
        settled = (np.isfinite(lyap) and abs(lam1 - lam2) <= max(o["exp_rtol"] * abs(lyap),
                                                                  o["lyap_tol"]))
        label = ("undetermined" if not np.isfinite(lyap)
                 else "chaotic" if lyap > o["lyap_tol"] else "quasi-periodic")
        verdict = _result(model, label, 0, lyap, rec, P, 0, 0, False, "unsettled", periods,
                          events, np.full(2 * N, np.nan + 0j))
        if settled and (lyap > o["lyap_tol"] or abs(lyap) <= o["lyap_tol"]):
            verdict.converged, verdict.settled_by = True, "exponents"
            break
        if not np.isfinite(lyap):
            break  # no exponent to settle it by: the last verdict, unsettled
    verdict.periods_simulated = periods
    verdict.events_simulated = events
    return verdict


def _periodic(model, rec, p, lyap, how, periods, events, record=None):
    """The Classification of a periodic response of period ``p`` (its orbit in ``rec``)."""
    N = model.n_dof
    n_stick, n_rev, n_base = rec.base_counts(rec.P.shape[0] - 1 - p, rec.P.shape[0] - 1)
    stuck_all = n_base == 0 and np.all(rec.ph[:, 0] == 0)  # dampers may slip above it
    label = "stick" if stuck_all else ("stick-slip" if n_stick else "slide")
    jac = rec.jac[-p:]
    mult = (np.linalg.eigvals(_monodromy(jac)).astype(complex) if np.all(np.isfinite(jac))
            else np.full(2 * N, np.nan + 0j))
    if stuck_all:
        lyap = 0.0  # the stuck base's position is neutral (multiplier 1), as the paper's stick
    src = rec if record is None else record
    out = _result(model, label, p, lyap, src, src.P, n_stick, n_rev, True, how, periods,
                  events, mult)
    xo = rec.P[-1]  # on the orbit: Newton's point, or the recurring record's last
    out.strobe["orbit_q"] = ("dof", xo[:N], {"units": "1", "long_name": "a point of the "
                                             "orbit at the section: displacement (x_s)"})
    out.strobe["orbit_v"] = ("dof", xo[N:], {"units": "1", "long_name": "a point of the "
                                             "orbit at the section: velocity (omega_b x_s)"})
    return out


def _result(model, label, p, lyap, rec, P, n_stick, n_rev, converged, how, periods, events,
            mult):
    """The :class:`Classification` of the verdict (``P``: the record's points, or None)."""
    import xarray as xr

    T = model.period
    N = model.n_dof
    strobe = None
    spread, n_distinct, cdim = math.nan, 0, math.nan
    if P is not None:
        strobe = xr.Dataset(
            {"q": (("n", "dof"), P[:, :N], {"units": "1", "long_name": "displacement (x_s)"}),
             "v": (("n", "dof"), P[:, N:], {"units": "1",
                                            "long_name": "velocity (omega_b x_s)"})},
            coords={"dof": model.dof})
        spread = float((P.max(axis=0) - P.min(axis=0)).max())
        scale = 1.0 + np.abs(P).max()
        key = np.round(P / (1e-7 * scale))
        n_distinct = int(np.unique(key, axis=0).shape[0])
        if p == 0:
            cdim = _correlation_dimension(P)
    return Classification(
        a=model.a, Omega=model.Omega, eta=model.eta, response=label, period=int(p),
        lyapunov=float(lyap), lyapunov_per_time=float(lyap) / T,
        n_stick_per_period=int(n_stick), n_reversals_per_period=int(n_rev),
        multipliers=np.asarray(mult, dtype=complex), n_distinct=n_distinct, spread=spread,
        correlation_dimension=cdim, converged=bool(converged), strobe=strobe,
        periods_simulated=int(periods), settled_by=how, events_simulated=int(events))


def classify_building_batch(building, a, Omega, *, rigid_superstructure=False, **settings):
    """Classify the building over many ``(a, Omega)`` points; an ``xarray.Dataset``.

    Parameters
    ----------
    building : stickslip.Building
        The building (with a ``base_period``).
    a, Omega : float or array
        Broadcast to the points (the paper's units, :class:`HarmonicBuilding`).
    rigid_superstructure : bool
        As :class:`HarmonicBuilding`.
    **settings
        As :func:`classify_building`.

    Returns
    -------
    xarray.Dataset
        Along ``point``: ``response`` (CF flags), ``period``, ``lyapunov``,
        ``n_stick_per_period``, ``n_reversals_per_period``, ``max_multiplier``,
        ``converged``, ``periods_simulated``; coordinates ``a`` and ``Omega``.

    Raises
    ------
    ParameterError
        As :class:`HarmonicBuilding` and :func:`classify_building`.
    """
    import xarray as xr

    from stickslip.model.metadata import flag_attrs

    a_, om_ = (np.ravel(x).astype(float) for x in np.broadcast_arrays(a, Omega))
    n = a_.size
    cols = {k: np.zeros(n, dtype=int) for k in ("response", "period", "n_stick_per_period",
                                                  "n_reversals_per_period", "converged",
                                                  "periods_simulated")}
    lyap = np.full(n, np.nan)
    mmax = np.full(n, np.nan)
    for i in range(n):
        c = classify_building(HarmonicBuilding(building, a_[i], om_[i],
                                               rigid_superstructure=rigid_superstructure),
                              **settings)
        cols["response"][i] = RESPONSE_CODES[c.response]
        cols["period"][i] = c.period
        cols["n_stick_per_period"][i] = c.n_stick_per_period
        cols["n_reversals_per_period"][i] = c.n_reversals_per_period
        cols["converged"][i] = int(c.converged)
        cols["periods_simulated"][i] = c.periods_simulated
        lyap[i] = c.lyapunov
        if c.period and np.all(np.isfinite(c.multipliers)):
            mmax[i] = float(np.abs(c.multipliers).max())
    one = {"units": "1"}
    data = {
        "response": ("point", cols["response"].astype(np.int8),
                     flag_attrs(RESPONSES, "long-term response of the base")),
        "period": ("point", cols["period"].astype(np.int32),
                   {"long_name": "period in forcing periods (0: not periodic)", **one}),
        "lyapunov": ("point", lyap, {"long_name": "largest Lyapunov exponent of the "
                                                  "stroboscopic map (per forcing period)",
                                     **one}),
        "n_stick_per_period": ("point", cols["n_stick_per_period"].astype(np.int32),
                               {"long_name": "base stick phases per orbit period", **one}),
        "n_reversals_per_period": ("point", cols["n_reversals_per_period"].astype(np.int32),
                                   {"long_name": "base reversals per orbit period", **one}),
        "max_multiplier": ("point", mmax, {"long_name": "largest |Floquet multiplier| "
                                                        "(periodic only)", **one}),
        "converged": ("point", cols["converged"].astype(np.int8),
                      flag_attrs({0: "unsettled", 1: "settled"},
                                 "response settled within the budget")),
        "periods_simulated": ("point", cols["periods_simulated"].astype(np.int32),
                              {"long_name": "forcing periods simulated", **one}),
    }
    return xr.Dataset(data, coords={
        "point": ("point", np.arange(n), {"long_name": "point index", **one}),
        "a": ("point", a_, {"long_name": "ground amplitude over x_s", **one}),
        "Omega": ("point", om_, {"long_name": "ground frequency over omega_b", **one})})
