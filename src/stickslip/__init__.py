"""stickslip: exact event-driven dynamics of a friction-driven stick-slip oscillator.

Reference: R. Barsotti, S. Bennati, G. Migliaccio, *Non-Linear Dynamics of Simple
Elastic Systems Undergoing Friction-Ruled Stick-Slip Motions*, CivilEng 5 (2024)
420-434, doi:10.3390/civileng5020021.

Quick start::

    from stickslip import simulate
    traj = simulate(10.0, 0.6, 1/3, t_end=1000.0)
    traj.events          # structured array: t, x, v, kind, code

Names are imported lazily, so tools that only read or plot datasets (the
plot rules, ``stickslip verify``) never load numba.
"""

__version__ = "0.1.0"
PAPER_DOI = "10.3390/civileng5020021"

_LAZY = {
    "simulate": "trajectory", "Trajectory": "trajectory", "EVENT_KINDS": "trajectory",
    "EVENT_CODES": "trajectory", "RUN_STATUS": "trajectory",
    "EventBudgetExceeded": "trajectory", "SimulationError": "trajectory",
    "classify": "classification", "classify_batch": "classification",
    "Classification": "classification", "classify_dataset": "relabel",
    "attractors": "basins", "count_attractors": "basins", "attractor_count_map": "basins",
    "overlap_comparison": "basins",
    "continue_orbit": "continuation", "continue_boundary": "continuation",
    "ParameterError": "params", "PhysicalSystem": "params", "Scales": "params",
    "System": "system",
    "read_record": "records", "isolator_response": "records",
}

__all__ = ["__version__", "PAPER_DOI", *sorted(_LAZY)]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        obj = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = obj
        return obj
    raise AttributeError(f"module 'stickslip' has no attribute {name!r}")


def __dir__():
    return __all__
