"""The hysteretic spring's classifier on the section of (x, v, z), against independent truths.

The exact Jacobians (``kernels/pwl/tangent.py``) against central differences of the
engine's section map run through ``simulate`` (no tangent code); the limit of a spring
that never yields against the linear classifier; the future-work claim's yielding
cycle against ``simulate``; bad input before any run; a batch against its points.
"""

import math

import numpy as np
import pytest
import xarray as xr

from stickslip import System, attractors, classify, simulate
from stickslip.analysis import hysteretic_classification as hc
from stickslip.analysis.classification import classify_batch
from stickslip.model.params import ParameterError
from stickslip.solve.pwl_tangent import restart_state, run_sections, system_parameters

A, ETA = 10.0, 1.0 / 3.0
CLAIM_SPRING = {"alpha": 0.1, "u_y": 1.0}  # claims ledger, future_hysteretic


def _map(a, om, y, periods, **spring):
    """The section map of forcing phase 0 over ``periods``, by ``simulate`` alone."""
    tr = simulate(a, om, ETA, periods * 2 * math.pi / om, x0=y[0], v0=y[1], z0=y[2],
                  outputs=(), **spring)
    fs = tr.final_state
    return np.array([fs["x"], fs["v"], fs["z"]])


def _section_state(a, om, n_periods, **spring):
    """The state (and phases) at forcing phase 0 after ``n_periods`` from rest."""
    par = system_parameters(System(a, om, ETA, **spring))
    r = run_sections(par, np.zeros(3), 0.0, 0.0, n_periods * 2 * math.pi / om, [],
                     tangent=False)
    y, _ = restart_state(par, r.final)
    return par, y, r.final


# section points away from grazes, elastic there; between them every event kind occurs
# (reversals and yields at Omega = 0.9; sticking, breaking loose, yielding while stuck
# and while sliding at the others); zeta = 0.05 at Omega = 0.09: undamped, the cycle
# there touches z = u_y (a free oscillation after a yield end returns to the same u)
FD_CASES = [
    (A, 0.9, CLAIM_SPRING, 2),
    (A, 0.9, CLAIM_SPRING, 60),
    (A, 0.3, {"alpha": 0.2, "u_y": 0.7}, 3),
    (A, 0.3, {"alpha": 0.2, "u_y": 0.7}, 60),
    (A, 0.09, {"zeta": 0.05, **CLAIM_SPRING}, 3),
    (A, 0.6, CLAIM_SPRING, 40),
]


