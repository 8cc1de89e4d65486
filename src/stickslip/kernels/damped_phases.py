"""Exact phases of the extended model: dashpot ``zeta`` and a moving spring support A.

Dimensionless model (derivations in ``docs/physics.md``, section "Beyond the paper")::

    x'' + 2 zeta (x' - x_A') + (x - x_A) = f,
    x_B = a sin(theta),  theta = Omega tau + phase0,
    x_A = a_A sin(psi),  psi = Omega_A tau + phi_A.

*Sliding* (``f = -eta sig``): ``x = -eta sig + y + x_p`` with ``x_p = Im(P e^{i psi})``,
``P = a_A (1 + 2 i zeta Omega_A) / (1 - Omega_A^2 + 2 i zeta Omega_A)`` the forced
response to the spring support, and ``y`` a free damped oscillation.  Its propagator
is written with ``C = cos(w s)``, ``S = sin(w s) / w`` (``w^2 = 1 - zeta^2``; cosh/sinh
when over-damped), which are entire functions of ``1 - zeta^2``: no division by
``w`` that cancels, continuous through critical damping.

*Sticking* (``x = x_B + lam``): ``f_req = P_B sin(theta) + Q_B cos(theta) + lam
- a_A sin(psi) - 2 zeta a_A Omega_A cos(psi)`` with ``P_B = a (1 - Omega^2)``,
``Q_B = 2 zeta a Omega``.  One frequency (``a_A = 0`` or ``Omega_A = Omega``): the
arcsin closed form of ``_phases.stick_end_phase`` after a phase shift.  Two
frequencies: the never-skip safe-step search of :func:`first_zero`.

Both searches work on a *signal* ``g(s) = base + sgn * (Dy'(s) + sum_k D h_k(s))``:
a free damped oscillation's velocity increment ``Dy' = y'(s) - y'(0)`` plus up to two
harmonic increments ``D h_k = p_k sin(w_k s) - 2 q_k sin^2(w_k s / 2)``, all O(s) as
``s -> 0`` (no cancellation right after an event).  The signal's coefficients live
in a float64 array (layout ``CF_*``), scaled to O(1) by the caller.
"""

import math

from .cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit  # noqa: E402

EPS = 2.220446049250313e-16

# Outcomes of first_zero (the same meanings as the SLIDE_* codes of _phases).
Z_ROOT = 0  # a transversal zero (or, for a phase starting on g = 0 moving out, s = 0)
Z_HORIZON = 1  # no zero before the horizon
Z_BUDGET = 2  # safe-step budget spent at s (no zero before s: the caller continues)
Z_TOUCH = 3  # g touched zero tangentially (only reported when touches end the phase)
Z_DEGENERATE = 4  # g cannot leave zero, or a touch of higher order than two

# Safe steps per call.  A safe step is at least ~sqrt(2 g / B2): about a radian of
# the fastest frequency while g is of its own scale, so 100000 steps cover
# thousands of forcing periods; past that the caller continues the same phase
# from the point reached (a clear, bounded outcome per call).
MAX_SAFE_STEPS = 100000
# Safeguarded Newton iterations once bracketed (bisection fallback halves the
# bracket each time: 200 reach any tolerance from any bracket below 2**150).
MAX_REFINE_STEPS = 200

# Layout of a signal's coefficient array.
(CF_ZETA, CF_BASE, CF_SGN, CF_Y0, CF_Y1, CF_W1, CF_P1, CF_Q1, CF_W2, CF_P2, CF_Q2, CF_Q,
 CF_RT, CF_K3, CF_K4, CF_HOM, CF_B2H, CF_B3H) = range(18)
N_CF = 18


