"""Event-driven driver of the extended model (dashpot + moving spring support), numba.

The same contract as ``_engine.run_point`` / ``run_batch`` (buffers, event and
status codes, time as whole forcing periods + phase), with four more parameters:
``zeta`` (dashpot), ``a_A``, ``om_A``, ``phi_A`` (the spring support
``x_A = a_A sin(om_A tau + phi_A)``).  Imported only when a call asks for the
extended model, so today's kernels never pay for it.

The phase of A, ``psi``, is carried reduced to [0, 2 pi) and advanced by each
phase's local duration; when ``om_A == om`` it is ``theta + (phi_A - phase0)``
exactly and everything has one frequency.
"""

import math

import numpy as np
from .cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit, prange  # noqa: E402

from . import damped_phases as dp  # noqa: E402
from .engine import (  # noqa: E402
    EV_REVERSAL,
    EV_STICK_END,
    EV_STICK_START,
    FINAL_EVALS,
    FINAL_EVENTS,
    FINAL_LAST_SLIDE_END_CODE,
    FINAL_LAST_SLIDE_END_X,
    FINAL_MAX_ABS_SLIDE_END_X,
    FINAL_PHASE,
    FINAL_SIGN,
    FINAL_T,
    FINAL_V,
    FINAL_X,
    PHASE_SLIDE,
    PHASE_STICK,
    RUN_DEGENERATE,
    RUN_EVENT_BUDGET,
    RUN_OK,
    RUN_STUCK_FOREVER,
)
from .phases import TWO_PI, stick_end_phase, wrap_phase  # noqa: E402

# Layout of the model array built by make_model.
(MD_A, MD_OM, MD_ETA, MD_ZETA, MD_AA, MD_OMA, MD_PR, MD_PI, MD_Q, MD_RT, MD_K3, MD_K4,
 MD_SAME, MD_DPHI, MD_PS, MD_QS, MD_TWO, MD_ALPHA) = range(18)
N_MD = 18

# Outcomes of _stick_end.
ST_FOUND = 0
ST_HORIZON = 1
ST_CONTINUE = 2
ST_DEGENERATE = 3
# Windows of one two-frequency sticking search (each half the shorter forcing period);
# past them the driver continues the same phase, counting against max_events.
MAX_STICK_WINDOWS = 4096


@njit(cache=True)
def make_model(a, om, eta, zeta, a_A, om_A, phase0, phi_A):
    """Constants of one parameter point (see the MD_* layout)."""
    md = np.zeros(N_MD)
    md[MD_A] = a
    md[MD_OM] = om
    md[MD_ETA] = eta
    md[MD_ZETA] = zeta
    md[MD_AA] = a_A
    md[MD_OMA] = om_A
    # forced response to the spring support: P = a_A (1 + 2i zeta om_A) / D,
    # D = 1 - om_A^2 + 2i zeta om_A (1 - om_A^2 as a product: exact near 1)
    dr = (1.0 - om_A) * (1.0 + om_A)
    di = 2.0 * zeta * om_A
    nr = a_A
    ni = a_A * di
    den = dr * dr + di * di
    if a_A != 0.0:
        md[MD_PR] = (nr * dr + ni * di) / den
        md[MD_PI] = (ni * dr - nr * di) / den
    q = (1.0 - zeta) * (1.0 + zeta)
    md[MD_Q] = q
    md[MD_RT] = math.sqrt(abs(q))
    k3, k4 = dp.deriv_coeffs(zeta)
    md[MD_K3] = k3
    md[MD_K4] = k4
    same = om_A == om
    md[MD_SAME] = 1.0 if same else 0.0
    dphi = phi_A - phase0
    md[MD_DPHI] = dphi
    alpha = a * (1.0 - om * om)
    md[MD_ALPHA] = alpha
    # f_req while sticking = P_s sin(theta) + Q_s cos(theta) + lam (one frequency)
    ps_ = alpha
    qs_ = 2.0 * zeta * a * om
    if same and a_A != 0.0:
        cd = math.cos(dphi)
        sd = math.sin(dphi)
        ps_ += -a_A * cd + 2.0 * zeta * a_A * om * sd
        qs_ += -a_A * sd - 2.0 * zeta * a_A * om * cd
    md[MD_PS] = ps_
    md[MD_QS] = qs_
    md[MD_TWO] = 1.0 if (a_A != 0.0 and not same) else 0.0
    return md


