"""Event-driven driver of the extended model (dashpot + moving spring support), numba.

The same contract as ``engine.run_point`` / ``run_batch`` (buffers, event and
status codes, time as whole forcing periods + phase), with four more parameters:
``zeta`` (dashpot), ``a_A``, ``om_A``, ``phi_A`` (the spring support
``x_A = a_A sin(om_A tau + phi_A)``).  Imported only when a call asks for the
extended model, so today's kernels never pay for it.

The phase of A, ``psi``, is carried reduced to [0, 2 pi) and advanced by each
phase's local duration; when ``om_A == om`` it is ``theta + (phi_A - phase0)``
exactly and everything has one frequency.  The sin and cos of both phases travel
with them (:data:`At`): a sliding phase's search delivers them at its end (from
the trig of its last evaluation), a one-frequency sticking phase from its closed
form, so the driver calls no fresh trig per event (two-frequency sticking, whose
windowed search gives none, recomputes them).
"""

import math
from collections import namedtuple

import numpy as np
from .cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit, prange  # noqa: E402

from . import damped_phases as dp  # noqa: E402
from . import damped_spring as ds  # noqa: E402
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
    N_FINAL,
    PHASE_SLIDE,
    PHASE_STICK,
    RUN_BAD_INPUT,
    RUN_DEGENERATE,
    RUN_EVENT_BUDGET,
    RUN_OK,
    RUN_STUCK_FOREVER,
    grow_buffers,
)
from .phases import TWO_PI, stick_end_phase, wrap_phase  # noqa: E402

# Outcomes of the search for the end of a phase (stick_end; a slide's search maps
# onto them in _slide_end).
ST_FOUND = 0
ST_HORIZON = 1
ST_CONTINUE = 2
ST_DEGENERATE = 3
# Windows of one two-frequency sticking search (each half the shorter forcing period);
# past them the driver continues the same phase, counting against max_events.
MAX_STICK_WINDOWS = 4096
# 2^600: lifts a subnormal velocity scale exactly, so that its reciprocal is finite.
LIFT = 2.0 ** 600
# The yielding spring's event codes (the engine's, ``solve/pwl_run.PWL_EVENT_NAMES``) and
# its entries of the final buffer, past ``engine.N_FINAL``: z and rho (0: elastic).
EV_YIELD_START = 3
EV_YIELD_END = 4
FINAL_Z = N_FINAL
FINAL_RHO = N_FINAL + 1
N_FINAL_SPRING = N_FINAL + 2

#: Constants of one parameter point (:func:`make_model`).  ``(pr, pi)`` the forced
#: response to the spring support, ``P``; ``qb = 2 zeta a om``, ``zoa = 2 zeta om_A``;
#: ``same`` (om_A == om) and ``two`` (two frequencies while sticking); ``cd, sd`` the
#: cos and sin of ``dphi = phi_A - phase0``; one frequency: ``f_req = ps sin(theta) +
#: qs cos(theta) + lam = rs sin(theta + delta) + lam`` (``cdel, sdel``: cos and sin of
#: delta; ``delta = 0, rs = ps`` when ``qs = 0``); ``edge`` the rounding level of
#: ``|f_req| = 1``; ``dm`` the damper (``damped_phases.Damper``); ``kst`` the spring's
#: stiffness in the force needed to stick (1; ``alpha`` for a yielding spring).
ExtModel = namedtuple("ExtModel", [
    "a", "om", "eta", "zeta", "a_A", "om_A", "pr", "pi", "a_om", "a_om2", "alpha", "qb", "zoa",
    "same", "two", "dphi", "cd", "sd", "ps", "qs", "rs", "delta", "cdel", "sdel", "edge", "dm",
    "kst"])

#: Where the driver is: forcing period ``k`` and phase ``th`` (its sin and cos),
#: the phase of A ``ps`` (its sin and cos; with one frequency they follow from th),
#: and the state.
At = namedtuple("At", ["k", "th", "sth", "cth", "ps", "sps", "cps", "x", "v"])

#: One phase as the sampler sees it: its kind, start (period, phase, absolute time,
#: phase of A), length, ``lam = x - x_B`` while sticking, and the sliding solution
#: ``x = cst + y + x_p`` (``y0, y1`` the free part at the start); a hysteretic spring's
#: ``ysl`` (a yielding slide: its solution in the rescaled time of :data:`Spring`),
#: ``z0`` (the plastic part at the start) and ``rho`` (0: elastic, +-1 yielding).
Span = namedtuple("Span", ["phase", "k0", "th0", "tau0", "ps0", "s_len", "lam", "cst", "y0",
                           "y1", "ysl", "z0", "rho"])


@njit(cache=True)
def make_model(a, om, eta, zeta, a_A, om_A, phase0, phi_A, kst=1.0):
    """The :data:`ExtModel` of one parameter point (spring stiffness ``kst`` while sticking:
    1 for the extended model, ``alpha`` for a yielding spring's sticking phases)."""
    # forced response to the spring support: P = a_A (1 + 2i zeta om_A) / D,
    # D = 1 - om_A^2 + 2i zeta om_A (1 - om_A^2 as a product: exact near 1)
    dr = (1.0 - om_A) * (1.0 + om_A)
    di = 2.0 * zeta * om_A
    nr = a_A
    ni = a_A * di
    den = dr * dr + di * di
    pr = 0.0
    pi_ = 0.0
    if a_A != 0.0:
        pr = (nr * dr + ni * di) / den
        pi_ = (ni * dr - nr * di) / den
    same = om_A == om
    dphi = phi_A - phase0
    cd = math.cos(dphi)
    sd = math.sin(dphi)
    alpha = a * (kst - om * om)
    # f_req while sticking = ps sin(theta) + qs cos(theta) + kst lam (one frequency)
    ps_ = alpha
    qs_ = 2.0 * zeta * a * om
    if same and a_A != 0.0:
        ps_ += -kst * a_A * cd + 2.0 * zeta * a_A * om * sd
        qs_ += -kst * a_A * sd - 2.0 * zeta * a_A * om * cd
    delta = 0.0
    rs = ps_
    if qs_ != 0.0:
        delta = math.atan2(qs_, ps_)
        rs = math.hypot(ps_, qs_)
    return ExtModel(a, om, eta, zeta, a_A, om_A, pr, pi_, a * om, a * om * om, alpha,
                    2.0 * zeta * a * om, 2.0 * zeta * om_A, same, a_A != 0.0 and not same,
                    dphi, cd, sd, ps_, qs_, rs, delta, math.cos(delta), math.sin(delta),
                    4.0 * dp.EPS * (1.0 + a + a_A), dp.damper(zeta), kst)


@njit(cache=True)
def _psi_trig(md, sth, cth, sps, cps):
    """sin, cos of A's phase: from theta's with one frequency, else the carried ones."""
    if md.same:
        return sth * md.cd + cth * md.sd, cth * md.cd - sth * md.sd
    return sps, cps


@njit(cache=True)
def _psi(md, th, ps):
    """Phase of A at forcing phase th (ps is the carried one when frequencies differ)."""
    if md.same:
        return th + md.dphi
    return ps


@njit(cache=True)
def slide_xv(s, md, ps0, cst, y0, y1):
    """State s into a sliding phase: x = cst + y + x_p, v = y' + x_p' (fresh trig)."""
    y, yp = dp.free_state(s, md.zeta, md.dm.q, md.dm.rt, y0, y1)
    x = cst + y
    v = yp
    if md.a_A != 0.0:
        psi = ps0 + md.om_A * s
        sp = math.sin(psi)
        cp = math.cos(psi)
        x += md.pr * sp + md.pi * cp
        v += md.om_A * (md.pr * cp - md.pi * sp)
    return x, v


