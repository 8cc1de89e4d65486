"""Continuation of periodic orbits and of their bifurcation boundaries (issue 26).

* :func:`continue_orbit` -- pseudo-arclength continuation of a fixed point of the
  p-fold stroboscopic map (forcing phase 0) in one parameter, with folds,
  period doublings, Neimark-Sacker points and event-structure boundaries
  (grazing, reversal <-> stick) located on the way;
* :func:`continue_boundary` -- a located event-structure boundary continued in a
  second parameter;
* :func:`continue_doubled` -- the branch switch at a located period doubling: the
  doubled orbit, continued.

With a yielding (bilinear hysteretic) spring, :func:`continue_orbit` follows the orbit
on the section of (x, v, z), in ``alpha`` or ``u_y`` among others, and locates the yield
graze (:mod:`stickslip.continuation.hysteretic_orbit`).

Method, limits and cost: ``docs/continuation.md``.
"""

from .boundary import continue_boundary
from .branch import BIFURCATIONS, ContinuationError, continue_orbit
from .switch import continue_doubled

__all__ = ["continue_orbit", "continue_boundary", "continue_doubled", "BIFURCATIONS",
           "ContinuationError"]
