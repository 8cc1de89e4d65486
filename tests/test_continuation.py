"""Continuation of periodic orbits (stickslip.continuation), against independent truths.

Truths: condition (17) (``a = eta g(Omega)`` solved with a scalar root-finder on
``maps.g``), the closed-form monodromy of the symmetric sliding cycle
((diag(1, r) R(P))^2, derived in docs/physics.md and re-derived here), and
simulation residuals of every branch point from ``stickslip.simulate``.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from stickslip.analysis import maps

from stickslip import simulate
from stickslip.continuation import BIFURCATIONS, continue_orbit
from stickslip.model.params import ParameterError

ETA = 1.0 / 3.0
FLAG = {v: k for k, v in BIFURCATIONS.items()}


def _sim_residual(a, Omega, eta, x, v, p=1):
    """Scaled residual of P^p from a fresh simulate() run."""
    tr = simulate(a, Omega, eta, p * 2 * math.pi / Omega, x0=float(x), v0=float(v),
                  outputs=(), as_xarray=False)
    fs = tr.final_state
    return max(abs(fs["x"] - x), abs(fs["v"] - v)) / (1.0 + max(abs(x), abs(v)))


def _cycle_multipliers(a, Omega, eta):
    """Closed form: over one period two half-period slides R(P), P = pi/Omega, and two
    reversals with saltation diag(1, r), r = (|F| - eta)/(|F| + eta), |F| = a Omega^2 |sin phi|,
    cos phi = -eta tan(pi/(2 Omega)) / (a Omega)."""
    T = math.tan(math.pi / (2 * Omega))
    F = a * Omega**2 * math.sqrt(1.0 - (eta * T / (a * Omega)) ** 2)
    r = (F - eta) / (F + eta)
    P = math.pi / Omega
    R = np.array([[math.cos(P), math.sin(P)], [-math.sin(P), math.cos(P)]])
    H = np.diag([1.0, r]) @ R
    return np.sort(np.abs(np.linalg.eigvals(H @ H)))


def _end_reference(a=None, Omega=None, eta=ETA, bracket=None):
    """(17)'s boundary a = eta g(Omega), solved for the free one of a, Omega."""
    if Omega is None:
        return brentq(lambda om: a - eta * maps.g(om), *bracket, xtol=1e-15, rtol=1e-15)
    return brentq(lambda aa: aa - eta * maps.g(Omega), *bracket, xtol=1e-15, rtol=1e-15)


@pytest.fixture(scope="module")
def omega_branch():
    return continue_orbit(10.0, 0.6, ETA, parameter="Omega", stop=0.3)


def test_sliding_cycle_in_omega_ends_at_17(omega_branch):
    ds = omega_branch
    ref = _end_reference(a=10.0, bracket=(0.34, 0.36))
    last = ds.isel(step=-1)
    assert int(last.bifurcation) == FLAG["grazing"]
    assert str(last.event_boundary.values) == "graze"  # a sliding phase touches v_rel = 0
    assert abs(float(last.Omega) - ref) <= 1e-8
    # the orbit really is the two-reversal sliding cycle all the way
    assert set(ds.signature.values) == {"RR"}
    assert np.all(np.diff(ds.Omega.values) < 0)


def test_every_branch_point_is_an_orbit(omega_branch):
    ds = omega_branch
    res = [_sim_residual(10.0, om, ETA, x, v) for om, x, v in
           zip(ds.Omega.values, ds.x.values, ds.v.values)]
    assert max(res) <= 1e-10
    assert float(ds.residual.max()) <= 1e-10


def test_multipliers_match_closed_form(omega_branch):
    ds = omega_branch
    for i in np.linspace(0, ds.sizes["step"] - 2, 6).astype(int):
        d = ds.isel(step=i)
        mu = np.abs(d.multiplier_real.values + 1j * d.multiplier_imag.values)
        ref = _cycle_multipliers(10.0, float(d.Omega), ETA)
        np.testing.assert_allclose(np.sort(mu), ref, atol=1e-8)
        assert bool(d.stable) == (ref.max() < 1.0)


