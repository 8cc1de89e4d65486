"""Continuation of the yielding spring's orbits on the section of (x, v, z), against truths.

Truths that do not rest on the continuation code:

* fixed points: every branch point's ``P^p(y) - y`` from a fresh ``simulate`` run,
  and a few from the slow reference ``tests/reference_hysteretic.py`` (solve_ivp,
  no code of the package);
* multipliers: central differences of the map (``simulate`` runs), and at
  ``alpha -> 1`` the paper's kernel's own monodromy of the linear orbit;
* the yield graze: at it the yielding phases vanish, so the orbit is an orbit of
  the linear spring (the plastic part only shifts it; the symmetric cycle is not
  shifted); at (a, Omega, eta) = (10, 0.9, 1/3) that is the symmetric sliding
  cycle, which reverses at ``x = 0`` with ``|v| = eta |tan(pi / (2 Omega))|`` and
  then slides about ``x = eta``: its peak is ``eta (1 + 1/|cos(pi / (2 Omega))|)``
  (``docs/physics.md``), the ``u_y`` of the graze for every ``alpha``;
* a reversal that swaps order with a yield end: both at ``v = 0``, the instant the
  support stands still (forcing phase pi/2 mod pi);
* ``alpha -> 1`` at fixed ``u_y``: the orbit tends to the linear model's, at a rate
  proportional to ``1 - alpha``.
"""

import math

import numpy as np
import pytest
from reference_hysteretic import reference_run

from stickslip import System, simulate
from stickslip.continuation import BIFURCATIONS, ContinuationError, continue_orbit
from stickslip.continuation.hysteretic_orbit import HystereticModel
from stickslip.continuation.orbit import Model
from stickslip.model.params import ParameterError

A, OMEGA, ETA = 10.0, 0.9, 1.0 / 3.0  # the ledger's yielding 1-cycle (future_hysteretic)
SPRING = {"alpha": 0.1, "u_y": 1.0}
FLAG = {v: k for k, v in BIFURCATIONS.items()}
T = 2 * math.pi / OMEGA


@pytest.fixture(scope="module")
def u_y_branch():
    """The yielding 1-cycle continued in u_y from 1 until it stops yielding."""
    return continue_orbit(A, OMEGA, ETA, parameter="u_y", stop=2.5, max_step=0.1, **SPRING)


def _state(ds, i):
    return np.array([float(ds.x[i]), float(ds.v[i]), float(ds.z[i])])


def _image(y, q):
    tr = simulate(A, OMEGA, ETA, T, x0=y[0], v0=y[1], z0=y[2], alpha=q["alpha"], u_y=q["u_y"],
                  outputs=(), as_xarray=False)
    fs = tr.final_state
    return np.array([fs["x"], fs["v"], fs["z"]])


def _linear_cycle():
    """The linear model's 1-cycle at (A, OMEGA, ETA): its section point (paper's kernel)."""
    tr = simulate(A, OMEGA, ETA, 400 * T, outputs=("strobe",), strobe_phase=0.0,
                  as_xarray=False)
    return np.array([tr.strobe["x"][-1], tr.strobe["v"][-1]])


def test_every_point_of_the_u_y_branch_is_an_orbit(u_y_branch):
    ds = u_y_branch
    assert ds.sizes["step"] > 20 and ds.sizes["multiplier"] == 3
    assert np.all(ds.residual.values <= 1e-10)
    assert set("".join(ds.signature.values)) <= set("SERYU")
    assert all("Y" in s and "U" in s for s in ds.signature.values)
    # the orbit's section points are its images: p = 1, the first is the point itself
    np.testing.assert_array_equal(ds.z_orbit.values[:, 0], ds.z.values)


def test_branch_points_are_orbits_of_the_independent_reference(u_y_branch):
    ds = u_y_branch
    # (away from the coincidence and the graze, where the reference's event location
    # next to a near-simultaneous event or a vanishing phase is looser than 1e-8)
    for target in (1.0, 1.3, 2.0):
        i = int(np.argmin(np.abs(ds.u_y.values - target)))
        y, uy = _state(ds, i), float(ds.u_y[i])
        run = reference_run(A, OMEGA, ETA, T, x0=y[0], v0=y[1], z0=y[2], u_y=uy,
                            alpha=SPRING["alpha"])
        x, v, z, _, _ = run.state(T)
        assert max(abs(x - y[0]), abs(v - y[1]), abs(z - y[2])) <= 1e-8, (i, uy)


