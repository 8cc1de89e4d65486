"""Continuation of period-1 stick-slip orbits at a = 10, eta = 1/3 (the irregular windows).

Independent truths: simulate() residuals at every branch point, a finite-
difference Jacobian of simulate()'s stroboscopic map at the located folds and
branch points (multiplier +1), simulate()'s map jumping at a located stick
grazing, and classify() on both sides of each located window edge.
"""

import math

import numpy as np

from stickslip import classify_batch, simulate
from stickslip.continuation import BIFURCATIONS, continue_orbit

ETA = 1.0 / 3.0
FLAG = {v: k for k, v in BIFURCATIONS.items()}


def _P(Omega, y):
    tr = simulate(10.0, Omega, ETA, 2 * math.pi / Omega, x0=float(y[0]), v0=float(y[1]),
                  outputs=(), as_xarray=False)
    return np.array([tr.final_state["x"], tr.final_state["v"]])


def _settled(Omega, n=600):
    tr = simulate(10.0, Omega, ETA, n * 2 * math.pi / Omega, strobe_phase=0.0,
                  transient=(n - 2) * 2 * math.pi / Omega, as_xarray=False)
    return float(tr.strobe["x"][-1]), float(tr.strobe["v"][-1])


def _fd_trace(Omega, y, h=1e-7):
    """Trace of simulate()'s one-period Jacobian by central differences (= the nonzero
    multiplier: a sticking phase makes the other one 0)."""
    J = np.column_stack([(_P(Omega, y + h * e) - _P(Omega, y - h * e)) / (2 * h)
                         for e in np.eye(2)])
    return float(np.trace(J)), float(np.linalg.det(J))


def _check_orbits(ds):
    for om, x, v in zip(ds.Omega.values, ds.x.values, ds.v.values):
        y = np.array([x, v])
        assert np.max(np.abs(_P(om, y) - y)) / (1 + np.max(np.abs(y))) <= 1e-10


def _one(ds, flag):
    sel = ds.where(ds.bifurcation == FLAG[flag], drop=True)
    assert sel.sizes["step"] == 1, f"expected one {flag}, got {sel.sizes['step']}"
    return sel.isel(step=0)


def _labels(Om):
    c = classify_batch(10.0, np.asarray(Om), ETA)
    return list(zip(c.period.values, c.n_stick_per_period.values,
                    c.n_reversals_per_period.values))


def _assert_period_doubling_points(a_values, om_values, xs, vs):
    """Each point a fixed point of P (residual <= 1e-10) with trace(DP) = -1 (a multiplier
    -1 where the other is 0: sticking), DP by central differences, independent of the
    continuation's saltation Jacobians."""
    for a, o, x, v in zip(a_values, om_values, xs, vs):
        y = np.array([x, v])
        assert np.max(np.abs(np.array(_Pa(a, o, y)) - y)) <= 1e-10 * (1 + np.max(np.abs(y)))
        J = np.column_stack([(np.array(_Pa(a, o, y + 1e-7 * e))
                              - np.array(_Pa(a, o, y - 1e-7 * e))) / 2e-7
                             for e in np.eye(2)])
        assert abs(np.trace(J) + 1.0) <= 1e-4


