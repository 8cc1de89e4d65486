"""Analytic reference maps of the paper (Sec. 2.3, 3.1-3.3; Fig. 5-6), vectorised.

Derivations (``docs/physics.md`` has them in full):

* Sticking with offset ``lam`` needs ``f_req = alpha sin(theta) + lam``,
  ``alpha = a (1 - Omega^2)``; it ends where ``f_req`` leaves [-1, 1]:
  eq. (8) ``sin(theta) = -(1 + lam)/alpha`` (lower boundary) or eq. (9)
  ``sin(theta) = (1 - lam)/alpha`` (upper boundary), ``theta = Omega tau``
  (the paper's ``sin(omega t)`` is a misprint).  It never ends inside the
  diamond ``|alpha| + |lam| <= 1``.
* The symmetric sliding cycle (13)-(15): sliding a half period ``pi/Omega``
  each way with reversals at x = 0 needs ``a Omega cos(phi) = -eta T``,
  ``T = tan(pi / (2 Omega))`` (16), no sticking at the reversals
  (``a |sin phi| > eta / Omega^2``) and no zero of v_rel inside the half period
  (``a |sin phi| > eta sup_z(-h(z)) / Omega^2``).  With
  ``|sin phi|^2 = 1 - eta^2 T^2 / (a Omega)^2`` these give ``a > eta g(Omega)``
  with ``M = max(1, sup(-h))``: the classical Den Hartog non-stop condition
  (in ``z = x - x_B`` the model is Den Hartog's forced Coulomb oscillator with
  friction ratio ``eta / |alpha|``).  The paper writes ``sup |h|``.  The two
  never differ: ``T (1 + cos(pi/Om)) = sin(pi/Om)`` makes h antisymmetric,
  ``h(1 - z) = -h(z)``, so ``sup|h| = sup(-h) = sup(h)``.  Both are computed
  independently here and the tests check that they agree.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

__all__ = [
    "alpha",
    "tan_half_pi_over",
    "STICK_REGIONS",
    "stick_region",
    "stick_end_time",
    "sticking_possible",
    "sticking_stable",
    "h",
    "M",
    "M_signed",
    "g",
    "g_den_hartog",
    "sliding_possible",
    "phase_shift",
    "c_eta",
    "locus_a",
    "response_regions",
    "ANALYTIC_REGIONS",
    "viscous_cycle_state",
    "viscous_cycle_phase",
    "g_viscous",
    "sliding_possible_viscous",
]


def alpha(a, Omega):
    """Amplitude of the force needed to stick, ``a (1 - Omega^2)``."""
    return np.asarray(a, dtype=float) * (1.0 - np.asarray(Omega, dtype=float) ** 2)


def tan_half_pi_over(Omega):
    """``tan(pi / (2 Omega))`` without the rounding of the argument near its poles.

    With ``r = 1/Omega = n + d`` (``n`` the nearest integer), ``tan(pi r/2)`` is
    ``tan(pi d / 2)`` for even ``n`` and ``-cot(pi d / 2)`` for odd ``n``; at
    ``d = 0`` with odd ``n`` (``Omega = 1, 1/3, 1/5, ...``) the result is
    ``+inf`` (the sign of a pole is meaningless; only ``T**2`` and ``|T|`` enter
    the maps).
    """
    om = np.asarray(Omega, dtype=float)
    r = 1.0 / om
    n = np.rint(r)
    d = r - n
    odd = np.mod(n, 2.0) == 1.0
    with np.errstate(divide="ignore"):
        t_even = np.tan(0.5 * np.pi * d)
        t_odd = np.where(d == 0.0, np.inf, -1.0 / np.tan(0.5 * np.pi * np.where(d == 0, 1, d)))
    out = np.where(odd, t_odd, t_even)
    return out[()] if out.ndim == 0 else out


# ---------------------------------------------------------------------------
# Fig. 5: sticking-duration map in the (alpha, lambda) plane
# ---------------------------------------------------------------------------

#: Region codes of :func:`stick_region` (CF flag values -> meanings).
STICK_REGIONS = {
    0: "endless",  # central diamond |alpha| + |lam| <= 1
    1: "A1",  # ends by eq. (8) only, alpha > 0
    2: "A2",  # the earlier of (8) and (9), alpha > 0
    3: "A3",  # ends by eq. (9) only, alpha > 0
    4: "A1_prime",  # as A1, alpha < 0
    5: "A2_prime",
    6: "A3_prime",
    7: "incompatible",  # |lam| > 1: sticking impossible
}


def stick_region(alpha_, lam):
    """Which equation ends a sticking phase with offset ``lam`` (Fig. 5 codes).

    Eq. (9) (upper boundary) is reachable iff ``|1 - lam| < |alpha|``, eq. (8)
    (lower boundary) iff ``|1 + lam| < |alpha|``; a tangential touch
    (equality) does not end sticking.  Primed regions are the mirror images
    for ``alpha < 0``.
    """
    al = np.asarray(alpha_, dtype=float)
    lm = np.asarray(lam, dtype=float)
    al, lm = np.broadcast_arrays(al, lm)
    up = np.abs(1.0 - lm) < np.abs(al)
    dn = np.abs(1.0 + lm) < np.abs(al)
    code = np.where(dn & ~up, 1, np.where(dn & up, 2, np.where(up & ~dn, 3, 0)))
    code = np.where((code > 0) & (al < 0), code + 3, code)
    code = np.where(np.abs(lm) > 1.0, 7, code)
    out = code.astype(np.int8)
    return out[()] if out.ndim == 0 else out


def stick_end_time(alpha_, lam, Omega, theta0=0.0):
    """Duration (in ``tau``) of a sticking phase that starts at forcing phase ``theta0``.

    ``inf`` for endless sticking, ``nan`` where sticking is incompatible
    (``|f_req(theta0)| > 1``).  Closed form: the first outward crossing of
    ``alpha sin(theta) + lam = +-1`` after ``theta0``.
    """
    al, lm, om, th0 = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                            for v in (alpha_, lam, Omega, theta0)))
    best = np.full(al.shape, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for b in (1.0, -1.0):
            c = (b - lm) / al
            ok = np.abs(c) < 1.0
            asn = np.arcsin(np.where(ok, c, 0.0))
            theta_c = np.where(b * al > 0, asn, np.pi - asn)
            d = np.mod(theta_c - th0, 2 * np.pi)
            best = np.where(ok & (d < best), d, best)
    f0 = al * np.sin(th0) + lm
    out = np.where(np.abs(f0) > 1.0, np.nan, best / om)
    return out[()] if out.ndim == 0 else out


# ---------------------------------------------------------------------------
# Sec. 3.1: sticking limit cycles
# ---------------------------------------------------------------------------

def sticking_possible(a, Omega):
    """Condition (11): endless sticking possible, ``a |1 - Omega^2| <= 1``."""
    return np.abs(alpha(a, Omega)) <= 1.0


def sticking_stable(a, Omega, eta):
    """Condition (12): endless sticking stable, ``a |1 - Omega^2| <= eta``."""
    return np.abs(alpha(a, Omega)) <= np.asarray(eta, dtype=float)


# ---------------------------------------------------------------------------
# Sec. 3.2: the symmetric sliding cycle
# ---------------------------------------------------------------------------

def _h_near_zero(om, z):
    """Eq. (20) in a form accurate for small z (all terms O(z), no cancellation)."""
    T = tan_half_pi_over(om)
    r = 1.0 / om
    pz = np.pi * z
    dcos = -2.0 * np.sin(0.5 * pz * (r + 1.0)) * np.sin(0.5 * pz * (r - 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        val = om / np.sin(pz) * (T * dcos - np.sin(pz * r))
    return val


def h(Omega, z):
    """``h_Omega(z)`` of eq. (20), accurate on the whole of (0, 1).

    Uses ``cos(pi z/Om) - cos(pi z) = -2 sin(pi z (1/Om + 1)/2) sin(pi z (1/Om - 1)/2)``
    near ``z = 0`` and the antisymmetry ``h(1 - z) = -h(z)`` (from
    ``T (1 + cos(pi/Om)) = sin(pi/Om)``) for ``z > 1/2``, where the printed form
    cancels catastrophically.  Removable limits: ``h -> -1`` as ``z -> 0+`` and
    ``h -> 1`` as ``z -> 1-``.
    """
    om, z = np.broadcast_arrays(np.asarray(Omega, dtype=float), np.asarray(z, dtype=float))
    upper = z > 0.5
    val = np.where(upper, -_h_near_zero(om, np.where(upper, 1.0 - z, 0.25)),
                   _h_near_zero(om, np.where(upper, 0.25, z)))
    return val[()] if val.ndim == 0 else val


def _h_scalar(om, T, z):
    """:func:`h` for one float ``z`` (``T = tan_half_pi_over(om)``), with :mod:`math`.

    The same operations in the same order as the array form, without numpy's
    per-call overhead (~30x faster; the golden-section refinement of the suprema
    evaluates it ~60 times per local maximum).
    """
    if z > 0.5:
        return -_h_scalar(om, T, 1.0 - z)
    r = 1.0 / om
    pz = math.pi * z
    sin_pz = math.sin(pz)
    if sin_pz == 0.0:
        return math.nan  # z = 0: the removable limit, as the array form gives it
    dcos = -2.0 * math.sin(0.5 * pz * (r + 1.0)) * math.sin(0.5 * pz * (r - 1.0))
    return om / sin_pz * (T * dcos - math.sin(pz * r))


def _h_grid(om, T, z):
    """:func:`h` for one float ``om`` over an array ``z`` (``T = tan_half_pi_over(om)``).

    The array form's operations element by element, with ``om``, ``1/om`` and
    ``T`` computed once instead of over a broadcast copy, and each ``z``
    evaluated on its own side of 1/2 only (the array form evaluates both).
    """
    upper = z > 0.5
    zz = np.where(upper, 1.0 - z, z)
    r = 1.0 / om
    pz = np.pi * zz
    dcos = -2.0 * np.sin(0.5 * pz * (r + 1.0)) * np.sin(0.5 * pz * (r - 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        val = om / np.sin(pz) * (T * dcos - np.sin(pz * r))
    return np.where(upper, -val, val)


def _grid_sup(om, signed):
    """sup over z in (0, 1) of |h| (or of -h when ``signed``), to ~1e-14 relative.

    Both are searched over the whole of (0, 1) -- the antisymmetry is not
    used to halve the work, so that the agreement of the two is a check.
    """
    T = float(tan_half_pi_over(om))
    if not math.isfinite(T):
        return math.inf
    # sin(pi z / Om) and cos(pi z / Om) make 1/(2 Om) half-waves on (0, 1):
    # 400 samples per half-wave (and at least 4000) bracket every local maximum.
    n = int(max(4000, 400.0 / om))
    z = (np.arange(n) + 0.5) / n
    f = _h_grid(om, T, z)
    f = -f if signed else np.abs(f)
    best = float(np.max(f))
    # local maxima of the samples (interior) and the ends of the grid
    idx = np.flatnonzero((f[1:-1] >= f[:-2]) & (f[1:-1] >= f[2:])) + 1
    idx = np.concatenate(([0, n - 1], idx))
    cand = idx[f[idx] >= best - 0.05 * abs(best) - 1e-12]

    def neg(zz):
        v = _h_scalar(om, T, zz)
        return v if signed else -abs(v)

    for i in cand:
        lo = max(z[i] - 1.0 / n, 1e-12)
        hi = min(z[i] + 1.0 / n, 1.0 - 1e-12)
        zz, val = _golden_max(neg, lo, hi)
        best = max(best, -val)
    return best


def _golden_max(fneg, lo, hi, tol=1e-15):
    """Minimise ``fneg`` on [lo, hi] by golden-section search (unimodal bracket)."""
    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c = hi - gr * (hi - lo)
    d = lo + gr * (hi - lo)
    fc, fd = fneg(c), fneg(d)
    for _ in range(200):  # (0.618)^200 of a 1e-4 bracket is far below tol
        if hi - lo <= tol:
            break
        if fc < fd:
            hi, d, fd = d, c, fc
            c = hi - gr * (hi - lo)
            fc = fneg(c)
        else:
            lo, c, fc = c, d, fd
            d = lo + gr * (hi - lo)
            fd = fneg(d)
    x = 0.5 * (lo + hi)
    return x, min(fneg(x), fc, fd)


@lru_cache(maxsize=65536)
def _M_scalar(om, signed):
    return max(1.0, _grid_sup(om, signed))


def _vectorise(fun, Omega):
    om = np.asarray(Omega, dtype=float)
    flat = np.array([fun(float(v)) for v in om.ravel()])
    out = flat.reshape(om.shape)
    return out[()] if out.ndim == 0 else out


def M(Omega):
    """``M_Omega = max{1, sup_{z in (0,1)} |h_Omega(z)|}``, eq. (19); ``inf`` at the poles."""
    return _vectorise(lambda v: _M_scalar(v, False), Omega)


def M_signed(Omega):
    """Den Hartog's ``max{1, sup_z (-h_Omega(z))}`` (the exact non-stop condition)."""
    return _vectorise(lambda v: _M_scalar(v, True), Omega)


