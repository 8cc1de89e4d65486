"""The extended model of the paper's equation (1): a dashpot and a moving spring support.

Dimensionless (``docs/physics.md``, "Beyond the paper")::

    x'' + 2 zeta (x' - x_A') + (x - x_A) = f,   x_A = a_A sin(Omega_A tau + phi_A),

with the base ``x_B = a sin(Omega tau + phase0)`` and the modified Coulomb law
unchanged.  The model is first-class: :class:`stickslip.System` describes it,
:func:`stickslip.simulate`, :func:`stickslip.solve.sweep.run_sweep`,
:func:`stickslip.classify` and :func:`stickslip.attractors` run it (the engine
picks its kernel, ``_damped_engine``, from the system).  This module keeps the
names that used to live here, for old imports.
"""

from __future__ import annotations

from stickslip.solve.sweep import run_sweep_extended  # noqa: F401 (kept for old imports)
from stickslip.solve.trajectory import (  # noqa: F401 (kept for old imports)
    extended_attrs, simulate_extended)

__all__ = ["simulate_extended", "run_sweep_extended", "classify_extended",
           "classify_batch_extended", "extended_attrs"]


def _deprecated(name, target):
    import warnings

    warnings.warn(f"stickslip.damped.{name} is deprecated: stickslip.{target} settles the "
                  f"extended model itself (pass zeta, a_A, Omega_A, phi_A or a System)",
                  DeprecationWarning, stacklevel=3)


def classify_extended(a, Omega, eta, **kw):
    """Deprecated alias of :func:`stickslip.classify` (which settles the extended model).

    Keywords given as None take :func:`stickslip.classify`'s defaults.
    """
    from stickslip.analysis.classification import classify

    _deprecated("classify_extended", "classify")
    return classify(a, Omega, eta, **{k: v for k, v in kw.items() if v is not None})


def classify_batch_extended(a, Omega, eta, **kw):
    """Deprecated alias of :func:`stickslip.classify_batch`.

    Keywords given as None take :func:`stickslip.classify_batch`'s defaults.
    """
    from stickslip.analysis.classification import classify_batch

    _deprecated("classify_batch_extended", "classify_batch")
    return classify_batch(a, Omega, eta, **{k: v for k, v in kw.items() if v is not None})