@njit(cache=True)
def damped_basis(s, zeta, q, rt):
    """``(e^{-zeta s} C, e^{-zeta s} S, e^{-zeta s} C - 1)`` of the free damped oscillator.

    ``q = 1 - zeta^2`` (computed by the caller as ``(1 - zeta)(1 + zeta)``), ``rt =
    sqrt(|q|)``.  ``C = cos(rt s)``, ``S = sin(rt s)/rt`` when under-damped,
    ``cosh``/``sinh`` when over-damped, ``1, s`` at ``q = 0``: each branch is the
    same power series in ``q s^2``, so nothing cancels near critical damping.  The
    third value is computed as ``expm1(-zeta s) C + (C - 1)`` with ``C - 1 = -+2
    sin(h)^2``: accurate (relative) for tiny ``s``.
    """
    if q > 0.0:
        ws = rt * s
        h = math.sin(0.5 * ws)
        cc = math.cos(ws)
        ss = math.sin(ws) / rt
        cm1 = -2.0 * h * h
    elif q == 0.0:
        cc = 1.0
        ss = s
        cm1 = 0.0
    else:
        ks = rt * s
        if ks > 1.0:
            # cosh/sinh would overflow for long phases while e^{-zeta s} underflows:
            # use the two decay rates zeta -+ rt, with zeta - rt = 1 / (zeta + rt)
            # (free of cancellation).  e1 >= e^2 e2 here, so e1 - e2 keeps its digits
            # and c < 0.6, so c - 1 does too.
            e1 = math.exp(-s / (zeta + rt))
            e2 = math.exp(-(zeta + rt) * s)
            c = 0.5 * (e1 + e2)
            return c, 0.5 * (e1 - e2) / rt, c - 1.0
        h = math.sinh(0.5 * ks)
        cc = math.cosh(ks)
        ss = math.sinh(ks) / rt
        cm1 = 2.0 * h * h
    e = math.exp(-zeta * s)
    return e * cc, e * ss, math.expm1(-zeta * s) * cc + cm1


@njit(cache=True)
def free_state(s, zeta, q, rt, y0, y1):
    """Free damped oscillation ``y'' + 2 zeta y' + y = 0`` from ``(y0, y1)``: (y, y')."""
    c, ss, _ = damped_basis(s, zeta, q, rt)
    return (c + zeta * ss) * y0 + ss * y1, -ss * y0 + (c - zeta * ss) * y1


@njit(cache=True)
def deriv_coeffs(zeta):
    """Bounds ``|y''' | <= K3 R`` and ``|y''''| <= K4 R`` with ``R = hypot(y, y')``.

    From ``y'' = -2 zeta y' - y``: ``y''' = (4 zeta^2 - 1) y' + 2 zeta y`` and
    ``y'''' = (4 zeta - 8 zeta^3) y' + (1 - 4 zeta^2) y`` (Cauchy-Schwarz).  ``R``
    never grows along a free oscillation (``d(R^2/2) = -2 zeta y'^2``), so the
    bounds at any point hold for the rest of the phase.
    """
    z2 = zeta * zeta
    return (math.hypot(4.0 * z2 - 1.0, 2.0 * zeta),
            math.hypot(4.0 * zeta - 8.0 * z2 * zeta, 1.0 - 4.0 * z2))


@njit(cache=True)
def signal(s, cf):
    """``g(s)``, ``g'(s)``, ``g''(s)`` of a signal, and ``R(s)`` of its free part."""
    sgn = cf[CF_SGN]
    dv = 0.0
    d1 = 0.0
    d2 = 0.0
    r = 0.0
    if cf[CF_HOM] != 0.0:
        zeta = cf[CF_ZETA]
        y0 = cf[CF_Y0]
        y1 = cf[CF_Y1]
        c, ss, cm1 = damped_basis(s, zeta, cf[CF_Q], cf[CF_RT])
        y = (c + zeta * ss) * y0 + ss * y1
        yp = -ss * y0 + (c - zeta * ss) * y1
        dv = -ss * y0 + (cm1 - zeta * ss) * y1  # y'(s) - y'(0), every term O(s)
        d1 = -2.0 * zeta * yp - y
        d2 = (4.0 * zeta * zeta - 1.0) * yp + 2.0 * zeta * y
        r = math.hypot(y, yp)
    for k in range(2):
        w = cf[CF_W1 + 3 * k]
        p = cf[CF_P1 + 3 * k]
        qq = cf[CF_Q1 + 3 * k]
        if p == 0.0 and qq == 0.0:
            continue
        sh = math.sin(0.5 * w * s)
        ch = math.cos(0.5 * w * s)
        sn = 2.0 * sh * ch
        cs = 1.0 - 2.0 * sh * sh
        dv += p * sn - 2.0 * qq * sh * sh
        d1 += w * (p * cs - qq * sn)
        d2 -= w * w * (p * sn + qq * cs)
    return cf[CF_BASE] + sgn * dv, sgn * d1, sgn * d2, r


@njit(cache=True)
def _bounds(cf, r):
    """Bounds on |g''| and |g'''| valid from the point where the free part has size r."""
    return cf[CF_K3] * r + cf[CF_B2H], cf[CF_K4] * r + cf[CF_B3H]


