"""Exact event-driven response to a sampled ground motion (numba kernel).

Dimensionless (``docs/records.md``): ``tau = omega t``, lengths in ``x_s = mu_s g /
omega^2``.  The coordinate relative to the friction surface, ``y = x - x_B``, obeys in
both configurations of eq. (1)

    y'' + 2 zeta y' + y = f + F(tau),

with ``f`` the friction force (``-eta sig`` sliding, ``|f| <= 1`` sticking) and
``F`` the *forcing*, a cubic polynomial in the local time ``s`` of each sample interval
(``coef[k]``, ``F = c0 + c1 s + c2 s^2 + c3 s^3``): the isolator has ``F = -x_g''``
(linear), the belt ``F = -x_g'' - 2 zeta x_g' - x_g`` (cubic).  Nothing in this
module knows where ``F`` came from: a harmonic or recorded support motion enters
only through ``coef`` (and ``xcoef``, the support displacement ``X`` used for the
energy balance and the total acceleration only).

* Sliding: ``y = y_p(s) + Phi(s - s0) (y_h0, y_h1)``, ``y_p`` the polynomial
  particular solution of ``y'' + 2 zeta y' + y = F - eta sig`` (back substitution),
  ``Phi`` the free damped propagator of ``_damped_phases.damped_basis``.
* Sticking: ``y = lam``, ``f_req = lam - F(s)`` (a cubic); it ends at the first
  outward crossing of ``|f_req| = 1``.
* Every zero (``sig y' = 0``; ``1 - b f_req = 0``) is found by :func:`_first_zero`,
  which never steps over a root (Taylor lower bound with a certified ``|g''|``
  bound on the whole interval) and brackets only monotone pieces.

With a bilinear hysteretic bearing (the hybrid isolator, :func:`run_record_spring`:
post-yield ratio ``alpha``, yield displacement ``u_y``; the spring on the ground, the
isolator's configuration) the spring force ``r = alpha y + (1 - alpha) z`` is, in each
phase, ``k y + c`` with constants ``(k, c)``:

* elastic (``z = y - p``, ``p`` the plastic offset): ``k = 1``, ``c = -(1 - alpha) p``,
  today's equation with ``F - c`` for ``F`` (and ``f_req = y + c - F``);
* yielding (``z = rho u_y``): ``k = alpha``, ``c = (1 - alpha) rho u_y``; the basis of
  ``y'' + 2 zeta y' + k y = 0`` is ``damped_basis`` with ``q = k - zeta^2``, the
  particular cubic's back substitution divides by ``k``, and the bounds use
  ``R = hypot(sqrt(k) y, y')`` (non-increasing along the free motion).

A yield start (elastic, sliding: ``u_y - sig z`` reaching 0; ``z`` moves with ``y``,
monotone on a slide) is a zero of a third signal (mode 2) found by the same search; a
yield end (yielding: ``rho y' = 0``) is the slide's own end, since ``rho = sig`` while
yielding: it follows the stick start or reversal at the same instant, as the engine
reports it.  After the record the run ends the first time the block sticks (the
engine's rule: a yielding bearing's yield end is then not reached).

The bearing's code is compiled apart: the functions of a run take a last argument
``sp``, None for the linear spring (numba compiles that specialisation with ``k = 1``
and ``c = 0`` as constants and the bearing's branches removed: the linear isolator's
own operations, bit for bit) and True with the bearing.

All numba functions of the records kernel live in this one file: numba's cache
checks a kernel against its own source file, so no caller here can be served
stale (``_damped_phases`` is keyed by ``stickslip.kernels.cache``).
"""

import math

from stickslip.kernels.cache import configure as _configure_cache

_configure_cache()

import numpy as np  # noqa: E402
from numba import njit, prange  # noqa: E402

from stickslip.kernels.damped_phases import damped_basis, deriv_coeffs  # noqa: E402

EPS = 2.220446049250313e-16

# event kinds: the codes of stickslip.EVENT_KINDS (_engine.EVENT_NAMES)
K_STICK_START = 0
K_STICK_END = 1
K_REVERSAL = 2
K_YIELD_START = 3  # the engine's codes (stickslip.kernels.pwl.layout.EV_YIELD_*)
K_YIELD_END = 4

# run status
ST_REST = 0  # came to rest for ever after the record
ST_EVENT_BUDGET = 1  # max_events reached (event buffer full)
ST_POST_BUDGET = 2  # still moving after n_post_max intervals past the record
ST_SEARCH_BUDGET = 3  # a root search spent its safe-step budget inside one interval
ST_DEGENERATE = 4  # a phase could not leave an event (all derivatives vanish)
ST_NONFINITE = 5  # a state became non-finite (overflow): never a silent NaN
ST_INTERVAL_BUDGET = 6  # MAX_EVENTS_PER_INTERVAL events within one sample interval

# search outcomes
Z_ROOT = 0
Z_NONE = 1
Z_TOUCH = 2
Z_BUDGET = 3
Z_DEGENERATE = 4

# Safe steps per search call.  One interval is short (h = omega dt), a safe step
# is ~sqrt(2 g / B2) away from zeros: a handful per interval; the budget only
# guards against a pathological approach to a touch.
MAX_SAFE_STEPS = 20000
MAX_REFINE_STEPS = 200
MAX_EVENTS_PER_INTERVAL = 10000
# Below this safe step (in tau) the approach is a near-touch: locate the minimum.
T_GRAZE = 1e-7

# result slots
(R_PEAK_Y, R_TAU_PEAK_Y, R_PEAK_A, R_TAU_PEAK_A, R_E_IN, R_E_FRIC, R_E_DAMP, R_E_FINAL,
 R_Y_FINAL, R_TAU_REST, R_N_STICK_START, R_N_STICK_END, R_N_REVERSAL, R_N_POST,
 R_E_GROSS) = range(15)
N_RES = 15

# parameter layout of a signal (see _eval) ...
(P_SIG, P_S0, P_YH0, P_YH1, P_YP0, P_D0, P_D1, P_D2, P_D3, P_ZETA, P_Q, P_RT, P_LAM,
 P_C0, P_C1, P_C2, P_C3) = range(17)
# ... then, in run_record's prm, the run's constants,
(W_ETA, W_ZETA, W_KAPPA, W_Q, W_RT, W_K3, W_K4, W_ROOT_TOL, W_H, W_H_POST, W_JUMP,
 W_F_POST, W_X_POST, W_ENERGY) = range(17, 31)
# the current interval's forcing and support cubics, its length and start,
(W_F0, W_F1, W_F2, W_F3, W_X0, W_X1, W_X2, W_X3, W_HK, W_TAU0) = range(31, 41)
# the oscillator's state (flags 1.0 / 0.0) and the local time s of the current piece,
(W_Y, W_YP, W_LAM, W_SIG, W_STICKING, W_FROM_EVENT, W_S) = range(41, 48)
# and the result slots accumulated (prm[W_RES + R_*])
W_RES = 48
# then the spring's (run_record_spring): the stiffness of the current phase in a signal,
# the bearing's constants, the phase (flag, rho, plastic offset p), its (k, 1/k, c), the
# yielding phase's damper constants, and the spring's outputs
(P_K, P_KYH0, P_C3K, W_ALPHA, W_UY, W_YIELDING, W_RHO, W_PL, W_KS, W_INVKS, W_SQKS,
 W_CST, W_QY, W_RTY, W_K3Y, W_K4Y, W_E_HYST, W_PEAK_R,
 W_Z_FINAL) = range(W_RES + N_RES, W_RES + N_RES + 19)
N_P = W_RES + N_RES + 19

# 3-point Gauss-Legendre nodes/weights on [-1, 1] (exact for degree 5).  The integrands
# are cubics times the homogeneous solution, whose rates are at most r = max(1, 2 zeta)
# (unit frequency; an over-damped root -zeta - sqrt(zeta^2 - 1) > -2 zeta), so a panel of
# length w errs by w^7 (3!)^4 / (7 (6!)^3) |f^(6)| ~ 5e-7 (r w)^7 |f|: ~5e-14 relative at
# r w = 0.1 (a record's sample interval is shorter still: 0.025 at dt = 0.01 s, T = 2.5 s).
GL_X = (-0.7745966692414834, 0.0, 0.7745966692414834)
GL_W = (0.5555555555555556, 0.8888888888888888, 0.5555555555555556)
GL_MAX = 0.1  # longest quadrature panel in tau, divided by r


@njit(cache=True)
def _particular(g0, g1, g2, g3, zeta, inv_k=1.0):
    """Coefficients of the cubic ``y_p`` with ``y_p'' + 2 zeta y_p' + k y_p = G``.

    Matching powers of ``s`` from the top: ``k d3 = g3``, ``k d2 + 6 zeta d3 = g2``,
    ``k d1 + 4 zeta d2 + 6 d3 = g1``, ``k d0 + 2 zeta d1 + 2 d2 = g0`` (``inv_k = 1/k``;
    1 for the linear spring, where the products are exact).
    """
    d3 = g3 * inv_k
    d2 = (g2 - 6.0 * zeta * d3) * inv_k
    d1 = (g1 - 4.0 * zeta * d2 - 6.0 * d3) * inv_k
    d0 = (g0 - 2.0 * zeta * d1 - 2.0 * d2) * inv_k
    return d0, d1, d2, d3