@njit(cache=True)
def f_req_trig(md, x, sth, cth, sps, cps):
    """Force needed to stick at state x, v = u: x_B'' + 2 zeta (u - x_A') + kst (x - x_A)."""
    f = -md.a_om2 * sth + md.kst * x
    if md.zeta != 0.0:
        f += md.qb * cth
    if md.a_A != 0.0:
        f -= md.a_A * (md.kst * sps + md.zoa * cps)
    return f


@njit(cache=True)
def f_req_rate_trig(md, sth, cth, sps, cps):
    """d f_req / d tau while sticking (x = x_B + lam)."""
    r = md.om * (md.alpha * cth - md.qb * sth)
    if md.a_A != 0.0:
        r -= md.om_A * md.a_A * (md.kst * cps - md.zoa * sps)
    return r


@njit(cache=True, inline='always')
def slide_setup(md, at, sig, c):
    """The signal ``sig * v_rel`` of a sliding phase from ``at``: (cst, y0, y1, signal, ok).

    ``c`` is a constant force on the block beside friction's (a hysteretic spring's
    offset; 0 in the extended model).
    """
    eta = md.eta
    oa = md.om_A
    cst = -eta * sig
    if c != 0.0:
        cst -= c
    xp = 0.0
    xpd = 0.0
    pa = 0.0
    qa = 0.0
    if md.a_A != 0.0:
        xp = md.pr * at.sps + md.pi * at.cps
        xpd = oa * (md.pr * at.cps - md.pi * at.sps)
        pa = -oa * (md.pi * at.cps + md.pr * at.sps)  # local sine coefficient of x_p'
        qa = xpd
    y0 = at.x - cst - xp
    y1 = at.v - xpd
    w0 = at.v - md.a_om * at.cth  # exactly 0 after an event (the driver puts v on u)
    pb = md.a_om * at.sth  # -a om cos(th0 + om s) = pb sin(om s) + qb cos(om s)
    qb = -md.a_om * at.cth
    p2 = pa
    q2 = qa
    if md.same:
        pb += pa
        qb += qa
        p2 = 0.0
        q2 = 0.0
    amp1 = dp._norm(pb, qb)
    amp2 = dp._norm(p2, q2)
    # zeros do not depend on the scale of v_rel: divide by an upper bound of
    # |v_rel| + eta so that tiny or huge forcing neither under- nor overflows
    # (a subnormal scale is first lifted by 2^600, exactly, so that 1/vs is finite)
    vs = dp._norm(y0, y1) + amp1 + amp2 + (eta if c == 0.0 else eta + abs(c))
    ok = vs != 0.0 and math.isfinite(vs)
    lift = LIFT if vs < 1e-290 else 1.0
    inv = 1.0 / (vs * lift) if ok else 1.0
    sg = dp.signal_bundle(md.dm, 1.0, 1.0, sig * (w0 * lift) * inv, sig, (y0 * lift) * inv,
                          (y1 * lift) * inv, md.om, (pb * lift) * inv, (qb * lift) * inv,
                          (amp1 * lift) * inv, oa, (p2 * lift) * inv, (q2 * lift) * inv,
                          (amp2 * lift) * inv)
    return cst, y0, y1, sg, ok


@njit(cache=True)
def _stick_signal(md, at, lam, b):
    """The signal ``1 - b f_req`` of a two-frequency sticking phase, and |f_req|'s reach."""
    om = md.om
    oa = md.om_A
    pB = md.alpha
    qB = md.qb
    pA = -md.kst * md.a_A
    qA = -2.0 * md.zeta * md.a_A * oa
    p1 = pB * at.cth - qB * at.sth
    q1 = pB * at.sth + qB * at.cth
    p2 = pA * at.cps - qA * at.sps
    q2 = pA * at.sps + qA * at.cps
    amp1 = math.hypot(pB, qB)
    amp2 = math.hypot(pA, qA)
    inv = 1.0 / (1.0 + abs(lam) + amp1 + amp2)  # force scale: the search is scale-free
    f0 = lam + q1 + q2
    sg = dp.signal_bundle(md.dm, 0.0, 0.0, (1.0 - b * f0) * inv, -b, 0.0, 0.0, om, p1 * inv,
                          q1 * inv, amp1 * inv, oa, p2 * inv, q2 * inv, amp2 * inv)
    return sg, abs(lam) + amp1 + amp2


@njit(cache=True)
def _stick_end_one(md, at, lam, s_max):
    """One frequency: the arcsin closed form after the phase shift delta.

    Returns (s_len, b, outcome, sin and cos of the forcing phase at the end).
    """
    _, th2 = wrap_phase(at.th + md.delta)
    s2 = at.sth * md.cdel + at.cth * md.sdel
    c2 = at.cth * md.cdel - at.sth * md.sdel
    dth, b, se2, ce2 = stick_end_phase(th2, s2, c2, lam, md.rs)
    s_len = dth / md.om
    if s_len < s_max:
        return (s_len, b, ST_FOUND, se2 * md.cdel - ce2 * md.sdel,
                ce2 * md.cdel + se2 * md.sdel)
    return (math.inf if dth == math.inf else s_max), 0.0, ST_HORIZON, math.nan, math.nan


@njit(cache=True)
def stick_end(md, at, lam, s_max, root_tol):
    """End of a sticking phase: (s_len, boundary b, ST_* outcome, evaluations, sin, cos).

    One frequency: :func:`_stick_end_one` (``P_s sin(theta) + Q_s cos(theta) = R
    sin(theta + delta)``; with ``Q_s = 0`` exactly the kernel of the paper's model),
    which also gives sin and cos of the forcing phase at the end.  Two
    frequencies: the safe-step search of ``1 - b f_req`` for b = +1 and b = -1,
    window by window (half the shorter forcing period), so that neither search runs
    far past the other's crossing; sin and cos are NaN (the driver computes them).
    ``s_len = inf`` for endless sticking.
    """
    if not md.two:
        s_len, b, st, se, ce = _stick_end_one(md, at, lam, s_max)
        return s_len, b, st, 0, se, ce
    sg1, reach = _stick_signal(md, at, lam, 1.0)
    if reach <= 1.0:
        # |f_req| <= |lam| + both amplitudes <= 1: at most a touch, never a crossing
        return math.inf, 0.0, ST_HORIZON, 0, math.nan, math.nan
    sg2, _ = _stick_signal(md, at, lam, -1.0)
    win = math.pi / max(md.om, md.om_A)
    s_lo = 0.0
    ne = 0
    for _ in range(MAX_STICK_WINDOWS):
        hz = min(s_lo + win, s_max)
        r1, st1, n1, _ = dp.find_zero_call(sg1, s_lo, hz, root_tol)
        ne += n1
        if st1 == dp.Z_DEGENERATE:
            return r1, 0.0, ST_DEGENERATE, ne, math.nan, math.nan
        h2 = r1 if (st1 == dp.Z_ROOT or st1 == dp.Z_BUDGET) else hz
        r2, st2, n2, _ = dp.find_zero_call(sg2, s_lo, h2, root_tol)
        ne += n2
        if st2 == dp.Z_DEGENERATE:
            return r2, 0.0, ST_DEGENERATE, ne, math.nan, math.nan
        if st2 == dp.Z_ROOT and (r2 < h2 or st1 != dp.Z_ROOT):
            return r2, -1.0, ST_FOUND, ne, math.nan, math.nan
        if st2 == dp.Z_BUDGET:
            return r2, 0.0, ST_CONTINUE, ne, math.nan, math.nan
        if st1 == dp.Z_ROOT:
            return r1, 1.0, ST_FOUND, ne, math.nan, math.nan
        if st1 == dp.Z_BUDGET:
            return r1, 0.0, ST_CONTINUE, ne, math.nan, math.nan
        if hz >= s_max:
            return s_max, 0.0, ST_HORIZON, ne, math.nan, math.nan
        s_lo = hz
    # window budget: the driver continues the phase
    return s_lo, 0.0, ST_CONTINUE, ne, math.nan, math.nan


