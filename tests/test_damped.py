"""The extended model (dashpot zeta, moving spring support A) against independent truths.

* a switch-model ``solve_ivp`` reference (``tests/reference_damped.py``);
* the energy balance of the supports, friction, dashpot and stored energy;
* the limits zeta -> 0, a_A -> 0 (today's kernel) and zeta -> 1 (continuity);
* the damped propagator against a 40-digit ``mpmath.expm``;
* one-period Jacobians against central finite differences;
* grazing of |f_req| = 1 with two frequencies against an independent minimisation.
"""

import math

import mpmath
import numpy as np
import pytest
from reference_damped import Model, reference_events_damped
from scipy.optimize import minimize_scalar

from stickslip import ParameterError, simulate
from stickslip.kernels.damped_engine import At, make_model, stick_end
from stickslip.kernels.damped_phases import N_CF, damped_basis
from stickslip.damped import run_sweep_extended, simulate_extended

# (a, Omega, eta, zeta, a_A, Omega_A, phi_A): zeta in {0.05, 1, 2.5}, Omega_A != Omega,
# one-frequency (a_A = 0 or Omega_A = Omega) and two-frequency sticking, A alone.
REFERENCE_POINTS = [
    (10.0, 0.6, 1 / 3, 0.05, 0.0, 0.6, 0.0),
    (10.0, 0.09, 1 / 3, 0.05, 2.0, 0.13, 0.0),
    (3.0, 0.5, 0.5, 1.0, 0.0, 0.5, 0.0),
    (3.0, 0.5, 0.5, 1.0, 1.0, 0.8, 1.0),
    (5.0, 0.3, 0.4, 2.5, 0.0, 0.3, 0.0),
    (5.0, 0.3, 0.4, 2.5, 3.0, 1.3, 2.0),
    (2.0, 1.7, 0.6, 0.05, 1.0, 0.7, 0.0),
    (10.0, 0.6, 1 / 3, 0.05, 1.5, 0.6, 0.5),
    (0.0, 0.5, 0.5, 0.2, 4.0, 0.4, 0.0),
]


def _ext(p):
    a, om, eta, z, aa, oa, ph = p
    return (a, om, eta), {"zeta": z, "a_A": aa, "Omega_A": oa, "phi_A": ph}


def test_matches_switch_model_solve_ivp():
    """Same event sequence, event times within 1e-7, on every point; all event kinds seen."""
    kinds_seen = set()
    zetas = set()
    for p in REFERENCE_POINTS:
        args, kw = _ext(p)
        ref = reference_events_damped(Model(*args, kw["zeta"], kw["a_A"], kw["Omega_A"],
                                            kw["phi_A"]), 60.0)
        tr = simulate(*args, 60.0, **kw)
        assert len(ref) >= 3, p
        assert list(tr.events["kind"]) == [e[3] for e in ref], p
        np.testing.assert_allclose(tr.events["t"], [e[0] for e in ref], rtol=0, atol=1e-7)
        np.testing.assert_allclose(tr.events["x"], [e[1] for e in ref], rtol=0, atol=1e-7)
        kinds_seen |= {e[3] for e in ref}
        zetas.add(kw["zeta"])
    assert kinds_seen == {"stick_start", "stick_end", "reversal"}
    assert {0.05, 1.0, 2.5} <= zetas


def _gauss(lo, hi, n=24):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (hi - lo) * x + 0.5 * (hi + lo), 0.5 * (hi - lo) * w


@pytest.mark.parametrize("p", [REFERENCE_POINTS[1], REFERENCE_POINTS[3], REFERENCE_POINTS[5],
                               REFERENCE_POINTS[8]])
