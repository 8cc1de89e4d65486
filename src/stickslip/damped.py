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
from stickslip.model.system import System
from stickslip.solve.trajectory import extended_attrs  # noqa: F401 (kept for old imports)

__all__ = ["simulate_extended", "run_sweep_extended", "classify_extended",
           "classify_batch_extended", "extended_attrs"]


def simulate_extended(a, Omega, eta, t_end, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0,
                      as_xarray=True, **run):
    """:func:`stickslip.simulate` through the extended kernel, whatever the parameters.

    At ``zeta = a_A = 0`` :func:`stickslip.simulate` runs the paper's closed forms;
    this runs the extended kernel there too (a check of one against the other).
    Keywords as :func:`stickslip.simulate`; given as None they take its defaults.

    Raises
    ------
    ParameterError, EventBudgetExceeded, SimulationError
        As :func:`stickslip.simulate`.
    """
    import inspect

    from stickslip.solve import trajectory as tj

    system = System(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A)
    defaults = {k: p.default for k, p in inspect.signature(tj.simulate).parameters.items()
                if p.kind is p.KEYWORD_ONLY}
    unknown = set(run) - set(defaults)
    if unknown:
        raise TypeError(f"simulate_extended() got unexpected keywords {sorted(unknown)}")
    opts = {k: defaults[k] if run.get(k) is None else run[k]
            for k in ("transient", "phase0", "start_sliding", "x0", "v0", "root_tol",
                      "max_events", "max_stored_events", "dt", "sample_times",
                      "strobe_phase", "outputs")}
    if run.get("start_sliding") is None:
        opts["start_sliding"] = None
    req = tj._run_request(system.Omega, t_end, **opts)
    return tj._simulate(system, req, tj._run_extended, as_xarray)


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
