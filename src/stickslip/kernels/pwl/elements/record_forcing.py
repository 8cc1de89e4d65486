"""Forcing: a recorded ground acceleration, linear between samples, on the block.

In coordinates relative to the ground (the isolator: spring, dashpot and friction
surface all on the ground) the ground's motion enters as the inertia force ``-A(tau)``
on the block, ``A = a_g / (mu_s g)``.  On sample interval ``k`` the state carries
``G0 = A`` and its slope ``G1``: ``G0' = G1``, ``G1' = 0``, a nilpotent block of the
phase matrix.  At each sample (a breakpoint of the forcing) both are reset from the
samples, so the forcing never drifts; after the last sample (a zero appended) the
ground is at rest.
"""

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from .. import layout as L  # noqa: E402


@njit(cache=True)
def record_force_row(par, f_int):
    """f_int += A: the ground's inertia force -A on the block, as part of F_int."""
    if par[L.P_REC] != 0.0:
        f_int[L.G0] += 1.0


@njit(cache=True)
def record_rows(M):
    """The rows of (G0, G1) in the phase matrix: G0' = G1, G1' = 0."""
    for i in range(L.DIM):
        M[L.G0, i] = 0.0
        M[L.G1, i] = 0.0
    M[L.G0, L.G1] = 1.0


@njit(cache=True)
def set_record_piece(acc, k, h, y):
    """(G0, G1) at the start of sample interval k; zero once past the record."""
    if k + 1 < acc.shape[0]:
        y[L.G0] = acc[k]
        y[L.G1] = (acc[k + 1] - acc[k]) / h
    else:
        y[L.G0] = 0.0
        y[L.G1] = 0.0