@njit(cache=True, inline='always')
def _slide_end(md, at, sig, s_max, root_tol):
    """Where a sliding phase ends: (s_len, ST_* outcome, touch, evaluations, point, span
    coefficients cst, y0, y1)."""
    cst, y0, y1, sg, ok = slide_setup(md, at, sig, 0.0)
    if not ok:
        return 0.0, ST_DEGENERATE, False, 0, dp.blank_point(0.0), cst, y0, y1
    s_end, st, ne, pe = dp.find_zero(sg, 0.0, s_max, root_tol)
    if st == dp.Z_HORIZON:
        out = ST_HORIZON
    elif st == dp.Z_DEGENERATE:
        out = ST_DEGENERATE
    elif st == dp.Z_BUDGET:
        out = ST_CONTINUE
    else:
        out = ST_FOUND
    return s_end, out, st == dp.Z_TOUCH, ne, pe, cst, y0, y1


@njit(cache=True, inline='always')
def _after_stick(md, at, lam, s_len, sin_e, cos_e):
    """Where the driver is at the end of a sticking phase of length ``s_len``."""
    dk, th = wrap_phase(at.th + md.om * s_len)
    ps = at.ps
    if not md.same:
        _, ps = wrap_phase(ps + md.om_A * s_len)
    if md.two:
        sin_e = math.sin(th)
        cos_e = math.cos(th)
        sps = math.sin(ps)
        cps = math.cos(ps)
    else:
        sps, cps = _psi_trig(md, sin_e, cos_e, at.sps, at.cps)
    return At(at.k + dk, th, sin_e, cos_e, ps, sps, cps, md.a * sin_e + lam, md.a_om * cos_e)


@njit(cache=True, inline='always')
def _after_slide(md, at, pe, s_end, cst, y0, y1):
    """Where the driver is at the end of a sliding phase: the point ``pe`` of the search
    at ``s_end`` gives the damped basis and the trig of both forcing phases there."""
    dk, th = wrap_phase(at.th + md.om * s_end)
    sth = at.sth * pe.cs1 + at.cth * pe.sn1
    cth = at.cth * pe.cs1 - at.sth * pe.sn1
    ps = at.ps
    if md.same:
        sps, cps = _psi_trig(md, sth, cth, at.sps, at.cps)
    else:
        _, ps = wrap_phase(ps + md.om_A * s_end)
        sps = at.sps * pe.cs2 + at.cps * pe.sn2
        cps = at.cps * pe.cs2 - at.sps * pe.sn2
    z = md.zeta
    c = pe.c
    ss = pe.ss
    x = cst + ((c + z * ss) * y0 + ss * y1)
    v = -ss * y0 + (c - z * ss) * y1
    if md.a_A != 0.0:
        x += md.pr * sps + md.pi * cps
        v += md.om_A * (md.pr * cps - md.pi * sps)
    return At(at.k + dk, th, sth, cth, ps, sps, cps, x, v)


@njit(cache=True, inline='always')
def _slide_end_event(md, at, sig, touch, c):
    """Classify the end of a sliding phase (v_rel = 0): (event code, new sign, f_req).

    ``c``: a constant force beside the model's (a hysteretic spring's; 0 otherwise).
    """
    f_req = f_req_trig(md, at.x, at.sth, at.cth, at.sps, at.cps)
    if c != 0.0:
        f_req += c
    if touch or abs(f_req) <= md.eta:
        b1 = 1.0 if f_req > 0.0 else -1.0
        if abs(f_req) >= 1.0 - md.edge and \
                b1 * f_req_rate_trig(md, at.sth, at.cth, at.sps, at.cps) > 0.0:
            return EV_REVERSAL, -b1, f_req  # eta = 1 with f_req on +-1 moving outward
        return EV_STICK_START, 0.0, f_req
    return EV_REVERSAL, -1.0 if f_req > 0.0 else 1.0, f_req


@njit(cache=True)
def _slide_end_saltation(md, code, f_req, sig_old, sig, J):
    """Tangent map across the end of a sliding phase (in place on J).

    Sticking collapses the velocity perturbation; a reversal scales it by
    ``z''+ / z''-`` with ``z'' = -eta sig - f_req``.
    """
    if code == EV_STICK_START:
        J[1, 0] = 0.0
        J[1, 1] = 0.0
        return
    zm = -md.eta * sig_old - f_req
    zp = -md.eta * sig - f_req
    if zm != 0.0:
        J[1, 0] *= zp / zm
        J[1, 1] *= zp / zm


@njit(cache=True)
def _stick_end_saltation(md, at, b, J):
    """Saltation at f_req = b (end of sticking): dv += -b (1 - eta) / f_req' * dx."""
    rate = f_req_rate_trig(md, at.sth, at.cth, at.sps, at.cps)
    if rate != 0.0:
        kfac = -b * (1.0 - md.eta) / rate
        J[1, 0] += kfac * J[0, 0]
        J[1, 1] += kfac * J[0, 1]


@njit(cache=True)
def advance_tangent(J, sliding, s, m00, m01, m10, m11):
    """``J <- M J`` (in place) for the fundamental matrix M of a phase of length ``s``.

    Sliding: ``M = [[m00, m01], [m10, m11]]`` (the damped propagator).  Sticking:
    ``M = [[1, s], [0, 1]]`` (dv is collapsed at the start of sticking, dx constant).
    """
    if sliding:
        j0, j1 = J[0, 0], J[0, 1]
        J[0, 0] = m00 * j0 + m01 * J[1, 0]
        J[0, 1] = m00 * j1 + m01 * J[1, 1]
        J[1, 0] = m10 * j0 + m11 * J[1, 0]
        J[1, 1] = m10 * j1 + m11 * J[1, 1]
    else:
        J[0, 0] += s * J[1, 0]
        J[0, 1] += s * J[1, 1]


@njit(cache=True)
def close_period(n_st, sliding, jac_buf, J, cnt_buf, cnt):
    """Store J and the counts of the period that ends at sample ``n_st``; restart both.

    J restarts from the identity on the phase's state space (while sticking, v is
    slaved to the support, so only dx survives); a buffer of length 0 (not
    requested) is left alone.
    """
    if jac_buf.shape[0] > 0:
        jac_buf[n_st, 0, 0], jac_buf[n_st, 0, 1] = J[0, 0], J[0, 1]
        jac_buf[n_st, 1, 0], jac_buf[n_st, 1, 1] = J[1, 0], J[1, 1]
        J[0, 0], J[0, 1], J[1, 0] = 1.0, 0.0, 0.0
        J[1, 1] = 1.0 if sliding else 0.0
    if cnt_buf.shape[0] > 0:
        for i in range(3):
            cnt_buf[n_st, i], cnt[i] = cnt[i], 0.0


@njit(cache=True)
def _flow(phase, s, J, md):
    """Fundamental matrix of a phase over local time s, applied to J (fresh basis)."""
    z = md.zeta
    c, ss, _ = dp.damped_basis(s, z, md.dm.q, md.dm.rt)
    advance_tangent(J, phase == PHASE_SLIDE, s, c + z * ss, ss, -ss, c - z * ss)