def test_lower_edge_of_the_0117_window_is_a_fold():
    x0, v0 = _settled(0.116)
    ds = continue_orbit(10.0, 0.116, ETA, parameter="Omega", stop=0.125, step=0.002,
                        max_step=0.01, x0=x0, v0=v0)
    _check_orbits(ds)
    fold = _one(ds, "fold")
    om_f = float(fold.Omega)
    assert abs(float(fold.max_multiplier) - 1.0) <= 1e-8
    tr, det = _fd_trace(om_f, np.array([float(fold.x), float(fold.v)]))
    assert abs(tr - 1.0) <= 1e-4 and abs(det) <= 1e-4
    # stable before the fold, unstable after it (the branch turns back)
    k = int(fold.step)
    assert np.all(ds.max_multiplier.values[:k] < 1) and np.all(ds.max_multiplier.values[k + 1:] > 1)
    assert np.all(ds.Omega.values[k + 1:] < om_f)
    # the unstable branch ends where a sliding phase grazes v_rel = 0
    assert int(ds.bifurcation[-1]) == FLAG["grazing"]
    assert str(ds.event_boundary[-1].values) == "graze"
    # classify: this period-1 orbit (2 stick phases, 1 reversal) below the fold, none above
    lab = _labels([om_f - 2e-5, om_f - 1e-5, om_f + 1e-5, om_f + 2e-5])
    assert lab[:2] == [(1, 2, 1)] * 2
    assert all(p != 1 for p, _, _ in lab[2:])


def test_symmetric_orbit_pitchfork_then_stick_grazing():
    x0, v0 = _settled(0.119)
    ds = continue_orbit(10.0, 0.119, ETA, parameter="Omega", stop=0.10, step=0.002,
                        max_step=0.01, x0=x0, v0=v0)
    _check_orbits(ds)
    assert set(ds.signature.values) == {"RSERSE"}  # symmetric: RSE twice per period
    bp = _one(ds, "branch_point")
    om_b = float(bp.Omega)
    tr, _ = _fd_trace(om_b, np.array([float(bp.x), float(bp.v)]))
    assert abs(tr - 1.0) <= 1e-4
    assert np.all(np.diff(ds.Omega.values) < 0)  # no fold: mu crosses +1 at a monotone Omega
    k = int(bp.step)
    assert np.all(ds.max_multiplier.values[:k] < 1) and np.all(ds.max_multiplier.values[k + 1:] > 1)
    last = ds.isel(step=-1)
    assert int(last.bifurcation) == FLAG["grazing"]
    assert str(last.event_boundary.values) == "stick_graze"
    assert float(last.margin_stick_graze) <= 1e-11


def test_stick_grazing_end_is_a_jump_of_the_map():
    x0, v0 = _settled(0.093)
    ds = continue_orbit(10.0, 0.093, ETA, parameter="Omega", stop=0.09, step=0.002,
                        max_step=0.01, x0=x0, v0=v0)
    _check_orbits(ds)
    last = ds.isel(step=-1)
    assert str(last.event_boundary.values) == "stick_graze"
    om_c = float(last.Omega)
    y = np.array([float(last.x), float(last.v)])
    # the orbit's sticking phase touches |f_req| = 1 inside: beyond, it ends there and
    # simulate()'s map jumps (a non-smooth, discontinuous end of the branch)
    d_in = np.max(np.abs(_P(om_c + 1e-9, y) - _P(om_c + 2e-9, y)))
    d_out = np.max(np.abs(_P(om_c + 1e-9, y) - _P(om_c - 1e-8, y)))
    assert d_in <= 1e-6 and d_out >= 1e-2
    lab = _labels([om_c + 1e-5, om_c + 2e-5, om_c - 1e-5, om_c - 2e-5])
    assert lab[:2] == [(1, 3, 1)] * 2
    assert all(lb != (1, 3, 1) for lb in lab[2:])


