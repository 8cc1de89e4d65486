"""CF metadata of the model's parameters and of categorical variables (one place for both).

Every dataset builder -- solver, classifier, scenes, workflow -- takes the
``long_name``/``units`` of a parameter and the CF flag attributes of a category
from here; it imports nothing of the package, so any layer may use it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PARAM_ATTRS", "MODEL_ATTRS", "BOOL_FLAGS", "flag_attrs"]

PARAM_ATTRS = {
    "a": {"long_name": "dimensionless base amplitude A/x_s", "units": "1"},
    "Omega": {"long_name": "frequency ratio omega_b/omega", "units": "1"},
    "eta": {"long_name": "kinetic/static friction ratio F_k/F_s", "units": "1"},
}

#: The extended model's parameters (dashpot, moving spring support).
MODEL_ATTRS = {
    "zeta": {"long_name": "damping ratio c/(2 sqrt(k m))", "units": "1"},
    "a_A": {"long_name": "spring support amplitude A_A/x_s", "units": "1"},
    "Omega_A": {"long_name": "spring support frequency ratio omega_A/omega", "units": "1"},
    "phi_A": {"long_name": "spring support phase at tau = 0", "units": "rad"},
}

BOOL_FLAGS = {0: "false", 1: "true"}


def flag_attrs(mapping, long_name):
    """CF attributes of a categorical variable from ``{code: meaning}``."""
    codes = sorted(mapping)
    return {"long_name": long_name, "flag_values": np.array(codes, dtype=np.int8),
            "flag_meanings": " ".join(mapping[c] for c in codes)}
