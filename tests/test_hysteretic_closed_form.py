"""The yielding spring on the extended model's closed-form driver (``simulate``'s fast path).

Checked against two independent truths: the engine that takes the system as data
(``solve.pwl_run.run_pwl``: Taylor-series flows and root walks, no code shared with the
closed forms) event by event, and the slow ``solve_ivp`` reference
(``tests/reference_hysteretic.py``); the limits ``u_y = inf`` and ``alpha = 1`` against the
extended kernel itself, and the closed forms of a stuck spring against the search.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reference_hysteretic import assert_events_as_reference, reference_run
from stickslip import System, simulate
from stickslip.kernels import damped_engine as kern
from stickslip.kernels import damped_phases as dp
from stickslip.kernels import damped_spring as ds
from stickslip.solve.pwl_run import PWL_EVENT_NAMES, run_pwl
from stickslip.solve.trajectory import _run_request, simulate_extended

# (a, Omega, eta, System keywords): between them yield starts and ends while sliding and
# while stuck, one rate (closed forms), A at the forcing's rate (a phase shift) and at
# another rate (searches), zeta = 0 and > 0, several alpha and u_y, z0 != 0
CASES = [
    (10.0, 0.6, 1 / 3, dict(alpha=0.1, u_y=1.0)),
    (10.0, 0.09, 1 / 3, dict(alpha=0.1, u_y=1.0, zeta=0.05)),
    (3.0, 0.8, 0.5, dict(alpha=0.3, u_y=0.5, zeta=0.1, a_A=1.0, Omega_A=1.3, z0=0.2)),
    (3.0, 0.8, 0.5, dict(alpha=0.3, u_y=0.5, zeta=0.1, a_A=1.0, z0=-0.3)),
    (2.0, 0.3, 0.7, dict(alpha=0.5, u_y=0.3, zeta=0.02, a_A=0.5, Omega_A=0.3, phi_A=1.0)),
    (1.5, 0.2, 0.9, dict(alpha=0.6, u_y=0.2, a_A=0.7, Omega_A=0.45)),
    (2.0, 0.8, 0.4, dict(alpha=0.3, u_y=0.4, zeta=0.05)),
    (3.0, 0.5, 0.5, dict(alpha=0.2, u_y=0.3)),
    (5.0, 1.4, 0.2, dict(alpha=0.05, u_y=0.6, zeta=0.3, z0=0.5)),
]


def _request(Om, t_end, **kw):
    opts = dict(transient=0.0, phase0=0.0, start_sliding=None, x0=0.0, v0=0.0, root_tol=1e-13,
                max_events=10**6, max_stored_events=10**6, dt=None, sample_times=None,
                strobe_phase=None, outputs=None)
    opts.update(kw)
    return _run_request(Om, t_end, **opts)


def _where(kinds):
    """Each yield event's contact phase ('stuck' or 'sliding'), from the event sequence."""
    stuck = False
    out = set()
    for k in kinds:
        if k == "stick_start":
            stuck = True
        elif k == "stick_end":
            stuck = False
        elif k.startswith("yield"):
            out.add((str(k), "stuck" if stuck else "sliding"))
    return out


def _assert_same_events(got, want, t_tol=1e-10, y_tol=1e-9):
    assert list(got["kind"]) == list(want["kind"])
    for name, tol in (("t", t_tol), ("x", y_tol), ("v", y_tol), ("z", y_tol)):
        np.testing.assert_allclose(got[name], want[name], rtol=0, atol=tol, err_msg=name)


def test_the_cases_cover_every_yield_event_while_stuck_and_sliding():
    """The event-by-event cases below see each yield event in each contact phase."""
    seen = set()
    for a, Om, eta, kw in CASES:
        tr = simulate(System(a, Om, eta, **kw), 6 * 2 * math.pi / Om)
        seen |= _where(tr.events["kind"])
    assert seen == {(k, p) for k in ("yield_start", "yield_end") for p in ("stuck", "sliding")}


