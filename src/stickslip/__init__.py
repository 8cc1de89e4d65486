"""stickslip: exact event-driven dynamics of a friction-driven stick-slip oscillator.

Reference: R. Barsotti, S. Bennati, G. Migliaccio, *Non-Linear Dynamics of Simple
Elastic Systems Undergoing Friction-Ruled Stick-Slip Motions*, CivilEng 5 (2024)
420-434, doi:10.3390/civileng5020021.

Quick start::

    from stickslip import simulate
    traj = simulate(10.0, 0.6, 1/3, t_end=1000.0)
    traj.events          # structured array: t, x, v, kind, code
"""

__version__ = "0.1.0"
PAPER_DOI = "10.3390/civileng5020021"

from .classify import Classification, classify, classify_batch  # noqa: E402
from .params import ParameterError, PhysicalSystem, Scales  # noqa: E402
from .simulate import (  # noqa: E402
    EVENT_CODES,
    EVENT_KINDS,
    RUN_STATUS,
    EventBudgetExceeded,
    SimulationError,
    Trajectory,
    simulate,
)

__all__ = [
    "__version__",
    "Classification",
    "classify",
    "classify_batch",
    "PAPER_DOI",
    "EVENT_CODES",
    "EVENT_KINDS",
    "RUN_STATUS",
    "EventBudgetExceeded",
    "ParameterError",
    "PhysicalSystem",
    "Scales",
    "SimulationError",
    "Trajectory",
    "simulate",
]
