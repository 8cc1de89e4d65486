"""The extended model through the public entry points: classify, classify_batch, the CLI."""

import csv
import math

import numpy as np
import pytest

from stickslip import classify, classify_batch, simulate
from stickslip.cli import main


def test_classify_dispatches_and_labels():
    c = classify(10.0, 0.6, 1 / 3, zeta=0.05, n_transient=200, n_record=40)
    assert c.response == "slide" and c.period == 1 and c.n_reversals_per_period == 2
    # det of the monodromy = e^{-2 zeta T} (Liouville, trace -2 zeta) times the
    # reversal saltations z''+/z''- = (-eta sig+ - f_req)/(-eta sig- - f_req)
    T = 2 * math.pi / 0.6
    ev = simulate(10.0, 0.6, 1 / 3, 240 * T, zeta=0.05, transient=239 * T).events
    assert len(ev) == 2
    f = -10 * 0.36 * np.sin(0.6 * ev["t"]) + 2 * 0.05 * 6 * np.cos(0.6 * ev["t"]) + ev["x"]
    sig_after = -np.sign(f)
    det = math.exp(-2 * 0.05 * T) * np.prod((-sig_after / 3 - f) / (sig_after / 3 - f))
    assert np.prod(c.multipliers).real == pytest.approx(det, rel=1e-9)
    assert c.lyapunov < 0
    assert c.lyapunov == pytest.approx(math.log(np.abs(c.multipliers).max()), abs=0.02)
    s = classify(0.5, 0.5, 0.5, zeta=0.2, n_transient=20, n_record=20)
    assert s.response == "stick"
    q = classify(10.0, 0.09, 1 / 3, zeta=0.05, a_A=2.0, Omega_A=0.13, n_transient=50,
                 n_record=40)
    # two frequencies (0.13/0.09 irrational-like): the run completes and is labelled
    assert q.response != "undetermined"
    assert np.all(np.isfinite(q.strobe.x.values))


def test_classify_batch_matches_single_points_and_records_parameters():
    a = np.array([10.0, 0.5, 10.0])
    om = np.array([0.6, 0.5, 0.6])
    z = np.array([0.05, 0.2, 0.0])
    aa = np.array([0.0, 0.0, 1.0])
    ds = classify_batch(a, om, 1 / 3, zeta=z, a_A=aa, Omega_A=0.77, n_transient=100,
                        n_record=40, threads=1)
    for name in ("zeta", "a_A", "Omega_A", "phi_A"):
        assert name in ds.coords and "long_name" in ds[name].attrs
    for i in range(3):
        c = classify(a[i], om[i], 1 / 3, zeta=z[i], a_A=aa[i], Omega_A=0.77, n_transient=100,
                     n_record=40)
        assert ds.response.values[i] == {"stick": 0, "slide": 1, "stick-slip": 2,
                                         "quasi-periodic": 3, "chaotic": 4,
                                         "undetermined": 5}[c.response]
        assert ds.lyapunov.values[i] == pytest.approx(c.lyapunov, abs=1e-12)


def test_cli_flags_pass_through(tmp_path, capsys):
    out = tmp_path / "ev.csv"
    rc = main(["simulate", "--a", "3", "--Omega", "0.5", "--eta", "0.5", "--t-end", "40",
               "--zeta", "1.0", "--a-A", "1.0", "--Omega-A", "0.8", "--phi-A", "1.0",
               "--events", str(out)])
    assert rc == 0
    rows = list(csv.DictReader(out.open()))
    ev = simulate(3, 0.5, 0.5, 40, zeta=1.0, a_A=1.0, Omega_A=0.8, phi_A=1.0).events
    assert [r["kind"] for r in rows] == list(ev["kind"])
    np.testing.assert_array_equal([float(r["t"]) for r in rows], ev["t"])
    capsys.readouterr()
    rc = main(["simulate", "--a", "3", "--Omega", "0.5", "--eta", "0.5", "--t-end", "40",
               "--zeta", "-1", "--events", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "zeta" in err[0]


def test_paper_model_never_loads_the_extended_kernel():
    """zeta = 0, a_A = 0 runs today's kernels; the extended one is imported only on demand."""
    import subprocess
    import sys

    code = ("import sys; from stickslip import simulate, classify; "
            "simulate(10, 0.6, 1/3, 50.0); classify(10, 0.6, 1/3, n_transient=5, n_record=8); "
            "assert 'stickslip.kernels.damped_engine' not in sys.modules; "
            "simulate(10, 0.6, 1/3, 50.0, zeta=0.1); "
            "assert 'stickslip.kernels.damped_engine' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_general_sweep_kind_takes_the_extended_parameters():
    """The registry's ``sweep`` kind passes zeta / a_A / Omega_A to the solver as keywords."""
    from stickslip.damped import run_sweep_extended
    from stickslip.workflow import sweeps
    from stickslip.workflow.registry import scene_settings

    cfg = {"scenes": {"s": {"kind": "sweep", "n_transient": 20, "n_record": 8,
                            "outputs": ["response", "slide_end_x", "stick_fraction"],
                            "grid": {"a": 10.0, "Omega": 0.6, "eta": 1 / 3, "zeta": 0.05,
                                     "a_A": [0.0, 2.0], "Omega_A": 0.85}}}}
    s = scene_settings(cfg, "s")
    ds = sweeps.compute_points("s", s, "main", sweeps.flat_grid(s), 1)
    ref = run_sweep_extended(10.0, 0.6, 1 / 3, zeta=0.05, a_A=[0.0, 2.0], Omega_A=0.85,
                             n_transient=20, n_record=8, outputs=("slide_ends",))
    for i in range(2):
        n = int(ref["n_slide_ends"][i])
        np.testing.assert_array_equal(ds.slide_end_x.values[i, :n], ref["slide_x"][i, :n])