@njit(cache=True)
def _basis(t, zeta, k, q, rt):
    """``damped_basis`` of ``y'' + 2 zeta y' + k y = 0`` (``q = k - zeta^2``).

    ``damped_basis`` holds for any ``k`` except its long over-damped branch, which
    takes the slow rate ``zeta - rt = 1 / (zeta + rt)`` of ``k = 1``; for ``k != 1`` it
    is ``k / (zeta + rt)`` (free of cancellation too), written out here.
    """
    if k != 1.0 and q < 0.0 and rt * t > 1.0:
        e1 = math.exp(-k * t / (zeta + rt))
        e2 = math.exp(-(zeta + rt) * t)
        c = 0.5 * (e1 + e2)
        return c, 0.5 * (e1 - e2) / rt, c - 1.0
    return damped_basis(t, zeta, q, rt)


@njit(cache=True)
def _stiff_coeffs(zeta, k):
    """Bounds ``|y'''| <= K3 R``, ``|y''''| <= K4 R`` of ``y'' + 2 zeta y' + k y = 0``.

    ``R = hypot(sqrt(k) y, y')`` never grows (``d(R^2/2) = -2 zeta y'^2``);
    ``y''' = (4 zeta^2 - k) y' + 2 zeta k y``, ``y'''' = (4 zeta k - 8 zeta^3) y' +
    k (k - 4 zeta^2) y`` (Cauchy-Schwarz).  ``k = 1``: ``deriv_coeffs``.
    """
    z2 = zeta * zeta
    sk = math.sqrt(k)
    return (math.hypot(4.0 * z2 - k, 2.0 * zeta * sk),
            math.hypot(4.0 * zeta * k - 8.0 * z2 * zeta, sk * (k - 4.0 * z2)))


@njit(cache=True)
def _slide_state(p, s, sp=None):
    """``y, y', y'', y'''`` of a sliding piece at interval-local time ``s``.

    ``y'`` is the value at the piece start plus increments that are all O(s - s0)
    (``e^{-zeta t} C - 1`` from ``damped_basis``): no cancellation right after an
    event, where ``y'(s0) = 0`` exactly.
    """
    zeta = p[P_ZETA]
    s0 = p[P_S0]
    t = s - s0
    # the phase's stiffness: 1 (a constant: the linear spring's own operations), or
    # alpha while yielding; k y_h0 and 4 zeta^2 - k are set with the piece
    k = 1.0 if sp is None else p[P_K]
    c, ss, cm1 = _basis(t, zeta, k, p[P_Q], p[P_RT])
    yh0 = p[P_YH0]
    yh1 = p[P_YH1]
    kyh0 = yh0 if sp is None else p[P_KYH0]
    d0 = p[P_D0]
    d1 = p[P_D1]
    d2 = p[P_D2]
    d3 = p[P_D3]
    yh = (c + zeta * ss) * yh0 + ss * yh1
    yhp = -ss * kyh0 + (c - zeta * ss) * yh1
    dyhp = -ss * kyh0 + (cm1 - zeta * ss) * yh1
    y = yh + ((d3 * s + d2) * s + d1) * s + d0
    yp = p[P_YP0] + dyhp + t * (2.0 * d2 + 3.0 * d3 * (s + s0))
    kyh = k * yh
    ypp = -2.0 * zeta * yhp - kyh + 2.0 * d2 + 6.0 * d3 * s
    c3k = (4.0 * zeta * zeta - 1.0) if sp is None else p[P_C3K]
    yppp = c3k * yhp + 2.0 * zeta * kyh + 6.0 * d3
    return y, yp, ypp, yppp


@njit(cache=True)
def _eval(mode, p, s, sp=None):
    """A signal ``g`` and ``g', g''`` at ``s``: mode 0 ``sig y'``, mode 1 ``1 - b f_req``,
    mode 2 ``u_y - sig z`` (elastic, sliding: ``z = y - p``)."""
    if mode == 0:
        sig = p[P_SIG]
        _, yp, ypp, yppp = _slide_state(p, s, sp)
        return sig * yp, sig * ypp, sig * yppp
    if sp is not None and mode == 2:
        sig = p[P_SIG]
        y, yp, ypp, _ = _slide_state(p, s, sp)
        return p[W_UY] - sig * (y - p[W_PL]), -sig * yp, -sig * ypp
    b = p[P_SIG]
    c1 = p[P_C1]
    c2 = p[P_C2]
    c3 = p[P_C3]
    fz = ((c3 * s + c2) * s + c1) * s + p[P_C0]
    # g = 1 - b (lam - F(s))
    return (1.0 - b * p[P_LAM]) + b * fz, b * ((3.0 * c3 * s + 2.0 * c2) * s + c1), \
        b * (6.0 * c3 * s + 2.0 * c2)


@njit(cache=True)
def _refine(mode, p, lo, hi, root_tol, tol_g, sp=None):
    """Safeguarded Newton in a bracket on which g decreases from >= 0 to <= 0."""
    x = lo
    g, g1, _ = _eval(mode, p, x, sp)
    if g <= 0.0:
        return lo
    for _ in range(MAX_REFINE_STEPS):
        if g1 < 0.0:
            xn = x - g / g1
            if not (xn > lo and xn < hi):
                xn = 0.5 * (lo + hi)
        else:
            xn = 0.5 * (lo + hi)
        gn, g1n, _ = _eval(mode, p, xn, sp)
        step = abs(xn - x)
        if gn > 0.0:
            lo = xn
        else:
            hi = xn
        x = xn
        g = gn
        g1 = g1n
        if step <= root_tol or hi - lo <= root_tol or gn == 0.0:
            break
        if abs(gn) <= tol_g and abs(gn) <= root_tol * abs(g1n):
            break
    return x


@njit(cache=True)
def _lower_step(g, g1, b2):
    """First positive root of ``g + g1 t - b2 t^2 / 2`` (``g > 0``): a safe step.

    ``2 g / (sqrt(g1^2 + 2 b2 g) - g1)`` is the rationalised root (no cancellation
    for either sign of ``g1``); ``inf`` when the bound never reaches zero.
    """
    den = math.sqrt(g1 * g1 + 2.0 * b2 * g) - g1
    if den <= 0.0:
        return math.inf
    return 2.0 * g / den


