"""Physics of the exact solver: closed forms, energy balance, the paper's limit cycles."""

import math

import numpy as np
import pytest

from stickslip import EVENT_KINDS, ParameterError, simulate
from stickslip.solve.trajectory import EventBudgetExceeded, SimulationError

from conftest import base_velocity, f_req
from reference import reference_events


def sliding_sign_after(ev, a, Om):
    """Direction of sliding after an event that starts a sliding phase."""
    return -math.copysign(1.0, f_req(a, Om, ev["x"], ev["t"]))


def test_event_kinds_mapping():
    """The linear model's three kinds keep their codes; the yielding spring adds two."""
    assert EVENT_KINDS == {0: "stick_start", 1: "stick_end", 2: "reversal",
                           3: "yield_start", 4: "yield_end"}


@pytest.mark.parametrize("a,Om,eta,x0,v0", [
    (10.0, 0.09, 1 / 3, 0.0, 0.0),
    (10.0, 0.6, 1 / 3, 0.0, 0.0),
    (3.0, 0.37, 0.8, 0.5, -1.0),
    (1.5, 2.3, 0.5, 2.0, 0.0),
    (10.0, 0.2, 1.0, 0.0, 0.0),
])
def test_energy_balance_every_phase(a, Om, eta, x0, v0):
    """Work of friction = change of mechanical energy E = (x^2 + v^2)/2, phase by phase."""
    ev = simulate(a, Om, eta, 300.0, x0=x0, v0=v0).events
    assert len(ev) > 5
    E = 0.5 * (ev["x"] ** 2 + ev["v"] ** 2)
    checked = 0
    for i in range(len(ev) - 1):
        e0, e1 = ev[i], ev[i + 1]
        scale = max(1.0, E[i], E[i + 1], a * a)
        if e0["kind"] == "stick_start":
            # sticking: f = f_req = alpha sin(th) + lam, v = a Om cos(th),
            # so W = a [alpha s^2 / 2 + lam s] between the two events
            lam = e0["x"] - a * math.sin(Om * e0["t"])
            alpha = a * (1 - Om**2)
            s0, s1 = math.sin(Om * e0["t"]), math.sin(Om * e1["t"])
            work = a * (alpha * (s1**2 - s0**2) / 2 + lam * (s1 - s0))
            assert e1["kind"] == "stick_end"
        else:
            # sliding: f = -eta sig constant, so W = f * (x1 - x0)
            sig = sliding_sign_after(e0, a, Om)
            work = -eta * sig * (e1["x"] - e0["x"])
        assert abs((E[i + 1] - E[i]) - work) <= 1e-10 * scale
        checked += 1
    assert checked == len(ev) - 1


def test_coulomb_free_decay_fixed_base():
    """a = 0: each half cycle loses 2 eta of amplitude; rest where |x| <= eta."""
    eta, x0, v0 = 1.0, 12.0, 6.0
    tr = simulate(0.0, 1.0, eta, 100.0, x0=x0, v0=v0)
    # derive the turning points: sliding with sign s oscillates about -eta*s
    s = 1.0 if v0 > 0 else -1.0
    centre = -eta * s
    amp = math.hypot(x0 - centre, v0)
    turns = []
    while True:
        xt = centre + s * amp
        turns.append(xt)
        if abs(xt) <= eta:
            break
        s = -s
        centre = -eta * s
        amp = abs(xt - centre)
    ev = tr.events
    assert len(ev) == len(turns)
    np.testing.assert_allclose(ev["x"], turns, rtol=0, atol=1e-12)
    assert list(ev["kind"][:-1]) == ["reversal"] * (len(turns) - 1)
    assert ev["kind"][-1] == "stick_start"
    # half a natural period between turns (the first one from the initial phase angle)
    np.testing.assert_allclose(np.diff(ev["t"]), math.pi, atol=1e-12)
    assert tr.stuck_forever
    assert tr.final_state["x"] == pytest.approx(turns[-1], abs=1e-12)
    # amplitude loss 2 eta per half cycle while the turns alternate in sign
    xs = ev["x"]
    alternating = np.sign(xs[1:]) != np.sign(xs[:-1])
    assert alternating[:-1].all()
    np.testing.assert_allclose((np.abs(xs[:-1]) - np.abs(xs[1:]))[alternating], 2 * eta,
                               atol=1e-12)