def test_energy_balance(p):
    """W_A + W_B = friction dissipation + dashpot dissipation + change of stored energy.

    Stored energy E = (x - x_A)^2/2 + x'^2/2.  Each phase (between events) is
    integrated by Gauss-Legendre on the solver's closed-form dense output.
    """
    (a, om, eta), kw = _ext(p)
    z, aa, oa, ph = kw["zeta"], kw["a_A"], kw["Omega_A"], kw["phi_A"]
    t_end = 50.0
    ev = simulate(a, om, eta, t_end, **kw).events
    edges = np.concatenate(([0.0], ev["t"], [t_end]))
    nodes, weights, owner = [], [], []
    for i in range(len(edges) - 1):
        if edges[i + 1] - edges[i] <= 0:
            continue
        # each phase split in pieces of length <= 1: the rule is exact far beyond 1e-12
        m = int(math.ceil((edges[i + 1] - edges[i]) / 1.0))
        for j in range(m):
            lo = edges[i] + (edges[i + 1] - edges[i]) * j / m
            hi = edges[i] + (edges[i + 1] - edges[i]) * (j + 1) / m
            x_, w_ = _gauss(lo, hi)
            nodes.append(x_)
            weights.append(w_)
            owner.append(np.full(x_.size, i))
    t = np.concatenate(nodes)
    w = np.concatenate(weights)
    ds = simulate(a, om, eta, t_end, sample_times=np.r_[0.0, t, t_end], as_xarray=False,
                  outputs={"dense"}, **kw).dense
    x, v, st = ds["x"][1:-1], ds["v"][1:-1], ds["sticking"][1:-1]
    u = a * om * np.cos(om * t)
    xA = aa * np.sin(oa * t + ph)
    uA = aa * oa * np.cos(oa * t + ph)
    aB = -a * om**2 * np.sin(om * t)
    f_req = aB + 2 * z * (u - uA) + x - xA
    f = np.where(st, f_req, -eta * np.sign(v - u))
    W_B = np.sum(w * f * u)
    W_A = -np.sum(w * ((x - xA) + 2 * z * (v - uA)) * uA)
    D_fric = -np.sum(w * f * (v - u))
    D_dash = np.sum(w * 2 * z * (v - uA) ** 2)

    def energy(xx, vv, tt):
        return 0.5 * (xx - aa * math.sin(oa * tt + ph)) ** 2 + 0.5 * vv**2

    dE = energy(ds["x"][-1], ds["v"][-1], t_end) - energy(ds["x"][0], ds["v"][0], 0.0)
    scale = abs(W_B) + abs(W_A) + abs(D_fric) + abs(D_dash) + abs(dE)
    assert D_fric >= 0 and D_dash >= 0
    assert abs(W_A + W_B - D_fric - D_dash - dE) <= 1e-10 * scale


def test_limits_reproduce_todays_kernel():
    """zeta -> 0 and a_A -> 0 (and exactly 0 through the extended kernel): today's events."""
    for om, eta in [(0.6, 1 / 3), (0.09, 1 / 3), (0.3, 0.8), (1.7, 1.0)]:
        base = simulate(10.0, om, eta, 200.0).events
        for kw in ({"zeta": 1e-16}, {"a_A": 1e-16, "Omega_A": 0.77},
                   {"zeta": 1e-16, "a_A": 1e-16}):
            ev = simulate(10.0, om, eta, 200.0, **kw).events
            assert list(ev["kind"]) == list(base["kind"])
            np.testing.assert_allclose(ev["t"], base["t"], rtol=0, atol=1e-12)
            np.testing.assert_allclose(ev["x"], base["x"], rtol=0, atol=1e-12)
        ev = simulate_extended(10.0, om, eta, 200.0).events  # zeta = a_A = 0 exactly
        np.testing.assert_allclose(ev["t"], base["t"], rtol=0, atol=1e-12)


def test_critical_damping_is_continuous():
    """zeta = 1 -+ 1e-9 and 1 give the same run to O(1e-9): no cancellation at zeta = 1."""
    runs = [simulate(3.0, 0.5, 0.5, 80.0, zeta=z, a_A=1.0, Omega_A=0.8, phi_A=1.0,
                     dt=0.25, outputs={"events", "dense"}, as_xarray=False)
            for z in (1 - 1e-9, 1.0, 1 + 1e-9)]
    for r in (runs[0], runs[2]):
        assert list(r.events["kind"]) == list(runs[1].events["kind"])
        np.testing.assert_allclose(r.events["t"], runs[1].events["t"], rtol=0, atol=1e-7)
        np.testing.assert_allclose(r.dense["x"], runs[1].dense["x"], rtol=0, atol=1e-7)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.5, 1 - 1e-12, 1.0, 1 + 1e-12, 1 + 1e-6, 2.5,
                                  40.0])