def test_neutral_point_at_one_half(omega_branch):
    ds = omega_branch
    neu = ds.where(ds.bifurcation == FLAG["neutral"], drop=True)
    assert neu.sizes["step"] == 1
    om = float(neu.Omega[0])
    assert abs(om - 0.5) <= 1e-7
    assert abs(float(neu.max_multiplier[0]) - 1.0) <= 1e-9
    # what it is: at Omega = 1/2 a one-parameter family of shifted cycles crosses the
    # branch -- states moved along the multiplier-1 eigenvector are fixed points too
    # (M - I is singular there: least-squares Newton steps onto the family)
    from stickslip.continuation.orbit import Model

    mdl = Model({"a": 10.0, "Omega": 0.5, "eta": ETA}, "Omega", 1)
    y = np.array([float(neu.x[0]), float(neu.v[0])])
    for _ in range(8):
        ev = mdl.evaluate(y, 0.5)
        y = y + np.linalg.lstsq(ev.monodromy - np.eye(2), -ev.residual, rcond=1e-10)[0]
    assert _sim_residual(10.0, 0.5, ETA, *y) <= 1e-12
    w, V = np.linalg.eig(ev.monodromy)
    e = np.real(V[:, np.argmin(abs(w - 1.0))])
    for s in (-0.05, 0.05):
        assert _sim_residual(10.0, 0.5, ETA, *(y + s * e)) <= 1e-10
    # ... and nowhere else on the branch does a multiplier reach 1
    other = ds.where(ds.bifurcation != FLAG["neutral"], drop=True)
    assert float(other.max_multiplier.max()) < 1.0


@pytest.mark.parametrize("Omega, kind", [(0.6, "reversal"), (0.4, "graze")])
def test_sliding_cycle_in_a_ends_at_17(Omega, kind):
    ds = continue_orbit(10.0, Omega, ETA, parameter="a", stop=0.1)
    ref = _end_reference(Omega=Omega, bracket=(0.01, 10.0))
    last = ds.isel(step=-1)
    assert int(last.bifurcation) == FLAG["grazing"]
    # M = max(1, sup|h|): at 0.6 the supremum is 1 (the reversal turns into a stick
    # start), at 0.4 it exceeds 1 (a sliding phase grazes v_rel = 0 inside)
    assert (float(maps.M(Omega)) > 1.0) == (kind == "graze")
    assert str(last.event_boundary.values) == kind
    assert abs(float(last.a) - ref) <= 1e-8
    res = [_sim_residual(a, Omega, ETA, x, v) for a, x, v in
           zip(ds.a.values, ds.x.values, ds.v.values)]
    assert max(res) <= 1e-10


def test_stop_value_reached_exactly(tmp_path):
    ds = continue_orbit(10.0, 0.6, ETA, parameter="eta", stop=0.5, x0=0.7177, v0=0.0206)
    ds.to_netcdf(tmp_path / "branch.nc")  # CF NetCDF round trip, strings included
    import xarray as xr

    with xr.open_dataset(tmp_path / "branch.nc") as back:
        assert list(back.signature.values) == list(ds.signature.values)
        assert back.bifurcation.attrs["flag_meanings"] == ds.bifurcation.attrs["flag_meanings"]
        assert back.eta.attrs["long_name"] and back.x.attrs["units"] == "1"
    assert float(ds.eta[-1]) == 0.5
    assert int(ds.bifurcation[-1]) == FLAG["end"]
    assert ds.attrs["end_reason"] == "stop reached"
    for eta, x, v in zip(ds.eta.values, ds.x.values, ds.v.values):
        assert _sim_residual(10.0, 0.6, eta, x, v) <= 1e-10
    assert ds.bifurcation.attrs["flag_meanings"].split()[:7] == [
        "none", "fold", "period_doubling", "neimark_sacker", "grazing", "signature_change",
        "end"]


@pytest.mark.parametrize("kw, match", [
    ({"parameter": "b", "stop": 1.0}, "parameter must be one of"),
    ({"parameter": "Omega", "stop": -0.1}, "stop .*Omega"),
    ({"parameter": "eta", "stop": 1.5}, r"stop .*\[0, 1\]"),
    ({"parameter": "a", "stop": 10.0}, "stop must differ"),
    ({"parameter": "a", "stop": 5.0, "x0": 0.1}, "x0 and v0"),
    ({"parameter": "a", "stop": 5.0, "x0": 0.1, "v0": 0.0, "period": 0}, "period"),
    ({"parameter": "a", "stop": 5.0, "step": -1.0}, "step"),
    ({"parameter": "a", "stop": 5.0, "max_steps": 0}, "max_steps"),
    ({"parameter": "a", "stop": 5.0, "zeta": -0.1}, "zeta"),
    ({"parameter": "a", "stop": 5.0, "mu": 1.0}, "unknown model keyword"),
])
def test_bad_input_named(kw, match):
    with pytest.raises(ParameterError, match=match):
        continue_orbit(10.0, 0.6, ETA, **kw)


def test_bad_model_point_named():
    with pytest.raises(ParameterError, match="Omega"):
        continue_orbit(10.0, 0.0, ETA, parameter="a", stop=5.0)


def test_max_steps_bound_gives_clear_end():
    ds = continue_orbit(10.0, 0.6, ETA, parameter="Omega", stop=0.3, x0=0.7177, v0=0.0206,
                        max_steps=3)
    assert ds.attrs["end_reason"] == "max_steps=3 reached"
    assert int(ds.bifurcation[-1]) == FLAG["end"]