@njit(cache=True)
def _state_in(md, sp, span, s, th):
    """(x, v) at local time ``s`` of a phase (``th``: the forcing phase there)."""
    if span.phase == PHASE_STICK:
        return md.a * math.sin(th) + span.lam, md.a_om * math.cos(th)
    if sp is not None:
        if span.ysl:  # a yielding slide runs in the time s' = sk s
            x, v = slide_xv(s * sp.sk, sp.ms, span.ps0, span.cst, span.y0, span.y1)
            return x, v * sp.sk
    return slide_xv(s, md, span.ps0, span.cst, span.y0, span.y1)


@njit(cache=True)
def _z_in(md, sp, span, s, th):
    """The plastic part z at local time ``s`` of a phase (``th``: the forcing phase there).

    Elastic, ``z = z0 + (u(s) - u(0))``, the increment from the phase's closed form
    (exactly 0 at ``s = 0``): stuck, ``a sin(theta) - a_A sin(psi)``; sliding, the free
    part's and ``x_p - x_A``'s.
    """
    if span.rho != 0.0:
        return span.rho * sp.u_y
    psi = span.ps0 + md.om_A * s
    if span.phase == PHASE_STICK:
        du = md.a * (math.sin(th) - math.sin(span.th0))
        h_s = -md.a_A
        h_c = 0.0
    else:
        y, _ = dp.free_state(s, md.zeta, md.dm.q, md.dm.rt, span.y0, span.y1)
        du = y - span.y0
        h_s = md.pr - md.a_A
        h_c = md.pi
    if md.a_A != 0.0:
        du += (h_s * math.sin(psi) + h_c * math.cos(psi)) - (h_s * math.sin(span.ps0)
                                                             + h_c * math.cos(span.ps0))
    return span.z0 + du


@njit(cache=True)
def _strobe(md, sp, span, is_last, slack, st_phase, st_k_first, st_buf, n_st, jac_buf, J,
            cnt_buf, cnt):
    """Stroboscopic samples (with their tangent maps and counts) inside one phase.

    Returns the new sample count and the local time up to which J has been advanced.
    """
    s_anchor = 0.0
    n = span.k0 if st_phase >= span.th0 else span.k0 + 1
    if n < st_k_first:
        n = st_k_first
    while n_st < st_buf.shape[0]:
        s = ((n - span.k0) * TWO_PI + st_phase - span.th0) / md.om
        if s > span.s_len + slack or (s == span.s_len and not is_last):
            break
        if s > span.s_len:
            s = span.s_len
        st_buf[n_st, 0], st_buf[n_st, 1] = _state_in(md, sp, span, s, st_phase)
        if sp is not None:
            if st_buf.shape[1] > 2:
                st_buf[n_st, 2] = _z_in(md, sp, span, s, st_phase)
        if jac_buf.shape[0] > 0:
            _flow(span.phase, s - s_anchor, J, md)
            s_anchor = s
        close_period(n_st, span.phase == PHASE_SLIDE, jac_buf, J, cnt_buf, cnt)
        n_st += 1
        n += 1
    return n_st, s_anchor


@njit(cache=True)
def _dense(md, sp, span, is_last, slack, dense_t, dense_buf, i_dense):
    """Dense samples inside one phase; returns the new index."""
    while i_dense < dense_t.shape[0]:
        s = dense_t[i_dense] - span.tau0
        if s > span.s_len + slack or (s == span.s_len and not is_last):
            break
        s = max(0.0, min(s, span.s_len))  # rounding of tau0 at a phase boundary
        th = span.th0 + md.om * s
        dense_buf[i_dense, 0], dense_buf[i_dense, 1] = _state_in(md, sp, span, s, th)
        dense_buf[i_dense, 2] = 1.0 if span.phase == PHASE_STICK else 0.0
        if sp is not None:
            if dense_buf.shape[1] > 3:
                dense_buf[i_dense, 3] = _z_in(md, sp, span, s, th)
        i_dense += 1
    return i_dense


@njit(cache=True)
def _sample(md, sp, span, is_last, st_phase, st_k_first, st_buf, n_st, dense_t, dense_buf,
            i_dense, jac_buf, J, cnt_buf, cnt):
    """Stroboscopic and dense samples inside one phase (contract of engine._sample_phase).

    Returns (n_st, i_dense, s_anchor).
    """
    # the last phase owns the horizon, with a few ulps of slack for its roundings
    slack = 8.0 * dp.EPS * (abs(span.tau0) + span.s_len) if is_last else 0.0
    s_anchor = 0.0
    if st_buf.shape[0] > n_st:
        n_st, s_anchor = _strobe(md, sp, span, is_last, slack, st_phase, st_k_first, st_buf,
                                 n_st, jac_buf, J, cnt_buf, cnt)
    if dense_t.shape[0] > i_dense:
        i_dense = _dense(md, sp, span, is_last, slack, dense_t, dense_buf, i_dense)
    return n_st, i_dense, s_anchor


@njit(cache=True)
def _start(md, x0, v0, th_start, phi_A, sig_start, c):
    """Where the run starts (:data:`At`), its phase and sliding sign.

    Default rule: stick iff v_rel = 0 and |f_req| <= 1 (and the sticking phase
    lasts); ``sig_start = +-1`` starts sliding in that direction when v_rel = 0.
    ``c``: a constant force beside the model's in f_req (a hysteretic spring's).
    """
    sth = math.sin(th_start)
    cth = math.cos(th_start)
    sps, cps = _psi_trig(md, sth, cth, math.sin(phi_A), math.cos(phi_A))
    at = At(0, th_start, sth, cth, phi_A, sps, cps, x0, v0)
    w = v0 - md.a_om * cth
    f0 = f_req_trig(md, x0, sth, cth, sps, cps)
    if c != 0.0:
        f0 += c
    if w == 0.0 and sig_start != 0.0:
        return at, PHASE_SLIDE, sig_start
    if w == 0.0 and abs(f0) <= 1.0:
        b0 = 1.0 if f0 > 0.0 else -1.0
        if abs(f0) >= 1.0 - md.edge and b0 * f_req_rate_trig(md, sth, cth, sps, cps) > 0.0:
            return at, PHASE_SLIDE, -b0  # on |f_req| = 1 moving outward: slides at once
        return at, PHASE_STICK, 0.0
    if w == 0.0:
        return at, PHASE_SLIDE, -1.0 if f0 > 0.0 else 1.0
    return at, PHASE_SLIDE, 1.0 if w > 0.0 else -1.0


@njit(cache=True)
def _abs_time(at, th_start, om):
    """Absolute time tau at ``at`` (runs start at forcing phase ``th_start``)."""
    return ((at.k * TWO_PI - th_start) + at.th) / om


@njit(cache=True, inline='always')
def _phase_end(md, phase, at, sig, s_max, root_tol):
    """Where the current phase ends (closed form or search).

    Returns (s_len, ST_* outcome, evaluations, the phase's :data:`Span` pieces lam,
    cst, y0, y1; for sticking: the boundary b and sin, cos at the end; for sliding:
    whether the end is a touch and the search's point there).
    """
    if phase == PHASE_STICK:
        lam = at.x - md.a * at.sth
        s_len, b, out, ne, sin_e, cos_e = stick_end(md, at, lam, s_max, root_tol)
        return s_len, out, ne, lam, 0.0, 0.0, 0.0, b, sin_e, cos_e, False, dp.blank_point(s_len)
    s_len, out, touch, ne, pe, cst, y0, y1 = _slide_end(md, at, sig, s_max, root_tol)
    return s_len, out, ne, 0.0, cst, y0, y1, 0.0, 0.0, 0.0, touch, pe


