"""Your own study end to end: results follow their config, parsing has no side effects,
archives of user sweeps verify and redraw, and `stickslip sweep` writes the workflow's dataset.

One small study (a closed-form map and three tiny sweeps) runs
once through Snakemake; the other tests only dry-run or read it.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from stickslip import cli

from stickslip.model import io
from stickslip.workflow.archive import archive_name, figures_from_archive, verify_archive

ROOT = Path(__file__).resolve().parents[1]

STUDY = """\
# a study of my own: a closed-form map and three sweeps
results: {results}
threads: 1
chunk_size: 8
scenes:
  map_a:           # the first map
    kind: stick_map
    n_alpha: 21
    n_lam: 11
  line:
    kind: sweep
    grid: {{a: 10.0, Omega: {{lin: [0.95, 1.05], n: 6}}, eta: 1.0}}
    outputs: [slide_end_x]
    n_transient: 30
    n_record: 16
  cube:
    kind: sweep
    grid: {{Omega: {{log: [0.1, 2.0], n: 2}}, a: {{log: [1.0, 30.0], n: 2}}, eta: [0.5, 1.0]}}
    outputs: [response, analytic]
    plot: {{x: Omega}}
    n_transient: 30
    n_record: 16
  starts:
    kind: sweep
    grid: {{a: 10.0, Omega: 0.3, eta: 0.5, x0: [-1.0, 1.0], v0: {{lin: [-1.0, 1.0], n: 2}}}}
    outputs: [poincare, period]
    n_transient: 30
    n_record: 16