def test_damped_propagator_against_expm(zeta):
    q = (1 - zeta) * (1 + zeta)
    rt = math.sqrt(abs(q))
    mpmath.mp.dps = 40
    A = mpmath.matrix([[0, 1], [-1, -2 * mpmath.mpf(zeta)]])
    for s in (1e-9, 1e-3, 0.7, 3.0, 25.0, 300.0):
        c, sS, cm1 = damped_basis(s, zeta, q, rt)
        got = np.array([[c + zeta * sS, sS], [-sS, c - zeta * sS]])
        want = np.array(mpmath.expm(A * mpmath.mpf(s)).tolist(), dtype=float)
        # sin(300) alone carries ~300 eps of argument rounding: 1e-13 is the float64 level
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * max(1.0, np.abs(want).max()))
        assert abs(cm1 - (c - 1.0)) <= 1e-15 + 1e-13 * abs(c - 1.0)
    # tiny s: c - 1 keeps its relative accuracy (the search relies on it); Taylor:
    # c(s) - 1 = -zeta s + (2 zeta^2 - 1) s^2 / 2 + O(s^3)
    s = 1e-10
    _, _, cm1 = damped_basis(s, zeta, q, rt)
    want = -zeta * s + (2 * zeta**2 - 1) * s * s / 2
    assert cm1 == pytest.approx(want, rel=1e-8)


def _one_period(p, y, n):
    """Period n -> n + 1 of the stroboscopic map, from state y at the section."""
    (a, om, eta), kw = _ext(p)
    T = 2 * math.pi / om
    ph = math.fmod(kw["Omega_A"] * n * T + kw["phi_A"], 2 * math.pi)
    tr = simulate(a, om, eta, T, x0=y[0], v0=y[1], zeta=kw["zeta"], a_A=kw["a_A"],
                  Omega_A=kw["Omega_A"], phi_A=ph, outputs=())
    return np.array([tr.final_state["x"], tr.final_state["v"]])


@pytest.mark.parametrize("p", [REFERENCE_POINTS[1], REFERENCE_POINTS[3], REFERENCE_POINTS[5],
                               REFERENCE_POINTS[6], REFERENCE_POINTS[8]])
def test_period_jacobians_match_finite_differences(p):
    """Extended saltation matrices and damped flows = central differences of the solver."""
    (a, om, eta), kw = _ext(p)
    n_tr, n_rec = 6, 6
    r = run_sweep_extended(a, om, eta, n_transient=n_tr, n_record=n_rec, outputs=("tangent",),
                           **kw)
    P = np.stack([r["strobe_x"][0], r["strobe_v"][0]], axis=-1)
    J = r["jacobian"][0]
    checked = 0
    for i in range(1, len(P)):
        y = P[i - 1]
        n = n_tr + i - 1
        np.testing.assert_allclose(_one_period(p, y, n), P[i], atol=1e-9)
        sliding = abs(y[1] - a * om) > 1e-6
        h = 1e-6
        for j in ([0, 1] if sliding else [0]):
            e = np.zeros(2)
            e[j] = h
            fd = (_one_period(p, y + e, n) - _one_period(p, y - e, n)) / (2 * h)
            scale = 1 + np.abs(J[i][:, j]).max()
            np.testing.assert_allclose(J[i][:, j], fd, atol=2e-5 * scale)
            checked += 1
    assert checked >= 5


@pytest.mark.parametrize("delta", [1e-9, -1e-9, 1e-6, -1e-6])
def test_two_frequency_stick_end_grazing_decided(delta):
    """|f_req| peaks at 1 + delta (two frequencies): crossing iff delta > 0, at the peak."""
    a, om, eta, z, aa, oa = 0.6, 0.5, 0.5, 0.3, 0.3, 1.3
    md = make_model(a, om, eta, z, aa, oa, 0.0, 0.0)

    def f_no_lam(s):
        th, ps = om * s, oa * s
        return (a * (1 - om**2) * math.sin(th) + 2 * z * a * om * math.cos(th)
                - aa * math.sin(ps) - 2 * z * aa * oa * math.cos(ps))

    # the global maximum of f on [0, 30] by a fine scan + bounded minimisation
    s_grid = np.linspace(0, 30, 30001)
    vals = np.array([f_no_lam(s) for s in s_grid])
    i = int(np.argmax(vals))
    res = minimize_scalar(lambda s: -f_no_lam(s), bounds=(s_grid[i - 1], s_grid[i + 1]),
                          method="bounded", options={"xatol": 1e-13})
    s_peak, f_peak = res.x, -res.fun
    assert vals.min() > f_peak - 2.0  # the lower boundary is never reached
    lam = 1.0 + delta - f_peak
    # the start: forcing phases 0 (their sin and cos), lam = x - x_B
    at = At(0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, lam, a * om)
    s_len, b, st, _, _, _ = stick_end(md, at, lam, 30.0, 1e-13)
    if delta > 0:
        assert st == 0 and b == 1.0
        assert abs(s_len - s_peak) <= 3 * math.sqrt(delta) + 1e-6
    else:
        assert st == 1  # sticking lasts to the horizon: a near miss never ends it


