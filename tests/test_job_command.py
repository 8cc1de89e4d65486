"""The workflow's job command, ``python -m stickslip.workflow.job RULE ...`` (every rule's
shell command): it hands itself to the job server before importing anything heavy, computes
the same file with or without the server, reads the workflow's config from the environment,
and refuses a bad command line with one message.
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from stickslip.workflow import job, support

ROOT = Path(__file__).resolve().parents[1]
SCENE = {"kind": "stick_map", "alpha": [-3.0, 3.0], "lam": [-1.5, 1.5], "n_alpha": 21,
         "n_lam": 11}


def _env(config, server=None):
    env = {k: v for k, v in os.environ.items()
           if k not in (support.SERVER_VAR, support.SERVER_PID_VAR, job.CONFIG_VAR)}
    if config is not None:
        env[job.CONFIG_VAR] = job.config_for_jobs(config)
    if server is not None:
        env[support.SERVER_VAR] = server[1]
        env[support.SERVER_PID_VAR] = str(server[0].pid)
    return env


def _command(tmp_path, name, *extra):
    return [sys.executable, *extra, "-m", "stickslip.workflow.job", "scene_dataset",
            "--scene", "fig05", "--part", "main", "--log", str(tmp_path / f"{name}.log"),
            "--output", str(tmp_path / f"{name}.nc")]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    proc, path = support.start_server(str(tmp_path_factory.mktemp("server")), preload=False)
    try:
        t0 = time.monotonic()
        while not os.path.exists(path):
            assert time.monotonic() - t0 < 300, "the server never listened"
            time.sleep(0.05)
        yield proc, path
    finally:
        support.stop_server(proc, path)


def test_the_same_dataset_with_and_without_the_server(server, tmp_path):
    import xarray as xr

    from stickslip.model import io

    config = {"scenes": {"fig05": SCENE}, "results": str(tmp_path)}
    for name, srv in (("served", server), ("alone", None)):
        r = subprocess.run(_command(tmp_path, name), env=_env(config, srv), cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-3000:]
    assert "server yes" in (tmp_path / "served.log").read_text()
    assert "server no" in (tmp_path / "alone.log").read_text()
    a, b = (io.open_checked(tmp_path / f"{n}.nc").load() for n in ("served", "alone"))
    for ds in (a, b):
        ds.attrs.pop("history", None)
    xr.testing.assert_identical(a, b)
    assert sorted(a.sizes.values()) == [11, 21]


def test_the_jobs_own_process_imports_neither_snakemake_nor_numpy(server, tmp_path):
    # -X importtime prints this process's imports only: the fork inherits the server's
    # flags, and it is the fork that computes
    config = {"scenes": {"fig05": SCENE}, "results": str(tmp_path)}
    r = subprocess.run(_command(tmp_path, "served", "-X", "importtime"),
                       env=_env(config, server), cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    imported = {line.rsplit("|", 1)[-1].strip() for line in r.stderr.splitlines()
                if line.startswith("import time:")}
    assert "stickslip.workflow.support" in imported  # the lines are this process's
    heavy = {m for m in imported if m.split(".")[0] in ("numpy", "snakemake", "xarray",
                                                        "numba", "yaml", "jsonschema")}
    assert not heavy, sorted(heavy)
    assert "server yes" in (tmp_path / "served.log").read_text()


def test_a_missing_option_or_rule_is_one_message_naming_it(tmp_path):
    env = _env({"scenes": {}})
    base = [sys.executable, "-m", "stickslip.workflow.job"]
    r = subprocess.run([*base, "plot_figure", "--log", "x.log", "--output", "x.png"],
                       env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "plot_figure needs --figure" in r.stderr
    assert "Traceback" not in r.stderr
    r = subprocess.run([*base, "plot", "--log", "x.log", "--output", "x.png"], env=env,
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "invalid choice: 'plot'" in r.stderr
    assert "Traceback" not in r.stderr and not list(tmp_path.iterdir())


def test_without_the_workflows_config_it_asks_for_a_config_file(tmp_path):
    r = subprocess.run(_command(tmp_path, "hand"), env=_env(None), cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and job.CONFIG_VAR in r.stderr and "--configfile" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "hand.nc").exists()
    # by hand, with the config file: the job runs
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(json.dumps({"scenes": {"fig05": SCENE}, "results": str(tmp_path)}))
    r = subprocess.run([*_command(tmp_path, "hand"), "--configfile", str(cfg)],
                       env=_env(None), cwd=tmp_path, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (tmp_path / "hand.nc").stat().st_size > 0


def test_the_config_reaches_the_jobs_unchanged_or_the_run_stops():
    config = {"scenes": {"fig05": SCENE}, "results": "results", "threads": 2,
              "dask": {"scheduler": "threads", "workers": 2}, "note": None}
    assert json.loads(job.config_for_jobs(config)) == config
    import datetime

    for bad in ({"scenes": {1: SCENE}}, {"scenes": {}, "date": datetime.date(2024, 1, 1)},
                {"scenes": {}, "pair": (1, 2)}):
        with pytest.raises(ValueError, match="JSON cannot carry"):
            job.config_for_jobs(bad)


def test_every_rule_runs_the_job_command_with_its_log():
    rules = {p.stem: p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk")}
    text = "\n".join(rules.values())
    assert "\n    script:" not in text and "\n    run:" not in text
    for rule in job.BODIES:
        assert f'"python -m stickslip.workflow.job {rule} ' in text, rule
    assert text.count("shell:") == len(job.BODIES)
    assert text.count("--log {log:q}") == len(job.BODIES)


def test_the_jobs_python_is_snakemakes_own(tmp_path):
    venv = tmp_path / "venv" / "bin"
    venv.mkdir(parents=True)
    (venv / "python").write_text("#!/bin/sh\n")
    (venv / "python").chmod(0o755)
    path = os.pathsep.join(["/usr/bin", str(venv), "/bin"])
    got = job.path_with_python(str(venv / "python3.11"), path)
    assert got.split(os.pathsep) == [str(venv), "/usr/bin", "/bin"]  # first, and once
    assert job.path_with_python(str(venv / "python"), got) == got
    bare = tmp_path / "bare"
    bare.mkdir()
    with pytest.raises(ValueError, match="has no 'python'"):
        job.path_with_python(str(bare / "python3"), path)


def _sweep(**grid):
    return {"kind": "sweep", "grid": {"a": 10.0, "Omega": {"lin": [0.5, 0.7], "n": 3},
                                      "eta": 1.0, **grid},
            "outputs": ["response"], "n_transient": 20, "n_record": 16}


@pytest.mark.parametrize(("scenes", "families"), [
    ({"map": _sweep()}, set()),
    ({"map": _sweep(zeta=0.1)}, {"extended"}),
    ({"map": _sweep(a_A={"lin": [0.0, 1.0], "n": 2}, Omega_A=0.8)}, {"extended"}),
    ({"fig05": SCENE, "map": _sweep(phi_A=0.5)}, {"extended"}),
    ({"h": {"kind": "hysteretic_bifurcation", "n": 3}}, {"pwl"}),
])
def test_the_warm_up_compiles_the_kernel_families_its_scenes_declare(monkeypatch, scenes,
                                                                       families):
    # each scene kind declares its kernels (SceneKind.kernels); a sweep over the extended
    # model's parameters runs its kernels, which the hand-kept list of kinds missed
    from types import SimpleNamespace

    from stickslip import kernel_warmup

    calls = []
    monkeypatch.setattr(kernel_warmup, "warm_kernels",
                        lambda **kw: calls.append({k for k, v in kw.items() if v}) or 0.5)
    log = SimpleNamespace(info=lambda *a: None)
    job._warm_numba_cache(SimpleNamespace(config={"scenes": scenes}), log)
    assert calls == [families]


def test_every_kind_that_runs_records_or_baselines_says_so():
    from stickslip.workflow.scene_kind import KINDS

    declared = {name: set(kind.kernels({})) for name, kind in KINDS.items()
                if name != "sweep"}  # the sweep's depends on its grid (above)
    assert {n for n, f in declared.items() if "records" in f} == {
        "record_response", "isolator_spectrum", "isolator_trade_study"}
    assert {n for n, f in declared.items() if "baselines" in f} == {"trade_study"}
    assert {n for n, f in declared.items() if "extended" in f} == {
        "den_hartog_viscous", "spring_support", "spring_support_bifurcation"}
    assert {n for n, f in declared.items() if "pwl" in f} == {
        "hysteretic_bifurcation", "hysteretic_response_map", "hybrid_isolator_response",
        "building_record_response", "building_spectrum", "building_trade_study",
        "building_bifurcation"}
