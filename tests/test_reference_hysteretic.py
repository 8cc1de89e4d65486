"""Checks of the hysteretic-spring reference (``tests/reference_hysteretic.py``) itself.

* the linear limits (``u_y = inf``, or ``alpha = 1`` with the yield events left out)
  reproduce today's trusted :func:`stickslip.simulate` event by event;
* elastic-perfectly-plastic and bilinear free vibration (no friction, ``eta = 0``) and
  the block dragged by B through the play operator (sticking for ever) against closed
  forms derived here;
* the energy balance (input = friction + hysteretic + damping + change of energy) to the
  integrator's accuracy, the hysteretic energy by quadrature against its closed form
  ``(1 - alpha) u_y sum |Delta u|``, and against the area of the r-u loop over a settled
  cycle;
* the transition rules at every event of a run that sticks, slides and yields.
"""

import math

import numpy as np
import pytest
from reference_hysteretic import reference_run

from stickslip import simulate

PAPER = [  # (a, Omega, eta, extended keywords): the paper's points, a dashpot, support A
    (10.0, 0.6, 1 / 3, {}),
    (10.0, 0.09, 1 / 3, {}),
    (10.0, 0.6, 1 / 3, {"zeta": 0.1}),
    (10.0, 0.09, 1 / 3, {"zeta": 0.05, "a_A": 2.0, "Omega_A": 0.13}),
]


def _check_same_events(ref, tr, atol=1e-9):
    assert ref.kinds(drop_yield=True) == list(tr.events["kind"])
    np.testing.assert_allclose(ref.times(drop_yield=True), tr.events["t"], rtol=0, atol=atol)
    x = [e[2] for e in ref.events if e[1] not in ("yield_start", "yield_end")]
    np.testing.assert_allclose(x, tr.events["x"], rtol=0, atol=atol)


@pytest.mark.parametrize("a,Om,eta,kw", PAPER)
def test_linear_spring_limit_reproduces_simulate(a, Om, eta, kw):
    """u_y = inf (any alpha: z = u, r = u) is today's model: same events to 1e-9."""
    t_end = 2 * 2 * math.pi / Om
    tr = simulate(a, Om, eta, t_end, **kw)
    assert tr.events.size >= 4
    _check_same_events(reference_run(a, Om, eta, t_end, alpha=0.4, **kw), tr)


@pytest.mark.parametrize("a,Om,eta,kw", PAPER[::2])
def test_alpha_one_reproduces_simulate_whatever_z_does(a, Om, eta, kw):
    """alpha = 1 with a finite u_y: z yields, r = u does not see it."""
    t_end = 2 * 2 * math.pi / Om
    ref = reference_run(a, Om, eta, t_end, alpha=1.0, u_y=0.3, **kw)
    assert "yield_start" in ref.kinds()
    _check_same_events(ref, simulate(a, Om, eta, t_end, **kw))


def test_simulate_from_a_moved_start_and_phase():
    """x0, v0 and phase0 enter as in simulate."""
    kw = {"x0": 0.4, "v0": -1.0, "phase0": 1.1}
    t_end = 30.0
    _check_same_events(reference_run(10.0, 0.6, 1 / 3, t_end, **kw),
                       simulate(10.0, 0.6, 1 / 3, t_end, **kw))


# ---------------------------------------------------------------------------
# Closed forms: free vibration without friction (eta = 0: B's motion does not reach the
# block; the reversals at v = x_B' change nothing)
# ---------------------------------------------------------------------------

def _yield_events(ref):
    return [(t, k, x, v, z) for t, k, x, v, z in ref.events
            if k in ("yield_start", "yield_end")]


