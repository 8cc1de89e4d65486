"""Laptop to cluster: determinism across chunking/cores/executors, interruption, corruption,
dask.distributed reduce, archives and the HTML report.

The runs use a reduced test config (two sweep scenes) so the module stays near a minute.
"""

import os
import shutil
import signal
import subprocess
import sys
import tarfile
import time
from pathlib import Path

import pytest
import xarray as xr
import yaml

from stickslip.model import io
from stickslip.workflow import pipeline
from stickslip.workflow.archive import archive_name, verify_archive

ROOT = Path(__file__).resolve().parents[1]
SWEEP_FILES = ["data/sweeps/fig07.nc", "data/sweeps/map_comparison.nc",
               "data/sweeps/map_comparison_locus.nc"]


def small_config(results, chunk_size):
    cfg = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
    keep = {"fig07", "map_comparison", "fig05"}
    cfg["scenes"] = {k: v for k, v in cfg["scenes"].items() if k in keep}
    cfg["results"] = str(results)
    cfg["chunk_size"] = chunk_size
    mc = cfg["scenes"]["map_comparison"]
    mc.update(n_a=8, n_Omega=8, locus_n_Omega=3)  # 128 + 48 points
    return cfg


def snakemake(cfg, tmp, *extra, timeout=600, wait=True, check=True, env_extra=None):
    path = Path(tmp) / f"cfg-{time.monotonic_ns()}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    env = dict(os.environ, NUMBA_CACHE_DIR=str(ROOT / ".numba_cache"), **(env_extra or {}))
    cmd = [sys.executable, "-m", "snakemake", "--configfile", str(path), *extra]
    if not wait:
        return subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, start_new_session=True)
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True,
                       timeout=timeout)
    if check:
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r


def load(results, rel):
    ds = io.open_checked(Path(results) / rel).load()
    ds.attrs.pop("history", None)
    return ds


def assert_same_data(r1, r2):
    for rel in SWEEP_FILES:
        a, b = load(r1, rel), load(r2, rel)
        xr.testing.assert_identical(a, b)


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ref")
    cfg = small_config(tmp / "results", 60)
    snakemake(cfg, tmp, "--cores", "1", "-q")
    return cfg, tmp


def test_same_data_whatever_chunk_size_and_cores(reference_run, tmp_path):
    cfg, _ = reference_run
    other = small_config(tmp_path / "results", 16)
    snakemake(other, tmp_path, "--cores", "2", "-q")
    n_chunks = len(list((tmp_path / "results/data/chunks/map_comparison").glob("main_*.nc")))
    assert n_chunks == 8  # really chunked differently (the reference has 3)
    assert_same_data(cfg["results"], other["results"])


def test_same_data_through_cluster_generic_executor(reference_run, tmp_path):
    """Every job submitted as a separate process through the cluster-generic plugin."""
    cfg, _ = reference_run
    other = small_config(tmp_path / "results", 60)
    log_dir = tmp_path / "submit-logs"  # fresh: only this run's jobs can have written here
    r = snakemake(other, tmp_path, "--profile", "workflow/profiles/local-cluster", "-q",
                  env_extra={"STICKSLIP_SUBMIT_LOG_DIR": str(log_dir)})
    # the compute profile stacks on the workflow profile (Snakemake applies it itself)
    assert ("Using profiles workflow/profiles/local-cluster and workflow specific profile "
            "profiles/default") in r.stderr
    logs = list(log_dir.glob("*.out"))
    # the submit script really ran the jobs: one log per submitted job, chunks among them
    assert len(logs) >= 5 and any("sweep_chunk" in p.name for p in logs)
    assert_same_data(cfg["results"], other["results"])


def test_dask_local_cluster_reduce_is_identical(reference_run):
    cfg, _ = reference_run
    res = Path(cfg["results"])
    files = sorted((res / "data/chunks/map_comparison").glob("main_*.nc"))
    local = dict(cfg, dask={"scheduler": "local_cluster", "workers": 2})
    ds = pipeline.reduce_chunks(local, "map_comparison", files, part="main")
    ds.attrs.pop("history", None)
    ref = load(res, "data/sweeps/map_comparison.nc")
    ref.attrs.pop("data_sha256", None)
    xr.testing.assert_identical(ds, ref)


