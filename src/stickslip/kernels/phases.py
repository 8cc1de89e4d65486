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
from collections import namedtuple

from .cache import configure as _configure_cache
from .cache import INNER, OUTER, plain_types, python_entry

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit  # noqa: E402

TWO_PI = 2.0 * math.pi
INV_TWO_PI = 1.0 / TWO_PI
# constant reciprocals: a division by a literal is a real (slow) division
ONE_SIXTH = 1.0 / 6.0
ONE_THIRD = 1.0 / 3.0
ONE_24TH = 1.0 / 24.0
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
# A curvature-aware safe step may reach this multiple of the B2 safe step
# (2 measured best on the paper workloads: 4.2 v_rel evaluations per event at
# Omega = 0.09, against 4.4 at 1.5, 3 and 4, 4.6 at 8; 4.0 at Omega = 0.6 for all).
STEP_STRETCH = 2.0


@plain_types
@njit(**OUTER, fastmath=False)
def wrap_phase(theta):
    """Reduce a forcing phase to [0, 2 pi); returns (whole periods, reduced phase)."""
    n = math.floor(theta * INV_TWO_PI)
    r = theta - n * TWO_PI
    # floor of a rounded product can leave r a hair outside [0, 2 pi).
    if r >= TWO_PI:
        r -= TWO_PI
        n += 1
    elif r < 0.0:
        r += TWO_PI
        n -= 1
    return n, r