@njit(cache=True, inline='always')
def _event_at_end(md, phase, at, sig, out, s_len, lam, cst, y0, y1, b, sin_e, cos_e, touch, pe,
                  s_anchor, J, cnt, want_jac):
    """The end of a phase (not at the horizon): where the driver is, the phase and sign
    that follow, and the event code (-1: a continued phase, no event).

    With ``want_jac`` J is advanced from ``s_anchor`` over the rest of the phase and
    the event's saltation applied; ``cnt`` counts stick starts, reversals and time
    sticking.
    """
    code = -1
    if phase == PHASE_STICK:
        cnt[2] += s_len
        at = _after_stick(md, at, lam, s_len, sin_e, cos_e)
        if want_jac:
            advance_tangent(J, phase == PHASE_SLIDE, s_len - s_anchor, 1.0, 0.0, 0.0, 1.0)
        if out == ST_FOUND:
            sig = -b
            phase = PHASE_SLIDE
            code = EV_STICK_END
            if want_jac:
                _stick_end_saltation(md, at, b, J)
        return at, phase, sig, code
    at = _after_slide(md, at, pe, s_len, cst, y0, y1)
    if want_jac:
        if s_anchor == 0.0:  # the basis at the end is at hand
            z = md.zeta
            advance_tangent(J, phase == PHASE_SLIDE, s_len, pe.c + z * pe.ss, pe.ss, -pe.ss,
                            pe.c - z * pe.ss)
        else:
            _flow(phase, s_len - s_anchor, J, md)
    if out != ST_FOUND:
        return at, phase, sig, code
    # the event *is* v_rel = 0: put v on the support's velocity
    at = At(at.k, at.th, at.sth, at.cth, at.ps, at.sps, at.cps, at.x, md.a_om * at.cth)
    code, sig_new, f_req = _slide_end_event(md, at, sig, touch, 0.0)
    if want_jac:
        _slide_end_saltation(md, code, f_req, sig, sig_new, J)
    if code == EV_STICK_START:
        phase = PHASE_STICK
        cnt[0] += 1.0
    else:
        cnt[1] += 1.0
    return at, phase, sig_new, code


@njit(cache=True)
def _write_final(final_buf, t, at, phase, sig, n_events, n_evals, last, max_abs_se):
    """The final-state record (layout ``engine.FINAL_*``)."""
    final_buf[FINAL_T] = t
    final_buf[FINAL_X] = at.x
    final_buf[FINAL_V] = at.v
    final_buf[FINAL_PHASE] = phase
    final_buf[FINAL_SIGN] = sig
    final_buf[FINAL_EVENTS] = n_events
    final_buf[FINAL_EVALS] = n_evals
    final_buf[FINAL_LAST_SLIDE_END_X] = last[0]
    final_buf[FINAL_LAST_SLIDE_END_CODE] = last[1]
    final_buf[FINAL_MAX_ABS_SLIDE_END_X] = max_abs_se


#: The yielding spring of one run (:func:`make_spring`): ``on`` (``0 < alpha < 1`` and a
#: finite ``u_y``), ``alpha``, ``u_y``, ``sk = sqrt(alpha)``; ``my`` the model of its
#: yielding sticking phases (stiffness alpha in f_req) and ``ms`` of its yielding sliding
#: phases, in the time ``s' = sk s``: ``x'' + 2 (zeta / sk)(x' - x_A') + u = (f - c) /
#: alpha``, the extended model with rates / sk and forces / alpha; ``one`` (one rate
#: while sticking: closed forms) with ``u = lam + R sin(theta + delta)`` there (``ru``,
#: ``cdu``, ``sdu``, ``delu``: R, cos, sin of delta, delta).
Spring = namedtuple("Spring", ["on", "alpha", "u_y", "sk", "my", "ms", "one", "ru", "cdu",
                               "sdu", "delu"])
# A sliding phase searches the spring's signals first over this much of its local time
# (a free period), then the contact's up to the spring's event: the contact's search
# then never walks past a yield start or end; past the window, the contact's first.
SPRING_WINDOW = TWO_PI


@njit(cache=True)
def make_spring(md, alpha, u_y, phase0, phi_A):
    """The :data:`Spring` of ``(alpha, u_y)`` beside the model ``md`` (off: ``md`` twice)."""
    if not (0.0 < alpha < 1.0 and math.isfinite(u_y)):
        return Spring(False, 1.0, math.inf, 1.0, md, md, False, 0.0, 1.0, 0.0, 0.0)
    sk = math.sqrt(alpha)
    my = make_model(md.a, md.om, md.eta, md.zeta, md.a_A, md.om_A, phase0, phi_A, alpha)
    ms = make_model(md.a, md.om / sk, md.eta / alpha, md.zeta / sk, md.a_A, md.om_A / sk,
                    phase0, phi_A, 1.0)
    ru, cdu, sdu, delu = ds.stick_rate_form(md.a, md.a_A, md.same, md.cd, md.sd)
    return Spring(True, alpha, u_y, sk, my, ms, not md.two, ru, cdu, sdu, delu)


@njit(cache=True)
def _rescaled(at, f):
    """``at`` with its velocity times ``f`` (into or out of a yielding slide's time)."""
    return At(at.k, at.th, at.sth, at.cth, at.ps, at.sps, at.cps, at.x, at.v * f)


@njit(cache=True)
def _at_fresh(md, at, s, x, v):
    """Where the driver is ``s`` into a phase from ``at``, at state (x, v) (fresh trig)."""
    dk, th = wrap_phase(at.th + md.om * s)
    sth = math.sin(th)
    cth = math.cos(th)
    ps = at.ps
    if md.same:
        sps, cps = _psi_trig(md, sth, cth, at.sps, at.cps)
    else:
        _, ps = wrap_phase(ps + md.om_A * s)
        sps = math.sin(ps)
        cps = math.cos(ps)
    return At(at.k + dk, th, sth, cth, ps, sps, cps, x, v)


@njit(cache=True)
def _spring_merge(s_c, out, s_y, st_y, which, tie):
    """The phase's end from the contact's (s_c, ST_* out) and the spring's search.

    The contact's event wins a tie, within ``tie`` (4 root tolerances, the engine's
    element order: the other event is then decided by how its signal leaves zero in
    the next phase).  Returns (s, out, which): ``which`` the spring's event
    (``damped_spring.YS_*``) or 0.
    """
    if st_y == dp.Z_DEGENERATE:
        return s_y, ST_DEGENERATE, 0
    if st_y == dp.Z_ROOT or st_y == dp.Z_TOUCH:
        if s_y < s_c - tie or (s_y <= s_c and out != ST_FOUND):
            return s_y, ST_FOUND, which
    elif st_y == dp.Z_BUDGET and s_y < s_c:
        return s_y, ST_CONTINUE, 0
    return s_c, out, 0


@njit(cache=True)
def _spring_stick_yield(md, sp, at, z, rho, s_hi, root_tol):
    """The spring's event while stuck, in ``(0, s_hi]``: (s, Z_* status, which, evaluations).

    One rate: closed forms (:func:`damped_spring.stick_levels_closed`,
    :func:`damped_spring.stick_unyield_closed`) unless the elastic spring sits on the
    yield surface (just after a yield end), where the search decides how it leaves;
    two rates: the search.  Status ``Z_HORIZON`` with ``s = inf`` when an elastic
    spring can never yield while stuck.
    """
    if rho == 0.0:
        if sp.one and abs(z) < sp.u_y:
            dth, side = ds.stick_levels_closed(z, sp.u_y, sp.ru, sp.cdu, sp.sdu, sp.delu,
                                               at.th, at.sth, at.cth)
            if dth == math.inf:
                return math.inf, dp.Z_HORIZON, 0, 0
            s = dth / md.om
            if s > s_hi:
                return s_hi, dp.Z_HORIZON, 0, 0
            return s, dp.Z_ROOT, ds.YS_UP if side > 0.0 else ds.YS_DOWN, 0
        up, dn, up_can, dn_can = ds.stick_levels(md.dm, z, sp.u_y, md.a, md.om, at.sth,
                                                 at.cth, md.a_A, md.om_A, at.sps, at.cps)
        if not (up_can or dn_can):
            return math.inf, dp.Z_HORIZON, 0, 0  # never yields (one rate: exact)
        s, st, k, ne = ds.first_of(up, up_can, dn, dn_can, 0.0, s_hi, root_tol)
        return s, st, ds.YS_UP if k == 1 else ds.YS_DOWN, ne
    if sp.one:
        s = ds.stick_unyield_closed(rho, sp.ru, sp.cdu, sp.sdu, at.sth, at.cth) / md.om
        if s > s_hi:
            return s_hi, dp.Z_HORIZON, 0, 0
        return s, dp.Z_ROOT, ds.YS_END, 0
    sg, base = ds.stick_unyield(md.dm, rho, md.a, md.om, at.sth, at.cth, md.a_A, md.om_A,
                                at.sps, at.cps)
    if not (base > 0.0):  # u' = 0 (or inward) at the start: elastic at once
        return 0.0, dp.Z_ROOT, ds.YS_END, 0
    s, st, ne = ds.search(sg, 0.0, s_hi, root_tol)
    return s, st, ds.YS_END, ne