@njit(cache=True)
def _psi(md, th, ps):
    """Phase of A at forcing phase th (ps is the carried one when frequencies differ)."""
    if md[MD_SAME] != 0.0:
        return th + md[MD_DPHI]
    return ps


@njit(cache=True)
def slide_xv(s, md, ps0, cst, y0, y1):
    """State s into a sliding phase: x = cst + y + x_p, v = y' + x_p'."""
    y, yp = dp.free_state(s, md[MD_ZETA], md[MD_Q], md[MD_RT], y0, y1)
    x = cst + y
    v = yp
    if md[MD_AA] != 0.0:
        psi = ps0 + md[MD_OMA] * s
        sp = math.sin(psi)
        cp = math.cos(psi)
        x += md[MD_PR] * sp + md[MD_PI] * cp
        v += md[MD_OMA] * (md[MD_PR] * cp - md[MD_PI] * sp)
    return x, v


@njit(cache=True)
def f_req_at(md, x, th, psi):
    """Force needed to stick at state x, v = u: x_B'' + 2 zeta (u - x_A') + x - x_A."""
    a = md[MD_A]
    om = md[MD_OM]
    f = -a * om * om * math.sin(th) + x
    if md[MD_ZETA] != 0.0:
        f += 2.0 * md[MD_ZETA] * a * om * math.cos(th)
    if md[MD_AA] != 0.0:
        f -= md[MD_AA] * (math.sin(psi) + 2.0 * md[MD_ZETA] * md[MD_OMA] * math.cos(psi))
    return f


@njit(cache=True)
def f_req_rate(md, th, psi):
    """d f_req / d tau while sticking (x = x_B + lam)."""
    a = md[MD_A]
    om = md[MD_OM]
    zeta = md[MD_ZETA]
    r = om * (md[MD_ALPHA] * math.cos(th) - 2.0 * zeta * a * om * math.sin(th))
    if md[MD_AA] != 0.0:
        oa = md[MD_OMA]
        r -= oa * md[MD_AA] * (math.cos(psi) - 2.0 * zeta * oa * math.sin(psi))
    return r


@njit(cache=True)
def slide_setup(md, x0, v0, th0, ps0, sig, cf):
    """Fill the signal ``sig * v_rel`` of a sliding phase; returns (cst, y0, y1, ok)."""
    a = md[MD_A]
    om = md[MD_OM]
    eta = md[MD_ETA]
    oa = md[MD_OMA]
    cst = -eta * sig
    xp = 0.0
    xpd = 0.0
    pa = 0.0
    qa = 0.0
    if md[MD_AA] != 0.0:
        sp = math.sin(ps0)
        cp = math.cos(ps0)
        pr = md[MD_PR]
        pi_ = md[MD_PI]
        xp = pr * sp + pi_ * cp
        xpd = oa * (pr * cp - pi_ * sp)
        pa = -oa * (pi_ * cp + pr * sp)  # local sine coefficient of x_p'
        qa = xpd
    y0 = x0 - cst - xp
    y1 = v0 - xpd
    st = math.sin(th0)
    ct = math.cos(th0)
    w0 = v0 - (a * om) * ct  # exactly 0 after an event (the driver puts v on u)
    pb = a * om * st  # -a om cos(th0 + om s) = pb sin(om s) + qb cos(om s)
    qb = -a * om * ct
    if md[MD_SAME] != 0.0:
        p1 = pb + pa
        q1 = qb + qa
        p2 = 0.0
        q2 = 0.0
    else:
        p1 = pb
        q1 = qb
        p2 = pa
        q2 = qa
    amp1 = math.hypot(p1, q1)
    amp2 = math.hypot(p2, q2)
    # zeros do not depend on the scale of v_rel: divide by an upper bound of
    # |v_rel| + eta so that tiny or huge forcing neither under- nor overflows
    vs = math.hypot(y0, y1) + amp1 + amp2 + eta
    if vs == 0.0 or not math.isfinite(vs):
        return cst, y0, y1, False
    cf[dp.CF_ZETA] = md[MD_ZETA]
    cf[dp.CF_BASE] = sig * w0 / vs
    cf[dp.CF_SGN] = sig
    cf[dp.CF_Y0] = y0 / vs
    cf[dp.CF_Y1] = y1 / vs
    cf[dp.CF_W1] = om
    cf[dp.CF_P1] = p1 / vs
    cf[dp.CF_Q1] = q1 / vs
    cf[dp.CF_W2] = oa
    cf[dp.CF_P2] = p2 / vs
    cf[dp.CF_Q2] = q2 / vs
    cf[dp.CF_Q] = md[MD_Q]
    cf[dp.CF_RT] = md[MD_RT]
    cf[dp.CF_K3] = md[MD_K3]
    cf[dp.CF_K4] = md[MD_K4]
    cf[dp.CF_HOM] = 1.0
    a1 = amp1 / vs
    a2 = amp2 / vs
    cf[dp.CF_B2H] = om * om * a1 + oa * oa * a2
    cf[dp.CF_B3H] = om * om * om * a1 + oa * oa * oa * a2
    return cst, y0, y1, True


