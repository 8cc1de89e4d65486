"""The Snakemake pipeline end to end on the tiny test config, plus config validation."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from stickslip.model import io
from stickslip.analysis.classification import RESPONSES

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def run_snakemake(args, cwd=ROOT, timeout=600, env=None):
    e = dict(os.environ)
    e.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))
    e.update(env or {})
    return subprocess.run(SNAKEMAKE + args, cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=e)


def write_config(tmp_path, mutate=None, name="cfg.yaml", results=None):
    cfg = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
    cfg["results"] = str(results or tmp_path / "results")
    if mutate:
        mutate(cfg)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(cfg))
    return p, cfg


@pytest.fixture(scope="module")
def pipeline_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("pipe")
    cfg_path, cfg = write_config(tmp)
    r = run_snakemake(["--configfile", str(cfg_path), "--cores", "2", "-q"])
    assert r.returncode == 0, r.stderr[-4000:]
    return Path(cfg["results"]), cfg


BAD_CONFIGS = [
    (lambda c: c["scenes"]["fig07"].update(eta=1.5), "eta"),
    (lambda c: c["scenes"]["fig09"].update(Omega=-0.2), "Omega"),
    (lambda c: c["scenes"]["fig07"].update(a=-1.0), "a"),
    (lambda c: c["scenes"]["fig07"].update(range=[1.5, 0.05]), "range"),
    (lambda c: c["scenes"].update(fig99={"kind": "bifurcation"}), "fig99"),
    (lambda c: c["scenes"]["map_comparison"].update(Omega=[0.0, 1.0]), "Omega"),
]


@pytest.mark.parametrize("mutate,key", BAD_CONFIGS)
def test_bad_config_fails_at_validation_naming_the_key(tmp_path, mutate, key):
    cfg_path, cfg = write_config(tmp_path, mutate)
    r = run_snakemake(["--configfile", str(cfg_path), "--cores", "1", "-n"])
    assert r.returncode != 0
    assert key in (r.stderr + r.stdout)
    assert not Path(cfg["results"]).exists()  # nothing ran


def test_lint_is_clean():
    r = run_snakemake(["--lint", "--configfile", "config/test.yaml"])
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]


def test_snakefmt_clean():
    exe = shutil.which("snakefmt") or str(Path(sys.executable).parent / "snakefmt")
    r = subprocess.run([exe, "--check", "Snakefile", "workflow/rules"], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def _all_nc(results):
    return sorted(results.rglob("*.nc"))


@pytest.mark.slow
def test_every_dataset_is_cf_and_compressed(pipeline_run):
    import netCDF4

    results, _ = pipeline_run
    files = _all_nc(results)
    assert len(files) > 10
    for f in files:
        with io.open_checked(f) as ds:  # raises on missing CF metadata
            assert ds.attrs["references"].endswith("doi:10.3390/civileng5020021")
            assert ds.attrs["source"].startswith("stickslip ")
        with netCDF4.Dataset(f) as nc:
            # numeric arrays (netCDF4 cannot compress variable-length strings)
            big = [v for v in nc.variables.values()
                   if v.size > 1 and v.ndim > 0 and v.dtype != str]
            assert big and all(v.filters()["zlib"] for v in big), f


@pytest.mark.slow
def test_figures_exist_for_every_scene(pipeline_run):
    results, cfg = pipeline_run
    for scene in cfg["scenes"]:
        for ext in ("png", "pdf"):
            p = results / "figures" / f"{scene}.{ext}"
            assert p.stat().st_size > 5000, p
    assert (results / "figures" / "map_comparison_locus_fit.png").exists()


@pytest.mark.slow
def test_bifurcation_dataset_invariants(pipeline_run):
    results, cfg = pipeline_run
    ds = io.open_checked(results / "data" / "sweeps" / "fig07.nc").load()
    s = cfg["scenes"]["fig07"]
    np.testing.assert_allclose(ds["Omega"].values, np.linspace(*s["range"], s["n"]))
    assert float(ds["a"]) == s["a"] and float(ds["eta"]) == s["eta"]
    kind = ds["slide_end_kind"].values
    assert set(np.unique(kind)) <= {-1, 0, 1, 2}
    x = ds["slide_end_x"].values
    assert np.all(np.isfinite(x[kind >= 0])) and np.all(np.isnan(x[kind < 0]))
    assert ds["slide_end_kind"].attrs["flag_meanings"] == (
        "no_slide_end keeps_sliding sticking_starts sticks_for_ever")
    # sticking starts where |f_req| = |x - a Om^2 sin| <= eta, so |x| <= eta + a Om^2
    om = ds["Omega"].values[:, None] * np.ones_like(x)
    st = kind == 1
    assert np.all(np.abs(x[st]) <= s["eta"] + s["a"] * om[st] ** 2 + 1e-9)
    # every recorded slide end is stored (no truncation); runs that stick for ever
    # before the window store where they stuck, with their own kind, and only those
    n_se = ds["n_slide_ends"].values
    stuck = (ds["status"].values == 1) & (n_se == 0)
    np.testing.assert_array_equal(n_se[~stuck], (kind >= 0).sum(axis=1)[~stuck])
    assert np.all(kind[stuck, 0] == 2) and np.all(kind[stuck, 1:] == -1)
    assert not np.any(kind[~stuck] == 2)
    # the companion strips: the classified response and the exponent along Omega
    assert ds["response"].dims == ("Omega",) and ds["lyapunov"].dims == ("Omega",)
    np.testing.assert_array_equal(ds["response"].values[stuck], 0)  # "stick"


@pytest.mark.slow
def test_map_comparison_dataset_and_checks(pipeline_run):
    results, cfg = pipeline_run
    ds = io.open_checked(results / "data" / "sweeps" / "map_comparison.nc").load()
    s = cfg["scenes"]["map_comparison"]
    assert ds["response"].dims == ("eta", "a", "Omega")
    assert ds.sizes["a"] == s["n_a"] and ds.sizes["Omega"] == s["n_Omega"]
    assert ds["response"].attrs["flag_meanings"].split() == [RESPONSES[k] for k in
                                                            sorted(RESPONSES)]
    resp = ds["response"].values
    assert np.all(np.isin(resp, list(RESPONSES)))
    # hard physics check: no endless stick where (11) fails
    assert not np.any((resp == 0) & (ds["sticking_possible"].values == 0))
    tab = io.open_checked(results / "tables" / "map_comparison" / "comparison.nc").load()
    assert int(tab["endless_stick_outside_11"].sum()) == 0
    assert int(tab["symmetric_cycle_outside_17"].sum()) == 0
    assert int(tab["count"].sum()) == resp.size
    csv = (results / "tables" / "map_comparison" / "map_comparison_confusion.csv").read_text()
    assert csv.splitlines()[0] == "eta,analytic_region,simulated_response,count"


@pytest.mark.slow
def test_time_history_dataset(pipeline_run):
    results, cfg = pipeline_run
    files = list((results / "data" / "histories").glob("*.nc"))
    assert len(files) == 1  # fig11 and fig12 share one case
    ds = io.open_checked(files[0]).load()
    s = cfg["scenes"]["fig11"]
    t = ds["t"].values
    assert t[0] == 0 and t[-1] == pytest.approx(s["t_end"])
    # while sticking the block moves with the support: v = v_base
    st = ds["sticking"].values == 1
    assert st.any()
    np.testing.assert_allclose(ds["v"].values[st], ds["v_base"].values[st], atol=1e-12)


def _again(cfg, tmp_path, *args):
    """Snakemake once more on the finished run's config (written to a file), one core."""
    cfg_path = tmp_path / "again.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    return run_snakemake(["--configfile", str(cfg_path), "--cores", "1", *args])


