"""What a newcomer hits first (issue 27): the compile notice and one kernel cache."""

import json
import os
import subprocess
import sys
from pathlib import Path

import stickslip
from stickslip.kernels import cache as _kernel_cache

ROOT = Path(__file__).resolve().parents[1]
PKG = Path(stickslip.__file__).resolve().parent
NOTICE = "stickslip: compiling kernels, once for this version"

# two specialisations of a small kernel: a cold cache compiles both (two compilations,
# one notice), in about a second
TWO_KERNELS = ("from stickslip import _phases; "
               "print(_phases.wrap_phase(7.0)); print(_phases.wrap_phase(8))")


def _env(**extra):
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", _kernel_cache.BASE_VAR)}
    env.update(extra)
    return env


def _python(code, env, cwd=ROOT):
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=300, cwd=cwd)


def test_compiling_is_said_once_and_a_warm_cache_says_nothing(tmp_path):
    env = _env(NUMBA_CACHE_DIR=str(tmp_path))
    code = TWO_KERNELS
    cold = _python(code, env)
    assert cold.returncode == 0, cold.stderr
    lines = cold.stderr.splitlines()
    assert [line for line in lines if NOTICE in line] == lines and len(lines) == 1, lines
    # no time estimate: what a process compiles depends on what it calls
    assert " s)" not in lines[0] and str(tmp_path) in lines[0], lines[0]
    times = json.loads((tmp_path / "compile-seconds.json").read_text())
    assert list(times) == [_kernel_cache.source_key()] and times[_kernel_cache.source_key()] > 0
    warm = _python(code, env)
    assert warm.returncode == 0 and warm.stderr == "", warm.stderr
    assert warm.stdout == cold.stdout


def test_compile_times_are_recorded_per_version(tmp_path):
    (tmp_path / "compile-seconds.json").write_text(json.dumps({"old": 7.4}))
    r = _python("from stickslip import _phases; _phases.wrap_phase(7.0)",
                _env(NUMBA_CACHE_DIR=str(tmp_path)))
    assert r.returncode == 0 and NOTICE in r.stderr and "~7 s" not in r.stderr, r.stderr
    times = json.loads((tmp_path / "compile-seconds.json").read_text())
    assert set(times) == {"old", _kernel_cache.source_key()}  # older versions kept (3)


def test_quick_start_and_pipeline_share_one_cache(tmp_path):
    """Interactive use in a checkout caches where the pipeline does (no second compile)."""
    assert _kernel_cache.checkout_root() == ROOT
    code = ("import os; from stickslip import _kernel_cache as k; print(k.configure()); "
            "print(os.environ[k.BASE_VAR])")
    r = _python(code, _env(), cwd=tmp_path)  # the quick start, from anywhere
    assert r.returncode == 0, r.stderr
    path, base = r.stdout.split()
    import yaml

    for name in ("config.yaml", "test.yaml", "beyond_paper.yaml"):
        cfg = yaml.safe_load((ROOT / "config" / name).read_text())
        # common.smk: NUMBA_CACHE_DIR = abspath(numba_cache_dir), run from the checkout
        assert base == str(ROOT / cfg["numba_cache_dir"]), name
    assert path == str(ROOT / ".numba_cache" / ("kernels-" + _kernel_cache.source_key()))
    # make clean-cache empties it; .ci/run points the SLURM test at the same folder
    assert "rm -rf .numba_cache" in (ROOT / "Makefile").read_text()
    assert 'NUMBA_CACHE_DIR="$PWD/.numba_cache"' in (ROOT / ".ci" / "run").read_text()
    assert ".numba_cache/" in (ROOT / ".gitignore").read_text().splitlines()


def test_outside_a_checkout_the_cache_stays_in_the_package(tmp_path):
    import shutil

    pkg = tmp_path / "site" / "stickslip"
    shutil.copytree(PKG, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    assert _kernel_cache.checkout_root(pkg) is None
    code = "from stickslip import _kernel_cache as k; print(k.configure())"
    r = _python(code, _env(PYTHONPATH=str(pkg.parent)), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert Path(r.stdout.strip()).parent == pkg / "__pycache__" / "numba"


# ---------------------------------------------------------------------------
# the pipeline's first words: config errors and job reports
# ---------------------------------------------------------------------------

def _snakemake_dry_run(tmp_path, mutate=None, extra=()):
    import yaml

    cfg = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
    cfg["results"] = str(tmp_path / "results")
    if mutate:
        mutate(cfg)
    path = tmp_path / "cfg.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return subprocess.run([sys.executable, "-m", "snakemake", "-n", *extra, "--configfile",
                           str(path)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, SLURM_CONF="/dev/null"))


def test_config_errors_are_one_line_each_without_a_traceback(tmp_path):
    def mutate(cfg):
        cfg["dask"] = {"workers": 0}
        cfg["scenes"]["fig07"]["eta"] = 1.5
        cfg["scenes"]["map_comparison"]["bogus"] = 1

    r = _snakemake_dry_run(tmp_path, mutate)
    assert r.returncode == 2, r.stdout + r.stderr
    out = r.stdout + r.stderr
    errors = [line for line in out.splitlines() if line.startswith("ConfigError: config key")]
    assert [e.split()[3] for e in errors] == ["dask.workers:", "scenes.fig07.eta:",
                                              "scenes.map_comparison.bogus:"], out
    assert "Traceback" not in out and 'File "' not in out and ".smk" not in out, out
    assert not (tmp_path / "results").exists()