@njit(cache=True, inline='always')
def _spring_stick_end(md, sp, at, z, rho, s_max, root_tol):
    """End of a sticking phase with the spring: (s_len, out, evaluations, lam, b, sin, cos,
    which).  Elastic: f_req has the spring's offset ``(1 - alpha)(z - u)``; yielding:
    stiffness alpha and the offset ``(1 - alpha) rho u_y``.  ``s_len = inf`` (sticking
    for ever) only when the spring can never fire either."""
    al = sp.alpha
    lam = at.x - md.a * at.sth
    if rho == 0.0:
        m = md
        lam_f = lam + (1.0 - al) * (z - (at.x - md.a_A * at.sps))
    else:
        m = sp.my
        lam_f = al * lam + (1.0 - al) * rho * sp.u_y
    s_c, b, out, ne, sin_e, cos_e = stick_end(m, at, lam_f, s_max, root_tol)
    if out == ST_DEGENERATE:
        return s_c, out, ne, lam, b, sin_e, cos_e, 0
    s_y, st_y, which, n2 = _spring_stick_yield(md, sp, at, z, rho,
                                               s_max if out == ST_HORIZON else s_c, root_tol)
    if s_c == math.inf and s_y != math.inf:
        s_c = s_max  # it yields later: not sticking for ever
    s_len, out2, which = _spring_merge(s_c, out, s_y, st_y, which, 4.0 * root_tol)
    return s_len, out2, ne + n2, lam, b, sin_e, cos_e, which


@njit(cache=True)
def _spring_signals(md, sp, m, atm, at, z, rho, y0, y1, s0, s_hi, tol):
    """The spring's event in ``(s0, s_hi]`` of a sliding phase of model ``m`` (local time):
    (s, Z_* status, which, evaluations)."""
    h_s = m.pr - m.a_A  # x_p - x_A = h_s sin(psi) + h_c cos(psi)
    h_c = m.pi
    if rho == 0.0:
        up_can, dn_can = ds.slide_reach(z, sp.u_y, y0, y1, h_s, h_c, at.sps, at.cps)
        if not (up_can or dn_can):
            return s_hi, dp.Z_HORIZON, 0, 0
        up, dn, up_can, dn_can = ds.slide_levels(m.dm, z, sp.u_y, y0, y1, h_s, h_c, m.om_A,
                                                 at.sps, at.cps)
        s, st, k, ne = ds.first_of(up, up_can, dn, dn_can, s0, s_hi, tol)
        return s, st, ds.YS_UP if k == 1 else ds.YS_DOWN, ne
    du0 = (at.v - md.a_A * md.om_A * at.cps) / sp.sk  # u' (exactly 0 where v = x_A')
    sg = ds.slide_unyield(m.dm, rho, du0, y0, y1, h_s, h_c, m.om_A, at.sps, at.cps)
    s, st, ne = ds.search(sg, s0, s_hi, tol)
    return s, st, ds.YS_END, ne


@njit(cache=True, inline='always')
def _spring_slide_end(md, sp, at, sig, z, rho, s_max, root_tol):
    """End of a sliding phase with the spring: (s_len, out, touch, evaluations, point,
    cst, y0, y1, which, s_loc).  A yielding slide is searched in its rescaled time
    (``s_loc = sk s_len``; cst, y0, y1 and the point are its own).  The spring's
    signals first over :data:`SPRING_WINDOW`, the contact's up to the spring's event
    (or the horizon), then the spring's past the window up to the contact's."""
    al = sp.alpha
    if rho == 0.0:
        m = md
        f = 1.0
        c = (1.0 - al) * (z - (at.x - md.a_A * at.sps))
    else:
        m = sp.ms
        f = sp.sk
        c = (1.0 - al) * rho * sp.u_y / al
    atm = at if rho == 0.0 else _rescaled(at, 1.0 / f)
    cst, y0, y1, sg, ok = slide_setup(m, atm, sig, c)
    if not ok:
        return 0.0, ST_DEGENERATE, False, 0, dp.blank_point(0.0), cst, y0, y1, 0, 0.0
    tol = root_tol * f
    s_m = s_max * f
    win = min(s_m, SPRING_WINDOW)
    s_y, st_y, which, ne = _spring_signals(md, sp, m, atm, at, z, rho, y0, y1, 0.0, win, tol)
    spring_hit = st_y != dp.Z_HORIZON
    tie = 4.0 * tol
    s_c, st, n1, pe = dp.find_zero(sg, 0.0, min(s_y + tie, s_m) if spring_hit else s_m, tol)
    ne += n1
    if st == dp.Z_DEGENERATE:
        return s_c / f, ST_DEGENERATE, False, ne, pe, cst, y0, y1, 0, s_c
    if st == dp.Z_HORIZON:
        out = ST_HORIZON
    elif st == dp.Z_BUDGET:
        out = ST_CONTINUE
    else:
        out = ST_FOUND
    if not spring_hit and s_c > win:
        s_y, st_y, which, n2 = _spring_signals(md, sp, m, atm, at, z, rho, y0, y1, win, s_c,
                                               tol)
        ne += n2
    if spring_hit and out == ST_HORIZON:
        out = ST_CONTINUE  # the contact's search stopped at the spring's event
    if st_y == dp.Z_BUDGET and s_y <= s_c:
        return s_y / f, ST_CONTINUE, False, ne, pe, cst, y0, y1, 0, s_y
    s_loc, out2, which = _spring_merge(s_c, out, s_y, st_y, which, tie)
    return s_loc / f, out2, st == dp.Z_TOUCH, ne, pe, cst, y0, y1, which, s_loc


