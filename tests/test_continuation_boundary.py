"""Two-parameter continuation of the sliding cycle's end against condition (17)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from stickslip.analysis import maps

from stickslip import simulate
from stickslip.continuation import ContinuationError, continue_boundary
from stickslip.model.params import ParameterError

ETA = 1.0 / 3.0
START = {"x0": 0.7177, "v0": 0.0206}  # near the sliding cycle at (10, 0.6, 1/3)


def _sim_residual(a, Omega, eta, x, v):
    tr = simulate(a, Omega, eta, 2 * math.pi / Omega, x0=float(x), v0=float(v), outputs=(),
                  as_xarray=False)
    fs = tr.final_state
    return max(abs(fs["x"] - x), abs(fs["v"] - v)) / (1.0 + max(abs(x), abs(v)))


def test_curve_in_omega_reproduces_17():
    # located in a at Omega = 0.6, followed down to 0.36: through Omega = 1/2 and
    # through the switch of M = max(1, sup|h|) from 1 (reversal) to sup|h| (graze)
    ds = continue_boundary(10.0, 0.6, ETA, parameter="a", toward=0.1, parameter2="Omega",
                           stop=0.36, **START)
    assert ds.attrs["end_reason"] == "stop reached"
    om = ds.Omega.values
    assert om[0] == 0.6 and om[-1] == 0.36 and ds.sizes["point"] >= 5
    assert np.any(om > 0.5) and np.any(om < 0.45)
    ref = ETA * maps.g(om)
    np.testing.assert_allclose(ds.a.values, ref, rtol=0, atol=1e-8)
    kinds = ds.boundary.values.astype(str)
    np.testing.assert_array_equal(kinds == "graze", maps.M(om) > 1.0)
    assert set(kinds) == {"graze", "reversal"}
    for a, o, x, v in zip(ds.a.values, om, ds.x.values, ds.v.values):
        assert _sim_residual(a, o, ETA, x, v) <= 1e-10


def test_curve_in_eta_reproduces_17():
    # located in Omega at a = 10 (from 0.6 downwards), followed in eta
    ds = continue_boundary(10.0, 0.6, ETA, parameter="Omega", toward=0.3, parameter2="eta",
                           stop=0.8, **START)
    assert ds.attrs["end_reason"] == "stop reached" and ds.sizes["point"] >= 4
    for eta, om in zip(ds.eta.values, ds.Omega.values):
        ref = brentq(lambda o: 10.0 - eta * maps.g(o), 0.3334, 0.45, xtol=1e-15, rtol=1e-15)
        assert abs(om - ref) <= 1e-8
    for eta, om, x, v in zip(ds.eta.values, ds.Omega.values, ds.x.values, ds.v.values):
        assert _sim_residual(10.0, om, eta, x, v) <= 1e-10


def test_no_boundary_is_a_clear_error():
    with pytest.raises(ContinuationError, match="no event-structure boundary"):
        continue_boundary(10.0, 0.6, ETA, parameter="a", toward=5.0, parameter2="Omega",
                          stop=0.5, **START)


@pytest.mark.parametrize("kw, match", [
    ({"parameter2": "a"}, "parameter2 must differ"),
    ({"parameter2": "b"}, "parameter2 must be one of"),
    ({"parameter2": "Omega", "stop": 0.6}, "stop must differ"),
    ({"parameter2": "Omega", "step2": 1.0}, "min_step2 <= step2 <= max_step2"),
    ({"parameter2": "Omega", "max_points": 0}, "max_points"),
    ({"parameter2": "Omega", "kind": "cusp"}, "kind must be one of"),
])
def test_bad_input_named(kw, match):
    args = {"parameter": "a", "toward": 0.1, "stop": 0.5, **START, **kw}
    with pytest.raises(ParameterError, match=match):
        continue_boundary(10.0, 0.6, ETA, **args)