def test_jobs_are_not_reported_with_shell_command_none(tmp_path):
    """Every rule ran a script: printshellcmds printed `Shell command: None` per job.

    Now every job is its command, which `-p` shows, and the default prints none."""
    r = _snakemake_dry_run(tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "rule warm_numba_cache" in r.stdout + r.stderr
    assert "Shell command" not in r.stdout + r.stderr
    r = _snakemake_dry_run(tmp_path, extra=["-p"])
    out = r.stdout + r.stderr
    assert r.returncode == 0, r.stderr[-3000:]
    shown = [line for line in out.splitlines() if "Shell command" in line]
    jobs = out.count("\nrule ") + out.count("\nlocalrule ")
    assert len(shown) == jobs > 5, out[-3000:]
    # every job but the target rule `all`, which runs nothing, is its command
    assert shown[-1] == "Shell command: None" and "\nrule all:" in out
    assert all("python -m stickslip.workflow.job " in line for line in shown[:-1]), shown[:3]


def test_a_2d_map_covers_the_swept_range_only():
    """A 5 x 5 study drew cells outside the grid (its Omega axis started at -0.2)."""
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np
    import xarray as xr

    from stickslip.paper import plotting

    om, a = np.linspace(0.05, 1.0, 5), np.geomspace(0.1, 20.0, 5)
    codes = np.arange(25).reshape(5, 5) % 3
    ds = xr.Dataset(
        {"response": (("a", "Omega"), codes.astype(np.int8),
                      {"flag_values": np.array([0, 1, 2], np.int8),
                       "flag_meanings": "stick slide stick-slip", "long_name": "response"}),
         "lyapunov": (("a", "Omega"), -np.ones((5, 5)), {"long_name": "exponent"})},
        coords={"a": a, "Omega": om, "eta": 1 / 3},
        attrs={"swept": "a Omega", "log_axes": "a"})
    for variable in ("response", "lyapunov"):
        fig = plotting.sweep_map(ds, x="Omega", y="a", variable=variable)
        ax = fig.axes[0]
        np.testing.assert_allclose(ax.get_xlim(), (0.05, 1.0), rtol=1e-12)
        np.testing.assert_allclose(ax.get_ylim(), (0.1, 20.0), rtol=1e-12)
        matplotlib.pyplot.close(fig)


def test_the_readme_quick_start_runs_as_a_script_and_prints(tmp_path):
    """It was REPL-style (printed nothing as a script), PhysicalSystem without its import."""
    import re

    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Quick start"):text.index("Command line:")]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 2, blocks
    script = tmp_path / "quickstart.py"
    script.write_text("\n".join(blocks))
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                       timeout=600, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    lines = r.stdout.splitlines()
    assert "chaotic" in r.stdout and "(10.0, 0.6, 0.5)" in lines, r.stdout[-2000:]
    assert lines[-5:-3] == ["True", "4.0"], lines[-6:]
    assert lines[-1] == "m N", lines[-6:]  # simulate(PhysicalSystem, ...): SI units


def test_a_users_own_kernel_is_not_announced(tmp_path):
    code = ("from stickslip import _phases; import numba\n"
            "@numba.njit\ndef mine(x):\n    return x + 1\n"
            "print(mine(1))")
    r = _python(code, _env(NUMBA_CACHE_DIR=str(tmp_path)))
    assert r.returncode == 0 and r.stdout == "2\n" and r.stderr == "", r.stderr
    r = _python(code + "; print(_phases.wrap_phase(7.0))", _env(NUMBA_CACHE_DIR=str(tmp_path)))
    assert r.returncode == 0 and r.stderr.count(NOTICE) == 1, r.stderr


def test_warm_bytecode_writes_it_even_where_the_environment_forbids_it(tmp_path):
    """`make` installs with pip --no-compile; where PYTHONDONTWRITEBYTECODE is set every
    process would compile the sources again, unless warm_bytecode wrote them once."""
    def run(code, prefix):
        env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1",
               "PYTHONPYCACHEPREFIX": str(prefix)}  # a fresh, empty bytecode tree
        r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        return {p.relative_to(prefix).as_posix().split(".cpython")[0]
                for p in Path(prefix).rglob("*.pyc")}

    plain = run("import xarray, stickslip.cli", tmp_path / "plain")
    assert plain == set()  # the control: nothing is written
    warmed = run("from stickslip.warmup import warm_bytecode; warm_bytecode()",
                 tmp_path / "warm")
    # the prefix tree mirrors the source folders: match on the paths' last parts
    for tail in ("xarray/core/dataset", "stickslip/workflow/support", "stickslip/cli",
                 "snakemake/script/__init__", "snakemake/cli"):
        assert any(w.endswith(tail) for w in warmed), tail
