"""The methods users would otherwise pick, implemented properly, for the trade study.

* :func:`switch_ivp` -- the switch model with ``scipy.integrate.solve_ivp`` and
  terminal events (RK45, DOP853, LSODA): integrate a phase, stop at its event,
  decide stick/reversal with the modified Coulomb law, restart.
* :func:`moreau_jean` -- a numba-compiled Moreau-Jean / theta-method time stepper
  (theta = 1/2) with the friction as a relay solved exactly at each step (a 1-D
  complementarity problem with a closed-form solution), the scheme of
  non-smooth-dynamics libraries such as Siconos.
* :func:`smoothed_radau` -- friction regularised as ``-eta tanh(v_rel / eps)``
  and integrated with the implicit Radau IIA method.  A smooth law cannot hold the
  block with a force above ``eta`` (the static level 1 has no counterpart), so
  for ``eta < 1`` it models a different system; that shows up in the labels.

All return the same :class:`BaselineResult`: events (t, x, kind) recovered by the
method, states at requested times, and a cost (right-hand-side evaluations or
steps).  Time is dimensionless (tau) throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit  # noqa: E402

__all__ = ["BaselineResult", "switch_ivp", "moreau_jean", "smoothed_radau"]


@dataclass
class BaselineResult:
    method: str
    events_t: np.ndarray  #: event times
    events_x: np.ndarray  #: positions at the events
    events_kind: np.ndarray  #: 0 stick_start, 1 stick_end, 2 reversal
    sample_t: np.ndarray
    sample_x: np.ndarray
    sample_v: np.ndarray
    cost: int  #: RHS evaluations (solve_ivp) or time steps (Moreau-Jean)
    final_sticking: bool
    ok: bool = True
    message: str = ""


def _check(a, Om, eta, t_end):
    from stickslip.model.params import validate_model, validate_positive

    validate_model(a, Om, eta)
    validate_positive("t_end", t_end)


def switch_ivp(a, Om, eta, t_end, *, method="DOP853", rtol=1e-9, atol=None,
               sample_t=None, x0=0.0, v0=0.0, max_phases=200000):
    """Switch model with ``solve_ivp`` and terminal events.

    Sliding: ``y = (x, v)``, ``v' = -x - eta sig``, terminal event ``v_rel = 0``.
    Sticking: integrate ``y = (x, v)`` with ``x' = u``, ``v' = u'`` (what a user
    would write), terminal event ``|f_req| = 1``.

    Parameters
    ----------
    a, Om, eta, t_end : float
        The model's parameters and the horizon (tau).
    method, rtol, atol
        ``solve_ivp``'s method and tolerances (``atol`` default ``rtol * 1e-3``).
    sample_t : array_like, optional
        Times at which the state is sampled (from the dense output).
    x0, v0 : float
        Initial state.
    max_phases : int
        Bound on the phases integrated.

    Returns
    -------
    BaselineResult
        ``ok`` False, with the reason in ``message``, when ``solve_ivp`` fails or
        the phases chatter without advancing time.

    Raises
    ------
    ParameterError
        A parameter outside its range.
    """
    from scipy.integrate import solve_ivp

    _check(a, Om, eta, t_end)
    atol = rtol * 1e-3 if atol is None else atol
    sample_t = np.asarray([] if sample_t is None else sample_t, dtype=float)
    samples = np.full((sample_t.size, 2), np.nan)
    ev_t, ev_x, ev_k = [], [], []
    t, x, v = 0.0, float(x0), float(v0)
    w = v - a * Om
    sticking = (w == 0 and abs(x) <= 1)
    sig = math.copysign(1.0, w) if w != 0 else -math.copysign(1.0, x)
    cost = 0
    zeno = 0
    for _ in range(max_phases):
        if t >= t_end:
            break
        if zeno > 50:
            # The classic failure of the switch model: at a loose tolerance the event
            # that ends a phase is found again at the start of the next one, and the
            # integrator chatters between phases without advancing time.
            return _ivp_result(method, ev_t, ev_x, ev_k, sample_t, samples, cost, sticking,
                               f"chattering (Zeno) at t={t:.6g}: 50 events without "
                               "advancing time")
        todo = sample_t[(sample_t >= t) & (sample_t <= t_end)]
        rhs, ev = _phase_rhs(sticking, sig, a, Om, eta)
        sol = solve_ivp(rhs, (t, t_end), [x, v], method=method, rtol=rtol, atol=atol,
                        events=ev, dense_output=todo.size > 0)
        cost += sol.nfev
        if not sol.success:
            return _ivp_result(method, ev_t, ev_x, ev_k, sample_t, samples, cost, sticking,
                               sol.message)
        t_stop = sol.t_events[0][0] if sol.t_events[0].size else sol.t[-1]
        if todo.size:
            m = (sample_t >= t) & (sample_t <= t_stop)
            if m.any():
                samples[m] = sol.sol(sample_t[m]).T
        if not sol.t_events[0].size:  # no event: the phase ran to t_end
            break
        zeno = zeno + 1 if t_stop - t < 1e-9 else 0
        t = t_stop
        x, v = sol.y_events[0][0]
        v, sticking, sig, kind = _after_event(t, x, v, sticking, sig, a, Om, eta)
        ev_t.append(t)
        ev_x.append(x)
        ev_k.append(kind)
    return _ivp_result(method, ev_t, ev_x, ev_k, sample_t, samples, cost, sticking)


def _phase_rhs(sticking, sig, a, Om, eta):
    """``(rhs, event)`` of one phase for ``solve_ivp``, the event terminal."""
    if sticking:
        def rhs(tt, y):
            return [a * Om * math.cos(Om * tt), -a * Om**2 * math.sin(Om * tt)]

        def ev(tt, y):
            return abs(y[0] - a * Om**2 * math.sin(Om * tt)) - 1.0
    else:
        def rhs(tt, y):
            return [y[1], -y[0] - eta * sig]

        def ev(tt, y):
            return sig * (y[1] - a * Om * math.cos(Om * tt))
    ev.terminal = True
    ev.direction = 1 if sticking else -1
    return rhs, ev


def _after_event(t, x, v, sticking, sig, a, Om, eta):
    """The phase after the event at ``(t, x, v)``: ``(v, sticking, sig, kind)``.

    The modified Coulomb law: a stick ends into sliding against the required force;
    a slide ends in a stick if the force needed to hold is at most ``eta``, else in a
    reversal.
    """
    fr = x - a * Om**2 * math.sin(Om * t)
    if sticking:
        return v, False, -math.copysign(1.0, fr), 1
    v = a * Om * math.cos(Om * t)
    if abs(fr) <= eta:
        return v, True, sig, 0
    return v, False, -math.copysign(1.0, fr), 2


def _ivp_result(method, ev_t, ev_x, ev_k, sample_t, samples, cost, sticking, failure=None):
    """The :class:`BaselineResult` of :func:`switch_ivp`; ``failure``: why it stopped."""
    return BaselineResult(f"solve_ivp-{method}", np.array(ev_t), np.array(ev_x),
                          np.array(ev_k, dtype=int), sample_t, samples[:, 0], samples[:, 1],
                          cost, sticking, ok=failure is None,
                          message="" if failure is None else failure)


@njit(cache=True)
def _moreau_jean_kernel(a, Om, eta, h, n_steps, x0, v0, sample_idx, ev_buf):
    """theta = 1/2 Moreau-Jean steps with an exact relay; returns counts and state."""
    theta = 0.5
    x = x0
    v = v0
    t = 0.0
    w = v - a * Om
    sticking = w == 0.0 and abs(x) <= 1.0
    sig = 1.0 if w > 0 else -1.0
    denom = 1.0 + theta * theta * h * h
    n_ev = 0
    samples = np.empty((sample_idx.shape[0], 2))
    j = 0
    while j < sample_idx.shape[0] and sample_idx[j] == 0:
        samples[j, 0] = x
        samples[j, 1] = v
        j += 1
    for k in range(1, n_steps + 1):
        t1 = k * h
        ub = a * Om * math.cos(Om * t1)
        # free velocity: v1 (1 + th^2 h^2) = v - h x - th (1 - th) h^2 v + h r
        v_free = (v - h * x - theta * (1.0 - theta) * h * h * v) / denom
        wgt = h / denom
        # Relay solved exactly, with the modified Coulomb law at force level:
        #  - sticking continues while the force needed at the new state, f_req =
        #    x1 + x_B''(t1), stays within the static bound 1;
        #  - sliding turns into sticking when the impulse needed to zero v_rel this
        #    step is admissible *and* the force needed to hold it is at most eta;
        #    an admissible impulse with |f_req| > eta is a reversal inside the step.
        r_need = -(v_free - ub) / wgt
        x_stick = x + h * ((1.0 - theta) * v + theta * ub)
        f_hold = x_stick - a * Om * Om * math.sin(Om * t1)
        if sticking:
            new_stick = abs(f_hold) <= 1.0
        else:
            new_stick = abs(r_need) <= eta and abs(f_hold) <= eta
        if new_stick:
            v1 = ub
        elif abs(r_need) <= eta or sticking:
            # leaving the support (or reversing): kinetic friction opposing the
            # new relative motion, whose direction is -sgn(f_req)
            s_new = -1.0 if f_hold > 0 else 1.0
            v1 = v_free - wgt * eta * s_new
        else:
            r = eta if r_need > 0 else -eta  # saturated: kinetic friction
            v1 = v_free + wgt * r
        x1 = x + h * ((1.0 - theta) * v + theta * v1)
        new_sig = 1.0 if v1 - ub > 0 else -1.0
        if n_ev < ev_buf.shape[0]:
            if new_stick and not sticking:
                ev_buf[n_ev, 0] = t1
                ev_buf[n_ev, 1] = x1
                ev_buf[n_ev, 2] = 0
                n_ev += 1
            elif sticking and not new_stick:
                ev_buf[n_ev, 0] = t1 - h
                ev_buf[n_ev, 1] = x
                ev_buf[n_ev, 2] = 1
                n_ev += 1
            elif not sticking and not new_stick and new_sig != sig:
                # reversal: locate v_rel = 0 by linear interpolation inside the step
                w0 = v - a * Om * math.cos(Om * t)
                w1 = v1 - ub
                f = w0 / (w0 - w1) if w0 != w1 else 0.5
                ev_buf[n_ev, 0] = t + f * h
                ev_buf[n_ev, 1] = x + f * (x1 - x)
                ev_buf[n_ev, 2] = 2
                n_ev += 1
        sticking = new_stick
        if not new_stick:
            sig = new_sig
        x = x1
        v = v1
        t = t1
        while j < sample_idx.shape[0] and sample_idx[j] == k:
            samples[j, 0] = x
            samples[j, 1] = v
            j += 1
    return n_ev, samples, sticking


def moreau_jean(a, Om, eta, t_end, *, h, sample_t=None, x0=0.0, v0=0.0, max_events=10**6):
    """Moreau-Jean time stepping with step ``h``; samples at the nearest step."""
    _check(a, Om, eta, t_end)
    n_steps = int(math.ceil(t_end / h))
    if n_steps > 5 * 10**8:
        raise ValueError(f"h={h} needs {n_steps} steps; the limit is 5e8")
    sample_t = np.asarray([] if sample_t is None else sample_t, dtype=float)
    idx = np.rint(sample_t / h).astype(np.int64)
    order = np.argsort(idx, kind="stable")
    ev = np.zeros((max_events, 3))
    n_ev, samples, sticking = _moreau_jean_kernel(float(a), float(Om), float(eta), float(h),
                                                  n_steps, float(x0), float(v0), idx[order],
                                                  ev)
    out = np.empty_like(samples)
    out[order] = samples
    return BaselineResult("moreau-jean", ev[:n_ev, 0], ev[:n_ev, 1],
                          ev[:n_ev, 2].astype(int), sample_t, out[:, 0], out[:, 1], n_steps,
                          bool(sticking))


def smoothed_radau(a, Om, eta, t_end, *, eps, rtol=1e-8, sample_t=None, x0=0.0, v0=0.0):
    """``x'' + x = -eta tanh(v_rel / eps)`` with Radau IIA; events from v_rel sign changes.

    'Sticking' is read as ``|v_rel| < 10 eps`` (the regularised law has no true stick).
    """
    from scipy.integrate import solve_ivp

    _check(a, Om, eta, t_end)
    sample_t = np.asarray([] if sample_t is None else sample_t, dtype=float)

    def rhs(t, y):
        vr = y[1] - a * Om * math.cos(Om * t)
        return [y[1], -y[0] - eta * math.tanh(vr / eps)]

    def jac(t, y):
        vr = y[1] - a * Om * math.cos(Om * t)
        c = math.cosh(min(abs(vr / eps), 350.0))
        return [[0.0, 1.0], [-1.0, -eta / (eps * c * c)]]

    def vrel(t, y):
        return y[1] - a * Om * math.cos(Om * t)

    grid = np.union1d(sample_t, np.linspace(0, t_end, max(2, int(t_end / 0.01) + 1)))
    sol = solve_ivp(rhs, (0.0, t_end), [x0, v0], method="Radau", rtol=rtol,
                    atol=rtol * 1e-3, jac=jac, events=vrel, t_eval=grid)
    if not sol.success:
        return BaselineResult("smoothed-radau", np.array([]), np.array([]),
                              np.array([], dtype=int), sample_t,
                              np.full(sample_t.size, np.nan), np.full(sample_t.size, np.nan),
                              sol.nfev, False, False, sol.message)
    tt = sol.t
    vr = sol.y[1] - a * Om * np.cos(Om * tt)
    stuck = np.abs(vr) < 10 * eps
    ev_t, ev_x, ev_k = [], [], []
    for i in range(1, tt.size):
        if stuck[i] and not stuck[i - 1]:
            ev_t.append(tt[i])
            ev_x.append(sol.y[0, i])
            ev_k.append(0)
        elif stuck[i - 1] and not stuck[i]:
            ev_t.append(tt[i - 1])
            ev_x.append(sol.y[0, i - 1])
            ev_k.append(1)
    for te, ye in zip(sol.t_events[0], sol.y_events[0]):
        k = np.searchsorted(tt, te)
        if not (stuck[min(k, tt.size - 1)] or stuck[max(k - 1, 0)]):
            ev_t.append(te)
            ev_x.append(ye[0])
            ev_k.append(2)
    order = np.argsort(ev_t)
    pos = np.searchsorted(tt, sample_t)
    pos = np.clip(pos, 0, tt.size - 1)
    return BaselineResult("smoothed-radau", np.asarray(ev_t)[order], np.asarray(ev_x)[order],
                          np.asarray(ev_k, dtype=int)[order], sample_t, sol.y[0, pos],
                          sol.y[1, pos], sol.nfev, bool(stuck[-1]))
