"""The order jobs start in (Snakemake's priorities): the single-job datasets first (the
claims ledger, the longest job, must not run alone at the end), then the sweeps' chunks
and reduces, the figures and tables last.  Read from a dry run of the paper's config.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).parent / "snakemake"

pytestmark = pytest.mark.skipif(not SNAKEMAKE.exists(), reason="needs snakemake")


def _job_priorities(results):
    r = subprocess.run([str(SNAKEMAKE), "-n", "--configfile", "config/config.yaml",
                        "--config", f"results={results}"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300, env={**os.environ, "SLURM_CONF": "/dev/null"})
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    jobs = []
    for block in re.split(r"^(?=(?:local)?rule \w+:)", r.stdout + r.stderr, flags=re.M):
        head = re.match(r"(?:local)?rule (\w+):", block)
        if head:
            prio = re.search(r"^\s+priority: (\d+)", block, flags=re.M)
            jobs.append((head.group(1), int(prio.group(1)) if prio else 0))
    return jobs


def test_single_job_datasets_start_before_the_chunks_and_figures_last(tmp_path):
    jobs = _job_priorities(tmp_path / "results")
    by_rule = {}
    for rule, prio in jobs:
        by_rule.setdefault(rule, set()).add(prio)
    assert {"scene_dataset", "sweep_chunk", "reduce_sweep", "plot_figure"} <= set(by_rule)
    assert min(by_rule["scene_dataset"]) > max(by_rule["sweep_chunk"] | by_rule["reduce_sweep"])
    assert min(by_rule["sweep_chunk"] | by_rule["reduce_sweep"]) > max(by_rule["plot_figure"])