def test_epp_free_vibration_closed_form():
    """alpha = 0 from u = 0, u' = V > u_y: elastic to u_y at tau1 = asin(u_y / V), then
    u'' = -u_y until u' = 0 at tau2 = tau1 + sqrt(V^2 - u_y^2) / u_y, u_max =
    (V^2 + u_y^2) / (2 u_y); E_h = (V^2 - u_y^2) / 2 (all the energy above u_y^2/2)."""
    V, uy = 2.0, 0.5
    t1 = math.asin(uy / V)
    t2 = t1 + math.sqrt(V * V - uy * uy) / uy
    ref = reference_run(0.3, 0.37, 0.0, t2 + 2.0, alpha=0.0, u_y=uy, v0=V)
    ev = _yield_events(ref)
    assert [k for _, k, *_ in ev] == ["yield_start", "yield_end"]
    assert abs(ev[0][0] - t1) < 1e-10 and abs(ev[1][0] - t2) < 1e-10
    assert abs(ev[1][2] - (V * V + uy * uy) / (2 * uy)) < 1e-10
    assert abs(ev[1][4] - uy) < 1e-12
    e = ref.energies()
    assert abs(e["hysteretic"] - (V * V - uy * uy) / 2) < 1e-10
    # afterwards an elastic oscillation of amplitude u_y about u_max - u_y
    t = t2 + 1.3
    x, v, z, r, _ = ref.state(t)
    assert abs(x - (ev[1][2] - uy + uy * math.cos(1.3))) < 1e-10
    assert abs(r - z) < 1e-15 and abs(z - (x - ev[1][2] + uy)) < 1e-10


def test_bilinear_free_vibration_closed_form():
    """0 < alpha < 1: yielding u'' + alpha u + (1 - alpha) u_y = 0 from (u_y, v1),
    v1 = sqrt(V^2 - u_y^2), ends at tan(sqrt(alpha) s) = v1 sqrt(alpha) / u_y with
    u_max = -(1 - alpha) u_y / alpha + sqrt((u_y / alpha)^2 + v1^2 / alpha); then elastic
    about u_e = (1 - alpha)(u_max - u_y) with amplitude A_e = u_max - u_e, yielding again
    (z = -u_y) at u = u_max - 2 u_y."""
    V, uy, al = 1.7, 0.6, 0.25
    t1 = math.asin(uy / V)
    v1 = math.sqrt(V * V - uy * uy)
    w = math.sqrt(al)
    t2 = t1 + math.atan(v1 * w / uy) / w
    umax = -(1 - al) * uy / al + math.hypot(uy / al, v1 / w)
    ue = (1 - al) * (umax - uy)
    Ae = umax - ue
    t3 = t2 + math.acos((umax - 2 * uy - ue) / Ae)
    ref = reference_run(0.3, 0.37, 0.0, t3 + 0.5, alpha=al, u_y=uy, v0=V)
    ev = _yield_events(ref)
    assert [k for _, k, *_ in ev] == ["yield_start", "yield_end", "yield_start"]
    np.testing.assert_allclose([e[0] for e in ev], [t1, t2, t3], rtol=0, atol=1e-10)
    assert abs(ev[1][2] - umax) < 1e-10 and abs(ev[2][2] - (umax - 2 * uy)) < 1e-10
    assert abs(ev[2][3] + Ae * math.sin(t3 - t2)) < 1e-10
    assert abs(ref.energies(t3)["hysteretic"] - (1 - al) * uy * (umax - uy)) < 1e-10


# ---------------------------------------------------------------------------
# Closed form: B drags the block (sticking for ever), the spring runs the play operator
# ---------------------------------------------------------------------------

STICK = {"a": 0.8, "Om": 0.5, "eta": 0.5, "alpha": 0.2, "u_y": 0.3}


def _dragged(periods):
    p = STICK
    return reference_run(p["a"], p["Om"], p["eta"], periods * 2 * math.pi / p["Om"],
                         alpha=p["alpha"], u_y=p["u_y"], v0=p["a"] * p["Om"])


