"""The baseline methods are real and converge to the exact solution (they are compared fairly)."""

import math

import numpy as np
import pytest

from stickslip import simulate
from stickslip.peers.baselines import moreau_jean, smoothed_radau, switch_ivp

A, ETA = 10.0, 1.0 / 3.0


def reference(Om, periods=6, eta=ETA):
    T = 2 * math.pi / Om
    samp = np.arange(1, periods + 1) * T
    tr = simulate(A, Om, eta, periods * T, sample_times=samp)
    return tr, samp, periods * T


@pytest.mark.parametrize("method", ["RK45", "DOP853", "LSODA"])
@pytest.mark.parametrize("Om", [0.09, 0.6])
def test_switch_ivp_converges_with_rtol(method, Om):
    tr, samp, t_end = reference(Om)
    errs = []
    for rtol in (1e-7, 1e-10):
        r = switch_ivp(A, Om, ETA, t_end, method=method, rtol=rtol, sample_t=samp)
        assert r.ok, r.message
        assert np.array_equal(r.events_kind, tr.events["code"])
        errs.append(np.max(np.abs(r.events_t - tr.events["t"])))
    assert errs[1] < 1e-6 and errs[1] < errs[0] / 10


@pytest.mark.parametrize("Om", [0.09, 0.6, 0.99])
def test_moreau_jean_first_order_convergence(Om):
    tr, samp, t_end = reference(Om)
    T = 2 * math.pi / Om
    errs = []
    for k in (4, 5):
        r = moreau_jean(A, Om, ETA, t_end, h=T / 10**k, sample_t=samp)
        assert np.array_equal(r.events_kind, tr.events["code"])
        errs.append(np.max(np.abs(r.sample_x - tr.dense.x.values)))
    # event-capturing with an exact relay: first order in h
    assert 4 < errs[0] / errs[1] < 25


def test_smoothed_friction_approaches_coulomb_for_eta_one():
    """eta = 1: the tanh law has the right limit; the error shrinks with eps."""
    Om = 0.6
    tr, samp, t_end = reference(Om, periods=4, eta=1.0)
    errs = [np.max(np.abs(smoothed_radau(A, Om, 1.0, t_end, eps=e, sample_t=samp).sample_x
                          - tr.dense.x.values)) for e in (1e-2, 1e-4)]
    assert errs[1] < errs[0] and errs[1] < 1e-3


def test_switch_ivp_reports_chattering_instead_of_hanging():
    """DOP853 at rtol 1e-5 chatters between phases at Omega = 0.09: reported, bounded."""
    tr, samp, t_end = reference(0.09)
    r = switch_ivp(A, 0.09, ETA, t_end, method="DOP853", rtol=1e-5, sample_t=samp)
    assert not r.ok and "Zeno" in r.message
    assert len(r.events_t) < 2000