def _g_from(Mv, Omega):
    om = np.asarray(Omega, dtype=float)
    T = tan_half_pi_over(om)
    with np.errstate(invalid="ignore", over="ignore"):
        out = np.sqrt(np.asarray(Mv) ** 2 / om**4 + np.asarray(T) ** 2 / om**2)
    out = np.where(np.isfinite(T) & np.isfinite(Mv), out, np.inf)
    return out[()] if out.ndim == 0 else out


def g(Omega):
    """``g(Omega)`` of eq. (18); ``+inf`` (never NaN) at ``Omega = 1, 1/3, 1/5, ...``."""
    return _g_from(M(Omega), Omega)


def g_den_hartog(Omega):
    """Eq. (18) with Den Hartog's signed supremum in place of ``sup |h|``."""
    return _g_from(M_signed(Omega), Omega)


def sliding_possible(a, Omega, eta, *, criterion="paper"):
    """Condition (17): the symmetric sliding cycle exists, ``a > eta g(Omega)``.

    ``criterion="den_hartog"`` uses the signed supremum (exact for the cycle).
    With ``eta = 0`` the block feels no friction and the condition reads
    ``a > 0``.
    """
    if criterion not in ("paper", "den_hartog"):
        raise ValueError(f"criterion must be 'paper' or 'den_hartog', got {criterion!r}")
    a_ = np.asarray(a, dtype=float)
    eta_ = np.asarray(eta, dtype=float)
    gv = g(Omega) if criterion == "paper" else g_den_hartog(Omega)
    with np.errstate(invalid="ignore"):
        bound = np.where(eta_ == 0.0, 0.0, eta_ * gv)
    out = a_ > bound
    return out[()] if np.ndim(out) == 0 else out


