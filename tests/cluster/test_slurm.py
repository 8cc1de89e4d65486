"""The test config through a real SLURM with snakemake-executor-plugin-slurm.

Run by ``.ci/run`` (and ``make cluster-test``) after ``tests/cluster/start-slurm.sh``
has started a single-node SLURM; skipped, with the reason, where none is running.
One SLURM run of ``config/test.yaml`` through ``workflow/profiles/slurm``, during
which a running chunk job is killed with ``scancel``: the job must be reported and
resubmitted (the workflow profile's ``retries``), no file under a final name may be
truncated, and every dataset must equal the one of a local run.
"""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr
import yaml

from stickslip.model import io

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.cluster

# Values that measure the machine, not the physics: they differ between any two runs
# (the trade study's costs; the continuation datasets' run times, per curve and overall).
MEASURED_VARS = ["cpu_seconds", "compile_seconds", "curve_wall_time"]
MEASURED_ATTRS = ("wall_time_s",)


def slurm_missing():
    """Why the test cannot run here, or None."""
    if shutil.which("sinfo") is None or shutil.which("sbatch") is None:
        return "no SLURM here (sinfo/sbatch not found); tests/cluster/start-slurm.sh starts one"
    r = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    states = r.stdout.split()
    if r.returncode != 0 or not set(states) & {"idle", "mixed", "allocated"}:
        return (f"SLURM does not answer or has no usable node ({(r.stdout + r.stderr).strip()}"
                "); tests/cluster/start-slurm.sh starts one")
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        return "snakemake-executor-plugin-slurm missing: pip install 'stickslip[cluster]'"
    return None


def config_for(results):
    cfg = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
    cfg["results"] = str(results)
    return cfg


def snakemake_cmd(cfg_path, *extra):
    return [sys.executable, "-m", "snakemake", "--configfile", str(cfg_path), *extra]


def env():
    e = dict(os.environ)
    e["NUMBA_CACHE_DIR"] = str(ROOT / ".numba_cache")
    src = str(ROOT / "src")  # the jobs import this checkout's package
    e["PYTHONPATH"] = src + (os.pathsep + e["PYTHONPATH"] if e.get("PYTHONPATH") else "")
    return e


def running_jobs():
    """(job id, comment) of this user's RUNNING SLURM jobs."""
    r = subprocess.run(["squeue", "-h", "--me", "-t", "RUNNING", "-o", "%i|%k"],
                       capture_output=True, text=True)
    return [tuple(line.split("|", 1)) for line in r.stdout.splitlines() if "|" in line]


def comparable(path):
    ds = io.open_checked(path).load()
    for k in ("history", "data_sha256", *MEASURED_ATTRS):
        ds.attrs.pop(k, None)
    return ds.drop_vars(MEASURED_VARS, errors="ignore")


@pytest.mark.skipif(slurm_missing() is not None, reason=str(slurm_missing()))
def test_slurm_run_with_a_cancelled_job_equals_the_local_run(tmp_path):
    local = tmp_path / "local"
    cfg = config_for(local)
    (tmp_path / "local.yaml").write_text(yaml.safe_dump(cfg))
    r = subprocess.run(snakemake_cmd(tmp_path / "local.yaml", "--cores", "2", "-q"),
                       cwd=ROOT, env=env(), capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]

    slurm = tmp_path / "slurm"
    (tmp_path / "slurm.yaml").write_text(yaml.safe_dump(config_for(slurm)))
    log = (tmp_path / "slurm.log").open("w")
    proc = subprocess.Popen(
        snakemake_cmd(tmp_path / "slurm.yaml", "--profile", "workflow/profiles/slurm",
                      "--slurm-init-seconds-before-status-checks", "1",
                      "--seconds-between-status-checks", "2", "--latency-wait", "10"),
        cwd=ROOT, env=env(), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    cancelled = None
    deadline = time.time() + 900
    try:
        while proc.poll() is None and time.time() < deadline:
            if cancelled is None:
                jobs = running_jobs()
                chunk = [j for j in jobs if "sweep_chunk" in j[1]]
                if chunk:
                    cancelled = chunk[0]
                    subprocess.run(["scancel", cancelled[0]], check=True)
            time.sleep(0.2)
    finally:
        if proc.poll() is None:  # SIGINT: Snakemake scancels its jobs and exits
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(timeout=120)
        log.close()
    out = (tmp_path / "slurm.log").read_text()
    assert proc.returncode == 0, out[-4000:]
    assert cancelled is not None, "no chunk job was seen running to cancel"
    assert "CANCELLED" in out, out[-4000:]  # reported as failed, then resubmitted
    assert "has been submitted with SLURM jobid" in out  # really through SLURM

    # never half-written: every file under a final name is complete
    for p in sorted(slurm.rglob("*.nc")):
        io.verify_file(p)
    assert not list(slurm.rglob("*.corrupt"))
    # the same datasets and tables as the local run
    nc = sorted(p.relative_to(local) for p in local.rglob("*.nc"))
    assert nc == sorted(p.relative_to(slurm) for p in slurm.rglob("*.nc"))
    assert any(str(p).startswith("data/chunks") for p in nc)
    for rel in nc:
        xr.testing.assert_identical(comparable(local / rel), comparable(slurm / rel))
    for p in sorted(local.glob("tables/map_comparison/*.csv")):
        assert (slurm / p.relative_to(local)).read_text() == p.read_text()