@njit(cache=True, inline='always')
def _spring_event_at_end(md, sp, phase, at, sig, out, s_len, s_loc, lam, cst, y0, y1, b, sin_e,
                         cos_e, touch, pe, which, z, rho):
    """The end of a phase with the spring (not at the horizon): (at, phase, sig, code, z,
    rho), code -1 for a continued phase.

    Transitions as the engine's (``kernels/pwl/elements/hysteretic_spring.py``): at a
    yield start z is set to +-u_y; at a yield end the spring is elastic again and a
    sliding block's u' = 0 is made exact (v = x_A').  Contact events as the extended
    model's, with the spring's force in f_req.
    """
    code = -1
    u0 = at.x - md.a_A * at.sps
    fresh = which != ds.YS_NONE or out != ST_FOUND  # not at the contact's event
    if phase == PHASE_STICK:
        if fresh:
            th_e = at.th + md.om * s_len
            sin_e = math.sin(th_e)
            cos_e = math.cos(th_e)
        at = _after_stick(md, at, lam, s_len, sin_e, cos_e)
        if which == ds.YS_NONE and out == ST_FOUND:
            sig = -b
            phase = PHASE_SLIDE
            code = EV_STICK_END
    else:
        m = md if rho == 0.0 else sp.ms
        f = 1.0 if rho == 0.0 else sp.sk
        atm = at if rho == 0.0 else _rescaled(at, 1.0 / f)
        if fresh:
            x, v = slide_xv(s_loc, m, _psi(m, atm.th, atm.ps), cst, y0, y1)
            atm = _at_fresh(m, atm, s_loc, x, v)
        else:
            atm = _after_slide(m, atm, pe, s_loc, cst, y0, y1)
        at = atm if rho == 0.0 else _rescaled(atm, f)
        if which == ds.YS_NONE and out == ST_FOUND:
            # the event *is* v_rel = 0: put v on the support's velocity
            at = At(at.k, at.th, at.sth, at.cth, at.ps, at.sps, at.cps, at.x, md.a_om * at.cth)
            if rho == 0.0:
                code, sig, _ = _slide_end_event(md, at, sig, touch,
                                                (1.0 - sp.alpha) * (z - u0))
            else:
                code, sig, _ = _slide_end_event(sp.my, at, sig, touch,
                                                (1.0 - sp.alpha) * rho * sp.u_y)
            if code == EV_STICK_START:
                phase = PHASE_STICK
    if rho == 0.0:
        z += (at.x - md.a_A * at.sps) - u0  # elastic: z - u is constant
    if which == ds.YS_UP or which == ds.YS_DOWN:
        rho = 1.0 if which == ds.YS_UP else -1.0
        z = rho * sp.u_y
        code = EV_YIELD_START
    elif which == ds.YS_END:
        rho = 0.0
        code = EV_YIELD_END
        if phase == PHASE_SLIDE:
            at = At(at.k, at.th, at.sth, at.cth, at.ps, at.sps, at.cps, at.x,
                    md.a_A * md.om_A * at.cps)
    return at, phase, sig, code, z, rho


@njit(cache=True)
def _spring_start(md, sp, x0, v0, z0, th_start, phi_A, sig_start):
    """The start with the spring: (at, phase, sig, rho).  Yielding iff |z0| = u_y and
    z0 u'(0) > 0 (the engine's rule); the contact's rule with the spring's force."""
    rho = 0.0
    if sp.on and abs(z0) == sp.u_y and z0 * (v0 - md.a_A * md.om_A * math.cos(phi_A)) > 0.0:
        rho = 1.0 if z0 > 0.0 else -1.0
    if not sp.on:
        at, phase, sig = _start(md, x0, v0, th_start, phi_A, sig_start, 0.0)
    elif rho == 0.0:
        u0 = x0 - md.a_A * math.sin(phi_A)
        at, phase, sig = _start(md, x0, v0, th_start, phi_A, sig_start,
                                (1.0 - sp.alpha) * (z0 - u0))
    else:
        at, phase, sig = _start(sp.my, x0, v0, th_start, phi_A, sig_start,
                                (1.0 - sp.alpha) * rho * sp.u_y)
    return at, phase, sig, rho


@njit(cache=True)
def run_point_ext(a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th_start, sig_start, k_end,
                  th_end, k_rec, th_rec, root_tol, max_events, max_store, ev_buf, se_buf,
                  st_phase, st_buf, dense_t, dense_buf, final_buf, jac_buf, cnt_buf):
    """Simulate one point of the extended model (arguments as ``engine.run_point``).

    ``phi_A`` is the phase of A at tau = 0.  Phases continued past a search budget
    (no event) count against ``max_events`` too, so every run ends.  The event and
    slide-end buffers double inside the run up to ``max_store`` rows (no growth
    when it is not larger than their length), so one pass serves any number of
    events; ``n_ev`` and ``n_se`` count the events in the window past a full
    buffer too.

    Returns
    -------
    status, n_ev, n_se, n_st, n_dense, events, slide_ends
        As ``engine.run_point`` (the buffers: the ones passed, or grown copies).
    """
    md = make_model(a, om, eta, zeta, a_A, om_A, th_start, phi_A, 1.0)
    return _drive(md, None, phi_A, x0, v0, 0.0, th_start, sig_start, k_end, th_end, k_rec,
                  th_rec, root_tol, max_events, max_store, ev_buf, se_buf, st_phase, st_buf,
                  dense_t, dense_buf, final_buf, jac_buf, cnt_buf)


@njit(cache=True)
def run_point_spring(a, om, eta, zeta, a_A, om_A, phi_A, alpha, u_y, z0, x0, v0, th_start,
                     sig_start, k_end, th_end, k_rec, th_rec, root_tol, max_events,
                     max_store, ev_buf, se_buf, st_phase, st_buf, dense_t, dense_buf,
                     final_buf):
    """:func:`run_point_ext` with a bilinear hysteretic spring (``docs/physics.md``).

    ``alpha`` in (0, 1) (``alpha = 0``, no oscillator while yielding, is left to the
    engine of ``kernels/pwl``), yield displacement ``u_y > 0`` (``inf``: the extended
    model), plastic part ``z0`` at tau = 0 (``|z0| <= u_y``).  The same driver and
    buffers, with the spring's columns where the buffers have them: events ``(t, x, v,
    code, z)`` (codes 3 yield_start, 4 yield_end as the engine's), sections ``(x, v,
    z)``, dense samples ``(x, v, sticking, z)``; ``final_buf`` of
    ``N_FINAL_SPRING`` entries adds z and rho (0 elastic, +-1 yielding).  No tangent
    maps: the analyses on (x, v, z) stay on the engine.

    Returns
    -------
    status, n_ev, n_se, n_st, n_dense, events, slide_ends
        As :func:`run_point_ext`; ``RUN_BAD_INPUT`` for alpha outside (0, 1], a
        ``u_y`` that is not positive or ``|z0| > u_y``.
    """
    md = make_model(a, om, eta, zeta, a_A, om_A, th_start, phi_A, 1.0)
    sp = make_spring(md, alpha, u_y, th_start, phi_A)
    if not (0.0 < alpha <= 1.0 and u_y > 0.0 and abs(z0) <= u_y):
        final_buf[FINAL_T] = 0.0
        return RUN_BAD_INPUT, 0, 0, 0, 0, ev_buf, se_buf
    if not sp.on:  # alpha = 1 or u_y = inf: the extended model's own loop
        return _drive(md, None, phi_A, x0, v0, z0, th_start, sig_start, k_end, th_end, k_rec,
                      th_rec, root_tol, max_events, max_store, ev_buf, se_buf, st_phase,
                      st_buf, dense_t, dense_buf, final_buf, np.empty((0, 2, 2)),
                      np.empty((0, 3)))
    return _drive(md, sp, phi_A, x0, v0, z0, th_start, sig_start, k_end, th_end, k_rec,
                  th_rec, root_tol, max_events, max_store, ev_buf, se_buf, st_phase, st_buf,
                  dense_t, dense_buf, final_buf, np.empty((0, 2, 2)), np.empty((0, 3)))


