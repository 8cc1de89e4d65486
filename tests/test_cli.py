"""The command line: help, CSV events, clear errors."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from stickslip import simulate

ROOT = Path(__file__).resolve().parents[1]


def run(*args):
    # a bound, not a speed check: a command whose kernels are not cached yet compiles them
    # first (the extended kernel's first compile alone took ~110 s on a loaded 2-core VM)
    return subprocess.run([sys.executable, "-m", "stickslip.cli", *args], capture_output=True,
                          text=True, timeout=600)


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
    assert b"\r" not in out.read_bytes()  # Unix line endings (csv's default is CRLF)


def test_events_on_standard_output():
    r = run("simulate", "--a", "10", "--Omega", "0.6", "--eta", "0.3333333333333333",
            "--t-end", "50", "--events", "-")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("t,x,v,kind\n") and "\r" not in r.stdout
    assert "written to standard output" in r.stderr and "written to -" not in r.stderr


def test_classify_error_quotes_the_value_as_given():
    """Like simulate: ``got -1.5``, not the classifier's ``got array([-1.5])``."""
    r = main_run("classify", "--a", "-1.5", "--Omega", "0.6", "--eta", "0.3")
    assert_one_line_error(r, 2, "a (", ">= 0", "got -1.5")
    assert "array" not in r.stderr
    r = main_run("classify", "--a", "10", "--Omega", "0.6", "--eta", "1.5")
    assert_one_line_error(r, 2, "eta", "[0, 1]", "got 1.5")


def test_classify_help_shows_the_classifiers_defaults():
    from stickslip import cli
    from stickslip.analysis.classification import DEFAULTS

    assert cli.CLASSIFY_DEFAULTS == {k: DEFAULTS[k] for k in cli.CLASSIFY_DEFAULTS}
    text = " ".join(run("classify", "--help").stdout.split())
    for name, flag in (("n_transient", "--n-transient"), ("n_record", "--n-record"),
                       ("tol", "--tol"), ("lyap_tol", "--lyap-tol")):
        assert flag in text and f"(default {DEFAULTS[name]})" in text, (flag, text)


def test_warmup_compiles_through_the_workflows_function(monkeypatch):
    """``stickslip warmup`` and the workflow's warm_numba_cache rule run one function."""
    import inspect

    from stickslip import kernel_warmup
    from stickslip.workflow import job

    calls = []
    monkeypatch.setattr(kernel_warmup, "warm_kernels",
                        lambda extended=True, baselines=True, records=False, pwl=False:
                        calls.append(extended and baselines and records and pwl) or 1.25)
    r = main_run("warmup")
    assert r.returncode == 0 and calls == [True], r.stderr
    assert "kernels ready in 1.2 s" in r.stderr and "numba cache" in r.stderr
    assert main_run("warmup", "--paper-only").returncode == 0 and calls == [True, False]
    body = inspect.getsource(job._warm_numba_cache)
    assert "warm_kernels(" in body and "classify_batch" not in body
    assert "warmup" in run("--help").stdout


# ---------------------------------------------------------------------------
# every expected failure: one line on stderr, a non-zero exit code, no traceback
# ---------------------------------------------------------------------------

SIM = ("simulate", "--a", "10", "--Omega", "0.6", "--eta", "0.3333333333333333",
       "--t-end", "100")


def main_run(*args):
    """``stickslip ARGS`` in this process (what the console script runs), stderr captured."""
    import contextlib
    import io
    import types

    from stickslip import cli

    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = cli.main(list(args))
        except SystemExit as exc:  # argparse
            code = exc.code
    return types.SimpleNamespace(returncode=code, stderr=err.getvalue())


def assert_one_line_error(r, code, *words):
    assert r.returncode == code, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("stickslip: error: "), r.stderr
    for w in words:
        assert w in lines[0], (w, r.stderr)


def test_event_budget_is_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "out.csv"
    r = run(*SIM, "--max-events", "3", "--events", str(out))
    assert_one_line_error(r, 1, "max_events=3")
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_missing_folder_is_checked_before_the_run(tmp_path):
    target = tmp_path / "nonexistent" / "x.csv"
    r = main_run(*SIM, "--events", str(target))
    assert_one_line_error(r, 1, str(target.parent), "no such folder")