def test_multipliers_are_those_of_the_map_by_finite_differences(u_y_branch):
    ds = u_y_branch
    # (not at the graze, where the map is not smooth: a step of z or v there ends the
    # yielding phase or makes it longer)
    for target in (1.0, 1.3, 2.0):
        i = int(np.argmin(np.abs(ds.u_y.values - target)))
        y, uy = _state(ds, i), float(ds.u_y[i])
        q = {"alpha": SPRING["alpha"], "u_y": uy}
        h = 1e-6
        fd = np.column_stack([(_image(y + h * e, q) - _image(y - h * e, q)) / (2 * h)
                              for e in np.eye(3)])
        m = HystereticModel({"a": A, "Omega": OMEGA, "eta": ETA, "zeta": 0.0, **q, "z0": 0.0},
                            "u_y", 1)
        exact = m.evaluate(y, uy).monodromy
        np.testing.assert_allclose(exact, fd, atol=1e-7 * (1 + np.abs(fd).max()))
        mu_fd = np.sort_complex(np.linalg.eigvals(fd))[::-1]
        mu = ds.multiplier_real.values[i] + 1j * ds.multiplier_imag.values[i]
        np.testing.assert_allclose(np.abs(mu), np.abs(mu_fd), atol=1e-6)
        # a yield start sets z = +-u_y whatever z was: the map forgets z, one multiplier 0
        assert np.min(np.abs(mu)) <= 1e-9


def test_the_branch_ends_at_the_yield_graze_where_the_linear_peak_is_u_y(u_y_branch):
    ds = u_y_branch
    last = ds.sizes["step"] - 1
    assert int(ds.bifurcation[last]) == FLAG["grazing"]
    assert ds.event_boundary.values[last] in ("yield_start", "yield_graze")
    assert "event-structure boundary" in ds.attrs["end_reason"]
    u_star = ETA * (1.0 + 1.0 / abs(math.cos(math.pi / (2 * OMEGA))))
    assert abs(float(ds.u_y[last]) - u_star) <= 1e-9
    # there the orbit is the linear spring's own, with no plastic offset: z = x
    y = _state(ds, last)
    np.testing.assert_allclose(y[:2], _linear_cycle(), atol=1e-8)
    assert abs(y[2] - y[0]) <= 1e-8
    # a direct evaluation: the peak |z| over the orbit reaches u_y, the yielding phases last
    # next to nothing
    tr = simulate(A, OMEGA, ETA, T, x0=y[0], v0=y[1], z0=y[2], u_y=float(ds.u_y[last]),
                  alpha=SPRING["alpha"], sample_times=np.linspace(0.0, T, 20001),
                  outputs=("events", "dense"), as_xarray=False)
    assert abs(np.max(np.abs(tr.dense["z"])) - float(ds.u_y[last])) <= 1e-7
    ev = tr.events
    starts, ends = ev["t"][ev["kind"] == "yield_start"], ev["t"][ev["kind"] == "yield_end"]
    assert starts.size == 2 and np.all(np.abs(ends - starts) <= 1e-4)
    # before it the orbit yields for a finite time
    tr0 = simulate(A, OMEGA, ETA, T, x0=float(ds.x[0]), v0=float(ds.v[0]), z0=float(ds.z[0]),
                   **SPRING, as_xarray=False)
    ev0 = tr0.events
    assert np.min(ev0["t"][ev0["kind"] == "yield_end"] - ev0["t"][ev0["kind"] == "yield_start"]) \
        > 0.1


def test_a_reversal_and_a_yield_end_swap_order_when_the_support_stands_still(u_y_branch):
    ds = u_y_branch
    at = np.flatnonzero(ds.event_boundary.values == "coincidence")
    assert at.size == 1
    i = int(at[0])
    assert int(ds.bifurcation[i]) == FLAG["signature_change"]
    before, after = ds.signature.values[i - 1], ds.signature.values[i + 1]
    assert "RU" in before + before and "UR" in after + after and "RU" not in after + after
    y, uy = _state(ds, i), float(ds.u_y[i])
    tr = simulate(A, OMEGA, ETA, T, x0=y[0], v0=y[1], z0=y[2], u_y=uy, alpha=SPRING["alpha"],
                  as_xarray=False)
    ev = tr.events
    rev = ev["t"][ev["kind"] == "reversal"]
    end = ev["t"][ev["kind"] == "yield_end"]
    assert np.all(np.abs(rev - end) <= 1e-9)
    phase = np.mod(OMEGA * rev, math.pi)
    np.testing.assert_allclose(phase, math.pi / 2, atol=1e-9)


