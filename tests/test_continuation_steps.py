"""Step control of the continuation: the steps stay within their documented limits.

``continue_orbit`` takes pseudo-arclength steps ``h <= max_step`` along the unit
tangent in (x, v, parameter), and a corrected point lies within ``h`` of its
predictor, so consecutive points of a branch are at most ``2 max_step`` apart;
``continue_boundary`` steps ``parameter2`` by at most ``max_step2``.  Both are
checked on the sliding cycle at (a, Omega, eta) = (10, 0.6, 1/3), whose branch in
Omega ends at condition (17) (``a = eta g(Omega)``, solved here with brentq), so a
step that skipped the boundary would be seen too.
"""

import numpy as np
from scipy.optimize import brentq

from stickslip.analysis import maps
from stickslip.continuation import continue_boundary, continue_orbit

ETA = 1.0 / 3.0
START = {"x0": 0.7177, "v0": 0.0206}  # near the sliding cycle at (10, 0.6, 1/3)


def test_branch_steps_stay_within_max_step_and_end_at_17():
    max_step = 0.02
    ds = continue_orbit(10.0, 0.6, ETA, parameter="Omega", stop=0.3, step=0.01,
                        max_step=max_step)
    u = np.stack([ds.x.values, ds.v.values, ds.Omega.values], axis=-1)
    gaps = np.linalg.norm(np.diff(u, axis=0), axis=1)
    assert gaps.max() <= 2 * max_step * (1 + 1e-12)
    # easy steps grow: the branch is not walked at the initial step all the way
    assert gaps.max() > 0.01 * 2
    ref = brentq(lambda om: 10.0 - ETA * maps.g(om), 0.34, 0.36, xtol=1e-15, rtol=1e-15)
    assert abs(float(ds.Omega[-1]) - ref) <= 1e-8


def test_boundary_curve_steps_stay_within_max_step2():
    max_step2 = 0.03
    ds = continue_boundary(10.0, 0.6, ETA, parameter="a", toward=0.1, parameter2="Omega",
                           stop=0.4, step2=0.01, max_step2=max_step2, **START)
    assert ds.attrs["end_reason"] == "stop reached"
    om = ds.Omega.values
    assert om[0] == 0.6 and om[-1] == 0.4
    steps = np.abs(np.diff(om))
    assert steps.max() <= max_step2 * (1 + 1e-12)
    assert steps.max() > 0.01 * 1.5 * (1 - 1e-12)  # easy points lengthen the step
    np.testing.assert_allclose(ds.a.values, ETA * maps.g(om), rtol=0, atol=1e-8)