def test_coexisting_stable_orbit_inside_the_0092_window():
    # the 4-stick period-1 orbit continues through the window where classify from rest
    # finds chaos: it coexists, stable (checked by simulation from a perturbed start)
    x0, v0 = _settled(0.0915)
    ds = continue_orbit(10.0, 0.0915, ETA, parameter="Omega", stop=0.0935, step=0.002,
                        max_step=0.01, x0=x0, v0=v0)
    assert ds.attrs["end_reason"] == "stop reached"
    _check_orbits(ds)
    assert np.all(ds.bifurcation.values[:-1] == 0) and np.all(ds.stable.values == 1)
    c = classify_batch(10.0, 0.0921, ETA)
    assert int(c.period.values[0]) != 1
    # the branch point nearest 0.0921, corrected there by simulate-independent Newton
    from stickslip.continuation.branch import locate_orbit
    from stickslip.continuation.orbit import Model

    i = int(np.argmin(abs(ds.Omega.values - 0.0921)))
    mdl = Model({"a": 10.0, "Omega": 0.0921, "eta": ETA}, "Omega", 1)
    y, _ = locate_orbit(mdl, [float(ds.x[i]), float(ds.v[i])], 0.0921, tol=1e-12)
    assert np.max(np.abs(_P(0.0921, y) - y)) <= 1e-10 * (1 + np.max(np.abs(y)))
    tr = simulate(10.0, 0.0921, ETA, 200 * 2 * math.pi / 0.0921, x0=y[0] + 1e-3, v0=y[1],
                  strobe_phase=0.0, as_xarray=False)
    end = np.array([tr.strobe["x"][-1], tr.strobe["v"][-1]])
    assert np.max(np.abs(end - y)) <= 1e-8


def test_fold_curve_in_a():
    from stickslip.continuation import continue_boundary

    x0, v0 = _settled(0.116)
    ds = continue_boundary(10.0, 0.116, ETA, parameter="Omega", toward=0.125, parameter2="a",
                           stop=9.8, kind="fold", x0=x0, v0=v0, step2=0.05, max_step2=0.1)
    assert ds.attrs["end_reason"] == "stop reached" and ds.sizes["point"] >= 3
    assert np.all(ds.bifurcation.values == FLAG["fold"])
    assert np.all(np.diff(ds.Omega.values) < 0)  # the window's lower edge moves with a
    below, above = [], []
    for a, om, x, v in zip(ds.a.values, ds.Omega.values, ds.x.values, ds.v.values):
        y = np.array([x, v])
        tr_ = simulate(a, om, ETA, 2 * math.pi / om, x0=x, v0=v, outputs=(), as_xarray=False)
        assert max(abs(tr_.final_state["x"] - x), abs(tr_.final_state["v"] - v)) <= 1e-10 * (
            1 + np.max(np.abs(y)))
        J = np.column_stack([
            (np.array(_Pa(a, om, y + 1e-7 * e)) - np.array(_Pa(a, om, y - 1e-7 * e))) / 2e-7
            for e in np.eye(2)])
        assert abs(np.trace(J) - 1.0) <= 1e-4
        below.append(om - 1e-5)
        above.append(om + 1e-5)
    c = classify_batch(np.r_[ds.a.values, ds.a.values], np.r_[below, above], ETA)
    lab = list(zip(c.period.values, c.n_stick_per_period.values, c.n_reversals_per_period.values))
    n = ds.sizes["point"]
    assert lab[:n] == [(1, 2, 1)] * n
    assert all(lb != (1, 2, 1) for lb in lab[n:])


def _Pa(a, Omega, y):
    tr = simulate(a, Omega, ETA, 2 * math.pi / Omega, x0=float(y[0]), v0=float(y[1]),
                  outputs=(), as_xarray=False)
    return tr.final_state["x"], tr.final_state["v"]


def _pd_branch(a, Omega0):
    tr = simulate(a, Omega0, ETA, 800 * 2 * math.pi / Omega0, strobe_phase=0.0,
                  transient=797 * 2 * math.pi / Omega0, as_xarray=False)
    return continue_orbit(a, Omega0, ETA, parameter="Omega", stop=0.118, step=0.002,
                          max_step=0.01, x0=float(tr.strobe["x"][-1]),
                          v0=float(tr.strobe["v"][-1]))