@pytest.mark.parametrize("case", CASES)
def test_events_match_the_engine(case):
    """Every event (kind, t, x, v, z) and the final state as the engine has them."""
    a, Om, eta, kw = case
    system = System(a, Om, eta, **kw)
    t_end = 12 * 2 * math.pi / Om
    tr = simulate(system, t_end)
    eng = run_pwl(system, _request(Om, t_end))
    assert tr.events.size == eng.events.size > 8
    _assert_same_events(tr.events, eng.events)
    for key in ("x", "v", "z"):
        assert tr.final_state[key] == pytest.approx(eng.final[key], abs=1e-9)
    for key in ("phase", "spring", "rho", "sign"):
        assert tr.final_state[key] == eng.final[key]
    assert tr.n_vrel_evals > 0  # the closed-form driver ran, not the engine


@pytest.mark.parametrize("case", [CASES[2], CASES[4], CASES[6], CASES[7]])
def test_events_match_the_independent_reference(case):
    """Kinds, times and states as the solve_ivp reference (no shared code) has them."""
    a, Om, eta, kw = case
    t_end = 3 * 2 * math.pi / Om
    tr = simulate(System(a, Om, eta, **kw), t_end)
    assert_events_as_reference(tr.events, reference_run(a, Om, eta, t_end, **kw).events)


def test_dense_and_strobe_samples_match_the_engine():
    """x, v, z, r, f, sticking at the samples and the (x, v, z) sections as the engine's."""
    a, Om, eta, kw = CASES[5]  # A moving at another rate: f while stuck has x_A, x_A'
    system = System(a, Om, eta, **kw)
    t_end = 8 * 2 * math.pi / Om
    tr = simulate(system, t_end, dt=0.1, strobe_phase=0.7, transient=10.0)
    req = _request(Om, t_end, dt=0.1, strobe_phase=0.7, transient=10.0)
    eng = run_pwl(system, req)
    d = tr.dense
    assert eng.n_dense == d["t"].size > 100
    for j, key in enumerate(("x", "v", "z", "r", "f")):
        np.testing.assert_allclose(d[key].values, eng.dense[:, j], rtol=0, atol=1e-9,
                                   err_msg=key)
    np.testing.assert_array_equal(d["sticking"].values, eng.dense[:, 5] > 0)
    assert d["sticking"].values.any() and not d["sticking"].values.all()
    assert eng.n_strobe == tr.strobe["n"].size > 4
    for j, key in enumerate(("x", "v", "z")):
        np.testing.assert_allclose(tr.strobe[key].values, eng.strobe[:eng.n_strobe, j],
                                   rtol=0, atol=1e-9, err_msg=key)


@pytest.mark.parametrize("kw", [dict(zeta=0.05), dict(zeta=0.1, a_A=1.0, Omega_A=1.3),
                                dict(a_A=0.5, phi_A=0.4)])
def test_infinite_yield_displacement_is_the_extended_kernel_bit_for_bit(kw):
    """u_y = inf (or alpha = 1): the driver's spring is off and its run is today's."""
    a, Om, eta = 3.0, 0.8, 0.5
    t_end = 30 * 2 * math.pi / Om
    w = _request(Om, t_end).window
    runs = []
    for alpha, u_y in ((1.0, math.inf), (0.3, math.inf), (1.0, 0.5)):
        sy = System(a, Om, eta, **kw)
        final = np.zeros(kern.N_FINAL_SPRING)
        out = kern.run_point_spring(
            a, Om, eta, sy.zeta, sy.a_A, sy.omega_a, sy.phi_A, alpha, u_y, 0.0, 0.0, 0.0, 0.0,
            0.0, w.k_end, w.th_end, w.k_rec, w.th_rec, 1e-13, 10**6, 10**6,
            np.empty((64, 5)), np.empty((0, 3)), 0.0, np.zeros((0, 3)), np.empty(0),
            np.zeros((0, 4)), final)
        runs.append((out[1], out[5][:out[1], :4].copy(), final[:kern.N_FINAL].copy()))
    ext = simulate_extended(a, Om, eta, t_end, **kw)
    want = np.column_stack([ext.events["t"], ext.events["x"], ext.events["v"],
                            ext.events["code"]])
    for n, ev, fin in runs:
        assert n == ext.events.size > 3
        np.testing.assert_array_equal(ev, want)
        assert fin[1] == ext.final_state["x"] and fin[2] == ext.final_state["v"]


