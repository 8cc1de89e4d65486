"""Starts at any forcing phase: ``phase0`` in the batch kernel, the classifier and sweep grids.

The independent truth is the trajectory itself: a start at forcing phase phi
from the state that a phase-0 run passes through at tau* = phi / Omega *is* that
run, shifted in time.  Both windows count whole forcing periods from forcing
phase 0, so the shifted run must reach the same final state and record the same
stroboscopic samples, to rounding.
"""

import math

import numpy as np
import pytest

from stickslip.analysis import classification

from stickslip import simulate
from stickslip.model.params import ParameterError
from stickslip.solve.sweep import run_sweep
from stickslip.workflow import pipeline, sweeps
from stickslip.workflow.registry import ConfigError, scene_settings

# (a, Omega, eta, phi): periodic stick-slip and slide responses of the paper's system
CASES = [(10.0, 0.6, 1 / 3, 1.9), (10.0, 0.09, 1 / 3, 4.4), (2.0, 1.3, 0.5, 0.7)]


def _state_at(a, om, eta, phi):
    """State of the phase-0 run from rest at tau* = phi / Omega.

    A sticking state gets the support's velocity exactly (v_rel = 0 to the bit,
    as the start rule needs to stick again); a sliding one restarts as it is.
    """
    tr = simulate(a, om, eta, phi / om, outputs=())
    fs = tr.final_state
    if fs["phase"] == "stick":
        return fs["x"], (a * om) * math.cos(phi)
    return fs["x"], fs["v"]


