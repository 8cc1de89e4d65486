"""The engine that takes the system as data (``kernels/pwl``), checked against truths it
does not rest on: the paper's and the extended model's closed-form kernels where the
spring is linear, the independent ``solve_ivp`` reference (``reference_hysteretic``)
where it yields, and the model's own invariants on the dense output."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import stickslip
from reference_hysteretic import assert_events_as_reference, reference_run
from stickslip import ParameterError, System, simulate
from stickslip.kernels import engine as eng
from stickslip.kernels.pwl import loop
from stickslip.solve.pwl_run import run_pwl
from stickslip.solve.trajectory import _run_request

LINEAR_POINTS = [  # (a, Omega, eta, zeta, a_A, Omega_A)
    (10.0, 0.6, 1 / 3, 0.0, 0.0, None),
    (10.0, 0.09, 1 / 3, 0.0, 0.0, None),
    (2.0, 0.3, 0.5, 0.0, 0.0, None),
    (10.0, 0.6, 1 / 3, 0.05, 0.0, None),
    (10.0, 0.6, 1 / 3, 0.05, 1.0, None),
    (3.0, 0.45, 0.6, 0.1, 0.7, 1.3),
]


def _engine_events(system, t_end, **run):
    """Events of ``system`` through the engine, whatever its spring."""
    opts = dict(transient=0.0, phase0=0.0, start_sliding=None, x0=0.0, v0=0.0,
                root_tol=1e-13, max_events=10**6, max_stored_events=10**6, dt=None,
                sample_times=None, strobe_phase=None, outputs=None)
    opts.update(run)
    req = _run_request(system.Omega, t_end, **opts)
    out = run_pwl(system, req)
    assert out.status == loop.RUN_OK
    return out.events


@pytest.mark.parametrize("point", LINEAR_POINTS)
def test_linear_spring_reproduces_the_closed_form_kernels(point):
    """alpha = 1: the engine's events are the paper's / the extended kernel's."""
    a, Om, eta, zeta, a_A, Om_A = point
    system = System(a, Om, eta, zeta=zeta, a_A=a_A, Omega_A=Om_A)
    t_end = 30 * 2 * math.pi / Om
    ref = simulate(system, t_end).events
    got = _engine_events(system, t_end)
    assert got.size == ref.size > 20
    assert np.array_equal(got["code"], ref["code"])
    assert np.all(np.abs(got["t"] - ref["t"]) <= 1e-12 * (1 + np.abs(ref["t"])))
    assert np.all(np.abs(got["x"] - ref["x"]) <= 1e-11 * (1 + np.abs(ref["x"])))
    assert np.all(np.abs(got["v"] - ref["v"]) <= 1e-11 * (1 + np.abs(ref["v"])))


def test_infinite_yield_displacement_is_the_linear_spring():
    """u_y = inf with alpha < 1: r = u (z follows u), the paper's kernel's events."""
    t_end = 20 * 2 * math.pi / 0.6
    ref = simulate(10.0, 0.6, 1 / 3, t_end).events
    got = _engine_events(System(10.0, 0.6, 1 / 3, alpha=0.3), t_end)
    assert np.array_equal(got["code"], ref["code"])
    assert np.all(np.abs(got["t"] - ref["t"]) <= 1e-12 * (1 + ref["t"]))


HYSTERETIC_CASES = [
    dict(a=10.0, Omega=0.6, eta=1 / 3, alpha=0.1, u_y=1.0),
    dict(a=3.0, Omega=0.5, eta=0.5, alpha=0.0, u_y=0.3),  # elastic-perfectly plastic
    dict(a=2.0, Omega=0.8, eta=0.4, alpha=0.3, u_y=0.4, zeta=0.05),
    dict(a=2.0, Omega=0.8, eta=0.4, alpha=0.3, u_y=0.4, zeta=0.05, a_A=0.5, Omega_A=1.3),
    dict(a=10.0, Omega=0.6, eta=1 / 3, alpha=0.0, u_y=0.5),
    dict(a=4.0, Omega=0.7, eta=0.5, alpha=0.2, u_y=0.5, z0=-0.3),
]


