"""Slow, independent reference for stickslip.records: a switch model in physical units.

``scipy.integrate.solve_ivp`` (DOP853, tight tolerances) restarted at every sample of
the record (the ground acceleration is linear between samples, then zero; a zero
sample is appended after the last one), with event functions for the end of sliding
(relative velocity 0) and the end of sticking (|required friction| = mu_s g).  It
shares nothing with the package's kernel: no dimensionless scaling, no closed forms,
no root search of its own.  The belt integrates the ground's velocity and
displacement as part of the state.

Modified Coulomb law: sticking starts where the relative velocity reaches zero iff the
required friction force is at most the kinetic one (mu g per unit mass); it ends when
the required force reaches the static one (mu_s g).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665
RTOL = 1e-12
LEAVE = 1e-7  # s: the event-free first step after an event (see the sliding branch)
SAMPLES_PER_PIECE = 16  # dense samples of the absolute acceleration per sliding piece


def reference_response(acc, dt, period, mu, mu_static=None, zeta=0.0,
                       configuration="isolator", max_post_time=600.0):
    """Events and peaks of the response to samples ``acc`` (m/s^2) at step ``dt`` (s).

    Returns a dict: ``events`` (list of (t, u, kind)), ``peak`` (max |u| m),
    ``residual`` (u at rest, m), ``rest_time`` (s), counts per kind, and
    ``peak_total_acceleration`` (m/s^2), the largest |x''| over 17 dense samples of each
    sliding piece and the ends of each sticking piece (a lower bound of the true peak).
    """
    mu_s = mu if mu_static is None else mu_static
    om = 2 * math.pi / period
    c = 2 * zeta * om
    k = om * om
    fk = mu * G
    fs = mu_s * G
    a = np.concatenate((np.asarray(acc, float), [0.0]))
    n_int = a.size - 1
    scale = max(np.max(np.abs(a)), fs) / k  # a length scale for atol
    atol = 1e-13 * scale
    belt = configuration == "belt"

    def ag_fn(kk):
        if kk >= n_int:
            return lambda t: 0.0
        t0 = kk * dt
        a0 = a[kk]
        s1 = (a[kk + 1] - a[kk]) / dt
        return lambda t: a0 + s1 * (t - t0)

    # state: isolator [u, u']; belt [x, x', xg, vg]
    y = np.zeros(4 if belt else 2)
    t = 0.0
    events = []

    def rel(yv):
        return (yv[0] - yv[2], yv[1] - yv[3]) if belt else (yv[0], yv[1])

    def f_req(yv, ag):
        # friction force per unit mass needed to keep the mass on the surface
        if belt:
            xg, vg = yv[2], yv[3]
            lam = yv[0] - xg
            return ag + c * vg + k * (xg + lam)
        return ag + k * yv[0]

    ag0 = a[0]
    fr = f_req(y, ag0)
    sticking = abs(fr) <= fs
    sig = 0.0 if sticking else (-1.0 if fr > 0 else 1.0)
    lam = 0.0
    leaving = not sticking
    kk = 0
    t_end_rec = n_int * dt
    rest_time = None
    stopped = False
    peak_acc = 0.0
    while True:
        post = kk >= n_int
        agf = ag_fn(kk)
        t_hi = (kk + 1) * dt if not post else t + 10.0
        if post and t > t_end_rec + max_post_time:
            raise RuntimeError("reference: no rest within max_post_time")
        if kk == n_int and belt and not stopped:
            stopped = True
            y[3] = 0.0  # the ground stops with the record
            if sticking and abs(y[1]) > 0.0:
                sticking = False
                sig = 1.0 if y[1] > 0 else -1.0
                events.append((t, y[0] - y[2], "stick_end"))
            elif not sticking and y[1] != 0.0:
                sig = 1.0 if y[1] > 0 else -1.0  # the relative velocity is now x'

        if post and sticking:
            rest_time = t
            break
        if sticking:
            # only the ground moves (belt); the mass rides on it
            def rhs_stick(tt, yv, agf=agf):
                if belt:
                    return [yv[3], agf(tt), yv[3], agf(tt)]
                return [0.0, 0.0]

            def e_up(tt, yv, agf=agf):
                return fs - f_req(yv if belt else np.array([lam, 0.0]), agf(tt))

            def e_dn(tt, yv, agf=agf):
                return fs + f_req(yv if belt else np.array([lam, 0.0]), agf(tt))

            for e in (e_up, e_dn):
                e.terminal = True
                e.direction = -1
            sol = solve_ivp(rhs_stick, (t, t_hi), y, method="DOP853", rtol=RTOL, atol=atol,
                            events=(e_up, e_dn))
            # riding on the ground: the mass's acceleration is a_g (linear in the piece)
            peak_acc = max(peak_acc, abs(agf(t)), abs(agf(sol.t[-1])))
            if sol.status == 1:
                which = 0 if sol.t_events[0].size else 1
                te = sol.t_events[which][0]
                y = sol.y_events[which][0].copy()
                b = 1.0 if which == 0 else -1.0
                t = te
                sticking = False
                sig = -b
                leaving = True
                events.append((t, rel(y)[0], "stick_end"))
                continue
            y = sol.y[:, -1].copy()
            t = t_hi
            if not post:
                kk += 1
            continue

        def rhs_slide(tt, yv, agf=agf, s=sig):
            if belt:
                x, v, xg, vg = yv
                return [v, -c * v - k * x - s * fk, vg, agf(tt)]
            u, v = yv
            return [v, -agf(tt) - c * v - k * u - s * fk]

        def e_vrel(tt, yv):
            return rel(yv)[1]

        e_vrel.terminal = True
        e_vrel.direction = -sig
        if leaving and t + LEAVE < t_hi:
            # leave v_rel = 0 by a tiny event-free step: solve_ivp's root finder may
            # return the starting point itself when the next zero lies in its first step
            y = solve_ivp(rhs_slide, (t, t + LEAVE), y, method="DOP853", rtol=RTOL,
                          atol=atol).y[:, -1].copy()
            t = t + LEAVE
        leaving = False
        sol = solve_ivp(rhs_slide, (t, t_hi), y, method="DOP853", rtol=RTOL, atol=atol,
                        events=e_vrel, dense_output=True)
        # absolute acceleration sampled on the piece (SAMPLES_PER_PIECE + 1 points)
        tt_s = np.linspace(sol.t[0], sol.t[-1], SAMPLES_PER_PIECE + 1)
        ys = sol.sol(tt_s)
        if belt:
            acc_s = -c * ys[1] - k * ys[0] - sig * fk
        else:
            acc_s = -c * ys[1] - k * ys[0] - sig * fk  # u'' + a_g
        peak_acc = max(peak_acc, float(np.max(np.abs(acc_s))))
        if sol.status == 1:
            t = sol.t_events[0][0]
            y = sol.y_events[0][0].copy()
            if belt:
                y[1] = y[3]
            else:
                y[1] = 0.0
            fr = f_req(y, agf(t))
            if abs(fr) <= fk:
                sticking = True
                lam = rel(y)[0]
                events.append((t, lam, "stick_start"))
                if post:
                    rest_time = t
                    break
            else:
                sig = -1.0 if fr > 0 else 1.0
                leaving = True
                events.append((t, rel(y)[0], "reversal"))
            continue
        y = sol.y[:, -1].copy()
        t = t_hi
        if not post:
            kk += 1
    u_ev = np.array([e[1] for e in events]) if events else np.zeros(1)
    kinds = [e[2] for e in events]
    return {
        "events": events,
        "peak": float(np.max(np.abs(u_ev))) if events else 0.0,
        "residual": float(rel(y)[0]) if not sticking else float(lam if not belt
                                                                  else y[0] - y[2]),
        "rest_time": rest_time,
        "peak_total_acceleration": peak_acc,  # sampled: a lower bound of the true max
        "n_stick_start": kinds.count("stick_start"),
        "n_stick_end": kinds.count("stick_end"),
        "n_reversal": kinds.count("reversal"),
    }


def synthetic_record(n=1500, dt=0.01, seed=3, pga=3.0):
    """A band-limited random acceleration with an envelope (not a real record), in m/s2."""
    from stickslip.records import Record

    rng = np.random.default_rng(seed)
    t = dt * np.arange(n)
    w = rng.standard_normal(n)
    kern = np.exp(-0.5 * (np.arange(-30, 31) / 8.0) ** 2)
    a = np.convolve(w, kern / kern.sum(), mode="same")
    a *= (t / t[-1]) ** 1.5 * np.exp(-6 * t / t[-1]) * 40
    return Record.from_array(a / np.max(np.abs(a)) * pga, dt, name="synthetic")