def test_sliding_limit_cycle_paper_omega_06(paper):
    """Sec. 3.2: long-term reversals at x = 0 with |v| = eta |tan(pi / (2 Omega))|."""
    Om = 0.6
    tr = simulate(paper["a"], Om, paper["eta"], 3000.0, transient=2500.0)
    ev = tr.events
    assert len(ev) > 50
    assert set(ev["kind"]) == {"reversal"}
    expected = paper["eta"] * abs(math.tan(math.pi / (2 * Om)))
    np.testing.assert_allclose(ev["x"], 0.0, atol=1e-6)
    np.testing.assert_allclose(np.abs(ev["v"]), expected, rtol=1e-6)
    # two reversals per forcing period, half a period apart
    np.testing.assert_allclose(np.diff(ev["t"]), math.pi / Om, atol=1e-6)


def test_sticking_limit_cycle_paper_omega_099(paper):
    tr = simulate(paper["a"], 0.99, paper["eta"], 1000.0)
    assert tr.stuck_forever
    assert tr.events["kind"][-1] == "stick_start"
    # endless sticking: |alpha| + |lam| <= 1 at the last stick start
    e = tr.events[-1]
    lam = e["x"] - paper["a"] * math.sin(0.99 * e["t"])
    assert abs(paper["a"] * (1 - 0.99**2)) + abs(lam) <= 1.0


def test_stick_slip_cycle_paper_omega_009(paper):
    """Omega = 0.09 settles on a periodic stick-slip motion (Fig. 11-12)."""
    Om = 0.09
    T = 2 * math.pi / Om
    tr = simulate(paper["a"], Om, paper["eta"], 400 * T, transient=300 * T, strobe_phase=0.0)
    assert not tr.stuck_forever
    kinds = set(tr.events["kind"])
    assert {"stick_start", "stick_end"} <= kinds
    x = tr.strobe.x.values
    v = tr.strobe.v.values
    np.testing.assert_allclose(x[1:], x[:-1], atol=1e-8)
    np.testing.assert_allclose(v[1:], v[:-1], atol=1e-8)


def exact_sliding_cycle(a, Om, eta):
    """Start of the Sec. 3.2 cycle: x = 0, v_rel = 0, base phase phi with sin(phi) < 0."""
    T = math.tan(math.pi / (2 * Om))
    phi = (-math.acos(-eta * T / (a * Om))) % (2 * math.pi)
    return phi, a * Om * math.cos(phi)


def test_long_horizon_million_periods_on_exact_cycle(paper):
    """10^6 forcing periods on the exact sliding cycle: state and event times stay put."""
    a, Om, eta = paper["a"], 0.6, paper["eta"]
    phi, v0 = exact_sliding_cycle(a, Om, eta)
    N = 10**6
    T = 2 * math.pi / Om
    tr = simulate(a, Om, eta, N * T, x0=0.0, v0=v0, phase0=phi, start_sliding=-1,
                  transient=(N - 2) * T)
    ev = tr.events
    assert tr.n_events == 2 * N - 1
    assert set(ev["kind"]) == {"reversal"}
    # stated bound: 2e6 events with ~1e-16 rounding each stay below 1e-8
    np.testing.assert_allclose(ev["x"], 0.0, atol=1e-8)
    np.testing.assert_allclose(np.abs(ev["v"]), abs(v0), atol=1e-8)
    # event times on the exact grid n*T/2, to ~eps * t
    n = np.round(ev["t"] / (T / 2))
    np.testing.assert_allclose(ev["t"], n * T / 2, rtol=0, atol=1e-8)
    assert abs(tr.final_state["x"]) < 1e-8
    assert abs(tr.final_state["v"] - v0) < 1e-8


REFERENCE_SEEDS = range(12)
_kinds_seen = set()


