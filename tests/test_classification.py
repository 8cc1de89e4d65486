"""Classification, exact Lyapunov exponents and monodromy, against finite differences."""

import math

import numpy as np
import pytest

from stickslip import classify, simulate
from stickslip.analysis.classification import RESPONSES, classify_batch
from stickslip.solve.sweep import run_sweep

A, ETA = 10.0, 1.0 / 3.0
CHAOTIC_OMEGA = 0.118  # found by a scan (docs/physics.md): lambda ~ 0.22 per period
GOLDEN = (math.sqrt(5) - 1) / 2


@pytest.mark.parametrize("Om,label", [(0.09, "stick-slip"), (0.6, "slide"), (0.99, "stick")])
def test_paper_cases(Om, label):
    c = classify(A, Om, ETA)
    assert c.response == label
    assert c.converged
    assert c.period == 1
    if label == "slide":
        assert c.n_stick_per_period == 0 and c.n_reversals_per_period == 2
    if label == "stick-slip":
        assert c.n_stick_per_period > 0


def test_quasi_periodic_frictionless_golden_ratio():
    c = classify(A, GOLDEN, 0.0, x0=1.0)
    assert c.response == "quasi-periodic"
    assert c.period == 0
    assert abs(c.lyapunov) < 1e-9  # rotations and identity saltations: exactly neutral
    # the points fill a circle: x^2 + v^2 = 1, all distinct
    x, v = c.strobe.x.values, c.strobe.v.values
    np.testing.assert_allclose(x**2 + v**2, 1.0, atol=1e-12)
    assert c.n_distinct == len(x)
    assert 0.8 < c.correlation_dimension < 1.2


def test_chaotic_case():
    c = classify(A, CHAOTIC_OMEGA, ETA, n_record=400)
    assert c.response == "chaotic"
    assert c.lyapunov > 0.1
    assert c.n_distinct == 400
    assert 0.5 < c.correlation_dimension < 1.5  # a strange attractor of the rank-1 map


def _one_period(a, Om, eta, y, phase):
    T = 2 * math.pi / Om
    tr = simulate(a, Om, eta, T, x0=y[0], v0=y[1], phase0=phase, outputs=())
    return np.array([tr.final_state["x"], tr.final_state["v"]])


def _section_states(a, Om, eta, n_transient, n_record):
    r = run_sweep(a, Om, eta, n_transient=n_transient, n_record=n_record,
                  outputs=("tangent",))
    P = np.stack([r["strobe_x"][0], r["strobe_v"][0]], axis=-1)
    return P, r["jacobian"][0]


@pytest.mark.parametrize("Om,eta", [(0.6, ETA), (0.09, ETA), (CHAOTIC_OMEGA, ETA), (0.3, 0.8),
                                    (1.7, 0.5), (0.2, 1.0)])
def test_period_jacobians_match_finite_differences(Om, eta):
    """Saltation-matrix Jacobians of the stroboscopic map = central differences."""
    P, J = _section_states(A, Om, eta, 50, 12)
    checked = 0
    for i in range(1, len(P)):
        y = P[i - 1]
        u = A * Om  # base velocity at phase 0
        sliding = abs(y[1] - u) > 1e-6
        h = 1e-6
        cols = [0, 1] if sliding else [0]
        for j in cols:
            e = np.zeros(2)
            e[j] = h
            fd = (_one_period(A, Om, eta, y + e, 0.0)
                  - _one_period(A, Om, eta, y - e, 0.0)) / (2 * h)
            scale = 1 + np.abs(J[i][:, j]).max()
            np.testing.assert_allclose(J[i][:, j], fd, atol=2e-5 * scale)
            checked += 1
        np.testing.assert_allclose(_one_period(A, Om, eta, y, 0.0), P[i], atol=1e-9)
    assert checked >= 11