"""


def snakemake(cfg_path, *extra):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(ROOT / ".numba_cache"))
    return subprocess.run([sys.executable, "-m", "snakemake", "--configfile", str(cfg_path),
                           *extra], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=600)


def planned(cfg_path):
    """Names of the output files a dry run would (re)make."""
    r = snakemake(cfg_path, "-n", "--cores", "1")
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    text = r.stdout + r.stderr
    if "Nothing to be done" in text:
        return set()
    outs = set()
    for line in text.splitlines():
        m = re.match(r"\s+output: (.*)", line)
        if m:
            outs |= {Path(p.strip()).name for p in m.group(1).split(",")}
    return outs


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("study")
    results = tmp / "results"
    cfg = tmp / "study.yaml"
    cfg.write_text(STUDY.format(results=results))
    r = snakemake(cfg, "--cores", "2", "-q")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return tmp, results, cfg


def _edited(study, name, old, new):
    tmp, results, _ = study
    text = STUDY.format(results=results)
    assert old in text
    path = tmp / f"{name}.yaml"
    path.write_text(text.replace(old, new))
    return path


def test_comment_and_key_order_changes_rerun_nothing(study):
    tmp, results, _ = study
    data = yaml.safe_load(STUDY.format(results=results))
    data["scenes"] = dict(reversed(list(data["scenes"].items())))
    for s in data["scenes"].values():
        s.update(dict(reversed(list(s.items()))))
    other = tmp / "reordered.yaml"
    other.write_text("# only comments and order changed\n" + yaml.safe_dump(data,
                                                                           sort_keys=False))
    assert planned(other) == set()


def test_one_setting_of_one_scene_reruns_that_scene_only(study):
    assert planned(_edited(study, "map", "n_lam: 11", "n_lam: 13")) == {
        "map_a.nc", "map_a.png", "map_a.pdf"}
    assert planned(_edited(study, "line", "[slide_end_x]", "[slide_end_x, period]")) == {
        "main_0000.nc", "line.nc", "line.png", "line.pdf"}


def test_plot_only_setting_reruns_the_figure_only(study):
    assert planned(_edited(study, "plot", "plot: {x: Omega}", "plot: {x: a}")) == {
        "cube.png", "cube.pdf"}


def test_sweep_datasets_have_one_dimension_per_swept_parameter(study):
    _, results, _ = study
    cube = io.open_checked(results / "data/sweeps/cube.nc").load()
    assert cube["response"].dims == ("eta", "a", "Omega")  # fixed order, not the YAML's
    assert {"sticking_possible", "region", "locus_a"} <= set(cube.data_vars)
    starts = io.open_checked(results / "data/sweeps/starts.nc").load()
    assert starts["poincare_x"].dims == ("x0", "v0", "record")
    assert float(starts["a"]) == 10.0 and starts["a"].ndim == 0  # scalars: scalar coords
    line = io.open_checked(results / "data/sweeps/line.nc").load()
    assert {"response", "lyapunov"} <= set(line.data_vars)  # every 1-D sweep has its strips
    assert line["response"].dims == ("Omega",)


def test_archive_of_a_user_study_verifies_and_redraws(study, tmp_path):
    _, results, cfg = study
    r = snakemake(cfg, "--cores", "1", "archive")
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    config = yaml.safe_load(cfg.read_text())
    arc = results / "archive" / f"{archive_name(config)}.tar.gz"
    assert verify_archive(arc) == []
    made = figures_from_archive(arc, tmp_path / "figs")
    assert {p.name for p in made} == {f"{s}.{ext}" for s in config["scenes"]
                                      for ext in ("png", "pdf")}


def test_cli_sweep_writes_the_workflow_dataset(study, tmp_path, capsys):
    _, results, cfg = study
    out = tmp_path / "cube.nc"
    assert cli.main(["sweep", str(cfg), "--scene", "cube", "--out", str(out)]) == 0
    a = io.open_checked(out).load()
    b = io.open_checked(results / "data/sweeps/cube.nc").load()
    for ds in (a, b):
        ds.attrs.pop("history")
    xr.testing.assert_identical(a, b)


def test_parsing_never_moves_writes_or_deletes(tmp_path):
    results = tmp_path / "results"
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(STUDY.format(results=results))
    chunk = results / "data/chunks/line/main_0000.nc"
    chunk.parent.mkdir(parents=True)
    chunk.write_bytes(b"not a NetCDF file")  # corrupt
    before = sorted(p.relative_to(results) for p in results.rglob("*"))
    for extra in (["-n", "--cores", "1"], ["--lint"], ["--summary"],
                  ["--report", str(tmp_path / "report.html")]):
        snakemake(cfg, *extra)
        assert sorted(p.relative_to(results) for p in results.rglob("*")) == before, extra
        assert chunk.read_bytes() == b"not a NetCDF file"


def test_archive_refuses_and_verify_flags_data_of_other_settings(study, tmp_path):
    import hashlib
    import io as _io
    import tarfile

    from stickslip.workflow.archive import make_archive
    from stickslip.workflow.registry import StaleDatasetError

    _, results, cfg = study
    config = yaml.safe_load(cfg.read_text())
    config["scenes"]["map_a"]["n_lam"] = 12  # the data on disk were made with 11
    with pytest.raises(StaleDatasetError, match="scene map_a"):
        make_archive(config, results, tmp_path / "stale.tar.gz")
    assert not (tmp_path / "stale.tar.gz").exists()
    # an archive whose config.yaml was edited (sums made to match) fails verify by hash
    arc = next((results / "archive").glob("*.tar.gz"))
    bad = tmp_path / "edited.tar.gz"
    with tarfile.open(arc) as src:
        members = [(m, src.extractfile(m).read() if m.isfile() else None)
                   for m in src.getmembers()]
    blobs = {m.name: b for m, b in members}
    top = members[0][0].name.split("/")[0]
    conf = yaml.safe_load(blobs[f"{top}/config.yaml"])
    conf["scenes"]["map_a"]["n_lam"] = 12
    blobs[f"{top}/config.yaml"] = yaml.safe_dump(conf).encode()
    lines = []
    for line in blobs[f"{top}/MANIFEST.sha256"].decode().splitlines():
        digest, name = line.split("  ", 1)
        if name == "config.yaml":
            digest = hashlib.sha256(blobs[f"{top}/config.yaml"]).hexdigest()
        lines.append(f"{digest}  {name}")
    blobs[f"{top}/MANIFEST.sha256"] = ("\n".join(lines) + "\n").encode()
    with tarfile.open(bad, "w:gz") as dst:
        for m, _ in members:
            data = blobs[m.name]
            if data is None:
                dst.addfile(m)
                continue
            m.size = len(data)
            dst.addfile(m, _io.BytesIO(data))
    problems = verify_archive(bad)
    assert any(p.startswith("scene map_a:") and "settings hash" in p for p in problems)
    assert not any(p.startswith("scene cube:") for p in problems)
