"""Compiled Lyapunov exponents of recorded tangent maps (the classifier's inner loop).

One pass per point over its record of one-period Jacobians gives the exponent
of a window of the record: a unit tangent vector is pushed through the maps and
renormalised each step, and the logs of the stretches are averaged.  The
numpy version (a vectorised loop over the record, three windows per analysis)
was a fifth of a map-comparison chunk; this serial kernel does the same
arithmetic in the same order per point.
"""

import math

import numpy as np
from .cache import configure as _configure_cache
from .cache import INNER, OUTER, plain_types

_configure_cache()

from numba import njit  # noqa: E402


@plain_types
@njit(**INNER)
def _window(jac, i, lo, hi, u0, u1):
    """Mean log stretch per map of point i's maps ``jac[i, lo:hi]`` from (u0, u1).

    The first map of a window of two or more is an uncounted warm-up step: it
    puts the vector on the map's range (a period that ends sticking projects
    out dv; that projection is not a stretch).  A vector annihilated by a map
    gives ``-inf``; a NaN map gives NaN.
    """
    if hi - lo > 1:
        w0 = jac[i, lo, 0, 0] * u0 + jac[i, lo, 0, 1] * u1
        w1 = jac[i, lo, 1, 0] * u0 + jac[i, lo, 1, 1] * u1
        norm = math.hypot(w0, w1)
        if norm > 0.0:  # a zero or NaN stretch keeps the start vector
            u0 = w0 / norm
            u1 = w1 / norm
        lo += 1
    total = 0.0
    for j in range(lo, hi):
        w0 = jac[i, j, 0, 0] * u0 + jac[i, j, 0, 1] * u1
        w1 = jac[i, j, 1, 0] * u0 + jac[i, j, 1, 1] * u1
        norm = math.hypot(w0, w1)
        if norm > 0.0:
            total += math.log(norm)
            u0 = w0 / norm
            u1 = w1 / norm
        elif norm == 0.0:
            total += -math.inf  # annihilated: stays -inf (the vector is now zero)
            u0 = w0
            u1 = w1
        else:
            total += math.nan  # NaN map (a failed run)
            u0 = w0
            u1 = w1
    return total / (hi - lo if hi - lo > 1 else 1)  # max(hi - lo, 1), no max overload


@plain_types
@njit(**OUTER)
def exponents(jac, windows, u0, u1):
    """Exponents of ``jac`` (n, N, 2, 2) over each window ``(lo, hi)``; (n, n_windows)."""
    n = jac.shape[0]
    out = np.empty((n, windows.shape[0]))
    for i in range(n):
        for k in range(windows.shape[0]):
            out[i, k] = _window(jac, i, windows[k, 0], windows[k, 1], u0, u1)
    return out
