"""Numerical stability at the extremes: every case asserts behaviour, not survival."""

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from stickslip import ParameterError, simulate

from stickslip.analysis import maps
from stickslip.solve.trajectory import EventBudgetExceeded

from conftest import assert_event_conditions, f_req
from reference import stick_end_by_root

ETA = 1.0 / 3.0


def check_invariants(tr, a, Om, eta, rel=1e-10):
    """Event conditions, finiteness, monotone time and the energy balance of each phase."""
    ev = tr.events
    scale = 1.0 + a * (1 + Om**2) + np.max(np.abs(ev["x"]), initial=0) + \
        np.max(np.abs(ev["v"]), initial=0)
    fr = assert_event_conditions(ev, a, Om, eta, scale, tol=1e-11)
    k = ev["kind"]
    E = 0.5 * (ev["x"] ** 2 + ev["v"] ** 2)
    for i in range(len(ev) - 1):
        if k[i] == "stick_start":
            continue
        sig = -math.copysign(1.0, fr[i])
        work = -eta * sig * (ev["x"][i + 1] - ev["x"][i])
        assert abs(E[i + 1] - E[i] - work) <= rel * max(1.0, E[i], E[i + 1], scale**2)
    for key in ("x", "v", "t"):
        assert math.isfinite(tr.final_state[key])


def test_quasi_static_omega_1e_minus_3():
    a, Om = 10.0, 1e-3
    tr = simulate(a, Om, ETA, 2 * math.pi / Om)  # one forcing period = 6283 natural times
    assert len(tr.events) > 50  # many events per period (2-4 in the paper's cases)
    check_invariants(tr, a, Om, ETA)
    # quasi-static: the support drags the block until the spring force reaches the
    # static limit (x = +-1, as x_B'' ~ a Om^2 is negligible); it then swings about
    # +-eta with amplitude 1 - eta (+ the tiny support velocity a Om), back inside
    # [-1, 1]: |x| <= 1 + a Om always, while the support travels to +-a = +-10
    d = simulate(a, Om, ETA, 2 * math.pi / Om, dt=0.05).dense
    assert np.abs(d.x.values).max() <= 1 + a * Om
    assert np.abs(d.x.values).max() > 0.99  # it does reach the static limit
    starts = tr.events["x"][tr.events["kind"] == "stick_end"]
    np.testing.assert_allclose(np.abs(starts), 1.0, atol=a * Om**2 + 1e-9)


def test_fast_support_omega_1e3():
    """Omega = 1e3: friction flips every half forcing period; the block barely moves."""
    a, Om = 10.0, 1e3
    T = 2 * math.pi / Om
    tr = simulate(a, Om, ETA, 200 * T)
    check_invariants(tr, a, Om, ETA)
    assert set(tr.events["kind"]) == {"reversal"}
    assert abs(len(tr.events) - 400) <= 2  # two reversals per forcing period
    # a square-wave force of amplitude eta at frequency Om moves x by O(eta / Om)
    assert np.max(np.abs(tr.events["x"])) < 4 * ETA / Om


@pytest.mark.parametrize("Om", [1.0, 1.0 + 1e-12, 1.0 - 1e-12])
def test_alpha_vanishing_sticks_forever(Om):
    a = 10.0
    assert maps.sticking_possible(a, Om)
    lam = 0.7
    tr = simulate(a, Om, ETA, 5000.0, x0=lam, v0=a * Om)
    assert tr.stuck_forever and len(tr.events) == 0
    assert tr.final_state["x"] == pytest.approx(a * math.sin(Om * 5000.0) + lam, abs=1e-9)


@pytest.mark.parametrize("Om", [1 / 3, 1 / 3 + 1e-12, 1 / 3 - 1e-12, 1 / 5, 1 / 5 + 1e-12,
                                1 / 5 - 1e-12])
def test_singular_frequencies_of_16_to_18(Om):
    a = 10.0
    tr = simulate(a, Om, ETA, 400.0)
    check_invariants(tr, a, Om, ETA)
    g = maps.g(Om)
    assert not np.isnan(g) and g > 1e3
    assert not maps.sliding_possible(a, Om, ETA)


def test_zero_amplitude_is_coulomb_decay_from_rest_rule():
    tr = simulate(0.0, 0.7, 0.5, 100.0, x0=0.2, v0=0.0)
    assert tr.stuck_forever and len(tr.events) == 0


def test_tiny_forcing_first_event_almost_immediate():
    """a = 1e-12 from rest: v_rel(0) = -a Omega; it vanishes after ~a Omega / eta."""
    a, Om = 1e-12, 0.5
    tr = simulate(a, Om, ETA, 100.0)
    ev = tr.events
    assert ev["kind"][0] == "stick_start"
    assert ev["t"][0] == pytest.approx(a * Om / ETA, rel=1e-3)
    assert tr.stuck_forever
    check_invariants(tr, a, Om, ETA)