@pytest.mark.slow
def test_rerun_is_a_no_op(pipeline_run, tmp_path):
    results, cfg = pipeline_run
    r = _again(cfg, tmp_path, "-n")
    assert r.returncode == 0
    assert "Nothing to be done" in r.stdout + r.stderr


@pytest.mark.slow
def test_trade_study_scene(pipeline_run):
    """The quick trade study: the exact solver is the most accurate, and every cost is measured."""
    results, _ = pipeline_run
    ds = io.open_checked(results / "data" / "studies" / "trade_study.nc").load()
    exact = ds["method"].values == "exact"
    assert exact.any() and (~exact).any()
    ok = ds["ok"].values == 1
    assert ds["strobe_error"].values[exact].max() < 1e-10
    assert ds["strobe_error"].values[exact].max() < ds["strobe_error"].values[~exact & ok].min()
    # the CPU-time ordering is measured by benchmarks/bench_cpu_orderings.py (not a test)
    assert np.all(np.isfinite(ds["cpu_seconds"].values[ok]))
    assert np.all(ds["cpu_seconds"].values[ok] > 0)
    assert 0 <= float(ds["labels_changed_when_transient_doubles"]) <= 1
    csv = (results / "tables" / "trade_study" / "trade_study.csv").read_text().splitlines()
    assert csv[0].startswith("case,method,setting,cpu_seconds")
    assert len(csv) == ds.sizes["run"] + 1