@pytest.mark.parametrize("kw", [dict(zeta=0.05), dict(zeta=0.1, a_A=1.0, Omega_A=1.3)])
def test_a_spring_that_never_yields_is_the_extended_model(kw):
    """A finite u_y far beyond the motion: the spring's path with no event, to 1e-13."""
    a, Om, eta = 3.0, 0.8, 0.5
    t_end = 30 * 2 * math.pi / Om
    tr = simulate(System(a, Om, eta, alpha=0.3, u_y=1e6, **kw), t_end)
    ext = simulate_extended(a, Om, eta, t_end, **kw)
    assert tr.n_vrel_evals > 0 and tr.events.size == ext.events.size > 10
    assert list(tr.events["kind"]) == list(ext.events["kind"])
    for key in ("t", "x", "v"):
        np.testing.assert_allclose(tr.events[key], ext.events[key], rtol=0, atol=1e-13)


def test_slide_end_on_a_yield_end_is_the_engines_pair():
    """x_A = x_B: u' = v_rel, every slide end is also a yield end; both fire, in the
    engine's order (the contact's first), at the same instant."""
    a, Om, eta = 2.0, 0.7, 0.4
    kw = dict(alpha=0.3, u_y=0.15, zeta=0.05, a_A=a, Omega_A=Om, phi_A=0.0)
    system = System(a, Om, eta, **kw)
    t_end = 6 * 2 * math.pi / Om
    tr = simulate(system, t_end)
    eng = run_pwl(system, _request(Om, t_end))
    _assert_same_events(tr.events, eng.events)
    kinds = list(tr.events["kind"])
    pairs = [i for i in range(1, len(kinds)) if kinds[i] == "yield_end"
             and kinds[i - 1] in ("stick_start", "reversal")]
    assert len(pairs) >= 3
    for i in pairs:
        assert tr.events["t"][i] == tr.events["t"][i - 1]


@pytest.mark.parametrize("outward", [True, False])
def test_a_start_grazing_the_yield_surface(outward):
    """z0 = u_y with u'(0) = 0: it yields at once iff u'' points outward (the engine's
    departure rule), otherwise it leaves the surface elastic."""
    a, Om, eta, u_y = 1.0, 0.5, 0.5, 0.3
    # sliding (sig = -1) from x0 with v0 = 0, u' = 0: u'' = eta - r, r = alpha x0 + (1 -
    # alpha) u_y, outward (u'' > 0) for x0 = -2, inward for x0 = 2
    x0 = -2.0 if outward else 2.0
    kw = dict(alpha=0.4, u_y=u_y, z0=u_y)
    system = System(a, Om, eta, **kw)
    t_end = 3 * 2 * math.pi / Om
    tr = simulate(system, t_end, x0=x0, v0=0.0, phase0=0.5)
    eng = run_pwl(system, _request(Om, t_end, x0=x0, v0=0.0, phase0=0.5))
    _assert_same_events(tr.events, eng.events)
    assert tr.events.size > 2
    first = tr.events[0]
    assert (first["kind"] == "yield_start" and first["t"] == 0.0) == outward


@pytest.mark.parametrize("delta", [1e-9, -1e-9, 1e-6, -1e-6])
def test_stuck_yield_closed_form_touch_is_decided(delta):
    """z peaks at u_y (1 + delta) while stuck: a yield start iff delta > 0, at the peak."""
    u_y, ru, dl = 0.5, 0.4, 0.4  # z spans 2 R < 2 u_y: the lower level is out of reach
    th0 = 0.2
    z0 = u_y * (1 + delta) - ru * (1 - math.sin(th0 + dl))  # max of z0 + R(sin - sin0)
    dth, side = ds.stick_levels_closed(z0, u_y, ru, math.cos(dl), math.sin(dl), dl, th0,
                                       math.sin(th0), math.cos(th0))
    if delta < 0:
        assert dth == math.inf
    else:
        assert side == 1.0
        peak = math.pi / 2 - (th0 + dl)
        assert dth == pytest.approx(peak, abs=4 * math.sqrt(delta * u_y / ru) + 1e-12)
        assert dth <= peak


