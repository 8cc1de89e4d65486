"""The engine's one-mass run and its section Jacobians with the GIL released.

The engine's kernels (``kernels/pwl/loop.py``, ``kernels/pwl/tangent.py``) hold
Python's global interpreter lock while they run, so several Python threads that
call them take turns.  These two kernels are the same calls compiled with
``nogil``: :func:`stickslip.solve.pwl_tangent.run_sections` runs through them, so
threads that settle different points (the yielding spring's
:func:`stickslip.classify_batch`) run the engine at the same time.  They only pass
their arguments on: the results are those of the engine's own kernels, bit for bit.
"""

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from stickslip.kernels.pwl import loop, tangent  # noqa: E402

__all__ = ["run_one_mass_released", "section_jacobians_released"]


@njit(cache=True, nogil=True)
def run_one_mass_released(par, y0, phases, start_sliding, t_end, root_tol, max_events,
                          ev_buf, strobe_t, strobe_buf, final):
    """:func:`loop.run_one_mass` of a section run (no dense output, no record), GIL free.

    ``y0`` is ``(x0, v0, z0)``, ``phases`` the forcing phases ``(B, A)`` at tau = 0;
    every event is stored (``t_rec = 0``).  Returns the loop's
    ``(status, n_events, ev_buf, n_dense, n_strobe)``.
    """
    return loop.run_one_mass(par, y0[0], y0[1], y0[2], phases[0], phases[1], start_sliding,
                             t_end, 0.0, root_tol, max_events, ev_buf, np.empty(0),
                             np.zeros((0, loop.N_DENSE_COLS)), strobe_t, strobe_buf, final,
                             np.zeros(0), 1.0, np.zeros(loop.N_OBS))


@njit(cache=True, nogil=True)
def section_jacobians_released(par, phases, ph0, sg0, ev, n_ev, strobe_t, jac):
    """:func:`tangent.section_jacobians` with the GIL released (the same arguments, the
    forcing phases as ``(B, A)``)."""
    return tangent.section_jacobians(par, phases[0], phases[1], ph0, sg0, ev, n_ev,
                                     strobe_t, jac)
