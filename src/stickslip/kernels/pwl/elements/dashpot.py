"""Element: a linear dashpot between the block and support A, force 2 zeta (x' - x_A')."""

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from .. import layout as L  # noqa: E402


@njit(cache=True)
def dashpot_force_row(par, f_int):
    """f_int += 2 zeta (v - x_A')  (x_A' = Omega_A Q_A)."""
    c = 2.0 * par[L.P_ZETA]
    f_int[L.V] += c
    f_int[L.QA] -= c * par[L.P_OMA]