@pytest.mark.parametrize("case", HYSTERETIC_CASES)
def test_yielding_spring_matches_the_independent_reference(case):
    """Every event (kind, time, state, plastic part) as the solve_ivp reference has it."""
    t_end = 4 * 2 * math.pi / case["Omega"]
    tr = simulate(t_end=t_end, **case)
    ref = reference_run(t_end=t_end, **case).events
    assert tr.events.size == len(ref) > 4
    assert_events_as_reference(tr.events, ref)


def _invariants(tr, alpha, u_y, a, Om, eta):
    d = tr.dense
    x, v, z, r, f = (d[k].values for k in ("x", "v", "z", "r", "f"))
    stick = d["sticking"].values
    t = d["t"].values
    assert np.all(np.isfinite(np.stack([x, v, z, r, f])))
    assert np.all(np.abs(z) <= u_y * (1 + 1e-12))
    assert np.allclose(r, alpha * x + (1 - alpha) * z, rtol=0, atol=1e-12)
    vb = a * Om * np.cos(Om * t)
    assert np.allclose(v[stick], vb[stick], rtol=0, atol=1e-9 * (1 + a))
    assert np.all(np.abs(f[stick]) <= 1 + 1e-9)
    assert np.allclose(np.abs(f[~stick]), eta)


def test_dense_output_keeps_the_model_invariants():
    """|z| <= u_y, r = alpha u + (1 - alpha) z, stuck means moving with B under |f| <= 1."""
    a, Om, eta, alpha, u_y = 3.0, 0.5, 0.5, 0.2, 0.3
    tr = simulate(a, Om, eta, 60.0, alpha=alpha, u_y=u_y, dt=0.01)
    _invariants(tr, alpha, u_y, a, Om, eta)
    assert tr.dense["sticking"].any() and not tr.dense["sticking"].all()


def test_plastic_part_is_frozen_on_the_yield_surface_while_yielding():
    """Between a yield start and its yield end z stays at +-u_y exactly; events set it so."""
    u_y = 0.4
    tr = simulate(2.0, 0.8, 0.4, 40.0, alpha=0.3, u_y=u_y, zeta=0.05, dt=0.005)
    ev = tr.events
    starts = ev[ev["kind"] == "yield_start"]
    assert starts.size >= 2
    assert np.all(np.abs(starts["z"]) == u_y)
    t, z = tr.dense["t"].values, tr.dense["z"].values
    for s0 in starts:
        later = ev[(ev["t"] > s0["t"]) & (ev["kind"] == "yield_end")]
        if later.size == 0:
            continue
        inside = (t > s0["t"]) & (t < later["t"][0])
        assert np.all(z[inside] == s0["z"])
        # and the spring is elastic right after: z moves
        after = (t > later["t"][0]) & (t < later["t"][0] + 0.2)
        assert np.ptp(z[after]) > 0


@settings(max_examples=25, deadline=None)
@given(a=st.floats(0.5, 12.0), Om=st.floats(0.1, 1.5), eta=st.floats(0.05, 1.0),
       alpha=st.floats(0.0, 0.95), u_y=st.floats(0.05, 3.0))
def test_any_point_runs_and_keeps_the_invariants(a, Om, eta, alpha, u_y):
    tr = simulate(a, Om, eta, 3 * 2 * math.pi / Om, alpha=alpha, u_y=u_y, dt=0.05)
    assert tr.status == "ok"
    _invariants(tr, alpha, u_y, a, Om, eta)
    assert np.all(np.diff(tr.events["t"]) >= 0)


