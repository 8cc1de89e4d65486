"""Closed forms of the two phases and the exact end of each phase (numba kernels).

Dimensionless model (see ``docs/physics.md``)::

    x'' + x = f,    x_B = a sin(theta),  theta = Omega * tau,
    u = x_B' = a Omega cos(theta),  v_rel = v - u.

*Sticking* (``x = x_B + lam``): the force needed to stick is
``f_req = alpha sin(theta) + lam`` with ``alpha = a (1 - Omega**2)``; the phase
ends at the first outward crossing of ``|f_req| = 1`` (paper eqs. 8-9, with the
argument ``Omega tau``, not the misprinted ``omega t``).

*Sliding* with ``sig = sgn(v_rel)``: ``f = -eta sig`` and, with local time ``s``
from the phase start (x0, v0, theta0),
``x(s) = -eta sig + c1 cos s + c2 sin s``, ``c1 = x0 + eta sig``, ``c2 = v0``.
The phase ends at the first ``s > 0`` with ``v_rel(s) = 0``.

All angles handed in are reduced to [0, 2 pi); all times are phase-local, so
accuracy does not decay with the length of a run.
"""

import math

from numba import njit

TWO_PI = 2.0 * math.pi
EPS = 2.220446049250313e-16

# Outcome of the sliding-end search.
SLIDE_ROOT = 0  # a transversal zero of v_rel was found
SLIDE_HORIZON = 1  # no zero before the horizon
SLIDE_BUDGET = 2  # iteration budget exhausted (never seen in tests; reported, not hidden)
SLIDE_TOUCH = 3  # v_rel touched zero tangentially (grazing, within the touch tolerance)
SLIDE_DEGENERATE = 4  # v_rel cannot leave zero in the requested direction

# Safe steps per sliding phase.  A safe step is at least sqrt(2 g / B2), i.e.
# about one radian of natural time while |v_rel| is of the order of its scale,
# and it grows geometrically away from zeros; 200000 steps cover a phase of
# ~1e5 natural periods, far beyond anything but a deliberately stalled case.
MAX_SAFE_STEPS = 200000
# Safeguarded Newton iterations once a zero is bracketed: quadratic
# convergence needs ~4; bisection fallback halves the bracket, so 200 always
# reaches the tolerance from any bracket shorter than 2**150.
MAX_REFINE_STEPS = 200


@njit(cache=True, fastmath=False)
def wrap_phase(theta):
    """Reduce a forcing phase to [0, 2 pi); returns (whole periods, reduced phase)."""
    n = math.floor(theta / TWO_PI)
    r = theta - n * TWO_PI
    # floor of a rounded quotient can leave r a hair outside [0, 2 pi).
    if r >= TWO_PI:
        r -= TWO_PI
        n += 1
    elif r < 0.0:
        r += TWO_PI
        n -= 1
    return n, r


@njit(cache=True)
def stick_end_phase(theta0, lam, alpha):
    """Forcing-phase advance until a sticking phase started at ``theta0`` ends.

    Solves ``alpha sin(theta) + lam = b`` for ``b = +1`` (paper eq. 9) and
    ``b = -1`` (eq. 8) in closed form and takes the first *outward* crossing
    after ``theta0`` (where ``d f_req / d theta = alpha cos(theta)`` has the
    sign of ``b``).  A tangential touch (``|(b - lam) / alpha| = 1``) does not
    end sticking, so the diamond ``|alpha| + |lam| <= 1`` sticks forever,
    exactly, including ``alpha = 0`` (Omega = 1).

    Returns
    -------
    dtheta : float
        Phase advance in [0, 2 pi), or ``inf`` when sticking never ends.
        ``0`` means the start sits on ``|f_req| = 1`` moving outward: the
        sticking phase has zero length.
    boundary : float
        +1 or -1, the value of ``f_req`` at the end (0 when endless).
    """
    best = math.inf
    boundary = 0.0
    if alpha == 0.0:
        return best, boundary
    f0 = alpha * math.sin(theta0) + lam
    df0 = alpha * math.cos(theta0)
    for b in (1.0, -1.0):
        # Already on (or, by rounding, a hair past) the boundary and moving
        # outward: the phase cannot last.  4 eps covers the rounding of f0.
        if b * f0 >= 1.0 - 4.0 * EPS * (1.0 + abs(alpha)) and b * df0 > 0.0:
            return 0.0, b
        c = (b - lam) / alpha
        if not (abs(c) < 1.0):
            continue
        asn = math.asin(c)
        # outward crossing needs cos(theta) with the sign of b * alpha
        if b * alpha > 0.0:
            theta_c = asn
        else:
            theta_c = math.pi - asn
        d = theta_c - theta0
        d = d - TWO_PI * math.floor(d / TWO_PI)
        if d >= TWO_PI:
            d -= TWO_PI
        # A crossing a hair *before* theta0 (rounding of asin) shows up as
        # d close to 2 pi; the true advance is then ~0, not a whole period.
        if d > TWO_PI - 1e-9 and abs(b - f0) < 1e-9:
            d = 0.0
        if d < best:
            best = d
            boundary = b
    return best, boundary