def test_no_periodic_start_is_a_clear_error():
    from stickslip.continuation import ContinuationError

    # classify settles a chaotic response at (10, 0.118, 1/3): nothing to continue
    with pytest.raises(ContinuationError, match="no periodic response"):
        continue_orbit(10.0, 0.118, ETA, parameter="Omega", stop=0.12)


def test_eta_up_to_its_bound_one_sided_difference():
    # eta = 1 is the end of its range: the parameter difference turns one-sided there
    ds = continue_orbit(10.0, 0.6, ETA, parameter="eta", stop=1.0, x0=0.7177, v0=0.0206)
    assert float(ds.eta[-1]) == 1.0 and ds.attrs["end_reason"] == "stop reached"
    assert maps.sliding_possible(10.0, 0.6, 1.0)  # (17) holds all the way
    assert set(ds.signature.values) == {"RR"}
    for eta, x, v in zip(ds.eta.values, ds.x.values, ds.v.values):
        assert _sim_residual(10.0, 0.6, eta, x, v) <= 1e-10


def test_period_two_orbit_branch():
    # a period-2 stick-slip orbit (3 stick phases in 2 forcing periods) at a = 12.963
    a, om = 12.963, 0.119069
    tr = simulate(a, om, ETA, 3000 * 2 * math.pi / om, strobe_phase=0.0,
                  transient=2990 * 2 * math.pi / om, as_xarray=False)
    x, v = tr.strobe["x"], tr.strobe["v"]
    assert abs(x[-1] - x[-3]) < 1e-9 and abs(x[-1] - x[-2]) > 1e-3  # settled on period 2
    ds = continue_orbit(a, om, ETA, parameter="Omega", stop=0.1205, period=2, step=0.001,
                        max_step=0.005, x0=float(x[-1]), v0=float(v[-1]))
    assert np.all(ds.period.values == 2)
    for o, xi, vi in zip(ds.Omega.values, ds.x.values, ds.v.values):
        assert _sim_residual(a, o, ETA, xi, vi, p=2) <= 1e-10
        assert _sim_residual(a, o, ETA, xi, vi, p=1) > 1e-3  # not a period-1 orbit
    assert all(s.count("S") == 3 for s in ds.signature.values)


def test_system_value_accepted():
    from stickslip import System

    ds = continue_orbit(System(10.0, 0.6, ETA), parameter="a", stop=5.0, x0=0.7177, v0=0.0206)
    ref = continue_orbit(10.0, 0.6, ETA, parameter="a", stop=5.0, x0=0.7177, v0=0.0206)
    np.testing.assert_array_equal(ds.x.values, ref.x.values)
    with pytest.raises(ParameterError, match="either a System or the model parameters"):
        continue_orbit(System(10.0, 0.6, ETA), 0.6, ETA, parameter="a", stop=5.0)
    with pytest.raises(ParameterError, match="Omega and eta are required"):
        continue_orbit(10.0, parameter="a", stop=5.0)
    with pytest.raises(ParameterError, match="Omega_A must equal Omega"):
        continue_orbit(System(10.0, 0.6, ETA, a_A=0.5, Omega_A=1.2), parameter="a", stop=5.0)


def test_classical_coulomb_sliding_cycle_continues_past_its_grazing_as_stick_slip():
    # at eta = 1 a sliding phase grazing v_rel = 0 may start to stick (|f_req| <= 1 = eta):
    # the orbit persists with a new signature, two stick phases per period
    from stickslip import classify

    ds = continue_orbit(10.0, 0.6, 1.0, parameter="Omega", stop=0.36)
    assert float(ds.Omega[-1]) == 0.36 and "stop" in ds.attrs["end_reason"]
    k = int(np.nonzero(ds.bifurcation.values == FLAG["grazing"])[0][0])
    ref = _end_reference(a=10.0, eta=1.0, bracket=(0.37, 0.40))
    assert abs(float(ds.Omega[k]) - ref) <= 1e-8  # where (17) stops holding at eta = 1
    sig = ds.signature.values
    assert set(sig[:k]) == {"RR"} and set(sig[k + 1:]) == {"RSERSE"}
    after = ds.isel(step=slice(k + 1, None))
    for om, x, v in zip(after.Omega.values, after.x.values, after.v.values):
        assert _sim_residual(10.0, om, 1.0, x, v) <= 1e-10
    # the settled response there is that orbit: period 1 with two stick phases
    j = after.sizes["step"] // 2
    om, x, v = (float(after[n][j]) for n in ("Omega", "x", "v"))
    assert float(after.max_multiplier[j]) < 1.0
    c = classify(10.0, om, 1.0)
    assert c.period == 1 and c.n_stick_per_period == 2
    assert abs(float(c.strobe["x"][-1]) - x) <= 1e-6 and abs(float(c.strobe["v"][-1]) - v) <= 1e-6