def _fd_lyapunov(P, eps=1e-7, Om=None, eta=None):
    """Two nearby trajectories, renormalised each period (Benettin), along the record P.

    Each period restarts the reference from the recorded section point P[i], so the
    finite-difference stretches are taken along the very orbit the exact exponent
    uses (a chaotic orbit re-simulated from rounded states would drift to another
    segment of the attractor within ~50 periods).
    """
    d = np.array([0.8, 0.6])
    logs = []
    for i in range(len(P) - 1):
        y = P[i]
        y1 = _one_period(A, Om, eta, y, 0.0)
        y2 = _one_period(A, Om, eta, y + eps * d, 0.0)
        dy = (y2 - y1) / eps
        n = np.hypot(*dy)
        logs.append(math.log(n))
        d = dy / n
    return float(np.mean(logs[1:]))


@pytest.mark.parametrize("Om,eta", [(CHAOTIC_OMEGA, ETA), (0.6, ETA), (0.3, 0.8)])
def test_lyapunov_matches_finite_differences(Om, eta):
    """Exact exponent over the same periods = two-trajectory estimate within 0.01/period."""
    n = 150
    r = run_sweep(A, Om, eta, n_transient=300, n_record=n + 1, outputs=("tangent",))
    P = np.stack([r["strobe_x"][0], r["strobe_v"][0]], axis=-1)
    lam_fd = _fd_lyapunov(P, Om=Om, eta=eta)
    from stickslip.analysis.classification import _lyapunov_windows

    # the exact exponent over the same maps (P[1] -> P[2] ... ), warm-up on P[0] -> P[1]
    (lam,) = _lyapunov_windows(r["jacobian"], [(1, r["jacobian"].shape[1])])
    lam_exact = float(lam[0])
    assert lam_exact == pytest.approx(lam_fd, abs=0.01)


@pytest.mark.parametrize("Om", [0.09, 0.6, 0.3])
def test_monodromy_multipliers_and_attraction(Om):
    c = classify(A, Om, ETA)
    assert c.period >= 1
    mu = np.abs(c.multipliers)
    assert mu.max() < 1  # attracting
    # exponent of a periodic orbit = log of its largest multiplier per period
    assert c.lyapunov == pytest.approx(math.log(mu.max()) / c.period, abs=1e-3)
    # and a perturbed start does return to the orbit
    x, v = c.strobe.x.values[-1], c.strobe.v.values[-1]
    T = 2 * math.pi / Om
    tr = simulate(A, Om, ETA, 200 * T, x0=x + 1e-4, v0=v, strobe_phase=0.0, outputs=("strobe",),
                  transient=190 * T)
    assert abs(tr.strobe.x.values[-1] - x) < 1e-6


def test_batch_independent_of_chunking_and_threads():
    om = np.linspace(0.08, 1.2, 24)
    whole = classify_batch(A, om, ETA, n_transient=100, n_record=40, threads=2)
    one = classify_batch(A, om, ETA, n_transient=100, n_record=40, threads=1)
    parts = [classify_batch(A, om[i:i + 7], ETA, n_transient=100, n_record=40, threads=1)
             for i in range(0, len(om), 7)]
    for name in ("response", "period", "lyapunov", "n_distinct", "spread"):
        np.testing.assert_array_equal(whole[name].values, one[name].values)
        np.testing.assert_array_equal(whole[name].values,
                                      np.concatenate([p[name].values for p in parts]))


def test_batch_dataset_is_cf_labelled():
    ds = classify_batch([10.0, 10.0], [0.6, 0.99], ETA, n_transient=100, n_record=20)
    resp = ds["response"]
    assert list(resp.attrs["flag_values"]) == sorted(RESPONSES)
    assert resp.attrs["flag_meanings"].split() == [RESPONSES[k] for k in sorted(RESPONSES)]
    assert [RESPONSES[int(v)] for v in resp.values] == ["slide", "stick"]
    for name, var in ds.variables.items():
        assert "long_name" in var.attrs, name


def test_slowly_converging_cycle_is_labelled_by_its_limit_and_flagged():
    """a = 50, Omega = 5: |multiplier| = 0.99947 per period; 500 periods do not settle it."""
    # a budget of exactly the first run: no extension, no Newton
    short = classify(50.0, 5.0, ETA, n_transient=500, n_record=100, max_periods=600)
    assert short.response == "slide" and short.period == 1
    assert not short.converged  # an extrapolation, and it says so
    assert short.settled_by == "unsettled" and short.periods_simulated == 600
    long = classify(50.0, 5.0, ETA, n_transient=50000, n_record=100)
    assert long.response == "slide" and long.period == 1 and long.converged
    assert long.lyapunov == pytest.approx(short.lyapunov, rel=1e-6)
    assert np.abs(long.multipliers).max() == pytest.approx(math.exp(long.lyapunov), rel=1e-6)