def test_output_that_is_a_folder_or_below_a_file(tmp_path):
    r = main_run(*SIM, "--events", str(tmp_path))
    assert_one_line_error(r, 1, str(tmp_path), "is a folder")
    f = tmp_path / "plain"
    f.write_text("")
    r = main_run(*SIM, "--events", str(f / "x.csv"))
    assert_one_line_error(r, 1, str(f))


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
def test_unwritable_folder(tmp_path):
    # /proc refuses new files even for root (os.access cannot tell beforehand)
    r = main_run(*SIM, "--events", "/proc/stickslip-events.csv")
    assert_one_line_error(r, 1, "/proc")


def test_invalid_parameter_and_usage_errors_exit_2():
    r = main_run("simulate", "--a", "10", "--Omega", "0.6", "--eta", "1.5", "--t-end", "100",
            "--events", "-")
    assert_one_line_error(r, 2, "eta")
    r = main_run("simulate", "--Omega", "0.6", "--eta", "0.5", "--t-end", "100", "--events", "-")
    assert_one_line_error(r, 2, "--a")
    r = main_run("simulate", *SIM[1:], "--max-events", "many", "--events", "-")
    assert_one_line_error(r, 2, "--max-events")


def test_step_budget_is_one_line(monkeypatch, capsys, tmp_path):
    """A sliding phase that exhausts its safe-step budget (SimulationError)."""
    from stickslip import cli
    from stickslip.solve import trajectory

    def stuck(*a, **k):
        raise trajectory.SimulationError("a sliding phase exhausted its safe-step budget "
                                         "(a=10, Omega=0.6, eta=0.33, stopped at t=1)")

    monkeypatch.setattr(trajectory, "simulate", stuck)
    code = cli.main(list(SIM[:-2]) + ["--t-end", "100", "--events", str(tmp_path / "e.csv")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1 and "safe-step budget" in err[0]
    assert list(tmp_path.iterdir()) == []


def test_a_bug_keeps_its_traceback(monkeypatch):
    """Only expected failures are shortened; anything else still raises."""
    from stickslip import cli
    from stickslip.solve import trajectory

    monkeypatch.setattr(trajectory, "simulate", lambda *a, **k: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        cli.main(list(SIM) + ["--events", "-"])


@pytest.mark.parametrize("command", ["verify", "figures-from-archive"])
def test_missing_and_corrupt_archives(tmp_path, command):
    missing = tmp_path / "missing.tar.gz"
    r = main_run(command, str(missing), *(["--out", str(tmp_path / "f")] if command != "verify"
                                     else []))
    assert_one_line_error(r, 1, str(missing), "no such file")
    assert r.stderr.count(str(missing)) == 1, r.stderr  # named once
    junk = tmp_path / "junk.tar.gz"
    junk.write_bytes(b"\x1f\x8b" + bytes(range(256)) * 4)
    r = main_run(command, str(junk), *(["--out", str(tmp_path / "f")] if command != "verify"
                                  else []))
    assert_one_line_error(r, 1, "not a readable .tar.gz archive")
    assert not (tmp_path / "f").exists()


def test_bad_config_file(tmp_path):
    """stickslip sweep CONFIG: a missing file, invalid YAML, a value out of range: exit 2."""
    import yaml

    out = tmp_path / "o.nc"
    missing = tmp_path / "missing.yaml"
    r = main_run("sweep", str(missing), "--scene", "fig07", "--out", str(out))
    assert_one_line_error(r, 2, str(missing))
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenes: [unclosed\n")
    r = main_run("sweep", str(bad), "--scene", "fig07", "--out", str(out))
    assert_one_line_error(r, 2, "not valid YAML")
    cfg = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
    cfg["scenes"]["fig07"]["eta"] = 1.5
    bad.write_text(yaml.safe_dump(cfg))
    r = main_run("sweep", str(bad), "--scene", "fig07", "--out", str(out))
    assert_one_line_error(r, 2, "eta")
    assert not out.exists()


def test_classify_takes_the_extended_model_and_reports_its_provenance():
    import json

    r = run("classify", "--a", "10", "--Omega", "0.6", "--eta", "0.3333333333333333",
            "--a-A", "1", "--Omega-A", "0.85", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    c = __import__("stickslip").classify(10, 0.6, 1 / 3, a_A=1.0, Omega_A=0.85)
    assert (out["period"], out["settled_by"], out["a_A"], out["Omega_A"]) == \
        (c.period, c.settled_by, 1.0, 0.85)
    assert out["period"] % 12 == 0  # the common forcing period of 0.85 / 0.6 = 17 / 12
    bad = run("classify", "--a", "10", "--Omega", "0.6", "--eta", "0.3", "--zeta", "-1")
    assert bad.returncode == 2 and "zeta" in bad.stderr and "Traceback" not in bad.stderr