def phase_shift(a, Omega, eta):
    """Both roots in [0, 2 pi) of eq. (16), ``cos(phi) = -eta T / (a Omega)``; NaN where none.

    Returns ``(phi_1, phi_2)`` with ``phi_1 = arccos(.)`` in [0, pi] and
    ``phi_2 = 2 pi - phi_1``.  The cycle that first slides backwards
    (``v_rel < 0``) starts at the root with ``sin(phi) < 0``, i.e. ``phi_2``.
    """
    a_ = np.asarray(a, dtype=float)
    om = np.asarray(Omega, dtype=float)
    eta_ = np.asarray(eta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        c = -eta_ * tan_half_pi_over(om) / (a_ * om)
        ok = np.isfinite(c) & (np.abs(c) <= 1.0)
        p1 = np.where(ok, np.arccos(np.clip(c, -1, 1)), np.nan)
    p2 = np.where(ok, np.mod(2 * np.pi - p1, 2 * np.pi), np.nan)
    if p1.ndim == 0:
        return float(p1), float(p2)
    return p1, p2


# ---------------------------------------------------------------------------
# Sec. 3.3: lower-bound locus and the partition of the a-Omega plane
# ---------------------------------------------------------------------------

def c_eta(eta):
    """The paper's fit of the locus coefficient, ``c(eta) = 9 eta / 8 - 1/8``."""
    return 9.0 * np.asarray(eta, dtype=float) / 8.0 - 1.0 / 8.0


def locus_a(Omega, eta, c=None):
    """Amplitude on the locus (22), ``a = c(eta) / Omega^2``."""
    cc = c_eta(eta) if c is None else c
    return cc / np.asarray(Omega, dtype=float) ** 2


#: Analytic region codes of :func:`response_regions` (CF flag values -> meanings).
ANALYTIC_REGIONS = {
    0: "none",  # neither (11) nor (17): stick-slip expected
    1: "sticking_possible",  # (11) but not (12), not (17)
    2: "sticking_stable",  # (12) (implies (11)), not (17)
    3: "sliding_possible",  # (17) only
    4: "sticking_and_sliding_possible",  # (11) and (17): both cycles may exist
}


def response_regions(a, Omega, eta, *, criterion="paper"):
    """Partition of Fig. 6 as integer codes (see :data:`ANALYTIC_REGIONS`)."""
    a_, om = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(Omega, dtype=float))
    sp = sticking_possible(a_, om)
    ss = sticking_stable(a_, om, eta)
    sl = sliding_possible(a_, om, eta, criterion=criterion)
    code = np.where(sp & sl, 4, np.where(sl, 3, np.where(ss, 2, np.where(sp, 1, 0))))
    return code.astype(np.int8)


