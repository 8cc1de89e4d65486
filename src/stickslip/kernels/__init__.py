"""Layer 2, the kernels: numba-compiled phase solutions, event drivers and record analysis.

``engine``/``phases`` hold the paper's model (closed forms), ``damped_engine``/
``damped_phases`` the dashpot and moving spring support of eq. (1); ``cache`` configures
numba's on-disk cache before any of them compiles.  Imports only :mod:`stickslip.model`.
"""
