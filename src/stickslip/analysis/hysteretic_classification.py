"""Long-term responses of the hysteretic spring on the Poincare section of (x, v, z).

The linear model's classifier (:mod:`stickslip.analysis.classification`) works on the
section of ``(x, v)``; a yielding spring adds its plastic part ``z`` to the state, and
this module settles a point on the section of ``(x, v, z)`` by the same rules:

* a first run of ``n_transient`` periods, then records of ``n_record`` periods at the
  forcing phase ``strobe_phase``, continued exactly in growing blocks while the
  budget (``max_periods``, ``max_events``) allows;
* the minimal period ``p <= p_max`` at which the record's 3-vectors recur within
  ``tol (1 + max |P|)``;
* Newton's method on the ``p``-fold map of forcing phase 0 with its exact Jacobian
  (``solve/pwl_tangent.py``: each phase's ``exp(A s)`` and each event's saltation),
  accepted as the linear classifier accepts it (residual, stable multipliers, the
  same events per period along the iterates, the trajectory approaching the orbit
  as the linearisation says);
* the largest exponent from the record's exact one-period Jacobians (whole record and
  both halves), and the same labels (:data:`~stickslip.analysis.classification.RESPONSES`).

**What the exponents are.**  While the spring is elastic, ``z' = u'``, so the
plastic offset ``w = z - u`` is conserved by the flow and by every contact event,
and a yield end (``u' = 0``) leaves it too: only a yield start changes it.  An
orbit (or record) with no yield start therefore belongs to a family of orbits, one
per offset, and its map has the multiplier 1 along the family, exactly.  Its
``lyapunov`` and the stability of its orbit are then those of the other two
directions (the map at a fixed offset, on ``(x, v)``); ``multipliers`` lists those
two and the family's 1, and Newton keeps the trajectory's own offset.  With yield
starts every direction counts; a stick start annihilates ``dv`` and a yield start
``dz``, so such maps are rank-deficient and their multipliers include exact zeros
(``-inf`` exponents): that is the map's exactness, not a failure.

``stick`` is a record with no contact event that ends stuck: a block stuck for a
whole period with its spring's hysteresis driven by a periodic ``u`` sticks for
ever (from its second period on, the plastic cycle repeats).  Its exponent is 0 and
its multipliers those of its last period's map.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.kernels import engine as eng
from stickslip.kernels.pwl import layout as L
from stickslip.model.params import ParameterError
from stickslip.solve.pwl_tangent import (restart_state, run_sections, section_times,
                                         start_phases, system_parameters)

from .responses import (LYAPUNOV_START, RESPONSE_CODES, RESPONSES, SETTLED_BY, SETTLED_CODES,
                        Classification, _approached_period, _batch_dataset,
                        _candidate_period, _correlation_dimension, _extent, _period,
                        _recurrence_shrinks, _slow_approach)

__all__ = ["settle_hysteretic", "settle_each", "classify_hysteretic", "classify_batch_hysteretic"]

#: Start vector of the tangent iteration on (x, v, z) (off the maps' kernels).
LYAPUNOV_START_3 = (0.6, 0.64, 0.48)
#: Newton's iterations go on past ``tol`` until the residual is below this (x scale).
POLISH = 1e-12
_BLOCK_GROWTH = 8  # the longest extension block, in records (as the linear classifier)
_RUN_OK = eng.RUN_OK  # the engine's runs share the paper's kernel's status codes


def _reduced(J):
    """The 2 x 2 map of (x, v) at a fixed plastic offset w = z - x (``dz = dx``)."""
    A = J[..., :2, :2].copy()
    A[..., :, 0] += J[..., :2, 2]
    return A


def _tangent_exponent(jac, u):
    """Mean log stretch of ``u`` through the maps ``jac`` (the first one a warm-up)."""
    u = np.asarray(u, dtype=float)
    if len(jac) > 1:
        w = jac[0] @ u
        nw = np.linalg.norm(w)
        if nw > 0:
            u = w / nw
        jac = jac[1:]
    total = 0.0
    for J in jac:
        w = J @ u
        nw = np.linalg.norm(w)
        if not nw > 0:
            return -math.inf if nw == 0 else math.nan
        total += math.log(nw)
        u = w / nw
    return total / max(len(jac), 1)


def _record_exponents(jac, family):
    """Largest exponents over the record's one-period maps ``jac[1:]``: whole, halves."""
    maps = _reduced(jac) if family else jac
    u0 = LYAPUNOV_START if family else LYAPUNOV_START_3
    N = len(maps)
    h = N // 2
    return tuple(_tangent_exponent(maps[lo:hi], u0) for lo, hi in ((1, N), (1, h), (h, N)))