# --- adaptive settling (issue 11) ---------------------------------------------------------

def test_newton_settles_a_slow_cycle_within_budget():
    """a = 50, Omega = 5: Newton on the stroboscopic map locates the cycle 50000 periods give."""
    c = classify(50.0, 5.0, ETA, n_transient=500, n_record=100)
    assert c.converged and c.settled_by == "newton"
    assert c.periods_simulated < 700  # instead of the ~40000 a recurrence needs
    assert c.response == "slide" and c.period == 1 and c.n_reversals_per_period == 2
    long = classify(50.0, 5.0, ETA, n_transient=50000, n_record=100, max_periods=0)
    assert long.settled_by == "recurrence"
    np.testing.assert_allclose(np.sort(np.abs(c.multipliers)), np.sort(np.abs(long.multipliers)),
                               rtol=1e-6)
    assert c.lyapunov == pytest.approx(math.log(np.abs(long.multipliers).max()), rel=1e-6)
    # the located orbit is the symmetric cycle: its reversals are at x = 0
    ds = classify_batch(50.0, 5.0, ETA, n_transient=500, n_record=100)
    assert ds["settled_by"].values[0] == 3 and float(ds["max_abs_slide_end_x"][0]) < 1e-6


def test_slow_focus_is_not_reported_with_a_long_period():
    """A period-1 orbit whose multipliers turn ~1/9 of a turn per period recurs best after 9
    periods while still approaching it; 3000 fixed periods show it is period 1."""
    a, om = 0.40158139581211516, 9.048661450902344
    c = classify(a, om, ETA, n_transient=500, n_record=100)
    assert c.converged and c.period == 1 and c.response == "slide"
    ref = classify(a, om, ETA, n_transient=3000, n_record=200, max_periods=0)
    assert ref.settled_by == "recurrence" and ref.period == 1
    np.testing.assert_allclose(np.abs(c.multipliers), np.abs(ref.multipliers), rtol=1e-6)


@pytest.mark.parametrize("a,Om,eta", [(50.0, 5.0, ETA), (0.9574852126495772, 1.4000987918611172,
                                                           1.0)])
def test_blocks_continue_the_trajectory_exactly(a, Om, eta):
    """Extension blocks (sliding or sticking at their ends) reproduce one long run."""
    c = classify(a, Om, eta, n_transient=100, n_record=50, newton_iters=0, max_periods=1000)
    end = int(c.strobe.n.values[-1]) + 1
    assert end > 150  # it did extend
    r = run_sweep(a, Om, eta, n_transient=end - 50, n_record=50, outputs=("strobe",))
    np.testing.assert_allclose(c.strobe.x.values, r["strobe_x"][0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.strobe.v.values, r["strobe_v"][0], rtol=0, atol=1e-9)


def test_budget_exhaustion_stays_unsettled():
    c = classify(50.0, 5.0, ETA, n_transient=100, n_record=50, newton_iters=0, max_periods=400)
    assert not c.converged and c.settled_by == "unsettled"
    assert c.periods_simulated <= 400
    ds = classify_batch([50.0, 10.0], [5.0, 0.6], ETA, n_transient=100, n_record=50,
                        newton_iters=0, max_periods=400)
    assert ds["converged"].values.tolist() == [0, 1]
    assert ds["settled_by"].attrs["flag_meanings"].split()[int(ds["settled_by"][0])] == \
        "unsettled"
    assert int(ds["periods_simulated"][0]) <= 400 and int(ds["periods_simulated"][1]) == 150


def test_non_periodic_responses_settle_by_agreeing_exponents():
    c = classify(A, CHAOTIC_OMEGA, ETA, n_record=200)
    assert c.response == "chaotic" and c.converged and c.settled_by == "exponents"
    q = classify(A, GOLDEN, 0.0, x0=1.0)
    assert q.response == "quasi-periodic" and q.settled_by == "exponents"