def test_huge_forcing_a_1e6():
    a, Om = 1e6, 0.6
    tr = simulate(a, Om, ETA, 200.0)
    check_invariants(tr, a, Om, ETA, rel=1e-9)
    assert len(tr.events) > 10


def test_frictionless_block_ignores_the_support():
    """eta = 0: x = x0 cos t + v0 sin t exactly, whatever the support does."""
    x0, v0 = 0.8, -0.3
    tr = simulate(10.0, 0.37, 0.0, 300.0, x0=x0, v0=v0, dt=0.1,
                  outputs=("events", "dense"))
    t = tr.dense.t.values
    np.testing.assert_allclose(tr.dense.x.values, x0 * np.cos(t) + v0 * np.sin(t), atol=1e-11)
    assert "stick_start" not in set(tr.events["kind"])
    check_invariants(tr, 10.0, 0.37, 0.0)


def test_eta_1e_minus_12_is_close_to_frictionless():
    x0, v0 = 0.8, -0.3
    d0 = simulate(10.0, 0.37, 0.0, 50.0, x0=x0, v0=v0, dt=0.5).dense
    d1 = simulate(10.0, 0.37, 1e-12, 50.0, x0=x0, v0=v0, dt=0.5).dense
    # the friction force is 1e-12: displacements differ by at most ~1e-12 * t^2
    np.testing.assert_allclose(d1.x.values, d0.x.values, atol=1e-12 * 50.0**2)


@pytest.mark.parametrize("eta", [1.0 - 1e-12, 1.0])
def test_eta_near_one(eta):
    a, Om = 10.0, 0.2
    tr = simulate(a, Om, eta, 600.0)
    check_invariants(tr, a, Om, eta)
    ev = tr.events
    ends = np.flatnonzero(ev["kind"] == "stick_end")
    assert ends.size > 2
    # no zero-length slide after a stick end
    assert np.all(np.diff(ev["t"])[ends[ends < len(ev) - 1]] > 1e-6)


def test_event_budget_is_a_clear_error_not_a_hang():
    with pytest.raises(EventBudgetExceeded, match="max_events=100"):
        simulate(10.0, 1e-3, ETA, 3 * 2 * math.pi / 1e-3, max_events=100)


def _grazing_start(a, Om, eta, sig, tau_star):
    """Initial state whose v_rel touches 0 tangentially at tau_star while sliding with sig.

    At the touch: v = u, z'' = 0 (x = a Om^2 sin th - eta sig); g'' = sig z''' > 0
    needs sig * (-alpha Om cos th) > 0.  Integrate the sliding closed form back to 0.
    """
    th = Om * tau_star
    x_s = a * Om**2 * math.sin(th) - eta * sig
    v_s = a * Om * math.cos(th)
    c = -eta * sig
    s = -tau_star  # backwards
    x0 = c + (x_s - c) * math.cos(s) + v_s * math.sin(s)
    v0 = -(x_s - c) * math.sin(s) + v_s * math.cos(s)
    return x0, v0