def test_period_doubling_at_a10_and_its_curve_in_a():
    from stickslip.continuation import continue_boundary

    ds = _pd_branch(10.0, 0.125)
    _check_orbits(ds)
    pd_ = _one(ds, "period_doubling")
    om_p = float(pd_.Omega)
    y = np.array([float(pd_.x), float(pd_.v)])
    tr, det = _fd_trace(om_p, y)  # simulate's multipliers: -1 and 0
    assert abs(tr + 1.0) <= 1e-4 and abs(det) <= 1e-4
    k = int(pd_.step)
    assert np.all(ds.max_multiplier.values[:k] < 1) and np.all(ds.max_multiplier.values[k + 1:] > 1)
    # classify started on the branch orbit: it stays (SESER: 2 sticks, 1 reversal) above the
    # period doubling and leaves it below
    om = om_p + np.array([3e-4, 1e-4, -1e-4, -3e-4])
    i = [int(np.argmin(abs(ds.Omega.values - o))) for o in om]
    c = classify_batch(10.0, om, ETA, x0=ds.x.values[i] + 1e-6, v0=ds.v.values[i])
    lab = list(zip(c.period.values, c.n_stick_per_period.values, c.n_reversals_per_period.values))
    assert lab[:2] == [(1, 2, 1)] * 2 and all(lb != (1, 2, 1) for lb in lab[2:])
    # the period-doubling curve in a, from the located point at a = 10 to a = 11
    cv = continue_boundary(10.0, 0.125, ETA, parameter="Omega", toward=0.118, parameter2="a",
                           stop=11.0, kind="period_doubling", x0=float(ds.x[0]),
                           v0=float(ds.v[0]), step2=0.25, max_step2=0.5)
    assert cv.attrs["end_reason"] == "stop reached" and float(cv.a[-1]) == 11.0
    assert abs(float(cv.Omega[0]) - om_p) <= 1e-8
    _assert_period_doubling_points(cv.a.values, cv.Omega.values, cv.x.values, cv.v.values)
    # the curve's end agrees with a branch continued at a = 11 independently
    d11 = _pd_branch(11.0, 0.125)
    assert abs(float(_one(d11, "period_doubling").Omega) - float(cv.Omega[-1])) <= 1e-8


def test_period_doubling_curve_through_its_turning_point_in_a():
    # near a = 14.37 the period-doubling curve turns back in a: the curve continuation swaps
    # the roles of a and Omega there and follows the other side down again
    from stickslip.continuation import continue_boundary

    x0, v0 = _settled_at(14.34, 0.1205)
    cv = continue_boundary(14.34, 0.1205, ETA, parameter="Omega", toward=0.118, parameter2="a",
                           stop=14.5, kind="period_doubling", x0=x0, v0=v0, step2=0.01,
                           max_step2=0.02)
    assert cv.attrs["end_reason"].startswith("the curve left a in [14.34, 14.5] after a turn")
    a, om = cv.a.values, cv.Omega.values
    k = int(np.argmax(a))
    assert 0 < k < a.size - 1 and a[-1] < a[k] - 0.01  # up to the turn and back down
    assert np.all(np.diff(om) < 0)  # Omega decreases all the way round
    _assert_period_doubling_points(a, om, cv.x.values, cv.v.values)
    # the far side's last point is the second period doubling of a branch continued in
    # Omega at that a, independently
    x1, v1 = _settled_at(float(a[-1]), 0.1205)
    ds = continue_orbit(float(a[-1]), 0.1205, ETA, parameter="Omega", stop=0.115, step=0.002,
                        max_step=0.01, x0=x1, v0=v1)
    pds = ds.where(ds.bifurcation == FLAG["period_doubling"], drop=True).Omega.values
    assert pds.size == 2
    assert abs(pds.min() - om[-1]) <= 1e-8


def _settled_at(a, Omega, n=800):
    tr = simulate(a, Omega, ETA, n * 2 * math.pi / Omega, strobe_phase=0.0,
                  transient=(n - 3) * 2 * math.pi / Omega, as_xarray=False)
    return float(tr.strobe["x"][-1]), float(tr.strobe["v"][-1])