@njit(cache=True)
def slide_state(s, sig, x0, v0, eta):
    """Position and velocity ``s`` time units into a sliding phase (eq. 7)."""
    c1 = x0 + eta * sig
    cs = math.cos(s)
    sn = math.sin(s)
    x = -eta * sig + c1 * cs + v0 * sn
    v = -c1 * sn + v0 * cs
    return x, v


@njit(cache=True)
def _vrel_d1(s, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om):
    """v_rel(s) and v_rel'(s) in a sliding phase, free of cancellation at s -> 0.

    ``v_rel = -c1 sin s + w0 cos s - 2 u0 sin^2(s/2) + 2 a Om sin(th0 + Om s/2) sin(Om s/2)``
    is the exact identity of ``-c1 sin s + v0 cos s - a Om cos(th0 + Om s)`` with
    ``v0 = u0 + w0``; every term is O(s), so the tiny values just after an
    event keep their relative accuracy.  Two sin/cos pairs per call.
    """
    hs = 0.5 * s
    sh = math.sin(hs)
    ch = math.cos(hs)
    hw = 0.5 * om * s
    sw = math.sin(hw)
    cw = math.cos(hw)
    sin_s = 2.0 * sh * ch
    cos_s = 1.0 - 2.0 * sh * sh
    sin_mid = sin_t0 * cw + cos_t0 * sw
    vrel = -c1 * sin_s + w0 * cos_s - 2.0 * u0 * sh * sh + 2.0 * a_om * sin_mid * sw
    sin_w = 2.0 * sw * cw
    cos_w = 1.0 - 2.0 * sw * sw
    sin_th = sin_t0 * cos_w + cos_t0 * sin_w
    dvrel = -c1 * cos_s - v0 * sin_s + a_om2 * sin_th
    return vrel, dvrel