@pytest.mark.parametrize("seed", REFERENCE_SEEDS)
def test_against_independent_reference(seed):
    """Random regular points: kinds agree, times and positions to 1e-9 over tau <= 200."""
    rng = np.random.default_rng(2000 + seed)
    a = rng.uniform(1.0, 6.0)
    Om = rng.uniform(0.25, 1.5)
    eta = rng.uniform(0.2, 1.0)
    x0 = rng.uniform(-2, 2)
    v0 = rng.uniform(-2, 2)
    t_end = 200.0
    ref, ref_stuck = reference_events(a, Om, eta, t_end, x0, v0)
    ev = simulate(a, Om, eta, t_end, x0=x0, v0=v0).events
    # the last reference event may fall a hair either side of t_end
    ref = [r for r in ref if r[0] < t_end - 1e-6]
    ev = ev[ev["t"] < t_end - 1e-6]
    assert [r[3] for r in ref] == list(ev["kind"])
    np.testing.assert_allclose(ev["t"], [r[0] for r in ref], rtol=0, atol=1e-9)
    np.testing.assert_allclose(ev["x"], [r[1] for r in ref], rtol=0, atol=1e-9)
    _kinds_seen.update(ev["kind"])


def test_reference_comparison_covers_every_event_kind():
    """Every kind of the linear spring (the yield kinds: tests/test_pwl_engine.py)."""
    linear = {"stick_start", "stick_end", "reversal"}
    for seed in REFERENCE_SEEDS:
        if not _kinds_seen >= linear:
            test_against_independent_reference(seed)
    assert _kinds_seen >= linear


def test_event_conditions_hold():
    a, Om, eta = 10.0, 0.09, 1 / 3
    ev = simulate(a, Om, eta, 1500.0).events
    fr = f_req(a, Om, ev["x"], ev["t"])
    u = base_velocity(a, Om, ev["t"])
    np.testing.assert_allclose(ev["v"], u, atol=1e-12 * a)
    k = ev["kind"]
    assert np.all(np.abs(fr[k == "stick_start"]) <= eta + 1e-12)
    assert np.all(np.abs(fr[k == "reversal"]) > eta)
    np.testing.assert_allclose(np.abs(fr[k == "stick_end"]), 1.0, atol=1e-10)
    assert np.all(np.diff(ev["t"]) > 0)


def test_eta_one_does_not_restick_at_stick_end():
    """eta = 1: zero relative acceleration at stick end must not restick at once."""
    a, Om, eta = 10.0, 0.2, 1.0
    ev = simulate(a, Om, eta, 500.0).events
    ends = np.flatnonzero(ev["kind"] == "stick_end")
    assert ends.size > 3
    for i in ends[:-1]:
        assert ev["t"][i + 1] - ev["t"][i] > 1e-6


def test_dense_samples_are_exact_closed_forms():
    a, Om, eta = 10.0, 0.6, 1 / 3
    tr = simulate(a, Om, eta, 50.0, dt=0.01)
    ev = simulate(a, Om, eta, 50.0).events
    d = tr.dense
    # between events, x follows the sliding closed form from the last event
    t = d.t.values
    for i in range(len(ev) - 1):
        m = (t > ev["t"][i]) & (t < ev["t"][i + 1])
        sig = sliding_sign_after(ev[i], a, Om)
        s = t[m] - ev["t"][i]
        c1 = ev["x"][i] + eta * sig
        x = -eta * sig + c1 * np.cos(s) + ev["v"][i] * np.sin(s)
        np.testing.assert_allclose(d.x.values[m], x, atol=1e-11)
    assert d.x.attrs["units"] == "1"


def test_stroboscopic_samples_match_dense():
    a, Om, eta = 10.0, 0.09, 1 / 3
    T = 2 * math.pi / Om
    tr = simulate(a, Om, eta, 20 * T, strobe_phase=0.0, transient=5 * T)
    times = tr.strobe.t.values
    np.testing.assert_allclose(times, np.arange(5, 21) * T, rtol=1e-14)
    dense = simulate(a, Om, eta, 20 * T, sample_times=times).dense
    np.testing.assert_allclose(tr.strobe.x.values, dense.x.values, atol=1e-12)


