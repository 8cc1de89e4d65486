"""Layer 4, analysis: settled classification with Lyapunov exponents and Newton-located
orbits (:mod:`.classification`), attractors and basins (:mod:`.basins`), relabelling of
stored datasets (:mod:`.relabel`).  Continuation lives in :mod:`stickslip.continuation`.
"""