@njit(cache=True)
def _stick_signal(md, th0, ps0, lam, b, cf):
    """Fill the signal ``1 - b f_req`` of a two-frequency sticking phase."""
    a = md[MD_A]
    om = md[MD_OM]
    zeta = md[MD_ZETA]
    oa = md[MD_OMA]
    pB = md[MD_ALPHA]
    qB = 2.0 * zeta * a * om
    pA = -md[MD_AA]
    qA = -2.0 * zeta * md[MD_AA] * oa
    st = math.sin(th0)
    ct = math.cos(th0)
    sp = math.sin(ps0)
    cp = math.cos(ps0)
    p1 = pB * ct - qB * st
    q1 = pB * st + qB * ct
    p2 = pA * cp - qA * sp
    q2 = pA * sp + qA * cp
    amp1 = math.hypot(pB, qB)
    amp2 = math.hypot(pA, qA)
    fs = 1.0 + abs(lam) + amp1 + amp2  # force scale: the search is scale-free
    f0 = lam + q1 + q2
    for i in range(dp.N_CF):
        cf[i] = 0.0
    cf[dp.CF_BASE] = (1.0 - b * f0) / fs
    cf[dp.CF_SGN] = -b
    cf[dp.CF_W1] = om
    cf[dp.CF_P1] = p1 / fs
    cf[dp.CF_Q1] = q1 / fs
    cf[dp.CF_W2] = oa
    cf[dp.CF_P2] = p2 / fs
    cf[dp.CF_Q2] = q2 / fs
    cf[dp.CF_B2H] = (om * om * amp1 + oa * oa * amp2) / fs
    cf[dp.CF_B3H] = (om * om * om * amp1 + oa * oa * oa * amp2) / fs
    return abs(lam) + amp1 + amp2


@njit(cache=True)
def stick_end(md, th0, ps0, lam, s_max, root_tol, cf):
    """End of a sticking phase: (s_len, boundary b, ST_* outcome, evaluations).

    One frequency: the arcsin closed form after the phase shift ``delta`` with
    ``P_s sin(theta) + Q_s cos(theta) = R sin(theta + delta)`` (with ``Q_s = 0``
    exactly the kernel of the paper's model).  Two frequencies: the safe-step
    search of ``1 - b f_req`` for b = +1, then for b = -1 up to the first.
    ``s_len = inf`` for endless sticking.
    """
    om = md[MD_OM]
    if md[MD_TWO] == 0.0:
        ps_ = md[MD_PS]
        qs_ = md[MD_QS]
        if qs_ == 0.0:
            dth, b, _, _ = stick_end_phase(th0, math.sin(th0), math.cos(th0), lam, ps_)
        else:
            _, th2 = wrap_phase(th0 + math.atan2(qs_, ps_))
            dth, b, _, _ = stick_end_phase(th2, math.sin(th2), math.cos(th2), lam,
                                           math.hypot(ps_, qs_))
        s_len = dth / om
        if s_len < s_max:
            return s_len, b, ST_FOUND, 0
        return (math.inf if dth == math.inf else s_max), 0.0, ST_HORIZON, 0
    reach = _stick_signal(md, th0, ps0, lam, 1.0, cf)
    if reach <= 1.0:
        # |f_req| <= |lam| + both amplitudes <= 1: at most a touch, never a crossing
        return math.inf, 0.0, ST_HORIZON, 0
    cf2 = np.empty(dp.N_CF)
    cf2[:] = cf[:]
    _stick_signal(md, th0, ps0, lam, -1.0, cf2)
    # Search both boundaries window by window (half the shorter forcing period), so
    # that neither search runs far past the other's crossing.
    win = math.pi / max(om, md[MD_OMA])
    s_lo = 0.0
    ne = 0
    for _ in range(MAX_STICK_WINDOWS):
        hz = min(s_lo + win, s_max)
        r1, st1, n1 = dp.first_zero(cf, s_lo, hz, root_tol, False)
        ne += n1
        if st1 == dp.Z_DEGENERATE:
            return r1, 0.0, ST_DEGENERATE, ne
        h2 = r1 if (st1 == dp.Z_ROOT or st1 == dp.Z_BUDGET) else hz
        r2, st2, n2 = dp.first_zero(cf2, s_lo, h2, root_tol, False)
        ne += n2
        if st2 == dp.Z_DEGENERATE:
            return r2, 0.0, ST_DEGENERATE, ne
        if st2 == dp.Z_ROOT and (r2 < h2 or st1 != dp.Z_ROOT):
            return r2, -1.0, ST_FOUND, ne
        if st2 == dp.Z_BUDGET:
            return r2, 0.0, ST_CONTINUE, ne
        if st1 == dp.Z_ROOT:
            return r1, 1.0, ST_FOUND, ne
        if st1 == dp.Z_BUDGET:
            return r1, 0.0, ST_CONTINUE, ne
        if hz >= s_max:
            return s_max, 0.0, ST_HORIZON, ne
        s_lo = hz
    return s_lo, 0.0, ST_CONTINUE, ne  # window budget: the driver continues the phase


