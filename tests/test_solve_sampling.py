"""Sampling of a trajectory by ``simulate``: dense output on a dt grid, strobe samples.

Independent truths: the grid ``transient + k dt`` itself; while the block sticks it moves
with the support (``x = x_i + a (sin(Omega t) - sin(Omega t_i))``, ``v = a Omega
cos(Omega t)``, ``t_i`` the stick start), so every dense sample inside a sticking phase
(between a stick start and the next event of an events-only run) is flagged sticking
and lies on that motion, every sample inside a sliding phase is not flagged; strobe
samples are at every time in ``[transient, t_end]`` with ``Omega t + phase0 =
strobe_phase (mod 2 pi)``, counted here independently, with the states dense output
gives there.
"""

import math

import numpy as np
import pytest

from stickslip import simulate

A, OM, ETA = 10.0, 0.09, 1 / 3  # period-1 stick-slip: long sticking phases
T = 2 * math.pi / OM


def test_dense_grid_starts_at_the_transient_and_flags_the_sticking_phases():
    transient, t_end, dt = 1.3 * T, 3.1 * T, 0.25
    d = simulate(A, OM, ETA, t_end, dt=dt, transient=transient, outputs=("dense",)).dense
    t = d.t.values
    n = int(math.floor((t_end - transient) / dt + 1e-9)) + 1
    np.testing.assert_allclose(t, transient + dt * np.arange(n), rtol=0, atol=1e-12 * t_end)
    ev = simulate(A, OM, ETA, t_end).events
    stick = d.sticking.values
    n_in = {True: 0, False: 0}
    for i in range(len(ev) - 1):
        m = (t > ev["t"][i] + 1e-9) & (t < ev["t"][i + 1] - 1e-9)
        sticking = str(ev["kind"][i]) == "stick_start"
        assert np.all(stick[m] == sticking), (i, str(ev["kind"][i]))
        n_in[sticking] += int(m.sum())
        if sticking:
            xs = ev["x"][i] + A * (np.sin(OM * t[m]) - math.sin(OM * ev["t"][i]))
            np.testing.assert_allclose(d.x.values[m], xs, rtol=0, atol=1e-10 * A)
            np.testing.assert_allclose(d.v.values[m], A * OM * np.cos(OM * t[m]), rtol=0,
                                       atol=1e-12 * A)
    assert n_in[True] > 50 and n_in[False] > 50  # both phases sampled


@pytest.mark.parametrize("phase0, strobe_phase, transient", [
    (1.0, 2.5, 1.7 * T), (2.5, 1.0, 1.2 * T), (0.0, 0.0, 0.0), (4.0, 4.0, 0.3 * T)])
def test_strobe_samples_are_every_section_crossing_with_the_dense_state(phase0, strobe_phase,
                                                                          transient):
    t_end = 6.4 * T
    tr = simulate(A, OM, ETA, t_end, transient=transient, phase0=phase0,
                  strobe_phase=strobe_phase, outputs=("strobe",))
    t = tr.strobe.t.values
    # every crossing of the section in [transient, t_end], counted independently
    k = np.arange(-2, 12)
    cand = (2 * math.pi * k + strobe_phase - phase0) / OM
    want = cand[(cand >= transient - 1e-9) & (cand <= t_end + 1e-9)]
    np.testing.assert_allclose(t, want, rtol=1e-13, atol=1e-12 * t_end)
    np.testing.assert_allclose(np.mod(OM * t + phase0 - strobe_phase + 1.0, 2 * math.pi),
                               1.0, atol=1e-12)
    dense = simulate(A, OM, ETA, t_end, phase0=phase0, sample_times=t,
                     outputs=("dense",)).dense
    np.testing.assert_allclose(tr.strobe.x.values, dense.x.values, rtol=0, atol=1e-11 * A)
    np.testing.assert_allclose(tr.strobe.v.values, dense.v.values, rtol=0, atol=1e-11 * A)
