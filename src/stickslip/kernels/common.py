"""Numba helpers shared by the paper's driver (``engine``) and the extended one.

Only the tangent-map bookkeeping that both drivers do the same way lives here:
applying a phase's fundamental matrix, and closing a stroboscopic period (its
tangent map and event counts stored, both restarted).  Neither knows the model.
"""

from .cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit  # noqa: E402


@njit(cache=True)
def advance_tangent(J, sliding, s, m00, m01, m10, m11):
    """``J <- M J`` (in place) for the fundamental matrix M of a phase of length ``s``.

    Sliding: ``M = [[m00, m01], [m10, m11]]`` (the model's propagator).  Sticking:
    ``M = [[1, s], [0, 1]]`` (dv is collapsed at the start of sticking, dx constant).
    """
    if sliding:
        for j in range(2):
            p = J[0, j]
            q = J[1, j]
            J[0, j] = m00 * p + m01 * q
            J[1, j] = m10 * p + m11 * q
    else:
        for j in range(2):
            J[0, j] = J[0, j] + s * J[1, j]


@njit(cache=True)
def close_period(n_st, sliding, jac_buf, J, cnt_buf, cnt):
    """Store the tangent map J and the counts of the period that ends at sample ``n_st``.

    Both restart: J from the identity on the phase's state space (while sticking,
    v is slaved to the support, so only dx survives), the counts from zero.  A
    buffer of length 0 (not requested) is left alone.
    """
    if jac_buf.shape[0] > 0:
        for i in range(2):
            for j in range(2):
                jac_buf[n_st, i, j] = J[i, j]
        J[0, 0] = 1.0
        J[0, 1] = 0.0
        J[1, 0] = 0.0
        J[1, 1] = 1.0 if sliding else 0.0
    if cnt_buf.shape[0] > 0:
        for i in range(3):
            cnt_buf[n_st, i] = cnt[i]
            cnt[i] = 0.0
