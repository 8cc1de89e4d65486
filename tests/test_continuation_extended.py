"""Continuation in the extended model (dashpot, spring support at Omega_A = Omega).

Truths: Den Hartog's combined Coulomb + viscous non-stop boundary
(``maps.g_viscous``, solved with a scalar root-finder), simulate()'s dense output
(for the closed-form sliding velocity behind the graze margin) and simulate()
residuals of the branch points.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from stickslip.analysis import maps

from stickslip import simulate
from stickslip.continuation import BIFURCATIONS, continue_orbit
from stickslip.continuation.orbit import _damped_slide
from stickslip.model.params import ParameterError

ETA = 1.0 / 3.0
FLAG = {v: k for k, v in BIFURCATIONS.items()}


def _residual(q, x, v):
    tr = simulate(q["a"], q["Omega"], ETA, 2 * math.pi / q["Omega"], x0=float(x),
                  v0=float(v), outputs=(), as_xarray=False,
                  **{k: q[k] for k in ("zeta", "a_A", "phi_A") if k in q})
    fs = tr.final_state
    return max(abs(fs["x"] - x), abs(fs["v"] - v)) / (1 + max(abs(x), abs(v)))


@pytest.mark.parametrize("Omega, zeta, kind", [(0.6, 0.05, "reversal"), (0.4, 0.05, "graze"),
                                               (0.8, 1.5, "reversal")])
def test_viscous_sliding_cycle_ends_at_den_hartog(Omega, zeta, kind):
    ref = brentq(lambda a: a - ETA * maps.g_viscous(Omega, zeta), 0.05, 30.0, xtol=1e-15)
    ds = continue_orbit(1.5 * ref, Omega, ETA, parameter="a", stop=0.01, zeta=zeta)
    last = ds.isel(step=-1)
    assert int(last.bifurcation) == FLAG["grazing"]
    assert str(last.event_boundary.values) == kind
    assert abs(float(last.a) - ref) <= 1e-8
    for a, x, v in zip(ds.a.values, ds.x.values, ds.v.values):
        assert _residual({"a": a, "Omega": Omega, "zeta": zeta}, x, v) <= 1e-10


def test_damped_slide_closed_form_matches_simulate():
    q = {"a": 4.0, "Omega": 0.55, "eta": ETA, "zeta": 0.1, "a_A": 0.7, "phi_A": 0.3}
    T = 2 * math.pi / q["Omega"]
    tr = simulate(4.0, 0.55, ETA, 3 * T, zeta=0.1, a_A=0.7, phi_A=0.3, dt=0.01,
                  as_xarray=False)
    ev = tr.events
    k = int(np.flatnonzero(ev["code"] != 0)[1])  # a phase after a reversal or a stick end
    t0, t1 = ev["t"][k], ev["t"][k + 1]
    d = tr.dense
    sel = (d["t"] > t0 + 1e-6) & (d["t"] < t1 - 1e-6)
    s = d["t"][sel] - t0
    vrel = d["v"][sel] - q["a"] * q["Omega"] * np.cos(q["Omega"] * d["t"][sel])
    sgm = float(np.sign(vrel[len(vrel) // 2]))
    g = _damped_slide(q, ev["x"][k], ev["v"][k], sgm, t0, s)
    assert s.size > 20
    np.testing.assert_allclose(g, sgm * vrel, rtol=0, atol=1e-10)


def test_spring_support_branch_points_are_orbits():
    ds = continue_orbit(10.0, 0.6, ETA, parameter="a_A", stop=1.5, a_A=0.2, Omega_A=0.6,
                        zeta=0.05, x0=0.7, v0=0.0)
    assert ds.attrs["end_reason"] == "stop reached" and float(ds.a_A[-1]) == 1.5
    for aA, x, v in zip(ds.a_A.values, ds.x.values, ds.v.values):
        assert _residual({"a": 10.0, "Omega": 0.6, "zeta": 0.05, "a_A": aA}, x, v) <= 1e-10


@pytest.mark.parametrize("kw, match", [
    ({"parameter": "Omega_A", "stop": 1.0, "a_A": 1.0}, "Omega_A' cannot be continued"),
    ({"parameter": "a", "stop": 1.0, "a_A": 0.1, "Omega_A": 0.85}, "Omega_A must equal Omega"),
    ({"parameter": "a_A", "stop": 1.0, "Omega_A": 0.85}, "Omega_A must equal Omega"),
    ({"parameter": "zeta", "stop": -1.0}, "zeta"),
])
def test_extended_bad_input_named(kw, match):
    with pytest.raises(ParameterError, match=match):
        continue_orbit(10.0, 0.6, ETA, x0=0.7, v0=0.0, **kw)
