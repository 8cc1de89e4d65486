"""An exact event solver for a mass on a bilinear hysteretic spring over a moving base (tests).

Dimensionless (time tau = omega t with omega^2 the elastic stiffness over the mass,
lengths in a unit L of the caller's choice), with u the displacement relative to the
base and F(tau) = -x_g''(tau) / (omega^2 L)::

    u'' + 2 zeta u' + r = F(tau) + f,   r = alpha u + (1 - alpha) z,

``z`` elasto-plastic (``z' = u'`` unless ``|z| = u_y`` and ``z u' > 0``, then
``z' = 0``).  ``f`` is an optional flat slider on the base (``eta`` given: the isolator
of a lead-rubber bearing beside a slider; static friction 1, kinetic ``eta``, modified
Coulomb law: sticking ``u' = 0`` while ``|f_req| <= 1``, ``f_req = r - F``; at
``u' = 0`` sticking starts iff ``|f_req| <= eta``, else the mass reverses).  Without the
slider it is the fixed-base bilinear oscillator (``alpha = 0``: elastic-perfectly
plastic).

Every phase (elastic: ``r = u - (1 - alpha) c`` with the plastic offset ``c = u - z``;
yielding: ``r = alpha u + (1 - alpha) s u_y``; sliding adds ``-eta sigma``) is
``u'' + 2 zeta u' + k u = P0 + P1 s + Re(Q e^{i Omega tau})`` with ``k`` = 1 or
``alpha``, solved in closed form (homogeneous part from the roots of
``l^2 + 2 zeta l + k``, polynomial and harmonic particular parts).  Forcing: harmonic
(one piece) or piecewise linear (a record: one piece per sample interval).  Event times
(``|z| = u_y``; ``u' = 0``; ``|f_req| = 1``) are roots of the closed forms, found by a
grid scan with an extremum check (two zeros in one cell) and ``brentq``.  It shares no
code with ``stickslip`` or with ``tests/reference_hysteretic.py``.
"""

from __future__ import annotations

import bisect
import cmath
import math

import numpy as np
from scipy.optimize import brentq

H_SCAN = 0.02  # grid cell of the root scans (dimensionless time)
XTOL = 1e-15


class _Flow:
    """Closed form of u'' + 2 zeta u' + k u = P0 + P1 s + Re(Q e^{i Om (tau0 + s)})."""

    def __init__(self, k, zeta, u0, v0, P0, P1, Q, Om, tau0):
        self.k, self.zeta, self.P0, self.P1 = k, zeta, P0, P1
        self.Om, self.tau0 = Om, tau0
        self.H = Q / complex(k - Om * Om, 2 * zeta * Om) if Q != 0 else 0j
        p0, p1, _ = self._particular(0.0)
        U, W = u0 - p0, v0 - p1
        disc = cmath.sqrt(zeta * zeta - k)
        self.l1, self.l2 = -zeta + disc, -zeta - disc
        self.repeated = abs(disc) < 1e-7
        if self.repeated:  # (U + (W - l U) s) e^{l s}
            self.l1 = self.l2 = complex(-zeta)
            self.c1, self.c2 = complex(U), W - self.l1 * U
        else:
            self.c1 = (W - self.l2 * U) / (self.l1 - self.l2)
            self.c2 = U - self.c1

    def _poly(self, s):
        k, ze, P0, P1 = self.k, self.zeta, self.P0, self.P1
        if k != 0:
            b = (P0 - 2 * ze * P1 / k) / k
            return P1 / k * s + b, P1 / k, 0.0
        if ze > 0:
            g = (P0 - P1 / (2 * ze)) / (2 * ze)
            return P1 * s * s / (4 * ze) + g * s, P1 * s / (2 * ze) + g, P1 / (2 * ze)
        return P0 * s * s / 2 + P1 * s ** 3 / 6, P0 * s + P1 * s * s / 2, P0 + P1 * s

    def _particular(self, s):
        p = self._poly(s)
        if self.H == 0:
            return p
        e = self.H * cmath.exp(1j * self.Om * (self.tau0 + s))
        w = 1j * self.Om
        return p[0] + e.real, p[1] + (w * e).real, p[2] + (w * w * e).real

    def __call__(self, s):
        """(u, u', u'') at time s after the phase's start."""
        p = self._particular(s)
        l1, l2 = self.l1, self.l2
        if self.repeated:
            e = cmath.exp(l1 * s)
            a, b = self.c1, self.c2
            h = (a + b * s) * e
            h1 = (b + l1 * (a + b * s)) * e
            h2 = (2 * b * l1 + l1 * l1 * (a + b * s)) * e
        else:
            e1, e2 = cmath.exp(l1 * s), cmath.exp(l2 * s)
            h = self.c1 * e1 + self.c2 * e2
            h1 = self.c1 * l1 * e1 + self.c2 * l2 * e2
            h2 = self.c1 * l1 * l1 * e1 + self.c2 * l2 * l2 * e2
        return p[0] + h.real, p[1] + h1.real, p[2] + h2.real


