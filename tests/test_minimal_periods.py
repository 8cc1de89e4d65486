"""Reported periods are minimal (issue 23), checked against long runs and a finite-difference map.

Near Omega ~ 0.092 (a = 10, eta = 1/3) a period-4 stick-slip orbit has a multiplier
that goes through -1 at Omega ~ 0.0920269 (F^4's fixed point turns unstable; Newton
on F^8 from long runs finds only that orbit again, and 10^5-period runs above it
recur at no period up to 32).  A short record near the flip recurs better after 8
periods than after 4, which made the classifier report the orbit at twice its
period.  The independent truths here: the smallest recurrence of a 20 000-period
run, and the multiplier of F^p from central differences of simulated maps.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stickslip import classify
from stickslip.solve.sweep import run_sweep

A, ETA = 10.0, 1 / 3
ISSUE_POINT = 0.0920168067226891  # the issue's example: period 8 reported, period 4 true


def _strobe(Omega, x0, v0, n_transient, n_record):
    r = run_sweep(np.array([A]), np.array([Omega]), np.array([ETA]), x0=np.array([x0]),
                  v0=np.array([v0]), n_transient=n_transient, n_record=n_record,
                  outputs=("strobe",), strobe_phase=0.0)
    return np.stack([r["strobe_x"][0], r["strobe_v"][0]], axis=-1)


def _long_run_period(Omega, n_transient=20_000, p_max=16, tol=1e-9):
    """Smallest p <= p_max at which the last 64 samples of a long run recur (0: none)."""
    S = _strobe(Omega, 0.0, 0.0, n_transient, 64)
    scale = 1.0 + np.abs(S).max()
    for p in range(1, p_max + 1):
        if np.abs(S[p:] - S[:-p]).max() <= tol * scale:
            return p, S[-1]
    return 0, S[-1]


def _fd_multiplier(Omega, y, p, h=1e-6):
    """Largest multiplier of F^p at y from central differences of simulated maps."""
    J = np.empty((2, 2))
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        plus = _strobe(Omega, *(y + e), 0, p + 1)[p]
        minus = _strobe(Omega, *(y - e), 0, p + 1)[p]
        J[:, k] = (plus - minus) / (2 * h)
    mu = np.linalg.eigvals(J)
    return mu[np.argmax(np.abs(mu))]


def test_issue_point_is_period_four_with_its_own_multiplier():
    truth, y = _long_run_period(ISSUE_POINT)
    assert truth == 4
    c = classify(A, ISSUE_POINT, ETA)
    assert (c.response, c.period, c.settled_by, c.converged) == ("stick-slip", 4, "newton", True)
    mu = c.multipliers[np.argmax(np.abs(c.multipliers))]
    # the period-4 orbit's multiplier (about -0.994), not its square (0.988, period 8)
    assert mu.real < -0.99 and abs(mu.imag) < 1e-12
    assert abs(mu - _fd_multiplier(ISSUE_POINT, y, 4)) < 1e-4
    assert c.lyapunov == pytest.approx(np.log(abs(mu)) / 4, rel=1e-12)
    # counts are per period of the minimal orbit: a run of 4 periods from the orbit
    r = run_sweep(np.array([A]), np.array([ISSUE_POINT]), np.array([ETA]), x0=y[:1], v0=y[1:],
                  n_transient=0, n_record=5, outputs=("counts",), strobe_phase=0.0)
    assert c.n_stick_per_period == int(r["stick_starts"][0, 1:].sum())
    assert c.n_reversals_per_period == int(r["reversals"][0, 1:].sum())


@pytest.mark.parametrize("Omega, n_long", [(0.09201, 20_000), (0.092025, 100_000)])
def test_below_the_flip_the_period_is_four(Omega, n_long):
    """|mu_4| = 0.990 and 0.9989: records recur best at 8; short and long runs say 4."""
    truth, _ = _long_run_period(Omega, n_transient=n_long)
    c = classify(A, Omega, ETA)
    assert truth == 4 and c.period == truth and c.converged
    assert -1.0 < c.multipliers[np.argmax(np.abs(c.multipliers))].real < -0.98


def test_above_the_flip_no_period_is_invented():
    """Omega = 0.09203: F^4's orbit is unstable (mu = -1.0019); a long run recurs at no
    period up to 16 -- the classifier must not report 4 or 8 there."""
    truth, _ = _long_run_period(0.09203, n_transient=100_000)
    c = classify(A, 0.09203, ETA)
    assert truth == 0 and c.period == 0 and c.response in ("quasi-periodic", "chaotic")


@pytest.mark.parametrize("Omega, period", [(0.0924, 5), (0.09263, 7), (0.09265, 8),
                                           (0.1812, 3)])
def test_odd_and_added_periods_unaffected(Omega, period):
    """The period-adding windows (5, 7, 8 = 5 + 3 ...) and the period-3 window."""
    truth, _ = _long_run_period(Omega)
    assert truth == period
    assert classify(A, Omega, ETA).period == period


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(0.0918, 0.0928), st.floats(9.0, 11.0))
def test_no_proper_divisor_recurs_on_the_stored_record(Omega, a):
    c = classify(a, Omega, ETA)
    if c.period < 2 or c.response == "stick":
        return
    P = np.stack([c.strobe["x"].values, c.strobe["v"].values], axis=-1)
    thr = 1e-7 * (1.0 + np.abs(P).max())
    for d in range(1, c.period):
        if c.period % d == 0:
            assert np.abs(P[d:] - P[:-d]).max() > thr, (d, c.period)


def test_an_orbit_located_at_twice_its_period_is_reduced():
    """The guarantee itself: an orbit Newton accepted as a fixed point of F^8 (the period-4
    orbit traversed twice: F^8 - I nearly singular, the point located to ~1e-5) is reported
    at period 4 with F^4's multiplier, whatever path located it."""
    from stickslip.analysis import classification as C
    from stickslip.solve.strobe_map import StrobeMap

    _, y = _long_run_period(ISSUE_POINT)
    a, om, eta = (np.array([v]) for v in (A, ISSUE_POINT, ETA))
    smap = StrobeMap(a, om, eta)
    pts = np.array([0])
    scale = np.array([1.0 + np.abs(y).max()])
    # a start off the orbit, along F^4's unstable-looking (alternating) direction
    nr = C._newton(smap, pts, np.array([y[0] + 2e-4]), np.array([y[1]]), 8, scale, tol=1e-7,
                   iters=8, threads=1, kw={})
    assert nr["ok"][0] and nr["period"][0] == 8  # F^4's residual misses the tolerance here
    out = {"period": np.array([8]), "n_stick_per_period": np.zeros(1, np.int64),
           "n_reversals_per_period": np.zeros(1, np.int64),
           "multipliers": nr["mult"].copy(), "response": np.array([2], np.int8),
           "lyapunov": np.zeros(1), "correlation_dimension": np.zeros(1), "scale": scale}
    orbit = {"x": nr["x"].copy(), "v": nr["v"].copy(), "resolution": nr["resolution"].copy()}
    C._reduce_to_minimal(smap, pts, out, orbit, tol=1e-7, iters=8, threads=1, kw={})
    assert out["period"][0] == 4
    mu = out["multipliers"][0][np.argmax(np.abs(out["multipliers"][0]))]
    assert abs(mu - _fd_multiplier(ISSUE_POINT, y, 4)) < 1e-4