def test_only_requested_outputs_are_stored():
    tr = simulate(10.0, 0.6, 1 / 3, 100.0, outputs=())
    assert len(tr.events) == 0 and tr.n_events > 0
    assert tr.dense is None and tr.strobe is None and tr.slide_ends is None
    tr = simulate(10.0, 0.6, 1 / 3, 100.0, outputs=("slide_ends",), transient=50.0)
    assert len(tr.events) == 0
    assert np.all(tr.slide_ends["t"] >= 50.0) and len(tr.slide_ends) > 3


def test_event_budget_gives_clear_error():
    with pytest.raises(EventBudgetExceeded, match="max_events=5"):
        simulate(10.0, 0.6, 1 / 3, 1000.0, max_events=5)


@pytest.mark.parametrize("kw,name", [
    (dict(a=-1.0), "a"), (dict(Omega=0.0), "Omega"), (dict(eta=1.5), "eta"),
    (dict(eta=-0.1), "eta"), (dict(a=float("nan")), "a"), (dict(Omega=float("inf")), "Omega"),
    (dict(t_end=-1.0), "t_end"), (dict(x0=float("nan")), "x0"),
])
def test_bad_input_names_the_parameter(kw, name):
    args = dict(a=1.0, Omega=0.5, eta=0.5, t_end=10.0)
    args.update(kw)
    with pytest.raises(ParameterError, match=name):
        simulate(args.pop("a"), args.pop("Omega"), args.pop("eta"), args.pop("t_end"), **args)


def test_initial_state_rules():
    # v_rel(0) = 0 and |f_req(0)| <= 1: sticks; a = 0 at rest sticks forever
    tr = simulate(0.0, 1.0, 0.5, 10.0, x0=0.3)
    assert tr.stuck_forever and len(tr.events) == 0
    # v_rel(0) = 0, |f_req| > 1: slides towards -sgn(f_req), first event a turn
    tr = simulate(0.0, 1.0, 0.5, 10.0, x0=3.0)
    assert tr.events["x"][0] == pytest.approx(-3.0 + 2 * 0.5)


def test_simulate_runs_the_kernel_once_for_any_number_of_events(monkeypatch):
    """Event buffers grow inside the kernel: one pass, every event kept, none altered."""
    from stickslip.kernels import engine as _engine

    calls = []
    kernel = _engine.run_point

    def counting(*args):
        calls.append(1)
        return kernel(*args)

    monkeypatch.setattr(_engine, "run_point", counting)
    a, Om, eta = 10.0, 0.6, 1 / 3
    T = 2 * math.pi / Om
    tr = simulate(a, Om, eta, 1500 * T, outputs=("events", "slide_ends"))
    assert calls == [1]
    assert len(tr.events) == tr.n_events > 2048
    assert np.all(np.diff(tr.events["t"]) > 0)
    turns = tr.events[tr.events["kind"] != "stick_end"]
    np.testing.assert_array_equal(tr.slide_ends["t"], turns["t"])
    # the recording window only changes what is stored: the tail is bit-identical
    tail = simulate(a, Om, eta, 1500 * T, transient=1000 * T).events
    np.testing.assert_array_equal(tr.events[-len(tail):], tail)
    assert len(calls) == 2


def test_max_stored_events_is_a_clear_error():
    with pytest.raises(SimulationError, match="max_stored_events=100"):
        simulate(10.0, 0.6, 1 / 3, 2000.0, max_stored_events=100)
    # what is not stored is not limited
    assert simulate(10.0, 0.6, 1 / 3, 2000.0, max_stored_events=100, outputs=()).n_events > 100
    with pytest.raises(ParameterError, match="max_stored_events"):
        simulate(10.0, 0.6, 1 / 3, 20.0, max_stored_events=0)