@njit(cache=True)
def _refine(lo, hi, cf, root_tol, touch_tol):
    """Safeguarded Newton on g in a bracket with g(lo) > 0 >= g(hi); (zero, evaluations)."""
    n_eval = 1
    x = lo
    gx, dx, _, _ = signal(x, cf)
    if gx <= 0.0:
        return lo, n_eval
    for _ in range(MAX_REFINE_STEPS):
        if dx < 0.0:
            xn = x - gx / dx
            if not (xn > lo and xn < hi):
                xn = 0.5 * (lo + hi)
        else:
            xn = 0.5 * (lo + hi)
        gn, dn, _, _ = signal(xn, cf)
        n_eval += 1
        step = abs(xn - x)
        if gn > 0.0:
            lo = xn
        else:
            hi = xn
        x = xn
        gx = gn
        dx = dn
        if step <= root_tol or hi - lo <= root_tol or gn == 0.0:
            break
        # g at its rounding level and a Newton correction below the tolerance: done
        if abs(gn) <= touch_tol and abs(gn) <= root_tol * abs(dn):
            break
    return x, n_eval


@njit(cache=True)
def _leave_zero(d1, d2, b2, b3):
    """From g = 0 with g' = d1 >= 0, g'' = d2: a step s > 0 and a proven lower bound of g(s).

    ``g(s) >= d1 s - B2 s^2/2`` (largest at ``s = d1/B2``) and, when ``d2 > 0``,
    ``g(s) >= d1 s + d2 s^2/2 - B3 s^3/6 >= s (d1 + d2 s/4)`` at ``s = 1.5 d2/B3``.
    """
    s = 0.0
    lower = 0.0
    if d1 > 0.0 and b2 > 0.0:
        s = d1 / b2
        lower = 0.5 * d1 * s
    if d1 >= 0.0 and d2 > 0.0 and b3 > 0.0:
        s2 = 1.5 * d2 / b3
        low2 = s2 * (d1 + 0.25 * d2 * s2)
        if low2 > lower:
            s = s2
            lower = low2
    return s, lower


