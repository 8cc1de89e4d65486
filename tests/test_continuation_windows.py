"""The period-3, -5 and -7 windows at a = 10, eta = 1/3: their edges located exactly.

Found by a fine classify() sweep of Omega in [0.088, 0.093] (period 3 near 0.08881,
period 5 near 0.09244, period 7 near 0.09264, each 2e-5 ... 1.4e-4 wide), then
continued.  Independent truths: classify() on both sides of every located edge (the
window's period inside, another outside), simulate() residuals of the located orbits,
and, at a period doubling, simulate()'s own one-period Jacobians: a multiplier -1.

The period-3 orbit's phase-0 section point sticks to the support (v = a Omega): under
the modified Coulomb law a stuck block and one sliding with v_rel = 0+ are different
states, so its image at a neighbouring parameter must start stuck as well; without
that the continuation cannot even find the branch's tangent.
"""

import math

import numpy as np
import pytest

from stickslip import classify_batch, simulate
from stickslip.continuation import BIFURCATIONS, continue_boundary, continue_orbit

ETA = 1.0 / 3.0
FLAG = {v: k for k, v in BIFURCATIONS.items()}


def _periods(a, Om):
    Om = np.atleast_1d(np.asarray(Om, float))
    return list(classify_batch(np.full_like(Om, a), Om, ETA).period.values)


def _P(a, Omega, y, p):
    tr = simulate(a, Omega, ETA, p * 2 * math.pi / Omega, x0=float(y[0]), v0=float(y[1]),
                  outputs=(), as_xarray=False)
    return np.array([tr.final_state["x"], tr.final_state["v"]])


def _edge(ds):
    """The located end of a branch: (Omega, flag name, x, v)."""
    k = int(np.nonzero(ds.bifurcation.values)[0][-1])
    return (float(ds.Omega[k]), BIFURCATIONS[int(ds.bifurcation[k])], float(ds.x[k]),
            float(ds.v[k]))


def _both_ways(Omega, period, stops, step, max_step):
    """The window's orbit continued in Omega from ``Omega`` down and up to ``stops``."""
    kw = dict(parameter="Omega", period=period, step=step, max_step=max_step, max_steps=400)
    return tuple(continue_orbit(10.0, Omega, ETA, stop=s, **kw) for s in stops)


@pytest.fixture(scope="module")
def period3():
    return _both_ways(0.08881, 3, (0.0887, 0.0889), 1e-5, 1e-4)


def test_period3_orbit_sticks_at_the_section(period3):
    lo, _ = period3
    # v = a Omega: the block moves with the support at phase 0, on every branch point
    assert np.allclose(lo.v.values, 10.0 * lo.Omega.values, rtol=0, atol=1e-12)
    # and it is an orbit of simulate() started stuck
    for om, x in zip(lo.Omega.values[::10], lo.x.values[::10]):
        y = np.array([x, 10.0 * om])
        assert np.max(np.abs(_P(10.0, om, y, 3) - y)) <= 1e-10 * (1 + np.max(np.abs(y)))


def test_period3_window_edges_separate_the_classified_periods(period3):
    lo, hi = (_edge(ds) for ds in period3)
    assert lo[1] == "grazing" and hi[1] == "signature_change"
    assert 0.0887 < lo[0] < 0.08881 < hi[0] < 0.0889
    d = 0.02 * (hi[0] - lo[0])
    inside = _periods(10.0, [lo[0] + d, hi[0] - d])
    outside = _periods(10.0, [lo[0] - d, hi[0] + d])
    assert inside == [3, 3]
    assert 3 not in outside


@pytest.fixture(scope="module")
def period5():
    return _both_ways(0.09244, 5, (0.0920, 0.0927), 1e-5, 2e-4)


def test_period5_window_is_a_grazing_then_a_period_doubling(period5):
    lo, hi = (_edge(ds) for ds in period5)
    assert lo[1] == "grazing"
    k = int(np.nonzero(period5[1].bifurcation.values == FLAG["period_doubling"])[0][0])
    om_pd = float(period5[1].Omega[k])
    assert lo[0] < 0.09244 < om_pd
    d = 0.02 * (om_pd - lo[0])
    assert _periods(10.0, [lo[0] + d, om_pd - d]) == [5, 5]
    out = _periods(10.0, [lo[0] - d, om_pd + d])
    assert 5 not in out
    # at the period doubling, simulate()'s own five-period Jacobian has a multiplier -1
    y = np.array([float(period5[1].x[k]), float(period5[1].v[k])])
    h = 1e-7
    J = np.column_stack([(_P(10.0, om_pd, y + h * e, 5) - _P(10.0, om_pd, y - h * e, 5))
                         / (2 * h) for e in np.eye(2)])
    mu = np.linalg.eigvals(J)
    assert np.min(np.abs(mu + 1.0)) <= 1e-4


def test_period7_window_edges():
    kw = dict(parameter="Omega", period=7, step=2e-6, max_step=2e-5, max_steps=600)
    lo = _edge(continue_orbit(10.0, 0.09264, ETA, stop=0.0925, **kw))
    hi_ds = continue_orbit(10.0, 0.09264, ETA, stop=0.0927, **kw)
    k = int(np.nonzero(hi_ds.bifurcation.values == FLAG["period_doubling"])[0][0])
    om_pd = float(hi_ds.Omega[k])
    assert lo[1] == "grazing" and lo[0] < 0.09264 < om_pd
    d = 0.03 * (om_pd - lo[0])
    assert _periods(10.0, [lo[0] + d, om_pd - d]) == [7, 7]
    assert 7 not in _periods(10.0, [lo[0] - d])


def test_period3_window_edge_continued_in_a_with_a_stuck_section():
    # the lower (grazing) edge followed in a, upward: the predictor must move the stuck
    # section point's velocity with a Omega
    ds = continue_boundary(10.0, 0.08881, ETA, parameter="Omega", toward=0.0887,
                           parameter2="a", stop=10.05, period=3, step=1e-5, step2=0.01,
                           max_step2=0.02, max_points=8)
    assert ds.sizes["point"] >= 3
    a, om = ds.a.values, ds.Omega.values
    assert a[-1] > 10.0 and np.all(ds.residual.values <= 1e-10)
    # every curve point separates period 3 (above in Omega) from the rest (below)
    for ai, oi in zip(a[1:], om[1:]):
        d = 1e-6
        assert _periods(ai, [oi + d])[0] == 3
        assert _periods(ai, [oi - d])[0] != 3


def test_period7_window_edge_in_a_needs_an_offset_below_its_width():
    # the window is 2.2e-5 wide in Omega: the first offset from the boundary is bounded
    # by ``step`` (a fixed 1e-4 left the window and found no second curve point)
    ds = continue_boundary(10.0, 0.09264, ETA, parameter="Omega", toward=0.0925,
                           parameter2="a", stop=9.9, period=7, step=1e-6, step2=0.02,
                           max_step2=0.05, max_points=3)
    assert ds.sizes["point"] >= 3 and float(ds.a[-1]) < 10.0
    assert np.all(ds.residual.values <= 1e-10)
    assert set(ds.boundary.values) == {"stick_graze"}
