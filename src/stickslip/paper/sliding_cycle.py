"""The symmetric sliding cycle of the paper's Sec. 3.2, in closed form, and where it exists.

The claims ledger's checks of the endless-sliding response (its cycle, its stability,
the boundaries of condition (17) along Omega) rest on these:
:func:`sliding_cycle_start` and :func:`sliding_cycle_multipliers` give the cycle and its
Floquet multipliers exactly, :func:`simulated_contraction` measures the contraction with
the event-driven solver as an independent check, and
:func:`sliding_boundaries_along_Omega` and :func:`response_transitions` locate where the
closed-form condition and a classified sweep change.  :mod:`stickslip.paper.claims`
decides the claims from them.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.kernels import engine as eng
from ..analysis import maps
from stickslip.model.params import ParameterError

__all__ = ["sliding_cycle_start", "sliding_cycle_multipliers", "floquet_max",
           "simulated_contraction", "sliding_boundaries_along_Omega",
           "response_transitions"]


def _cycle_geometry(a, Omega, eta):
    """phi_1 = arccos(-eta T/(a Omega)) and the force |F| = a Omega^2 sin(phi_1) at a reversal."""
    a, om, eta = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a, Omega, eta)))
    T = maps.tan_half_pi_over(om)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        c = -eta * T / (a * om)
    ok = np.isfinite(c) & (np.abs(c) < 1.0)
    phi1 = np.where(ok, np.arccos(np.clip(c, -1.0, 1.0)), np.nan)
    force = a * om**2 * np.sin(phi1)
    return phi1, force, np.where(np.isfinite(T), T, np.nan)


def sliding_cycle_start(a, Omega, eta):
    """State (x, v) at forcing phase 0 on the symmetric sliding cycle of Sec. 3.2.

    The cycle reverses at x = 0 with v = -eta T (T = tan(pi/(2 Omega))) at the
    forcing phase phi_2 = 2 pi - phi_1 of (16) (the root with sin < 0, after
    which it slides backwards); forcing phase 0 comes phi_1/Omega later, in the
    backward half, where the sliding closed form gives
    ``x = eta (1 - cos s) - eta T sin s``, ``v = eta sin s - eta T cos s``.

    Returns
    -------
    x0, v0 : ndarray
        NaN where (16) has no root (|eta T / (a Omega)| >= 1 or 1/Omega odd).
        The state is a candidate: it lies on the cycle only where (17) holds.

    Raises
    ------
    ValueError
        If ``a`` or ``Omega`` is not positive or ``eta`` is outside [0, 1].
    """
    _check_model(a, Omega, eta)
    phi1, _, T = _cycle_geometry(a, Omega, eta)
    eta_ = np.asarray(eta, dtype=float)
    s = phi1 / np.asarray(Omega, dtype=float)
    x0 = eta_ * (1.0 - np.cos(s)) - eta_ * T * np.sin(s)
    v0 = eta_ * np.sin(s) - eta_ * T * np.cos(s)
    return x0, v0


def sliding_cycle_multipliers(a, Omega, eta):
    """Floquet multipliers of the symmetric sliding cycle, from its closed form.

    Over one forcing period the cycle slides two half periods P = pi/Omega
    (fundamental matrix: rotation by P) and reverses twice with the force
    |F| = a Omega^2 |sin phi| (saltation ``diag(1, r)``,
    ``r = (|F| - eta)/(|F| + eta)``, see docs/physics.md).  The monodromy is
    ``(diag(1, r) R(P))^2``: ``det = r^2``, so a complex pair has modulus r, and
    the largest modulus reaches 1 only where cos P = +-1, i.e. Omega = 1/n.

    Returns
    -------
    ndarray, complex, shape (..., 2)
        NaN where (16) has no root.

    Raises
    ------
    ValueError
        If ``a`` or ``Omega`` is not positive or ``eta`` is outside [0, 1].
    """
    _check_model(a, Omega, eta)
    phi1, force, _ = _cycle_geometry(a, Omega, eta)
    eta_ = np.broadcast_to(np.asarray(eta, dtype=float), force.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        r = (force - eta_) / (force + eta_)
    P = np.pi / np.broadcast_to(np.asarray(Omega, dtype=float), force.shape)
    c, s = np.cos(P), np.sin(P)
    A = np.empty(force.shape + (2, 2))
    A[..., 0, 0], A[..., 0, 1] = c, s
    A[..., 1, 0], A[..., 1, 1] = -r * s, r * c
    M = A @ A
    ok = np.isfinite(M).all(axis=(-1, -2))
    out = np.full(force.shape + (2,), np.nan, dtype=complex)
    if ok.any():
        out[ok] = np.linalg.eigvals(M[ok])
    return out


def floquet_max(a, Omega, eta):
    """Largest |Floquet multiplier| of the sliding cycle where (17) holds, NaN elsewhere.

    Raises
    ------
    ValueError
        If ``a`` or ``Omega`` is not positive or ``eta`` is outside [0, 1].
    """
    mult = sliding_cycle_multipliers(a, Omega, eta)
    out = np.abs(mult).max(axis=-1)
    exists = maps.sliding_possible(a, Omega, eta)
    return np.where(exists & np.isfinite(out), out, np.nan)


def simulated_contraction(a, Omega, eta, *, n_periods=200, delta=1e-5):
    """Contraction factor per forcing period of a perturbation of the cycle, simulated.

    Starts the exact solver at the cycle's state at forcing phase 0 plus
    ``delta (1, 0.7)``, records the stroboscopic points and fits
    ``log |P_n - P*|`` against n over the periods where the distance is above
    the rounding floor (1e-11) -- the fitted slope is the log of the largest
    multiplier the simulation shows.

    Returns
    -------
    rate : ndarray
        ``exp(slope)``; NaN where fewer than 4 periods are above the floor.
    stayed : ndarray of bool
        The run kept sliding (no stick phase) with two reversals per period.

    Raises
    ------
    ValueError
        If ``a`` or ``Omega`` is not positive or ``eta`` is outside [0, 1].
    """
    from stickslip.solve.sweep import run_sweep

    a, om, eta = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float))
                                       for v in (a, Omega, eta)))
    x0, v0 = sliding_cycle_start(a, om, eta)
    good = np.isfinite(x0)
    rate = np.full(a.shape, np.nan)
    stayed = np.zeros(a.shape, dtype=bool)
    if not good.any():
        return rate, stayed
    r = run_sweep(a[good], om[good], eta[good], x0=x0[good] + delta, v0=v0[good] + 0.7 * delta,
                  n_transient=0, n_record=int(n_periods), outputs=("counts",))
    P = np.stack([r["strobe_x"], r["strobe_v"]], axis=-1)
    ref = np.stack([x0[good], v0[good]], axis=-1)[:, None, :]
    d = np.max(np.abs(P - ref), axis=-1)
    n = np.arange(d.shape[1], dtype=float)
    out = np.full(d.shape[0], np.nan)
    for i in range(d.shape[0]):
        m = np.isfinite(d[i]) & (d[i] > 1e-11)
        if m.sum() >= 4:
            out[i] = math.exp(np.polyfit(n[m], np.log(d[i, m]), 1)[0])
    rate[good] = out
    # entry 0 of the counts is the part-period before the first section: skipped
    stayed[good] = ((r["stick_starts"].sum(axis=1) == 0)
                    & np.all(r["reversals"][:, 1:] == 2, axis=1)) & (r["status"] == eng.RUN_OK)
    return rate, stayed


def _check_model(a, Omega, eta):
    a_, om_, eta_ = (np.asarray(v, dtype=float) for v in (a, Omega, eta))
    if not np.all(np.isfinite(a_) & (a_ > 0)):
        raise ParameterError("a must be finite and > 0 for the sliding cycle")
    if not np.all(np.isfinite(om_) & (om_ > 0)):
        raise ParameterError("Omega must be finite and > 0")
    if not np.all((eta_ >= 0) & (eta_ <= 1)):
        raise ParameterError("eta must lie in [0, 1]")


# ---------------------------------------------------------------------------
# boundaries and transitions along Omega
# ---------------------------------------------------------------------------

def sliding_boundaries_along_Omega(a, eta, Omega_range, n=1500, *, iterations=40):
    """Omega where (17) ``a > eta g(Omega)`` changes truth along [Omega_lo, Omega_hi].

    Sign changes on an ``n``-point grid, each refined by Brent's method on
    ``a - eta g(Omega)`` (to 1e-14), or by ``iterations`` bisection steps when a
    grid end sits on a pole of g.  An interval narrower than the grid step may
    be missed; the grid is the caller's resolution.

    Raises
    ------
    ValueError
        If the range is not increasing and positive or ``n < 2``.
    """
    lo, hi = (float(v) for v in Omega_range)
    if not (0 < lo < hi) or int(n) < 2:
        raise ValueError(f"Omega_range must be increasing and > 0 and n >= 2, got "
                         f"{Omega_range}, {n}")
    from scipy.optimize import brentq

    om = np.linspace(lo, hi, int(n))
    sl = np.asarray(maps.sliding_possible(a, om, eta))
    out = []

    def margin(o):  # a - eta g(Omega): continuous between the poles of g
        return float(a) - float(eta) * float(maps.g(o))

    for i in np.flatnonzero(sl[1:] != sl[:-1]):
        left, right = om[i], om[i + 1]
        fl, fr = margin(left), margin(right)
        if np.isfinite(fl) and np.isfinite(fr) and fl * fr < 0:
            # Brent's method: ~10 evaluations of g instead of ``iterations``
            out.append(brentq(margin, left, right, xtol=1e-14, rtol=4 * np.finfo(float).eps,
                              maxiter=200))
            continue
        s_left = bool(sl[i])  # a pole of g at an end: bisection on the truth value
        for _ in range(int(iterations)):
            mid = 0.5 * (left + right)
            if bool(maps.sliding_possible(a, mid, eta)) == s_left:
                left = mid
            else:
                right = mid
        out.append(0.5 * (left + right))
    return np.array(out)


def response_transitions(values, response):
    """Midpoints between neighbouring grid values whose response codes differ.

    Returns ``(where, before, after)`` arrays.

    Raises
    ------
    ValueError
        If ``values`` and ``response`` are not 1-D arrays of the same length.
    """
    values = np.asarray(values, dtype=float)
    response = np.asarray(response)
    if values.ndim != 1 or values.shape != response.shape:
        raise ValueError(f"values and response must be 1-D of the same length, got "
                         f"{values.shape} and {response.shape}")
    idx = np.flatnonzero(response[1:] != response[:-1])
    return 0.5 * (values[idx] + values[idx + 1]), response[idx], response[idx + 1]