# ---------------------------------------------------------------------------
# Beyond the paper: Den Hartog's combined Coulomb + viscous non-stop boundary
# ---------------------------------------------------------------------------
#
# With a dashpot zeta beside the spring and A fixed, sliding obeys
# x'' + 2 zeta x' + x = -eta sig: a free damped oscillation about -eta sig
# (docs/physics.md, "Den Hartog's non-stop boundary with viscous damping").  The
# symmetric cycle slides a half period P = pi/Omega each way; antisymmetry and the
# damped propagator Phi(P) give the reversal state (X, V0) = eta (Phi + I)^-1
# (Phi - I) e1, and it exists iff a Omega |sin phi| > eta M_zeta with
# M_zeta = sup over [0, P] of H(tau) = (v(tau) - V0 cos(Omega tau)) / (eta sin(Omega tau)),
# i.e. a > eta g_zeta(Omega), g_zeta = sqrt(M_zeta^2 + (V0/eta)^2) / Omega.

def _propagator_np(s, zeta):
    """Entries (m00, m01, m10, m11) of the damped propagator of y'' + 2 zeta y' + y = 0."""
    s = np.asarray(s, dtype=float)
    q = (1.0 - zeta) * (1.0 + zeta)
    rt = math.sqrt(abs(q))
    if q > 0:
        cc = np.cos(rt * s)
        ss = np.sin(rt * s) / rt
        e = np.exp(-zeta * s)
        c, sS = e * cc, e * ss
    elif q == 0:
        e = np.exp(-zeta * s)
        c, sS = e, e * s
    else:
        # e^{-zeta s} cosh / sinh through the two decay rates (no overflow)
        e1 = np.exp(-s / (zeta + rt))
        e2 = np.exp(-(zeta + rt) * s)
        c = 0.5 * (e1 + e2)
        small = rt * s < 1.0
        sS = np.where(small, np.exp(-zeta * s) * np.sinh(np.where(small, rt * s, 0.0)) / rt,
                      0.5 * (e1 - e2) / rt)
    return c + zeta * sS, sS, -sS, c - zeta * sS


