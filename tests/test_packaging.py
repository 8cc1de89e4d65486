"""The conda environment and the pip package declare the same dependencies."""

import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
# conda-forge names that differ from PyPI names
CONDA_TO_PYPI = {"netcdf4": "netcdf4", "pyyaml": "pyyaml"}


def _pyproject_deps():
    text = (ROOT / "pyproject.toml").read_text()
    block = re.search(r"^dependencies = \[(.*?)^\]", text, re.S | re.M).group(1)
    names = re.findall(r'"([A-Za-z0-9_.\-]+)', block)
    return {n.lower() for n in names}


def _conda_deps():
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    names = set()
    for dep in env["dependencies"]:
        if isinstance(dep, str):
            name = re.split(r"[=<> ]", dep)[0].lower()
            if name not in {"python", "pip"}:
                names.add(CONDA_TO_PYPI.get(name, name))
    return names


def test_environment_yml_matches_pyproject():
    assert _pyproject_deps() == _conda_deps()


def test_environment_yml_is_pinned_conda_forge():
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    assert env["channels"][0] == "conda-forge"
    for dep in env["dependencies"]:
        if isinstance(dep, str) and dep != "pip":
            assert "=" in dep, f"{dep} is not pinned"


def test_ruff_clean():
    import shutil
    import subprocess
    import sys

    exe = shutil.which("ruff") or str(Path(sys.executable).parent / "ruff")
    r = subprocess.run([exe, "check", "src", "tests", "benchmarks", "workflow/scripts"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:]