def test_the_alpha_branch_ends_where_its_reversal_turns_into_a_stick_start():
    """From alpha = 0.1 the 1-cycle's reversal nears |f_req| = eta: the branch ends on
    that boundary, located; the reference there reverses at |f_req| = eta, and just past
    it sticks instead."""
    ds = continue_orbit(A, OMEGA, ETA, parameter="alpha", stop=0.99, **SPRING)
    assert ds.attrs["end_reason"].startswith("event-structure boundary (reversal)")
    assert float(ds.margin_reversal[-1]) < 1e-9
    y, al = _state(ds, -1), float(ds.alpha[-1])
    kw = dict(x0=y[0], v0=y[1], z0=y[2], u_y=SPRING["u_y"])
    ref = reference_run(A, OMEGA, ETA, T, alpha=al, **kw)
    rev = [e for e in ref.events if e[1] == "reversal"]
    assert len(rev) == 2
    for t, _, x, _, z in rev:  # f_req = x_B'' + r with x_A = 0
        f = -A * OMEGA**2 * math.sin(OMEGA * t) + al * x + (1 - al) * z
        assert abs(abs(f) - ETA) <= 1e-8
    past = reference_run(A, OMEGA, ETA, T, alpha=al + 1e-6, **kw)
    assert past.kinds(drop_yield=True)[0] == "stick_start"


def test_alpha_to_one_tends_to_the_linear_orbit():
    ds = continue_orbit(A, OMEGA, ETA, parameter="alpha", stop=1 - 1e-6, alpha=0.99, u_y=1.0)
    assert ds.attrs["end_reason"] == "stop reached"
    assert np.all(ds.residual.values <= 1e-10)
    lin = _linear_cycle()
    gap = np.hypot(ds.x.values - lin[0], ds.v.values - lin[1])
    rate = gap / (1.0 - ds.alpha.values)
    assert gap[-1] <= 1e-4
    assert np.ptp(rate) <= 0.1 * rate.mean()  # the distance is proportional to 1 - alpha
    # the multipliers of (x, v) tend to the linear orbit's, from the paper's kernel
    m = Model({"a": A, "Omega": OMEGA, "eta": ETA}, "a", 1)
    mu_lin = np.sort(np.abs(np.linalg.eigvals(m.evaluate(lin, A).monodromy)))
    mu = np.sort(np.hypot(ds.multiplier_real.values[-1], ds.multiplier_imag.values[-1]))
    np.testing.assert_allclose(mu[1:], mu_lin, atol=1e-4)
    assert mu[0] <= 1e-9


def test_an_orbit_that_never_yields_is_refused():
    with pytest.raises(ContinuationError, match="never yields"):
        continue_orbit(A, 0.6, ETA, parameter="u_y", stop=1.5, **SPRING)


def test_a_system_with_a_yielding_spring():
    ds = continue_orbit(System(A, OMEGA, ETA, **SPRING), parameter="u_y", stop=1.05)
    assert ds.attrs["end_reason"] == "stop reached"
    assert float(ds.u_y[-1]) == 1.05 and ds.attrs["alpha"] == 0.1


@pytest.mark.parametrize("kw, text", [
    ({"parameter": "beta", **SPRING}, "parameter must be one of"),
    ({"parameter": "u_y", "alpha": 1.0, "u_y": 1.0}, "alpha (post-yield"),
    ({"parameter": "u_y", "alpha": -0.1, "u_y": 1.0}, "alpha (post-yield"),
    ({"parameter": "alpha", "alpha": 0.1, "u_y": 0.0}, "u_y (yield displacement"),
    ({"parameter": "alpha", "alpha": 0.1, "u_y": math.inf}, "u_y (yield displacement"),
    ({"parameter": "alpha", "stop": 1.0, **SPRING}, "stop (the end value of alpha)"),
    ({"parameter": "u_y", "stop": -1.0, **SPRING}, "stop (the end value of u_y)"),
    ({"parameter": "u_y", "stop": 1.0, **SPRING}, "stop must differ"),
    ({"parameter": "u_y", "z0": 2.0, **SPRING}, "z0 (initial plastic state)"),
    ({"parameter": "u_y", "a_A": 0.5, **SPRING}, "unknown model keyword(s) ['a_A']"),
    ({"parameter": "u_y", "alpha": 0.1}, "u_y (yield displacement u_y/x_s) is required"),
    ({"parameter": "alpha", "u_y": 1.0}, "alpha (post-yield stiffness ratio"),
    ({"parameter": "u_y", "period": 0, **SPRING}, "period must be an integer"),
])
def test_bad_input_is_one_line_naming_the_parameter(kw, text):
    kw = {"stop": 1.5, **kw}
    with pytest.raises(ParameterError) as err:
        continue_orbit(A, OMEGA, ETA, **kw)
    assert text in str(err.value) and "\n" not in str(err.value)


