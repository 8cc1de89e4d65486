"""Results follow their config: what reruns after which edit, and parsing has no side effects.

Uses closed-form and short scenes only, so the whole module takes seconds of compute.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]

CONFIG_TEXT = """\
# a study of two maps and one time history
results: {results}
threads: 1
scenes:
  map_a:           # the first map
    kind: stick_map
    n_alpha: 21
    n_lam: 11
  map_b: {{kind: stick_map, n_alpha: 15, n_lam: 9}}
  case: {{kind: time_history, a: 10.0, Omega: 0.6, eta: 0.5, t_end: 60.0, dt: 0.5, last: 30.0}}
"""


def snakemake(cfg_path, *extra):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(ROOT / ".numba_cache"))
    return subprocess.run([sys.executable, "-m", "snakemake", "--configfile", str(cfg_path),
                           *extra], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=600)


def planned(cfg_path):
    """Output files a dry run would (re)make, relative to the results root."""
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
def finished_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rerun")
    results = tmp / "results"
    cfg = tmp / "study.yaml"
    cfg.write_text(CONFIG_TEXT.format(results=results))
    r = snakemake(cfg, "--cores", "2", "-q")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return tmp, results, cfg


def test_comment_and_key_order_changes_rerun_nothing(finished_run):
    tmp, results, _ = finished_run
    data = yaml.safe_load(CONFIG_TEXT.format(results=results))
    data["scenes"] = dict(reversed(list(data["scenes"].items())))
    data["scenes"]["map_a"] = dict(reversed(list(data["scenes"]["map_a"].items())))
    other = tmp / "reordered.yaml"
    other.write_text("# only comments and order changed\n" + yaml.safe_dump(data,
                                                                           sort_keys=False))
    assert planned(other) == set()


def test_one_setting_of_one_scene_reruns_that_scene_only(finished_run):
    tmp, results, _ = finished_run
    edited = tmp / "edited.yaml"
    edited.write_text(CONFIG_TEXT.format(results=results).replace("n_lam: 11", "n_lam: 13"))
    assert planned(edited) == {"map_a.nc", "map_a.png", "map_a.pdf"}


def test_plot_only_setting_reruns_the_figure_only(finished_run):
    tmp, results, _ = finished_run
    edited = tmp / "last.yaml"
    edited.write_text(CONFIG_TEXT.format(results=results).replace("last: 30.0", "last: 20.0"))
    assert planned(edited) == {"case.png", "case.pdf"}


def test_parsing_never_moves_writes_or_deletes(tmp_path):
    results = tmp_path / "results"
    cfg = tmp_path / "cfg.yaml"
    text = CONFIG_TEXT.format(results=results) + (
        "  diagram: {kind: bifurcation, swept: Omega, range: [0.5, 1.0], n: 4, a: 10.0, "
        "eta: 0.5, n_transient: 5, n_record: 8}\n")
    cfg.write_text(text)
    chunk = results / "data/chunks/diagram/main_0000.nc"
    chunk.parent.mkdir(parents=True)
    chunk.write_bytes(b"not a NetCDF file")  # corrupt
    before = sorted(p.relative_to(results) for p in results.rglob("*"))
    for extra in (["-n", "--cores", "1"], ["--lint"], ["--summary"],
                  ["--report", str(tmp_path / "report.html")]):
        snakemake(cfg, *extra)
        assert sorted(p.relative_to(results) for p in results.rglob("*")) == before, extra
        assert chunk.read_bytes() == b"not a NetCDF file"
