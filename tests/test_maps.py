"""Analytic maps (Sec. 2.3, 3.1-3.3) against closed values, definitions and the solver."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import minimize_scalar

from stickslip.analysis import maps

from stickslip import simulate


def h_printed(Om, z):
    """Eq. (20) exactly as printed (naive; fine away from z = 0, 1)."""
    T = math.tan(math.pi / (2 * Om))
    return Om / math.sin(math.pi * z) * (
        T * (math.cos(math.pi * z / Om) - math.cos(math.pi * z)) - math.sin(math.pi * z / Om))


@pytest.mark.parametrize("n", [2, 4, 10])
def test_g_closed_values_where_tan_vanishes(n):
    """Omega = 1/n with n even: tan(n pi / 2) = 0, h = -sin(n pi z) / (n sin(pi z)).

    |sin(n x)| <= n |sin x| gives sup|h| = 1 (the limit z -> 0), so M = 1 and
    g = M / Omega^2 = n^2.
    """
    Om = 1.0 / n
    assert maps.tan_half_pi_over(Om) == 0.0
    z = np.linspace(1e-4, 1 - 1e-4, 20001)
    hz = maps.h(Om, z)
    np.testing.assert_allclose(hz, -np.sin(n * np.pi * z) / (n * np.sin(np.pi * z)), atol=1e-12)
    assert maps.M(Om) == pytest.approx(1.0, abs=1e-12)
    assert maps.g(Om) == pytest.approx(n**2, rel=1e-12)


@pytest.mark.parametrize("Om", [0.137, 0.29, 0.45, 0.62, 0.83, 1.3, 2.7])
def test_M_matches_definition_to_1e10(Om):
    """sup|h| by an independent dense scan of the printed formula plus bounded refinement."""
    z = np.linspace(0.001, 0.999, 200001)
    vals = np.abs([h_printed(Om, zz) for zz in z[::10]])
    i = int(np.argmax(vals)) * 10
    res = minimize_scalar(lambda zz: -abs(h_printed(Om, zz)),
                          bounds=(z[max(i - 10, 0)], z[min(i + 10, len(z) - 1)]),
                          method="bounded", options={"xatol": 1e-13})
    expected = max(1.0, -res.fun)
    assert maps.M(Om) == pytest.approx(expected, rel=1e-10)
    T = math.tan(math.pi / (2 * Om))
    assert maps.g(Om) == pytest.approx(math.sqrt(expected**2 / Om**4 + T**2 / Om**2), rel=1e-10)


def test_some_M_exceeds_one():
    """The sup term matters somewhere (else (19) would be trivial)."""
    om = np.linspace(0.05, 3.0, 300)
    assert np.any(maps.M(om) > 1.01)


@pytest.mark.parametrize("Om", [1.0, 1 / 3, 1 / 5, 1 / 7, 1 / 9])
def test_g_is_inf_at_the_poles_never_nan(Om):
    assert maps.g(Om) == math.inf
    assert maps.M(Om) == math.inf
    assert not maps.sliding_possible(1e6, Om, 1 / 3)
    assert np.isnan(maps.phase_shift(10.0, Om, 1 / 3)[0])
    # next to the pole: finite, huge, and the mask is still False for moderate a
    for d in (1e-12, -1e-12, 1e-9):
        gv = maps.g(Om + d)
        assert math.isfinite(gv) and gv > 1e6
        assert not maps.sliding_possible(100.0, Om + d, 1 / 3)


def test_vectorised_equals_scalar():
    """Shapes and elementwise agreement (M and g against an independent truth:
    test_independent_truths.py)."""
    om = np.array([0.11, 0.3, 0.5, 0.77, 1.0, 1.4])
    a = np.array([0.5, 2.0, 10.0, 30.0, 3.0, 8.0])
    for fun in (maps.tan_half_pi_over,):
        np.testing.assert_array_equal(fun(om), [fun(o) for o in om])
    np.testing.assert_array_equal(maps.sliding_possible(a, om, 0.5),
                                  [maps.sliding_possible(x, o, 0.5) for x, o in zip(a, om)])
    grid_a, grid_om = np.meshgrid(a, om)
    assert maps.response_regions(grid_a, grid_om, 0.5).shape == grid_a.shape


def test_sticking_conditions():
    assert maps.sticking_possible(10.0, 0.99)  # alpha = 0.199
    assert not maps.sticking_possible(10.0, 0.6)
    assert maps.sticking_stable(10.0, 0.99, 1 / 3)
    assert not maps.sticking_stable(10.0, 0.99, 0.1)
    assert maps.sticking_possible(1e9, 1.0)  # alpha = 0 exactly
    assert maps.c_eta(1.0) == 1.0 and maps.c_eta(1 / 9) == 0.0


@given(st.floats(0.1, 20), st.floats(0.05, 3.0), st.floats(0.0, 1.0))
@settings(max_examples=200, deadline=None)
def test_phase_shift_solves_eq16(a, Om, eta):
    p1, p2 = maps.phase_shift(a, Om, eta)
    T = maps.tan_half_pi_over(Om)
    c = -eta * T / (a * Om)
    if abs(c) <= 1:
        for p in (p1, p2):
            assert math.cos(p) == pytest.approx(c, abs=1e-12)
            assert 0 <= p < 2 * math.pi
        assert math.sin(p2) <= 1e-15
    else:
        assert math.isnan(p1) and math.isnan(p2)


def test_stick_regions():
    R = maps.STICK_REGIONS
    inv = {v: k for k, v in R.items()}
    assert maps.stick_region(0.5, 0.2) == inv["endless"]
    assert maps.stick_region(0.0, 0.999) == inv["endless"]
    assert maps.stick_region(1.5, -0.8) == inv["A1"]  # |1+lam|=0.2 < 1.5 <= |1-lam| = 1.8
    assert maps.stick_region(2.5, 0.1) == inv["A2"]
    assert maps.stick_region(1.5, 0.8) == inv["A3"]
    assert maps.stick_region(-1.5, -0.8) == inv["A1_prime"]
    assert maps.stick_region(-2.5, 0.1) == inv["A2_prime"]
    assert maps.stick_region(0.3, 1.2) == inv["incompatible"]
    # the diamond boundary |alpha| + |lam| = 1 is a tangential touch: still endless
    assert maps.stick_region(0.5, 0.5) == inv["endless"]


@pytest.mark.parametrize("a,Om", [(10.0, 0.99), (3.0, 0.9), (0.5, 0.3), (1e3, 1.0)])
def test_endless_sticking_is_real_inside_11(a, Om):
    assert maps.sticking_possible(a, Om)
    tr = simulate(a, Om, 1 / 3, 50 * 2 * math.pi / Om, x0=0.0, v0=a * Om)  # lam = 0
    assert tr.stuck_forever and len(tr.events) == 0


@pytest.mark.parametrize("a,Om", [(10.0, 0.6), (3.0, 0.5), (1.2, 0.3)])
def test_endless_sticking_fails_outside_11(a, Om):
    assert not maps.sticking_possible(a, Om)
    tr = simulate(a, Om, 1 / 3, 50 * 2 * math.pi / Om, x0=0.0, v0=a * Om)
    assert tr.events["kind"][0] == "stick_end"


def _start_on_cycle(a, Om, eta, periods):
    p1, p2 = maps.phase_shift(a, Om, eta)
    return simulate(a, Om, eta, periods * 2 * math.pi / Om, x0=0.0,
                    v0=a * Om * math.cos(p2), phase0=p2, start_sliding=-1)


CYCLE_POINTS = [(0.6, 1 / 3), (0.45, 0.5), (0.8, 1.0), (1.6, 0.6), (0.27, 0.7), (2.5, 0.3)]


@pytest.mark.parametrize("Om,eta", CYCLE_POINTS)
def test_sliding_cycle_is_real_just_above_17(Om, eta):
    a = float(eta * maps.g(Om)) * (1 + 1e-6)
    tr = _start_on_cycle(a, Om, eta, 6.25)
    ev = tr.events
    T = 2 * math.pi / Om
    assert set(ev["kind"]) == {"reversal"}
    assert len(ev) == 12  # two per period
    np.testing.assert_allclose(ev["x"], 0.0, atol=1e-8)
    np.testing.assert_allclose(ev["t"], np.arange(1, 13) * T / 2, atol=1e-8)


@pytest.mark.parametrize("Om,eta", CYCLE_POINTS)
def test_sliding_cycle_breaks_just_below_17(Om, eta):
    a = float(eta * maps.g(Om)) * (1 - 1e-3)
    p1, p2 = maps.phase_shift(a, Om, eta)
    if np.isnan(p2):
        pytest.skip("no phase solves (16) here: the cycle cannot even start")
    tr = _start_on_cycle(a, Om, eta, 1.25)
    ev = tr.events
    T = 2 * math.pi / Om
    on_cycle = (len(ev) == 2 and set(ev["kind"]) == {"reversal"}
                and np.allclose(ev["t"], [T / 2, T], atol=1e-6)
                and np.allclose(ev["x"], 0.0, atol=1e-6))
    assert not on_cycle


def test_cycle_point_coverage():
    """At least half of the 'just below' cases actually start on the would-be cycle."""
    ok = [not np.isnan(maps.phase_shift(float(e * maps.g(o)) * (1 - 1e-3), o, e)[1])
          for o, e in CYCLE_POINTS]
    assert sum(ok) >= 3


@given(st.floats(0.01, 200), st.floats(0.05, 5.0), st.floats(0.01, 1.0))
@settings(max_examples=300, deadline=None)
def test_sliding_condition_implies_the_locus_bound(a, Om, eta):
    """g >= M / Omega^2 >= 1 / Omega^2, so (17) implies a Omega^2 > eta: the exact locus
    (22) is c(eta) = eta, which the paper's 9 eta/8 - 1/8 undercuts for eta < 1."""
    assert maps.g(Om) >= 1 / Om**2 * (1 - 1e-12)
    if maps.sliding_possible(a, Om, eta):
        assert a * Om**2 > eta * (1 - 1e-12)
    assert maps.c_eta(eta) <= eta + 1e-15


@settings(max_examples=200, deadline=None)
@given(st.floats(0.02, 20.0), st.floats(1e-9, 1.0 - 1e-9))
def test_scalar_h_is_the_array_h(Om, z):
    """The float form used by the suprema's refinement against the array form (eq. 20)."""
    T = float(maps.tan_half_pi_over(Om))
    if not math.isfinite(T):
        return
    want = float(maps.h(Om, z))
    got = maps._h_scalar(Om, T, z)
    assert got == pytest.approx(want, rel=1e-14, abs=1e-14 * (1.0 + abs(T)))


@settings(max_examples=80, deadline=None)
@given(Om=st.floats(0.01, 20.0), n=st.integers(2, 3000))
def test_h_on_the_suprema_grid_is_the_array_form(Om, n):
    """The grid evaluation of sup|h| (one Omega, many z) against :func:`maps.h`, bit for bit."""
    z = (np.arange(n) + 0.5) / n
    T = float(maps.tan_half_pi_over(Om))  # as _grid_sup computes it, once
    np.testing.assert_array_equal(maps._h_grid(Om, T, z), maps.h(Om, z))