def _viscous_cycle_unit(om, zeta):
    """(X/eta, V0/eta) at the reversal of the symmetric cycle (sliding backwards after it)."""
    P = math.pi / om
    m00, m01, m10, m11 = (float(v) for v in _propagator_np(P, zeta))
    a00, a01, a10, a11 = m00 + 1.0, m01, m10, m11 + 1.0
    det = a00 * a11 - a01 * a10
    if zeta == 0.0:
        T = float(tan_half_pi_over(om))  # exact next to the poles Omega = 1/(2n+1)
        if not math.isfinite(T):
            return math.inf, math.inf
        return 0.0, -T
    if det == 0.0:
        return math.inf, math.inf
    r0, r1 = m00 - 1.0, m10
    return (a11 * r0 - a01 * r1) / det, (-a10 * r0 + a00 * r1) / det


def _viscous_H(om, zeta, xh, vh, tau):
    m00, m01, m10, m11 = _propagator_np(tau, zeta)
    v = m10 * (xh - 1.0) + m11 * vh  # velocity of x = eta + Phi (X - eta, V0), per eta
    return (v - vh * np.cos(om * tau)) / np.sin(om * tau)


@lru_cache(maxsize=65536)
def _g_viscous_scalar(om, zeta):
    xh, vh = _viscous_cycle_unit(om, zeta)
    if not (math.isfinite(xh) and math.isfinite(vh)):
        return math.inf
    P = math.pi / om
    # the end-point limits of H (l'Hopital): the relative acceleration at the reversal
    h0 = (1.0 - xh - 2.0 * zeta * vh) / om
    h1 = -(1.0 + xh + 2.0 * zeta * vh) / om
    n = int(max(4000, 400.0 / om))
    tau = P * (np.arange(n) + 0.5) / n
    f = _viscous_H(om, zeta, xh, vh, tau)
    best = max(h0, h1, float(np.max(f)))
    idx = np.flatnonzero((f[1:-1] >= f[:-2]) & (f[1:-1] >= f[2:])) + 1
    for i in idx[f[idx] >= best - 0.05 * abs(best) - 1e-12]:
        lo, hi = max(tau[i] - P / n, 1e-12 * P), min(tau[i] + P / n, P * (1 - 1e-12))
        _, val = _golden_max(lambda t: -float(_viscous_H(om, zeta, xh, vh, t)), lo, hi,
                             tol=1e-15 * P)
        best = max(best, -val)
    return math.sqrt(max(best, 0.0) ** 2 + vh * vh) / om


