"""The conda environment and the pip package declare the same dependencies."""

import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
# conda-forge names that differ from PyPI names
CONDA_TO_PYPI = {"netcdf4": "netcdf4", "pyyaml": "pyyaml"}


def _pyproject():
    import tomllib

    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def _names(reqs):
    """Distribution names of requirement strings, without this package's own extras."""
    names = {re.match(r"[A-Za-z0-9_.\-]+", r).group(0).lower() for r in reqs}
    return names - {"stickslip"}


CORE = {"numpy", "numba", "scipy", "xarray", "netcdf4", "tqdm"}
WORKFLOW_ONLY = {"snakemake", "dask", "distributed", "pyyaml", "jsonschema", "matplotlib"}


def _pyproject_deps():
    """What the conda environment must hold: the core plus the workflow and plot extras."""
    meta = _pyproject()["project"]
    extras = meta["optional-dependencies"]
    return _names(meta["dependencies"]) | _names(extras["workflow"]) | _names(extras["plot"])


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
    r = subprocess.run([exe, "check", "src", "tests", "benchmarks"],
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

    # (the clean case is this suite itself, which passes)
    dirty = pytest("test_dirty.py")
    assert dirty.returncode == 1 and "stray.nc" in dirty.stdout, dirty.stdout[-2000:]


def test_core_install_is_light_and_extras_bring_the_rest():
    meta = _pyproject()["project"]
    assert _names(meta["dependencies"]) == CORE
    extras = meta["optional-dependencies"]
    assert _names(extras["workflow"]) | _names(extras["plot"]) == WORKFLOW_ONLY
    assert _names(extras["plot"]) == {"matplotlib"}
    assert "snakemake-executor-plugin-slurm" in _names(extras["cluster"])
    assert "compliance-checker" in _names(extras["test"])
    for name in ("cluster", "test"):  # each brings the whole workflow, the same pins
        assert set(extras["workflow"]) <= set(extras[name]), name
    assert set(extras["plot"]) <= set(extras["workflow"])


def test_license_citation_and_urls():
    meta = _pyproject()["project"]
    assert meta["license"] == "MIT"  # an SPDX expression, not the deprecated table
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert any(c.startswith("Topic :: Scientific/Engineering") for c in meta["classifiers"])
    assert meta["urls"]
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"].startswith("1.2") and cff["type"] == "software"
    assert cff["title"].startswith("stickslip") and cff["version"] == meta["version"]
    assert cff["preferred-citation"]["doi"] == "10.3390/civileng5020021"
    assert {a["family-names"] for a in cff["preferred-citation"]["authors"]} == {
        "Barsotti", "Bennati", "Migliaccio"}


# A Python started with the workflow packages hidden, as after `pip install stickslip`
# (a None entry in sys.modules makes `import X` fail and find_spec("X") return None)
HIDE = """
import sys
HIDDEN = {hidden!r}
sys.modules.update(dict.fromkeys(HIDDEN))
"""


def _python(code, hidden):
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-c", HIDE.format(hidden=sorted(hidden)) + code],
                          capture_output=True, text=True, timeout=300)


def test_core_works_without_the_workflow_packages():
    hidden = {"snakemake", "dask", "distributed", "yaml", "jsonschema", "matplotlib"}
    r = _python("""
import sys
from stickslip import classify, simulate
from stickslip.analysis import maps
from stickslip.model import io
tr = simulate(10.0, 0.6, 1/3, 50.0)
assert len(tr.events) > 0 and maps.sliding_possible(10.0, 0.6, 1/3)
assert not any(m.split(".")[0] in HIDDEN for m in sys.modules if sys.modules[m] is not None)
from stickslip import comparison  # post-processing only: core
for mod, extra in [("stickslip.workflow", "workflow"), ("stickslip.workflow.archive", "workflow"),
                   ("stickslip.workflow.pipeline", "workflow"),
                   ("stickslip.workflow.support", "workflow")]:
    try:
        __import__(mod)
    except ImportError as exc:
        assert f"pip install 'stickslip[{extra}]'" in str(exc), (mod, exc)
    else:
        raise AssertionError(mod + " imported without its extra")
from stickslip.paper import plotting
try:
    plotting._plt()
except ImportError as exc:
    assert "pip install 'stickslip[plot]'" in str(exc), exc
else:
    raise AssertionError("figures drawn without matplotlib")
print("ok")
""", hidden)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr[-3000:]


COMPUTE_PROFILES = ["workflow/profiles/slurm", "workflow/profiles/local-cluster"]


def test_profiles_are_named_as_snakemake_9_documents():
    """profile.yaml in every profile folder; the workflow profile sets only workflow keys,
    so a --profile stacked on it keeps all of its own settings."""
    default = yaml.safe_load((ROOT / "profiles/default/profile.yaml").read_text())
    for d in ["profiles/default", *COMPUTE_PROFILES]:
        names = sorted(p.name for p in (ROOT / d).glob("*.yaml"))
        assert names == ["profile.yaml"], (d, names)
        compute = yaml.safe_load((ROOT / d / "profile.yaml").read_text())
        if d != "profiles/default":
            assert "executor" in compute and not set(compute) & set(default), d


def test_workflow_names_a_missing_dask_without_importing_it():
    # dask is checked for, not imported, at `import stickslip.workflow` (a figure's
    # job never uses it); hidden, the import says which extra brings it
    r = _python("""
import sys
try:
    import stickslip.workflow
except ImportError as exc:
    assert "'dask'" in str(exc) and "pip install 'stickslip[workflow]'" in str(exc), exc
else:
    raise AssertionError("stickslip.workflow imported without dask")
print("ok")
""", {"dask"})
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr[-3000:]
    r = _python("import sys, stickslip.workflow.pipeline; print('dask' in sys.modules)", set())
    assert r.returncode == 0 and r.stdout.strip() == "False", r.stderr[-3000:]