@pytest.fixture(scope="module")
def slow_branch():
    """The 1-cycle at Omega = 0.09 (stick, stick end, yield start, yield end, twice a period)
    continued in u_y through the point where a stick start turns into a reversal."""
    return continue_orbit(A, 0.09, ETA, parameter="u_y", stop=1.05, max_step=0.1, **SPRING)


def _f_req(ev, Omega, alpha):
    """The force needed to stick at the events: x_B'' + alpha x + (1 - alpha) z."""
    return -A * Omega**2 * np.sin(Omega * ev["t"]) + alpha * ev["x"] + (1 - alpha) * ev["z"]


def test_the_yield_graze_margin_is_the_stuck_spring_s_extremum(slow_branch):
    ds, Om = slow_branch, 0.09
    y = _state(ds, 0)
    T9 = 2 * math.pi / Om
    tr = simulate(A, Om, ETA, 2 * T9, x0=y[0], v0=y[1], z0=y[2], **SPRING, as_xarray=False)
    ev = tr.events
    # stuck and elastic, z' = x_B' = a Omega cos(Omega t): z's extrema at Omega t = pi/2 mod pi
    cand = []
    for i in np.flatnonzero(ev["kind"][:-1] == "stick_start"):
        t0, t1 = ev["t"][i], ev["t"][i + 1]
        assert ev["kind"][i + 1] == "stick_end"
        if t0 >= T9:
            continue
        k = np.arange(math.ceil((Om * t0 - math.pi / 2) / math.pi),
                      math.floor((Om * t1 - math.pi / 2) / math.pi) + 1)
        cand.extend((math.pi / 2 + k * math.pi) / Om)
    assert cand
    run = simulate(A, Om, ETA, 2 * T9, x0=y[0], v0=y[1], z0=y[2], **SPRING,
                   sample_times=np.array(sorted(cand)), as_xarray=False)
    direct = SPRING["u_y"] - np.max(np.abs(run.dense["z"]))
    # (the free oscillations of the sliding phases after each yield end touch the yield
    # surface again and again: no boundary, left out)
    assert abs(float(ds.margin_yield_graze[0]) - direct) <= 1e-12


def test_a_stick_start_that_turns_into_a_reversal_is_located(slow_branch):
    ds, Om = slow_branch, 0.09
    at = np.flatnonzero(ds.event_boundary.values == "stick_start")
    assert at.size == 1 and ds.attrs["end_reason"] == "stop reached"
    i = int(at[0])
    assert int(ds.bifurcation[i]) == FLAG["signature_change"]
    assert ds.signature.values[0] == "SEYUSEYU" and ds.signature.values[-1] == "RSEYURSEYU"
    assert np.all(ds.residual.values <= 1e-10)
    # there the block reaches the support with exactly the force it can hold: |f_req| = eta
    y, uy = _state(ds, i), float(ds.u_y[i])
    tr = simulate(A, Om, ETA, 2 * math.pi / Om, x0=y[0], v0=y[1], z0=y[2], u_y=uy,
                  alpha=SPRING["alpha"], as_xarray=False)
    ev = tr.events[tr.events["kind"] == "stick_start"]
    f = _f_req(ev, Om, SPRING["alpha"])
    assert ev.size == 2 and np.all(np.abs(np.abs(f) - ETA) <= 1e-10)
    # before it the margin is finite (the stick starts hold with room to spare)
    assert float(ds.margin_stick_start[0]) > 0.04


def test_the_test_functions_on_three_multipliers_are_the_two_by_two_forms():
    """A 3 x 3 monodromy that forgets z (a zero row and column, as after a yield start)
    has the test functions of its 2 x 2 block: 1 -+ tr + det and, on a complex pair,
    det - 1."""
    from stickslip.continuation.branch import _Point, _tests

    rng = np.random.default_rng(3)
    for _ in range(20):
        M2 = rng.normal(size=(2, 2))
        M3 = np.zeros((3, 3))
        M3[:2, :2] = M2
        t = rng.normal(size=4)
        # (the fold's test is the tangent's parameter component, the last of either)
        two, three = (_tests(_Point(np.zeros(n + 1), M, tn, 0, 0.0, None)) for n, M, tn in
                      ((2, M2, t[[0, 1, 3]]), (3, M3, t)))
        for k in ("fold", "branch_point", "period_doubling"):
            assert three[k] == pytest.approx(two[k], abs=1e-12)
        assert (math.isnan(three["neimark_sacker"]) == math.isnan(two["neimark_sacker"]))
        if not math.isnan(two["neimark_sacker"]):
            assert three["neimark_sacker"] == pytest.approx(two["neimark_sacker"], abs=1e-12)