@njit(cache=True)
def _flow(phase, s, J, md):
    """Fundamental matrix of a phase over local time s, applied to J in place.

    Sliding: the damped propagator [[c + zeta S, S], [-S, c - zeta S]] (c, S the
    damped cosine and sine of ``damped_basis``).  Sticking: [[1, s], [0, 1]] (dv is
    collapsed at the start, dx constant), as in the paper's model.
    """
    if phase == PHASE_SLIDE:
        zeta = md[MD_ZETA]
        c, ss, _ = dp.damped_basis(s, zeta, md[MD_Q], md[MD_RT])
        m00 = c + zeta * ss
        m11 = c - zeta * ss
        for j in range(2):
            p = J[0, j]
            q = J[1, j]
            J[0, j] = m00 * p + ss * q
            J[1, j] = -ss * p + m11 * q
    else:
        for j in range(2):
            J[0, j] = J[0, j] + s * J[1, j]


@njit(cache=True)
def _sample(phase, k0, th0, ps0, s_len, lam, cst, y0, y1, md, is_last, st_phase, st_k_first,
            st_buf, n_st, tau0, dense_t, dense_buf, i_dense, jac_buf, J, s_anchor, cnt_buf,
            cnt):
    """Stroboscopic and dense samples inside one phase (contract of _engine._sample_phase)."""
    a = md[MD_A]
    om = md[MD_OM]
    want_jac = jac_buf.shape[0] > 0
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
                xs, vs = slide_xv(s, md, ps0, cst, y0, y1)
                st_buf[n_st, 0] = xs
                st_buf[n_st, 1] = vs
            if want_jac:
                _flow(phase, s - s_anchor, J, md)
                s_anchor = s
                for i in range(2):
                    for j in range(2):
                        jac_buf[n_st, i, j] = J[i, j]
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
            s = 0.0
        if phase == PHASE_STICK:
            th = th0 + om * s
            dense_buf[i_dense, 0] = a * math.sin(th) + lam
            dense_buf[i_dense, 1] = a * om * math.cos(th)
            dense_buf[i_dense, 2] = 1.0
        else:
            xs, vs = slide_xv(s, md, ps0, cst, y0, y1)
            dense_buf[i_dense, 0] = xs
            dense_buf[i_dense, 1] = vs
            dense_buf[i_dense, 2] = 0.0
        i_dense += 1
    return n_st, i_dense, s_anchor


