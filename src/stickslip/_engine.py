"""Event-driven driver: chains the exact phases and writes only what is asked.

Time is carried as (whole forcing periods ``k``, reduced phase ``theta``) and
each phase works in its own local time, so a run of 10**6 forcing periods keeps
event times and states as accurate as the first period.

Every output goes into a caller-preallocated buffer; a buffer of length 0
means "not requested" and costs nothing but a comparison.
"""

import math

import numpy as np
from numba import njit, prange

from ._phases import (
    SLIDE_BUDGET,
    SLIDE_DEGENERATE,
    SLIDE_HORIZON,
    SLIDE_TOUCH,
    TWO_PI,
    slide_end_time,
    slide_state,
    stick_end_phase,
    wrap_phase,
)

# Event codes (exported as stickslip.EVENT_KINDS).
EV_STICK_START = 0
EV_STICK_END = 1
EV_REVERSAL = 2

# Run status codes (exported as stickslip.RUN_STATUS).
RUN_OK = 0  # reached the horizon
RUN_STUCK_FOREVER = 1  # reached the horizon in a sticking phase that never ends
RUN_EVENT_BUDGET = 2  # stopped: more events than max_events
RUN_ROOT_BUDGET = 3  # stopped: a sliding phase exhausted its safe-step budget
RUN_DEGENERATE = 4  # stopped: v_rel = 0 identically (a = 0 and the block at rest off the diamond)
RUN_BAD_INPUT = 5  # stopped before starting: parameters outside the model

PHASE_STICK = 0
PHASE_SLIDE = 1

# Fields of the final-state buffer.
(FINAL_T, FINAL_X, FINAL_V, FINAL_PHASE, FINAL_SIGN, FINAL_EVENTS, FINAL_EVALS,
 FINAL_LAST_SLIDE_END_X, FINAL_LAST_SLIDE_END_CODE, FINAL_MAX_ABS_SLIDE_END_X) = range(10)
N_FINAL = 10


@njit(cache=True)
def _phase_flow(phase, s, J):
    """Apply the fundamental matrix of a phase over local time ``s`` to J (in place).

    Sliding: x'' + x = const, so (dx, dv) rotates: [[cos s, sin s], [-sin s, cos s]].
    Sticking: dv = 0 (collapsed at the start) and dx is constant: [[1, s], [0, 1]].
    """
    if phase == PHASE_SLIDE:
        c = math.cos(s)
        sn = math.sin(s)
        for j in range(2):
            p = J[0, j]
            q = J[1, j]
            J[0, j] = c * p + sn * q
            J[1, j] = -sn * p + c * q
    else:
        for j in range(2):
            J[0, j] = J[0, j] + s * J[1, j]


@njit(cache=True)
def _sample_phase(phase, k0, th0, s_len, x0, v0, sig, lam, a, om, eta, is_last,
                  st_phase, st_k_first, st_buf, n_st, tau0, dense_t, dense_buf, i_dense,
                  jac_buf, J, s_anchor, cnt_buf, cnt):
    """Write stroboscopic and dense samples that fall inside one phase.

    The phase starts at forcing period ``k0``, phase ``th0`` (absolute time
    ``tau0``) and lasts ``s_len``.  Samples at its start belong to it; samples
    at its end belong to the next phase, except for the last phase, which
    also owns its end point.  With tangent output requested, ``J`` (the
    tangent map since the previous sample, advanced to local time
    ``s_anchor``) is stored at each sample and restarted from the identity.
    Returns the new sample counts and ``s_anchor``.
    """
    want_jac = jac_buf.shape[0] > 0
    # The last phase owns the horizon; a sample requested exactly at t_end can
    # land a rounding error past it (tau0 + s_len and t_end come by different
    # roundings), so it gets a few ulps of slack.
    slack = 8.0 * 2.220446049250313e-16 * (abs(tau0) + s_len) if is_last else 0.0
    if st_buf.shape[0] > n_st:
        n = k0 if st_phase >= th0 else k0 + 1
        if n < st_k_first:
            n = st_k_first
        while n_st < st_buf.shape[0]:
            s = ((n - k0) * TWO_PI + st_phase - th0) / om
            if s > s_len + slack or (s == s_len and not is_last):
                break
            if s > s_len:
                s = s_len
            if phase == PHASE_STICK:
                st_buf[n_st, 0] = a * math.sin(st_phase) + lam
                st_buf[n_st, 1] = a * om * math.cos(st_phase)
            else:
                xs, vs = slide_state(s, sig, x0, v0, eta)
                st_buf[n_st, 0] = xs
                st_buf[n_st, 1] = vs
            if want_jac:
                _phase_flow(phase, s - s_anchor, J)
                s_anchor = s
                for i in range(2):
                    for j in range(2):
                        jac_buf[n_st, i, j] = J[i, j]
                # restart from the identity on the phase's state space: while
                # sticking, v is slaved to the support, so only dx survives.
                J[0, 0] = 1.0
                J[0, 1] = 0.0
                J[1, 0] = 0.0
                J[1, 1] = 1.0 if phase == PHASE_SLIDE else 0.0
            if cnt_buf.shape[0] > 0:
                for i in range(3):
                    cnt_buf[n_st, i] = cnt[i]
                    cnt[i] = 0.0
            n_st += 1
            n += 1
    nd = dense_t.shape[0]
    while i_dense < nd:
        s = dense_t[i_dense] - tau0
        if s > s_len + slack or (s == s_len and not is_last):
            break
        if s > s_len:
            s = s_len
        if s < 0.0:
            s = 0.0  # rounding of tau0 for a sample on a phase boundary
        if phase == PHASE_STICK:
            th = th0 + om * s
            dense_buf[i_dense, 0] = a * math.sin(th) + lam
            dense_buf[i_dense, 1] = a * om * math.cos(th)
            dense_buf[i_dense, 2] = 1.0
        else:
            xs, vs = slide_state(s, sig, x0, v0, eta)
            dense_buf[i_dense, 0] = xs
            dense_buf[i_dense, 1] = vs
            dense_buf[i_dense, 2] = 0.0
        i_dense += 1
    return n_st, i_dense, s_anchor


