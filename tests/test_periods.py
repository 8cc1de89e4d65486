"""Period detection for p > 1: subharmonic stick-slip orbits of the paper's a = 10, eta = 1/3.

The truth is a long run read by a recurrence check written here: after 4800
forcing periods the stroboscopic points repeat after p periods (to 1e-9) and
after no smaller number of periods (they differ by > 1e-2).  The classifier,
which sees only 500 + 200 periods from rest, must report exactly that p.
"""

import math

import numpy as np
import pytest

from stickslip import classify, simulate

A, ETA = 10.0, 1.0 / 3.0

# (Omega, period) found by a scan of classify_batch near the values the issue
# names, each in the middle of its window and confirmed by the long run below
SUBHARMONICS = [(0.212, 3), (0.08885, 5), (0.2193, 7), (0.09265, 8)]


def _long_run_strobe(Om, n_skip=4800, n_keep=240):
    T = 2 * math.pi / Om
    tr = simulate(A, Om, ETA, (n_skip + n_keep) * T, transient=n_skip * T, strobe_phase=0.0,
                  outputs=("strobe", "events"), as_xarray=False)
    return np.stack([tr.strobe["x"], tr.strobe["v"]], axis=-1), tr


def _recurrence(P, q):
    return float(np.max(np.abs(P[q:] - P[:-q])))


@pytest.mark.parametrize("Om,p", SUBHARMONICS)
def test_subharmonic_period_is_exact(Om, p):
    P_long, tr = _long_run_strobe(Om)
    # the truth: recurrence after p periods, after no smaller one
    assert _recurrence(P_long, p) < 1e-9
    for q in range(1, p):
        assert _recurrence(P_long, q) > 1e-2, q
    c = classify(A, Om, ETA)
    assert c.period == p
    assert c.response == "stick-slip" and c.converged
    # its section points are the long run's p points
    pts = c.strobe.x.values[-p:], c.strobe.v.values[-p:]
    for x, v in zip(*pts):
        d = np.hypot(P_long[-p:, 0] - x, P_long[-p:, 1] - v)
        assert d.min() < 1e-6
    # stick phases per orbit period = stick starts in p forcing periods of the long run
    T = 2 * math.pi / Om
    ev = tr.events
    t0 = ev["t"][-1] - (ev["t"][-1] % T)  # a section time before the last event
    window = (ev["t"] >= t0 - p * T) & (ev["t"] < t0)
    assert c.n_stick_per_period == int(np.sum(ev["kind"][window] == "stick_start"))
    assert c.n_stick_per_period > 0
    # the multipliers are those of the p-period map: an attracting orbit
    assert np.abs(c.multipliers).max() < 1