@njit(cache=True)
def run_point_ext(a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th_start, sig_start, k_end,
                  th_end, k_rec, th_rec, root_tol, max_events, ev_buf, se_buf, st_phase,
                  st_buf, dense_t, dense_buf, final_buf, jac_buf, cnt_buf):
    """Simulate one point of the extended model (arguments as ``_engine.run_point``).

    ``phi_A`` is the phase of A at tau = 0.  Phases continued past a search budget
    (no event) count against ``max_events`` too, so every run ends.
    """
    md = make_model(a, om, eta, zeta, a_A, om_A, th_start, phi_A)
    cf = np.zeros(dp.N_CF)
    a_om = a * om
    n_ev = 0
    n_se = 0
    n_st = 0
    i_dense = 0
    n_events = 0
    n_evals = 0
    st_k_first = k_rec if st_phase >= th_rec else k_rec + 1
    last_se_x = math.nan
    last_se_code = -1.0
    max_abs_se = math.nan
    want_jac = jac_buf.shape[0] > 0
    J = np.eye(2)
    cnt = np.zeros(3)

    k = 0
    th = th_start
    ps = phi_A
    x = x0
    v = v0
    w = v0 - a_om * math.cos(th_start)
    f0 = f_req_at(md, x0, th_start, _psi(md, th, ps))
    sig = 0.0
    phase = PHASE_SLIDE
    if w == 0.0 and sig_start != 0.0:
        sig = sig_start
    elif w == 0.0 and abs(f0) <= 1.0:
        b0 = 1.0 if f0 > 0.0 else -1.0
        if abs(f0) >= 1.0 - 4.0 * dp.EPS * (1.0 + a + a_A) and \
                b0 * f_req_rate(md, th, _psi(md, th, ps)) > 0.0:
            sig = -b0  # on |f_req| = 1 moving outward: sliding starts at once
        else:
            phase = PHASE_STICK
    elif w == 0.0:
        sig = -1.0 if f0 > 0.0 else 1.0
    else:
        sig = 1.0 if w > 0.0 else -1.0

    status = RUN_OK
    s_anchor = 0.0
    sig_old = 0.0
    cst = 0.0
    y0 = 0.0
    y1 = 0.0
    while True:
        s_anchor = 0.0
        tau0 = ((k * TWO_PI - th_start) + th) / om
        s_max = ((k_end - k) * TWO_PI + (th_end - th)) / om
        if s_max < 0.0:
            s_max = 0.0
        psi0 = _psi(md, th, ps)
        code = -1
        if phase == PHASE_STICK:
            lam = x - a * math.sin(th)
            s_len, b, st, ne = stick_end(md, th, psi0, lam, s_max, root_tol, cf)
            n_evals += ne
            if st == ST_DEGENERATE:
                status = RUN_DEGENERATE
                final_buf[FINAL_T] = tau0
                break
            if st == ST_HORIZON:
                n_st, i_dense, s_anchor = _sample(
                    phase, k, th, psi0, s_max, lam, 0.0, 0.0, 0.0, md, True, st_phase,
                    st_k_first, st_buf, n_st, tau0, dense_t, dense_buf, i_dense, jac_buf, J,
                    0.0, cnt_buf, cnt)
                if s_len == math.inf:
                    status = RUN_STUCK_FOREVER
                th_f = th + om * s_max
                x = a * math.sin(th_f) + lam
                v = a_om * math.cos(th_f)
                final_buf[FINAL_T] = tau0 + s_max
                break
            n_st, i_dense, s_anchor = _sample(
                phase, k, th, psi0, s_len, lam, 0.0, 0.0, 0.0, md, False, st_phase,
                st_k_first, st_buf, n_st, tau0, dense_t, dense_buf, i_dense, jac_buf, J, 0.0,
                cnt_buf, cnt)
            cnt[2] += s_len
            dk, th = wrap_phase(th + om * s_len)
            k += dk
            if md[MD_SAME] == 0.0:
                _, ps = wrap_phase(ps + om_A * s_len)
            x = a * math.sin(th) + lam
            v = a_om * math.cos(th)
            if want_jac:
                _flow(PHASE_STICK, s_len - s_anchor, J, md)
            if st == ST_CONTINUE:
                # budget of one search spent with no crossing: same phase, go on
                n_events += 1
                if n_events >= max_events:
                    status = RUN_EVENT_BUDGET
                    final_buf[FINAL_T] = ((k * TWO_PI - th_start) + th) / om
                    break
                continue
            sig = -b
            phase = PHASE_SLIDE
            code = EV_STICK_END
            if want_jac:
                # saltation at f_req = b: dv += -b (1 - eta) / f_req' * dx
                rate = f_req_rate(md, th, _psi(md, th, ps))
                if rate != 0.0:
                    kfac = -b * (1.0 - eta) / rate
                    J[1, 0] += kfac * J[0, 0]
                    J[1, 1] += kfac * J[0, 1]
        else:
            cst, y0, y1, ok = slide_setup(md, x, v, th, psi0, sig, cf)
            if ok:
                s_end, st, ne = dp.first_zero(cf, 0.0, s_max, root_tol, True)
            else:
                s_end, st, ne = 0.0, dp.Z_DEGENERATE, 0
            n_evals += ne
            if st == dp.Z_HORIZON:
                n_st, i_dense, s_anchor = _sample(
                    phase, k, th, psi0, s_max, 0.0, cst, y0, y1, md, True, st_phase,
                    st_k_first, st_buf, n_st, tau0, dense_t, dense_buf, i_dense, jac_buf, J,
                    0.0, cnt_buf, cnt)
                x, v = slide_xv(s_max, md, psi0, cst, y0, y1)
                final_buf[FINAL_T] = tau0 + s_max
                break
            if st == dp.Z_DEGENERATE:
                status = RUN_DEGENERATE
                final_buf[FINAL_T] = tau0
                break
            n_st, i_dense, s_anchor = _sample(
                phase, k, th, psi0, s_end, 0.0, cst, y0, y1, md, False, st_phase, st_k_first,
                st_buf, n_st, tau0, dense_t, dense_buf, i_dense, jac_buf, J, 0.0, cnt_buf, cnt)
            x, v = slide_xv(s_end, md, psi0, cst, y0, y1)
            if want_jac:
                _flow(PHASE_SLIDE, s_end - s_anchor, J, md)
            dk, th = wrap_phase(th + om * s_end)
            k += dk
            if md[MD_SAME] == 0.0:
                _, ps = wrap_phase(ps + om_A * s_end)
            if st == dp.Z_BUDGET:
                n_events += 1
                if n_events >= max_events:
                    status = RUN_EVENT_BUDGET
                    final_buf[FINAL_T] = ((k * TWO_PI - th_start) + th) / om
                    break
                continue
            # the event *is* v_rel = 0: put v on the support's velocity
            v = a_om * math.cos(th)
            psi = _psi(md, th, ps)
            f_req = f_req_at(md, x, th, psi)
            if st == dp.Z_TOUCH or abs(f_req) <= eta:
                b1 = 1.0 if f_req > 0.0 else -1.0
                if abs(f_req) >= 1.0 - 4.0 * dp.EPS * (1.0 + a + a_A) and \
                        b1 * f_req_rate(md, th, psi) > 0.0:
                    # eta = 1 with f_req on +-1 moving outward: no sticking
                    sig_old = sig
                    sig = -b1
                    code = EV_REVERSAL
                else:
                    phase = PHASE_STICK
                    code = EV_STICK_START
                    if want_jac:
                        J[1, 0] = 0.0  # the velocity perturbation collapses
                        J[1, 1] = 0.0
                    sig = 0.0
            else:
                sig_old = sig
                sig = -1.0 if f_req > 0.0 else 1.0
                code = EV_REVERSAL
            if code == EV_REVERSAL and want_jac:
                zm = -eta * sig_old - f_req  # saltation diag(1, z''+ / z''-)
                zp = -eta * sig - f_req
                if zm != 0.0:
                    J[1, 0] *= zp / zm
                    J[1, 1] *= zp / zm
            if code == EV_STICK_START:
                cnt[0] += 1.0
            elif code == EV_REVERSAL:
                cnt[1] += 1.0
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