@python_entry  # (called from Python by tests only)
@plain_types
@njit(**INNER)
def stick_end_phase(theta0, sin_t0, cos_t0, lam, alpha):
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
    sin_end, cos_end : float
        sin and cos of the forcing phase at the end, from the closed form
        (``sin = (b - lam) / alpha`` exactly, ``cos`` of the outward sign), so
        the driver needs no fresh trig there; ``sin_t0, cos_t0`` (the given
        sin and cos of ``theta0``) when the advance is 0 or endless.
    """
    best = math.inf
    boundary = 0.0
    sin_end = sin_t0
    cos_end = cos_t0
    if alpha == 0.0:
        return best, boundary, sin_end, cos_end
    f0 = alpha * sin_t0 + lam
    df0 = alpha * cos_t0
    for b in (1.0, -1.0):
        # Already on (or, by rounding, a hair past) the boundary and moving
        # outward: the phase cannot last.  4 eps covers the rounding of f0.
        if b * f0 >= 1.0 - 4.0 * EPS * (1.0 + abs(alpha)) and b * df0 > 0.0:
            return 0.0, b, sin_t0, cos_t0
        c = (b - lam) / alpha
        if not (abs(c) < 1.0):
            continue
        asn = math.asin(c)
        # outward crossing needs cos(theta) with the sign of b * alpha;
        # (1 - c)(1 + c) keeps cos accurate where c is close to +-1.
        cos_c = math.sqrt((1.0 - c) * (1.0 + c))
        if b * alpha > 0.0:
            theta_c = asn
        else:
            theta_c = math.pi - asn
            cos_c = -cos_c
        d = theta_c - theta0
        d = d - TWO_PI * math.floor(d / TWO_PI)
        if d >= TWO_PI:
            d -= TWO_PI
        # A crossing a hair *before* theta0 (rounding of asin) shows up as
        # d close to 2 pi; the true advance is then ~0, not a whole period.
        at_start = d > TWO_PI - 1e-9 and abs(b - f0) < 1e-9
        if at_start:
            d = 0.0
        if d < best:
            best = d
            boundary = b
            sin_end = sin_t0 if at_start else c
            cos_end = cos_t0 if at_start else cos_c
    return best, boundary, sin_end, cos_end


@plain_types
@njit(**INNER)
def slide_state(s, sig, x0, v0, eta):
    """Position and velocity ``s`` time units into a sliding phase (eq. 7)."""
    return slide_state_trig(math.sin(s), math.cos(s), sig, x0, v0, eta)


@plain_types
@njit(**INNER)
def slide_state_trig(sin_s, cos_s, sig, x0, v0, eta):
    """:func:`slide_state` from ``sin s`` and ``cos s`` already at hand."""
    c1 = x0 + eta * sig
    x = -eta * sig + c1 * cos_s + v0 * sin_s
    v = -c1 * sin_s + v0 * cos_s
    return x, v


# Coefficients of one sliding phase, every velocity-like one divided by the
# phase's velocity scale (see slide_end_time), and the trig of its start phase.
SlidePhase = namedtuple(
    "SlidePhase", ["sig", "c1", "w0", "u0", "v0", "a_om", "a_om2", "a_om3", "sin_t0", "cos_t0",
                   "om"])
# One evaluated point of a sliding phase: local time, g = sig * v_rel (scaled)
# and its first two derivatives, and the trig of s and of theta0 + Omega s
# that produced them (reused for the state at the end of the phase).
SlidePoint = namedtuple(
    "SlidePoint", ["s", "g", "d1", "d2", "d3", "sin_s", "cos_s", "sin_th", "cos_th"])


@plain_types
@njit(**INNER)
def _norm(p, q):
    """hypot(p, q): a plain square root unless p^2 + q^2 under- or overflows."""
    n2 = p * p + q * q
    if 1e-290 < n2 < 1e290:
        return math.sqrt(n2)
    return math.hypot(p, q)


@plain_types
@njit(**INNER)
def slide_phase(sin_t0, cos_t0, x0, v0, sig, a, om, eta, vscale):
    """The coefficient bundle of a sliding phase started at (x0, v0), phase theta0."""
    # one division, unless 1 / vscale would overflow (subnormal scales)
    if vscale > 1e-290:
        inv = 1.0 / vscale
        c1 = (x0 + eta * sig) * inv
        # v_rel exactly as the driver sees it: w0 = 0 exactly after an event.
        w0 = (v0 - (a * om) * cos_t0) * inv
        an = a * inv
    else:
        c1 = (x0 + eta * sig) / vscale
        w0 = (v0 - (a * om) * cos_t0) / vscale
        an = a / vscale
    a_om = an * om
    a_om2 = a_om * om
    u0 = a_om * cos_t0
    return SlidePhase(sig, c1, w0, u0, u0 + w0, a_om, a_om2, a_om2 * om, sin_t0, cos_t0, om)


@python_entry  # (called from Python by tests only)
@plain_types
@njit(**INNER)
def slide_point(s, ph):
    """g = sig v_rel, g' and g'' at local time ``s``, free of cancellation at s -> 0.

    ``v_rel = -c1 sin s + w0 cos s - 2 u0 sin^2(s/2) + 2 a Om sin(th0 + Om s/2) sin(Om s/2)``
    is the exact identity of ``-c1 sin s + v0 cos s - a Om cos(th0 + Om s)`` with
    ``v0 = u0 + w0``; every term is O(s), so the tiny values just after an
    event keep their relative accuracy.  Two sin/cos pairs per call, shared by
    the three values (g'' comes for free: it is what makes the refinement cubic).
    """
    # sin and cos of one argument: LLVM fuses each pair into one libm sincos
    hs = 0.5 * s
    sh = math.sin(hs)
    ch = math.cos(hs)
    hw = 0.5 * ph.om * s
    sw = math.sin(hw)
    cw = math.cos(hw)
    sin_s = 2.0 * sh * ch
    cos_s = 1.0 - 2.0 * sh * sh
    sin_mid = ph.sin_t0 * cw + ph.cos_t0 * sw
    vrel = -ph.c1 * sin_s + ph.w0 * cos_s - 2.0 * ph.u0 * sh * sh + 2.0 * ph.a_om * sin_mid * sw
    sin_w = 2.0 * sw * cw
    cos_w = 1.0 - 2.0 * sw * sw
    sin_th = ph.sin_t0 * cos_w + ph.cos_t0 * sin_w
    cos_th = ph.cos_t0 * cos_w - ph.sin_t0 * sin_w
    d1 = -ph.c1 * cos_s - ph.v0 * sin_s + ph.a_om2 * sin_th
    d2 = ph.c1 * sin_s - ph.v0 * cos_s + ph.a_om3 * cos_th
    d3 = ph.c1 * cos_s + ph.v0 * sin_s - ph.a_om3 * ph.om * sin_th
    sg = ph.sig
    return SlidePoint(s, sg * vrel, sg * d1, sg * d2, sg * d3, sin_s, cos_s, sin_th, cos_th)


@plain_types
@njit(**INNER)
def _with(pt, g, d1):
    """``pt`` with g and g' replaced (a proven bound, or a clipped slope)."""
    return SlidePoint(pt.s, g, d1, pt.d2, pt.d3, pt.sin_s, pt.cos_s, pt.sin_th, pt.cos_th)


