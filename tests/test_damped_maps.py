"""Den Hartog's combined Coulomb + viscous non-stop boundary (maps.g_viscous) against the solver."""

import math

import numpy as np
import pytest

from stickslip import ParameterError, simulate

from stickslip.analysis import maps

ETA = 1 / 3


def test_reduces_to_the_undamped_boundary():
    om = np.array([0.15, 0.3, 0.45, 0.6, 0.8, 1.2, 2.0])
    np.testing.assert_allclose(maps.g_viscous(om, 0.0), maps.g_den_hartog(om), rtol=1e-12)
    x, v = maps.viscous_cycle_state(om, ETA, 0.0)
    np.testing.assert_array_equal(x, 0.0)
    np.testing.assert_allclose(v, -ETA * maps.tan_half_pi_over(om), rtol=1e-14)
    # continuous in zeta at 0 (away from the poles) and finite at the poles once damped
    np.testing.assert_allclose(maps.g_viscous(om, 1e-9), maps.g_den_hartog(om), rtol=1e-6)
    assert math.isinf(maps.g_viscous(1 / 3, 0.0))
    assert np.all(np.isfinite(maps.g_viscous([1 / 3, 1.0, 0.2], 0.05)))


@pytest.mark.parametrize("om,zeta", [(0.6, 0.2), (0.15, 0.05), (1.5, 1.0), (0.45, 2.5),
                                     (0.25, 0.2), (1.2, 0.2)])
def test_boundary_separates_the_cycle_from_its_failure(om, zeta):
    """Just above a = eta g_zeta the cycle runs exactly; just below it breaks in a half period.

    (0.15, 0.05) has its supremum inside the half period (v_rel reaches zero there),
    the others at the reversal (the block sticks there).
    """
    g = maps.g_viscous(om, zeta)
    X, V = maps.viscous_cycle_state(om, ETA, zeta)
    P = math.pi / om
    for factor in (1.001, 0.999):
        a = factor * ETA * g
        phi = maps.viscous_cycle_phase(a, om, ETA, zeta)
        ev = simulate(a, om, ETA, 3 * P + 1e-6, zeta=zeta, x0=X, v0=V, phase0=phi,
                      start_sliding=-1).events
        # the start is the cycle's reversal point to rounding: where v_rel(0) rounds to
        # the sliding direction itself (e.g. -8e-17) no event is recorded at t = 0
        ev = ev[ev["t"] > 1e-9 * P]
        clean = (len(ev) == 3 and all(ev["kind"] == "reversal")
                 and np.allclose(ev["t"], P * np.arange(1, 4), rtol=0, atol=1e-9 * P)
                 and np.allclose(ev["x"], X * np.array([-1, 1, -1]), rtol=0, atol=1e-9))
        assert clean == (factor > 1), (factor, list(ev["kind"]), ev["t"] / P)


def test_damping_moves_the_boundary_both_ways():
    """Light damping raises the boundary below resonance; above it (1.2) zeta = 0.2 lowers it."""
    om = np.array([0.3, 0.45, 0.6, 0.8, 1.2, 2.0])
    g0, g1, g2 = (maps.g_viscous(om, z) for z in (0.0, 0.05, 0.2))
    assert np.all(g1 > g0)
    assert g2[4] < g0[4]
    assert maps.sliding_possible_viscous(1.01 * ETA * g1, om, ETA, 0.05).all()
    assert not maps.sliding_possible_viscous(0.99 * ETA * g1, om, ETA, 0.05).any()


def test_bad_zeta_is_refused():
    for z in (-0.1, math.nan, math.inf):
        with pytest.raises(ParameterError, match="zeta"):
            maps.g_viscous(0.6, z)


def test_long_horizon_on_the_exact_viscous_cycle():
    """10^5 forcing periods on Den Hartog's damped cycle: the last events sit at n P, x = +-X.

    Time is carried as periods + phase, so the 2e5-th event time is as accurate as the
    first (checked to 1e-8 absolute at tau ~ 1e6).
    """
    om, zeta = 0.6, 0.05
    g = maps.g_viscous(om, zeta)
    a = 1.5 * ETA * g
    X, V = maps.viscous_cycle_state(om, ETA, zeta)
    phi = maps.viscous_cycle_phase(a, om, ETA, zeta)
    P = math.pi / om
    n = 100_000
    tr = simulate(a, om, ETA, 2 * n * P + 1e-6, zeta=zeta, x0=X, v0=V, phase0=phi,
                  start_sliding=-1, transient=(2 * n - 4) * P - 1e-6)
    ev = tr.events
    assert tr.n_events == 2 * n + 1 and len(ev) == 5
    assert all(ev["kind"] == "reversal")
    k = np.rint(ev["t"] / P)
    np.testing.assert_allclose(ev["t"], k * P, rtol=0, atol=1e-8)
    np.testing.assert_allclose(ev["x"], X * (-1.0) ** k, rtol=0, atol=1e-8)