def _monodromy(jac):
    """The product ``jac[-1] ... jac[0]``."""
    M = np.eye(3)
    for J in jac:
        M = J @ M
    return M


def _multipliers(M, family):
    """Multipliers of the p-fold map M: ``(all, largest modulus that counts)``."""
    if family:
        mu = np.linalg.eigvals(_reduced(M))
        return np.append(mu, 1.0 + 0j), float(np.abs(mu).max())
    mu = np.linalg.eigvals(M)
    return mu.astype(complex), float(np.abs(mu).max())


class _PointMap:
    """One hysteretic system's runs from forcing phase 0, with its budgets' counts."""

    def __init__(self, system, opts):
        self.system, self.o = system, opts
        self.par = system_parameters(system)
        self.T = 2 * math.pi / system.Omega
        self.phase_a = 0.0  # support A's phase at the continuation's starts (set later)
        self.periods = 0
        self.events = 0

    def run(self, y, slide, n_periods, first, count, strobe_phase, tangent=True):
        times = section_times(self.system.Omega, first, count, strobe_phase)
        r = run_sections(self.par, y, 0.0, self.phase_a, n_periods * self.T, times,
                         start_sliding=slide, root_tol=self.o["root_tol"], tangent=tangent)
        self.periods += n_periods
        self.events += r.n_events
        return r

    def project(self, y, y_map):
        """``y`` moved onto the set of the phases ``y_map`` starts in (its map's domain:
        v = x_B' where stuck, z = +-u_y where yielding)."""
        ph, sg = start_phases(self.par, y_map, 0.0, self.phase_a)
        y = y.copy()
        if ph[0] == L.STICK:
            y[1] = self.par[L.P_OM] * (self.par[L.P_A] * math.cos(0.0))  # as the engine
        if ph[1] == L.YIELDING:
            y[2] = sg[1] * self.system.u_y
        return y


def _newton(pm, y, slide, p, scale, *, trajectory=True):
    """Newton's method on the p-fold phase-0 map from ``y``; a dict, ``ok`` when located.

    Accepted as the linear classifier accepts an orbit (``classification._newton``):
    residual within ``tol * scale`` (the iterations then go on while they shrink it, to
    ``POLISH * scale``), the non-degenerate multipliers inside the unit
    circle, the same events per period on every iterate, and (``trajectory``) the
    trajectory's own next p periods moving as the linearisation at the orbit says,
    or Newton's first step going more than halfway to the orbit.
    """
    o = pm.o
    thr = o["tol"] * scale
    res = {"ok": False}
    y = y.copy()
    y_start = y.copy()
    y_next = y_first = None
    seq0 = None
    last = math.inf
    best = None  # (residual, run, family) of the best iterate within the tolerance
    for it in range(o["newton_iters"]):
        if pm.periods + p > o["max_periods"]:
            break
        r = pm.run(y, slide if it == 0 else 0.0, p, 0, p + 1, 0.0)
        if r.status != _RUN_OK:
            break
        S = r.strobe
        seq = r.counts[1:]
        if it == 0:
            seq0, y_next = seq, S[p].copy()
        elif not np.array_equal(seq, seq0):
            break  # another branch of the piecewise-smooth map
        M = _monodromy(r.jac[1:])
        family = (seq[:, 3].sum() == 0
                  and start_phases(pm.par, y, 0.0, pm.phase_a)[0][1] == L.ELASTIC)
        resid = S[p] - S[0]
        rnorm = np.abs(resid).max()
        if rnorm <= thr and (best is None or rnorm < best[0]):
            best = (rnorm, r, family)
        # within the tolerance, Newton's quadratic steps go on to the rounding floor
        # (a located point is then a fixed point to ~POLISH, not to tol / (1 - |mu|))
        if best is not None and (best[0] < rnorm or rnorm <= POLISH * scale):
            break
        if it >= 2 and not rnorm < last:
            break
        last = rnorm
        if family:  # the orbit of the trajectory's own plastic offset: dz = dx
            A = _reduced(M) - np.eye(2)
            if not abs(np.linalg.det(A)) > 1e-14:
                break
            d2 = np.linalg.solve(A, -resid[:2])
            d = np.array([d2[0], d2[1], d2[0]])
        else:
            A = M - np.eye(3)
            if not abs(np.linalg.det(A)) > 1e-14:
                break
            d = np.linalg.solve(A, -resid)
        y = pm.project(S[0] + d, S[0])
        if it == 0:
            y_first = y.copy()
    if best is not None:
        res = _accept(pm, best[1], p, thr, best[2], (y_start, y_next, y_first), trajectory)
    return res