@njit(cache=True)
def run_point(a, om, eta, x0, v0, th_start, sig_start, k_end, th_end, k_rec, th_rec,
              root_tol, max_events, ev_buf, se_buf, st_phase, st_buf, dense_t, dense_buf,
              final_buf, jac_buf, cnt_buf):
    """Simulate one parameter point from tau = 0 to the horizon.

    Parameters
    ----------
    a, om, eta : float
        Dimensionless amplitude, frequency ratio, kinetic/static ratio.
    x0, v0 : float
        Initial state at tau = 0.
    th_start : float
        Forcing phase at tau = 0, in [0, 2 pi) (the base is ``a sin(Omega tau + th_start)``).
    sig_start : float
        0 for the default start rule (stick iff v_rel = 0 and |f_req| <= 1);
        +1/-1 to start sliding in that direction when v_rel(0) = 0, as a
        state reached at the end of a sliding phase would.
    k_end, th_end : int, float
        Horizon as whole forcing periods plus a phase in [0, 2 pi), counted
        from forcing phase 0 (so ``k = 0, th = th_start`` is tau = 0).
    k_rec, th_rec : int, float
        Start of the recording window, same representation.  Events, slide
        ends and stroboscopic samples before it are not stored.
    root_tol : float
        Tolerance of sliding end times (phase-local time).
    max_events : int
        Event budget; the run stops with RUN_EVENT_BUDGET past it.
    ev_buf : (n, 4) float64
        Events (t, x, v, code) in the window; length 0 when not requested.
    se_buf : (m, 3) float64
        Slide ends (t, x, code) in the window; length 0 when not requested.
    st_phase : float
        Forcing phase of the stroboscopic section, in [0, 2 pi).
    st_buf : (p, 2) float64
        Stroboscopic samples (x, v), at most p of them, from the window start.
    dense_t : (q,) float64
        Sorted sample times (absolute tau); length 0 when not requested.
    dense_buf : (q, 3) float64
        (x, v, sticking) at ``dense_t``.
    jac_buf : (p, 2, 2) float64
        Tangent map (d(x, v) at sample i) / (d(x, v) at sample i - 1) of the
        stroboscopic map, through the phases' fundamental matrices and the
        events' saltation matrices; entry 0 maps from tau = 0 (or from the
        first event in the window) and is not a period map.  Length 0 when
        not requested.
    cnt_buf : (p, 3) float64
        Per recorded period (ending at sample i): stick starts, reversals and
        time spent sticking.  Length 0 when not requested.
    final_buf : (10,) float64
        Final t, x, v, phase, sliding sign, number of events, v_rel
        evaluations, x and code of the last slide end (NaN, -1 if none), and
        the largest |x| at a slide end inside the window (NaN if none).

    Returns
    -------
    status : int
        One of the RUN_* codes.
    n_ev, n_se, n_st, n_dense : int
        Entries written into each buffer (``n_ev`` and ``n_se`` count all
        events in the window even past the buffer's length, so a caller can
        tell truncation from completion).
    """
    alpha = a * (1.0 - om * om)
    a_om = a * om
    a_om2 = a_om * om
    n_ev = 0
    n_se = 0
    n_st = 0
    i_dense = 0
    n_events = 0
    n_evals = 0
    # first stroboscopic period at or after the window start
    st_k_first = k_rec if st_phase >= th_rec else k_rec + 1
    last_se_x = math.nan
    last_se_code = -1.0
    max_abs_se = math.nan
    want_jac = jac_buf.shape[0] > 0
    J = np.eye(2)
    cnt = np.zeros(3)

    k = 0
    th = th_start
    x = x0
    v = v0
    # initial phase from v_rel(0) and f_req(0) = x0 - a om^2 sin(th_start)
    w = v0 - a_om * math.cos(th_start)
    f0 = x0 - a_om2 * math.sin(th_start)
    sig = 0.0
    phase = PHASE_SLIDE
    if w == 0.0 and sig_start != 0.0:
        sig = sig_start
    elif w == 0.0 and abs(f0) <= 1.0:
        dth, b = stick_end_phase(th_start, x0 - a * math.sin(th_start), alpha)
        if dth == 0.0:
            sig = -b  # on |f_req| = 1 moving outward: sliding starts at once
        else:
            phase = PHASE_STICK
    elif w == 0.0:
        sig = -1.0 if f0 > 0.0 else 1.0
    else:
        sig = 1.0 if w > 0.0 else -1.0

    status = RUN_OK
    s_anchor = 0.0
    sig_old = 0.0
    while True:
        s_anchor = 0.0
        tau0 = ((k * TWO_PI - th_start) + th) / om
        s_max = ((k_end - k) * TWO_PI + (th_end - th)) / om
        if s_max < 0.0:
            s_max = 0.0
        if phase == PHASE_STICK:
            lam = x - a * math.sin(th)
            dth, b = stick_end_phase(th, lam, alpha)
            s_len = dth / om
            if not (s_len < s_max):
                n_st, i_dense, s_anchor = _sample_phase(
                    phase, k, th, s_max, x, v, sig, lam, a, om, eta, True,
                    st_phase, st_k_first, st_buf, n_st, tau0, dense_t, dense_buf,
                    i_dense, jac_buf, J, 0.0, cnt_buf, cnt)
                if dth == math.inf:
                    status = RUN_STUCK_FOREVER
                th_f = th + om * s_max
                x = a * math.sin(th_f) + lam
                v = a_om * math.cos(th_f)
                final_buf[FINAL_T] = tau0 + s_max
                break
            n_st, i_dense, s_anchor = _sample_phase(
                    phase, k, th, s_len, x, v, sig, lam, a, om, eta, False,
                    st_phase, st_k_first, st_buf, n_st, tau0, dense_t, dense_buf,
                    i_dense, jac_buf, J, 0.0, cnt_buf, cnt)
            cnt[2] += s_len
            dk, th = wrap_phase(th + dth)
            k += dk
            x = a * math.sin(th) + lam
            v = a_om * math.cos(th)
            sig = -b
            phase = PHASE_SLIDE
            code = EV_STICK_END
            if want_jac:
                _phase_flow(PHASE_STICK, s_len - s_anchor, J)
                # saltation at |f_req| = 1: dv += -b (1 - eta) / (alpha Om cos th) * dx
                rate = alpha * om * math.cos(th)
                if rate != 0.0:
                    kfac = -b * (1.0 - eta) / rate
                    J[1, 0] += kfac * J[0, 0]
                    J[1, 1] += kfac * J[0, 1]
        else:
            s_end, st, ne = slide_end_time(th, x, v, sig, a, om, eta, s_max, root_tol)
            n_evals += ne
            if st == SLIDE_HORIZON:
                n_st, i_dense, s_anchor = _sample_phase(
                    phase, k, th, s_max, x, v, sig, 0.0, a, om, eta, True,
                    st_phase, st_k_first, st_buf, n_st, tau0, dense_t, dense_buf,
                    i_dense, jac_buf, J, 0.0, cnt_buf, cnt)
                x, v = slide_state(s_max, sig, x, v, eta)
                final_buf[FINAL_T] = tau0 + s_max
                break
            if st == SLIDE_BUDGET or st == SLIDE_DEGENERATE:
                status = RUN_ROOT_BUDGET if st == SLIDE_BUDGET else RUN_DEGENERATE
                final_buf[FINAL_T] = tau0
                break
            n_st, i_dense, s_anchor = _sample_phase(
                    phase, k, th, s_end, x, v, sig, 0.0, a, om, eta, False,
                    st_phase, st_k_first, st_buf, n_st, tau0, dense_t, dense_buf,
                    i_dense, jac_buf, J, 0.0, cnt_buf, cnt)
            x, v = slide_state(s_end, sig, x, v, eta)
            if want_jac:
                _phase_flow(PHASE_SLIDE, s_end - s_anchor, J)
            dk, th = wrap_phase(th + om * s_end)
            k += dk
            # The event *is* v_rel = 0: put v on the support's velocity (the
            # difference is below root_tol * |v_rel'|).
            v = a_om * math.cos(th)
            f_req = x - a_om2 * math.sin(th)
            if st == SLIDE_TOUCH or abs(f_req) <= eta:
                lam = x - a * math.sin(th)
                dth, b = stick_end_phase(th, lam, alpha)
                if dth == 0.0:
                    # eta = 1 with f_req on +-1 moving outward: no sticking.
                    sig_old = sig
                    sig = -b
                    code = EV_REVERSAL
                else:
                    phase = PHASE_STICK
                    code = EV_STICK_START
                    if want_jac:
                        # sliding -> sticking collapses the velocity perturbation
                        J[1, 0] = 0.0
                        J[1, 1] = 0.0
                    sig = 0.0
            else:
                sig_old = sig
                sig = -1.0 if f_req > 0.0 else 1.0
                code = EV_REVERSAL
            if code == EV_REVERSAL and want_jac:
                # saltation diag(1, z''+ / z''-) with z'' = -eta sig - f_req
                zm = -eta * sig_old - f_req
                zp = -eta * sig - f_req
                if zm != 0.0:
                    J[1, 0] *= zp / zm
                    J[1, 1] *= zp / zm
            if code == EV_STICK_START:
                cnt[0] += 1.0
            elif code == EV_REVERSAL:
                cnt[1] += 1.0
        # ---- an event happened at (k, th) with state (x, v) ----
        n_events += 1
        if code != EV_STICK_END:
            last_se_x = x
            last_se_code = code
        if k > k_rec or (k == k_rec and th >= th_rec):
            t_ev = ((k * TWO_PI - th_start) + th) / om
            if n_ev < ev_buf.shape[0]:
                ev_buf[n_ev, 0] = t_ev
                ev_buf[n_ev, 1] = x
                ev_buf[n_ev, 2] = v
                ev_buf[n_ev, 3] = code
            if ev_buf.shape[0] > 0:
                n_ev += 1
            if code != EV_STICK_END and not (abs(x) <= max_abs_se):
                max_abs_se = abs(x)
            if code != EV_STICK_END and se_buf.shape[0] > 0:
                if n_se < se_buf.shape[0]:
                    se_buf[n_se, 0] = t_ev
                    se_buf[n_se, 1] = x
                    se_buf[n_se, 2] = code
                n_se += 1
        if n_events >= max_events:
            status = RUN_EVENT_BUDGET
            final_buf[FINAL_T] = ((k * TWO_PI - th_start) + th) / om
            break
    final_buf[FINAL_X] = x
    final_buf[FINAL_V] = v
    final_buf[FINAL_PHASE] = phase
    final_buf[FINAL_SIGN] = sig
    final_buf[FINAL_EVENTS] = n_events
    final_buf[FINAL_EVALS] = n_evals
    final_buf[FINAL_LAST_SLIDE_END_X] = last_se_x
    final_buf[FINAL_LAST_SLIDE_END_CODE] = last_se_code
    final_buf[FINAL_MAX_ABS_SLIDE_END_X] = max_abs_se
    return status, n_ev, n_se, n_st, i_dense


@njit(cache=True, parallel=True)
def run_batch(a, om, eta, x0, v0, k_end, th_end, k_rec, th_rec, root_tol, max_events,
              se_buf, n_se_out, st_phase, st_buf, final_buf, status_out, jac_buf, cnt_buf):
    """Run many parameter points in parallel (one point per ``prange`` item).

    Slide ends go into ``se_buf[i]`` (``(n, m, 3)``, length 0 along ``m``
    when not requested), stroboscopic samples into ``st_buf[i]`` (``(n, p, 2)``),
    the final state into ``final_buf[i]``.  Each point writes only its own
    rows, so the result does not depend on the number of threads.
    """
    n = a.shape[0]
    empty_ev = np.empty((0, 4))
    empty_t = np.empty(0)
    empty_d = np.empty((0, 3))
    for i in prange(n):
        st, n_ev, n_se, n_st, n_d = run_point(
            a[i], om[i], eta[i], x0[i], v0[i], 0.0, 0.0, k_end, th_end, k_rec, th_rec, root_tol,
            max_events, empty_ev, se_buf[i], st_phase, st_buf[i], empty_t, empty_d,
            final_buf[i], jac_buf[i], cnt_buf[i])
        n_se_out[i] = n_se
        status_out[i] = st
