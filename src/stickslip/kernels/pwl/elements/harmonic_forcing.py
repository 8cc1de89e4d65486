"""Forcing: harmonic motions of supports B and A as part of the augmented state.

``P = amp sin(phase)``, ``Q = amp cos(phase)`` with ``P' = w Q``, ``Q' = -w P``: a
rotation block of the phase matrix.  The phases themselves are carried reduced to
[0, 2 pi) beside the state and (P, Q) are set from them at every step start, so the
forcing never drifts, however long the run.
"""

import math

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from .. import layout as L  # noqa: E402

TWO_PI = 2.0 * math.pi


@njit(cache=True)
def forcing_rows(par, M):
    """The rows of (P_B, Q_B, P_A, Q_A, 1) in the phase matrix."""
    for r in (L.PB, L.QB, L.PA, L.QA, L.ONE):
        for i in range(L.DIM):
            M[r, i] = 0.0
    M[L.PB, L.QB] = par[L.P_OM]
    M[L.QB, L.PB] = -par[L.P_OM]
    M[L.PA, L.QA] = par[L.P_OMA]
    M[L.QA, L.PA] = -par[L.P_OMA]


@njit(cache=True)
def advance_phase(theta, comp, w, s):
    """A phase advanced by w s, reduced to [0, 2 pi), and its compensation.

    Compensated (Kahan) summation: a run of 10^5 steps keeps its phase to a few
    ulps instead of a random walk of 10^5 roundings.
    """
    inc = w * s - comp
    th = theta + inc
    comp = (th - theta) - inc
    if th >= TWO_PI:
        th -= TWO_PI  # exact (Sterbenz): th < 2 TWO_PI since w s <= STEP_NORM
    return th, comp


@njit(cache=True)
def set_forcing_state(par, th_b, th_a, y):
    """(P, Q) of both supports from their phases, and the constant 1."""
    a = par[L.P_A]
    aa = par[L.P_AA]
    y[L.PB] = a * math.sin(th_b)
    y[L.QB] = a * math.cos(th_b)
    y[L.PA] = aa * math.sin(th_a)
    y[L.QA] = aa * math.cos(th_a)
    y[L.ONE] = 1.0