def _accept(pm, r, p, thr, family, states, trajectory):
    """The located orbit of the converged run ``r`` at its minimal period, or not ok."""
    S = r.strobe
    pmin = p
    for d in range(p - 1, 0, -1):  # descending: the smallest closing divisor wins
        if p % d == 0 and np.abs(S[d] - S[0]).max() <= thr:
            pmin = d
    mu, mu_max = _multipliers(_monodromy(r.jac[1:pmin + 1]), family)
    mu_p = _multipliers(_monodromy(r.jac[1:p + 1]), family)[1]
    y_start, y_next, y_first = states
    y_star = S[0]
    e0, e1 = y_start - y_star, y_next - y_star
    M = _monodromy(r.jac[1:p + 1])
    size = np.abs(e0).max()
    miss = np.abs(e1 - M @ e0).max()
    first = math.inf if y_first is None else np.abs(y_first - y_star).max()
    linear = (size <= thr or miss <= 0.5 * (1.0 - mu_p) * size or first <= 0.5 * size
              or not trajectory)
    ok = bool(linear and np.all(np.isfinite(mu)) and mu_max < 1.0)
    c = r.counts[1:pmin + 1]
    return {"ok": ok, "period": pmin, "mult": mu, "family": bool(family),
            "lyapunov": math.log(mu_max) / pmin if mu_max > 0 else -math.inf,
            "x": y_star.copy(),
            "n_stick": int(round(c[:, 0].sum())), "n_rev": int(round(c[:, 1].sum())),
            "slide_end_x": r.slide_end_x}


class _Record:
    """One record of the section of (x, v, z): samples, maps, counts, and what it says."""

    def __init__(self, r, o):
        self.r, self.P, self.jac, self.counts = r, r.strobe, r.jac, r.counts
        self.status = r.status
        P = self.P[None]
        size, spread = _extent(P)
        self.scale = 1.0 + float(size[0])
        self.spread = float(spread[0])
        self.period = int(_period(P, np.array([self.scale]), o["tol"], o["p_max"])[0])
        self.family = self.counts[1:, 3].sum() == 0
        self.lyap, self.lam1, self.lam2 = (_record_exponents(self.jac, self.family)
                                           if self.status == _RUN_OK else (math.nan,) * 3)
        c = self.counts[1:]
        self.stuck = (self.status == _RUN_OK and c[:, :3].sum() == 0
                      and r.final[3] == L.STICK)
        # still converging (the linear classifier's rule): the period it approaches
        self.p_slow = 0
        if self.period == 0 and _slow_approach(self.lyap, self.lam1, self.lam2, len(self.P)):
            self.p_slow = _approached_period(self.P, self.lyap, o["tol"] * self.scale,
                                             o["p_max"])


def _label_periodic(out, n_stick):
    out["response"] = RESPONSE_CODES["stick-slip" if n_stick > 0 else "slide"]