@python_entry  # (called from Python by tests only)
@plain_types
@njit(**INNER)
def _rotate(pt, t, om):
    """Trig at ``pt.s + t`` by angle addition, for |t|, |om t| <= 1e-3.

    Short Taylor series of sin t and cos t: the first omitted terms, t^7/7! and
    t^6/6!, are below 2e-21 there, far under the rounding of the sums.
    """
    t2 = t * t
    st = t * (1.0 - t2 * ONE_SIXTH * (1.0 - t2 * 0.05))
    ct = 1.0 - 0.5 * t2 * (1.0 - t2 * (ONE_SIXTH * 0.5))
    w = om * t
    w2 = w * w
    sw = w * (1.0 - w2 * ONE_SIXTH * (1.0 - w2 * 0.05))
    cw = 1.0 - 0.5 * w2 * (1.0 - w2 * (ONE_SIXTH * 0.5))
    return (pt.sin_s * ct + pt.cos_s * st, pt.cos_s * ct - pt.sin_s * st,
            pt.sin_th * cw + pt.cos_th * sw, pt.cos_th * cw - pt.sin_th * sw)


@plain_types
@njit(**INNER)
def _first_root(g, d, c):
    """First positive root of ``g + d t + c t^2 / 2`` for g > 0 (``inf`` if none).

    Written without cancellation, as the safe steps are.
    """
    if d < 0.0:
        disc = d * d - 2.0 * g * c
        if disc < 0.0:
            return math.inf
        return 2.0 * g / (math.sqrt(disc) - d)
    if c < 0.0:
        return (d + math.sqrt(d * d - 2.0 * g * c)) / -c
    return math.inf


@plain_types
@njit(**INNER)
def _end(s, status, n_eval, pt):
    """Result tuple of :func:`slide_end_time` at an evaluated point."""
    return s, status, n_eval, pt.sin_s, pt.cos_s, pt.sin_th, pt.cos_th


@plain_types
@njit(**INNER)
def _end_no_trig(s, status, n_eval):
    """Result tuple where the driver needs no trig (horizon, failures)."""
    return s, status, n_eval, math.nan, math.nan, math.nan, math.nan


