import math
import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


def f_req(a, Om, x, t, phase0=0.0):
    """Force needed to stick at (t, x): x_B'' + x (dimensionless)."""
    return x - a * Om**2 * np.sin(Om * t + phase0)


def base_velocity(a, Om, t, phase0=0.0):
    return a * Om * np.cos(Om * t + phase0)


@pytest.fixture
def paper():
    """The paper's Sec. 4 cases: a = 10, eta = 1/3."""
    return {"a": 10.0, "eta": 1.0 / 3.0}
