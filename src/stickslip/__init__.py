"""stickslip: exact event-driven dynamics of a friction-driven stick-slip oscillator.

Reference: R. Barsotti, S. Bennati, G. Migliaccio, *Non-Linear Dynamics of Simple
Elastic Systems Undergoing Friction-Ruled Stick-Slip Motions*, CivilEng 5 (2024)
420-434, doi:10.3390/civileng5020021.

Quick start::

    from stickslip import simulate
    traj = simulate(10.0, 0.6, 1/3, t_end=1000.0)
    traj.events          # structured array: t, x, v, kind, code

The package is layered, each folder importing only those above it in this list:
``model`` (system, parameters, CF metadata, NetCDF I/O) -> ``kernels`` (numba) ->
``solve`` (simulate, sweep, stroboscopic map) and ``records`` (recorded ground motion) ->
``analysis`` (classify, attractors, relabel) and ``continuation`` -> ``paper`` (maps,
scenes, claims, figures) and ``peers`` (baselines, simulators, trade study) ->
``workflow`` (scene registry, pipeline) -> ``cli``.

Names are imported lazily, so tools that only read or plot datasets (the
plot rules, ``stickslip verify``) never load numba.
"""

__version__ = "0.1.0"
PAPER_DOI = "10.3390/civileng5020021"

_LAZY = {
    "simulate": "solve.trajectory", "Trajectory": "solve.trajectory",
    "EVENT_KINDS": "solve.trajectory", "EVENT_CODES": "solve.trajectory",
    "RUN_STATUS": "solve.trajectory", "EventBudgetExceeded": "solve.trajectory",
    "SimulationError": "solve.trajectory",
    "classify": "analysis.classification", "classify_batch": "analysis.classification",
    "Classification": "analysis.classification", "classify_dataset": "analysis.relabel",
    "attractors": "analysis.basins", "count_attractors": "analysis.basins",
    "attractor_count_map": "analysis.basins", "overlap_comparison": "analysis.basins",
    "continue_orbit": "continuation", "continue_boundary": "continuation",
    "ParameterError": "model.params", "PhysicalSystem": "model.params",
    "Scales": "model.params", "System": "model.system",
    "read_record": "records", "isolator_response": "records",
    "isolator_spectrum": "records.spectrum",
    "Building": "model.building", "building_response": "records.building_response",
    "HarmonicBuilding": "solve.building_harmonic",
}

from stickslip import _compat  # noqa: E402  (the flat layout's module names stay importable)

_compat.install()

__all__ = ["__version__", "PAPER_DOI", *sorted(_LAZY)]

__getattr__, __dir__ = _compat.lazy_exports(__name__, _LAZY)
