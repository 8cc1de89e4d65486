"""Random instants of the friction law at rest, and their bounded minimum (tests only).

At one instant, contacts at rest with the Delassus matrix ``W`` (symmetric, positive
definite), free relative accelerations ``a_free`` and bounds ``b`` stick with the forces
that minimise ``1/2 f W f + a_free f`` over the box ``|f_e| <= b_e`` (the modified Coulomb
law's box QP); scipy's bounded minimiser gives that minimum independently of the code.
"""

import numpy as np
from scipy.optimize import minimize


def random_instant(rng, k_max):
    """``(k, W, a_free, b)``: 1 to ``k_max`` contacts, a well-conditioned ``W``."""
    k = int(rng.integers(1, k_max + 1))
    A = rng.normal(size=(k, k))
    W = A @ A.T + 0.1 * np.eye(k)
    a_free = rng.normal(size=k) * 3
    b = rng.uniform(0.2, 2.0, size=k)
    return k, W, a_free, b


def bounded_minimum(W, a_free, b):
    """The box-QP's minimiser by L-BFGS-B (to ~1e-6: compare with that tolerance)."""
    opt = minimize(lambda x: 0.5 * x @ W @ x + a_free @ x, np.zeros(len(b)),
                   jac=lambda x: W @ x + a_free, bounds=list(zip(-b, b)), method="L-BFGS-B",
                   options={"ftol": 1e-15, "gtol": 1e-12})
    return opt.x