def test_kernel_event_buffers_grow_without_changing_a_bit():
    """From 8 rows, doubling inside the kernel, against a buffer large enough at once."""
    from stickslip.kernels import engine as eng

    def run(cap, max_store):
        out = eng.Outputs(np.zeros((cap, 4)), np.zeros((cap, 3)), np.zeros((0, 2)),
                          np.zeros(0), np.zeros((0, 3)), np.zeros((0, 2, 2)),
                          np.zeros((0, 3)), np.zeros(eng.N_FINAL))
        win = eng.Window(300, 0.0, 20, 1.0, 0.0)
        return eng.run_point(10.0, 0.09, 1 / 3, 0.0, 0.0, 0.0, 0.0, win, 1e-13, 10**7,
                             max_store, out), out

    (st, n_ev, n_se, *_, ev, se), out = run(8, 10**6)
    (st2, n_ev2, n_se2, *_, ev2, se2), out2 = run(20000, 0)
    assert st == st2 == eng.RUN_OK and n_ev == n_ev2 > 1000 and n_se == n_se2
    assert ev.shape[0] >= n_ev and ev is not out.events  # grown: a new buffer
    np.testing.assert_array_equal(ev[:n_ev], ev2[:n_ev])
    np.testing.assert_array_equal(se[:n_se], se2[:n_se])
    np.testing.assert_array_equal(out.final, out2.final)
    # capped growth: counts go on, rows stop at max_store
    (st3, n_ev3, *_, ev3, _), _ = run(8, 100)
    assert n_ev3 == n_ev and ev3.shape[0] == 100
    np.testing.assert_array_equal(ev3, ev2[:100])


def test_a_start_one_ulp_off_the_support_velocity_ends_like_its_neighbours():
    """At Omega = 1, eta = 1 from x0 = 1, v_rel = (v0 - 1) cos s: one ulp below 1 it
    stays at its rounding level for the whole sliding phase (found by hypothesis).
    That is a touch, not a failed search: the run sticks as the exact starts do."""
    ref = simulate(1.0, 1.0, 1.0, 60.0, x0=1.0, v0=1.0)
    for v0 in (np.nextafter(1.0, 0.0), np.nextafter(1.0, 2.0)):
        tr = simulate(1.0, 1.0, 1.0, 60.0, x0=1.0, v0=v0)
        assert tr.final_state["phase"] == "stick"
        assert tr.final_state["x"] == pytest.approx(ref.final_state["x"], abs=1e-12)
        assert tr.final_state["v"] == pytest.approx(ref.final_state["v"], abs=1e-12)
        assert list(tr.events["kind"]) == ["stick_start"]
        # sticking began where v_rel is zero to rounding and |f_req| <= eta
        ev = tr.events[0]
        assert abs(ev["v"] - math.cos(ev["t"])) < 1e-13
        assert abs(ev["x"] - math.sin(ev["t"])) <= 1.0 + 1e-12


def test_event_records_equal_a_field_by_field_copy():
    """The compiled copy into the public events array, against plain numpy."""
    from stickslip.kernels import engine as eng
    from stickslip.solve.trajectory import EVENT_DTYPE, event_records

    rng = np.random.default_rng(7)
    n = 1000
    buf = np.empty((n + 17, 4))
    buf[:, :3] = rng.normal(size=(n + 17, 3))
    buf[:, 3] = rng.integers(0, 3, n + 17)
    want = np.zeros(n, dtype=EVENT_DTYPE)
    for f, j in (("t", 0), ("x", 1), ("v", 2)):
        want[f] = buf[:n, j]
    want["code"] = buf[:n, 3].astype(np.int8)
    want["kind"] = [EVENT_KINDS[int(c)] for c in buf[:n, 3]]
    got = event_records(buf, n)
    assert got.dtype == EVENT_DTYPE
    assert np.array_equal(got, want)
    assert set(got["kind"]) == {"stick_start", "stick_end", "reversal"}
    assert event_records(buf, 0).shape == (0,)
    with pytest.raises(ValueError, match="rows"):
        event_records(buf, n + 18)
    # and through simulate: every kind name matches its code
    tr = simulate(10.0, 0.09, 1 / 3, 200 * math.pi)
    assert np.all(tr.events["kind"] == np.array(eng.EVENT_NAMES)[tr.events["code"]])