def test_bad_input_names_the_parameter():
    cases = [({"zeta": -0.1}, "zeta"), ({"zeta": math.nan}, "zeta"), ({"a_A": -1.0}, "a_A"),
             ({"a_A": math.inf}, "a_A"), ({"a_A": 1.0, "Omega_A": 0.0}, "Omega_A"),
             ({"a_A": 1.0, "Omega_A": -2.0}, "Omega_A"),
             ({"a_A": 1.0, "phi_A": 7.0}, "phi_A"), ({"zeta": 0.1, "Omega_A": math.nan},
                                                     "Omega_A"),
             ({"a_A": 1.0, "Omega_A": 1.0}, "Omega_A")]
    for kw, name in cases:
        with pytest.raises(ParameterError, match=name):
            simulate(10.0, 0.6, 1 / 3, 10.0, **kw)
    with pytest.raises(ParameterError, match="zeta"):
        run_sweep_extended(10.0, 0.6, 1 / 3, n_transient=1, n_record=1, zeta=[0.1, -1.0])


def test_long_horizon_periods_plus_phase():
    """A two-frequency run of 20000 forcing periods stays on the same events as one in pieces.

    Restarting from the final state of the first half (with A's phase carried as
    Omega_A t mod 2 pi) gives the same final state: nothing grows with the run.
    """
    a, om, eta, z, aa, oa = 10.0, 0.6, 1 / 3, 0.05, 1.0, 0.6 * math.sqrt(2)
    T = 2 * math.pi / om
    n = 20000
    full = simulate(a, om, eta, n * T, zeta=z, a_A=aa, Omega_A=oa, outputs=())
    half = simulate(a, om, eta, n // 2 * T, zeta=z, a_A=aa, Omega_A=oa, outputs=())
    fs = half.final_state
    ph = math.fmod(oa * (n // 2) * T, 2 * math.pi)
    rest = simulate(a, om, eta, n // 2 * T, zeta=z, a_A=aa, Omega_A=oa, phi_A=ph,
                    x0=fs["x"], v0=fs["v"], outputs=(),
                    start_sliding=None if fs["phase"] == "stick" else int(fs["sign"]))
    assert fs["phase"] == "slide"
    assert full.status == "ok" and full.n_events >= 2 * n - 2
    assert abs(rest.final_state["x"] - full.final_state["x"]) < 1e-8
    assert abs(rest.final_state["v"] - full.final_state["v"]) < 1e-8


def test_overdamped_creep_reaches_the_horizon():
    """zeta = 5, A and B at rest, released at x0 = 3: the block creeps towards x = eta.

    v_rel never returns to zero: the run ends at the horizon, sliding, on the closed
    form of the over-damped free motion (40-digit reference).
    """
    zeta, eta, x0, t_end = 5.0, 1 / 3, 3.0, 100.0
    tr = simulate(0.0, 0.5, eta, t_end, zeta=zeta, x0=x0)
    assert tr.status == "ok" and len(tr.events) == 0 and tr.n_events == 0
    assert tr.final_state["phase"] == "slide" and tr.final_state["sign"] == -1.0
    mpmath.mp.dps = 40
    k = mpmath.sqrt(mpmath.mpf(zeta) ** 2 - 1)
    t = mpmath.mpf(t_end)
    y = mpmath.e ** (-zeta * t) * (mpmath.cosh(k * t) + zeta / k * mpmath.sinh(k * t))
    assert tr.final_state["x"] == pytest.approx(float(eta + (x0 - eta) * y), rel=1e-12)


def test_step_budget_continues_the_phase():
    """Past 1e5 safe steps the driver continues the same phase (zeta = 10: t ~ 3000).

    By then x - eta is far below one ulp of x, so the restarted phase sees x = eta
    exactly, v_rel reaches zero at the rounding level and the block sticks at x = eta
    (|f_req| = eta): the physical limit, reached with a clear outcome, and the
    continuation is counted in n_events.
    """
    tr = simulate(0.0, 0.5, 1 / 3, 6000.0, zeta=10.0, x0=3.0)
    assert tr.n_vrel_evals > 100_000  # the budget of one search call was spent
    assert tr.status == "stuck_forever"
    assert tr.n_events == len(tr.events) + 1  # one continuation, one stick start
    assert list(tr.events["kind"]) == ["stick_start"] and tr.events["t"][0] > 3000
    assert tr.final_state["x"] == 1 / 3


def test_creep_ends_at_the_rounding_level():
    """zeta = 5: the creep's search reaches v_rel = 0 at the rounding level (x = eta).

    The block sticks there, within one search call (no continuation), at the same
    physical limit as a continued phase does.
    """
    tr = simulate(0.0, 0.5, 1 / 3, 8000.0, zeta=5.0, x0=3.0)
    assert tr.status == "stuck_forever"
    assert tr.n_events == len(tr.events) == 1
    assert list(tr.events["kind"]) == ["stick_start"] and tr.events["t"][0] > 4000
    assert tr.final_state["x"] == 1 / 3


def _slide_signal(base):
    """A sliding signal: damped free velocity (zeta = 0.3) plus two harmonics."""
    from stickslip.kernels import damped_phases as dp

    zeta = 0.3
    cf = np.zeros(N_CF)
    harm = [(0.7, 0.3, 0.1), (1.3, -0.2, 0.05)]
    # the coefficients; first_zero derives the bounds (K3 R + sum w^2 amp, ...) itself
    vals = {dp.CF_ZETA: zeta, dp.CF_BASE: base, dp.CF_SGN: 1.0, dp.CF_Y0: 0.4,
            dp.CF_Y1: -0.2, dp.CF_HOM: 1.0, dp.CF_W1: 0.7, dp.CF_P1: 0.3, dp.CF_Q1: 0.1,
            dp.CF_W2: 1.3, dp.CF_P2: -0.2, dp.CF_Q2: 0.05}
    for i, v in vals.items():
        cf[i] = v
    return cf, zeta, harm


@pytest.mark.parametrize("delta", [1e-9, -1e-9, 1e-6, -1e-6])
def test_sliding_grazing_decided(delta):
    """The minimum of a damped two-harmonic v_rel put at +-1e-9, +-1e-6 (40-digit reference).

    Above zero the phase goes on to the horizon; below, the first zero is the
    crossing just before the minimum.
    """
    from stickslip.kernels.damped_phases import Z_HORIZON, Z_ROOT, first_zero

    _, zeta, harm = _slide_signal(0.0)
    mpmath.mp.dps = 40
    A = mpmath.matrix([[0, 1], [-1, -2 * mpmath.mpf(zeta)]])

    def incr(s, k=0):  # k-th derivative of y'(s) - y'(0) + harmonic increments
        s = mpmath.mpf(s)
        yv = A**k * mpmath.expm(A * s) * mpmath.matrix([0.4, -0.2])
        out = yv[1] + (mpmath.mpf(0.2) if k == 0 else 0)
        for w, p, qq in harm:
            ph = w * s + k * mpmath.pi / 2  # d^k/ds^k sin(ws) = w^k sin(ws + k pi/2)
            out += w**k * (p * mpmath.sin(ph) + qq * mpmath.cos(ph)) - (qq if k == 0 else 0)
        return out

    wd = math.sqrt(1 - zeta**2)

    def incr_float(s):  # the same in float64, textbook form, for the scan only
        # y = e^{-zeta s}(y0 cos wd s + (y1 + zeta y0)/wd sin wd s), differentiated
        c0, c1 = 0.4, (-0.2 + zeta * 0.4) / wd
        e = math.exp(-zeta * s)
        yp = e * ((-zeta * c0 + wd * c1) * math.cos(wd * s)
                  + (-zeta * c1 - wd * c0) * math.sin(wd * s))
        return yp + 0.2 + sum(p * math.sin(w * s) + qq * (math.cos(w * s) - 1)
                              for w, p, qq in harm)

    grid = np.linspace(0.0, 12.0, 1201)
    vals = np.array([incr_float(s) for s in grid])
    i = int(np.argmin(vals))
    s_min = mpmath.mpf(grid[i])
    for _ in range(6):  # Newton on the first derivative from 0.01 away: 40 digits
        s_min -= incr(s_min, 1) / incr(s_min, 2)
    g_min = incr(s_min)
    s_min = float(s_min)
    assert vals.min() < 0 and 0.5 < s_min < 11.5
    cf, _, _ = _slide_signal(float(-g_min + delta))
    s, st, _ = first_zero(cf, 0.0, 12.0, 1e-13, True)
    if delta > 0:
        assert st == Z_HORIZON and s == 12.0
    else:
        assert st == Z_ROOT
        curv = float(incr(s_min, 2))
        expect = s_min - math.sqrt(2 * -delta / curv)
        assert abs(s - expect) <= 1e-3 * math.sqrt(-delta) + 1e-9