def _first_exit(g, dg, s_end, scale):
    """First s in (0, s_end] where g (positive inside) reaches 0 from above, or None.

    A grid scan; where g' changes sign inside a cell the extremum is located and tested,
    so a pair of zeros inside one cell is not missed."""
    a = 0.0
    for a in (0.0, 1e-10, 1e-8, 1e-6):  # a phase starting on g = 0 leaves it at once
        if a >= s_end or g(a) > 0:
            break
    if a >= s_end:
        return None
    n = max(1, int(math.ceil(s_end / H_SCAN)))
    ga, da = g(a), dg(a)
    tiny = 1e-13 * scale
    for i in range(1, n + 1):
        b = s_end if i == n else i * H_SCAN
        if b <= a:
            continue
        gb, db = g(b), dg(b)
        if gb <= 0 < ga:
            return brentq(g, a, b, xtol=XTOL, rtol=1e-15) if gb < 0 else b
        if ga > 0 and (da < 0 < db or da > 0 > db):
            sm = brentq(dg, a, b, xtol=XTOL, rtol=1e-15)
            if g(sm) < -tiny:
                return brentq(g, a, sm, xtol=XTOL, rtol=1e-15)
        a, ga, da = b, gb, db
    return None


def _zeros(g, dg, s_end):
    """All sign changes of g in (0, s_end) (the extrema of u in an elastic phase)."""
    n = max(1, int(math.ceil(s_end / H_SCAN)))
    out = []
    a, ga = 0.0, g(0.0)
    for i in range(1, n + 1):
        b = s_end if i == n else i * H_SCAN
        gb = g(b)
        if ga * gb < 0:
            out.append(brentq(g, a, b, xtol=XTOL, rtol=1e-15))
        a, ga = b, gb
    return out


class Forcing:
    """F(tau) as pieces ``(tau_a, tau_b, F_a, slope, Q, Om)``: F = F_a + slope (tau -
    tau_a) + Re(Q e^{i Om tau}) on [tau_a, tau_b)."""

    def __init__(self, pieces):
        self.pieces = pieces
        self._ta = [p[0] for p in pieces]

    @classmethod
    def harmonic(cls, P, Om, phase, t_end):
        """F = P sin(Om tau + phase) on [0, t_end]."""
        return cls([(0.0, float(t_end), 0.0, 0.0, -1j * P * cmath.exp(1j * phase), Om)])

    @classmethod
    def samples(cls, F, h):
        """F linear between samples ``F[j]`` at ``tau = j h`` (the last one ends the run)."""
        F = np.asarray(F, float)
        return cls([(j * h, (j + 1) * h, F[j], (F[j + 1] - F[j]) / h, 0j, 0.0)
                    for j in range(F.size - 1)])

    def value(self, tau):
        i = max(0, bisect.bisect_right(self._ta, tau) - 1)
        ta, _, Fa, sl, Q, Om = self.pieces[i]
        v = Fa + sl * (tau - ta)
        return v + (Q * cmath.exp(1j * Om * tau)).real if Q != 0 else v

    def slope(self, tau):
        i = max(0, bisect.bisect_right(self._ta, tau) - 1)
        ta, _, Fa, sl, Q, Om = self.pieces[i]
        return sl + (1j * Om * Q * cmath.exp(1j * Om * tau)).real if Q != 0 else sl


