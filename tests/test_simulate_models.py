"""simulate(system, t_end) for a System and a PhysicalSystem (SI in, SI out), and the CLI's
dense time history."""

import math

import numpy as np
import pytest

from stickslip import ParameterError, PhysicalSystem, System, simulate
from stickslip.cli import main
from test_cli import assert_one_line_error, main_run


def test_system_first_argument_is_the_keyword_call():
    s = System(10.0, 0.6, 1 / 3, zeta=0.05, a_A=1.0, Omega_A=0.85)
    a = simulate(s, 200.0)
    b = simulate(10.0, 0.6, 1 / 3, 200.0, zeta=0.05, a_A=1.0, Omega_A=0.85)
    assert len(a.events) > 10
    np.testing.assert_array_equal(a.events, b.events)
    c = simulate(System(10.0, 0.6, 1 / 3), t_end=200.0)
    np.testing.assert_array_equal(c.events, simulate(10.0, 0.6, 1 / 3, 200.0).events)


# mass 2 kg, 800 N/m (omega = 20 rad/s), F_s 40 N (x_s = 0.05 m), F_k 10 N, 0.5 m at 12 rad/s
PHYS = dict(m=2.0, k=800.0, F_s=40.0, F_k=10.0, A=0.5, omega_b=12.0)
OMEGA, X_S = 20.0, 0.05  # by hand: sqrt(800/2), 40/800


def _close(actual, desired):
    """Equal to 1e-12 of the signal's size (the inputs' rounding, carried through a run)."""
    desired = np.asarray(desired)
    np.testing.assert_allclose(actual, desired, rtol=0, atol=1e-12 * np.max(np.abs(desired)))


def test_physical_run_is_the_dimensionless_run_times_hand_scales():
    p = PhysicalSystem(**PHYS)
    t_end, dt = 20.0, 0.01  # s
    tr = simulate(p, t_end, dt=dt, strobe_phase=0.0, x0=0.01, v0=-0.2)
    # the dimensionless run written out by hand: a = A/x_s, Omega = omega_b/omega
    ref = simulate(0.5 / X_S, 12.0 / OMEGA, 10.0 / 40.0, t_end * OMEGA, dt=dt * OMEGA,
                   strobe_phase=0.0, x0=0.01 / X_S, v0=-0.2 / (OMEGA * X_S))
    assert len(tr.events) == len(ref.events) > 20
    _close(tr.events["t"], ref.events["t"] / OMEGA)
    _close(tr.events["x"], ref.events["x"] * X_S)
    _close(tr.events["v"], ref.events["v"] * OMEGA * X_S)
    assert list(tr.events["kind"]) == list(ref.events["kind"])
    d, r = tr.dense, ref.dense
    _close(d.t.values, r.t.values / OMEGA)
    _close(d.x.values, r.x.values * X_S)
    _close(d.v.values, r.v.values * OMEGA * X_S)
    _close(d.f.values, r.f.values * 40.0)
    assert [d[k].attrs["units"] for k in ("t", "x", "v", "f")] == ["s", "m", "m s-1", "N"]
    assert all(d[k].attrs["long_name"] for k in ("t", "x", "v", "f"))
    assert tr.strobe.t.attrs["units"] == "s" and tr.strobe.x.attrs["units"] == "m"
    # the strobe is sampled once per support period 2 pi / omega_b (s)
    np.testing.assert_allclose(np.diff(tr.strobe.t.values), 2 * math.pi / 12.0, rtol=1e-12)
    assert tr.period == pytest.approx(2 * math.pi / 12.0, rel=1e-14)
    assert d.attrs["m_kg"] == 2.0 and d.attrs["time_scale_s"] == pytest.approx(1 / OMEGA)
    assert d.attrs["length_scale_m"] == pytest.approx(X_S)
    assert tr.t_end == pytest.approx(t_end) and tr.final_state["t"] == pytest.approx(t_end)


def test_physical_friction_force_obeys_the_friction_law():
    """Sliding: |F| = F_k exactly; sticking: |F| <= F_s and the block moves with B."""
    p = PhysicalSystem(m=1.0, k=100.0, F_s=2.0, F_k=1.0, A=0.03, omega_b=6.0)
    tr = simulate(p, 30.0, dt=0.005)
    d = tr.dense
    stick = d.sticking.values
    assert 0 < stick.sum() < stick.size  # a stick-slip run
    f = d.f.values
    np.testing.assert_allclose(np.abs(f[~stick]), 1.0, rtol=1e-15)
    assert np.all(np.abs(f[stick]) <= 2.0 * (1 + 1e-12))
    t = d.t.values
    np.testing.assert_allclose(d.v.values[stick], 0.03 * 6.0 * np.cos(6.0 * t[stick]),
                               atol=1e-12)