@njit(cache=True)
def _first_zero(mode, p, s0, s_end, b2, b3, tol_g, root_tol, must_leave=False, sp=None):
    """First zero of the signal in ``[s0, s_end]``: ``(outcome, s)``.

    ``|g''| <= b2`` and ``|g'''| <= b3`` on the whole interval.  From a point with
    ``g > 0`` the step to the first root of ``g + g' t - b2 t^2 / 2`` (a lower bound
    of g) cannot pass a zero.  When the upper bound ``g + g' t + b2 t^2 / 2`` reaches
    zero first at ``t_up`` (``g' < 0``), ``t_up < -g'/b2`` so ``g' < 0`` on the whole
    bracket: exactly one zero, refined by safeguarded Newton.  Starting on ``g = 0``
    (an event), the first non-vanishing derivative's lower bound gives the leaving
    step.  Near a tangential approach (safe step below ``T_GRAZE``) the minimum of
    ``g`` is located by Newton on ``g'``: at or below ``tol_g`` it is a touch.

    ``must_leave``: the phase starts at an event whose physics says it leaves (a
    slide after a stick end or a reversal), and a ``g'(s0)`` of either sign within
    rounding is that of the located event, not of the motion: the second
    derivative decides (``g'' > 0``), or the start is degenerate.
    """
    s = s0
    g, g1, g2 = _eval(mode, p, s, sp)
    if g < -tol_g:
        return Z_ROOT, s0  # already past a zero (e.g. sticking that cannot hold)
    if g <= tol_g:
        # on (or within rounding of) a zero: leave it, or it is a zero right here
        if g1 > tol_g:
            t = math.inf if b2 == 0.0 else g1 / b2  # g >= g1^2 / (2 b2) there
        elif g1 < -tol_g and not must_leave:
            return Z_ROOT, s0
        elif g2 > 0.0:
            t = math.inf if b3 == 0.0 else 1.5 * g2 / b3  # g >= g2 t^2 / 4 there
        elif g2 < 0.0 and not must_leave:
            return Z_ROOT, s0
        else:
            return Z_DEGENERATE, s0
        if s + t >= s_end:
            return Z_NONE, s_end
        s += t
        g, g1, g2 = _eval(mode, p, s, sp)
        if g <= 0.0:
            return Z_ROOT, s
    for _ in range(MAX_SAFE_STEPS):
        t_lo = _lower_step(g, g1, b2)
        if g1 < 0.0:
            d_up = g1 * g1 - 2.0 * b2 * g
            if d_up >= 0.0:
                t_up = 2.0 * g / (math.sqrt(d_up) - g1)
                if s + t_up <= s_end:
                    a = min(s + t_lo, s + t_up)
                    x = _refine(mode, p, a, s + t_up, root_tol, tol_g, sp)
                    # d_up = 0 (g is the bounding parabola itself) allows a double
                    # root: a zero from which g would dip by at most its rounding
                    # level (g'^2 / (2 g'') <= tol_g, g'' > 0) is a touch
                    _, gx1, gx2 = _eval(mode, p, x, sp)
                    if gx2 > 0.0 and gx1 * gx1 <= 2.0 * gx2 * tol_g:
                        return Z_TOUCH, x
                    return Z_ROOT, x
        if t_lo >= s_end - s:
            return Z_NONE, s_end
        if g1 < 0.0 and t_lo < T_GRAZE and g2 > 0.0:
            # near-touch: Newton on g' for the minimum, then certified: on [s, x]
            # g'' >= g''(s) - b3 (x - s) > 0 when x - s < g''(s) / b3, so g is convex
            # there and its minimum on [s, x] is >= g(x) - max(g'(x), 0) (x - s)
            x = s
            gx, gx1, gx2 = g, g1, g2
            for _ in range(60):
                if gx2 <= 0.0:
                    break
                dx = -gx1 / gx2
                xn = min(x + dx, s_end)
                if xn <= x:
                    break
                x = xn
                gx, gx1, gx2 = _eval(mode, p, x, sp)
                if abs(dx) <= root_tol or x >= s_end:
                    break
            if x > s and (b3 == 0.0 or (x - s) * b3 < g2):
                low = gx - max(gx1, 0.0) * (x - s)
                if low > tol_g:
                    if x >= s_end:
                        return Z_NONE, s_end
                    s = x
                    g, g1, g2 = gx, gx1, gx2
                    continue
                if gx < -tol_g:
                    # one sign change in [s, x] (convex, g(s) > 0 > g(x))
                    return Z_ROOT, _refine(mode, p, s, x, root_tol, tol_g, sp)
                if abs(gx) <= tol_g and abs(gx1) <= math.sqrt(2.0 * max(gx2, 0.0) * tol_g):
                    return Z_TOUCH, x
            # not certified: an ordinary safe step (bounded by MAX_SAFE_STEPS)
        s += t_lo
        g, g1, g2 = _eval(mode, p, s, sp)
        if g <= 0.0:
            # only by rounding (the lower bound was >= 0 there)
            return Z_ROOT, s
    return Z_BUDGET, s


@njit(cache=True)
def _xpoly(x0, x1, x2, x3, s):
    """Support displacement X, velocity X', acceleration X'' and X''' (cubic in s)."""
    return (((x3 * s + x2) * s + x1) * s + x0, (3.0 * x3 * s + 2.0 * x2) * s + x1,
            6.0 * x3 * s + 2.0 * x2, 6.0 * x3)


@njit(cache=True)
def _setup_slide(p, sig, s0, y, yp, c0, c1, c2, c3, eta, zeta, q, rt, k=1.0, inv_k=1.0,
                 sq_k=1.0, sp=None):
    """Fill ``p`` for a sliding piece from ``(y, y')`` at ``s0``.

    With the bearing (``sp`` not None) ``k`` is the phase's stiffness (``q = k -
    zeta^2``, ``inv_k = 1/k``, ``sq_k = sqrt(k)``).  Returns ``(R, d1, d2, d3)``: ``R =
    hypot(sqrt(k) y_h, y_h')`` of the free part at ``s0`` (the derivative bounds scale
    with it) and the particular cubic's coefficients.
    """
    d0, d1, d2, d3 = _particular(c0 - eta * sig, c1, c2, c3, zeta,
                                 1.0 if sp is None else inv_k)
    ypar = ((d3 * s0 + d2) * s0 + d1) * s0 + d0
    yppar = (3.0 * d3 * s0 + 2.0 * d2) * s0 + d1
    p[P_SIG] = sig
    p[P_S0] = s0
    p[P_YH0] = y - ypar
    p[P_YH1] = yp - yppar
    p[P_YP0] = yp
    p[P_D0] = d0
    p[P_D1] = d1
    p[P_D2] = d2
    p[P_D3] = d3
    p[P_ZETA] = zeta
    p[P_Q] = q
    p[P_RT] = rt
    if sp is None:
        return math.hypot(p[P_YH0], p[P_YH1]), d1, d2, d3
    p[P_K] = k
    p[P_KYH0] = k * p[P_YH0]
    p[P_C3K] = 4.0 * zeta * zeta - k
    r = math.hypot(sq_k * p[P_YH0], p[P_YH1])
    return r, d1, d2, d3


@njit(cache=True)
def _energy_piece(mode, p, sa, sb, kappa, zeta, eta, x0, x1, x2, x3, c0, c1, c2, c3,
                  sp=None):
    """Input and dashpot energy over one piece by Gauss-Legendre quadrature.

    Power in: ``kappa F y' + f X'``; dashpot: ``2 zeta (y' + X')^2``.
    """
    e_in = 0.0
    e_d = 0.0
    length = sb - sa
    if length <= 0.0:
        return 0.0, 0.0
    n = int(math.ceil(length * max(1.0, 2.0 * zeta) / GL_MAX))
    w = length / n
    for j in range(n):
        a = sa + j * w
        for i in range(3):
            s = a + 0.5 * w * (GL_X[i] + 1.0)
            _, xp, _, _ = _xpoly(x0, x1, x2, x3, s)
            fz = ((c3 * s + c2) * s + c1) * s + c0
            if mode == 0:
                _, yp, _, _ = _slide_state(p, s, sp)
                f = -eta * p[P_SIG]
            else:
                yp = 0.0
                f = p[P_LAM] - fz
            qp = yp + xp
            e_in += 0.5 * w * GL_W[i] * (kappa * fz * yp + f * xp)
            e_d += 0.5 * w * GL_W[i] * (2.0 * zeta * qp * qp)
    return e_in, e_d


@njit(cache=True)
def _slide_accel(y, yp, sig, s, eta, zeta, x0, x1, x2, x3, k=1.0, cst=0.0, sp=None):
    """:func:`_accel` while sliding, from the state ``y, y'`` at ``s`` (computed once);
    the spring force is ``k y + cst`` (``y`` for the linear spring)."""
    xx, xp, _, _ = _xpoly(x0, x1, x2, x3, s)
    r = y if sp is None else k * y + cst
    return -eta * sig - 2.0 * zeta * (yp + xp) - (r + xx)


@njit(cache=True)
def _accel(mode, p, s, eta, zeta, x0, x1, x2, x3, c0, c1, c2, c3, sp=None):
    """Total (absolute) acceleration of the mass ``A = f - 2 zeta q' - q``, ``q = y + X``."""
    if mode == 0:
        y, yp, _, _ = _slide_state(p, s, sp)
        return _slide_accel(y, yp, p[P_SIG], s, eta, zeta, x0, x1, x2, x3, p[P_K], p[W_CST],
                            sp)
    xx, xp, _, _ = _xpoly(x0, x1, x2, x3, s)
    fz = ((c3 * s + c2) * s + c1) * s + c0
    lam = p[P_LAM]
    return (lam - fz) - 2.0 * zeta * xp - (lam + xx)


@njit(cache=True)
def _accel_rate(p, s, zeta, x0, x1, x2, x3, sp=None):
    """``A'`` and ``A''`` while sliding (``A = -eta sig - 2 zeta q' - (k y + c + X)``)."""
    _, yp, ypp, yppp = _slide_state(p, s, sp)
    _, xp, xpp, xppp = _xpoly(x0, x1, x2, x3, s)
    k = 1.0 if sp is None else p[P_K]
    return -2.0 * zeta * (ypp + xpp) - (k * yp + xp), \
        -2.0 * zeta * (yppp + xppp) - (k * ypp + xpp)


