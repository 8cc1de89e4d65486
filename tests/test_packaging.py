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


def test_suite_fails_when_a_test_dirties_the_checkout(tmp_path):
    """The conftest hook: a run that leaves `git status --porcelain` changed fails."""
    import shutil
    import subprocess
    import sys

    repo = tmp_path / "repo"
    (repo / "tests").mkdir(parents=True)
    shutil.copy(ROOT / "tests" / "conftest.py", repo / "tests" / "conftest.py")
    (repo / "tests" / "test_clean.py").write_text("def test_clean(tmp_path):\n"
                                                 "    (tmp_path / 'x').write_text('x')\n")
    (repo / "tests" / "test_dirty.py").write_text(
        "from pathlib import Path\n\ndef test_dirty():\n"
        "    Path(__file__).with_name('stray.nc').write_text('x')\n")
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "."], check=True)
    subprocess.run([*git, "commit", "-qm", "init"], check=True)

    def pytest(name):
        return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                               f"tests/{name}"], cwd=repo, capture_output=True, text=True,
                              timeout=300)

    clean = pytest("test_clean.py")
    assert clean.returncode == 0, clean.stdout[-2000:]
    dirty = pytest("test_dirty.py")
    assert dirty.returncode == 1 and "stray.nc" in dirty.stdout, dirty.stdout[-2000:]