def test_dense_friction_force_is_x_double_dot_plus_x():
    """f = x'' + x (paper's model), checked by differencing the dense velocity."""
    h = 1e-4
    tr = simulate(10.0, 0.6, 1 / 3, 60.0, dt=h)
    t, x, v, f = (tr.dense[k].values for k in ("t", "x", "v", "f"))
    acc = (v[2:] - v[:-2]) / (2 * h)
    ev = tr.events["t"]
    # away from events (where x'' jumps)
    far = np.min(np.abs(t[1:-1, None] - ev[None, :]), axis=1) > 3 * h
    assert far.sum() > 0.9 * far.size
    np.testing.assert_allclose(f[1:-1][far], acc[far] + x[1:-1][far], atol=1e-6)


def test_physical_dashpot_and_spring_support_map_onto_system():
    p = PhysicalSystem(**PHYS, c=8.0, A_A=0.05, omega_A=17.0, phi_A=0.5)
    s = System(**p.model_parameters())
    assert s.zeta == pytest.approx(8.0 / (2 * math.sqrt(800.0 * 2.0)))  # 0.1
    assert s.a_A == pytest.approx(1.0) and s.Omega_A == pytest.approx(17.0 / OMEGA)
    assert s.phi_A == 0.5 and not s.is_paper_model
    tr = simulate(p, 5.0, dt=0.01)
    ref = simulate(s, 5.0 * OMEGA, dt=0.01 * OMEGA)
    _close(tr.dense.x.values, ref.dense.x.values * X_S)
    assert tr.dense.attrs["c_N_s_per_m"] == 8.0 and tr.dense.attrs["zeta"] == s.zeta


@pytest.mark.parametrize("call,match", [
    (lambda s: simulate(s, 100.0, 0.3), "horizon alone"),
    (lambda s: simulate(s, 100.0, t_end=50.0), "horizon alone"),
    (lambda s: simulate(s), "t_end"),
    (lambda s: simulate(s, 100.0, zeta=0.1), "not both"),
    (lambda s: simulate(s, -1.0), "t_end"),
    (lambda s: simulate(1.0, 0.5, 0.3), "t_end"),
])
@pytest.mark.parametrize("kind", ["system", "physical"])
def test_bad_combinations_raise_parameter_error(call, match, kind):
    s = System(1.0, 0.5, 0.3) if kind == "system" else PhysicalSystem(**PHYS)
    with pytest.raises(ParameterError, match=match):
        call(s)


def test_physical_validation_of_the_new_fields():
    for kw, name in ((dict(c=-1.0), "c"), (dict(A_A=-0.1), "A_A"), (dict(omega_A=0.0),
                     "omega_A"), (dict(phi_A=7.0), "phi_A")):
        with pytest.raises(ParameterError, match=name):
            PhysicalSystem(**PHYS, **kw)
    with pytest.raises(ParameterError, match="transient"):
        simulate(PhysicalSystem(**PHYS), 1.0, transient=-1.0)


def test_cli_writes_the_dense_time_history(tmp_path, capsys):
    import xarray as xr

    out = tmp_path / "d.nc"
    rc = main(["simulate", "--a", "10", "--Omega", "0.6", "--eta", "0.3333", "--t-end", "50",
               "--transient", "10", "--events", str(tmp_path / "e.csv"), "--dense", "0.5",
               "--out", str(out)])
    assert rc == 0 and "81 samples" in capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        ref = simulate(10.0, 0.6, 0.3333, 50.0, transient=10.0, dt=0.5).dense
        np.testing.assert_array_equal(ds.x.values, ref.x.values)
        np.testing.assert_array_equal(ds.t.values, 10.0 + 0.5 * np.arange(81))
        assert ds.x.attrs["units"] == "1" and ds.f.attrs["long_name"]
        assert ds.attrs["Conventions"].startswith("CF")


@pytest.mark.parametrize("extra,match", [
    (["--dense", "0.5"], "--dense DT and --out"),
    (["--out", "x.nc"], "--dense DT and --out"),
    (["--Omega-A", "0.85"], "--a-A"),
    (["--phi-A", "1.0"], "--a-A"),
])
def test_cli_refuses_half_given_options(tmp_path, extra, match):
    r = main_run("simulate", "--a", "10", "--Omega", "0.6", "--eta", "0.3", "--t-end", "5",
                 "--events", str(tmp_path / "e.csv"), *extra)
    assert_one_line_error(r, 2, match)
    assert not (tmp_path / "e.csv").exists()


def test_cli_classify_refuses_omega_a_without_a_a(capsys):
    rc = main(["classify", "--a", "10", "--Omega", "0.6", "--eta", "0.3", "--Omega-A", "0.85"])
    assert rc == 2 and "--a-A" in capsys.readouterr().err