@njit(cache=True)
def _slide_peak_accel(p, sa, sb, eta, zeta, x0, x1, x2, x3, c0, c1, c2, c3, sp=None):
    """Largest |A| at an interior stationary point of a sliding piece (0 if none).

    A stationary point is bracketed by a sign change of ``A'`` between the piece's
    ends (pieces are at most one sample interval long, short against the
    oscillator's period) and located by safeguarded Newton.
    """
    da, _ = _accel_rate(p, sa, zeta, x0, x1, x2, x3, sp)
    db, _ = _accel_rate(p, sb, zeta, x0, x1, x2, x3, sp)
    if da * db >= 0.0:
        return 0.0, sa
    lo = sa
    hi = sb
    x = 0.5 * (lo + hi)
    for _ in range(60):
        d, dd = _accel_rate(p, x, zeta, x0, x1, x2, x3, sp)
        if (d > 0.0) == (da > 0.0):
            lo = x
        else:
            hi = x
        xn = x - d / dd if dd != 0.0 else 0.5 * (lo + hi)
        if not (xn > lo and xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * (1.0 + abs(x)) or hi - lo <= 1e-15 * (1.0 + abs(x)):
            x = xn
            break
        x = xn
    return abs(_accel(0, p, x, eta, zeta, x0, x1, x2, x3, c0, c1, c2, c3, sp)), x


# ---------------------------------------------------------------------------
# run_record and its steps.  The run's state lives in prm after a signal's
# parameters (the W_* slots), its counters in a small int64 array iv (I_*).
# The steps run on every interval (_rest_interval, _stick_search, _slide_search,
# _slide_piece, _piece_outputs, _creeps_to_rest) take prm as their only array,
# return once and are inlined (inline="always"): numba's reference-count pruning
# copes with one array passed into an inlined function, not with several (the
# state spread over several arrays ran 2x slower).  The steps of an event (a few
# per event) and of dense output take the buffers too and are plain calls.
# ---------------------------------------------------------------------------

# iv slots; the five event counts sit in the order of the kind codes (I_N_SS + kind)
(I_N_EV, I_JS, I_N_SS, I_N_SE, I_N_RV, I_N_YS, I_N_YE, I_LAST_KIND, I_STATUS,
 I_DONE) = range(10)
N_I = 10


@njit(cache=True)
def _peak_y(prm, y, tau):
    """Keep the largest ``|y|`` and its time."""
    if abs(y) > prm[W_RES + R_PEAK_Y]:
        prm[W_RES + R_PEAK_Y] = abs(y)
        prm[W_RES + R_TAU_PEAK_Y] = tau


@njit(cache=True)
def _push_event(prm, iv, ev_tau, ev_y, ev_kind, tau, y, kind, peak):
    """Append an event and count it (``peak``: then offer ``|y|`` to the peak).

    False, with status ST_EVENT_BUDGET and nothing written, when the buffer is full.
    """
    n = iv[I_N_EV]
    if n >= ev_tau.shape[0]:
        iv[I_STATUS] = ST_EVENT_BUDGET
        return False
    ev_tau[n] = tau
    ev_y[n] = y
    ev_kind[n] = kind
    iv[I_N_EV] = n + 1
    iv[I_N_SS + kind] += 1
    iv[I_LAST_KIND] = kind
    if peak:
        _peak_y(prm, y, tau)
    return True


@njit(cache=True)
def _stop(prm, iv, status, tau):
    """End the run on a failed search, at ``tau`` (a diagnostic)."""
    iv[I_STATUS] = status
    prm[W_RES + R_TAU_REST] = tau
    iv[I_DONE] = 1


@njit(cache=True, inline="always")
def _rest_interval(prm, kk, n_int):
    """Interval ``kk`` after the record: the support rests (F = f_post, X = x_post)."""
    prm[W_F0] = prm[W_F_POST]
    prm[W_F1] = 0.0
    prm[W_F2] = 0.0
    prm[W_F3] = 0.0
    prm[W_X0] = prm[W_X_POST]
    prm[W_X1] = 0.0
    prm[W_X2] = 0.0
    prm[W_X3] = 0.0
    prm[W_HK] = prm[W_H_POST]
    prm[W_TAU0] = n_int * prm[W_H] + (kk - n_int) * prm[W_H_POST]


@njit(cache=True)
def _record_end(prm, iv, ev_tau, ev_y, ev_kind, sp=None):
    """The record has ended: the support stops (``y' += jump``) and rests from here on.

    False when the event buffer is full (the run stops there).
    """
    jump = prm[W_JUMP]
    tau0 = prm[W_TAU0]
    y = prm[W_Y]
    if jump != 0.0:
        if prm[W_STICKING] != 0.0:
            prm[W_STICKING] = 0.0
            prm[W_YP] = jump
            prm[W_SIG] = 1.0 if jump > 0.0 else -1.0
            prm[W_FROM_EVENT] = 0.0
            if not _push_event(prm, iv, ev_tau, ev_y, ev_kind, tau0, y, K_STICK_END, False):
                return False
        else:
            yp_old = prm[W_YP]
            yp = yp_old + jump
            prm[W_YP] = yp
            if abs(yp) <= 64.0 * EPS * (abs(yp_old) + abs(jump)):
                # the support stops at the mass's own (absolute) velocity 0, e.g. a
                # mass resting at -eta sig while the belt slid under it: v_rel = 0
                # within rounding, an end of sliding
                prm[W_YP] = 0.0
                fr = y - prm[W_F0]
                sticks = abs(fr) <= prm[W_ETA]
                kind = K_STICK_START if sticks else K_REVERSAL
                if not _push_event(prm, iv, ev_tau, ev_y, ev_kind, tau0, y, kind, True):
                    return False
                if sticks:
                    prm[W_STICKING] = 1.0
                    prm[W_LAM] = y
                else:
                    prm[W_SIG] = -1.0 if fr > 0.0 else 1.0
                    prm[W_FROM_EVENT] = 1.0
            else:
                prm[W_SIG] = 1.0 if yp > 0.0 else -1.0
    lam = prm[W_LAM] if sp is None else prm[W_LAM] + prm[W_CST]  # the spring force
    if prm[W_STICKING] != 0.0 and abs(lam - prm[W_F0]) <= 1.0:
        prm[W_RES + R_TAU_REST] = tau0
        iv[I_DONE] = 1
    return True


@njit(cache=True)
def _start_rule(prm):
    """At rest relative to the surface, stick iff ``|f_req(0)| <= 1``."""
    y = prm[W_Y]
    yp = prm[W_YP]
    fr = y - prm[W_F0]
    if yp == 0.0 and abs(fr) <= 1.0:
        prm[W_STICKING] = 1.0
        prm[W_LAM] = y
    elif yp == 0.0:
        prm[W_STICKING] = 0.0
        prm[W_SIG] = -1.0 if fr > 0.0 else 1.0
        prm[W_FROM_EVENT] = 1.0
    else:
        prm[W_SIG] = 1.0 if yp > 0.0 else -1.0


@njit(cache=True)
def _dense_samples(mode, prm, iv, s, s_b, sample_tau, samples, sp=None):
    """Dense output (y, y', A, stick) at the sample times in the piece ``[s, s_b]``."""
    tau0 = prm[W_TAU0]
    js = iv[I_JS]
    m = sample_tau.shape[0]
    while js < m and sample_tau[js] <= tau0 + s_b:
        sx = max(sample_tau[js] - tau0, s)
        if mode == 0:
            yy, yyp, _, _ = _slide_state(prm, sx, sp)
            samples[js, 0] = yy
            samples[js, 1] = yyp
            samples[js, 2] = _slide_accel(yy, yyp, prm[P_SIG], sx, prm[W_ETA], prm[W_ZETA],
                                          prm[W_X0], prm[W_X1], prm[W_X2], prm[W_X3],
                                          prm[P_K], prm[W_CST], sp)
            samples[js, 3] = 0.0
        else:
            samples[js, 0] = prm[W_LAM]
            samples[js, 1] = 0.0
            samples[js, 2] = _accel(1, prm, sx, prm[W_ETA], prm[W_ZETA], prm[W_X0],
                                    prm[W_X1], prm[W_X2], prm[W_X3], prm[W_F0], prm[W_F1],
                                    prm[W_F2], prm[W_F3], sp)
            samples[js, 3] = 1.0
        if sp is not None:
            _spring_sample(prm, samples, js)
        js += 1
    iv[I_JS] = js


@njit(cache=True, inline="always")
def _spring_sample(prm, samples, js):
    """The bearing's columns of sample ``js`` from its ``y`` (column 0): ``r = k y + c``
    of the current phase (column 4) and the plastic part ``z`` (column 5: ``y - p``
    elastic, ``rho u_y`` yielding)."""
    y = samples[js, 0]
    samples[js, 4] = prm[W_KS] * y + prm[W_CST]
    samples[js, 5] = prm[W_RHO] * prm[W_UY] if prm[W_YIELDING] != 0.0 else y - prm[W_PL]


@njit(cache=True, inline="always")
def _piece_outputs(mode, prm, s, s_b, a_s, a_b, sp=None):
    """Energies and acceleration peak of the piece ``[s, s_b]`` (mode 0 slide, 1 stick).

    The peak |A| of a piece is at an end or, sliding, at an interior stationary point.
    Sliding, ``a_s`` and ``a_b`` are A at the ends (from the end states the caller
    has); sticking they are computed here (A is the ground's acceleration, linear on
    an interval).
    """
    eta = prm[W_ETA]
    zeta = prm[W_ZETA]
    x0, x1, x2, x3 = prm[W_X0], prm[W_X1], prm[W_X2], prm[W_X3]
    c0, c1, c2, c3 = prm[W_F0], prm[W_F1], prm[W_F2], prm[W_F3]
    tau0 = prm[W_TAU0]
    if prm[W_ENERGY] != 0.0:
        a_in, a_d = _energy_piece(mode, prm, s, s_b, prm[W_KAPPA], zeta, eta, x0, x1, x2,
                                  x3, c0, c1, c2, c3, sp)
        prm[W_RES + R_E_IN] += a_in
        prm[W_RES + R_E_GROSS] += abs(a_in)  # the scale of the balance's rounding
        prm[W_RES + R_E_DAMP] += a_d
    if mode == 1:
        a_s = _accel(1, prm, s, eta, zeta, x0, x1, x2, x3, c0, c1, c2, c3, sp)
        a_b = _accel(1, prm, s_b, eta, zeta, x0, x1, x2, x3, c0, c1, c2, c3, sp)
    for sx, av in ((s, abs(a_s)), (s_b, abs(a_b))):
        if av > prm[W_RES + R_PEAK_A]:
            prm[W_RES + R_PEAK_A] = av
            prm[W_RES + R_TAU_PEAK_A] = tau0 + sx
    if mode == 0:
        av, sx = _slide_peak_accel(prm, s, s_b, eta, zeta, x0, x1, x2, x3, c0, c1, c2, c3,
                                   sp)
        if av > prm[W_RES + R_PEAK_A]:
            prm[W_RES + R_PEAK_A] = av
            prm[W_RES + R_TAU_PEAK_A] = tau0 + sx


@njit(cache=True, inline="always")
def _stick_search(prm, post, fn1, sp=None):
    """First release of sticking in ``[s, hk]``: ``(outcome, s_hit, b_hit)``.

    ``b_hit`` is the sign of ``f_req`` at the release (``f_req = b_hit``); each side
    ``1 - b f_req`` is searched up to the earliest release found so far.  ``fn1``:
    the next interval's forcing slope ``F'``.
    """
    lam = prm[W_LAM] if sp is None else prm[W_LAM] + prm[W_CST]  # the spring force
    s = prm[W_S]
    c0, c1, c2, c3 = prm[W_F0], prm[W_F1], prm[W_F2], prm[W_F3]
    hk = prm[W_HK]
    root_tol = prm[W_ROOT_TOL]
    prm[P_LAM] = lam
    prm[P_C0] = c0
    prm[P_C1] = c1
    prm[P_C2] = c2
    prm[P_C3] = c3
    # |F| <= bound on [0, hk]: no release while |r| + bound < 1
    bound = abs(c0) + (abs(c1) + (abs(c2) + abs(c3) * hk) * hk) * hk
    out = Z_NONE
    s_hit = hk
    b_hit = 0.0
    if abs(lam) + bound >= 1.0:
        b2 = 2.0 * abs(c2) + 6.0 * abs(c3) * hk
        b3 = 6.0 * abs(c3)
        tolg = 64.0 * EPS * (1.0 + abs(lam) + bound)
        for bi in range(2):
            b = 1.0 if bi == 0 else -1.0
            prm[P_SIG] = b
            sa = s
            for _t in range(64):
                o, sr = _first_zero(1, prm, sa, s_hit, b2, b3, tolg, root_tol)
                if o == Z_DEGENERATE:
                    o = _held_at_bound(prm, sr, b)
                if o == Z_TOUCH:
                    # a tangential touch of |f_req| = 1 does not end sticking
                    g, g1, g2 = _eval(1, prm, sr)
                    tt = math.inf if b3 == 0.0 else 1.5 * max(g2, 0.0) / b3
                    if g2 <= 0.0 or sr + tt >= s_hit:
                        o = Z_NONE
                        break
                    sa = sr + tt
                    continue
                break
            if o == Z_ROOT and sr <= s_hit:
                out = Z_ROOT
                s_hit = sr
                b_hit = b
            elif o == Z_BUDGET or o == Z_DEGENERATE:
                out = o
                s_hit = sr
                break
    if out == Z_ROOT and not post and s_hit >= hk - root_tol:
        # |f_req| reaches 1 on the sample instant ending the interval, where the
        # forcing's slope changes: it is a release only if f_req goes on outward in
        # the next interval (else |f_req| touched 1 at a kink)
        if b_hit * fn1 >= 0.0:  # d(1 - b f_req)/ds = b F' >= 0: not outward
            out = Z_NONE
            s_hit = hk
    return out, s_hit, b_hit


@njit(cache=True, inline="always")
def _held_at_bound(prm, s, b):
    """The release search's degenerate start, sticking: ``g = 1 - b f_req`` and ``g'``
    vanish within rounding at ``s`` and ``g''(s) = 0``.

    ``g`` is a cubic on the interval (``F`` is), so ``g(s + t) = g + g' t + g''' t^3 / 6``
    with ``g''' = 6 b c3`` constant.  With ``g' >= 0`` and ``g''' >= 0`` it never
    decreases: ``|f_req|`` stays at (or, by rounding, within ``tol_g`` of) the static
    bound, which holds the block (the modified Coulomb law): no release on this side
    (``Z_NONE``; a plateau ``|f_req| = 1`` included).  With ``g' <= 0`` and ``g''' <=
    0``, not both 0, ``|f_req|`` exceeds 1 at once: the release is at ``s``
    (``Z_ROOT``).  Mixed signs stay degenerate (rounding would decide the side).
    """
    _, g1, _ = _eval(1, prm, s)
    g3 = b * prm[P_C3]
    if g1 >= 0.0 and g3 >= 0.0:
        return Z_NONE
    if g1 <= 0.0 and g3 <= 0.0:
        return Z_ROOT
    return Z_DEGENERATE


@njit(cache=True)
def _stick_end(prm, iv, ev_tau, ev_y, ev_kind, s_b, b_hit):
    """Stick end at ``f_req = b_hit``: slide with ``sig = -b``.  False if the run stops."""
    lam = prm[W_LAM]
    if not _push_event(prm, iv, ev_tau, ev_y, ev_kind, prm[W_TAU0] + s_b, lam, K_STICK_END,
                       False):
        iv[I_DONE] = 1
        return False
    prm[W_STICKING] = 0.0
    prm[W_SIG] = -b_hit
    prm[W_Y] = lam
    prm[W_YP] = 0.0
    prm[W_FROM_EVENT] = 1.0
    prm[W_S] = s_b
    return True


@njit(cache=True, inline="always")
def _slide_search(prm, sp=None):
    """Set up the sliding piece from ``s`` and find its first ``v_rel = 0``: ``(o, s)``."""
    s = prm[W_S]
    eta = prm[W_ETA]
    hk = prm[W_HK]
    from_event = prm[W_FROM_EVENT] != 0.0
    k3 = prm[W_K3]
    k4 = prm[W_K4]
    if sp is None:
        r, d1, d2, d3 = _setup_slide(prm, prm[W_SIG], s, prm[W_Y], prm[W_YP], prm[W_F0],
                                     prm[W_F1], prm[W_F2], prm[W_F3], eta, prm[W_ZETA],
                                     prm[W_Q], prm[W_RT])
    else:
        yld = prm[W_YIELDING] != 0.0  # the yielding stiffness alpha, else 1
        if yld:
            k3 = prm[W_K3Y]
            k4 = prm[W_K4Y]
        r, d1, d2, d3 = _setup_slide(prm, prm[W_SIG], s, prm[W_Y], prm[W_YP],
                                     prm[W_F0] - prm[W_CST], prm[W_F1], prm[W_F2],
                                     prm[W_F3], eta, prm[W_ZETA],
                                     prm[W_QY] if yld else prm[W_Q],
                                     prm[W_RTY] if yld else prm[W_RT], prm[W_KS],
                                     prm[W_INVKS], prm[W_SQKS], sp)
    if from_event:
        prm[P_YP0] = 0.0  # v_rel = 0 exactly at an event
    # certified bounds of |g''|, |g'''| on the interval, and g's rounding level
    b2 = k3 * r + 6.0 * abs(d3)
    b3 = k4 * r
    scale = r + abs(d1) + (2.0 * abs(d2) + 3.0 * abs(d3) * hk) * hk + eta + 1e-300
    tolg = 64.0 * EPS * scale
    return _first_zero(0, prm, s, hk, b2, b3, tolg, prm[W_ROOT_TOL], from_event, sp)


@njit(cache=True)
def _slide_failed(prm, iv, ev_kind, o, sr, post):
    """The slide search found no zero (Z_BUDGET, Z_DEGENERATE): does the interval go on?

    A slide from an event it cannot leave sticks instead.  After a reversal,
    ``|f_req| = eta +`` (rounding): the tangential case, it sticks (``|f_req| <= 1``
    as ``eta <= 1``) and the reversal becomes a stick start.  After a stick end at
    ``eta = 1`` (e.g. on a sample instant where ``f_req'`` turns inward, the
    forcing's slope jumping there) ``|f_req|`` only touched 1: the stick end is
    dropped and sticking goes on (a repeat is bounded by the interval budget).
    Otherwise the run stops.
    """
    n_ev = iv[I_N_EV]
    kind = iv[I_LAST_KIND]
    if o == Z_DEGENERATE and prm[W_FROM_EVENT] != 0.0 and n_ev > 0 and \
            (kind == K_REVERSAL or kind == K_STICK_END):
        if kind == K_REVERSAL:
            ev_kind[n_ev - 1] = K_STICK_START
            iv[I_N_RV] -= 1
            iv[I_N_SS] += 1
        else:
            iv[I_N_EV] = n_ev - 1
            iv[I_N_SE] -= 1
        iv[I_LAST_KIND] = K_STICK_START
        prm[W_STICKING] = 1.0
        prm[W_LAM] = prm[W_Y]
        prm[W_FROM_EVENT] = 0.0
        if kind == K_REVERSAL and post:
            prm[W_RES + R_TAU_REST] = prm[W_TAU0] + prm[W_S]
            iv[I_DONE] = 1
            return False
        return True
    _stop(prm, iv, ST_SEARCH_BUDGET if o == Z_BUDGET else ST_DEGENERATE, prm[W_TAU0] + sr)
    return False


@njit(cache=True, inline="always")
def _slide_piece(prm, o, s, s_b, sp=None):
    """The sliding piece ``[s, s_b]``: outputs, and the state at its end.

    The end states are evaluated once, for the friction work, A at the ends and the
    next state.  False (nothing done) when the state at ``s_b`` is not finite.
    """
    ya, ypa, _, _ = _slide_state(prm, s, sp)
    yb, ypb, _, _ = _slide_state(prm, s_b, sp)
    finite = math.isfinite(yb) and math.isfinite(ypb)
    if finite:
        eta = prm[W_ETA]
        prm[W_RES + R_E_FRIC] += eta * abs(yb - ya)  # closed form: eta |dy|
        if sp is not None and prm[W_YIELDING] != 0.0:
            # the plastic part carries (1 - alpha) rho u_y through dy (rho dy > 0)
            prm[W_E_HYST] += (1.0 - prm[W_ALPHA]) * prm[W_UY] * prm[W_RHO] * (yb - ya)
        sig = prm[P_SIG]
        zeta = prm[W_ZETA]
        x0, x1, x2, x3 = prm[W_X0], prm[W_X1], prm[W_X2], prm[W_X3]
        k = prm[W_KS]
        c = prm[W_CST]
        _piece_outputs(0, prm, s, s_b,
                       _slide_accel(ya, ypa, sig, s, eta, zeta, x0, x1, x2, x3, k, c, sp),
                       _slide_accel(yb, ypb, sig, s_b, eta, zeta, x0, x1, x2, x3, k, c, sp),
                       sp)
        prm[W_Y] = yb
        # a zero-length piece (an event on the interval's end) hands its event on to
        # the next interval, where the forcing's slope may differ
        keep = prm[W_FROM_EVENT] != 0.0 and o == Z_NONE and s_b == s
        prm[W_FROM_EVENT] = 1.0 if keep else 0.0
        if o == Z_NONE:
            prm[W_YP] = ypb
    return finite


@njit(cache=True, inline="always")
def _creeps_to_rest(prm):
    """After the record, still sliding at an interval's end: within rounding of rest?

    Over- or critically damped creep can approach the equilibrium
    ``y* = f_post - eta sig`` without ``v_rel`` ever reaching 0; there
    ``|f_req| = eta <= 1``, so within rounding of ``y*`` it is at rest for ever.
    """
    ystar = prm[W_F_POST] - prm[W_ETA] * prm[W_SIG]
    return math.hypot(prm[W_Y] - ystar, prm[W_YP]) <= 64.0 * EPS * (abs(ystar) + 1.0)


@njit(cache=True)
def _creep_rest(prm, iv, ev_tau, ev_y, ev_kind):
    """At rest for ever after creeping (:func:`_creeps_to_rest`): a stick start."""
    y = prm[W_Y]
    tau = prm[W_TAU0] + prm[W_HK]
    iv[I_DONE] = 1
    if _push_event(prm, iv, ev_tau, ev_y, ev_kind, tau, y, K_STICK_START, True):
        prm[W_YP] = 0.0
        prm[W_STICKING] = 1.0
        prm[W_LAM] = y
        prm[W_RES + R_TAU_REST] = tau


@njit(cache=True)
def _slide_stop(prm, iv, ev_tau, ev_y, ev_kind, o, sr, post, sp=None):
    """End of sliding at ``sr`` (``v_rel = 0`` exactly): a stick start or a reversal.

    Modified Coulomb law: sticking starts iff ``|f_req| <= eta`` (a tangential touch
    has ``|f_req| = eta``: it sticks).  Returns whether the interval goes on.
    """
    y = prm[W_Y]
    tau0 = prm[W_TAU0]
    prm[W_YP] = 0.0
    rs = y if sp is None else prm[W_KS] * y + prm[W_CST]  # the spring force
    fr = rs - (((prm[W_F3] * sr + prm[W_F2]) * sr + prm[W_F1]) * sr + prm[W_F0])
    _peak_y(prm, y, tau0 + sr)
    if sp is not None:
        prm[W_PEAK_R] = max(prm[W_PEAK_R], abs(rs))  # |r| peaks where y' = 0 (monotone)
    sticks = abs(fr) <= prm[W_ETA] or (o == Z_TOUCH and abs(fr) <= 1.0)
    kind = K_STICK_START if sticks else K_REVERSAL
    if not _push_event(prm, iv, ev_tau, ev_y, ev_kind, tau0 + sr, y, kind, False):
        iv[I_DONE] = 1
        return False
    prm[W_S] = sr
    if sticks:
        prm[W_STICKING] = 1.0
        prm[W_LAM] = y
        if post:
            # no forcing left: |f_req| = |lam - f_post| <= eta <= 1 for ever
            prm[W_RES + R_TAU_REST] = tau0 + sr
            iv[I_DONE] = 1
            return False
    else:
        prm[W_SIG] = -1.0 if fr > 0.0 else 1.0
        prm[W_FROM_EVENT] = 1.0
    return True


@njit(cache=True)
def _yield_search(prm, s, s_b):
    """First yield start on the elastic slide ``[s, s_b]``: ``(outcome, s_y)``.

    ``g = u_y - sig z`` with ``z = y - p``; on the slide ``sig y' > 0`` (certified by the
    slide's search), so ``g`` decreases: a zero exists iff ``g(s_b) <= 0``, and then
    :func:`_first_zero` (mode 2) locates it.  A slide that starts on the yield surface
    (``g(s) = 0`` within rounding: a stick end or a slide after a yield end moving
    outward) yields at once, as the engine's departure rule decides.
    """
    if s_b <= s:
        return Z_NONE, s_b
    sig = prm[P_SIG]
    uy = prm[W_UY]
    pl = prm[W_PL]
    y = prm[W_Y]
    lvl = 64.0 * EPS * (uy + abs(pl) + abs(y))
    if uy - sig * (y - pl) <= lvl:
        return Z_ROOT, s
    yb, _, _, _ = _slide_state(prm, s_b, True)
    if uy - sig * (yb - pl) > 0.0:
        return Z_NONE, s_b
    # |g''| = |y''|, |g'''| = |y'''| on [0, hk] (elastic: k = 1, R = hypot(y_h, y_h'))
    hk = prm[W_HK]
    r = math.hypot(prm[P_YH0], prm[P_YH1])
    d2 = abs(prm[P_D2])
    d3 = abs(prm[P_D3])
    b2 = math.hypot(2.0 * prm[W_ZETA], 1.0) * r + 2.0 * d2 + 6.0 * d3 * hk
    b3 = prm[W_K3] * r + 6.0 * d3
    scale = lvl / (64.0 * EPS) + r + abs(prm[P_D0]) + \
        (abs(prm[P_D1]) + (d2 + d3 * hk) * hk) * hk
    o, sy = _first_zero(2, prm, s, s_b, b2, b3, 64.0 * EPS * scale, prm[W_ROOT_TOL], False,
                        True)
    if o == Z_TOUCH:
        o = Z_NONE  # a tangential touch starts no yielding (y' = 0 there)
    return o, sy


@njit(cache=True)
def _spring_phase(prm, yielding, rho, y):
    """Set the bearing's phase: yielding on ``z = rho u_y``, or elastic from ``y`` there.

    Elastic: ``p = y - rho u_y``, ``(k, c) = (1, -(1 - alpha) p)``; yielding: ``(alpha,
    (1 - alpha) rho u_y)``.
    """
    al = prm[W_ALPHA]
    uy = prm[W_UY]
    prm[W_RHO] = rho
    if yielding:
        prm[W_YIELDING] = 1.0
        prm[W_KS] = al
        prm[W_INVKS] = 1.0 / al
        prm[W_SQKS] = math.sqrt(al)
        prm[W_CST] = (1.0 - al) * rho * uy
    else:
        prm[W_YIELDING] = 0.0
        prm[W_PL] = y - rho * uy
        prm[W_KS] = 1.0
        prm[W_INVKS] = 1.0
        prm[W_SQKS] = 1.0
        prm[W_CST] = -(1.0 - al) * prm[W_PL]


@njit(cache=True)
def _yield_event(prm, iv, ev_tau, ev_y, ev_kind, s, start):
    """A yield start (``start``: onto ``z = sig u_y``) or end at ``s``.  False if full."""
    y = prm[W_Y]
    kind = K_YIELD_START if start else K_YIELD_END
    if not _push_event(prm, iv, ev_tau, ev_y, ev_kind, prm[W_TAU0] + s, y, kind, False):
        iv[I_DONE] = 1
        return False
    _spring_phase(prm, start, prm[P_SIG] if start else prm[W_RHO], y)
    prm[W_S] = s
    return True


@njit(cache=True)
def _finish(prm, iv, res, sample_tau, samples, kk, n_int, sp=None):
    """Final state, the dense samples after the rest, and ``res``."""
    # a run that neither came to rest nor hit another budget ran out of post-record
    # intervals
    if iv[I_STATUS] == ST_REST and not iv[I_DONE]:
        iv[I_STATUS] = ST_POST_BUDGET
    sticking = prm[W_STICKING] != 0.0
    lam = prm[W_LAM]
    yp = prm[W_YP]
    yf = lam if sticking else prm[W_Y]
    x_post = prm[W_X_POST]
    # dense samples after the rest: the mass sits at lam, the support at x_post
    for js in range(iv[I_JS], sample_tau.shape[0]):
        samples[js, 0] = yf
        samples[js, 1] = 0.0 if sticking else yp
        samples[js, 2] = (lam - prm[W_F_POST]) - (lam + x_post) if sticking else math.nan
        samples[js, 3] = 1.0 if sticking else 0.0
        if sp is not None:
            _spring_sample(prm, samples, js)
    iv[I_JS] = sample_tau.shape[0]
    for i in range(N_RES):
        res[i] = prm[W_RES + i]  # the peaks, energies and rest time accumulated
    qf = yf + x_post
    qpf = (0.0 if sticking else yp)
    res[R_E_FINAL] = 0.5 * (qf * qf + qpf * qpf) if prm[W_KAPPA] == 0.0 else \
        0.5 * (yf * yf + qpf * qpf)
    res[R_Y_FINAL] = yf
    if sp is not None:
        # the bearing's plastic part at the end (yielding: a post-record stick start)
        prm[W_Z_FINAL] = prm[W_RHO] * prm[W_UY] if prm[W_YIELDING] != 0.0 else yf - prm[W_PL]
        prm[W_PEAK_R] = max(prm[W_PEAK_R], abs(prm[W_KS] * yf + prm[W_CST]))
    res[R_N_STICK_START] = iv[I_N_SS]
    res[R_N_STICK_END] = iv[I_N_SE]
    res[R_N_REVERSAL] = iv[I_N_RV]
    res[R_N_POST] = max(kk - n_int + 1, 0)


@njit(cache=True)
def _run(coef, xcoef, n_post_max, sample_tau, samples, ev_tau, ev_y, ev_kind, res, prm, iv,
         sp=None):
    """The intervals of :func:`run_record`, each split at events into pieces."""
    n_int = coef.shape[0]
    m = sample_tau.shape[0]
    kk = 0
    for kk in range(n_int + n_post_max):
        post = kk >= n_int
        if post:
            _rest_interval(prm, kk, n_int)
        else:
            for j in range(4):
                prm[W_F0 + j] = coef[kk, j]
                prm[W_X0 + j] = xcoef[kk, j]
            prm[W_HK] = prm[W_H]
            prm[W_TAU0] = kk * prm[W_H]
        if kk == n_int and not _record_end(prm, iv, ev_tau, ev_y, ev_kind, sp):
            break
        if kk == 0:
            _start_rule(prm)
        if iv[I_DONE]:
            break
        fn1 = coef[kk + 1, 1] if kk + 1 < n_int else 0.0  # after the record: F constant
        prm[W_S] = 0.0
        n_here = 0
        while True:
            n_here += 1
            if n_here > MAX_EVENTS_PER_INTERVAL:
                iv[I_STATUS] = ST_INTERVAL_BUDGET
                iv[I_DONE] = 1
                break
            s = prm[W_S]
            if prm[W_STICKING] != 0.0:
                out, s_b, b_hit = _stick_search(prm, post, fn1, sp)
                if out == Z_BUDGET or out == Z_DEGENERATE:
                    _stop(prm, iv, ST_SEARCH_BUDGET if out == Z_BUDGET else ST_DEGENERATE,
                          prm[W_TAU0] + s_b)
                    break
                _piece_outputs(1, prm, s, s_b, 0.0, 0.0, sp)
                if iv[I_JS] < m and sample_tau[iv[I_JS]] <= prm[W_TAU0] + s_b:
                    _dense_samples(1, prm, iv, s, s_b, sample_tau, samples, sp)
                if out == Z_NONE or not _stick_end(prm, iv, ev_tau, ev_y, ev_kind, s_b,
                                                   b_hit):
                    break
                continue
            o, sr = _slide_search(prm, sp)
            if o == Z_BUDGET or o == Z_DEGENERATE:
                if _slide_failed(prm, iv, ev_kind, o, sr, post):
                    continue
                break
            s_b = prm[W_HK] if o == Z_NONE else sr
            if sp is not None and prm[W_YIELDING] == 0.0:
                oy, sy = _yield_search(prm, s, s_b)
                if oy == Z_BUDGET or oy == Z_DEGENERATE:
                    _stop(prm, iv, ST_SEARCH_BUDGET if oy == Z_BUDGET else ST_DEGENERATE,
                          prm[W_TAU0] + sy)
                    break
                if oy == Z_ROOT:
                    # the elastic slide up to the yield start, then the yielding one
                    if not _slide_piece(prm, Z_NONE, s, sy, sp):
                        iv[I_STATUS] = ST_NONFINITE
                        iv[I_DONE] = 1
                        break
                    if iv[I_JS] < m and sample_tau[iv[I_JS]] <= prm[W_TAU0] + sy:
                        _dense_samples(0, prm, iv, s, sy, sample_tau, samples, sp)
                    if not _yield_event(prm, iv, ev_tau, ev_y, ev_kind, sy, True):
                        break
                    continue
            if not _slide_piece(prm, o, s, s_b, sp):
                iv[I_STATUS] = ST_NONFINITE
                iv[I_DONE] = 1
                break
            if iv[I_JS] < m and sample_tau[iv[I_JS]] <= prm[W_TAU0] + s_b:
                _dense_samples(0, prm, iv, s, s_b, sample_tau, samples, sp)
            if o == Z_NONE:
                # (the bearing's run keeps the engine's end rule: a first stick)
                if sp is None and post and _creeps_to_rest(prm):
                    _creep_rest(prm, iv, ev_tau, ev_y, ev_kind)
                break
            if not _slide_stop(prm, iv, ev_tau, ev_y, ev_kind, o, sr, post, sp):
                break
            if sp is not None and prm[W_YIELDING] != 0.0 and \
                    not _yield_event(prm, iv, ev_tau, ev_y, ev_kind, sr, False):
                break  # a yielding slide's end is the yield end (rho y' = 0) too
        if iv[I_DONE]:
            break
    _finish(prm, iv, res, sample_tau, samples, kk, n_int, sp)


@njit(cache=True)
def run_record(coef, xcoef, h, kappa, f_post, x_post, jump, h_post, n_post_max, eta, zeta,
               root_tol, want_energy, sample_tau, samples, ev_tau, ev_y, ev_kind, res, prm):
    """Integrate the response exactly over the record and until it rests for ever.

    Parameters (all float64 unless stated)
    ----------
    coef, xcoef : (n, 4) arrays
        Forcing ``F`` and support displacement ``X`` per sample interval, cubic
        coefficients in the interval's local time ``s in [0, h]``.
    h : interval length in tau.  kappa : 1 for the relative-energy bookkeeping
        (isolator), 0 for the absolute one (belt).
    f_post, x_post : forcing and support displacement after the record (constant).
    jump : increment of ``y'`` when the record ends (the belt stops: ``+X'``).
    h_post, n_post_max : length and number (int) of the intervals after the record.
    eta, zeta, root_tol : model and tolerance.  want_energy : bool.
    sample_tau : sorted times for dense output; samples : (m, 4) out (y, y', A, stick).
    ev_tau, ev_y, ev_kind : event buffers (their length is the event budget).
    res : (N_RES,) out.  prm : (N_P,) work array (a signal's parameters, the state).

    Returns
    -------
    (status, n_events)
    """
    iv = _init_run(prm, h, kappa, f_post, x_post, jump, h_post, eta, zeta, root_tol,
                   want_energy)
    _run(coef, xcoef, n_post_max, sample_tau, samples, ev_tau, ev_y, ev_kind, res, prm, iv)
    return iv[I_STATUS], iv[I_N_EV]


@njit(cache=True)
def run_record_spring(coef, h, h_post, n_post_max, eta, zeta, alpha, u_y, root_tol,
                      want_energy, sample_tau, samples, ev_tau, ev_y, ev_kind, res, prm):
    """:func:`run_record` of the hybrid isolator: a bilinear bearing on the ground.

    The isolator's configuration (``kappa = 1``, the support at rest after the record);
    ``0 < alpha <= 1`` the post-yield ratio, ``u_y > 0`` the yield displacement
    (``inf``: the linear isolator, the same operations).  ``samples`` is ``(m, 6)``:
    run_record's ``y, y', A, stick`` at ``sample_tau``, then, with the bearing, its
    force ``r`` and plastic part ``z`` (columns 4 and 5 untouched for ``u_y = inf``,
    where ``r = y`` and ``z = 0``).  Besides ``res``
    (``R_*``), ``prm`` holds the bearing's outputs: ``prm[W_E_HYST]`` the plastic part's
    dissipation, ``prm[W_PEAK_R]`` the largest ``|r|``, ``prm[W_Z_FINAL]`` the final
    plastic part ``z``.  Event kinds include ``K_YIELD_START`` and ``K_YIELD_END``.

    Returns
    -------
    (status, n_events)
    """
    iv = _init_run(prm, h, 1.0, 0.0, 0.0, 0.0, h_post, eta, zeta, root_tol, want_energy)
    xcoef = np.zeros_like(coef)  # the ground is the frame: X = 0
    if not math.isfinite(u_y):  # the linear spring: run_record's own operations
        _run(coef, xcoef, n_post_max, sample_tau, samples, ev_tau, ev_y, ev_kind, res, prm,
             iv)
    else:
        prm[W_ALPHA] = alpha
        prm[W_UY] = u_y
        q = alpha - zeta * zeta
        prm[W_QY] = q
        prm[W_RTY] = math.sqrt(abs(q))
        k3, k4 = _stiff_coeffs(zeta, alpha)
        prm[W_K3Y] = k3
        prm[W_K4Y] = k4
        # the bearing's code, compiled apart (sp: None is the linear spring's)
        _run(coef, xcoef, n_post_max, sample_tau, samples, ev_tau, ev_y, ev_kind, res, prm,
             iv, True)
    return iv[I_STATUS], iv[I_N_EV]


@njit(cache=True)
def _init_run(prm, h, kappa, f_post, x_post, jump, h_post, eta, zeta, root_tol, want_energy):
    """The run's constants in ``prm`` (the state at rest, the spring linear); its ``iv``."""
    for i in range(N_P):
        prm[i] = 0.0  # at rest, y = y' = 0, at the start; no output yet
    prm[W_KS] = 1.0  # the linear spring: r = 1 y + 0
    prm[W_INVKS] = 1.0
    prm[W_SQKS] = 1.0
    prm[W_UY] = math.inf
    prm[W_ALPHA] = 1.0
    prm[W_ETA] = eta
    prm[W_ZETA] = zeta
    prm[W_KAPPA] = kappa
    q = (1.0 - zeta) * (1.0 + zeta)
    prm[W_Q] = q
    prm[W_RT] = math.sqrt(abs(q))
    k3, k4 = deriv_coeffs(zeta)
    prm[W_K3] = k3
    prm[W_K4] = k4
    prm[W_ROOT_TOL] = root_tol
    prm[W_H] = h
    prm[W_H_POST] = h_post
    prm[W_JUMP] = jump
    prm[W_F_POST] = f_post
    prm[W_X_POST] = x_post
    prm[W_ENERGY] = 1.0 if want_energy else 0.0
    iv = np.zeros(N_I, dtype=np.int64)
    iv[I_LAST_KIND] = -1
    iv[I_STATUS] = ST_REST
    return iv


# ---------------------------------------------------------------------------
# batch driver: many (record, period, friction) points, one run_record each
# ---------------------------------------------------------------------------

@njit(cache=True)
def forcing_into(acc, a0, n, scale_a, h, zeta, belt, coef, xcoef):
    """:func:`stickslip.records.response.forcing_coefficients` into ``coef``, ``xcoef``.

    ``acc[a0:a0 + n]`` are a record's samples in m/s^2 (a zero sample is appended, as
    there); the same floating-point operations in the same order, so the coefficients
    are bitwise those of the numpy version (checked by the tests).  Returns
    ``f_post, x_post, jump``.
    """
    for k in range(n):
        ak = acc[a0 + k] / scale_a
        a1 = acc[a0 + k + 1] / scale_a if k + 1 < n else 0.0
        da = a1 - ak
        coef[k, 0] = -ak
        coef[k, 1] = -da / h
        coef[k, 2] = 0.0
        coef[k, 3] = 0.0
        for j in range(4):
            xcoef[k, j] = 0.0
    if not belt:
        return 0.0, 0.0, 0.0
    # exact integration of the piecewise-linear acceleration from rest (sequential
    # sums, as numpy's cumsum)
    v = 0.0
    x = 0.0
    for k in range(n):
        ak = acc[a0 + k] / scale_a
        a1 = acc[a0 + k + 1] / scale_a if k + 1 < n else 0.0
        da = a1 - ak
        vk = v
        xk = x
        xcoef[k, 0] = xk
        xcoef[k, 1] = vk
        xcoef[k, 2] = ak / 2.0
        xcoef[k, 3] = da / (6.0 * h)
        coef[k, 0] = -ak - 2.0 * zeta * vk - xk
        coef[k, 1] = -da / h - 2.0 * zeta * ak - vk
        coef[k, 2] = -zeta * da / h - ak / 2.0
        coef[k, 3] = -da / (6.0 * h)
        dv = h * (ak + 0.5 * da)
        dx = h * vk + h * h * (ak / 2.0 + da / 6.0)
        # cumsum's first element is the first increment itself (0.0 + -0.0 is +0.0)
        v = dv if k == 0 else v + dv
        x = dx if k == 0 else x + dx
    return -x, x, v


@njit(cache=True)
def _batch_point(i, acc, start, npts, rec, h, scale_a, eta, zeta, belt, h_post, n_post_max,
                 root_tol, want_energy, status, res):
    r = rec[i]
    n = npts[r]
    coef = np.zeros((n, 4))
    xcoef = np.zeros((n, 4))
    f_post, x_post, jump = forcing_into(acc, start[r], n, scale_a[i], h[i], zeta, belt,
                                        coef, xcoef)
    kappa = 0.0 if belt else 1.0
    st = np.zeros(0)
    samples = np.zeros((0, 4))
    prm = np.zeros(N_P)
    out = np.zeros(N_RES)
    cap = 4 * n + 10000
    while True:
        ev_t = np.zeros(cap)
        ev_y = np.zeros(cap)
        ev_k = np.zeros(cap, dtype=np.int64)
        stt, _ = run_record(coef, xcoef, h[i], kappa, f_post, x_post, jump, h_post,
                            n_post_max, eta[i], zeta, root_tol, want_energy, st, samples,
                            ev_t, ev_y, ev_k, out, prm)
        if stt == ST_EVENT_BUDGET and cap < 10**8:
            cap *= 8  # the buffer was the limit: grow it (as record_run does)
            continue
        break
    status[i] = stt
    for j in range(N_RES):
        res[i, j] = out[j]


@njit(cache=True, parallel=True)
def run_record_batch(acc, start, npts, rec, h, scale_a, eta, zeta, belt, h_post, n_post_max,
                     root_tol, want_energy, status, res):
    """Many runs of :func:`run_record` in parallel, one point per ``prange`` item.

    Point ``i`` runs record ``rec[i]`` (samples ``acc[start[r]:start[r] + npts[r]]`` in
    m/s^2, all records concatenated) with interval length ``h[i] = omega dt``,
    acceleration unit ``scale_a[i] = mu_s g`` and ``eta[i]``; ``zeta`` and the
    configuration (``belt``) are shared.  It writes ``status[i]`` and ``res[i]`` only:
    the result of a point is that of :func:`stickslip.records.record_run` (the same
    coefficients, the same kernel), whatever the batch or the thread count.
    """
    for i in prange(rec.shape[0]):
        _batch_point(i, acc, start, npts, rec, h, scale_a, eta, zeta, belt, h_post,
                     n_post_max, root_tol, want_energy, status, res)


@njit(cache=True, nogil=True)
def run_record_batch_serial(acc, start, npts, rec, h, scale_a, eta, zeta, belt, h_post,
                            n_post_max, root_tol, want_energy, status, res):
    """:func:`run_record_batch` on the calling thread, with the GIL released (for Python
    threads running sub-batches side by side: numba's threading layer is never entered)."""
    for i in range(rec.shape[0]):
        _batch_point(i, acc, start, npts, rec, h, scale_a, eta, zeta, belt, h_post,
                     n_post_max, root_tol, want_energy, status, res)
