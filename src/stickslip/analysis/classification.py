"""Long-term response classification from Poincare statistics and exact Lyapunov exponents.

The stroboscopic (Poincare) map samples (x, v) once per forcing period at a
fixed forcing phase.  Its Jacobian over one period is computed exactly by the
kernel: closed-form fundamental matrices in each phase (a rotation while
sliding, ``[[1, s], [0, 1]]`` while sticking) and saltation matrices at each
event (``diag(1, z''+/z''-)`` at a reversal, ``diag(1, 0)`` when sticking
starts -- the velocity perturbation collapses -- and
``[[1, 0], [-b (1 - eta) / (alpha Omega cos theta), 1]]`` when sticking ends at
``f_req = b``).  The largest Lyapunov exponent is the mean log-stretch of a
tangent vector carried through those matrices.

Labels
------
``stick``          the run ends sticking forever;
``slide``          periodic, no sticking phase;
``stick-slip``     periodic, with sticking phases;
``quasi-periodic`` not periodic (no period ``<= p_max`` recurs within ``tol``), and not
                   chaotic: largest exponent ``lambda <= lyap_tol``.  Settled
                   (``settled_by = "exponents"``) only when the exponent is neutral,
                   ``|lambda| <= lyap_tol`` and not negative on both halves of two
                   successive records that agree (an invariant torus of periodically
                   forced motion).  A negative exponent keeps the label with
                   ``converged = False``: under periodic forcing a slow approach to an
                   orbit not yet located; under forcing with no common period
                   (``forcing_period = 0``, a spring support at an incommensurate
                   frequency) a stable response that follows both forcing frequencies
                   -- quasi-periodic indeed (e.g. lambda = -0.2 per period), but
                   there is no stroboscopic map and only one record, so only a stick
                   or a periodic verdict is ever confirmed there;
``chaotic``        not periodic, largest exponent ``> lyap_tol`` (settled when it is so
                   on both halves of two successive records that agree);
``undetermined``   the run could not finish (event or step budget) -- never
                   silently given one of the labels above.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stickslip.kernels import engine as eng
from stickslip.model.params import ParameterError
from stickslip.solve.strobe_map import StrobeMap
from stickslip.model.metadata import MODEL_ATTRS
from stickslip.model.system import System, as_system, common_periods

from .responses import (LYAPUNOV_START, RESPONSE_CODES, RESPONSES, SETTLED_BY, SETTLED_CODES,
                        Classification, _approached_period, _batch_dataset,
                        _candidate_period, _correlation_dimension, _extent, _period,
                        _recurrence_shrinks, _slow_approach)

__all__ = ["RESPONSES", "RESPONSE_CODES", "SETTLED_BY", "SETTLED_CODES", "Classification",
           "classify", "classify_batch", "analyse_records"]

DEFAULTS = {
    "n_transient": 500,
    "n_record": 200,
    "p_max": 50,
    "tol": 1e-7,  # period detection, relative to 1 + max|P|
    "lyap_tol": 0.02,  # per forcing period; the estimate's spread over 100 periods is ~1e-3
    # adaptive settling (per point): budget of forcing periods and events, Newton
    # iterations per attempt, and the agreement of the exponents of independent
    # record segments (relative; lyap_tol absolute)
    "max_periods": 10_000,
    "max_events": 5_000_000,
    "newton_iters": 8,
    "exp_rtol": 0.25,
}


def _lyapunov_windows(jac, windows):
    """Largest Lyapunov exponents of ``jac`` (n, N, 2, 2) over record windows.

    ``windows`` lists ``(lo, hi)`` slices of the record; returns one (n,) array
    per window (``-inf`` where a map annihilates the vector, NaN for NaN maps).
    The loop is compiled (:mod:`stickslip.kernels.lyapunov`).
    """
    from stickslip.kernels.lyapunov import exponents

    w = np.asarray(windows, dtype=np.int64).reshape(-1, 2)
    out = exponents(np.ascontiguousarray(jac, dtype=np.float64), w, *LYAPUNOV_START)
    return tuple(out[:, k] for k in range(w.shape[0]))


def _count_distinct(P, res):
    """Distinct (x, v) cells of size ``res`` per point (:mod:`stickslip.kernels.recurrence`)."""
    from stickslip.kernels.recurrence import distinct_cells

    res = np.ascontiguousarray(np.broadcast_to(np.asarray(res, dtype=np.float64), P.shape[:1]))
    return distinct_cells(np.ascontiguousarray(P, dtype=np.float64), res)


def analyse_records(P, jac, counts, status, *, Omega, tol, p_max, lyap_tol,
                    correlation=True, statistics=True):
    """Label each point from its stroboscopic record (vectorised over points).

    Parameters
    ----------
    P : (n, N, 2) stroboscopic samples; jac : (n, N, 2, 2) one-period Jacobians
        (entry 0 is not a period map and is skipped); counts : (n, N, 3);
    status : (n,) run status codes.
    correlation : bool
        Compute the correlation dimension of the non-periodic records (else NaN).
    statistics : bool
        Compute the Poincare statistics ``n_distinct`` and ``spread`` (else 0 and
        NaN, for a caller that takes them from a later record: the settling
        passes).

    Returns
    -------
    dict of (n,) arrays (``scale``: 1 + the largest |P|, the tolerances' scale).
    """
    n, N = P.shape[:2]
    size, spread = _extent(P)
    scale = 1.0 + size
    period = _period(P, scale, tol, p_max)
    h = N // 2
    # the whole record and its two halves (entry 0 is not a period map)
    lyap, lam1, lam2 = _lyapunov_windows(jac, [(1, N), (1, h), (h, N)])
    # Still converging: a contracting map (lambda < 0) whose exponent is the
    # same on both halves of the record -- the signature of an orbit already
    # near a periodic attractor (for a quasi-periodic or chaotic record the two
    # halves fluctuate about their mean).  Take the first period whose recurrence
    # distance shrinks at the rate the exponent predicts (within half of it):
    # the smallest such p is the period of the limit.  The label is then an
    # extrapolation to the limit: such points keep converged = False.
    slow = (period == 0) & _slow_approach(lyap, lam1, lam2, N)
    for i in np.flatnonzero(slow):
        period[i] = _approached_period(P[i], lyap[i], tol * scale[i], p_max)
    settling = slow & (period > 0)
    stuck = status == eng.RUN_STUCK_FOREVER
    failed = ~np.isin(status, [eng.RUN_OK, eng.RUN_STUCK_FOREVER])
    n_stick = np.zeros(n, dtype=np.int64)
    n_rev = np.zeros(n, dtype=np.int64)
    mult = np.full((n, 2), np.nan, dtype=complex)
    for p in np.unique(period[period > 0]):
        idx = np.flatnonzero(period == p)
        n_stick[idx] = np.rint(counts[idx, N - p:, 0].sum(axis=1)).astype(np.int64)
        n_rev[idx] = np.rint(counts[idx, N - p:, 1].sum(axis=1)).astype(np.int64)
        M = np.tile(np.eye(2), (idx.size, 1, 1))
        for j in range(N - p, N):
            M = np.matmul(jac[idx, j], M)
        mult[idx] = np.linalg.eigvals(M)
    resp = np.full(n, RESPONSE_CODES["quasi-periodic"], dtype=np.int8)
    resp[lyap > lyap_tol] = RESPONSE_CODES["chaotic"]
    periodic = period > 0
    resp[periodic & (n_stick > 0)] = RESPONSE_CODES["stick-slip"]
    resp[periodic & (n_stick == 0)] = RESPONSE_CODES["slide"]
    resp[stuck] = RESPONSE_CODES["stick"]
    resp[failed] = RESPONSE_CODES["undetermined"]
    period[stuck] = 1
    period[~periodic & ~stuck] = 0
    # Poincare statistics
    if statistics:
        n_distinct = _count_distinct(P, tol * scale)
    else:
        n_distinct = np.zeros(n, dtype=np.int64)
        spread = np.full(n, np.nan)
    corr = np.full(n, np.nan)
    if correlation:
        for i in np.flatnonzero(~periodic & ~stuck & ~failed):
            corr[i] = _correlation_dimension(P[i])
    T = 2 * np.pi / np.asarray(Omega, dtype=float)
    return {"response": resp, "period": period, "lyapunov": lyap,
            "lyapunov_per_time": lyap / T, "n_stick_per_period": n_stick,
            "n_reversals_per_period": n_rev, "multipliers": mult, "n_distinct": n_distinct,
            "spread": spread, "correlation_dimension": corr, "settling": settling,
            "lyapunov_first_half": lam1, "lyapunov_second_half": lam2, "scale": scale}


def _continuation(r, a, Omega):
    """Initial states that continue each run exactly from its horizon (forcing phase 0).

    A run ending in a sticking phase has ``v = a Omega cos(theta_f)`` with
    ``theta_f`` a whole number of periods up to rounding; putting ``v = a Omega``
    exactly makes the restart's ``v_rel(0) = 0`` and its start rule sticks again
    (``|f_req(0)| = |x| <= 1`` on a sticking state), as the run would have gone on.
    A run ending while sliding at exactly ``v_rel = 0`` (measure zero) would be
    restarted by the start rule, not in its sliding direction: its velocity is
    moved by one ulp in the sliding direction (``run_sweep`` has no
    ``start_sliding``).
    """
    fin = r["final"]
    x = fin[:, eng.FINAL_X].copy()
    v = fin[:, eng.FINAL_V].copy()
    a_om = a * Omega
    stick = fin[:, eng.FINAL_PHASE] == eng.PHASE_STICK
    v[stick] = a_om[stick]
    on = ~stick & (v - a_om * math.cos(0.0) == 0.0)
    v[on] = np.nextafter(v[on], v[on] + fin[on, eng.FINAL_SIGN])
    return x, v


def _records(r):
    P = np.stack([r["strobe_x"], r["strobe_v"]], axis=-1)
    counts = np.stack([r["stick_starts"], r["reversals"], r["stick_time"]], axis=-1)
    return P, r["jacobian"], counts


def _assess(P, jac, counts, status, Omega, tol, p_max, lyap_tol, exp_rtol):
    """Analyse one record and say which points it settles, and how.

    Returns the :func:`analyse_records` dict (with its ``scale``) plus ``settled_by``
    (codes of :data:`SETTLED_BY`; 0 where the record settles nothing) and
    ``candidate`` (period to try Newton's method with; 0 for none).
    """
    n, N = P.shape[:2]
    # the statistics of the record a point ends with are taken by _settle
    out = analyse_records(P, jac, counts, status, Omega=Omega, tol=tol, p_max=p_max,
                          lyap_tol=lyap_tol, correlation=False, statistics=False)
    scale = out["scale"]
    code = np.zeros(n, dtype=np.int8)
    resp = out["response"]
    periodic = (out["period"] > 0) & ~out["settling"]
    code[periodic & np.isin(resp, [RESPONSE_CODES["slide"], RESPONSE_CODES["stick-slip"]])] = \
        SETTLED_CODES["recurrence"]
    # independent segments: the exponents of the two halves of the record agree
    # within exp_rtol (relative) or lyap_tol (absolute), and say the same thing
    lam1, lam2 = out["lyapunov_first_half"], out["lyapunov_second_half"]
    agree = np.abs(lam1 - lam2) <= np.maximum(exp_rtol * np.abs(out["lyapunov"]), lyap_tol)
    chaos = (resp == RESPONSE_CODES["chaotic"]) & (lam1 > lyap_tol) & (lam2 > lyap_tol)
    # quasi-periodic only when not contracting steadily: a record whose exponent
    # is negative on both halves may be a slow approach to a periodic orbit
    neutral = ((resp == RESPONSE_CODES["quasi-periodic"]) & (np.abs(lam1) <= lyap_tol)
               & (np.abs(lam2) <= lyap_tol) & ~((lam1 < 0) & (lam2 < 0)))
    code[(chaos | neutral) & agree & (out["period"] == 0)] = SETTLED_CODES["exponents"]
    code[status == eng.RUN_STUCK_FOREVER] = SETTLED_CODES["stuck_forever"]
    code[~np.isin(status, [eng.RUN_OK, eng.RUN_STUCK_FOREVER])] = SETTLED_CODES["run_failed"]
    cand = np.where(out["settling"], out["period"], 0)
    # a neutral exponent (|lambda| <= lyap_tol) is also what a periodic orbit with a
    # multiplier near the unit circle shows in a short record (near a period
    # doubling or a fold): such records get a candidate period too
    quasi = (code == SETTLED_CODES["exponents"]) & (resp == RESPONSE_CODES["quasi-periodic"])
    fill = (cand == 0) & ((code == 0) | quasi) & (out["lyapunov"] <= lyap_tol)
    if fill.any():
        cand[fill] = _candidate_period(P[fill], scale[fill], p_max)
        for p in np.unique(cand[fill & (cand > 0)]):
            sel = np.flatnonzero(fill & (cand == p))
            cand[sel[~_recurrence_shrinks(P[sel], p, scale[sel], tol)]] = 0
    out["quasi_candidate"] = np.where(quasi, cand, 0)
    cand[code != 0] = 0
    out.update(settled_by=code, candidate=cand)
    return out


def _threads_for(n_points, n_periods, threads):
    """One thread for small runs: waking a thread pool costs ~30 ms on a busy machine,
    more than a few thousand point-periods of work (results do not depend on it)."""
    return 1 if n_points * n_periods < 20_000 else threads


def _newton(smap, pts, x, v, p, scale, *, tol, iters, threads, kw, trajectory=True):
    """Locate period-``p`` orbits of the phase-0 stroboscopic map by Newton's method.

    Each iteration runs ``p`` periods (plus the one the kernel needs to close
    the last Jacobian) from the current guess and solves
    ``(M - I) d = -(F^p(y) - y)`` with the exact monodromy ``M``.  Accepted
    when the residual is within ``tol * scale``, every multiplier has
    ``|mu| < 1``, the per-period event counts (stick starts, reversals) are
    the same along every iterate and along the trajectory's own next ``p``
    periods -- the Jacobians were all computed on one smooth branch of the
    piecewise-smooth map -- and the trajectory's own step agrees with the
    linearisation at the orbit (``|e1 - M e0| <= (1 - |mu|max) |e0| / 2``).
    ``trajectory=False`` drops that last check, for a start that is not a
    trajectory's state but a point already located on an orbit (the check's
    margin vanishes as |mu| -> 1, where a located point's own error is larger).

    Returns a dict of per-point arrays (``ok``, the minimal period, counts,
    multipliers, the located state, periods and events used, and the state
    the trajectory reached after its first run -- its exact continuation).
    """
    n = pts.size
    res = {"ok": np.zeros(n, bool), "period": np.zeros(n, np.int64),
           "n_stick": np.zeros(n, np.int64), "n_rev": np.zeros(n, np.int64),
           "mult": np.full((n, 2), np.nan, complex), "x": np.full(n, np.nan),
           "v": np.full(n, np.nan), "periods": np.zeros(n, np.int64),
           "events": np.zeros(n, np.int64), "next_x": x.copy(), "next_v": v.copy(),
           "next_status": np.zeros(n, np.int64), "next_final": None,
           "resolution": np.full(n, np.inf)}
    y = np.stack([x, v], axis=-1)
    y_first = y.copy()  # where the first Newton step went
    alive = np.ones(n, bool)
    last_resid = np.full(n, np.inf)
    seq0 = None
    for it in range(iters):
        idx = np.flatnonzero(alive)
        if idx.size == 0:
            break
        r = smap.sweep(pts[idx], y[idx, 0], y[idx, 1], 0, p + 1, ("tangent", "counts"),
                       threads=_threads_for(idx.size, p + 1, threads), **kw)
        res["periods"][idx] += p + 1
        res["events"][idx] += r["final"][:, eng.FINAL_EVENTS].astype(np.int64)
        S = np.stack([r["strobe_x"], r["strobe_v"]], axis=-1)
        seq = np.stack([r["stick_starts"][:, 1:], r["reversals"][:, 1:]], axis=-1)
        if it == 0:
            seq0 = seq
            y_start, y_next = y.copy(), S[:, p].copy()  # the trajectory: S_K, S_{K+p}
            nx, nv = _continuation(r, smap.a[pts[idx]], smap.Omega[pts[idx]])
            res["next_x"][idx], res["next_v"][idx] = nx, nv
            res["next_status"][idx] = r["status"]
            res["next_final"] = r["final"]
        good = r["status"] == eng.RUN_OK
        if it:
            good &= np.all(seq == seq0[idx], axis=(1, 2))
        M = np.tile(np.eye(2), (idx.size, 1, 1))
        for j in range(1, p + 1):
            M = np.einsum("nij,njk->nik", r["jacobian"][:, j], M)
        resid = S[:, p] - S[:, 0]
        rnorm = np.max(np.abs(resid), axis=1)
        done = good & (rnorm <= tol * scale[idx])
        # Newton that does not shrink the residual after its first step is off
        # the fixed point's basin of quadratic convergence: give up early
        if it >= 2:
            good &= rnorm < last_resid[idx]
        last_resid[idx] = rnorm
        ks = np.flatnonzero(done)
        if ks.size:
            _accept_orbits(res, ks, idx[ks], p, S, M, r["jacobian"], seq,
                           (y_start, y_next, y_first), tol * scale[idx[ks]], trajectory)
        alive[idx[done | ~good]] = False
        step = idx[~done & good]
        if step.size == 0:
            continue
        k_step = np.flatnonzero(~done & good)
        A_ = M[k_step] - np.eye(2)
        det = A_[:, 0, 0] * A_[:, 1, 1] - A_[:, 0, 1] * A_[:, 1, 0]
        sing = ~(np.abs(det) > 1e-14)
        alive[step[sing]] = False
        k_step, step = k_step[~sing], step[~sing]
        dy = np.linalg.solve(A_[~sing], -resid[k_step][:, :, None])[:, :, 0]
        y[step] = y[step] + dy
        if it == 0:
            y_first[step] = y[step]
    return res


def _accept_orbits(res, ks, ii, p, S, M, jac, seq, states, thr, trajectory=True):
    """Record the orbits Newton located (rows ``ks`` of this run, points ``ii``).

    Vectorised over the converged points: the minimal period (the smallest
    divisor of ``p`` at which the orbit already closes), its multipliers, and
    the check that the trajectory is in the orbit's linear neighbourhood: its
    own next ``p`` periods move its distance to the orbit as the monodromy
    predicts, to within half the contraction margin (a neutral or non-smooth
    neighbourhood, as at some eta = 1 stick-slip orbits, fails this).
    """
    y_start, y_next, y_first = states
    pm = np.full(ks.size, p, dtype=np.int64)
    for d in range(p - 1, 0, -1):  # descending: the smallest closing divisor wins
        if p % d == 0:
            pm[np.max(np.abs(S[ks, d] - S[ks, 0]), axis=1) <= thr] = d
    Mm = np.tile(np.eye(2), (ks.size, 1, 1))
    for j in range(1, p + 1):
        sel = pm >= j
        Mm[sel] = np.matmul(jac[ks[sel], j], Mm[sel])
    mu = np.linalg.eigvals(Mm)
    # how far the accepted point may be from the true fixed point of F^pm: a
    # residual r <= thr moves it by |(M - I)^-1 r| (inf-norm bound; inf if singular)
    Am = Mm - np.eye(2)
    det_m = Am[:, 0, 0] * Am[:, 1, 1] - Am[:, 0, 1] * Am[:, 1, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_norm = np.maximum(np.abs(Am[:, 1, 1]) + np.abs(Am[:, 0, 1]),
                              np.abs(Am[:, 1, 0]) + np.abs(Am[:, 0, 0])) / np.abs(det_m)
    inv_norm = np.where(np.isfinite(inv_norm), inv_norm, np.inf)
    Mk = M[ks]
    mu_p = np.abs(np.linalg.eigvals(Mk)).max(axis=1)
    e0 = y_start[ii] - S[ks, 0]
    e1 = y_next[ii] - S[ks, 0]
    pred0 = Mk[:, 0, 0] * e0[:, 0] + Mk[:, 0, 1] * e0[:, 1]
    pred1 = Mk[:, 1, 0] * e0[:, 0] + Mk[:, 1, 1] * e0[:, 1]
    size = np.max(np.abs(e0), axis=1)
    miss = np.maximum(np.abs(e1[:, 0] - pred0), np.abs(e1[:, 1] - pred1))
    # ... or, where that margin vanishes (|mu| -> 1), Newton's first step from the
    # trajectory's state went more than halfway to the orbit: the map is near its
    # linearisation over the distance, and the record's recurrence at p, which
    # shrinks (the candidate's condition), says the trajectory is approaching it
    first = np.max(np.abs(y_first[ii] - S[ks, 0]), axis=1)
    linear = ((size <= thr) | (miss <= 0.5 * (1.0 - mu_p) * size) | (first <= 0.5 * size)
              | (not trajectory))
    ok = linear & np.all(np.isfinite(mu), axis=1) & (np.abs(mu).max(axis=1) < 1.0)
    g, k_ok, pm_ok = ii[ok], ks[ok], pm[ok]
    cs = np.cumsum(seq[k_ok], axis=1)  # whole counts: the partial sums are exact
    res["ok"][g] = True
    res["period"][g] = pm_ok
    res["n_stick"][g] = np.rint(cs[np.arange(g.size), pm_ok - 1, 0]).astype(np.int64)
    res["n_rev"][g] = np.rint(cs[np.arange(g.size), pm_ok - 1, 1]).astype(np.int64)
    res["mult"][g] = mu[ok]
    res["x"][g] = S[k_ok, 0, 0]
    res["v"][g] = S[k_ok, 0, 1]
    res["resolution"][g] = thr[ok] * inv_norm[ok]


def _store_orbits(out, orbit, idx, ok, nr):
    """Write the orbits a Newton run accepted (``ok`` of points ``idx``) into ``out``:
    period, counts, multipliers, label, the exponent they imply, and the located point."""
    i = idx[ok]
    orbit["x"][i], orbit["v"][i] = nr["x"][ok], nr["v"][ok]
    orbit["resolution"][i] = nr["resolution"][ok]
    out["period"][i] = nr["period"][ok]
    out["n_stick_per_period"][i] = nr["n_stick"][ok]
    out["n_reversals_per_period"][i] = nr["n_rev"][ok]
    out["multipliers"][i] = nr["mult"][ok]
    out["response"][i] = np.where(nr["n_stick"][ok] > 0, RESPONSE_CODES["stick-slip"],
                                  RESPONSE_CODES["slide"])
    with np.errstate(divide="ignore"):
        out["lyapunov"][i] = np.log(np.abs(nr["mult"][ok]).max(axis=1)) / nr["period"][ok]
    out["correlation_dimension"][i] = np.nan


def _reduce_to_minimal(smap, located, out, orbit, *, tol, iters, threads, kw):
    """Reduce each located orbit of period p > 1 to its minimal period, in place.

    An orbit located as a fixed point of F^p may be a period-d orbit traversed
    p/d times: near a period doubling a multiplier of F^d close to -1 makes the
    record recur better after p = 2d periods, and F^p - I is then nearly
    singular, so the accepted point is only known to ``resolution`` -- too
    coarsely for the residual of F^d to pass the tolerance.  For each proper
    divisor d of p, smallest first, Newton's method on F^d starts from the
    located point (F^d - I is well conditioned there); d is the period when it
    accepts a stable orbit (same event counts, same checks as any located
    orbit) within the two points' combined resolution of the located one.  After
    a genuine period doubling F^d's fixed point is unstable and p stands.

    Returns the periods and events the Newton runs used, per point.
    """
    n = smap.a.size
    used = {"periods": np.zeros(n, np.int64), "events": np.zeros(n, np.int64)}
    if iters == 0:
        return used
    for p in np.unique(out["period"][located]):
        idx = located[out["period"][located] == p]
        open_ = np.ones(idx.size, bool)
        for d in (d for d in range(1, int(p)) if p % d == 0):
            sel = idx[open_]
            if sel.size == 0:
                break
            nr = _newton(smap, sel, orbit["x"][sel], orbit["v"][sel], d, out["scale"][sel],
                         tol=tol, iters=iters, threads=threads, kw=kw, trajectory=False)
            used["periods"][sel] += nr["periods"]
            used["events"][sel] += nr["events"]
            dist = np.maximum(np.abs(nr["x"] - orbit["x"][sel]), np.abs(nr["v"] - orbit["v"][sel]))
            same = nr["ok"] & (dist <= 4.0 * (orbit["resolution"][sel] + nr["resolution"]))
            _store_orbits(out, orbit, sel, same, nr)
            open_[np.flatnonzero(open_)[same]] = False
    return used


NEWTON_ROUNDS = 1  # Newton attempts per record (each at every divisor of the candidate)
BLOCK_GROWTH = 8  # the longest extension block, in records

_KEYS_FLOAT = ("lyapunov", "spread", "correlation_dimension")
_KEYS_INT = ("response", "period", "n_stick_per_period", "n_reversals_per_period",
             "n_distinct")


def _settle(a, Omega, eta, x0, v0, *, n_transient, n_record, strobe_phase, tol, p_max,
            lyap_tol, threads, root_tol, max_periods, max_events, newton_iters, exp_rtol,
            phase0=0.0, model=None, q=1, bar=None):
    """Adaptive settling of every point (see the module docs); returns (out, P, final, status).

    The first run is ``n_transient + n_record`` periods; a point its record does
    not settle is continued exactly in blocks of ``n_record`` periods, with a
    Newton attempt on the stroboscopic map before each block, until it settles
    or the next step would exceed ``max_periods`` or ``max_events``.  Only the
    first run starts at forcing phase ``phase0``; it ends at forcing phase 0, where
    every continuation starts.

    ``model`` (dict of per-point ``zeta``, ``a_A``, ``Omega_A``, ``phi_A``) runs
    the extended model; all points share the common forcing period ``q`` (base
    periods, :attr:`stickslip.System.common_period`).  The map is then taken over
    ``q`` periods (:mod:`stickslip.solve.strobe_map`): run lengths are rounded up to
    whole map steps and periods are multiples of ``q``.  ``q = 0`` (quasi-periodic
    forcing: no map) classifies the first record alone, without Newton's method.
    ``bar`` (a progress bar, :mod:`stickslip.model.progress`) advances by the points
    settled.
    """
    if n_record < 8:
        raise ParameterError(f"n_record must be >= 8 for a meaningful record, got {n_record}")
    if p_max < 1:
        raise ParameterError(f"p_max must be >= 1, got {p_max}")
    if max_periods is None or max_periods < 0:
        raise ParameterError(f"max_periods must be an integer >= 0, got {max_periods}")
    # n_transient is the minimum transient: the first run is never cut short
    max_periods = max(int(max_periods), n_transient + n_record)
    if max_events is not None and max_events < 1:
        raise ParameterError(f"max_events must be >= 1, got {max_events}")
    if newton_iters < 0:
        raise ParameterError(f"newton_iters must be >= 0, got {newton_iters}")
    if q == 0:  # quasi-periodic forcing: one record, classified from it alone
        q, newton_iters, max_periods = 1, 0, n_transient + n_record
    # everything below counts map steps of q base periods (q = 1: base periods)
    n_transient, n_record = -(-n_transient // q), max(-(-n_record // q), 8)
    opts = _SettleOptions(
        n_transient=n_transient, n_record=n_record, max_steps=max(max_periods // q,
                                                                  n_transient + n_record),
        # a period must repeat at least twice inside the record to be seen
        p_max=max(min(int(p_max) // q, n_record // 2), 1), strobe_phase=strobe_phase,
        tol=tol, lyap_tol=lyap_tol, exp_rtol=exp_rtol, newton_iters=newton_iters,
        ev_cap=np.inf if max_events is None else max_events, threads=threads,
        kw={} if root_tol is None else {"root_tol": root_tol})
    a, Omega, eta, x0, v0, phase0 = (np.ascontiguousarray(c, dtype=float).ravel().copy()
                                     for c in np.broadcast_arrays(a, Omega, eta, x0, v0,
                                                                  phase0))
    if model is not None:
        model = {k: np.ascontiguousarray(np.broadcast_to(np.asarray(c, dtype=float),
                                                         (a.size,)))
                 for k, c in model.items()}
    st = _Settling(StrobeMap(a, Omega, eta, model, q, phase0), opts, x0, v0, phase0)
    done = _advance(bar, st.settled, 0)
    # every pass either settles a point or spends at least n_record periods of its budget
    for k_pass in range(opts.max_steps // opts.n_record + 1):
        st.newton_pass()
        if not st.extend(k_pass):
            break
        done = _advance(bar, st.settled, done)
    if bar is not None:
        bar.update(a.size - done)  # the rest: settled now, or out of budget
    st.minimal_periods()
    st.orbit_slide_ends()
    return st.finish()


def _advance(bar, settled, done):
    """Move ``bar`` on to the number of settled points; returns it (never moves back)."""
    if bar is None:
        return done
    n = max(done, int(np.count_nonzero(settled)))
    bar.update(n - done)
    return n


@dataclass(frozen=True)
class _SettleOptions:
    """The settling's settings, in map steps (see :func:`_settle`)."""

    n_transient: int
    n_record: int
    max_steps: int
    p_max: int
    strobe_phase: float
    tol: float
    lyap_tol: float
    exp_rtol: float
    newton_iters: int
    ev_cap: float
    threads: object
    kw: dict


class _Settling:
    """The state of :func:`_settle`: per-point records, labels, budgets and located orbits.

    The first run happens on construction; each step (a Newton pass, a block of
    records, the minimal periods, the orbits' slide ends) updates the state.
    """

    def __init__(self, smap, opts, x0, v0, phase0):
        self.smap, self.o = smap, opts
        n = smap.a.size
        r = self._run(np.arange(n), x0, v0, opts.n_transient, opts.n_record, phase0)
        self.P, jac, counts = _records(r)
        out = _assess(self.P, jac, counts, r["status"], smap.Omega, opts.tol, opts.p_max,
                      opts.lyap_tol, opts.exp_rtol)
        out["multipliers"] = out["multipliers"].copy()
        self.out = out
        self.final, self.status = r["final"].copy(), r["status"].copy()
        self.periods = np.full(n, opts.n_transient + opts.n_record, dtype=np.int64)
        self.record_end = self.periods.copy()  # step at which the stored record ends
        self.events = self.final[:, eng.FINAL_EVENTS].astype(np.int64)
        self.x, self.v = _continuation(r, smap.a, smap.Omega)
        # a non-periodic response is settled by exponents only when two successive
        # records (independent segments of the trajectory) also agree with each other
        self.prev_lyap = np.full(n, np.nan)
        self.settled = self._confirm_exponents(np.arange(n), out["settled_by"],
                                               out["lyapunov"])
        self.cand = out["candidate"].copy()
        # located orbits: their point at forcing phase 0 and how well it is located
        self.orbit = {"x": np.full(n, np.nan), "v": np.full(n, np.nan),
                      "resolution": np.full(n, np.inf)}
        self.checked = np.zeros(n, bool)  # recurrences at p > 1 checked at p's divisors
        self.newton_rounds = np.zeros(n, np.int64)
        self.quasi_tried = np.zeros(n, bool)

    def _run(self, idx, x, v, n_tr, length, phase0=None):
        o = self.o
        return self.smap.sweep(idx, x, v, n_tr, length, ("tangent", "counts"),
                               first=phase0 is not None,
                               phase0=0.0 if phase0 is None else phase0,
                               strobe_phase=o.strobe_phase,
                               threads=_threads_for(len(idx), (n_tr + length) * self.smap.q,
                                                    o.threads), **o.kw)

    def _confirm_exponents(self, idx, code, lyap):
        o = self.o
        ex = code == SETTLED_CODES["exponents"]
        lp = self.prev_lyap[idx]
        same = (np.abs(lyap - lp) <= np.maximum(o.exp_rtol * np.abs(lyap), o.lyap_tol)) \
            & ((lyap > o.lyap_tol) == (lp > o.lyap_tol))
        code = code.copy()
        code[ex & ~same] = 0
        self.prev_lyap[idx] = np.where(ex, lyap, np.nan)
        return code

    def newton_pass(self):
        """Newton on the stroboscopic map where the record suggests a period.

        At each divisor of the candidate period, smallest first: a slowly
        contracting orbit whose multipliers rotate by 2 pi / p recurs best after p
        periods, but F^p - I is then nearly singular while F - I is not.  A
        recurrence at p > 1 is checked the same way at the proper divisors of p
        (near a period-1 focus whose multipliers turn by about k/p of a turn, F^p
        nearly fixes the approach); a record settled as quasi-periodic whose
        recurrence still shrinks at some period is tried once at that period.
        """
        out, settled, cand = self.out, self.settled, self.cand
        retry = (settled == SETTLED_CODES["exponents"]) & (out["quasi_candidate"] > 0) \
            & ~self.quasi_tried
        settled[retry] = 0
        cand[retry] = out["quasi_candidate"][retry]
        self.quasi_tried |= retry
        pending = (settled == 0) & (self.events < self.o.ev_cap) \
            & (self.newton_rounds < NEWTON_ROUNDS)
        recur = (settled == SETTLED_CODES["recurrence"]) & (out["period"] > 1) & ~self.checked
        cand[recur] = out["period"][recur]
        self.checked |= recur
        pending = pending | recur
        for c in np.unique(cand[pending & (cand > 0)]):
            for p in (d for d in range(1, int(c) + 1) if c % d == 0):
                self._newton_try(pending, recur, int(c), p)
        cand[recur] = 0
        self.newton_rounds[pending & (cand > 0)] += 1
        # Newton found no orbit: the exponents' verdict stands
        settled[retry & (settled == 0)] = SETTLED_CODES["exponents"]

    def _newton_try(self, pending, recur, c, p):
        o, out, settled = self.o, self.out, self.settled
        idx = np.flatnonzero(pending & (self.cand == c) & ((settled == 0) | (recur & (p < c)))
                             & (self.periods + o.newton_iters * (p + 1) <= o.max_steps))
        # a recurrence at c is checked at its divisor p only where the record is
        # still approaching a period-p orbit (a true period-c orbit is not)
        rec = recur[idx]
        if rec.any():
            keep = ~rec
            keep[rec] = _recurrence_shrinks(self.P[idx[rec]], p, out["scale"][idx[rec]], o.tol)
            idx = idx[keep]
        if idx.size == 0 or o.newton_iters == 0:
            return
        nr = _newton(self.smap, idx, self.x[idx], self.v[idx], p, out["scale"][idx],
                     tol=o.tol, iters=o.newton_iters, threads=o.threads, kw=o.kw)
        self.periods[idx] += nr["periods"]
        self.events[idx] += nr["events"]
        self.x[idx], self.v[idx] = nr["next_x"], nr["next_v"]
        self.final[idx] = nr["next_final"]
        self.status[idx] = nr["next_status"]
        ok = nr["ok"]
        settled[idx[ok]] = SETTLED_CODES["newton"]
        _store_orbits(out, self.orbit, idx, ok, nr)
        # the continuation run itself may have ended the motion
        bad = ~ok & (nr["next_status"] != eng.RUN_OK) & ~recur[idx]
        settled[idx[bad]] = np.where(nr["next_status"][bad] == eng.RUN_STUCK_FOREVER,
                                     SETTLED_CODES["stuck_forever"],
                                     SETTLED_CODES["run_failed"])

    def extend(self, k_pass):
        """One more block of records for the unsettled points; False when none is left.

        Blocks grow (up to BLOCK_GROWTH records) so that a point that needs
        thousands of periods costs a few passes, not hundreds.
        """
        o = self.o
        pending = (self.settled == 0) & (self.events < o.ev_cap) \
            & (self.periods + o.n_record <= o.max_steps)
        if not pending.any():
            return False
        length = o.n_record * min(2 ** k_pass, BLOCK_GROWTH)
        full = pending & (self.periods + length <= o.max_steps)
        for idx, L in ((np.flatnonzero(full), length),
                       (np.flatnonzero(pending & ~full), o.n_record)):
            if idx.size:
                self._block(idx, L)
        return True

    def _block(self, idx, L):
        o, smap = self.o, self.smap
        r = self._run(idx, self.x[idx], self.v[idx], 0, L)
        Pb, jb, cb = _records(r)
        ob = _assess(Pb, jb, cb, r["status"], smap.Omega[idx], o.tol, o.p_max, o.lyap_tol,
                     o.exp_rtol)
        self.periods[idx] += L
        self.record_end[idx] = self.periods[idx]
        self.events[idx] += r["final"][:, eng.FINAL_EVENTS].astype(np.int64)
        self.final[idx], self.status[idx] = r["final"], r["status"]
        self.x[idx], self.v[idx] = _continuation(r, smap.a[idx], smap.Omega[idx])
        self.P[idx] = Pb[:, -o.n_record:]
        for key in (*_KEYS_FLOAT, *_KEYS_INT, "multipliers", "settling", "scale",
                    "quasi_candidate"):
            self.out[key][idx] = ob[key]
        self.settled[idx] = self._confirm_exponents(idx, ob["settled_by"], ob["lyapunov"])
        self.cand[idx] = ob["candidate"]
        self.newton_rounds[idx] = 0  # a new record: Newton may try again from it

    def minimal_periods(self):
        """Every located orbit at its minimal period (a recurrence at p > 1 is located as
        an orbit of F^p from the trajectory's state first, which recurs within tol)."""
        o, out, settled = self.o, self.out, self.settled
        recurrent = np.flatnonzero((settled == SETTLED_CODES["recurrence"])
                                   & (out["period"] > 1))
        for p in np.unique(out["period"][recurrent]) if o.newton_iters else ():
            idx = recurrent[out["period"][recurrent] == p]
            nr = _newton(self.smap, idx, self.x[idx], self.v[idx], int(p), out["scale"][idx],
                         tol=o.tol, iters=o.newton_iters, threads=o.threads, kw=o.kw,
                         trajectory=False)
            self.periods[idx] += nr["periods"]
            self.events[idx] += nr["events"]
            # the located orbit must be the one the record shows (same period)
            _store_orbits(out, self.orbit, idx, nr["ok"] & (nr["period"] == p), nr)
        period_found = out["period"].copy()
        located = np.flatnonzero(np.isfinite(self.orbit["x"]))
        used = _reduce_to_minimal(self.smap, located, out, self.orbit, tol=o.tol,
                                  iters=o.newton_iters, threads=o.threads, kw=o.kw)
        self.periods += used["periods"]
        self.events += used["events"]
        settled[out["period"] != period_found] = SETTLED_CODES["newton"]

    def orbit_slide_ends(self):
        """Slide ends of the located orbits (the record before Newton was converging)."""
        o, out, orbit = self.o, self.out, self.orbit
        located = np.flatnonzero(np.isfinite(orbit["x"]))
        for p in np.unique(out["period"][located]):
            idx = located[out["period"][located] == p]
            r = self.smap.sweep(idx, orbit["x"][idx], orbit["v"][idx], 0, int(p),
                                ("slide_ends",),
                                threads=_threads_for(idx.size, int(p) * self.smap.q,
                                                     o.threads), **o.kw)
            self.final[idx, eng.FINAL_MAX_ABS_SLIDE_END_X] = \
                r["final"][:, eng.FINAL_MAX_ABS_SLIDE_END_X]
            self.periods[idx] += int(p)
            self.events[idx] += r["final"][:, eng.FINAL_EVENTS].astype(np.int64)

    def finish(self):
        """Statistics of the stored record, final labels, in base periods: (out, P, final,
        status)."""
        o, out, settled, q, P = self.o, self.out, self.settled, self.smap.q, self.P
        size, out["spread"] = _extent(P)
        out["n_distinct"] = _count_distinct(P, o.tol * (1.0 + size))
        corr = np.full(P.shape[0], np.nan)  # for the non-periodic responses
        for i in np.flatnonzero(np.isin(out["response"], [RESPONSE_CODES["quasi-periodic"],
                                                          RESPONSE_CODES["chaotic"]])
                                & (settled != SETTLED_CODES["run_failed"])):
            corr[i] = _correlation_dimension(P[i])
        out["correlation_dimension"] = corr
        stuck = settled == SETTLED_CODES["stuck_forever"]
        out["response"][stuck] = RESPONSE_CODES["stick"]
        out["period"][~stuck] *= q  # map steps -> base periods
        out["period"][stuck] = 1
        out["response"][settled == SETTLED_CODES["run_failed"]] = RESPONSE_CODES["undetermined"]
        out["lyapunov"] = out["lyapunov"] / q  # per base period
        out["lyapunov_per_time"] = out["lyapunov"] / (2 * np.pi / self.smap.Omega)
        out["settled_by"] = settled
        out["converged"] = np.isin(settled, [SETTLED_CODES[k] for k in (
            "stuck_forever", "recurrence", "newton", "exponents")])
        out["periods_simulated"] = self.periods * q
        out["events_simulated"] = self.events
        out["record_end"] = self.record_end * q
        out["record_step"] = q  # base periods between the stored samples
        out["orbit_x"], out["orbit_v"] = self.orbit["x"], self.orbit["v"]
        return out, P, self.final, self.status


def _model_of(system):
    """The extended model's keywords of a system for the settling (None: the paper's)."""
    if system.is_paper_model:
        return None
    return {"zeta": system.zeta, "a_A": system.a_A, "Omega_A": system.omega_a,
            "phi_A": system.phi_A}


def _run_and_analyse(a, Omega, eta, x0, v0, n_transient, n_record, strobe_phase, tol, p_max,
                     lyap_tol, threads, root_tol, phase0=0.0, model=None, bar=None, **settle):
    """Settle and label every point; returns ``(out, P, r)`` with ``r`` holding the
    final state and status of each point's last run (see :func:`_settle`).

    ``model``: the extended model's per-point ``zeta``, ``a_A``, ``Omega_A``
    (None: ``Omega``), ``phi_A``, or None for the paper's model.  Points are
    settled in groups of one common forcing period; ``P`` is then left-padded
    with NaN to the longest record (a record over map steps of ``q`` periods has
    ``ceil(n_record / q)`` samples).
    """
    opts = {k: settle.get(k, DEFAULTS[k]) for k in ("max_periods", "max_events",
                                                    "newton_iters", "exp_rtol")}
    common = dict(n_transient=n_transient, n_record=n_record, strobe_phase=strobe_phase,
                  tol=tol, p_max=p_max, lyap_tol=lyap_tol, threads=threads, root_tol=root_tol,
                  bar=bar, **opts)
    if model is None:
        out, P, final, status = _settle(a, Omega, eta, x0, v0, phase0=phase0, **common)
        return out, P, {"final": final, "status": status}
    cols = np.broadcast_arrays(*(np.atleast_1d(np.asarray(c, dtype=float)).ravel() for c in
                                 (a, Omega, eta, x0, v0, phase0, model["zeta"], model["a_A"],
                                  Omega if model["Omega_A"] is None else model["Omega_A"],
                                  model["phi_A"])))
    a, Omega, eta, x0, v0, phase0, zeta, a_A, Omega_A, phi_A = (np.ascontiguousarray(c)
                                                                 for c in cols)
    q_of = common_periods(a_A, Omega, Omega_A)
    parts = []
    for q in np.unique(q_of):
        idx = np.flatnonzero(q_of == q)
        m = {"zeta": zeta[idx], "a_A": a_A[idx], "Omega_A": Omega_A[idx], "phi_A": phi_A[idx]}
        parts.append((idx, _settle(a[idx], Omega[idx], eta[idx], x0[idx], v0[idx],
                                   phase0=phase0[idx], model=m, q=int(q), **common)))
    return _merge_groups(a.size, parts)


def _merge_groups(n, parts):
    """One ``(out, P, r)`` from the ``_settle`` results of disjoint groups of points."""
    N = max(P.shape[1] for _, (_, P, _, _) in parts)
    P_all = np.full((n, N, 2), np.nan)
    out, final, status = {}, None, None
    for idx, (o, P, fin, st) in parts:
        P_all[idx, N - P.shape[1]:] = P
        if final is None:
            final = np.full((n,) + fin.shape[1:], np.nan)
            status = np.zeros(n, dtype=st.dtype)
        final[idx], status[idx] = fin, st
        for key, val in o.items():
            val = np.asarray(val)
            if key not in out:
                shape = (n,) + (val.shape[1:] if val.ndim else ())
                out[key] = np.zeros(shape, dtype=val.dtype)
            out[key][idx] = val
    return out, P_all, {"final": final, "status": status}


def classify(a, Omega=None, eta=None, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0, x0=0.0, v0=0.0,
             phase0=0.0, alpha=1.0, u_y=math.inf, z0=0.0, n_transient=DEFAULTS["n_transient"],
             n_record=DEFAULTS["n_record"], strobe_phase=0.0, tol=DEFAULTS["tol"],
             p_max=DEFAULTS["p_max"], lyap_tol=DEFAULTS["lyap_tol"], root_tol=None,
             max_periods=DEFAULTS["max_periods"], max_events=DEFAULTS["max_events"],
             newton_iters=DEFAULTS["newton_iters"], exp_rtol=DEFAULTS["exp_rtol"]):
    """Classify the long-term response of one parameter point, settled adaptively.

    Parameters
    ----------
    a, Omega, eta : float
        Model parameters -- or a :class:`stickslip.System` as ``a`` alone, or a
        :class:`stickslip.HarmonicBuilding` (settled on the section of its ``(q, v)``,
        :mod:`stickslip.analysis.building_classification`; ``x0``, ``v0`` its start per
        degree of freedom).
    x0, v0 : float
        Initial state at tau = 0 (the paper: 0, 0).
    phase0 : float
        Forcing phase at tau = 0, in [0, 2 pi) (the paper: 0).  Periods are
        counted from forcing phase 0, so a start at ``phase0 > 0`` spends
        ``n_transient - phase0 / (2 pi)`` periods in its first transient.
    n_transient, n_record : int
        Minimum forcing periods discarded, then recorded at the section (also
        the length of each further block).
    strobe_phase : float
        Forcing phase of the Poincare section, in [0, 2 pi).
    tol : float
        Period detection tolerance relative to ``1 + max|P|``.
    p_max : int
        Longest period looked for (capped at ``n_record // 2``).
    lyap_tol : float
        ``|lambda|`` below this (per forcing period) counts as zero.
    max_periods : int
        Budget of forcing periods per point, Newton runs included (at least
        ``n_transient + n_record``, which is the first run; equal to it means no
        extension).  A point not settled within it keeps ``converged = False``.
    max_events : int or None
        Budget of events per point (None: no limit besides the kernel's).
    newton_iters : int
        Newton iterations per attempt on the stroboscopic map (0: none).
    exp_rtol : float
        Relative agreement of the exponents of the two halves of a record that
        settles a non-periodic response (``lyap_tol`` is the absolute floor).

    zeta, a_A, Omega_A, phi_A : float
        Extended model (dashpot, moving spring support; :class:`stickslip.System`):
        settled the same way, on the stroboscopic map over the common forcing
        period (``q`` base periods where ``Omega_A / Omega = p / q``; periods are
        then multiples of ``q``).  A spring support at an incommensurate
        frequency has no such map: one record is classified, without Newton's
        method, and ``settled_by`` says what settled it.
    alpha, u_y, z0 : float
        A bilinear hysteretic spring (:class:`stickslip.System`): with ``alpha < 1``
        and a finite ``u_y`` the point is settled on the section of ``(x, v, z)``
        (:mod:`stickslip.analysis.hysteretic_classification`: the same rules, exact
        Jacobians through the yield events; ``strobe`` gains ``z``, ``multipliers``
        has three entries); ``alpha = 1`` or ``u_y = inf`` is this classifier.

    Returns
    -------
    Classification
        ``strobe`` holds the last record; ``settled_by`` says how the response
        was settled (see :data:`SETTLED_BY`).

    Raises
    ------
    ParameterError
        Parameters outside the model, or a record/budget setting out of range.
    """
    import xarray as xr

    from stickslip.solve.building_harmonic import HarmonicBuilding

    if isinstance(a, HarmonicBuilding):  # the section of the building's (q, v)
        from .building_classification import classify_building
        if Omega is not None or eta is not None:
            raise ParameterError("classify(HarmonicBuilding) takes no Omega or eta (they are "
                                 "the model's)")
        if phase0 != 0.0 or strobe_phase != 0.0:
            raise ParameterError("classify(HarmonicBuilding): phase0 and strobe_phase must be "
                                 "0 (its section is forcing phase 0, from tau = 0)")
        return classify_building(
            a, q0=x0, v0=v0, n_transient=n_transient, n_record=n_record, tol=tol,
            p_max=p_max, lyap_tol=lyap_tol, max_periods=max_periods, newton_iters=newton_iters,
            exp_rtol=exp_rtol, max_events=max_events,
            **({} if root_tol is None else {"root_tol": root_tol}))
    system = as_system(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A,
                       alpha=alpha, u_y=u_y, z0=z0, hysteretic=True)
    if system.is_hysteretic:  # the section of (x, v, z): analysis/hysteretic_classification
        from .hysteretic_classification import classify_hysteretic
        return classify_hysteretic(
            system, x0=x0, v0=v0, phase0=phase0, n_transient=n_transient, n_record=n_record,
            strobe_phase=strobe_phase, tol=tol, p_max=p_max, lyap_tol=lyap_tol,
            root_tol=root_tol, max_periods=max_periods, max_events=max_events,
            newton_iters=newton_iters, exp_rtol=exp_rtol)
    a, Omega, eta = system.a, system.Omega, system.eta
    out, P, r = _run_and_analyse(a, Omega, eta, x0, v0, n_transient, n_record, strobe_phase,
                                 tol, p_max, lyap_tol, 1, root_tol, phase0=phase0,
                                 model=_model_of(system), max_periods=max_periods,
                                 max_events=max_events, newton_iters=newton_iters,
                                 exp_rtol=exp_rtol)
    T = 2 * math.pi / float(Omega)
    n_end = int(out["periods_simulated"][0])
    step = int(np.max(out["record_step"]))
    n_idx = int(out["record_end"][0]) - step * P.shape[1] + step * np.arange(P.shape[1])
    strobe = xr.Dataset({"x": ("n", P[0, :, 0], {"units": "1", "long_name": "position"}),
                         "v": ("n", P[0, :, 1], {"units": "1", "long_name": "velocity"})},
                        coords={"n": n_idx, "t": ("n", (2 * math.pi * n_idx + strobe_phase
                                                         - float(phase0)) / float(Omega))})
    per = int(out["period"][0])
    return Classification(
        a=float(a), Omega=float(Omega), eta=float(eta),
        response=RESPONSES[int(out["response"][0])], period=per,
        lyapunov=float(out["lyapunov"][0]), lyapunov_per_time=float(out["lyapunov"][0]) / T,
        n_stick_per_period=int(out["n_stick_per_period"][0]),
        n_reversals_per_period=int(out["n_reversals_per_period"][0]),
        multipliers=out["multipliers"][0], n_distinct=int(out["n_distinct"][0]),
        spread=float(out["spread"][0]),
        correlation_dimension=float(out["correlation_dimension"][0]),
        converged=bool(out["converged"][0]), strobe=strobe,
        periods_simulated=n_end, settled_by=SETTLED_BY[int(out["settled_by"][0])],
        events_simulated=int(out["events_simulated"][0]), forcing_period=system.common_period)


def classify_batch(a, Omega, eta, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0, x0=0.0,
                   v0=0.0, phase0=0.0, alpha=1.0, u_y=math.inf, z0=0.0,
                   n_transient=DEFAULTS["n_transient"], n_record=DEFAULTS["n_record"],
                   strobe_phase=0.0, tol=DEFAULTS["tol"],
                   p_max=DEFAULTS["p_max"], lyap_tol=DEFAULTS["lyap_tol"], threads=None,
                   root_tol=None, max_periods=DEFAULTS["max_periods"],
                   max_events=DEFAULTS["max_events"], newton_iters=DEFAULTS["newton_iters"],
                   exp_rtol=DEFAULTS["exp_rtol"], progress=None):
    """Classify many points at once; returns an ``xarray.Dataset`` along ``point``.

    ``a``, ``Omega``, ``eta``, ``x0``, ``v0``, ``phase0`` broadcast to one set of
    points (``phase0``: forcing phase at tau = 0, as in :func:`classify`; a
    coordinate of the result when any is non-zero).
    ``response`` and ``settled_by`` are integer variables with CF
    ``flag_values``/``flag_meanings``; ``a``, ``Omega``, ``eta`` (and ``x0``,
    ``v0``) are coordinates along ``point``.  The result is the same whatever
    the number of threads (each point is independent).  Parameters as in
    :func:`classify`, plus ``threads`` (numba threads).
    ``zeta``, ``a_A``, ``Omega_A``, ``phi_A`` (broadcast with the others): any
    non-zero ``zeta`` or ``a_A`` runs the extended model for the whole batch,
    settled as in :func:`classify` (points grouped by their common forcing
    period); they are then coordinates along ``point`` too.  ``a`` may be a
    :class:`stickslip.System`.  ``progress``: a bar over the points settled, on
    stderr (None: only on a terminal; True; False; :mod:`stickslip.model.progress`).
    ``alpha``, ``u_y``, ``z0`` (broadcast with the others): the points whose spring
    yields are settled on the section of ``(x, v, z)`` (:func:`classify`), the others
    here, unchanged; the dataset then has them as coordinates and the located
    orbits' ``orbit_x``, ``orbit_v``, ``orbit_z`` and ``elastic_family``.

    Raises
    ------
    ParameterError
        As :func:`classify`.
    """
    from stickslip.model.progress import progress_bar

    if isinstance(a, System) and a.is_hysteretic or _yields(alpha, u_y, z0):
        from .hysteretic_classification import classify_batch_hysteretic
        model = dict(zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A, alpha=alpha, u_y=u_y,
                     z0=z0)
        return classify_batch_hysteretic(
            *_spring_batch(a, Omega, eta, model), x0=x0, v0=v0, phase0=phase0,
            linear=classify_batch, n_transient=n_transient, n_record=n_record,
            strobe_phase=strobe_phase, tol=tol, p_max=p_max, lyap_tol=lyap_tol,
            threads=threads, root_tol=root_tol, max_periods=max_periods,
            max_events=max_events, newton_iters=newton_iters, exp_rtol=exp_rtol,
            progress=progress)
    a_, om_, eta_, x0_, v0_, ph_, model = _batch_points(a, Omega, eta, zeta, a_A, Omega_A,
                                                        phi_A, x0, v0, phase0)
    with progress_bar(a_.size, "classify_batch", progress, unit="point") as bar:
        out, P, r = _run_and_analyse(a_, om_, eta_, x0_, v0_, n_transient, n_record,
                                     strobe_phase, tol, p_max, lyap_tol, threads, root_tol,
                                     phase0=ph_, model=model, max_periods=max_periods,
                                     max_events=max_events, newton_iters=newton_iters,
                                     exp_rtol=exp_rtol, bar=bar)
    ds = _batch_dataset(out, r, a_, om_, eta_)
    ds.attrs.update({"n_transient": n_transient, "n_record": n_record,
                     "strobe_phase": strobe_phase, "tol": tol, "p_max": p_max,
                     "lyap_tol": lyap_tol, "max_periods": int(max_periods),
                     "max_events": -1 if max_events is None else int(max_events),
                     "newton_iters": int(newton_iters), "exp_rtol": float(exp_rtol)})
    if np.ndim(x0) or np.ndim(v0):
        ds = ds.assign_coords(
            x0=("point", x0_, {"long_name": "initial position at tau = 0", "units": "1"}),
            v0=("point", v0_, {"long_name": "initial velocity at tau = 0", "units": "1"}))
    if np.any(ph_ != 0):
        ds = ds.assign_coords(phase0=("point", ph_, {"long_name": "forcing phase at tau = 0",
                                                     "units": "rad"}))
    if model is not None:
        ds = ds.assign_coords({k: ("point", model[k], MODEL_ATTRS[k]) for k in MODEL_ATTRS})
    return ds


def _yields(alpha, u_y, z0):
    """Whether a batch's spring keywords make any point's spring yield (all checked).

    Raises
    ------
    ParameterError
        A point's ``alpha``, ``u_y`` or ``z0`` out of range.
    """
    from stickslip.model.params import validate_spring

    for al, uy, z in set(zip(*(np.ravel(c) for c in np.broadcast_arrays(alpha, u_y, z0)))):
        validate_spring(al, uy, z)
    alpha, u_y = np.broadcast_arrays(np.asarray(alpha, dtype=float), np.asarray(u_y, float))
    return bool(np.any((alpha < 1.0) & (u_y < math.inf)))


def _spring_batch(a, Omega, eta, model):
    """``(a, Omega, eta, model)`` of a batch given as a System or as its keywords."""
    if isinstance(a, System):
        as_system(a, Omega, eta, **model, hysteretic=True)  # refuses a System and keywords
        model = {k: getattr(a, k) for k in model}
        return a.a, a.Omega, a.eta, model
    return a, Omega, eta, model


def _batch_points(a, Omega, eta, zeta, a_A, Omega_A, phi_A, x0, v0, phase0):
    """The batch's points as flat arrays, validated before any work, and its model.

    Returns ``(a, Omega, eta, x0, v0, phase0, model)``; ``model`` is None for the paper's
    model, else the extended parameters (any non-zero ``zeta`` or ``a_A`` runs the
    extended model for the whole batch).
    """
    from stickslip.model.params import validate_extended, validate_model

    if isinstance(a, System):
        s = as_system(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A)
        a, Omega, eta, zeta, a_A, Omega_A, phi_A = (s.a, s.Omega, s.eta, s.zeta, s.a_A,
                                                     s.Omega_A, s.phi_A)
    extended = bool(np.any(np.asarray(zeta) != 0) or np.any(np.asarray(a_A) != 0))
    cols = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in
                                 (a, Omega, eta, x0, v0, phase0, zeta, a_A,
                                  Omega if Omega_A is None else Omega_A, phi_A)))
    a_, om_, eta_, x0_, v0_, ph_, z_, aa_, oa_, pa_ = (c.ravel() for c in cols)
    validate_model(a_, om_, eta_)
    model = None
    if extended:
        validate_extended(z_, aa_, oa_, pa_)
        model = {"zeta": z_, "a_A": aa_, "Omega_A": oa_, "phi_A": pa_}
    return a_, om_, eta_, x0_, v0_, ph_, model