@pytest.mark.parametrize("a,om,spring,n0", FD_CASES)
@pytest.mark.parametrize("periods", [1, 2])
def test_jacobian_against_central_differences(a, om, spring, n0, periods):
    par, y, fin = _section_state(a, om, n0, **spring)
    assert fin[5] == 0  # elastic at the section: every direction may be perturbed
    T = 2 * math.pi / om
    J = run_sections(par, y, 0.0, 0.0, periods * T, [periods * T]).jac[0]
    h = 1e-6
    fd = np.zeros((3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        fd[:, j] = (_map(a, om, y + e, periods, **spring)
                    - _map(a, om, y - e, periods, **spring)) / (2 * h)
    # central differences: O(h^2) truncation, ~1e-16 / h rounding of the events
    np.testing.assert_allclose(J, fd, atol=2e-8 * max(1.0, np.abs(fd).max()))


def test_jacobian_at_a_yielding_section_point_projects_dz():
    """A section point on the yield surface: dz only inward, and it is annihilated."""
    spring = {"alpha": 0.3, "u_y": 0.5}
    a, om = 4.0, 0.5
    par, y, fin = _section_state(a, om, 40, **spring)
    assert fin[5] == 1 and abs(y[2]) == 0.5  # yielding: z = rho u_y exactly
    T = 2 * math.pi / om
    J = run_sections(par, y, 0.0, 0.0, T, [T]).jac[0]
    assert np.all(J[:, 2] == 0.0)
    h = 1e-6
    inward = np.array([0.0, 0.0, -np.sign(y[2]) * h])
    one_sided = (_map(a, om, y + inward, 1, **spring) - _map(a, om, y, 1, **spring)) / h
    assert np.abs(one_sided).max() < 1e-4  # second order in dz (it re-yields at once)
    for j in (0, 1):
        e = np.zeros(3)
        e[j] = h
        fd = (_map(a, om, y + e, 1, **spring) - _map(a, om, y - e, 1, **spring)) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, atol=1e-7)


@pytest.mark.parametrize("om", [0.6, 0.09, 0.9, 0.99])
def test_spring_that_never_yields_is_the_linear_classifier(om):
    """alpha = 1 - 1e-9, u_y = 1e6: the exponents of the linear model, to 1e-8; the
    plastic offset z - u is then a family of orbits (the multiplier 1)."""
    lin = classify(A, om, ETA)
    hyst = classify(A, om, ETA, alpha=1 - 1e-9, u_y=1e6)
    assert (hyst.response, hyst.period, hyst.settled_by) == (lin.response, lin.period,
                                                             lin.settled_by)
    assert hyst.n_stick_per_period == lin.n_stick_per_period
    assert hyst.n_reversals_per_period == lin.n_reversals_per_period
    assert abs(hyst.lyapunov - lin.lyapunov) < 1e-8
    np.testing.assert_allclose(np.sort_complex(hyst.multipliers[:2]),
                               np.sort_complex(lin.multipliers), atol=1e-8)
    assert hyst.multipliers[2] == 1.0
    np.testing.assert_allclose(hyst.strobe.x, lin.strobe.x, atol=1e-7)
    np.testing.assert_allclose(hyst.strobe.v, lin.strobe.v, atol=1e-7)


def test_linear_spring_routes_to_the_linear_classifier_unchanged():
    ds = classify_batch(A, [0.6, 0.9], ETA, n_transient=50, n_record=40)
    for spring in ({"alpha": 1.0, "u_y": 2.0}, {"alpha": 0.3, "u_y": math.inf}):
        xr.testing.assert_identical(
            classify_batch(A, [0.6, 0.9], ETA, n_transient=50, n_record=40, **spring), ds)
        c = classify(A, 0.6, ETA, n_transient=50, n_record=40, **spring)
        ref = classify(A, 0.6, ETA, n_transient=50, n_record=40)
        for name, value in vars(ref).items():
            if name == "strobe":
                xr.testing.assert_identical(c.strobe, value)
            else:
                np.testing.assert_array_equal(getattr(c, name), value)


def test_claimed_yielding_cycle():
    """(10, 0.9, 1/3), alpha = 0.1, u_y = 1: one yielding cycle of period 1, stable; the
    located point is a fixed point of simulate's map, its multipliers those of the
    map's central-difference Jacobian."""
    ds = classify_batch(A, 0.9, ETA, **CLAIM_SPRING)
    c = classify(A, 0.9, ETA, **CLAIM_SPRING)
    assert c.response == "slide" and c.period == 1 and c.converged
    assert c.lyapunov < -0.5
    assert int(ds.period[0]) == 1 and float(ds.lyapunov[0]) == c.lyapunov
    y = np.array([float(ds[k][0]) for k in ("orbit_x", "orbit_v", "orbit_z")])
    np.testing.assert_allclose(_map(A, 0.9, y, 1, **CLAIM_SPRING), y, rtol=0, atol=1e-10)
    tr = simulate(A, 0.9, ETA, 2 * math.pi / 0.9, x0=y[0], v0=y[1], z0=y[2], **CLAIM_SPRING)
    assert "yield_start" in set(tr.events["kind"])
    h = 1e-6
    fd = np.zeros((3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        fd[:, j] = (_map(A, 0.9, y + e, 1, **CLAIM_SPRING)
                    - _map(A, 0.9, y - e, 1, **CLAIM_SPRING)) / (2 * h)
    mu_fd = np.sort(np.abs(np.linalg.eigvals(fd)))
    np.testing.assert_allclose(np.sort(np.abs(c.multipliers)), mu_fd, atol=1e-6)
    # the cycle is the same from other plastic states (a unique cycle)
    for z0 in (-0.5, 0.5):
        other = classify_batch(A, 0.9, ETA, z0=z0, **CLAIM_SPRING)
        yo = np.array([float(other[k][0]) for k in ("orbit_x", "orbit_v", "orbit_z")])
        np.testing.assert_allclose(yo, y, atol=1e-9)


@pytest.mark.parametrize("z0", [-0.5, 0.0, 0.5])
def test_elastic_cycle_is_the_linear_cycle_translated(z0):
    """While elastic, r = u + (1 - alpha) w: xi = x + (1 - alpha) w obeys the linear
    spring's equation, so the elastic cycle at Omega = 0.6 is the paper's cycle in
    (xi, v) for every plastic offset, with the paper's multipliers."""
    lin = classify(A, 0.6, ETA)
    c = classify(A, 0.6, ETA, z0=z0, **CLAIM_SPRING)
    np.testing.assert_allclose(np.sort_complex(c.multipliers[:2]),
                               np.sort_complex(lin.multipliers), atol=1e-9)
    assert abs(c.lyapunov - lin.lyapunov) < 1e-9
    w = c.strobe.z.values - c.strobe.x.values
    xi = c.strobe.x.values + (1 - CLAIM_SPRING["alpha"]) * w
    np.testing.assert_allclose(xi, lin.strobe.x.values, atol=1e-9)
    np.testing.assert_allclose(c.strobe.v.values, lin.strobe.v.values, atol=1e-9)


def test_elastic_cycle_keeps_its_offset():
    """Omega = 0.6: an elastic cycle (no yield start), one per plastic offset w = z - x;
    the multiplier 1 along the family and the other two inside the unit circle."""
    c = classify(A, 0.6, ETA, **CLAIM_SPRING)
    assert c.response == "slide" and c.period == 1
    assert c.multipliers[2] == 1.0 and np.abs(c.multipliers[:2]).max() < 1
    assert c.lyapunov < 0
    w = c.strobe.z.values - c.strobe.x.values
    assert np.ptp(w) < 1e-12  # conserved along the record


@pytest.mark.parametrize("kw,word", [
    ({"alpha": 1.5, "u_y": 1.0}, "alpha"), ({"alpha": -0.1, "u_y": 1.0}, "alpha"),
    ({"alpha": 0.1, "u_y": -1.0}, "u_y"), ({"alpha": 0.1, "u_y": math.nan}, "u_y"),
    ({"alpha": 0.1, "u_y": 1.0, "z0": 1.5}, "z0"),
    ({"alpha": 0.1, "u_y": 1.0, "n_record": 4}, "n_record"),
    ({"alpha": 0.1, "u_y": 1.0, "strobe_phase": 7.0}, "strobe_phase"),
    ({"alpha": 0.1, "u_y": 1.0, "x0": math.inf}, "x0"),
])
def test_bad_input_one_line_before_any_run(monkeypatch, kw, word):
    def boom(*args, **kwargs):
        raise AssertionError("a run started")

    monkeypatch.setattr(hc, "run_sections", boom)
    for call in (lambda: classify(A, 0.9, ETA, **kw),
                 lambda: classify_batch(A, [0.9, 0.6], ETA, **kw)):
        with pytest.raises(ParameterError) as err:
            call()
        msg = str(err.value)
        assert word in msg and "\n" not in msg


def test_batch_refuses_a_bad_point_among_good_ones(monkeypatch):
    monkeypatch.setattr(hc, "run_sections", None)
    with pytest.raises(ParameterError, match="alpha"):
        classify_batch(A, 0.9, ETA, alpha=[0.1, 2.0], u_y=1.0)


def test_batch_equals_a_loop_of_classify():
    oms = np.array([0.9, 0.6, 0.3])
    u_y = np.array([1.0, 1.0, 0.7])
    alpha = np.array([0.1, 0.1, 0.2])
    kw = {"n_transient": 100, "n_record": 50}
    ds = classify_batch(A, oms, ETA, alpha=alpha, u_y=u_y, **kw)
    for i, om in enumerate(oms):
        c = classify(A, om, ETA, alpha=alpha[i], u_y=u_y[i], **kw)
        assert ds.response.attrs["flag_meanings"].split()[int(ds.response[i])] == c.response
        assert int(ds.period[i]) == c.period
        assert float(ds.lyapunov[i]) == c.lyapunov
        assert int(ds.periods_simulated[i]) == c.periods_simulated
        assert int(ds.events_simulated[i]) == c.events_simulated
        assert float(ds.max_multiplier[i]) == (np.abs(c.multipliers).max()
                                               if np.all(np.isfinite(c.multipliers))
                                               else float(ds.max_multiplier[i]))
    np.testing.assert_array_equal(ds.u_y, u_y)


def test_mixed_batch_keeps_the_linear_points():
    kw = {"n_transient": 60, "n_record": 40}
    ds = classify_batch(A, 0.6, ETA, alpha=0.1, u_y=[1.0, math.inf], **kw)
    lin = classify_batch(A, 0.6, ETA, **kw)
    for k in ("response", "period", "lyapunov", "max_multiplier", "periods_simulated"):
        assert ds[k].values[1] == lin[k].values[0]
    assert np.isnan(ds.orbit_x.values[1])


ATT = {"n_transient": 200, "n_record": 100}


def test_attractors_of_the_yielding_cycle():
    ds = attractors(A, 0.9, ETA, ics=([-2.0, 0.0, 2.0], [-2.0, 2.0]), **CLAIM_SPRING, **ATT)
    assert int(ds.n_attractors) == 1 and int(ds.basin_size[0]) == 6
    assert int(ds.attractor_period[0]) == 1 and int(ds.attractor_elastic_family[0]) == 0
    y = np.array([float(ds[f"attractor_{k}"][0]) for k in "xvz"])
    np.testing.assert_allclose(_map(A, 0.9, y, 1, **CLAIM_SPRING), y, atol=1e-10)


def test_attractors_of_the_elastic_family():
    """Omega = 0.6: the starts keep their plastic offsets (memory), one family."""
    starts = [[0.0, 0.0, -0.5], [0.0, 0.0, 0.5], [1.0, 0.0, 0.0]]
    ds = attractors(A, 0.6, ETA, starts=starts, **CLAIM_SPRING, **ATT)
    assert int(ds.n_attractors) == 1 and int(ds.attractor_elastic_family[0]) == 1
    np.testing.assert_array_equal(ds.z0, [-0.5, 0.5, 0.0])
    ends = [classify(A, 0.6, ETA, x0=s[0], v0=s[1], z0=s[2], **CLAIM_SPRING, **ATT).strobe
            for s in starts]
    w = [float(e.z[-1] - e.x[-1]) for e in ends]
    assert np.ptp(w) > 0.1  # different offsets ...
    xi = [float(e.x[-1]) + 0.9 * wk for e, wk in zip(ends, w)]
    np.testing.assert_allclose(xi, xi[0], atol=1e-6)  # ... one orbit of x + (1 - alpha) w


def test_attractors_refuse_bad_starts_and_route_the_linear_spring():
    with pytest.raises(ParameterError, match="z0"):
        attractors(A, 0.6, ETA, starts=[[0.0, 0.0, 2.0]], **CLAIM_SPRING)
    with pytest.raises(ParameterError, match="starts"):
        attractors(A, 0.6, ETA, starts=[[0.0, 0.0, 0.0, 1.0]], **CLAIM_SPRING)
    grid = {"ics": ([-1.0, 1.0], [0.0]), "n_transient": 50, "n_record": 40}
    xr.testing.assert_identical(attractors(A, 0.6, ETA, alpha=1.0, u_y=3.0, **grid),
                                attractors(A, 0.6, ETA, **grid))


def test_jacobian_at_a_stuck_section_point_projects_dv():
    """A section point inside a stick phase: dv is its support's (0), dx and dz move it
    along the stick as central differences of simulate say."""
    spring = {"alpha": 0.1, "u_y": 1.0}
    a, om = 2.0, 0.1  # stick-slip with reversals and yields, stuck at forcing phase 0
    par, y, fin = _section_state(a, om, 5, **spring)
    assert fin[3] == 0 and fin[5] == 0  # stuck, elastic
    T = 2 * math.pi / om
    J = run_sections(par, y, 0.0, 0.0, T, [T]).jac[0]
    assert np.all(J[:, 1] == 0.0)
    h = 1e-6
    for j in (0, 2):
        e = np.zeros(3)
        e[j] = h
        fd = (_map(a, om, y + e, 1, **spring) - _map(a, om, y - e, 1, **spring)) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, atol=2e-8 * max(1.0, np.abs(fd).max()))


def test_neutral_limit_is_the_linear_classifiers():
    """Frictionless at the golden ratio: quasi-periodic and neutral in both classifiers."""
    om = (math.sqrt(5) - 1) / 2
    lin = classify(A, om, 0.0, x0=1.0)
    hyst = classify(A, om, 0.0, x0=1.0, alpha=1 - 1e-9, u_y=1e6)
    assert lin.response == hyst.response == "quasi-periodic"
    assert abs(hyst.lyapunov) < 1e-9 and hyst.settled_by == "exponents"
    x, v = hyst.strobe.x.values, hyst.strobe.v.values
    np.testing.assert_allclose(x**2 + v**2, 1.0, atol=1e-6)  # the circle, to 1 - alpha


def test_batch_marks_the_elastic_family():
    ds = classify_batch(A, [0.6, 0.9], ETA, n_transient=200, n_record=100, **CLAIM_SPRING)
    assert ds.elastic_family.values.tolist() == [1, 0]


@pytest.mark.parametrize("om", [0.6, 0.9])
def test_budget_cut_record_is_labelled_as_the_linear_classifier_labels_it(om):
    """A record still converging when the budget ends: the period it approaches, not
    settled, by the same rule as the linear classifier (at a spring that never yields)."""
    kw = {"n_transient": 10, "n_record": 16, "max_periods": 0}
    lin = classify(A, om, ETA, **kw)
    hyst = classify(A, om, ETA, alpha=1 - 1e-9, u_y=1e6, **kw)
    assert (hyst.response, hyst.period, hyst.converged, hyst.settled_by) == \
        (lin.response, lin.period, lin.converged, lin.settled_by)
    assert abs(hyst.lyapunov - lin.lyapunov) < 1e-8
    cut = classify(A, 0.9, ETA, **CLAIM_SPRING, **kw)  # the yielding cycle, 26 periods
    assert (cut.response, cut.period, cut.converged) == ("slide", 1, False)


def test_stuck_for_ever_while_the_spring_yields():
    """a = 0.2, Omega = 0.5: |f_req| <= a Omega^2 + alpha |u| + (1 - alpha) u_y < 1 once
    stuck, so the block sticks for ever while B drags the spring through its yield."""
    spring = {"alpha": 0.1, "u_y": 0.05}
    c = classify(0.2, 0.5, ETA, n_transient=20, n_record=16, **spring)
    assert (c.response, c.period, c.settled_by, c.lyapunov) == ("stick", 1, "stuck_forever",
                                                                0.0)
    T = 2 * math.pi / 0.5
    tr = simulate(0.2, 0.5, ETA, 36 * T, transient=20 * T, **spring)
    kinds = set(tr.events["kind"])
    assert "yield_start" in kinds and not kinds & {"stick_start", "stick_end", "reversal"}


@pytest.mark.parametrize("n_transient", [1, 2, 3])
def test_newton_from_a_stuck_section_point(n_transient):
    """(2, 0.1): a stick-slip cycle stuck at forcing phase 0, located by Newton from a
    short transient; the iterates stay on the stick (v = x_B' = a Omega exactly) and the
    located point is a fixed point of simulate's map."""
    ds = classify_batch(2.0, 0.1, ETA, n_transient=n_transient, n_record=16, **CLAIM_SPRING)
    assert int(ds.settled_by[0]) == 3 and int(ds.period[0]) == 1  # newton
    y = np.array([float(ds[k][0]) for k in ("orbit_x", "orbit_v", "orbit_z")])
    assert y[1] == 2.0 * 0.1
    np.testing.assert_allclose(_map(2.0, 0.1, y, 1, **CLAIM_SPRING), y, rtol=0, atol=1e-10)