def test_stuck_closed_forms_agree_with_the_search():
    """The one-rate closed forms of a stuck spring against the never-skip search."""
    rng = np.random.default_rng(7)
    dm = dp.damper(0.0)
    for _ in range(200):
        a, a_A, om = rng.uniform(0.2, 3.0), rng.uniform(0.0, 2.0), rng.uniform(0.1, 1.5)
        dphi, th0 = rng.uniform(0, 2 * math.pi, 2)
        u_y = rng.uniform(0.1, 2.0)
        z0 = rng.uniform(-0.99, 0.99) * u_y
        ru, cdu, sdu, dl = ds.stick_rate_form(a, a_A, True, math.cos(dphi), math.sin(dphi))
        sth, cth = math.sin(th0), math.cos(th0)
        sps, cps = math.sin(th0 + dphi), math.cos(th0 + dphi)
        dth, side = ds.stick_levels_closed(z0, u_y, ru, cdu, sdu, dl, th0, sth, cth)
        up, dn, up_can, dn_can = ds.stick_levels(dm, z0, u_y, a, om, sth, cth, a_A, om, sps,
                                                 cps)
        s, stt, k, _ = ds.first_of(up, up_can, dn, dn_can, 0.0, 40.0 / om, 1e-13)
        if dth == math.inf:
            assert stt == dp.Z_HORIZON
        else:
            assert stt == dp.Z_ROOT and s == pytest.approx(dth / om, abs=1e-9)
            assert (k == 1) == (side > 0)
        for rho in (1.0, -1.0):
            d_end = ds.stick_unyield_closed(rho, ru, cdu, sdu, sth, cth)
            sg, base = ds.stick_unyield(dm, rho, a, om, sth, cth, a_A, om, sps, cps)
            if base <= 1e-9:
                continue
            s, stt, _, _ = dp.find_zero_call(sg, 0.0, 40.0 / om, 1e-13)
            assert stt == dp.Z_ROOT and s == pytest.approx(d_end / om, abs=1e-9)


def test_alpha_zero_runs_on_the_engine():
    """alpha = 0 (no oscillator while yielding) is left to the engine, with the same fields."""
    tr = simulate(3.0, 0.5, 0.5, 60.0, alpha=0.0, u_y=0.3, zeta=0.1)
    assert tr.n_vrel_evals == 0 and {"yield_start", "yield_end"} <= set(tr.events["kind"])
    assert tuple(PWL_EVENT_NAMES[3:]) == ("yield_start", "yield_end")
    assert (kern.EV_YIELD_START, kern.EV_YIELD_END) == (3, 4)


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(a=st.floats(0.5, 6.0), Om=st.floats(0.1, 1.5), eta=st.floats(0.1, 0.9),
       alpha=st.floats(0.05, 0.9), u_y=st.floats(0.05, 2.0), zeta=st.floats(0.0, 0.5),
       a_A=st.sampled_from([0.0, 0.5, 1.0]), ratio=st.sampled_from([1.0, 1.7]),
       z0=st.floats(-0.9, 0.9))
def test_property_fast_path_is_the_engine(a, Om, eta, alpha, u_y, zeta, a_A, ratio, z0):
    """Random points: the fast path's events are the engine's (kinds, times to 1e-9)."""
    kw = dict(alpha=alpha, u_y=u_y, zeta=zeta, a_A=a_A, Omega_A=ratio * Om, z0=z0 * u_y)
    system = System(a, Om, eta, **kw)
    t_end = 4 * 2 * math.pi / Om
    tr = simulate(system, t_end)
    eng = run_pwl(system, _request(Om, t_end))
    _assert_same_events(tr.events, eng.events, t_tol=1e-9, y_tol=1e-8)