def settle_hysteretic(system, x0, v0, phase0, opts):
    """Settle one hysteretic point (see the module docs); a dict of its results.

    ``opts``: the classifier's settings (``n_transient``, ``n_record``, ``strobe_phase``,
    ``tol``, ``p_max``, ``lyap_tol``, ``root_tol``, ``max_periods``, ``max_events``,
    ``newton_iters``, ``exp_rtol``), validated by the caller.

    Raises
    ------
    ParameterError
        A spring support at a frequency other than the base's (no section map of one
        base period).
    """
    if system.a_A != 0.0 and system.omega_a != system.Omega:
        raise ParameterError(f"Omega_A: the hysteretic classifier takes a spring support at "
                             f"Omega_A = Omega only, got Omega_A={system.omega_a!r}")
    o = dict(opts)
    o["max_periods"] = max(int(o["max_periods"]), o["n_transient"] + o["n_record"])
    o["p_max"] = max(min(int(o["p_max"]), o["n_record"] // 2), 1)
    ev_cap = math.inf if o["max_events"] is None else o["max_events"]
    pm = _PointMap(system, o)
    out = {"response": RESPONSE_CODES["undetermined"], "period": 0, "lyapunov": math.nan,
           "n_stick_per_period": 0, "n_reversals_per_period": 0,
           "multipliers": np.full(3, np.nan, complex), "settled_by": SETTLED_CODES["unsettled"],
           "orbit": np.full(3, np.nan), "slide_end_x": np.empty(0), "family": False}
    # the transient, to the forcing phase 0 after n_transient periods
    y = np.array([x0, v0, system.z0], dtype=float)
    slide = 0.0
    t_tr = (2 * math.pi * o["n_transient"] - phase0) / system.Omega
    if t_tr > 0:
        tr = run_sections(pm.par, y, phase0, system.phi_A, t_tr, np.empty(0),
                          root_tol=o["root_tol"], tangent=False)
        pm.periods += o["n_transient"]
        pm.events += tr.n_events
        if tr.status != _RUN_OK:
            return _finish(out, None, pm, SETTLED_CODES["run_failed"], tr.status)
        y, slide = restart_state(pm.par, tr.final)
    pm.phase_a = math.fmod(system.phi_A - phase0 + 2 * math.pi, 2 * math.pi)
    prev_lyap = math.nan
    length = o["n_record"]
    rec = None
    traj = o["n_transient"]  # the trajectory's own periods (Newton's runs are not part)
    for k_pass in range(o["max_periods"] // o["n_record"] + 1):
        r = pm.run(y, slide, length, 0, length, o["strobe_phase"])
        traj += length
        out["record_end"] = traj
        rec = _Record(r, o)
        if rec.status != _RUN_OK:
            return _finish(out, rec, pm, SETTLED_CODES["run_failed"], rec.status)
        y, slide = restart_state(pm.par, r.final)
        settled = _assess(pm, rec, y, slide, out, prev_lyap)
        if settled:
            return _finish(out, rec, pm, settled, rec.status)
        prev_lyap = rec.lyap if _exponents_settle(rec, o) else math.nan
        length = o["n_record"] * min(2 ** (k_pass + 1), _BLOCK_GROWTH)
        if pm.events >= ev_cap or pm.periods + o["n_record"] > o["max_periods"]:
            break
        while pm.periods + length > o["max_periods"]:
            length //= 2
        length = max(length, o["n_record"])
    return _finish(out, rec, pm, SETTLED_CODES["unsettled"], rec.status)


def _exponents_settle(rec, o):
    """The record's exponents settle a non-periodic response (chaotic or neutral)."""
    lyap, l1, l2 = rec.lyap, rec.lam1, rec.lam2
    agree = abs(l1 - l2) <= max(o["exp_rtol"] * abs(lyap), o["lyap_tol"])
    chaos = lyap > o["lyap_tol"] and l1 > o["lyap_tol"] and l2 > o["lyap_tol"]
    neutral = (abs(l1) <= o["lyap_tol"] and abs(l2) <= o["lyap_tol"] and lyap <= o["lyap_tol"]
               and not (l1 < 0 and l2 < 0))
    return rec.period == 0 and rec.p_slow == 0 and (chaos or neutral) and agree


def _assess(pm, rec, y, slide, out, prev_lyap):
    """What the record settles (a SETTLED code, 0: nothing), ``out`` filled accordingly."""
    o = pm.o
    _record_values(out, rec, o)
    if rec.stuck:
        out.update(response=RESPONSE_CODES["stick"], period=1, lyapunov=0.0,
                   multipliers=np.linalg.eigvals(rec.jac[-1]).astype(complex))
        return SETTLED_CODES["stuck_forever"]
    if rec.period > 0:
        p = rec.period
        _periodic_values(out, rec, p)
        # the orbit located; as the linear classifier, a period-1 record keeps its own
        # exponent and multipliers (the record's last maps), a longer one the orbit's
        nr = _newton(pm, y, slide, p, rec.scale, trajectory=False)
        if nr["ok"] and nr["period"] == p:
            if p > 1:
                _store_orbit(out, nr)
            out["orbit"] = nr["x"]
        return SETTLED_CODES["recurrence"]
    if _exponents_settle(rec, o):
        same = (abs(rec.lyap - prev_lyap) <= max(o["exp_rtol"] * abs(rec.lyap), o["lyap_tol"])
                and (rec.lyap > o["lyap_tol"]) == (prev_lyap > o["lyap_tol"]))
        if same:
            # a neutral exponent is also what an orbit with a multiplier near the unit
            # circle shows in a short record: Newton tries a shrinking recurrence first
            if rec.lyap <= o["lyap_tol"] and _try_newton(pm, rec, y, slide, out,
                                                         _shrinking_candidate(rec, o)):
                return SETTLED_CODES["newton"]
            return SETTLED_CODES["exponents"]
    cand = 0
    if rec.p_slow:  # labelled by the period it approaches (not settled), Newton tries it
        _periodic_values(out, rec, rec.p_slow)
        cand = rec.p_slow
    elif rec.lyap <= o["lyap_tol"]:
        cand = _shrinking_candidate(rec, o)
    return SETTLED_CODES["newton"] if _try_newton(pm, rec, y, slide, out, cand) else 0


def _shrinking_candidate(rec, o):
    """The period to try Newton's method at: the best late recurrence, where it shrinks."""
    P, scale = rec.P[None], np.array([rec.scale])
    cand = int(_candidate_period(P, scale, o["p_max"])[0])
    if cand > 0 and not _recurrence_shrinks(P, cand, scale, o["tol"])[0]:
        return 0
    return cand


def _try_newton(pm, rec, y, slide, out, cand):
    """Newton's method at every divisor of ``cand``, smallest first; True when located."""
    for d in (d for d in range(1, cand + 1) if cand % d == 0):
        nr = _newton(pm, y, slide, d, rec.scale)
        if nr["ok"]:
            _store_orbit(out, nr)
            return True
    return False


def _periodic_values(out, rec, p):
    """The record's verdict of a period-p response: counts, multipliers of its last maps."""
    c = rec.counts[-p:]
    # the orbit's own p periods decide whether it is one of a family (the record's
    # earlier periods may hold the yield starts of the approach)
    family = bool(c[:, 3].sum() == 0)
    out["period"] = p
    out["n_stick_per_period"] = int(round(c[:, 0].sum()))
    out["n_reversals_per_period"] = int(round(c[:, 1].sum()))
    out["multipliers"] = _multipliers(_monodromy(rec.jac[-p:]), family)[0]
    out["family"] = family
    _label_periodic(out, out["n_stick_per_period"])


def _record_values(out, rec, o):
    """The record's own verdict (the label where nothing settles it)."""
    out["lyapunov"] = rec.lyap
    out["period"] = 0
    out["n_stick_per_period"] = out["n_reversals_per_period"] = 0
    out["multipliers"] = np.full(3, np.nan, complex)
    out["orbit"] = np.full(3, np.nan)
    out["family"] = False
    out["response"] = RESPONSE_CODES["chaotic" if rec.lyap > o["lyap_tol"]
                                      else "quasi-periodic"]
    out["slide_end_x"] = rec.r.slide_end_x


def _store_orbit(out, nr):
    out.update(period=nr["period"], multipliers=nr["mult"], lyapunov=nr["lyapunov"],
               n_stick_per_period=nr["n_stick"], n_reversals_per_period=nr["n_rev"],
               orbit=nr["x"], slide_end_x=nr["slide_end_x"], family=nr["family"])
    _label_periodic(out, nr["n_stick"])


def _finish(out, rec, pm, settled, status):
    """The point's results: statistics of its last record and the budgets spent."""
    o = pm.o
    failed = settled == SETTLED_CODES["run_failed"] or status != _RUN_OK
    if failed:
        settled = SETTLED_CODES["run_failed"]
        out["response"] = RESPONSE_CODES["undetermined"]
        out["period"] = 0
    P = rec.P[-o["n_record"]:] if rec is not None else np.full((0, 3), np.nan)
    ok = np.all(np.isfinite(P), axis=1)
    scale = rec.scale if rec is not None else 1.0
    cells = np.floor(P[ok] / (o["tol"] * scale))
    out["n_distinct"] = int(np.unique(cells, axis=0).shape[0]) if ok.any() else 0
    out["spread"] = float(_extent(P[None])[1][0]) if P.shape[0] else math.nan
    nonperiodic = out["response"] in (RESPONSE_CODES["quasi-periodic"],
                                      RESPONSE_CODES["chaotic"])
    out["correlation_dimension"] = (_correlation_dimension(P[ok]) if nonperiodic
                                    and not failed else math.nan)
    out["settled_by"] = settled
    out["converged"] = settled in (SETTLED_CODES["stuck_forever"], SETTLED_CODES["recurrence"],
                                   SETTLED_CODES["newton"], SETTLED_CODES["exponents"])
    out["periods_simulated"] = pm.periods
    out["events_simulated"] = pm.events
    out["status"] = int(status)
    out["P"] = P[-o["n_record"]:]
    out.setdefault("record_end", pm.periods)
    ends = out["slide_end_x"]
    out["max_abs_slide_end_x"] = float(np.max(np.abs(ends))) if ends.size else math.nan
    return out


def settle_each(settle, items, threads=None, bar=None):
    """``[settle(i) for i in items]``, by ``threads`` Python threads at once.

    The engine's runs release the GIL (``solve/pwl_released.py``), so the threads
    run them side by side; each item is settled on its own, so the results do not
    depend on the number of threads.  ``threads``: None for numba's thread count,
    else clipped to 1 .. ``NUMBA_NUM_THREADS``; ``bar`` (a progress bar) advances
    by one per settled item.

    Raises
    ------
    ParameterError
        ``threads`` not a whole number.
    """
    from concurrent.futures import ThreadPoolExecutor

    items = list(items)
    n = _worker_count(threads)
    if n == 1 or len(items) < 2:
        outs = []
        for i in items:
            outs.append(settle(i))
            if bar is not None:
                bar.update(1)
        return outs
    with ThreadPoolExecutor(max_workers=min(n, len(items))) as pool:
        futures = [pool.submit(settle, i) for i in items]
        outs = []
        for f in futures:  # in order: the first failure is raised, as in a loop
            outs.append(f.result())
            if bar is not None:
                bar.update(1)
    return outs


def _worker_count(threads):
    """The worker count of ``threads`` (None: numba's current count; clipped as numba's).

    Raises
    ------
    ParameterError
        ``threads`` not a whole number.
    """
    import numba

    if threads is None:
        return int(numba.get_num_threads())
    try:
        whole = not isinstance(threads, bool) and int(threads) == threads
    except (TypeError, ValueError):
        whole = False
    if not whole:
        raise ParameterError(f"threads must be a whole number >= 1 (or None), got {threads!r}")
    return max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS))


_OPTION_NAMES = ("n_transient", "n_record", "strobe_phase", "tol", "p_max", "lyap_tol",
                 "root_tol", "max_periods", "max_events", "newton_iters", "exp_rtol")


def _check_options(o):
    """The settling's settings as the linear classifier checks them; a dict.

    Raises
    ------
    ParameterError
        A record or budget setting out of range, naming it.
    """
    from stickslip.model.params import validate_finite, validate_phase, validate_positive
    from stickslip.solve.trajectory import DEFAULT_ROOT_TOL

    o = dict(o)
    if o["n_record"] < 8:
        raise ParameterError(f"n_record must be >= 8 for a meaningful record, got "
                             f"{o['n_record']}")
    if int(o["n_transient"]) < 0:
        raise ParameterError(f"n_transient must be an integer >= 0, got {o['n_transient']}")
    if o["p_max"] < 1:
        raise ParameterError(f"p_max must be >= 1, got {o['p_max']}")
    if o["max_periods"] is None or o["max_periods"] < 0:
        raise ParameterError(f"max_periods must be an integer >= 0, got {o['max_periods']}")
    if o["max_events"] is not None and o["max_events"] < 1:
        raise ParameterError(f"max_events must be >= 1, got {o['max_events']}")
    if o["newton_iters"] < 0:
        raise ParameterError(f"newton_iters must be >= 0, got {o['newton_iters']}")
    for name in ("tol", "lyap_tol", "exp_rtol"):
        validate_positive(name, o[name])
    o["strobe_phase"] = float(validate_phase("strobe_phase",
                                             validate_finite("strobe_phase",
                                                             o["strobe_phase"])))
    o["root_tol"] = DEFAULT_ROOT_TOL if o["root_tol"] is None else \
        validate_positive("root_tol", o["root_tol"])
    o["n_transient"], o["n_record"] = int(o["n_transient"]), int(o["n_record"])
    return o


def _check_start(x0, v0, phase0):
    from stickslip.model.params import validate_finite, validate_phase

    return (validate_finite("x0", x0), validate_finite("v0", v0),
            float(validate_phase("phase0", validate_finite("phase0", phase0))))


def classify_hysteretic(system, *, x0, v0, phase0, **settings):
    """:func:`stickslip.classify` of a hysteretic :class:`~stickslip.System`.

    ``settings`` are :func:`stickslip.classify`'s record and budget keywords.  The
    result's ``strobe`` holds ``x``, ``v`` and ``z``; ``multipliers`` has three
    entries (the module docs say which count).

    Raises
    ------
    ParameterError
        A start or a setting out of range (before any run), or a spring support at a
        frequency other than the base's.
    """
    import xarray as xr

    o = _check_options({k: settings[k] for k in _OPTION_NAMES})
    x0, v0, phase0 = _check_start(x0, v0, phase0)
    out = settle_hysteretic(system, x0, v0, phase0, o)
    return _classification(system, out, o, phase0, xr)


def _classification(system, out, o, phase0, xr):
    P = out["P"]
    n_idx = out["record_end"] - P.shape[0] + np.arange(P.shape[0])
    t = (2 * math.pi * n_idx + o["strobe_phase"] - phase0) / system.Omega
    strobe = xr.Dataset({k: ("n", P[:, j], {"units": "1", "long_name": name})
                         for j, (k, name) in enumerate((("x", "position"), ("v", "velocity"),
                                                        ("z", "plastic part of the spring")))},
                        coords={"n": n_idx, "t": ("n", t)})
    T = 2 * math.pi / system.Omega
    return Classification(
        a=system.a, Omega=system.Omega, eta=system.eta, response=RESPONSES[out["response"]],
        period=int(out["period"]), lyapunov=float(out["lyapunov"]),
        lyapunov_per_time=float(out["lyapunov"]) / T,
        n_stick_per_period=int(out["n_stick_per_period"]),
        n_reversals_per_period=int(out["n_reversals_per_period"]),
        multipliers=out["multipliers"], n_distinct=int(out["n_distinct"]),
        spread=float(out["spread"]), correlation_dimension=float(out["correlation_dimension"]),
        converged=bool(out["converged"]), strobe=strobe,
        periods_simulated=int(out["periods_simulated"]),
        settled_by=SETTLED_BY[int(out["settled_by"])],
        events_simulated=int(out["events_simulated"]), forcing_period=1)


#: classify_batch's model keywords, broadcast with the points
_MODEL_NAMES = ("zeta", "a_A", "Omega_A", "phi_A", "alpha", "u_y", "z0")


def classify_batch_hysteretic(a, Omega, eta, model, *, x0, v0, phase0, linear, threads=None,
                              progress=None, **settings):
    """:func:`stickslip.classify_batch` of a batch with a yielding spring at some points.

    ``model``: the broadcastable ``zeta``, ``a_A``, ``Omega_A`` (None: ``Omega``),
    ``phi_A``, ``alpha``, ``u_y``, ``z0``.  The points whose spring yields are settled
    on the section of (x, v, z), ``threads`` of them at once (:func:`settle_each`); the
    others (``alpha = 1`` or ``u_y = inf``) by ``linear`` (the linear classifier's
    :func:`~stickslip.analysis.classification.classify_batch`), unchanged.  The
    dataset is the linear one's with ``alpha``, ``u_y`` and ``z0`` as coordinates, and
    the located orbits' ``orbit_x``, ``orbit_v``, ``orbit_z`` (NaN where none) and
    ``elastic_family`` (1: a periodic response with no yield start, whose multiplier 1
    along the plastic offset is left out of ``lyapunov``).

    Raises
    ------
    ParameterError
        A point, start or setting out of range, before any run.
    """
    import xarray as xr

    from stickslip.model.metadata import MODEL_ATTRS
    from stickslip.model.progress import progress_bar
    from stickslip.model.system import System

    o = _check_options({k: settings[k] for k in _OPTION_NAMES})
    _worker_count(threads)
    om_a = Omega if model["Omega_A"] is None else model["Omega_A"]
    cols = np.broadcast_arrays(*(np.atleast_1d(np.asarray(c, dtype=float)) for c in
                                 (a, Omega, eta, x0, v0, phase0, model["zeta"], model["a_A"],
                                  om_a, model["phi_A"], model["alpha"], model["u_y"],
                                  model["z0"])))
    a_, om_, eta_, x0_, v0_, ph_, ze_, aa_, oa_, pa_, al_, uy_, z0_ = (
        np.ascontiguousarray(c.ravel()) for c in cols)
    n = a_.size
    # every point validated before any work
    systems = [System(float(a_[i]), float(om_[i]), float(eta_[i]), zeta=float(ze_[i]),
                      a_A=float(aa_[i]), Omega_A=float(oa_[i]), phi_A=float(pa_[i]),
                      alpha=float(al_[i]), u_y=float(uy_[i]), z0=float(z0_[i]))
               for i in range(n)]
    starts = [_check_start(x0_[i], v0_[i], ph_[i]) for i in range(n)]
    for s in systems:
        if s.is_hysteretic and s.a_A != 0.0 and s.omega_a != s.Omega:
            raise ParameterError(f"Omega_A: the hysteretic classifier takes a spring support "
                                 f"at Omega_A = Omega only, got Omega_A={s.omega_a!r}")
    hyst = np.array([s.is_hysteretic for s in systems], dtype=bool)
    parts = []
    lin = np.flatnonzero(~hyst)
    if lin.size:
        ds = linear(a_[lin], om_[lin], eta_[lin], zeta=ze_[lin], a_A=aa_[lin],
                               Omega_A=oa_[lin], phi_A=pa_[lin], x0=x0_[lin], v0=v0_[lin],
                               phase0=ph_[lin], threads=threads, progress=False,
                               **{k: settings[k] for k in _OPTION_NAMES})
        ds = ds.drop_vars([c for c in ("x0", "v0", "phase0", *MODEL_ATTRS) if c in ds.coords])
        for k in ("orbit_x", "orbit_v", "orbit_z"):
            ds[k] = ("point", np.full(lin.size, np.nan))
        ds["elastic_family"] = ("point", np.zeros(lin.size, dtype=np.int8))
        parts.append((lin, ds))
    idx = np.flatnonzero(hyst)
    if idx.size:
        with progress_bar(idx.size, "classify_batch", progress, unit="point") as bar:
            outs = settle_each(lambda i: settle_hysteretic(systems[i], *starts[i], o), idx,
                               threads, bar)
        parts.append((idx, _hysteretic_dataset(outs, a_[idx], om_[idx], eta_[idx])))
    merged = xr.concat([ds.assign_coords(point=("point", i, ds["point"].attrs))
                        for i, ds in parts], dim="point", data_vars="all",
                       combine_attrs="drop_conflicts") if len(parts) > 1 else \
        parts[0][1].assign_coords(point=("point", parts[0][0], parts[0][1]["point"].attrs))
    merged = merged.sortby("point")
    merged.attrs.update({"n_transient": o["n_transient"], "n_record": o["n_record"],
                         "strobe_phase": o["strobe_phase"], "tol": o["tol"],
                         "p_max": settings["p_max"], "lyap_tol": o["lyap_tol"],
                         "max_periods": int(o["max_periods"]),
                         "max_events": -1 if o["max_events"] is None else int(o["max_events"]),
                         "newton_iters": int(o["newton_iters"]),
                         "exp_rtol": float(o["exp_rtol"])})
    coords = {}
    if np.ndim(x0) or np.ndim(v0):
        coords["x0"] = ("point", x0_, {"long_name": "initial position at tau = 0", "units": "1"})
        coords["v0"] = ("point", v0_, {"long_name": "initial velocity at tau = 0", "units": "1"})
    if np.any(ph_ != 0):
        coords["phase0"] = ("point", ph_, {"long_name": "forcing phase at tau = 0",
                                           "units": "rad"})
    if np.any(ze_ != 0) or np.any(aa_ != 0):
        coords.update({k: ("point", v, MODEL_ATTRS[k]) for k, v in
                       (("zeta", ze_), ("a_A", aa_), ("Omega_A", oa_), ("phi_A", pa_))})
    coords.update(_spring_coords(al_, uy_, z0_))
    return merged.assign_coords(coords)


def _spring_coords(al_, uy_, z0_):
    return {"alpha": ("point", al_, {"long_name": "post-yield stiffness ratio", "units": "1"}),
            "u_y": ("point", uy_, {"long_name": "yield displacement u_y/x_s (inf: linear "
                                                "spring)", "units": "1"}),
            "z0": ("point", z0_, {"long_name": "initial plastic state z0/x_s", "units": "1"})}


def _hysteretic_dataset(outs, a_, om_, eta_):
    """The settled points' results as :func:`classification._batch_dataset` lays them out."""
    from stickslip.kernels import engine as eng

    n = len(outs)
    keys = ("response", "period", "lyapunov", "n_stick_per_period", "n_reversals_per_period",
            "n_distinct", "spread", "correlation_dimension", "converged", "settled_by",
            "periods_simulated", "events_simulated")
    out = {k: np.array([o[k] for o in outs]) for k in keys}
    out["response"] = out["response"].astype(np.int8)
    out["multipliers"] = np.array([o["multipliers"] for o in outs], dtype=complex).reshape(n, 3)
    final = np.full((n, eng.N_FINAL), np.nan)
    final[:, eng.FINAL_MAX_ABS_SLIDE_END_X] = [o["max_abs_slide_end_x"] for o in outs]
    ds = _batch_dataset(out, {"final": final, "status": np.array([o["status"] for o in outs])},
                        a_, om_, eta_)
    ds["elastic_family"] = ("point", np.array([o["family"] for o in outs], dtype=np.int8),
                            {"long_name": "periodic with no yield start: one orbit of a "
                                          "family, one per plastic offset z - u (1) or not (0)",
                             "flag_values": np.array([0, 1], dtype=np.int8),
                             "flag_meanings": "no yes", "units": "1"})
    orbit = np.array([o["orbit"] for o in outs]).reshape(n, 3)
    for j, k in enumerate(("orbit_x", "orbit_v", "orbit_z")):
        ds[k] = ("point", orbit[:, j], {"long_name": f"located orbit's {k[-1]} at forcing "
                                                     f"phase 0 (NaN: none)", "units": "1"})
    return ds
