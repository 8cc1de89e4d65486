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
arcsin closed form of ``phases.stick_end_phase`` after a phase shift.  Two
frequencies: the never-skip safe-step search of :func:`find_zero`.

Both searches work on a *signal* ``g(s) = base + sgn * (Dy'(s) + sum_k D h_k(s))``:
a free damped oscillation's velocity increment ``Dy' = y'(s) - y'(0)`` plus up to two
harmonic increments ``D h_k = p_k sin(w_k s) - 2 q_k sin^2(w_k s / 2)``, all O(s) as
``s -> 0`` (no cancellation right after an event).  A signal's coefficients, scaled
to O(1) by the caller, travel as one bundle (:data:`Signal`, with the model's damping
constants :data:`Damper`); an evaluation returns a :data:`Point`: g and its first
three derivatives, and the damped basis and harmonic trig that produced them, so that
the driver takes the state and the forcing phases at the end of a phase from the
search instead of fresh transcendentals.
"""

import math
from collections import namedtuple

from .cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit  # noqa: E402

from .phases import _first_root, _norm  # noqa: E402

EPS = 2.220446049250313e-16
# constant reciprocals: a division by a literal is a real (slow) division
ONE_THIRD = 1.0 / 3.0
ONE_SIXTH = 1.0 / 6.0
ONE_12TH = 1.0 / 12.0
ONE_20TH = 1.0 / 20.0
ONE_24TH = 1.0 / 24.0
ONE_30TH = 1.0 / 30.0

# Outcomes of find_zero (the same meanings as the SLIDE_* codes of phases).
Z_ROOT = 0  # a transversal zero (or, for a phase starting on g = 0 moving out, s = 0)
Z_HORIZON = 1  # no zero before the horizon
Z_BUDGET = 2  # safe-step budget spent at s (no zero before s: the caller continues)
Z_TOUCH = 3  # g touched zero tangentially (only reported when touches end the phase)
Z_DEGENERATE = 4  # g cannot leave zero, or a touch of higher order than two
_Z_ON = -1  # internal: no outcome yet, the search goes on from the point returned
_Z_STEP = -2  # internal: no outcome yet, the search takes a safe step from where it is
_Z_BRACKET = -3  # internal: a zero is bracketed, to be refined

# Safe steps per call.  A safe step is at least ~sqrt(2 g / B2): about a radian of
# the fastest frequency while g is of its own scale, so 100000 steps cover
# thousands of forcing periods; past that the caller continues the same phase
# from the point reached (a clear, bounded outcome per call).
MAX_SAFE_STEPS = 100000
# Refinement iterations once bracketed (bisection fallback halves the bracket each
# time: 200 reach any tolerance from any bracket below 2**150).
MAX_REFINE_STEPS = 200
# Newton iterations on g' locating the minimum of a tangential approach.
MAX_MIN_STEPS = 60
# A curvature-aware safe step may reach this multiple of the B2 safe step (the
# value of the paper's kernel, phases.STEP_STRETCH).
STEP_STRETCH = 2.0
# A certified refinement root is reached from the last evaluation by short series
# (rotation) when every angle and the damping over the step are below this.
ROT_MAX = 1e-3

# Layout of a signal given as a float64 array (:func:`first_zero`).
(CF_ZETA, CF_BASE, CF_SGN, CF_Y0, CF_Y1, CF_W1, CF_P1, CF_Q1, CF_W2, CF_P2, CF_Q2,
 CF_HOM) = range(12)
N_CF = 12

#: Constants of the free damped oscillator ``y'' + 2 zeta y' + y = 0``: ``q = 1 -
#: zeta^2``, ``rt = sqrt(|q|)``; ``y''' = c2 y' + 2 zeta y``, ``y'''' = c3a y' + c3b y``;
#: ``k3, k4, k5`` bound ``|y'''|, |y''''|, |y'''''|`` by ``k R``, ``R = hypot(y, y')``.
Damper = namedtuple("Damper", ["zeta", "q", "rt", "inv_rt", "c2", "c3a", "c3b", "k3", "k4",
                               "k5"])

#: One signal ``g``: the :data:`Damper` fields (flat: a bundle passed to a call that
#: is not inlined travels as its scalars, so it is kept small); ``hom`` (a free
#: part), ``two`` (a second harmonic); ``base``, ``sgn``; the free part's ``y0, y1``;
#: the harmonics ``(w, p, q)``; ``b2h, b3h, b4h`` the harmonics' bounds on ``|g''|,
#: |g'''|, |g''''|``; ``wmax`` the fastest rate (grazing scale) and ``wrot`` the
#: bound of every rate (with ``1 + 2 zeta``, the propagator's) for the rotation;
#: ``env = 1 / (1 - zeta^2)`` below critical damping, else 0 (see :func:`_envelope_step`);
#: ``touch``: whether a tangential touch of zero ends the phase (:func:`find_zero`).
Signal = namedtuple("Signal", ["zeta", "q", "rt", "inv_rt", "c2", "c3a", "c3b", "k3", "k4",
                               "k5", "hom", "two", "base", "sgn", "y0", "y1", "w1", "p1", "q1",
                               "w2", "p2", "q2", "b2h", "b3h", "b4h", "wmax", "wrot", "env",
                               "touch"])

#: One point of a signal: local time, g and its first three derivatives, ``r`` =
#: R of the free part ``(y, yp)``, the damped basis ``c = e^{-zeta s} C``, ``ss = e^{-zeta s} S``
#: and ``sin, cos`` of ``w1 s`` and ``w2 s`` there.
Point = namedtuple("Point", ["s", "g", "d1", "d2", "d3", "r", "y", "yp", "c", "ss", "sn1",
                             "cs1", "sn2", "cs2"])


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
def damper(zeta):
    """The :data:`Damper` of ``zeta`` (once per run).

    ``y''''' = (1 - 12 zeta^2 + 16 zeta^4) y' - (4 zeta - 8 zeta^3) y`` gives ``k5``.
    """
    q = (1.0 - zeta) * (1.0 + zeta)
    rt = math.sqrt(abs(q))
    z2 = zeta * zeta
    k3, k4 = deriv_coeffs(zeta)
    c3a = 4.0 * zeta - 8.0 * z2 * zeta
    k5 = math.hypot(1.0 - 12.0 * z2 + 16.0 * z2 * z2, c3a)
    return Damper(zeta, q, rt, 1.0 / rt if rt > 0.0 else 0.0, 4.0 * z2 - 1.0, c3a,
                  1.0 - 4.0 * z2, k3, k4, k5)


@njit(cache=True)
def signal_bundle(dm, hom, touch, base, sgn, y0, y1, w1, p1, q1, amp1, w2, p2, q2, amp2):
    """The :data:`Signal` of these coefficients (``amp_k = hypot(p_k, q_k)``, given).

    ``hom`` (a free part) and ``touch`` (a touch ends the phase) come as 1.0 or 0.0:
    floats are never typed as literals, so the call sites share one compilation.
    """
    free = hom != 0.0
    wmax = max(1.0, max(w1, w2))
    wrot = wmax
    if free:
        wmax = max(wmax, 1.0 + dm.zeta)
        wrot = max(wrot, 1.0 + 2.0 * dm.zeta)
    w1s = w1 * w1
    w2s = w2 * w2
    return Signal(dm.zeta, dm.q, dm.rt, dm.inv_rt, dm.c2, dm.c3a, dm.c3b, dm.k3, dm.k4, dm.k5,
                  free, p2 != 0.0 or q2 != 0.0, base, sgn, y0, y1, w1, p1, q1, w2, p2, q2,
                  w1s * amp1 + w2s * amp2, w1s * w1 * amp1 + w2s * w2 * amp2,
                  w1s * w1s * amp1 + w2s * w2s * amp2, wmax, wrot,
                  1.0 / dm.q if (free and dm.zeta < 1.0) else 0.0, touch != 0.0)


@njit(cache=True)
def _free_basis(s, sg):
    """:func:`damped_basis` from one sincos (of the half angle) and one exponential.

    Under-damped only (other cases: :func:`damped_basis`).  ``e^{-zeta s}`` and its
    ``expm1`` come from one call: ``expm1`` while ``zeta s < 1/2`` (then ``e = 1 +
    expm1`` keeps its digits), ``exp`` beyond (then ``e - 1`` does).
    """
    if sg.q <= 0.0:
        return damped_basis(s, sg.zeta, sg.q, sg.rt)
    hw = 0.5 * sg.rt * s
    h = math.sin(hw)
    hc = math.cos(hw)
    cm1 = -2.0 * h * h
    cc = 1.0 + cm1
    sn = 2.0 * h * hc * sg.inv_rt
    x = -sg.zeta * s
    if x == 0.0:
        return cc, sn, cm1
    if x > -0.5:
        em1 = math.expm1(x)
        e = 1.0 + em1
    else:
        e = math.exp(x)
        em1 = e - 1.0
    return e * cc, e * sn, em1 * cc + cm1


@njit(cache=True)
def blank_point(s):
    """A :data:`Point` at ``s`` that carries nothing (identity basis, zero angles)."""
    return Point(s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0)


@njit(cache=True)
def _point0(sg):
    """The :data:`Point` at ``s = 0`` (no transcendental: the basis is the identity)."""
    d1 = sg.w1 * sg.p1
    d2 = -sg.w1 * sg.w1 * sg.q1
    d3 = -sg.w1 * sg.w1 * d1
    r = 0.0
    y = 0.0
    yp = 0.0
    if sg.hom:
        z = sg.zeta
        y = sg.y0
        yp = sg.y1
        d1 += -2.0 * z * sg.y1 - sg.y0
        d2 += sg.c2 * sg.y1 + 2.0 * z * sg.y0
        d3 += sg.c3a * sg.y1 + sg.c3b * sg.y0
        r = _norm(sg.y0, sg.y1)
    if sg.two:
        e1 = sg.w2 * sg.p2
        d1 += e1
        d2 -= sg.w2 * sg.w2 * sg.q2
        d3 -= sg.w2 * sg.w2 * e1
    sgn = sg.sgn
    return Point(0.0, sg.base, sgn * d1, sgn * d2, sgn * d3, r, y, yp, 1.0, 0.0, 0.0, 1.0, 0.0,
                 1.0)


@njit(cache=True)
def _harmonic(s, w, p, q):
    """One harmonic increment ``D h = p sin(w s) - 2 q sin^2(w s / 2)`` at ``s``.

    Returns ``sin(w s)``, ``cos(w s)`` (from the half angle: one sincos), ``D h`` and
    its first three derivatives: ``u = w (p cos - q sin)``, ``-w^2 (p sin + q cos)``
    and ``-w^2 u``.
    """
    hw = 0.5 * w * s
    sh = math.sin(hw)
    ch = math.cos(hw)
    sn = 2.0 * sh * ch
    cs = 1.0 - 2.0 * sh * sh
    u = w * (p * cs - q * sn)
    w2 = w * w
    return sn, cs, p * sn - 2.0 * q * sh * sh, u, -w2 * (p * sn + q * cs), -w2 * u


@njit(cache=True, inline='always')
def evaluate(s, sg):
    """The :data:`Point` of ``sg`` at ``s``: one sincos per rate and one exponential.

    The harmonics' trig comes from the half angle (``sin = 2 sh ch``, ``cos = 1 - 2
    sh^2``, ``cos - 1 = -2 sh^2``: every increment O(s)).  The first harmonic is
    always evaluated (the driver takes the forcing phase at the end from it).
    """
    g = 0.0
    d1 = 0.0
    d2 = 0.0
    d3 = 0.0
    r = 0.0
    y = 0.0
    yp = 0.0
    c = 1.0
    ss = 0.0
    if sg.hom:
        c, ss, cm1 = _free_basis(s, sg)
        z = sg.zeta
        zs = z * ss
        y = (c + zs) * sg.y0 + ss * sg.y1
        yp = -ss * sg.y0 + (c - zs) * sg.y1
        g = -ss * sg.y0 + (cm1 - zs) * sg.y1  # y'(s) - y'(0), every term O(s)
        d1 = -2.0 * z * yp - y
        d2 = sg.c2 * yp + 2.0 * z * y
        d3 = sg.c3a * yp + sg.c3b * y
        r = _norm(y, yp)
    sn1, cs1, h, e1, e2, e3 = _harmonic(s, sg.w1, sg.p1, sg.q1)
    g, d1, d2, d3 = g + h, d1 + e1, d2 + e2, d3 + e3
    sn2 = 0.0
    cs2 = 1.0
    if sg.two:
        sn2, cs2, h, e1, e2, e3 = _harmonic(s, sg.w2, sg.p2, sg.q2)
        g, d1, d2, d3 = g + h, d1 + e1, d2 + e2, d3 + e3
    sgn = sg.sgn
    return Point(s, sg.base + sgn * g, sgn * d1, sgn * d2, sgn * d3, r, y, yp, c, ss, sn1, cs1,
                 sn2, cs2)


@njit(cache=True)
def _with_g(pt, g, d1):
    """``pt`` with g and g' replaced (a proven lower bound, or a clipped slope)."""
    return Point(pt.s, g, d1, pt.d2, pt.d3, pt.r, pt.y, pt.yp, pt.c, pt.ss, pt.sn1, pt.cs1,
                 pt.sn2, pt.cs2)


@njit(cache=True)
def _bounds(sg, r):
    """Bounds on |g''|, |g'''|, |g''''| from the point where the free part has size r."""
    return sg.k3 * r + sg.b2h, sg.k4 * r + sg.b3h, sg.k5 * r + sg.b4h


@njit(cache=True)
def _turn(sn, cs, w):
    """``sin, cos`` of an angle advanced by ``|w| <= ROT_MAX`` (Taylor, error < 2e-21)."""
    w2 = w * w
    sw = w * (1.0 - w2 * ONE_SIXTH * (1.0 - w2 * 0.05))
    cw = 1.0 - 0.5 * w2 * (1.0 - w2 * (ONE_SIXTH * 0.5))
    return sn * cw + cs * sw, cs * cw - sn * sw


@njit(cache=True)
def _sigma(t, z):
    """``sigma(t) = e^{-z t} sin(w t) / w`` and sigma' for ``|t| (1 + 2 z) <= ROT_MAX``.

    Taylor to t^6 from ``sigma'' = -2 z sigma' - sigma``, ``sigma(0) = 0``, ``sigma'(0)
    = 1``: ``a_{n+2} = -(2 z (n + 1) a_{n+1} + a_n) / ((n + 2)(n + 1))``, ``|a_n t^n| <=
    |t| ((1 + 2 z) |t|)^(n-1) / (n-1)!``: the first omitted terms are below 1e-21.
    """
    a2 = -z
    a3 = (4.0 * z * z - 1.0) * ONE_SIXTH
    a4 = -(6.0 * z * a3 + a2) * ONE_12TH
    a5 = -(8.0 * z * a4 + a3) * ONE_20TH
    a6 = -(10.0 * z * a5 + a4) * ONE_30TH
    sig = t * (1.0 + t * (a2 + t * (a3 + t * (a4 + t * (a5 + t * a6)))))
    dsig = 1.0 + t * (2.0 * a2 + t * (3.0 * a3 + t * (4.0 * a4 + t * (5.0 * a5 + t * 6.0 * a6))))
    return sig, dsig


@njit(cache=True)
def _rotate(x, t, sg):
    """The basis and trig at ``x.s + t`` from those at ``x`` (``|t| wrot <= ROT_MAX``).

    The propagator over t is ``M(t) = [[sigma' + 2 zeta sigma, sigma], [-sigma,
    sigma']]`` (:func:`_sigma`), and ``M(s + t) = M(t) M(s)`` gives the new ``ss =
    M_01`` and ``c = M_11 + zeta ss``.  g and its derivatives are not computed (0):
    the caller needs the point only for the state and the phases at the zero.
    """
    c = x.c
    ss = x.ss
    if sg.hom:
        z = sg.zeta
        sig, dsig = _sigma(t, z)
        cz = c - z * ss
        ss = (dsig + 2.0 * z * sig) * ss + sig * cz
        c = z * ss - sig * x.ss + dsig * cz
    sn1, cs1 = _turn(x.sn1, x.cs1, sg.w1 * t)
    sn2 = x.sn2
    cs2 = x.cs2
    if sg.two:
        sn2, cs2 = _turn(sn2, cs2, sg.w2 * t)
    return Point(x.s + t, 0.0, 0.0, 0.0, 0.0, x.r, 0.0, 0.0, c, ss, sn1, cs1, sn2, cs2)


@njit(cache=True)
def _cubic_root(g, d1, d2, d3):
    """Descending root of the local cubic Taylor model ``P(t) = g + g' t + g'' t^2 / 2 +
    g''' t^3 / 6`` (g > 0, g' < 0): the root of its quadratic part plus one Newton
    correction on P.  Returns ``(t, P(t), P'(t))``; NaN when the quadratic part has
    no such root."""
    disc = d1 * d1 - 2.0 * g * d2
    if disc < 0.0:
        return math.nan, math.nan, math.nan
    t = 2.0 * g / (math.sqrt(disc) - d1)
    h3 = d3 * ONE_SIXTH
    p = g + t * (d1 + t * (0.5 * d2 + t * h3))
    dp = d1 + t * (d2 + 3.0 * h3 * t)
    if dp < 0.0:
        t -= p / dp
        p = g + t * (d1 + t * (0.5 * d2 + t * h3))
        dp = d1 + t * (d2 + 3.0 * h3 * t)
    return t, p, dp


@njit(cache=True)
def _sign_change_proven(t, p, dp, d2, d3, b4, e, noise):
    """Whether g changes sign within ``e`` of the cubic model's root ``t`` (P(t) = p,
    P'(t) = dp < 0): ``|g(u) - P(u)| <= B4 u^4 / 24``, so it does when ``|P'(t)| e >
    |P(t)| + (|g''| + |g'''| c) e^2 / 2 + B4 c^4 / 24 + noise``, ``c = |t| + e``."""
    c = abs(t) + e
    c2 = c * c
    bound = abs(p) + 0.5 * (abs(d2) + abs(d3) * c) * e * e + b4 * c2 * c2 * ONE_24TH + noise
    return -dp * e > bound


@njit(cache=True)
def _model_step(x, lo, hi, sg, b4, e, noise):
    """A step of :func:`_refine` from ``x`` by the local cubic Taylor model.

    Returns the next iterate (NaN when the model has no descending root), the step
    to it, and whether it is *certified*: inside the bracket, short enough for the
    rotation, and with a sign change of g proven within ``e`` of it.
    """
    if not (x.d1 < 0.0):
        return math.nan, 0.0, False
    t, p, dp = _cubic_root(x.g, x.d1, x.d2, x.d3)
    xn = x.s + t
    if not (lo <= xn <= hi and dp < 0.0 and abs(t) * sg.wrot <= ROT_MAX):
        return xn, t, False
    return xn, t, _sign_change_proven(t, p, dp, x.d2, x.d3, b4, e, noise)


@njit(cache=True)
def _safeguard(xn, s, g, d1, lo, hi):
    """The next iterate of a bracketed search: ``xn`` (the model's) if inside the open
    bracket, else Newton from ``(s, g, g')`` if that is, else the bisection point."""
    if not (lo < xn < hi) and d1 < 0.0:
        xn = s - g / d1
    if not (lo < xn < hi):
        xn = 0.5 * (lo + hi)
    return xn


@njit(cache=True)
def _shrink(lo, hi, s, xn, gn, dn, root_tol, touch_tol):
    """The bracket after evaluating ``g(xn) = gn, g'(xn) = dn`` (the previous iterate at
    ``s``), and whether the search is done: a step or a bracket below ``root_tol``, an
    exact zero, or g at its rounding level with a Newton correction below the tolerance
    (where the model's target is the bracket end itself and bisection would take ~30
    more steps)."""
    if gn > 0.0:
        lo = xn
    else:
        hi = xn
    done = (abs(xn - s) <= root_tol or hi - lo <= root_tol or gn == 0.0
            or (abs(gn) <= touch_tol and abs(gn) <= root_tol * abs(dn)))
    return lo, hi, done


@njit(cache=True, inline='always')
def _refine(pt, lo, hi, sg, b4, root_tol, touch_tol):
    """Zero of g in a bracket with g(lo) >= 0 >= g(hi), from the point ``pt`` (g > 0).

    Each step goes to the descending root of the local cubic Taylor model
    ``P(t) = g + g' t + g'' t^2 / 2 + g''' t^3 / 6`` (its quadratic part's root plus
    one Newton correction on P); Newton on g when the quadratic has no such root,
    bisection for any iterate outside the bracket, so the bracket shrinks every step.

    Certificate instead of a confirming evaluation: with ``|g''''| <= B4`` (``b4``,
    from R at ``pt``, valid for the whole bracket), ``|g(x + u) - P(u)| <= B4 u^4 /
    24``, so g changes sign within ``e = root_tol / 2`` of the model root ``x + t``
    as soon as ``|P'(t)| e > |P(t)| + (|g''| + |g'''| c) e^2 / 2 + B4 c^4 / 24``
    (``c = |t| + e``) plus the rounding of g.  That point is returned unevaluated,
    its basis and trig by :func:`_rotate` from ``x``.

    Returns the zero to ``root_tol``, the evaluations spent and the point there.
    """
    n_eval = 0
    e = 0.5 * root_tol
    noise = 0.25 * touch_tol  # rounding of g (a sum of O(1) terms)
    x = pt
    for _ in range(MAX_REFINE_STEPS):
        xn, t, certified = _model_step(x, lo, hi, sg, b4, e, noise)
        if certified:
            return xn, n_eval, _rotate(x, t, sg)
        xn = _safeguard(xn, x.s, x.g, x.d1, lo, hi)
        new = evaluate(xn, sg)
        n_eval += 1
        lo, hi, done = _shrink(lo, hi, x.s, xn, new.g, new.d1, root_tol, touch_tol)
        x = new
        if done:
            break
    # the zero lies in [lo, hi]; x is the last iterate
    return x.s, n_eval, x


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


@njit(cache=True, inline='always')
def _leave_start(sg, pt, b2, b3, s_max, touch_tol):
    """A phase starting on g = 0 (an event): leave by the first non-zero derivative.

    Returns (s, outcome, evaluations, point): ``_Z_ON`` with the first certified
    point (g replaced by its proven lower bound where that is larger), or an end.
    """
    d = pt.d1
    if d < 0.0 and d > -touch_tol:
        d = 0.0  # rounding of an exactly zero relative acceleration (eta = 1)
    if d < 0.0:
        if not sg.touch:
            return 0.0, Z_ROOT, 0, pt
        s = pt.g / -d  # g is back at zero at once
        if s == 0.0:
            return s, Z_ROOT, 0, pt
        return s, Z_ROOT, 1, evaluate(s, sg)
    s, lower = _leave_zero(d, pt.d2, b2, b3)
    if lower <= 0.0 or not (s > 0.0):
        return 0.0, Z_DEGENERATE, 0, pt
    if s >= s_max:
        return s_max, Z_HORIZON, 0, pt
    pn = evaluate(s, sg)
    if pn.g < lower:
        pn = _with_g(pn, lower, pn.d1)  # a proven lower bound is as good as the value
    return s, _Z_ON, 1, pn


@njit(cache=True)
def _envelope_step(pt, sg):
    """A step over which g stays positive by the free part's envelope, or 0.

    ``g = S + sgn y'`` with the slowly varying part ``S = g - sgn y'`` (the harmonics)
    and the free part's velocity bounded by its envelope: ``Q = y'^2 + 2 zeta y y' +
    y^2`` decays exactly as ``e^{-2 zeta tau}`` and ``y'^2 <= Q / (1 - zeta^2)``
    (zeta < 1), so ``|y'(s + tau)| <= E e^{-zeta tau} <= E (1 - zeta tau + zeta^2
    tau^2 / 2)`` with ``E = sqrt(Q / (1 - zeta^2))`` (at and above critical damping,
    ``|y'| <= R``, which never grows).  With ``|S''| <= b2h``,
    ``g(s + tau) >= (S - E) + (S' + zeta E) tau - (b2h + zeta^2 E) tau^2 / 2``,
    positive up to its first root while ``S > E``.  This crosses the long slides
    where the forced motion dominates a decaying free oscillation in a few steps,
    where the steps of g's own curvature bound take one per half oscillation.
    """
    if not sg.hom:
        return 0.0
    z = sg.zeta
    ypp = -2.0 * z * pt.yp - pt.y
    slow = pt.g - sg.sgn * pt.yp
    if sg.env > 0.0:
        q_env = pt.yp * pt.yp + 2.0 * z * pt.y * pt.yp + pt.y * pt.y
        env = math.sqrt(max(q_env, 0.0) * sg.env)
        decay = z
    else:
        env = pt.r
        decay = 0.0
    margin = slow - env
    if not (margin > 0.0):
        return 0.0
    return _first_root(margin, pt.d1 - sg.sgn * ypp + decay * env,
                       -(sg.b2h + decay * decay * env))


@njit(cache=True)
def _safe_step(pt, sg, b2, b3):
    """The longest step from ``pt`` over which g provably stays positive.

    ``g(s + t) >= g + g' t - B2 t^2 / 2`` is positive up to its first root; for
    ``0 <= t <= T``, also ``g + g' t + (g'' - B3 T / 3) t^2 / 2`` (``|g'''| <= B3``),
    whose first root, capped at ``T = STEP_STRETCH`` times the first, pays where g
    is small and convex (near misses); and :func:`_envelope_step` where the free
    part is small against the rest.  Each bound certifies g > 0 up to its step, so
    the longest is taken.  Works with g/B2 and g'/B2 (time units): no under/overflow
    at any scale.  Returns the step and g/B2, g'/B2.
    """
    # one division, unless 1 / B2 would overflow (B2 decays with the free part: a long
    # over-damped creep takes it to subnormal values)
    if b2 > 1e-290:
        inv_b2 = 1.0 / b2
        gn = pt.g * inv_b2
        dn = pt.d1 * inv_b2
        cn = pt.d2 * inv_b2
        c3 = b3 * inv_b2
    else:
        gn = pt.g / b2
        dn = pt.d1 / b2
        cn = pt.d2 / b2
        c3 = b3 / b2
    t_lo = _first_root(gn, dn, -1.0)  # the B2 step: first root of g + g' t - B2 t^2 / 2
    t_cap = STEP_STRETCH * t_lo
    curv = cn - c3 * t_cap * ONE_THIRD  # (g'' - B3 T / 3) / B2
    if curv > -1.0:  # else the B2 step is the better bound
        t_c = _first_root(gn, dn, curv)
        if t_c > t_lo:
            t_lo = min(t_c, t_cap)
    return max(t_lo, _envelope_step(pt, sg)), gn, dn


@njit(cache=True)
def _past_touch(sg, pm, s_max, touch_tol):
    """Step past a touch that does not end the phase (g'(pm) = 0, g(pm) ~ 0).

    ``g(pm + t) >= g(pm) + g'' t^2/2 - B3 t^3/6``: a proven lower bound at the step
    of :func:`_leave_zero`.  Returns (s, outcome, evaluations, point).
    """
    b2m, b3m, _ = _bounds(sg, pm.r)
    t, lower = _leave_zero(0.0, pm.d2, b2m, b3m)
    lower += min(pm.g, 0.0)
    if not (lower > 0.0 and t > 0.0):
        return pm.s, Z_DEGENERATE, 0, pm
    s = pm.s + t
    if s >= s_max:
        return s_max, Z_HORIZON, 0, pm
    pn = evaluate(s, sg)
    if pn.g < lower:
        pn = _with_g(pn, lower, pn.d1)
    return s, _Z_ON, 1, pn


@njit(cache=True)
def _minimum(sg, pt, root_tol):
    """The minimum of g from ``pt`` by Newton on g' (g'' from the same evaluation).

    Returns the last point, the evaluations and whether Newton converged (a step
    below ``root_tol``) before g'' stopped being positive or the iterations ran out.
    """
    pm = pt
    for k in range(MAX_MIN_STEPS):
        if not (pm.d2 > 0.0):
            return pm, k, False
        step = -pm.d1 / pm.d2
        pm = evaluate(pm.s + step, sg)
        if abs(step) <= root_tol:
            return pm, k + 1, True
    return pm, MAX_MIN_STEPS, False


@njit(cache=True)
def _tangential(sg, pt, s_max, root_tol, touch_tol):
    """Decide a tangential approach (safe steps below the grazing scale) from ``pt``.

    The minimum of g by Newton on g' (g'' from the same evaluation).  A minimum at
    or below the rounding level ``touch_tol`` is a touch: it ends sliding
    (``sg.touch``, ``Z_TOUCH``), sticking steps past it; a minimum below zero
    brackets the first zero in ``[pt.s, s]`` (``_Z_BRACKET``).  Returns (s, outcome,
    evaluations, point); ``_Z_ON`` with the point to go on from (a near miss, or past
    a touch), ``_Z_STEP`` when the minimum was not found ahead (the caller takes a
    safe step from ``pt``).
    """
    pm, n_eval, ok = _minimum(sg, pt, root_tol)
    if not (ok and pm.s >= pt.s):
        return pt.s, _Z_STEP, n_eval, pt
    if pm.s >= s_max:
        return s_max, Z_HORIZON, n_eval, pm
    if (sg.touch and pm.g < 0.0) or (not sg.touch and pm.g < -touch_tol):
        return pm.s, _Z_BRACKET, n_eval, pm  # two close transversal zeros: the first
    if sg.touch and pm.g <= touch_tol:
        return pm.s, Z_TOUCH, n_eval, pm
    if pm.g <= touch_tol:
        s, st, ne, pn = _past_touch(sg, pm, s_max, touch_tol)
        return s, st, n_eval + ne, pn
    # a genuine near miss: continue from the minimum
    return pm.s, _Z_ON, n_eval, _with_g(pm, pm.g, 0.0 if pm.d1 < 0.0 else pm.d1)


@njit(cache=True, inline='always')
def find_zero(sg, s0, s_max, root_tol):
    """First zero of a signal ``g`` (``g >= 0`` inside the phase) in ``(s0, s_max]``.

    ``s0 = 0`` is the start of the phase (which may sit on ``g = 0``); ``s0 > 0``
    resumes a search that certified ``g > 0`` on ``[0, s0]``.

    Never skips a zero: from a point with value ``g > 0``, slope ``g'`` and
    ``|g''| <= B2`` (``B2 = K3 R + sum w_k^2 amp_k``, refreshed at every step since
    R never grows), the safe step (:func:`_safe_step`) stays where g is provably
    positive.  When the upper bound ``g + g' t + B2 t^2/2`` reaches zero, or g is
    found below zero, a zero is bracketed and refined (:func:`_refine`, once, from
    the last point before the bracket).  Near a tangential approach (steps
    below ``1e-6 / w_max``) :func:`_tangential` decides.  ``sg.touch`` says what a
    touch means: True (end of sliding: the block reaches the support's velocity, the
    phase ends, ``Z_TOUCH``) or False (end of sticking: a tangential touch of
    ``|f_req| = 1`` does not end sticking).  A phase starting on ``g = 0`` leaves it
    by the lower bound of its first non-zero derivative (:func:`_leave_start`).
    Inlined into its caller (the driver's sliding search, once per event);
    :func:`find_zero_call` is the compiled function for the other callers.

    Returns
    -------
    s : float
        The zero, ``s_max`` (horizon), or the point reached (budget).
    status : int
        ``Z_ROOT``, ``Z_HORIZON``, ``Z_BUDGET``, ``Z_TOUCH`` or ``Z_DEGENERATE``.
    n_eval : int
        Signal evaluations spent (the point at ``s = 0`` needs none).
    point : Point
        The point at ``s`` (its basis and trig) for ``Z_ROOT``, ``Z_TOUCH`` and
        ``Z_BUDGET``; unspecified otherwise.
    """
    touch_tol = 64.0 * EPS
    if s0 > 0.0:
        pt = evaluate(s0, sg)
        n_eval = 1
    else:
        pt = _point0(sg)
        n_eval = 0
    b2, b3, _ = _bounds(sg, pt.r)
    if b2 == 0.0:
        return s0, Z_DEGENERATE, n_eval, pt
    if pt.g <= 0.0:
        if s0 > 0.0:
            return s0, Z_ROOT, n_eval, pt  # only at a zero exactly on the previous horizon
        s, st, ne, pt = _leave_start(sg, pt, b2, b3, s_max, touch_tol)
        n_eval += ne
        if st != _Z_ON:
            return s, st, n_eval, pt
    step_floor = 1e-6 / sg.wmax
    lo = hi = 0.0
    bracketed = False
    for _ in range(MAX_SAFE_STEPS):
        b2, b3, _ = _bounds(sg, pt.r)
        s = pt.s
        t_lo, gn, dn = _safe_step(pt, sg, b2, b3)
        if dn < 0.0:
            disc = dn * dn - 2.0 * gn
            if disc >= 0.0:
                # g + g' t + B2 t^2/2 <= 0 at t_hi: a zero lies in [t_lo, t_hi]
                if s + t_lo >= s_max:
                    return s_max, Z_HORIZON, n_eval, pt
                lo, hi = s + t_lo, s + 2.0 * gn / (-dn + math.sqrt(disc))
                bracketed = True
                break
            if t_lo < step_floor:
                s_t, st, ne, pn = _tangential(sg, pt, s_max, root_tol, touch_tol)
                n_eval += ne
                if st == _Z_ON:
                    pt = pn
                    continue
                if st == _Z_BRACKET:
                    lo, hi = s, s_t
                    bracketed = True
                    break
                if st != _Z_STEP:
                    return s_t, st, n_eval, pn
        s_new = s + t_lo
        if s_new >= s_max:
            return s_max, Z_HORIZON, n_eval, pt
        pn = evaluate(s_new, sg)
        n_eval += 1
        if pn.g <= 0.0:
            # only possible at (rounding distance of) a zero sitting on the bound
            if pn.g > -touch_tol and pn.d1 >= 0.0:
                if sg.touch:
                    return s_new, Z_TOUCH, n_eval, pn
                # a touch on the bound that does not end the phase: carry on with a
                # tiny positive value (the next safe step leaves it via g' >= 0)
                pt = _with_g(pn, touch_tol, pn.d1)
                continue
            lo, hi = s, s_new
            bracketed = True
            break
        pt = pn
    if not bracketed:
        return pt.s, Z_BUDGET, n_eval, pt
    # one refinement for every way of bracketing, from the point before the bracket
    root, ne, pr = _refine(pt, lo, hi, sg, _bounds(sg, pt.r)[2], root_tol, touch_tol)
    if root > s_max:
        return s_max, Z_HORIZON, n_eval + ne, pt
    return root, Z_ROOT, n_eval + ne, pr


@njit(cache=True)
def find_zero_call(sg, s0, s_max, root_tol):
    """:func:`find_zero` compiled as a function of its own (``find_zero`` is inlined
    into its caller: the driver's sliding search).  One copy serves the
    two-frequency sticking search and :func:`first_zero`."""
    return find_zero(sg, s0, s_max, root_tol)


@njit(cache=True)
def first_zero(cf, s0, s_max, root_tol, touch_ends):
    """:func:`find_zero` of a signal given as a float64 array (layout ``CF_*``).

    Returns ``(s, status, n_eval)``; the bounds are derived from the coefficients.
    """
    zeta = cf[CF_ZETA]
    sg = signal_bundle(damper(zeta), cf[CF_HOM], 1.0 if touch_ends else 0.0, cf[CF_BASE],
                       cf[CF_SGN], cf[CF_Y0], cf[CF_Y1], cf[CF_W1], cf[CF_P1], cf[CF_Q1],
                       math.hypot(cf[CF_P1], cf[CF_Q1]), cf[CF_W2], cf[CF_P2], cf[CF_Q2],
                       math.hypot(cf[CF_P2], cf[CF_Q2]))
    s, st, n_eval, _ = find_zero_call(sg, s0, s_max, root_tol)
    return s, st, n_eval