def _check_zeta(zeta):
    z = float(zeta)
    if not (math.isfinite(z) and z >= 0.0):
        from stickslip.model.params import ParameterError

        raise ParameterError(f"zeta (damping ratio) must be finite and >= 0, got {zeta!r}")
    return z


def viscous_cycle_state(Omega, eta, zeta):
    """State ``(x, v)`` at the reversal of the symmetric non-stop cycle with a dashpot.

    The block then slides backwards for a half period ``pi / Omega``: with the
    damped propagator ``Phi`` over it, ``(x, v) = eta (Phi + I)^-1 (Phi - I) e1``
    (``zeta = 0``: ``(0, -eta tan(pi / (2 Omega)))``, the paper's (16)).  ``inf``
    where no such cycle exists (``zeta = 0``, ``Omega = 1/(2n+1)``).

    Raises
    ------
    ParameterError
        ``zeta`` negative or not finite.
    """
    z = _check_zeta(zeta)
    om, eta_ = np.broadcast_arrays(np.asarray(Omega, dtype=float), np.asarray(eta, float))
    xs = np.empty(om.shape)
    vs = np.empty(om.shape)
    for i in np.ndindex(om.shape):
        xh, vh = _viscous_cycle_unit(float(om[i]), z)
        xs[i], vs[i] = eta_[i] * xh, eta_[i] * vh
    if xs.ndim == 0:
        return float(xs), float(vs)
    return xs, vs


def viscous_cycle_phase(a, Omega, eta, zeta):
    """Base phase ``phi`` at the reversal of the cycle (``x_B = a sin(Omega tau + phi)``).

    ``a Omega cos(phi) = V0`` with ``sin(phi) < 0`` (the root at which the block
    reverses without sticking); NaN where ``|V0| >= a Omega``.

    Raises
    ------
    ParameterError
        ``zeta`` negative or not finite.
    """
    _, v0 = viscous_cycle_state(Omega, eta, zeta)
    a_ = np.asarray(a, dtype=float)
    om = np.asarray(Omega, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        c = np.asarray(v0) / (a_ * om)
        ok = np.isfinite(c) & (np.abs(c) < 1.0)
        phi = np.where(ok, 2 * np.pi - np.arccos(np.clip(c, -1, 1)), np.nan)
    return phi[()] if phi.ndim == 0 else phi


def g_viscous(Omega, zeta):
    """Den Hartog's non-stop boundary with a dashpot: the cycle exists iff ``a > eta g``.

    ``g_zeta(Omega) = sqrt(M^2 + (V0/eta)^2) / Omega`` with ``M`` the supremum of
    ``H`` over the closed half period (its end values are the relative
    accelerations at the reversals).  At ``zeta = 0`` this is
    :func:`g_den_hartog` (``M = M_signed / Omega``); damping removes the poles
    at ``Omega = 1/(2n+1)``.

    Raises
    ------
    ParameterError
        ``zeta`` negative or not finite.
    """
    z = _check_zeta(zeta)
    return _vectorise(lambda v: _g_viscous_scalar(v, z), Omega)


def sliding_possible_viscous(a, Omega, eta, zeta):
    """Den Hartog's combined Coulomb + viscous non-stop condition, ``a > eta g_zeta(Omega)``.

    Raises
    ------
    ParameterError
        ``zeta`` negative or not finite.
    """
    a_ = np.asarray(a, dtype=float)
    eta_ = np.asarray(eta, dtype=float)
    gv = g_viscous(Omega, zeta)
    with np.errstate(invalid="ignore"):
        bound = np.where(eta_ == 0.0, 0.0, eta_ * gv)
    out = a_ > bound
    return out[()] if np.ndim(out) == 0 else out
