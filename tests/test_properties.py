"""Property-based checks of the event conditions over (a, Omega, eta, x0, v0)."""


import numpy as np
from hypothesis import given, settings, strategies as st

from stickslip import simulate

from conftest import assert_event_conditions

params = st.tuples(
    st.floats(0.0, 20.0),  # a
    st.floats(0.05, 5.0),  # Omega
    st.floats(0.0, 1.0),  # eta
    st.floats(-5.0, 5.0),  # x0
    st.floats(-5.0, 5.0),  # v0
)


@settings(max_examples=150, deadline=None)
@given(params)
def test_event_conditions(p):
    a, Om, eta, x0, v0 = p
    tr = simulate(a, Om, eta, 120.0, x0=x0, v0=v0, max_events=200000)
    ev = tr.events
    if len(ev) == 0:
        return
    scale = 1.0 + a + abs(x0) + abs(v0)
    assert_event_conditions(ev, a, Om, eta, scale)
    k = ev["kind"]
    # a stick_end always follows a stick_start (or the initial sticking phase)
    starts = np.flatnonzero(k == "stick_end")
    for i in starts:
        assert i == 0 or k[i - 1] == "stick_start"


@settings(max_examples=60, deadline=None)
@given(params)
def test_continuity_across_events(p):
    """x and v are continuous: dense samples just either side of each event agree."""
    a, Om, eta, x0, v0 = p
    ev = simulate(a, Om, eta, 60.0, x0=x0, v0=v0).events
    ev = ev[(ev["t"] > 1e-6) & (ev["t"] < 60.0 - 1e-6)]
    if len(ev) == 0:
        return
    h = 1e-7
    times = np.sort(np.concatenate([ev["t"] - h, ev["t"] + h]))
    d = simulate(a, Om, eta, 60.0, x0=x0, v0=v0, sample_times=times).dense
    x = d.x.values.reshape(-1, 2)
    v = d.v.values.reshape(-1, 2)
    scale = 1.0 + a * (1 + Om**2) + abs(x0) + abs(v0)
    # over 2h the state moves by at most h * (|v| + |a|) with |a| <= scale
    assert np.all(np.abs(x[:, 1] - x[:, 0]) <= 2 * h * 3 * scale)
    assert np.all(np.abs(v[:, 1] - v[:, 0]) <= 2 * h * 3 * scale)
    np.testing.assert_allclose(x.mean(axis=1), ev["x"], atol=4 * h * scale)