def test_sections_sample_the_plastic_state():
    """The stroboscopic samples carry z and equal the dense output at the same times."""
    Om = 0.6
    T = 2 * math.pi / Om
    times = T * np.arange(6)
    tr = simulate(10.0, Om, 1 / 3, 5.5 * T, alpha=0.1, u_y=1.0, strobe_phase=0.0,
                  sample_times=times)
    assert np.allclose(tr.strobe["z"].values, tr.dense["z"].values, atol=1e-12)
    assert np.allclose(tr.strobe["x"].values, tr.dense["x"].values, atol=1e-12)


@pytest.mark.parametrize("kw, name", [
    (dict(alpha=1.5, u_y=1.0), "alpha"), (dict(alpha=-0.1, u_y=1.0), "alpha"),
    (dict(alpha=0.5, u_y=0.0), "u_y"), (dict(alpha=0.5, u_y=float("nan")), "u_y"),
    (dict(alpha=0.5, u_y=1.0, z0=1.5), "z0"), (dict(z0=0.2), "z0"),
])
def test_bad_spring_parameters_are_refused_before_any_work(kw, name):
    with pytest.raises(ParameterError, match=rf"^{name}\b"):
        simulate(10.0, 0.6, 1 / 3, 10.0, **kw)


def test_a_yielding_system_value_is_classified_as_its_keywords():
    """classify(System) and classify(a, Omega, eta, alpha=, u_y=) are one analysis."""
    s = System(10.0, 0.9, 1 / 3, alpha=0.1, u_y=1.0)
    assert s.kernel_kind == "hysteretic" and not s.is_paper_model
    by_value = stickslip.classify(s, n_transient=100, n_record=40)
    by_keywords = stickslip.classify(10.0, 0.9, 1 / 3, alpha=0.1, u_y=1.0, n_transient=100,
                                     n_record=40)
    assert (by_value.response, by_value.period) == (by_keywords.response, by_keywords.period)
    assert by_value.lyapunov == by_keywords.lyapunov
    assert by_value.multipliers.shape == (3,)  # the section of (x, v, z)


def test_status_codes_are_the_paper_kernels():
    assert (loop.RUN_OK, loop.RUN_EVENT_BUDGET, loop.RUN_ROOT_BUDGET, loop.RUN_DEGENERATE) \
        == (eng.RUN_OK, eng.RUN_EVENT_BUDGET, eng.RUN_ROOT_BUDGET, eng.RUN_DEGENERATE)


def test_event_budget_is_reported():
    with pytest.raises(stickslip.EventBudgetExceeded):
        simulate(10.0, 0.6, 1 / 3, 200.0, alpha=0.1, u_y=1.0, max_events=5)


@pytest.mark.slow
@settings(max_examples=12, deadline=None)
@given(a=st.floats(1.0, 10.0), Om=st.floats(0.2, 1.2), eta=st.floats(0.2, 1.0),
       alpha=st.floats(0.0, 0.9), u_y=st.floats(0.1, 2.0), zeta=st.sampled_from([0.0, 0.05]),
       z0_frac=st.floats(-0.9, 0.9))
def test_random_points_match_the_independent_reference(a, Om, eta, alpha, u_y, zeta, z0_frac):
    """Random yielding blocks, every event as the solve_ivp reference has it (slow set)."""
    t_end = 3 * 2 * math.pi / Om
    kw = dict(zeta=zeta, alpha=alpha, u_y=u_y, z0=z0_frac * u_y)
    tr = simulate(a, Om, eta, t_end, **kw)
    ref = reference_run(a, Om, eta, t_end, **kw).events
    assert list(tr.events["kind"]) == [e[1] for e in ref]
    np.testing.assert_allclose(tr.events["t"], [e[0] for e in ref], rtol=0, atol=1e-8)
    np.testing.assert_allclose(tr.events["z"], [e[4] for e in ref], rtol=0, atol=1e-7)


def test_too_many_stored_events_is_the_simulation_error_of_every_model():
    with pytest.raises(stickslip.SimulationError, match="max_stored_events=3"):
        simulate(10.0, 0.6, 1 / 3, 200.0, alpha=0.1, u_y=1.0, max_stored_events=3)