def cf_checker_problems(path):
    """Failed checks and checker exceptions of IOOS compliance-checker at cf:1.10."""
    from compliance_checker.runner import CheckSuite

    CheckSuite.load_all_available_checkers()
    cs = CheckSuite()
    ds = cs.load_dataset(str(path))
    try:
        groups = cs.run_all(ds, ["cf:1.10"], [], [])
    finally:
        ds.close()
    assert groups, "compliance-checker has no cf:1.10 checker"
    problems = []
    for results, errors in groups.values():
        for name, exc in errors.items():
            problems.append(f"checker exception in {name}: {exc}")
        for r in results:
            got, possible = (r.value, 1) if isinstance(r.value, bool) else r.value
            if got < possible:
                problems.append(f"{r.name}: {'; '.join(r.msgs)}")
    return problems


def undeclared_missing_values(path):
    """Categorical codes outside flag_values, NaNs without a declared _FillValue."""
    import netCDF4

    out = []
    with netCDF4.Dataset(path) as nc:
        nc.set_auto_mask(False)
        for name, var in nc.variables.items():
            if var.dtype == str or var.size == 0:
                continue
            vals = var[...]
            if "flag_values" in var.ncattrs():
                extra = set(np.unique(vals)) - set(np.atleast_1d(var.flag_values).tolist())
                if extra:
                    out.append(f"{name}: values {sorted(extra)} not in flag_values")
            elif vals.dtype.kind == "f" and np.isnan(vals).any():
                fill = getattr(var, "_FillValue", getattr(var, "missing_value", None))
                if fill is None or not np.isnan(fill):
                    out.append(f"{name}: holds NaN without a NaN _FillValue")
    return out


@pytest.mark.slow
def test_every_netcdf_file_passes_the_cf_compliance_checker(pipeline_run):
    """IOOS compliance-checker at cf:1.10 on every NetCDF file of the test config's run
    (found by globbing, so datasets added later are covered): zero failed checks, no
    checker exceptions, and every missing value or category code declared."""
    results, cfg = pipeline_run
    files = _all_nc(results)
    rel = {str(f.relative_to(results)) for f in files}
    assert any(r.startswith("data/chunks/") for r in rel)  # chunks and final datasets
    assert {"data/sweeps/fig07.nc", "tables/map_comparison/comparison.nc"} <= rel
    problems = {}
    for f in files:
        found = cf_checker_problems(f) + undeclared_missing_values(f)
        if found:
            problems[str(f.relative_to(results))] = found
    assert not problems, problems


@pytest.mark.slow
def test_archive_of_the_test_config_verifies(pipeline_run, tmp_path):
    from stickslip.workflow.archive import archive_name, verify_archive

    results, cfg = pipeline_run
    r = _again(cfg, tmp_path, "archive")
    assert r.returncode == 0, r.stderr[-3000:]
    arc = results / "archive" / f"{archive_name(cfg)}.tar.gz"
    assert verify_archive(arc) == []  # the trade study's dataset is in it too
    # written through io.atomic_write_path: readable as the umask says (0644 under 022)
    umask = os.umask(0o022)
    os.umask(umask)
    assert arc.stat().st_mode & 0o777 == 0o666 & ~umask
    datasets = list((results / "data").rglob("*.nc"))
    assert datasets and all(p.stat().st_mode & 0o777 == 0o666 & ~umask for p in datasets)


@pytest.mark.parametrize("config", ["config/config.yaml", "config/trade_study.yaml",
                                    *sorted(str(p.relative_to(ROOT)) for p in
                                            (ROOT / "config/examples").glob("*.yaml"))])
def test_archive_of_every_config_holds_every_scene(config, tmp_path):
    """A dry listing: the archive job of each shipped config depends on every scene's
    datasets, figures and tables (what make_archive bundles and verify checks)."""
    from stickslip.workflow.pipeline import plan

    cfg = yaml.safe_load((ROOT / config).read_text())
    cfg["results"] = str(tmp_path / "results")
    p = plan(cfg)
    manifest = p.manifest()
    assert set(manifest) == set(cfg["scenes"])
    for scene, info in manifest.items():
        assert info["data"] and info["figures"], scene
    cfg_path = tmp_path / "cfg.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    r = run_snakemake(["--configfile", str(cfg_path), "-n", "--cores", "1", "archive"])
    assert r.returncode == 0, r.stderr[-3000:]
    text = r.stdout + r.stderr
    assert "rule archive:" in text
    for d in p.datasets.values():
        assert d.path in text, d.path
    assert not (tmp_path / "results").exists()


def test_a_config_asking_for_pdf_only_plans_no_png(tmp_path):
    cfg_path, cfg = write_config(tmp_path, lambda c: c.update(figure_formats=["pdf"]))
    r = run_snakemake(["--configfile", str(cfg_path), "--cores", "1", "-n"])
    assert r.returncode == 0, r.stderr[-3000:]
    text = r.stdout + r.stderr
    assert "figures/fig07.pdf" in text and ".png" not in text
    assert not Path(cfg["results"]).exists()  # a dry run writes nothing