class BilinearRun:
    """Events ``(tau, kind, u, v, z)``, the peak |u| (and its time) and a dense evaluator."""

    def __init__(self):
        self.events = []
        self.peak, self.t_peak = 0.0, 0.0
        self._t0, self._phases = [], []

    def _note(self, tau, u):
        if abs(u) > self.peak:
            self.peak, self.t_peak = abs(u), tau

    def state(self, tau):
        """(u, u', z) at ``tau``."""
        i = max(0, bisect.bisect_right(self._t0, tau) - 1)
        t0, flow, zinfo = self._phases[i]
        if flow is None:  # sticking
            return zinfo[0], 0.0, zinfo[1]
        u, v, _ = flow(tau - t0)
        kind, val = zinfo
        return u, v, (u - val if kind == "elastic" else val)


def bilinear_response(forcing, t_end, *, zeta=0.0, alpha=0.0, u_y=1.0, eta=None, u0=0.0,
                      v0=0.0, z0=0.0, max_phases=10_000_000):
    """Run the bilinear oscillator (with a slider when ``eta`` is given) to ``t_end``.

    Parameters
    ----------
    forcing : Forcing
        F(tau) = -x_g'' in the solver's units.
    t_end : float
        Horizon (at most the forcing's last piece end).
    zeta, alpha, u_y : float
        Dashpot ratio, post-yield stiffness ratio in [0, 1], yield displacement (> 0).
    eta : float or None
        Kinetic over static friction of a slider on the base (None: no slider).
    u0, v0, z0 : float
        Initial state (the mass sticks at the start when the slider holds it).

    Returns
    -------
    BilinearRun

    Raises
    ------
    ValueError
        Out-of-range inputs or the phase budget spent.
    """
    if not (0.0 <= alpha <= 1.0 and u_y > 0 and abs(z0) <= u_y and zeta >= 0):
        raise ValueError("need 0 <= alpha <= 1, u_y > 0, |z0| <= u_y, zeta >= 0")
    run = BilinearRun()
    tau, u, v, z = 0.0, float(u0), float(v0), float(z0)
    scale = 1.0 + u_y
    fric = eta is not None
    stick, sig = False, 0.0
    if fric:
        fr = alpha * u + (1 - alpha) * z - forcing.value(0.0)
        if v == 0 and abs(fr) <= 1:
            stick = True
        else:
            sig = math.copysign(1.0, v) if v != 0 else -math.copysign(1.0, fr)
    s = _spring(alpha, u_y, u, v, z, stick, sig, fric, forcing, tau, zeta, eta)
    run._note(tau, u)
    pieces = forcing.pieces
    j = 0
    while tau < t_end and len(run._phases) < max_phases:
        while pieces[j][1] <= tau and j + 1 < len(pieces):
            j += 1
        ta, tb, Fa, sl, Q, Om = pieces[j]
        t_stop = min(tb, t_end)
        F0 = Fa + sl * (tau - ta)
        r = alpha * u + (1 - alpha) * z
        if stick:
            run._t0.append(tau)
            run._phases.append((tau, None, (u, z)))

            def fq(ss, tau=tau, r=r):
                return r - forcing.value(tau + ss)

            def dfq(ss, tau=tau):
                return -forcing.slope(tau + ss)

            hits = [(_first_exit(lambda ss: 1 - fq(ss), lambda ss: -dfq(ss), t_stop - tau,
                                 scale), 1.0),
                    (_first_exit(lambda ss: 1 + fq(ss), dfq, t_stop - tau, scale), -1.0)]
            hits = [(h, b) for h, b in hits if h is not None]
            if not hits:
                tau = t_stop
                continue
            sh, b = min(hits)
            tau += sh
            sig = -b
            stick = False
            run.events.append((tau, "stick_end", u, 0.0, z))
            s = _spring(alpha, u_y, u, 0.0, z, stick, sig, fric, forcing, tau, zeta, eta)
            if s:
                run.events.append((tau, "yield_start", u, 0.0, z))
            continue
        if s == 0:
            k, C, zinfo = 1.0, (1 - alpha) * (u - z), ("elastic", u - z)
        else:
            k, C, zinfo = alpha, -(1 - alpha) * s * u_y, ("yield", s * u_y)
        if fric:
            C -= eta * sig
        flow = _Flow(k, zeta, u, v, F0 + C, sl, Q, Om, tau)
        run._t0.append(tau)
        run._phases.append((tau, flow, zinfo))
        span = t_stop - tau
        cands = []
        if fric:  # a slide end (and, while yielding, the yield end with it)
            sg = sig
            h = _first_exit(lambda ss: sg * flow(ss)[1], lambda ss: sg * flow(ss)[2], span,
                            scale)
            if h is not None:
                cands.append((h, "slide_end"))
        elif s != 0:
            h = _first_exit(lambda ss: s * flow(ss)[1], lambda ss: s * flow(ss)[2], span,
                            scale)
            if h is not None:
                cands.append((h, "unyield"))
        if s == 0 and math.isfinite(u_y):
            c = u - z
            for b in (1.0, -1.0):
                h = _first_exit(lambda ss: u_y - b * (flow(ss)[0] - c),
                                lambda ss: -b * flow(ss)[1], span, scale)
                if h is not None:
                    cands.append((h, "yield"))
        sh, what = min(cands) if cands else (span, None)
        if s == 0 and not fric:  # interior extrema of u: candidates for the peak
            for e in _zeros(lambda ss: flow(ss)[1], lambda ss: flow(ss)[2], sh):
                run._note(tau + e, flow(e)[0])
        u, v, _ = flow(sh)
        if s == 0:
            z = u - zinfo[1]
        tau += sh
        run._note(tau, u)
        if what is None:
            continue
        s_old = s
        if what == "slide_end":
            v = 0.0
            fr = alpha * u + (1 - alpha) * z - forcing.value(tau)
            if abs(fr) <= eta:
                stick = True
                run.events.append((tau, "stick_start", u, v, z))
            else:
                sig = -math.copysign(1.0, fr)
                run.events.append((tau, "reversal", u, v, z))
        if what == "yield":
            z = math.copysign(u_y, z)
        s = _spring(alpha, u_y, u, v, z, stick, sig, fric, forcing, tau, zeta, eta)
        if s and not s_old:
            z = s * u_y
            run.events.append((tau, "yield_start", u, v, z))
        elif s_old and not s:
            run.events.append((tau, "yield_end", u, v, z))
    if tau < t_end:
        raise ValueError(f"phase budget {max_phases} spent at tau = {tau}")
    return run


def _spring(alpha, u_y, u, v, z, stick, sig, fric, forcing, tau, zeta, eta):
    """Spring mode after an instant: s = sgn z when |z| = u_y and u' moves outward, else 0."""
    if not math.isfinite(u_y) or abs(z) < u_y * (1 - 1e-12):
        return 0
    s = 1 if z > 0 else -1
    if stick:
        return 0
    if abs(v) > 1e-12:
        d = v
    elif fric:
        d = sig
    else:  # u' = 0: u'' = F - r decides (the dashpot term vanishes)
        d = forcing.value(tau) - (alpha * u + (1 - alpha) * z)
    return s if s * d > 0 else 0