def test_corrupt_chunk_is_detected_and_recomputed(reference_run, tmp_path):
    cfg, _ = reference_run
    res = tmp_path / "results"
    shutil.copytree(cfg["results"], res)
    cfg2 = dict(cfg, results=str(res))
    chunk = res / "data/chunks/map_comparison/main_0001.nc"
    good = chunk.read_bytes()
    _change_values_keep_checksum(chunk)  # still readable, old data_sha256 attribute
    tampered = chunk.read_bytes()
    io.open_checked(chunk).close()
    # the reduce refuses it, naming the file
    files = sorted((res / "data/chunks/map_comparison").glob("main_*.nc"))
    with pytest.raises(io.CorruptDatasetError, match="main_0001"):
        pipeline.reduce_chunks(cfg2, "map_comparison", files, part="main")
    # ... and sets it aside, so the next workflow run recomputes it (parsing the
    # workflow never moves a file: the job that finds the corruption does)
    assert not chunk.exists() and chunk.with_name(chunk.name + ".corrupt").exists()
    chunk.with_name(chunk.name + ".corrupt").unlink()
    chunk.write_bytes(tampered)  # the changed file again, for the workflow run
    assert good != tampered
    for p in [res / "data/sweeps/map_comparison.nc", *res.glob("figures/map_comparison*"),
              *res.glob("tables/map_comparison/*")]:
        p.unlink()
    snakemake(cfg2, tmp_path, "-n")  # a dry run (parsing) leaves the corrupt chunk alone
    assert chunk.read_bytes() == tampered
    failed = snakemake(cfg2, tmp_path, "--cores", "2", check=False)
    assert failed.returncode != 0 and "main_0001.nc" in failed.stdout + failed.stderr
    assert not chunk.exists()  # set aside by the reduce job
    r = snakemake(cfg2, tmp_path, "--cores", "2")
    assert "main_0001.nc" in r.stdout + r.stderr
    io.verify_file(chunk)
    assert_same_data(cfg["results"], res)


def _change_values_keep_checksum(path):
    import netCDF4

    with netCDF4.Dataset(path, "a") as nc:
        name = next(n for n, v in nc.variables.items()
                    if v.dtype.kind == "f" and v.ndim == 1 and v.size > 1)
        vals = nc[name][:]
        nc[name][0] = (vals[0] if vals[0] == vals[0] else 0.0) + 1.0
        assert "data_sha256" in nc.ncattrs()


def _descendants_running(root_pid, needle):
    """PIDs of processes below ``root_pid`` (a process this test started) whose command
    line contains ``needle``: the parent links are followed from ``root_pid`` down, so
    nothing another user or test started is ever chosen."""
    children = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(ppid, []).append(int(d.name))
    found, todo = [], [root_pid]
    while todo:
        pid = todo.pop()
        for child in children.get(pid, []):
            todo.append(child)
            try:
                cmd = (Path("/proc") / str(child) / "cmdline").read_bytes()
            except OSError:
                continue
            if needle.encode() in cmd:
                found.append(child)
    return found


def test_interrupted_run_resumes_with_only_missing_chunks(reference_run, tmp_path):
    cfg, _ = reference_run
    res = tmp_path / "results"
    run_cfg = small_config(res, 16)  # 8 + 3 + 2 chunks
    proc = snakemake(run_cfg, tmp_path, "--cores", "1", wait=False)
    chunk_dir = res / "data/chunks/map_comparison"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(chunk_dir.glob("*.nc"))) < 2:
        time.sleep(0.1)
    assert len(list(chunk_dir.glob("*.nc"))) >= 2, "the run did not get going"
    # SIGKILL a running job, then SIGTERM Snakemake itself
    victims = []
    while time.time() < deadline and not victims:
        # the job's own process (its arguments are NUL-separated in /proc), not its shell
        victims = _descendants_running(proc.pid, "stickslip.workflow.job\0sweep_chunk")
        time.sleep(0.05)
    assert victims, "no running chunk job to kill"
    for pid in victims:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    done = sorted((res / "data/chunks").rglob("*.nc"))
    expected = 13
    assert 0 < len(done) < expected  # really interrupted mid-way
    for p in done:
        io.verify_file(p)  # nothing truncated or corrupt under a final name
    stamps = {p: p.stat().st_mtime_ns for p in done}
    subprocess.run([sys.executable, "-m", "snakemake", "--unlock", "--configfile",
                    str(next(tmp_path.glob("cfg-*.yaml")))], cwd=ROOT, capture_output=True)
    snakemake(run_cfg, tmp_path, "--cores", "2", "--rerun-incomplete", "-q")
    for p, t in stamps.items():
        assert p.stat().st_mtime_ns == t, f"{p.name} was recomputed"
    assert_same_data(cfg["results"], res)