@njit(cache=True)
def _drive(md, sp, phi_A, x0, v0, z0, th_start, sig_start, k_end, th_end, k_rec, th_rec,
           root_tol, max_events, max_store, ev_buf, se_buf, st_phase, st_buf, dense_t,
           dense_buf, final_buf, jac_buf, cnt_buf):
    """The event loop of :func:`run_point_ext` and :func:`run_point_spring`.

    ``sp`` is a :data:`Spring` that is on (its phases and events) or None (the
    extended model): numba prunes every ``sp is None`` branch when it compiles, so the
    extended model's compiled loop is today's, with no spring code in it.
    """
    om = md.om
    want_jac = jac_buf.shape[0] > 0
    want_samples = st_buf.shape[0] > 0 or dense_t.shape[0] > 0
    J = np.eye(2)  # tangent map since the last stroboscopic sample
    cnt = np.zeros(3)  # stick starts, reversals, time sticking since the last sample
    st_k_first = k_rec if st_phase >= th_rec else k_rec + 1
    if sp is None:
        at, phase, sig = _start(md, x0, v0, th_start, phi_A, sig_start, 0.0)
        rho = 0.0
    else:
        at, phase, sig, rho = _spring_start(md, sp, x0, v0, z0, th_start, phi_A, sig_start)
    z = z0
    status = RUN_OK
    if sp is not None:
        if want_jac:
            status = RUN_BAD_INPUT  # tangent maps of the yielding spring: the engine's
    # counters typed int64 from the start (a literal 0 would first compile the helpers
    # they are passed to for Literal[int](0), then again for int64)
    n_ev = n_se = n_st = i_dense = n_events = n_evals = np.int64(0)
    last = (math.nan, -1.0)  # x and code of the last slide end
    max_abs_se = math.nan
    tau0 = 0.0
    done = status != RUN_OK
    while not done:
        # the buffers grow out here only (engine.grow_buffers: an array variable
        # reassigned inside the event loop, or passed to a call there, would be
        # reference-counted on every event)
        ev_buf, se_buf, ev_cap, se_cap = grow_buffers(ev_buf, se_buf, n_ev, n_se, max_store)
        while True:
            if n_ev == ev_cap or n_se == se_cap:
                break  # room for one more event first
            tau0 = _abs_time(at, th_start, om)
            s_max = max(0.0, ((k_end - at.k) * TWO_PI + (th_end - at.th)) / om)
            # -- where does this phase end? (closed form / search) --
            which = 0
            s_loc = 0.0
            if sp is None:
                s_len, out, ne, lam, cst, y0, y1, b, sin_e, cos_e, touch, pe = _phase_end(
                    md, phase, at, sig, s_max, root_tol)
            else:
                if phase == PHASE_STICK:
                    s_len, out, ne, lam, b, sin_e, cos_e, which = _spring_stick_end(
                        md, sp, at, z, rho, s_max, root_tol)
                    cst = y0 = y1 = 0.0
                    touch = False
                    pe = dp.blank_point(s_len)
                else:
                    s_len, out, touch, ne, pe, cst, y0, y1, which, s_loc = _spring_slide_end(
                        md, sp, at, sig, z, rho, s_max, root_tol)
                    lam = b = sin_e = cos_e = 0.0
            n_evals += ne
            if out == ST_DEGENERATE:
                status = RUN_DEGENERATE
                done = True
                break
            # -- samples inside the phase; the last one owns the horizon --
            span = Span(phase, at.k, at.th, tau0, _psi(md, at.th, at.ps),
                        s_max if out == ST_HORIZON else s_len, lam, cst, y0, y1,
                        rho != 0.0 and phase == PHASE_SLIDE, z, rho)
            s_anchor = 0.0
            if want_samples:
                n_st, i_dense, s_anchor = _sample(md, sp, span, out == ST_HORIZON, st_phase,
                                                  st_k_first, st_buf, n_st, dense_t, dense_buf,
                                                  i_dense, jac_buf, J, cnt_buf, cnt)
            if out == ST_HORIZON:
                if s_len == math.inf:
                    status = RUN_STUCK_FOREVER
                x_f, v_f = _state_in(md, sp, span, s_max, at.th + om * s_max)
                if sp is not None:
                    z = _z_in(md, sp, span, s_max, at.th + om * s_max)
                at = At(at.k, at.th, at.sth, at.cth, at.ps, at.sps, at.cps, x_f, v_f)
                tau0 += s_max
                done = True
                break
            # -- the event at its end --
            if sp is not None:
                at, phase, sig, code, z, rho = _spring_event_at_end(
                    md, sp, phase, at, sig, out, s_len, s_loc, lam, cst, y0, y1, b, sin_e,
                    cos_e, touch, pe, which, z, rho)
            else:
                at, phase, sig, code = _event_at_end(md, phase, at, sig, out, s_len, lam, cst,
                                                     y0, y1, b, sin_e, cos_e, touch, pe,
                                                     s_anchor, J, cnt, want_jac)
            n_events += 1
            if code >= 0:
                slide_end = code == EV_STICK_START or code == EV_REVERSAL
                if slide_end:
                    last = (at.x, float(code))
                if at.k > k_rec or (at.k == k_rec and at.th >= th_rec):
                    if slide_end and not (abs(at.x) <= max_abs_se):
                        max_abs_se = abs(at.x)
                    t_ev = _abs_time(at, th_start, om)
                    # stored here, not in a helper (engine.run_point: the buffers are
                    # reassigned when they grow); rows past a buffer are counted
                    if ev_buf.shape[0] > 0:
                        if n_ev < ev_buf.shape[0]:
                            ev_buf[n_ev, 0] = t_ev
                            ev_buf[n_ev, 1] = at.x
                            ev_buf[n_ev, 2] = at.v
                            ev_buf[n_ev, 3] = code
                            if ev_buf.shape[1] > 4:
                                ev_buf[n_ev, 4] = z
                        n_ev += 1
                    if slide_end and se_buf.shape[0] > 0:
                        if n_se < se_buf.shape[0]:
                            se_buf[n_se, 0] = t_ev
                            se_buf[n_se, 1] = at.x
                            se_buf[n_se, 2] = code
                        n_se += 1
            if n_events >= max_events:
                status = RUN_EVENT_BUDGET
                tau0 = _abs_time(at, th_start, om)
                done = True
                break
    _write_final(final_buf, tau0, at, phase, sig, n_events, n_evals, last, max_abs_se)
    if sp is not None:
        if final_buf.shape[0] >= N_FINAL_SPRING:
            final_buf[FINAL_Z] = z
            final_buf[FINAL_RHO] = rho
    return status, n_ev, n_se, n_st, i_dense, ev_buf, se_buf


@njit(cache=True)
def _batch_point_ext(i, a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                     max_events, buf):
    """Run point ``i`` of an extended-model batch into its rows of ``buf`` (``BatchBuffers``)."""
    # max_store 0: the batch's buffers never grow (n_se past them flags truncation)
    st, n_ev, n_se, n_st, n_d, _, _ = run_point_ext(
        a[i], om[i], eta[i], zeta[i], a_A[i], om_A[i], phi_A[i], x0[i], v0[i], th0[i], 0.0,
        win.k_end, win.th_end, win.k_rec, win.th_rec, root_tol, max_events, 0,
        np.empty((0, 4)), buf.se[i], win.st_phase, buf.st[i], np.empty(0), np.empty((0, 3)),
        buf.final[i], buf.jac[i], buf.cnt[i])
    buf.n_se[i] = n_se
    buf.status[i] = st


@njit(cache=True, parallel=True)
def run_batch_ext(a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol, max_events,
                  buf):
    """Many points of the extended model in parallel (contract of ``engine.run_batch``)."""
    for i in prange(a.shape[0]):
        _batch_point_ext(i, a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                         max_events, buf)


@njit(cache=True, nogil=True)
def run_batch_ext_serial(a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                         max_events, buf):
    """:func:`run_batch_ext` on the calling thread, GIL released (``engine.run_batch_serial``)."""
    for i in range(a.shape[0]):
        _batch_point_ext(i, a, om, eta, zeta, a_A, om_A, phi_A, x0, v0, th0, win, root_tol,
                         max_events, buf)
