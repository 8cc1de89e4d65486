"""Messages name what is wrong in plain numbers; the compile notice is said once per cache."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from stickslip import ParameterError
from stickslip.cli import main
from stickslip.continuation import continue_boundary, continue_orbit
from stickslip.kernels import cache as kernel_cache
from stickslip.workflow.registry import ConfigError, load_config_file, resolve_config

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("call,text", [
    (lambda: continue_orbit(10.0, 0.6, 1 / 3, parameter="Omega", stop=0.3,
                            step=np.float64(-0.01)), "step must be a finite number > 0, "
                                                     "got -0.01"),
    (lambda: continue_orbit(np.float64(-1.0), 0.6, 1 / 3, parameter="Omega", stop=0.3),
     "got -1.0"),
    (lambda: continue_orbit(10.0, 0.6, 1 / 3, parameter="Omega", stop=0.3,
                            min_step=np.float64(0.1), step=np.float64(0.01)),
     "got 0.1, 0.01, 0.05"),
    (lambda: continue_boundary(10.0, 0.6, 1 / 3, parameter="a", toward=1.0,
                               parameter2="Omega", stop=0.3, step2=np.float64(0.0)),
     "step2 must be a finite number > 0, got 0.0"),
    (lambda: continue_orbit(10.0, 0.6, 1 / 3, parameter="Omega", stop=np.float64(0.6)),
     "start value Omega=0.6"),
])
def test_continuation_messages_quote_plain_numbers(call, text):
    with pytest.raises(ParameterError) as info:
        call()
    assert text in str(info.value) and "np." not in str(info.value), str(info.value)


def _sweep(grid, **extra):
    return {"scenes": {"s": {"kind": "sweep", "grid": grid, **extra}}}


def test_a_misspelt_required_grid_key_is_named_with_its_correction():
    with pytest.raises(ConfigError) as info:
        resolve_config(_sweep({"a": [1.0], "Omgea": [0.5], "eta": [0.3]}))
    msg = str(info.value)
    assert "scenes.s.grid.Omgea" in msg and "'Omgea' (did you mean 'Omega'?)" in msg, msg
    assert "required property" not in msg
    with pytest.raises(ConfigError, match=r"'n_trnsient' \(did you mean 'n_transient'\?\)"):
        resolve_config(_sweep({"a": 1.0, "Omega": 0.5, "eta": 0.3}, n_trnsient=3))
    # a key that resembles nothing gets no guess; a key left out is still "required"
    with pytest.raises(ConfigError) as info:
        resolve_config(_sweep({"a": 1.0, "Omega": 0.5, "eta": 0.3}, colour="red"))
    assert "'colour'" in str(info.value) and "did you mean" not in str(info.value)
    with pytest.raises(ConfigError, match="'Omega' is a required property"):
        resolve_config(_sweep({"a": [1.0], "eta": [0.3]}))


BROKEN = "results: r\nscenes:\n  s:\n    kind: sweep\n    grid: {a: [1.0, Omega: [0.5]\n" \
         "    eta: 0.3\n"


def test_broken_yaml_names_its_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BROKEN)
    with pytest.raises(ConfigError) as info:
        load_config_file(path)
    assert "not valid YAML at line 6, column 5" in str(info.value), str(info.value)


def _tiny_config(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(f"results: {tmp_path / 'results'}\nscenes:\n  s:\n    kind: sweep\n"
                    f"    grid: {{a: [1.0, 2.0], Omega: 0.5, eta: 0.3}}\n")
    return path


def test_check_config_prints_the_archive_path(tmp_path, capsys):
    from stickslip.workflow.archive import archive_name

    path = _tiny_config(tmp_path)
    assert main(["check-config", "--archive", str(path)]) == 0
    out = capsys.readouterr().out
    expected = tmp_path / "results" / "archive" / f"{archive_name(load_config_file(path))}.tar.gz"
    assert out.strip().endswith(str(expected)), out
    (tmp_path / "bad.yaml").write_text(BROKEN)
    assert main(["check-config", str(tmp_path / "bad.yaml")]) == 2
    assert "line 6, column 5" in capsys.readouterr().err


def _make_venv(tmp_path):
    """A stand-in VENV for the Makefile: its python is this one, its snakemake a dry run."""
    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True, exist_ok=True)
    for name, target in (("python", sys.executable),
                         ("snakemake", str(Path(sys.executable).parent / "snakemake"))):
        exe = venv / "bin" / name
        extra = " -n" if name == "snakemake" else ""
        exe.write_text(f'#!/bin/sh\nexec "{target}"{extra} "$@"\n')
        exe.chmod(0o755)
    stamp = venv / ".installed-test"
    stamp.touch()
    t = (ROOT / "pyproject.toml").stat().st_mtime + 1
    os.utime(stamp, (t, t))
    return venv


def _make_study(tmp_path, config):
    return subprocess.run(["make", "--no-print-directory", f"VENV={_make_venv(tmp_path)}",
                           "study", f"CONFIG={config}"], cwd=ROOT, capture_output=True,
                          text=True, timeout=300)


@pytest.mark.skipif(not (Path(sys.executable).parent / "snakemake").exists(),
                    reason="needs snakemake")
def test_make_study_names_the_broken_line_and_where_the_archive_went(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BROKEN)
    r = _make_study(tmp_path, bad)
    assert r.returncode != 0 and "line 6, column 5" in r.stderr, r.stdout + r.stderr
    r = _make_study(tmp_path, _tiny_config(tmp_path))
    assert r.returncode == 0, r.stdout + r.stderr
    last = r.stdout.strip().splitlines()[-1]
    assert last.startswith("stickslip: the archive of ") and last.endswith(".tar.gz"), last
    archive = last.split(" is ")[-1]
    # the path the workflow's archive rule writes (Snakemake's dry run lists it)
    assert f"output: {archive}" in r.stdout, r.stdout[-2000:]


# ---------------------------------------------------------------------------
# the compile notice
# ---------------------------------------------------------------------------

COUNT_COMPILES = (
    "from numba.core import event\n"
    "n = []\n"
    "class L(event.Listener):\n"
    "    def on_start(self, ev): n.append(1)\n"
    "    def on_end(self, ev): pass\n"
    "event.register('numba:compile', L())\n")


def _python(code, cache):
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", kernel_cache.BASE_VAR)}
    env["NUMBA_CACHE_DIR"] = str(cache)
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=300, cwd=ROOT)


def test_compile_notice_is_said_once_per_cache_fill_without_an_estimate(tmp_path):
    first = _python("from stickslip import _phases; _phases.wrap_phase(7.0)", tmp_path)
    assert first.returncode == 0, first.stderr
    lines = first.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("stickslip: compiling kernels"), lines
    assert "~" not in lines[0] and " s)" not in lines[0], lines[0]
    # a second process compiles another kernel into the same cache: it says nothing
    second = _python("import numba\n" + COUNT_COMPILES
                     + "from stickslip import _phases\n"
                       "_phases.stick_end_phase(0.1, 0.0998, 0.995, 0.0, 2.0)\n"
                       "print(len(n))", tmp_path)
    assert second.returncode == 0, second.stderr
    assert int(second.stdout.split()[-1]) > 0  # it did compile
    assert second.stderr == "", second.stderr
    # another cache (another version or base) is another fill: said again
    third = _python("from stickslip import _phases; _phases.wrap_phase(7.0)",
                    tmp_path / "other")
    assert third.stderr.count("compiling kernels") == 1, third.stderr


def test_compile_notice_stamp_is_claimed_by_one_process_only(tmp_path):
    claims = [kernel_cache._first_notice_in_cache(str(tmp_path / "c")) for _ in range(3)]
    assert claims == [True, False, False]