@njit(cache=True)
def _g_d1(s, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om):
    """g = sig * v_rel and g' at s (the search works on g > 0 inside the phase)."""
    g, d = _vrel_d1(s, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
    return sig * g, sig * d


@njit(cache=True)
def _vrel_d2(s, c1, v0, a_om3, sin_t0, cos_t0, om):
    """Second derivative of v_rel in a sliding phase."""
    cs = math.cos(s)
    sn = math.sin(s)
    cth = cos_t0 * math.cos(om * s) - sin_t0 * math.sin(om * s)
    return c1 * sn - v0 * cs + a_om3 * cth


@njit(cache=True)
def slide_end_time(theta0, x0, v0, sig, a, om, eta, s_max, root_tol):
    """First zero of v_rel after the start of a sliding phase.

    Root isolation by *safe steps*: with ``g = sig * v_rel > 0`` and
    ``|g''| <= B2 = R + a Om^3`` (``R = hypot(c1, c2)``), Taylor's bound
    ``g(s + t) >= g + g' t - B2 t^2 / 2`` is positive up to its first root, so a
    step to that root never jumps over a zero of v_rel.  When the companion
    upper bound ``g + g' t + B2 t^2 / 2`` reaches zero, a zero is bracketed
    between the two roots and is refined by safeguarded Newton to
    ``root_tol``.  Near a tangential touch the safe steps shrink; the touch
    is then decided by locating the minimum of g and comparing it with the
    rounding level of v_rel (``64 eps`` times its scale): a minimum at or below it
    *is* a zero (the block reaches the support's velocity), above it the
    block keeps sliding.

    Parameters
    ----------
    theta0 : float
        Forcing phase at the start, in [0, 2 pi).
    x0, v0 : float
        State at the start.
    sig : float
        Direction of sliding, +1 or -1 (the sign of v_rel inside the phase).
    a, om, eta : float
        Model parameters.
    s_max : float
        Horizon (phase-local time); no zero is sought beyond it.
    root_tol : float
        Absolute tolerance on the zero, in phase-local time.

    Returns
    -------
    s_end : float
        Phase-local time of the zero (or ``s_max``).
    status : int
        One of ``SLIDE_ROOT``, ``SLIDE_HORIZON``, ``SLIDE_BUDGET``,
        ``SLIDE_TOUCH``, ``SLIDE_DEGENERATE``.
    n_eval : int
        Evaluations of v_rel used (for the benchmark's cost model).
    """
    c1 = x0 + eta * sig
    sin_t0 = math.sin(theta0)
    cos_t0 = math.cos(theta0)
    # v_rel exactly as the driver sees it: w0 = 0 exactly after an event.
    w0 = v0 - (a * om) * cos_t0
    # The zeros of v_rel do not depend on its scale: divide every velocity-like
    # quantity by vscale = R + a Om + eta (an upper bound of |v_rel| + eta), so
    # that tiny (1e-300) or huge (1e6) forcing neither underflows nor overflows.
    vscale = math.hypot(c1, v0) + a * om + eta
    n_eval = 0
    if vscale == 0.0 or not math.isfinite(vscale):
        return 0.0, SLIDE_DEGENERATE, n_eval
    # (divide, not multiply by 1/vscale: that overflows for subnormal scales)
    c1 /= vscale
    w0 /= vscale
    an = a / vscale
    a_om = an * om
    a_om2 = a_om * om
    a_om3 = a_om2 * om
    u0 = a_om * cos_t0
    v0 = u0 + w0
    r = math.hypot(c1, v0)
    b2 = r + a_om3
    b3 = r + a_om3 * om
    # v_rel is a sum of O(1) terms now: its rounding level is a few eps.
    touch_tol = 64.0 * EPS
    if b2 == 0.0:
        # R = 0 and a = 0: the block rests at x = -eta*sig with v = 0, v_rel = 0.
        return 0.0, SLIDE_DEGENERATE, n_eval

    g = sig * w0
    if g <= 0.0:
        # The phase starts at an event (the driver puts v exactly on the
        # support's velocity, so v_rel = 0 exactly): leave zero by the lower
        # bound from the first non-zero derivative of g at s = 0.  A tiny but
        # non-zero initial v_rel is a real velocity and takes the normal path.
        zpp = -c1 + a_om2 * sin_t0  # relative acceleration -eta sig - f_req (scaled)
        zppp = -v0 + a_om3 * cos_t0  # its derivative (scaled)
        d1 = sig * zpp
        d2 = sig * zppp
        if d1 < 0.0 and d1 > -touch_tol:
            d1 = 0.0  # rounding of an exactly zero relative acceleration (eta = 1)
        if d1 < 0.0:
            # The relative acceleration opposes sig: v_rel (at most touch_tol
            # away from zero) returns to zero at once, at s ~ g / |d1|.
            return g / -d1, SLIDE_ROOT, n_eval
        s = 0.0
        lower = 0.0
        if d1 > 0.0:
            # g(s) >= d1 s - B2 s^2/2, largest margin at s = d1 / B2
            s = d1 / b2
            lower = 0.5 * d1 * s
        if d1 >= 0.0 and d2 > 0.0:
            # g(s) >= d1 s + d2 s^2/2 - B3 s^3/6 = s (d1 + d2 s / 4) at s = 1.5 d2 / B3
            s2 = 1.5 * d2 / b3
            low2 = s2 * (d1 + 0.25 * d2 * s2)
            if low2 > lower:
                s = s2
                lower = low2
        if lower <= 0.0 or not (s > 0.0):
            return 0.0, SLIDE_DEGENERATE, n_eval
        if s >= s_max:
            return s_max, SLIDE_HORIZON, n_eval
        g, d = _g_d1(s, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
        n_eval += 1
        if g < lower:
            g = lower  # a proven lower bound is as good as the value for safe steps
    else:
        s = 0.0
        vr, d = _vrel_d1(0.0, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
        n_eval += 1
        d *= sig

    # Below this step the approach is tangential (grazing): the cubic Taylor
    # term over such a step, B3 * step^3 / 6, is far below touch_tol.
    step_floor = 1e-6 / max(1.0, om)
    inv_b2 = 1.0 / b2
    for _ in range(MAX_SAFE_STEPS):
        # Work with g/B2 and g'/B2 (time units): no under/overflow at any scale.
        gn = g * inv_b2
        dn = d * inv_b2
        sq = math.sqrt(dn * dn + 2.0 * gn)
        if dn >= 0.0:
            t_lo = dn + sq
        else:
            t_lo = 2.0 * gn / (sq - dn)
            disc = dn * dn - 2.0 * gn
            if disc >= 0.0:
                # g + d t + B2 t^2/2 <= 0 at t_hi: a zero lies in [t_lo, t_hi].
                t_hi = 2.0 * gn / (-dn + math.sqrt(disc))
                lo = s + t_lo
                if lo >= s_max:
                    return s_max, SLIDE_HORIZON, n_eval
                hi = s + t_hi
                root, ne = _refine(lo, hi, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0,
                                   cos_t0, om, root_tol, touch_tol)
                n_eval += ne
                if root > s_max:
                    return s_max, SLIDE_HORIZON, n_eval
                return root, SLIDE_ROOT, n_eval
            if t_lo < step_floor:
                # Tangential approach: find the minimum of g (Newton on g').
                sm = s
                dm = d
                ok = False
                for _k in range(60):
                    d2v = sig * _vrel_d2(sm, c1, v0, a_om3, sin_t0, cos_t0, om)
                    n_eval += 1
                    if not (d2v > 0.0):
                        break
                    step = -dm / d2v
                    sm += step
                    gm, dm = _g_d1(sm, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
                    n_eval += 1
                    if abs(step) <= root_tol:
                        ok = True
                        break
                if ok and sm >= s:
                    if sm >= s_max:
                        return s_max, SLIDE_HORIZON, n_eval
                    if gm <= touch_tol:
                        if gm < 0.0:
                            # two close transversal zeros: take the first
                            root, ne = _refine(s, sm, sig, c1, w0, u0, v0, a_om, a_om2,
                                               sin_t0, cos_t0, om, root_tol, touch_tol)
                            n_eval += ne
                            return root, SLIDE_ROOT, n_eval
                        return sm, SLIDE_TOUCH, n_eval
                    # A genuine near miss: continue from the minimum.
                    s = sm
                    g = gm
                    d = 0.0 if dm < 0.0 else dm
                    continue
        s_new = s + t_lo
        if s_new >= s_max:
            return s_max, SLIDE_HORIZON, n_eval
        g_new, d_new = _g_d1(s_new, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
        n_eval += 1
        if g_new <= 0.0:
            # Only possible at (rounding distance of) a zero sitting exactly on the bound.
            if g_new > -touch_tol and d_new >= 0.0:
                return s_new, SLIDE_TOUCH, n_eval
            root, ne = _refine(s, s_new, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0,
                               cos_t0, om, root_tol, touch_tol)
            n_eval += ne
            return root, SLIDE_ROOT, n_eval
        s = s_new
        g = g_new
        d = d_new
    return s, SLIDE_BUDGET, n_eval


@njit(cache=True)
def _refine(lo, hi, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om, root_tol,
            touch_tol):
    """Safeguarded Newton on g = sig * v_rel in a bracket with g(lo) > 0 >= g(hi).

    Newton from the left end converges quadratically; any iterate leaving the
    bracket is replaced by bisection, so the bracket shrinks every step.
    Returns the zero to ``root_tol`` and the number of evaluations.
    """
    n_eval = 0
    x = lo
    gx, dx = _g_d1(x, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
    n_eval += 1
    if gx <= 0.0:
        return lo, n_eval
    for _ in range(MAX_REFINE_STEPS):
        if dx < 0.0:
            xn = x - gx / dx
            if not (xn > lo and xn < hi):
                xn = 0.5 * (lo + hi)
        else:
            xn = 0.5 * (lo + hi)
        gn, dn = _g_d1(xn, sig, c1, w0, u0, v0, a_om, a_om2, sin_t0, cos_t0, om)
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
        # At the rounding level of g the Newton target is the bracket end itself
        # and the safeguard would fall back to bisection for ~30 steps: stop
        # once g is noise and the Newton correction is below the tolerance.
        if abs(gn) <= touch_tol and abs(gn) <= root_tol * abs(dn):
            break
    # The zero lies in [lo, hi]; return the point with the smaller |g|.
    return x, n_eval