def test_dragged_block_runs_the_play_operator():
    """From rest on B (v0 = a Omega) with |f_req| <= a Omega^2 + alpha a + (1 - alpha) u_y
    < 1 the block sticks for ever, u = a sin(Omega tau); z yields at Omega tau =
    asin(u_y / a), stops yielding at pi/2, yields again at pi - asin(1 - 2 u_y / a), stops
    at 3 pi / 2, yields at 2 pi - asin(1 - 2 u_y / a), ..."""
    p = STICK
    a, Om, uy, al = p["a"], p["Om"], p["u_y"], p["alpha"]
    assert a * Om * Om + al * a + (1 - al) * uy < 1
    ref = _dragged(2)
    assert set(ref.kinds()) == {"yield_start", "yield_end"}
    b = math.asin(1 - 2 * uy / a)
    th = [math.asin(uy / a), math.pi / 2, math.pi - b, 1.5 * math.pi, 2 * math.pi - b,
          2.5 * math.pi, 3 * math.pi - b, 3.5 * math.pi, 4 * math.pi - b]
    assert ref.kinds() == ["yield_start", "yield_end"] * 4 + ["yield_start"]
    np.testing.assert_allclose(ref.times(), np.array(th) / Om, rtol=0, atol=1e-10)
    np.testing.assert_allclose([e[4] for e in ref.events], [uy, uy, -uy, -uy] * 2 + [uy],
                               rtol=0, atol=1e-12)
    for t in np.linspace(0.1, 20.0, 37):
        x, v, z, r, stuck = ref.state(t)
        assert stuck and abs(x - a * math.sin(Om * t)) < 1e-12
        assert abs(v - a * Om * math.cos(Om * t)) < 1e-12
        assert abs(z) <= uy and abs(r - (al * x + (1 - al) * z)) < 1e-15


def test_dragged_block_hysteretic_energy_is_the_parallelogram():
    """Per settled cycle E_h = (1 - alpha) 4 u_y (a - u_y) (the r-u parallelogram), it is
    all the input (nothing slides, no dashpot), and the loop's area says the same."""
    p = STICK
    a, Om, uy, al = p["a"], p["Om"], p["u_y"], p["alpha"]
    T = 2 * math.pi / Om
    ref = _dragged(3)
    e1, e2 = ref.energies(T), ref.energies(2 * T)
    cycle = (1 - al) * 4 * uy * (a - uy)
    assert abs(e2["hysteretic"] - e1["hysteretic"] - cycle) < 1e-10
    assert abs(e2["input"] - e1["input"] - cycle) < 1e-10
    assert e2["friction"] == 0.0
    assert abs(_loop_area(ref, T, 2 * T) - cycle) < 1e-6


# ---------------------------------------------------------------------------
# Energy
# ---------------------------------------------------------------------------

MIXED = [  # slide + yield; stick + slide + yield; EPP with a dashpot; x_A = x_B
    (10.0, 0.6, 1 / 3, {"alpha": 0.3, "u_y": 1.0}),
    (10.0, 0.09, 1 / 3, {"alpha": 0.2, "u_y": 0.5}),
    (10.0, 0.6, 1 / 3, {"alpha": 0.0, "u_y": 0.7, "zeta": 0.05}),
    (3.0, 0.6, 1 / 3, {"alpha": 0.3, "u_y": 0.5, "a_A": 3.0}),
]


@pytest.mark.parametrize("a,Om,eta,kw", MIXED)
def test_energy_balance_and_hysteretic_closed_form(a, Om, eta, kw):
    """input = friction + hysteretic + damping + Delta E to 1e-10 of the input, and the
    hysteretic quadrature equals (1 - alpha) u_y sum |Delta u| over the yielding phases."""
    ref = reference_run(a, Om, eta, 3 * 2 * math.pi / Om, **kw)
    assert "yield_start" in ref.kinds()
    e = ref.energies()
    gap = e["input"] - e["friction"] - e["hysteretic"] - e["damping"] - (e["energy"] - e["energy0"])
    assert abs(gap) < 1e-10 * max(1.0, abs(e["input"]))
    assert e["hysteretic"] > 0 and e["friction"] >= 0 and e["damping"] >= 0
    assert abs(e["hysteretic"] - ref.hysteretic_closed) < 1e-10 * max(1.0, e["hysteretic"])