def test_archive_verify_and_figures_without_solver(reference_run, tmp_path):
    cfg, tmp = reference_run
    res = Path(cfg["results"])
    snakemake(cfg, tmp, "--cores", "1", "archive")
    archives = list((res / "archive").glob("stickslip-*.tar.gz"))
    assert len(archives) == 1
    arc = archives[0]
    assert arc.name == f"{archive_name(cfg)}.tar.gz"
    assert verify_archive(arc) == []
    with tarfile.open(arc) as tar:
        names = [m.name.split("/", 1)[1] for m in tar.getmembers()]
    for must in ("MANIFEST.sha256", "config.yaml", "environment.yml", "pip-freeze.txt",
                 "data/sweeps/fig07.nc", "figures/fig07.png",
                 "tables/map_comparison/map_comparison_confusion.csv"):
        assert must in names
    # figures from the archive alone, in a process that must never load the solver
    out = tmp_path / "figs"
    code = ("import sys; from stickslip.workflow.archive import figures_from_archive as f; "
            f"f({str(arc)!r}, {str(out)!r}); "
            "assert 'stickslip.kernels.engine' not in sys.modules and 'numba' not in sys.modules")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    assert {p.name for p in out.glob("*.png")} == {f"{s}.png" for s in cfg["scenes"]} | {
        "map_comparison_locus_fit.png"}
    # tampering is caught and named
    bad = tmp_path / "bad.tar.gz"
    with tarfile.open(arc) as src, tarfile.open(bad, "w:gz") as dst:
        for m in src.getmembers():
            data = src.extractfile(m).read() if m.isfile() else None
            if m.name.endswith("fig07.nc"):
                data = data[:-100] + b"\0" * 100
            if data is not None:
                import io as _io
                m.size = len(data)
                dst.addfile(m, _io.BytesIO(data))
            else:
                dst.addfile(m)
    problems = verify_archive(bad)
    assert any("fig07.nc" in p and "SHA-256" in p for p in problems)
    r = subprocess.run([sys.executable, "-m", "stickslip.cli", "verify", str(bad)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "fig07.nc" in r.stderr


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed")
def test_report_renders_in_headless_chromium(reference_run, tmp_path):
    cfg, tmp = reference_run
    report = tmp_path / "report.html"
    snakemake(cfg, tmp, "--report", str(report))
    html = report.read_text()
    assert "Fig. 5 (Sec. 2.3" in html and "Comparison with the analytic maps" in html
    shot = tmp_path / "shot.png"
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update",
             "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run([CHROMIUM, *flags, "--virtual-time-budget=15000", "--dump-dom",
                          report.as_uri()], capture_output=True, text=True, timeout=120)
    assert dom.returncode == 0, dom.stderr[-2000:]
    # the React app replaced the loading screen and lists the result categories
    assert "Figures" in dom.stdout and "Loading Snakemake Report" not in dom.stdout.split(
        "<div id=\"app\">", 1)[-1][:2000]
    subprocess.run([CHROMIUM, *flags, "--virtual-time-budget=15000", "--window-size=1200,900",
                    f"--screenshot={shot}", report.as_uri()], capture_output=True, timeout=120)
    assert shot.exists() and shot.stat().st_size > 20000
