"""The Makefile's targets as a user calls them (``make study CONFIG=...``).

Each test runs ``make`` on the real Makefile with ``VENV`` pointing at a stand-in
environment: its ``python`` runs this interpreter and its ``snakemake`` is a wrapper that
records its arguments and environment, then runs the real Snakemake as a dry run
(``-n`` first, so the rest of the command line is parsed exactly as the user's).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).parent / "snakemake"

pytestmark = pytest.mark.skipif(
    shutil.which("make") is None or not SNAKEMAKE.exists(), reason="needs make and snakemake")


def _venv(tmp_path, stamps=("test",)):
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    # a script, not a symlink: a symlinked interpreter outside its environment loses
    # the environment's packages (the Makefile runs `python -m stickslip...`)
    python = venv / "bin" / "python"
    python.write_text(f'#!/bin/sh\nexec "{sys.executable}" "$@"\n')
    python.chmod(0o755)
    log = tmp_path / "calls.log"
    wrapper = venv / "bin" / "snakemake"
    wrapper.write_text(f'#!/bin/sh\necho "SLURM_CONF=$SLURM_CONF $*" >> "{log}"\n'
                       f'exec "{SNAKEMAKE}" -n "$@"\n')
    wrapper.chmod(0o755)
    for s in stamps:
        stamp = venv / f".installed-{s}"
        stamp.touch()
        t = (ROOT / "pyproject.toml").stat().st_mtime + 1
        os.utime(stamp, (t, t))
    return venv, log


def _make(*args, venv):
    return subprocess.run(["make", "--no-print-directory", f"VENV={venv}", *args],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_study_runs_its_archive_step(tmp_path):
    """`--configfile FILE archive` read `archive` as a second config file."""
    venv, log = _venv(tmp_path)
    r = _make("study", "CONFIG=config/test.yaml", venv=venv)
    assert r.returncode == 0, r.stdout + r.stderr
    calls = log.read_text().splitlines()
    assert len(calls) == 2, calls
    assert "archive" in calls[1].split() and "FileNotFoundError" not in r.stderr


def test_workflow_targets_do_not_reinstall_what_test_installed(tmp_path):
    venv, _ = _venv(tmp_path, stamps=("test",))
    r = _make("-n", "study", "CONFIG=config/test.yaml", venv=venv)
    assert r.returncode == 0, r.stderr
    r = _make("study", "CONFIG=config/test.yaml", venv=venv)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "pip install" not in r.stdout and "[workflow] is installed" in r.stdout
    assert (venv / ".installed-workflow").exists()
    # without [test] or [cluster], [workflow] is installed (shown by a dry run only)
    bare, _ = _venv(tmp_path / "bare", stamps=())
    r = _make("-n", "paper", venv=bare)
    assert "pip install --quiet --no-compile -e '.[workflow]'" in r.stdout, r.stdout


def test_local_runs_skip_the_slurm_probe(tmp_path):
    """A local run gives Snakemake an empty SLURM config (the plugin's scontrol probe
    answers at once instead of waiting ~9 s for a controller)."""
    venv, log = _venv(tmp_path)
    for target in ("paper", "archive", "lint"):
        r = _make("-n", target, venv=venv)
        assert r.returncode == 0, r.stderr
        snakemake_lines = [line for line in r.stdout.splitlines() if "bin/snakemake" in line]
        assert snakemake_lines and all(line.startswith("SLURM_CONF=/dev/null ")
                                       for line in snakemake_lines), (target, r.stdout)
    r = _make("-n", "cluster-test", venv=venv)  # the real SLURM keeps its config
    assert "SLURM_CONF" not in r.stdout, r.stdout


def test_venv_says_where_the_commands_are(tmp_path):
    venv, _ = _venv(tmp_path)
    r = _make("venv", venv=venv)
    assert r.returncode == 0, r.stderr
    assert f"source {venv}/bin/activate" in r.stdout and f"{venv}/bin/stickslip" in r.stdout