@python_entry  # (called from Python by tests only)
@plain_types
@njit(**INNER)
def slide_end_time(sin_t0, cos_t0, x0, v0, sig, a, om, eta, s_max, root_tol):
    """First zero of v_rel after the start of a sliding phase.

    Root isolation by *safe steps*: with ``g = sig * v_rel > 0`` and
    ``|g''| <= B2 = R + a Om^3`` (``R = hypot(c1, c2)``), Taylor's bound
    ``g(s + t) >= g + g' t - B2 t^2 / 2`` is positive up to its first root, so a
    step to that root never jumps over a zero of v_rel.  When the companion
    upper bound ``g + g' t + B2 t^2 / 2`` reaches zero, a zero is bracketed
    between the two roots and is refined (:func:`_refine`) to ``root_tol``.
    Near a tangential touch the safe steps shrink; the touch
    is then decided by locating the minimum of g and comparing it with the
    rounding level of v_rel (``64 eps`` times its scale): a minimum at or below it
    *is* a zero (the block reaches the support's velocity), above it the
    block keeps sliding.

    Parameters
    ----------
    sin_t0, cos_t0 : float
        sin and cos of the forcing phase at the start.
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
    sin_s, cos_s, sin_th, cos_th : float
        sin and cos of ``s_end`` and of the forcing phase there (for the
        state at the end; NaN for the horizon and the failures).
    """
    # The zeros of v_rel do not depend on its scale: divide every velocity-like
    # quantity by vscale = R + a Om + eta (an upper bound of |v_rel| + eta), so
    # that tiny (1e-300) or huge (1e6) forcing neither underflows nor overflows.
    # (divide, not multiply by 1/vscale: that overflows for subnormal scales)
    vscale = _norm(x0 + eta * sig, v0) + a * om + eta
    n_eval = 0
    if vscale == 0.0 or not math.isfinite(vscale):
        return _end_no_trig(0.0, SLIDE_DEGENERATE, n_eval)
    ph = slide_phase(sin_t0, cos_t0, x0, v0, sig, a, om, eta, vscale)
    r = _norm(ph.c1, ph.v0)
    b2 = r + ph.a_om3
    b3 = r + ph.a_om3 * om
    b4 = r + ph.a_om3 * om * om  # bound of |g''''|, for the refinement's certificate
    # v_rel is a sum of O(1) terms now: its rounding level is a few eps.
    touch_tol = 64.0 * EPS
    if b2 == 0.0:
        # R = 0 and a = 0: the block rests at x = -eta*sig with v = 0, v_rel = 0.
        return _end_no_trig(0.0, SLIDE_DEGENERATE, n_eval)
    if r + ph.a_om <= touch_tol:
        # The homogeneous and forced amplitudes of v_rel are both at its rounding
        # level (a subnormal start velocity with nothing to drive it): v_rel is zero
        # to rounding for ever -- a touch at once, where the driver's start rule
        # decides (1 / B2 would overflow the safe steps).
        return _end(0.0, SLIDE_TOUCH, n_eval + 1, slide_point(0.0, ph))

    inv_b2 = 1.0 / b2
    g = sig * ph.w0
    if g <= 0.0:
        # The phase starts at an event (the driver puts v exactly on the
        # support's velocity, so v_rel = 0 exactly): leave zero by the lower
        # bound from the first non-zero derivative of g at s = 0.  A tiny but
        # non-zero initial v_rel is a real velocity and takes the normal path.
        zpp = -ph.c1 + ph.a_om2 * sin_t0  # relative acceleration -eta sig - f_req (scaled)
        zppp = -ph.v0 + ph.a_om3 * cos_t0  # its derivative (scaled)
        d1 = sig * zpp
        d2 = sig * zppp
        if d1 < 0.0 and d1 > -touch_tol:
            d1 = 0.0  # rounding of an exactly zero relative acceleration (eta = 1)
        if d1 < 0.0:
            # The relative acceleration opposes sig: v_rel (at most touch_tol
            # away from zero) returns to zero at once, at s ~ g / |d1|.
            s = g / -d1
            n_eval += 1
            return _end(s, SLIDE_ROOT, n_eval, slide_point(s, ph))
        s = 0.0
        lower = 0.0
        if d1 > 0.0:
            # g(s) >= d1 s - B2 s^2/2, largest margin at s = d1 / B2
            s = d1 * inv_b2
            lower = 0.5 * d1 * s
        if d1 >= 0.0 and d2 > 0.0:
            # g(s) >= d1 s + d2 s^2/2 - B3 s^3/6 = s (d1 + d2 s / 4) at s = 1.5 d2 / B3
            s2 = 1.5 * d2 / b3
            low2 = s2 * (d1 + 0.25 * d2 * s2)
            if low2 > lower:
                s = s2
                lower = low2
        if lower <= 0.0 or not (s > 0.0):
            return _end_no_trig(0.0, SLIDE_DEGENERATE, n_eval)
        if s >= s_max:
            return _end_no_trig(s_max, SLIDE_HORIZON, n_eval)
        pt = slide_point(s, ph)
        n_eval += 1
        if pt.g < lower:
            # a proven lower bound is as good as the value for safe steps
            pt = _with(pt, lower, pt.d1)
    else:
        pt = slide_point(0.0, ph)
        n_eval += 1

    # Below this step the approach is tangential (grazing): the cubic Taylor
    # term over such a step, B3 * step^3 / 6, is far below touch_tol.
    step_floor = 1e-6 / (om if om > 1.0 else 1.0)  # max(1.0, om), no min/max overloads
    for _ in range(MAX_SAFE_STEPS):
        s = pt.s
        # Work with g/B2 and g'/B2 (time units): no under/overflow at any scale.
        gn = pt.g * inv_b2
        dn = pt.d1 * inv_b2
        sq = math.sqrt(dn * dn + 2.0 * gn)
        if dn >= 0.0:
            t_lo = dn + sq
        else:
            t_lo = 2.0 * gn / (sq - dn)
        # A longer safe step from the curvature at hand: for 0 <= t <= T,
        # g(s + t) >= g + g' t + (g'' - B3 T / 3) t^2 / 2 (Taylor, |g'''| <= B3),
        # so the first root of that quadratic, capped at T, is safe too.  It
        # pays where g is small and convex (near misses), where the B2 step crawls.
        t_cap = STEP_STRETCH * t_lo
        curv = pt.d2 - b3 * t_cap * ONE_THIRD
        if curv > -b2:  # else the B2 step is the better bound
            t_c = _first_root(gn, dn, curv * inv_b2)
            if t_c > t_lo:
                t_lo = t_cap if t_cap < t_c else t_c  # min(t_c, t_cap)
        if dn < 0.0:
            disc = dn * dn - 2.0 * gn
            if disc >= 0.0:
                # g + d t + B2 t^2/2 <= 0 at t_hi: a zero lies in [t_lo, t_hi].
                t_hi = 2.0 * gn / (-dn + math.sqrt(disc))
                lo = s + t_lo
                if lo >= s_max:
                    return _end_no_trig(s_max, SLIDE_HORIZON, n_eval)
                root, ne, tr = _refine(pt, lo, s + t_hi, ph, b4, root_tol, touch_tol)
                n_eval += ne
                if root > s_max:
                    return _end_no_trig(s_max, SLIDE_HORIZON, n_eval)
                return root, SLIDE_ROOT, n_eval, tr[0], tr[1], tr[2], tr[3]
            if t_lo < step_floor:
                # Tangential approach: find the minimum of g (Newton on g',
                # g'' from the same evaluation).
                pm = pt
                ok = False
                for _k in range(60):
                    if not (pm.d2 > 0.0):
                        break
                    step = -pm.d1 / pm.d2
                    pm = slide_point(pm.s + step, ph)
                    n_eval += 1
                    if abs(step) <= root_tol:
                        ok = True
                        break
                if ok and pm.s >= s:
                    if pm.s >= s_max:
                        return _end_no_trig(s_max, SLIDE_HORIZON, n_eval)
                    if pm.g <= touch_tol:
                        if pm.g < 0.0:
                            # two close transversal zeros: take the first
                            root, ne, tr = _refine(pt, s, pm.s, ph, b4, root_tol, touch_tol)
                            n_eval += ne
                            return root, SLIDE_ROOT, n_eval, tr[0], tr[1], tr[2], tr[3]
                        return _end(pm.s, SLIDE_TOUCH, n_eval, pm)
                    # A genuine near miss: continue from the minimum.
                    pt = _with(pm, pm.g, 0.0 if pm.d1 < 0.0 else pm.d1)
                    continue
        s_new = s + t_lo
        if s_new >= s_max:
            return _end_no_trig(s_max, SLIDE_HORIZON, n_eval)
        pn = slide_point(s_new, ph)
        n_eval += 1
        if pn.g <= 0.0:
            # Only possible at (rounding distance of) a zero sitting exactly on the bound.
            if pn.g > -touch_tol and pn.d1 >= 0.0:
                return _end(s_new, SLIDE_TOUCH, n_eval, pn)
            root, ne, tr = _refine(pt, s, s_new, ph, b4, root_tol, touch_tol)
            n_eval += ne
            return root, SLIDE_ROOT, n_eval, tr[0], tr[1], tr[2], tr[3]
        pt = pn
    if pt.g <= touch_tol:
        # The budget went on safe steps with g at the rounding level of v_rel
        # (e.g. v_rel = -eps cos s, from a start one ulp off the support's
        # velocity at Omega = 1, eta = 1): v_rel is zero to rounding here, no
        # step can resolve it, and the touch rule above applies.
        return _end(pt.s, SLIDE_TOUCH, n_eval, pt)
    return _end_no_trig(pt.s, SLIDE_BUDGET, n_eval)


