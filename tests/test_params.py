"""Physical units <-> dimensionless parameters, with validation."""

import math

import numpy as np
import pytest

from stickslip import ParameterError, PhysicalSystem, simulate
from stickslip.model.params import validate_extended, validate_model, validate_phase


def test_dimensionless_groups_and_scales():
    sys_ = PhysicalSystem(m=2.0, k=800.0, F_s=40.0, F_k=10.0, A=0.25, omega_b=12.0)
    a, Om, eta = sys_.dimensionless()
    omega = math.sqrt(800.0 / 2.0)  # 20 rad/s
    x_s = 40.0 / 800.0  # 0.05 m
    assert a == pytest.approx(0.25 / x_s) and Om == pytest.approx(12.0 / omega)
    assert eta == pytest.approx(0.25)
    sc = sys_.scales
    assert sc.omega == pytest.approx(omega) and sc.length == pytest.approx(x_s)
    assert sc.velocity == pytest.approx(omega * x_s) and sc.time == pytest.approx(1 / omega)


def test_scales_give_back_si_motion():
    """A sticking block moves with the support: x = A sin(omega_b t) + C in SI units."""
    sys_ = PhysicalSystem(m=1.0, k=100.0, F_s=50.0, F_k=20.0, A=0.1, omega_b=9.9)
    a, Om, eta = sys_.dimensionless()  # a = 0.2, Om = 0.99: endless sticking
    sc = sys_.scales
    tr = simulate(a, Om, eta, 100.0, x0=0.0, v0=a * Om, dt=1.0)
    t_si = tr.dense.t.values * sc.time
    x_si = tr.dense.x.values * sc.length
    assert tr.stuck_forever
    assert np.max(np.abs(x_si - 0.1 * np.sin(9.9 * t_si))) < 1e-12


@pytest.mark.parametrize("kw,name", [
    (dict(m=0.0), "m"), (dict(k=-1.0), "k"), (dict(F_s=0.0), "F_s"), (dict(A=-0.1), "A"),
    (dict(omega_b=0.0), "omega_b"), (dict(F_k=50.0), "F_k"), (dict(m=float("nan")), "m"),
])
def test_physical_validation_names_the_parameter(kw, name):
    args = dict(m=1.0, k=100.0, F_s=10.0, F_k=5.0, A=0.1, omega_b=5.0)
    args.update(kw)
    with pytest.raises(ParameterError, match=name):
        PhysicalSystem(**args)


@pytest.mark.parametrize("name,values", [
    ("a", [-1e-300, -0.0, 0.0, 5e-324, 1, 3, float("nan"), float("inf"), -float("inf")]),
    ("Omega", [-1.0, -0.0, 0.0, 5e-324, 0.5, 2, float("nan"), float("inf")]),
    ("eta", [-1e-17, -0.0, 0, 0.5, 1, 1.0, 1.0 + 2.3e-16, 2, float("nan")]),
])
def test_scalar_fast_path_refuses_exactly_what_the_array_path_refuses(name, values):
    """Python floats/ints take a shortcut past the array reductions: same verdicts."""
    base = {"a": 1.0, "Omega": 0.5, "eta": 0.5}

    def verdict(value):
        args = dict(base, **{name: value})
        try:
            validate_model(args["a"], args["Omega"], args["eta"])
        except ParameterError as exc:
            return str(exc).split(" ")[0]
        return "ok"

    for v in values:
        assert verdict(v) == verdict(np.array([v])), v
    for v in (-1.0, float("nan")):
        assert verdict(v) == name
    assert validate_phase("phase0", 0.0) == 0.0
    for bad in (-1e-300, 2 * math.pi, float("nan"), 7):
        with pytest.raises(ParameterError, match="phase0"):
            validate_phase("phase0", bad)


class _NoRepr(np.ndarray):
    """An array whose repr fails: a check that formats its message eagerly breaks."""

    def __repr__(self):
        raise AssertionError("repr of a valid parameter array was built")


def test_valid_arrays_are_checked_without_formatting_their_message():
    # a sweep chunk validates ~100 batches; each eager repr cost ~0.4 ms
    arr = np.linspace(0.1, 1.0, 50).view(_NoRepr)
    validate_model(arr, arr, arr)
    validate_extended(arr, arr, arr + 2.0, arr)
    with pytest.raises(ParameterError, match=r"a \(dimensionless.*got array\(\[-1"):
        validate_model(np.array([-1.0, 2.0]), 1.0, 0.5)