@njit(cache=True)
def first_zero(cf, s0, s_max, root_tol, touch_ends):
    """First zero of a signal ``g`` (``g >= 0`` inside the phase) in ``(s0, s_max]``.

    ``s0 = 0`` is the start of the phase (which may sit on ``g = 0``); ``s0 > 0``
    resumes a search that certified ``g > 0`` on ``[0, s0]``.

    Never skips a zero: from a point with value ``g > 0``, slope ``g'`` and
    ``|g''| <= B2`` (``B2 = K3 R + sum w_k^2 amp_k``, refreshed at every step since
    R never grows), Taylor's lower bound ``g + g' t - B2 t^2/2`` stays positive up to
    its first root, which is the step.  When the upper bound ``g + g' t + B2 t^2/2``
    reaches zero a zero is bracketed and refined (safeguarded Newton).  Near a
    tangential approach (steps below ``1e-6 / w_max``) the minimum of g is located by
    Newton on g': a minimum at or below the rounding level ``64 eps`` is a touch.
    ``touch_ends`` says what a touch means: True (end of sliding: the block reaches
    the support's velocity, the phase ends, ``Z_TOUCH``) or False (end of sticking:
    a tangential touch of ``|f_req| = 1`` does not end sticking; the search steps
    past it with the third-order bound).  A phase starting on ``g = 0`` leaves it by
    the lower bound of its first non-zero derivative, or ends at once (``Z_ROOT``,
    ``s = 0``) when g' < 0 there.

    Returns
    -------
    s : float
        The zero, ``s_max`` (horizon), or the point reached (budget).
    status : int
        ``Z_ROOT``, ``Z_HORIZON``, ``Z_BUDGET``, ``Z_TOUCH`` or ``Z_DEGENERATE``.
    n_eval : int
        Signal evaluations spent.
    """
    touch_tol = 64.0 * EPS
    wmax = max(1.0, max(cf[CF_W1], cf[CF_W2]))
    if cf[CF_HOM] != 0.0:
        wmax = max(wmax, 1.0 + cf[CF_ZETA])
    step_floor = 1e-6 / wmax
    g, d, dd, r = signal(s0, cf)
    n_eval = 1
    b2, b3 = _bounds(cf, r)
    if b2 == 0.0:
        return s0, Z_DEGENERATE, n_eval
    s = s0
    if s0 > 0.0 and g <= 0.0:
        return s0, Z_ROOT, n_eval  # only at a zero exactly on the previous horizon
    if g <= 0.0:
        # the phase starts on g = 0 (an event): leave by the first non-zero derivative
        if d < 0.0 and d > -touch_tol:
            d = 0.0  # rounding of an exactly zero relative acceleration (eta = 1)
        if d < 0.0:
            if touch_ends:
                return g / -d, Z_ROOT, n_eval
            return 0.0, Z_ROOT, n_eval
        s, lower = _leave_zero(d, dd, b2, b3)
        if lower <= 0.0 or not (s > 0.0):
            return 0.0, Z_DEGENERATE, n_eval
        if s >= s_max:
            return s_max, Z_HORIZON, n_eval
        g, d, dd, r = signal(s, cf)
        n_eval += 1
        if g < lower:
            g = lower  # a proven lower bound is as good as the value for safe steps
    for _ in range(MAX_SAFE_STEPS):
        b2, b3 = _bounds(cf, r)
        # work with g/B2 and g'/B2 (time units): no under/overflow at any scale
        gn = g / b2
        dn = d / b2
        sq = math.sqrt(dn * dn + 2.0 * gn)
        if dn >= 0.0:
            t_lo = dn + sq
        else:
            t_lo = 2.0 * gn / (sq - dn)
            disc = dn * dn - 2.0 * gn
            if disc >= 0.0:
                # g + g' t + B2 t^2/2 <= 0 at t_hi: a zero lies in [t_lo, t_hi]
                t_hi = 2.0 * gn / (-dn + math.sqrt(disc))
                lo = s + t_lo
                if lo >= s_max:
                    return s_max, Z_HORIZON, n_eval
                root, ne = _refine(lo, s + t_hi, cf, root_tol, touch_tol)
                n_eval += ne
                if root > s_max:
                    return s_max, Z_HORIZON, n_eval
                return root, Z_ROOT, n_eval
            if t_lo < step_floor:
                # tangential approach: the minimum of g by Newton on g'
                sm = s
                dm = d
                gm = g
                ok = False
                for _k in range(60):
                    _, _, d2v, _ = signal(sm, cf)
                    n_eval += 1
                    if not (d2v > 0.0):
                        break
                    step = -dm / d2v
                    sm += step
                    gm, dm, _, _ = signal(sm, cf)
                    n_eval += 1
                    if abs(step) <= root_tol:
                        ok = True
                        break
                if ok and sm >= s:
                    if sm >= s_max:
                        return s_max, Z_HORIZON, n_eval
                    if touch_ends and gm <= touch_tol:
                        if gm < 0.0:
                            root, ne = _refine(s, sm, cf, root_tol, touch_tol)
                            return root, Z_ROOT, n_eval + ne
                        return sm, Z_TOUCH, n_eval
                    if not touch_ends and gm < -touch_tol:
                        root, ne = _refine(s, sm, cf, root_tol, touch_tol)
                        return root, Z_ROOT, n_eval + ne
                    if gm <= touch_tol:
                        # a touch that does not end the phase: step past it with
                        # g(sm + t) >= gm + g'' t^2/2 - B3 t^3/6 (g'(sm) = 0)
                        _, _, d2m, rm = signal(sm, cf)
                        n_eval += 1
                        b2m, b3m = _bounds(cf, rm)
                        t, lower = _leave_zero(0.0, d2m, b2m, b3m)
                        lower += min(gm, 0.0)
                        if not (lower > 0.0 and t > 0.0):
                            return sm, Z_DEGENERATE, n_eval
                        s = sm + t
                        if s >= s_max:
                            return s_max, Z_HORIZON, n_eval
                        g, d, dd, r = signal(s, cf)
                        n_eval += 1
                        if g < lower:
                            g = lower
                        continue
                    # a genuine near miss: continue from the minimum
                    s = sm
                    g = gm
                    d = 0.0 if dm < 0.0 else dm
                    _, _, _, r = signal(s, cf)
                    continue
        s_new = s + t_lo
        if s_new >= s_max:
            return s_max, Z_HORIZON, n_eval
        g_new, d_new, dd, r_new = signal(s_new, cf)
        n_eval += 1
        if g_new <= 0.0:
            # only possible at (rounding distance of) a zero sitting on the bound
            if g_new > -touch_tol and d_new >= 0.0:
                if touch_ends:
                    return s_new, Z_TOUCH, n_eval
                # a touch on the bound that does not end the phase: carry on with
                # a tiny positive value (the next safe step leaves it via g' >= 0)
                s = s_new
                g = touch_tol
                d = d_new
                r = r_new
                continue
            root, ne = _refine(s, s_new, cf, root_tol, touch_tol)
            return root, Z_ROOT, n_eval + ne
        s = s_new
        g = g_new
        d = d_new
        r = r_new
    return s, Z_BUDGET, n_eval