@njit(cache=True)
def _batch_point_ext(i, a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                     max_events, buf):
    """Run point ``i`` of an extended-model batch into its rows of ``buf`` (``BatchBuffers``)."""
    st, n_ev, n_se, n_st, n_d = run_point_ext(
        a[i], om[i], eta[i], zeta[i], a_A[i], om_A[i], phi_A[i], x0[i], v0[i], th0[i], 0.0,
        win.k_end, win.th_end, win.k_rec, win.th_rec, root_tol, max_events, np.empty((0, 4)),
        buf.se[i], win.st_phase, buf.st[i], np.empty(0), np.empty((0, 3)), buf.final[i],
        buf.jac[i], buf.cnt[i])
    buf.n_se[i] = n_se
    buf.status[i] = st


@njit(cache=True, parallel=True)
def run_batch_ext(a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol, max_events,
                  buf):
    """Many points of the extended model in parallel (contract of ``_engine.run_batch``)."""
    for i in prange(a.shape[0]):
        _batch_point_ext(i, a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                         max_events, buf)


@njit(cache=True, nogil=True)
def run_batch_ext_serial(a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                         max_events, buf):
    """:func:`run_batch_ext` on the calling thread, GIL released (``_engine.run_batch_serial``)."""
    for i in range(a.shape[0]):
        _batch_point_ext(i, a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                         max_events, buf)