@pytest.mark.parametrize("a, om, eta, phi", CASES)
def test_a_start_at_phase_phi_continues_the_phase_zero_run(a, om, eta, phi):
    x1, v1 = _state_at(a, om, eta, phi)
    kw = dict(n_transient=3, n_record=6, outputs=("strobe", "slide_ends", "counts"))
    ref = run_sweep([a], [om], [eta], **kw)
    got = run_sweep([a], [om], [eta], x0=[x1], v0=[v1], phase0=[phi], **kw)
    np.testing.assert_allclose(got["strobe_x"], ref["strobe_x"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(got["strobe_v"], ref["strobe_v"], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(got["n_slide_ends"], ref["n_slide_ends"])
    n = int(ref["n_slide_ends"][0])
    np.testing.assert_allclose(got["slide_x"][0, :n], ref["slide_x"][0, :n], atol=1e-9)
    # entry 0 counts from the run's start (not a whole period); the periods agree
    np.testing.assert_array_equal(got["stick_starts"][:, 1:], ref["stick_starts"][:, 1:])
    np.testing.assert_array_equal(got["reversals"][:, 1:], ref["reversals"][:, 1:])
    np.testing.assert_allclose(got["final"][0, 1:3], ref["final"][0, 1:3], atol=1e-9)


def test_the_window_ends_at_forcing_phase_zero():
    """A batch run from phase phi covers (k_end 2 pi - phi) / Omega of time, as simulate."""
    a, om, eta, phi = 10.0, 0.6, 1 / 3, 2.5
    r = run_sweep([a], [om], [eta], phase0=[phi], x0=[0.3], v0=[0.2], n_transient=2,
                  n_record=4, outputs=("strobe",))
    T = (6 * 2 * math.pi - phi) / om
    tr = simulate(a, om, eta, T, x0=0.3, v0=0.2, phase0=phi, outputs=())
    assert r["final"][0, 0] == pytest.approx(T, rel=1e-13)
    np.testing.assert_allclose(r["final"][0, 1:3], [tr.final_state["x"], tr.final_state["v"]],
                               atol=1e-10)


def test_each_point_of_a_batch_starts_at_its_own_phase():
    """Mixed start phases in one batch: every point's record is that point's run alone."""
    a = np.array([1.0, 10.0, 30.0, 10.0])
    om = np.array([0.3, 0.6, 1.5, 0.09])
    ph = np.array([0.0, 2.0, 5.5, 1.0])
    kw = dict(n_transient=5, n_record=8, outputs=("strobe", "tangent"))
    got = run_sweep(a, om, 0.5, phase0=ph, **kw)
    for i in range(a.size):
        one = run_sweep(a[i], om[i], 0.5, phase0=ph[i], **kw)
        for k in ("strobe_x", "strobe_v", "jacobian", "final"):
            np.testing.assert_array_equal(got[k][i], one[k][0])
    # and the phases matter: phase 0 gives other records at the shifted points
    ref = run_sweep(a, om, 0.5, **kw)
    assert not np.allclose(got["strobe_x"][1:], ref["strobe_x"][1:])
    np.testing.assert_array_equal(got["strobe_x"][0], ref["strobe_x"][0])


def test_the_classifier_takes_the_start_phase():
    a, om, eta, phi = CASES[0]
    x1, v1 = _state_at(a, om, eta, phi)
    kw = dict(n_transient=40, n_record=16)
    ref = classification.classify_batch([a], [om], eta, **kw)
    got = classification.classify_batch([a], [om], eta, x0=x1, v0=v1, phase0=phi, **kw)
    for v in ("response", "period", "n_stick_per_period", "n_reversals_per_period"):
        np.testing.assert_array_equal(got[v].values, ref[v].values)
    assert float(got["lyapunov"][0]) == pytest.approx(float(ref["lyapunov"][0]), abs=1e-6)
    assert float(got["phase0"][0]) == phi and got["phase0"].attrs["units"] == "rad"
    one = classification.classify(a, om, eta, x0=x1, v0=v1, phase0=phi, **kw)
    assert one.response == classification.RESPONSES[int(ref["response"][0])]
    # the record's times are tau, counted from the start at phase phi
    n0 = int(one.strobe["n"][0])
    assert float(one.strobe["t"][0]) == pytest.approx((2 * math.pi * n0 - phi) / om)


@pytest.mark.parametrize("bad", [-0.1, 2 * math.pi, math.nan])
def test_a_phase_outside_zero_two_pi_is_refused(bad):
    with pytest.raises(ParameterError, match="phase0"):
        run_sweep([1.0], [0.5], [0.5], phase0=[bad], n_transient=1, n_record=1)
    with pytest.raises(ParameterError, match="phase0"):
        classification.classify_batch([1.0], [0.5], 0.5, phase0=bad)


def test_a_sweep_over_the_start_phase():
    cfg = {"scenes": {"s": {"kind": "sweep", "n_transient": 3, "n_record": 8,
                            "grid": {"a": 10.0, "Omega": 0.6, "eta": 1 / 3, "v0": 0.5,
                                     "phase0": {"lin": [0.0, 6.0], "n": 4}},
                            "outputs": ["poincare", "period"]}}}
    s = scene_settings(cfg, "s")
    ds = sweeps.reduce_points("s", s, "main",
                              pipeline.run_points("s", s, "main", sweeps.flat_grid(s),
                                                  threads=1))
    assert ds["poincare_x"].dims == ("phase0", "record")
    np.testing.assert_array_equal(ds["phase0"].values, np.linspace(0.0, 6.0, 4))
    assert ds["phase0"].attrs["units"] == "rad"
    for i, phi in enumerate(ds["phase0"].values):
        r = run_sweep([10.0], [0.6], [1 / 3], v0=[0.5], phase0=[phi], n_transient=3,
                      n_record=8, outputs=("strobe",))
        np.testing.assert_array_equal(ds["poincare_x"].values[i], r["strobe_x"][0])
    # the start phase matters: different phases reach different records after 3 periods
    assert np.ptp(ds["poincare_x"].values[:, 0]) > 1e-6
    bad = {"scenes": {"s": {**cfg["scenes"]["s"], "grid": {**cfg["scenes"]["s"]["grid"],
                                                           "phase0": [0.0, 7.0]}}}}
    with pytest.raises(ConfigError, match="phase0"):
        scene_settings(bad, "s")
