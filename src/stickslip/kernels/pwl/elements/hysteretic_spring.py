"""Element: a bilinear hysteretic spring between the block and support A.

Force ``r = alpha u + (1 - alpha) z`` with ``u = x - x_A`` and the elasto-plastic
part ``z``, ``|z| <= u_y``: ``z' = u'`` while ``ELASTIC``, ``z' = 0`` while
``YIELDING`` (``|z| = u_y`` and ``z u' > 0``; ``rho = sgn z``).  ``alpha = 1`` or
``u_y = inf`` is the paper's linear spring.

Events: elastic, ``u_y - z`` or ``u_y + z`` reaching 0 (yield spring_start; a tangential
touch, where ``u' = 0``, starts no yielding); yielding, ``rho u'`` reaching 0 (yield
end).  At a yield spring_start ``z`` is set to ``rho u_y`` exactly.
"""

import math

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from .. import layout as L  # noqa: E402

YIELD_UP = 0
YIELD_DOWN = 1
YIELD_END = 2


@njit(cache=True)
def spring_force_row(par, f_int):
    """f_int += r = alpha (x - x_A) + (1 - alpha) z."""
    al = par[L.P_ALPHA]
    f_int[L.X] += al
    f_int[L.PA] -= al
    f_int[L.Z] += 1.0 - al


@njit(cache=True)
def plastic_row(par, phase, M):
    """The row z' of the phase matrix: u' = v - x_A' while elastic, 0 while yielding."""
    for i in range(L.DIM):
        M[L.Z, i] = 0.0
    if phase == L.ELASTIC:
        M[L.Z, L.V] = 1.0
        M[L.Z, L.QA] = -par[L.P_OMA]


@njit(cache=True)
def spring_events(par, phase, sign, rows, touch, ids, n):
    """Append this phase's event rows (``g > 0`` allowed); returns the new count."""
    uy = par[L.P_UY]
    if phase == L.ELASTIC:
        if math.isinf(uy):
            return n
        for k in range(2):
            for i in range(L.DIM):
                rows[n + k, i] = 0.0
            touch[n + k] = False
        rows[n, L.ONE] = uy
        rows[n, L.Z] = -1.0  # u_y - z
        rows[n + 1, L.ONE] = uy
        rows[n + 1, L.Z] = 1.0  # u_y + z
        ids[n] = YIELD_UP
        ids[n + 1] = YIELD_DOWN
        return n + 2
    for i in range(L.DIM):
        rows[n, i] = 0.0
    rows[n, L.V] = sign
    rows[n, L.QA] = -sign * par[L.P_OMA]  # rho u'
    # yielding needs rho u' > 0: u' = 0 (a touch, or a block stuck with its anchor at
    # rest) ends it; were it a touch, z' = u' turns outward again and yields anew
    touch[n] = True
    ids[n] = YIELD_END
    return n + 1


@njit(cache=True)
def spring_transition(par, which, y, block_free):
    """(phase, sign, event code) after event ``which``; z set on the yield surface.

    At a yield end of a free (sliding) block, ``u' = 0`` is made exact (``v = x_A'``),
    as a slide end makes ``v_rel = 0`` exact; a stuck block's ``v`` is its support's.
    """
    if which == YIELD_UP:
        y[L.Z] = par[L.P_UY]
        return L.YIELDING, 1.0, L.EV_YIELD_START
    if which == YIELD_DOWN:
        y[L.Z] = -par[L.P_UY]
        return L.YIELDING, -1.0, L.EV_YIELD_START
    if block_free:
        y[L.V] = par[L.P_OMA] * y[L.QA]
    return L.ELASTIC, 0.0, L.EV_YIELD_END


@njit(cache=True)
def spring_start(par, y):
    """Yielding at tau = 0 iff |z0| = u_y and z0 u'(0) > 0, else elastic."""
    du = y[L.V] - par[L.P_OMA] * y[L.QA]
    if abs(y[L.Z]) == par[L.P_UY] and y[L.Z] * du > 0.0:
        return L.YIELDING, (1.0 if y[L.Z] > 0.0 else -1.0)
    return L.ELASTIC, 0.0
