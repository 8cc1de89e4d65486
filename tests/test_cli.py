"""The command line: help, CSV events, clear errors."""

import csv
import subprocess
import sys

import numpy as np

from stickslip import simulate


def run(*args):
    return subprocess.run([sys.executable, "-m", "stickslip.cli", *args], capture_output=True,
                          text=True, timeout=120)


def test_help_explains_every_command():
    r = run("--help")
    assert r.returncode == 0
    for word in ("simulate", "verify", "figures-from-archive", "dimensionless"):
        assert word in r.stdout
    r = run("simulate", "--help")
    for opt in ("--a", "--Omega", "--eta", "--t-end", "--x0", "--v0", "--events"):
        assert opt in r.stdout


def test_simulate_writes_events_csv(tmp_path):
    out = tmp_path / "events.csv"
    r = run("simulate", "--a", "10", "--Omega", "0.09", "--eta", "0.3333333333333333",
            "--t-end", "300", "--x0", "0.1", "--v0", "0.2", "--events", str(out))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0]) == ["t", "x", "v", "kind"]
    ev = simulate(10, 0.09, 0.3333333333333333, 300, x0=0.1, v0=0.2).events
    assert [r["kind"] for r in rows] == list(ev["kind"])
    np.testing.assert_array_equal([float(r["t"]) for r in rows], ev["t"])  # repr round-trips
    np.testing.assert_array_equal([float(r["x"]) for r in rows], ev["x"])