@plain_types
@njit(**INNER)
def _refine(pt, lo, hi, ph, b4, root_tol, touch_tol):
    """Zero of g = sig * v_rel in a bracket with g(lo) >= 0 >= g(hi).

    Starts from the evaluated point ``pt`` (g > 0, at or before ``lo``).  Each
    step goes to the descending root of the local cubic Taylor model
    ``P(t) = g + g' t + g'' t^2 / 2 + g''' t^3 / 6`` (the derivatives come free
    with g), found as the root of its quadratic part plus one Newton correction
    on P; Newton on g when the quadratic has no such root, bisection for any
    iterate outside the bracket, so the bracket shrinks every step.

    Certificate instead of a confirming evaluation: with ``|g''''| <= B4``,
    ``|g(x + u) - P(u)| <= B4 u^4 / 24``, so g changes sign within ``e`` of the
    model root ``x + t`` as soon as
    ``|P'(t)| e > |P(t)| + (|g''| + |g'''| c) e^2 / 2 + B4 c^4 / 24`` (``c = |t| + e``)
    plus the rounding of g.  With ``e = root_tol / 2`` that point is returned
    unevaluated, its trig by a short rotation from ``x``.

    Returns the zero to ``root_tol``, the number of evaluations and the trig
    (sin s, cos s, sin th, cos th) at the zero.
    """
    n_eval = 0
    om = ph.om
    e = 0.5 * root_tol
    noise = 0.25 * touch_tol  # rounding of g (a sum of O(1) terms)
    x = pt
    for _ in range(MAX_REFINE_STEPS):
        xn = math.nan
        if x.d1 < 0.0:
            disc = x.d1 * x.d1 - 2.0 * x.g * x.d2
            if disc >= 0.0:
                t = 2.0 * x.g / (math.sqrt(disc) - x.d1)
                # one Newton correction on the cubic model
                h3 = x.d3 * ONE_SIXTH
                p = x.g + t * (x.d1 + t * (0.5 * x.d2 + t * h3))
                dp = x.d1 + t * (x.d2 + 3.0 * h3 * t)
                if dp < 0.0:
                    t -= p / dp
                    p = x.g + t * (x.d1 + t * (0.5 * x.d2 + t * h3))
                    dp = x.d1 + t * (x.d2 + 3.0 * h3 * t)
                xn = x.s + t
                at = abs(t)
                if lo <= xn <= hi and dp < 0.0 and at <= 1e-3 and abs(om * t) <= 1e-3:
                    c = at + e
                    c2 = c * c
                    bound = (abs(p) + 0.5 * (abs(x.d2) + abs(x.d3) * c) * e * e
                             + b4 * c2 * c2 * ONE_24TH + noise)
                    if -dp * e > bound:
                        return xn, n_eval, _rotate(x, t, om)
            if not (lo < xn < hi):
                xn = x.s - x.g / x.d1
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        new = slide_point(xn, ph)
        n_eval += 1
        step = abs(xn - x.s)
        if new.g > 0.0:
            lo = xn
        else:
            hi = xn
        x = new
        if step <= root_tol or hi - lo <= root_tol or new.g == 0.0:
            break
        # At the rounding level of g the model target is the bracket end itself
        # and the safeguard would fall back to bisection for ~30 steps: stop
        # once g is noise and the Newton correction is below the tolerance.
        if abs(new.g) <= touch_tol and abs(new.g) <= root_tol * abs(new.d1):
            break
    # The zero lies in [lo, hi]; x is the last iterate.
    return x.s, n_eval, (x.sin_s, x.cos_s, x.sin_th, x.cos_th)
