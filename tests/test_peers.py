"""The peer switch models (PathSim, diffrax, numbalsoda) against the exact solver.

Each peer is skipped only when its package is absent (``pip install '.[peers]'``).
Short horizons keep the suite cheap; diffrax compiles once per (rtol, sample count),
so every diffrax run here uses rtol 1e-9 and three samples.
"""

import math

import numpy as np
import pytest

from stickslip.peers import simulators as peers

from stickslip import simulate
from stickslip.peers.trade_study import pareto_check, peer_summary, run_trade_study

A, ETA = 10.0, 1.0 / 3.0
PERIODS = 3

RUNNERS = {
    "pathsim": (peers.pathsim_switch, 1e-6),
    "diffrax": (peers.diffrax_switch, 1e-9),
    "numbalsoda": (peers.numbalsoda_switch, 1e-9),
}


def needs(name):
    return pytest.mark.skipif(not peers.peer_available(name),
                              reason=f"{peers.PEERS[name]} not installed (extra [peers])")


PEER_PARAMS = [pytest.param(n, marks=needs(n)) for n in RUNNERS]


def reference(Om, eta=ETA, periods=PERIODS):
    T = 2 * math.pi / Om
    samp = np.arange(1, periods + 1) * T
    return simulate(A, Om, eta, periods * T, sample_times=samp), samp, periods * T


def f_req(a, Om, t, x):
    return x - a * Om * Om * np.sin(Om * t)


@pytest.mark.parametrize("name", PEER_PARAMS)
@pytest.mark.parametrize("Om,eta", [(0.09, ETA), (0.6, ETA), (0.3, 1.0)])
def test_peer_matches_exact_events_and_strobe(name, Om, eta):
    """Same event sequence as the exact solver; times and strobe errors at the rtol scale."""
    tr, samp, t_end = reference(Om, eta)
    fun, rtol = RUNNERS[name]
    r = fun(A, Om, eta, t_end, rtol=rtol, sample_t=samp)
    assert r.ok, r.message
    kinds, times = r.events_kind, r.events_t
    if name == "pathsim" and eta == 1.0:
        # Measured, documented in docs/trade_study.md: PathSim resolves the stick end to
        # its event tolerance on either side of |f_req| = 1; with eta = 1 a departure at
        # |f_req| < 1 turns v_rel backwards at once: a zero-length extra "reversal".
        extra = (kinds == 2) & (np.diff(times, prepend=-1.0) < 1e-6) \
            & (np.roll(kinds, 1) == 1)
        assert extra.any()
        kinds, times = kinds[~extra], times[~extra]
    assert np.array_equal(kinds, tr.events["code"])
    # loose rtol for PathSim (pure Python: 1e-6 keeps it at a second)
    bound = 1e-3 if name == "pathsim" else 1e-5
    assert np.max(np.abs(times - tr.events["t"])) < bound
    assert np.max(np.abs(r.sample_x - tr.dense.x.values)) < bound
    assert r.final_sticking == (tr.final_state["phase"] == "stick")


@pytest.mark.parametrize("name", PEER_PARAMS)
def test_peer_applies_the_modified_coulomb_law(name):
    """At Omega = 0.09 the run has stick starts, stick ends and reversals: stick starts
    have |f_req| <= eta, reversals |f_req| > eta, stick ends |f_req| = 1."""
    Om = 0.09
    tr, samp, t_end = reference(Om)
    fun, rtol = RUNNERS[name]
    r = fun(A, Om, ETA, t_end, rtol=rtol, sample_t=samp)
    f = np.abs(f_req(A, Om, r.events_t, r.events_x))
    k = r.events_kind
    assert {0, 1, 2} <= set(k.tolist())
    assert np.all(f[k == 0] <= ETA + 1e-9)
    assert np.all(f[k == 2] > ETA)
    tol = 1e-3 if name == "pathsim" else 1e-6
    assert np.all(np.abs(f[k == 1] - 1.0) < tol)


@needs("numbalsoda")
def test_numbalsoda_converges_with_rtol():
    Om = 0.6
    tr, samp, t_end = reference(Om)
    errs = [np.max(np.abs(peers.numbalsoda_switch(A, Om, ETA, t_end, rtol=rt, sample_t=samp)
                          .sample_x - tr.dense.x.values)) for rt in (1e-6, 1e-10)]
    assert errs[1] < errs[0] / 100


@needs("diffrax")
def test_diffrax_vmap_sweep_matches_exact_final_states():
    """The vmapped batch agrees with the exact solver's final states (non-chaotic points)."""
    a = np.array([10.0, 10.0, 2.0, 50.0])
    Om = np.array([0.09, 0.6, 1.5, 0.3])
    out = peers.diffrax_sweep(a, Om, ETA, n_periods=2, rtol=1e-9)
    assert out["ok"].all()
    for i in range(a.size):
        tr = simulate(a[i], Om[i], ETA, 2 * 2 * math.pi / Om[i])
        assert abs(out["x"][i] - tr.final_state["x"]) < 1e-5
        assert out["n_events"][i] == tr.n_events


def test_missing_peer_names_the_extra():
    with pytest.raises(ImportError, match=r"stickslip\[peers\]"):
        peers._require("no_such_package_for_stickslip")
    with pytest.raises(ValueError, match="peer must be one of"):
        peers.peer_available("matlab")


def test_peer_rejects_bad_input_before_work():
    from stickslip.model.params import ParameterError

    for fun, _ in RUNNERS.values():
        with pytest.raises(ParameterError, match="eta"):
            fun(A, 0.6, 1.5, 10.0)
    with pytest.raises(ValueError, match="sample_t"):
        peers.numbalsoda_switch(A, 0.6, ETA, 10.0, sample_t=[1.0, 3.0])


@needs("numbalsoda")
def test_trade_study_runs_peers_and_checks_the_front():
    """A one-case study with a peer: rows, Pareto check and ratios come out consistent."""
    cases = [("short_Omega0.6", A, 0.6, ETA, PERIODS)]
    settings = {"exact": [1e-13], "numbalsoda-LSODA": [1e-9]}
    ds = run_trade_study(cases=cases, settings=settings, repeats=1)
    assert set(ds["method"].values.tolist()) == {"exact", "numbalsoda-LSODA"}
    peer = ds["method"].values == "numbalsoda-LSODA"
    assert np.isfinite(ds["compile_seconds"].values[peer]).all()
    assert np.isnan(ds["compile_seconds"].values[~peer]).all()
    front = pareto_check(ds)["short_Omega0.6"]
    ex = ~peer
    dominated = bool((ds["cpu_seconds"].values[peer] <= ds["cpu_seconds"].values[ex]).all()
                     and (ds["strobe_error"].values[peer]
                          <= np.maximum(ds["strobe_error"].values[ex], 1e-16)).all())
    assert front["on_front"] == (not dominated)
    (row,) = peer_summary(ds)
    expect = float(ds["cpu_seconds"].values[peer][0] / ds["cpu_seconds"].values[ex][0])
    assert row["method"] == "numbalsoda-LSODA" and row["speedup"] == pytest.approx(expect)