def _min_sig_vrel(a, Om, eta, sig, x0, v0, lo, hi):
    """Independent check: minimum of sig * v_rel on [lo, hi] from the closed form."""
    c = -eta * sig

    def g(t):
        v = -(x0 - c) * math.sin(t) + v0 * math.cos(t)
        return sig * (v - a * Om * math.cos(Om * t))

    r = minimize_scalar(g, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    return r.fun


@pytest.mark.parametrize("delta", [0.0, 1e-9, -1e-9, 1e-6, -1e-6])
def test_constructed_grazing_is_decided_by_the_physics(delta):
    a, Om, eta = 2.0, 0.45, 0.3
    alpha = a * (1 - Om**2)
    tau_star = 2.0
    th = Om * tau_star
    sig = 1.0 if -alpha * Om * math.cos(th) > 0 else -1.0
    x0, v0 = _grazing_start(a, Om, eta, sig, tau_star)
    # the start must be a sliding state in direction sig
    assert sig * (v0 - a * Om) > 0
    v0 += delta * sig  # > 0 moves v_rel away from zero (a miss), < 0 makes it cross
    tr = simulate(a, Om, eta, tau_star + 0.5, x0=x0, v0=v0)
    ev = tr.events
    gmin = _min_sig_vrel(a, Om, eta, sig, x0, v0, tau_star - 0.3, tau_star + 0.3)
    near = ev[np.abs(ev["t"] - tau_star) < 0.3]
    earlier = ev[ev["t"] < tau_star - 0.3]
    assert len(earlier) == 0  # nothing else happens on the way
    if gmin <= 0.0 or delta == 0.0:
        # v_rel reaches zero: the first zero is a stick start with |f_req| <= eta
        assert len(near) >= 1 and near["kind"][0] == "stick_start"
        assert abs(f_req(a, Om, near["x"][0], near["t"][0])) <= eta + 1e-9
    else:
        assert len(near) == 0  # a genuine miss: the block keeps sliding
    check_invariants(tr, a, Om, eta)


def test_initial_state_on_the_static_boundary():
    """|f_req(0)| = 1 moving outward: sliding starts at once, no zero-length stick."""
    a, Om = 3.0, 0.5  # alpha > 0: f_req = alpha sin(th) + x0 grows from x0 = 1
    tr = simulate(a, Om, ETA, 100.0, x0=1.0, v0=a * Om)
    assert tr.events["kind"][0] != "stick_end"
    assert tr.events["t"][0] > 1e-9
    check_invariants(tr, a, Om, ETA)
    # moving inward (alpha < 0) it sticks until f_req reaches -1
    a2, Om2 = 3.0, 1.5
    tr2 = simulate(a2, Om2, ETA, 100.0, x0=1.0, v0=a2 * Om2)
    assert tr2.events["kind"][0] == "stick_end"
    al = a2 * (1 - Om2**2)
    assert tr2.events["t"][0] == pytest.approx(stick_end_by_root(al, 1.0, Om2, 0.0), abs=1e-11)


def test_initial_state_between_the_kinetic_and_static_bounds():
    """eta < |f_req(0)| <= 1 with v_rel = 0 starts sticking: the start rule uses the static
    bound 1, not eta (x0 = eta would satisfy both rules and tell them apart by nothing)."""
    a, Om = 3.0, 0.5
    x0 = (1 + ETA) / 2  # f_req(0) = x0 at phase 0
    tr = simulate(a, Om, ETA, 100.0, x0=x0, v0=a * Om)
    al = a * (1 - Om**2)
    assert tr.events["kind"][0] == "stick_end"
    assert tr.events["t"][0] == pytest.approx(stick_end_by_root(al, x0, Om, 0.0), abs=1e-11)
    # and just outside the static bound it slides at once
    tr = simulate(a, Om, ETA, 100.0, x0=1 + 1e-9, v0=a * Om)
    assert tr.events["kind"][0] != "stick_end"


@pytest.mark.parametrize("args,name", [
    (["--a", "-1", "--Omega", "1", "--eta", "0.5"], "a"),
    (["--a", "1", "--Omega", "0", "--eta", "0.5"], "Omega"),
    (["--a", "1", "--Omega", "1", "--eta", "1.5"], "eta"),
    (["--a", "nan", "--Omega", "1", "--eta", "0.5"], "a"),
])
def test_cli_rejects_inputs_outside_the_model(tmp_path, args, name):
    out = tmp_path / "e.csv"
    r = subprocess.run([sys.executable, "-m", "stickslip.cli", "simulate", *args, "--t-end",
                        "10", "--events", str(out)], capture_output=True, text=True)
    assert r.returncode == 2
    assert f"{name} " in r.stderr and "must" in r.stderr
    assert not out.exists()


def test_api_rejects_non_finite_and_out_of_range():
    for kw in ({"a": math.inf}, {"Omega": -1.0}, {"eta": 1 + 1e-12}, {"eta": math.nan}):
        p = {"a": 1.0, "Omega": 1.0, "eta": 0.5}
        p.update(kw)
        with pytest.raises(ParameterError, match=next(iter(kw))):
            simulate(p["a"], p["Omega"], p["eta"], 10.0)


@pytest.mark.parametrize("v0", [-5e-324, 5e-324, -1e-300])
@pytest.mark.parametrize("x0", [1.0, 0.5])
def test_subnormal_start_velocity_is_rest(x0, v0):
    """a = 0, Omega = eta = 1, a start velocity far below the rounding level of v_rel (found
    by hypothesis: -5e-324 at x0 = 1 spent the sliding search's budget, 1 / B2 overflowing).
    Zero to rounding, it is a start at rest: the start rule sticks (|f_req| = |x0| <= 1),
    for ever (no forcing)."""
    tr = simulate(0.0, 1.0, 1.0, 50.0, x0=x0, v0=v0)
    assert tr.status == "ok" or tr.stuck_forever
    assert tr.stuck_forever
    assert tr.events["kind"][0] == "stick_start" and 0.0 <= tr.events["t"][0] <= 4 * abs(v0)
    assert tr.events["x"][0] == x0