def _loop_area(ref, t0, t1, n=20001):
    """Trapezoid int r du over [t0, t1] from the dense output."""
    ts = np.linspace(t0, t1, n)
    st = [ref.state(t) for t in ts]
    u = np.array([s[0] for s in st]) - np.array([ref.model.A(t)[0] for t in ts])
    r = np.array([s[3] for s in st])
    return float(np.sum(0.5 * (r[1:] + r[:-1]) * np.diff(u)))


def test_hysteretic_energy_is_the_loop_area_over_a_settled_cycle():
    """EPP spring with a dashpot, a = 10, Omega = 0.6: after 8 periods the cycle is
    settled (state repeats to 1e-12); the r-u loop's area equals E_h over the period."""
    a, Om, eta, kw = MIXED[2]
    T = 2 * math.pi / Om
    ref = reference_run(a, Om, eta, 9 * T, **kw)
    s8, s9 = np.array(ref.state(8 * T)[:3]), np.array(ref.state(9 * T)[:3])
    assert np.max(np.abs(s9 - s8)) < 1e-12
    dE_h = ref.energies(9 * T)["hysteretic"] - ref.energies(8 * T)["hysteretic"]
    assert dE_h > 0.01
    assert abs(_loop_area(ref, 8 * T, 9 * T) - dE_h) < 1e-6 * dE_h


# ---------------------------------------------------------------------------
# The transition rules at every event
# ---------------------------------------------------------------------------

def test_every_event_obeys_its_rule():
    """Stick starts at |f_req| <= eta, reversals at |f_req| > eta (both at v_rel = 0),
    stick ends at |f_req| = 1, yield starts at |z| = u_y with z u' > 0, yield ends at
    u' = 0; z stays within [-u_y, u_y] and yields only at the bound."""
    a, Om, eta, kw = MIXED[1]
    ref = reference_run(a, Om, eta, 2 * 2 * math.pi / Om, **kw)
    m = ref.model
    kinds = set(ref.kinds())
    assert kinds == {"stick_start", "stick_end", "yield_start", "yield_end"}
    for t, k, x, v, z in ref.events:
        _, uB, _, _ = m.B(t)
        fr = m.f_req(t, x, z)
        if k in ("stick_start", "reversal", "stick_end"):
            assert abs(v - uB) < 1e-9
        if k == "stick_start":
            assert abs(fr) <= eta
        elif k == "reversal":
            assert abs(fr) > eta
        elif k == "stick_end":
            assert abs(abs(fr) - 1) < 1e-9
        elif k == "yield_start":
            du = ref.state(t + 1e-6)[1] - m.A(t)[1]
            assert abs(abs(z) - kw["u_y"]) < 1e-12 and z * du > 0
        else:
            assert abs(v - m.A(t)[1]) < 1e-9
    for t in np.linspace(0, 2 * 2 * math.pi / Om, 400):
        assert abs(ref.state(t)[2]) <= kw["u_y"] * (1 + 1e-12)


def test_coincident_slide_end_and_yield_end():
    """x_A = x_B: u' = v_rel, so every reversal while yielding is a yield end too (both
    recorded on one instant), and the spring never yields with u' against z."""
    a, Om, eta, kw = MIXED[3]
    ref = reference_run(a, Om, eta, 3 * 2 * math.pi / Om, **kw)
    ev = ref.events
    ends = [i for i, e in enumerate(ev) if e[1] == "yield_end"]
    assert len(ends) >= 4
    for i in ends:
        assert ev[i - 1][1] in ("reversal", "stick_start") and ev[i - 1][0] == ev[i][0]
    for _t0, _t1, s, u0, u1 in ref.yield_phases:
        assert s * (u1 - u0) > 0
