import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

# CI runs the property tests with a fixed seed so a submission's result is
# reproducible; locally they explore new examples on every run.
from hypothesis import settings as _hyp_settings  # noqa: E402

_hyp_settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    _hyp_settings.load_profile("ci")


def f_req(a, Om, x, t, phase0=0.0):
    """Force needed to stick at (t, x): x_B'' + x (dimensionless)."""
    return x - a * Om**2 * np.sin(Om * t + phase0)


def base_velocity(a, Om, t, phase0=0.0):
    return a * Om * np.cos(Om * t + phase0)


def assert_event_conditions(ev, a, Om, eta, scale, tol=1e-12):
    """v_rel = 0 at every event; |f_req| <= eta at stick starts, > eta at reversals,
    = 1 at stick ends; finite values; strictly increasing times."""
    for name in ("t", "x", "v"):
        assert np.all(np.isfinite(ev[name]))
    assert np.all(np.diff(ev["t"]) > 0)
    fr = f_req(a, Om, ev["x"], ev["t"])
    np.testing.assert_allclose(ev["v"], base_velocity(a, Om, ev["t"]), atol=tol * scale)
    k = ev["kind"]
    assert np.all(np.abs(fr[k == "stick_start"]) <= eta + tol * scale)
    assert np.all(np.abs(fr[k == "reversal"]) > eta - tol * scale)
    np.testing.assert_allclose(np.abs(fr[k == "stick_end"]), 1.0, atol=1e-9 * scale)
    return fr


# ---------------------------------------------------------------------------
# the slow set: end-to-end runs of the pipeline (Snakemake, make), seconds to minutes
# each.  `make test` runs everything else (-m "not slow"); `make test-slow` and .ci/run,
# right after `make test`, run these (-m slow): together, every test.  Marked here
# (besides the @pytest.mark.slow in the test files) so that the whole set is listed in
# one place.  A test selected by name (benchmarks/mutation_check.py) runs whatever
# its mark.
# ---------------------------------------------------------------------------

SLOW_MODULES = {
    "test_workflow_support.py",  # determinism across chunks/cores/executors, resume, archives
    "test_studies.py",           # a user's study: reruns, archive, CLI sweep
    "test_makefile.py",          # the Makefile's targets, each in a fresh virtual environment
}
SLOW_TESTS = {
    # a dry run of Snakemake for every shipped config (~10 runs of its start-up), and
    # one for each bad config (6; the registry's own tests check the same errors in
    # process, tests/test_newcomer.py one run through Snakemake)
    "test_pipeline.py::test_archive_of_every_config_holds_every_scene",
    "test_pipeline.py::test_bad_config_fails_at_validation_naming_the_key",
    "test_records_scenes.py::test_tiny_study_end_to_end_and_a_changed_record_reruns",
    "test_job_server.py::test_results_do_not_depend_on_the_server",
}


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.path.name  # (a parameter's id may hold a "/": not from the node id)
        name = f"{module}::{getattr(item, 'originalname', item.name)}"
        if module in SLOW_MODULES or name in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)


@pytest.fixture
def paper():
    """The paper's Sec. 4 cases: a = 10, eta = 1/3."""
    return {"a": 10.0, "eta": 1.0 / 3.0}


# ---------------------------------------------------------------------------
# a test run must leave the checkout as it found it (outputs go to tmp_path or to
# ignored folders): compared with `git status --porcelain` when run in a checkout
# ---------------------------------------------------------------------------

def _git_status(root):
    import subprocess

    try:
        r = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                            "--untracked-files=all"], capture_output=True, text=True,
                           timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    return r.stdout if r.returncode == 0 else None


def pytest_sessionstart(session):
    session.config._git_status_before = _git_status(session.config.rootpath)


def pytest_sessionfinish(session, exitstatus):
    before = getattr(session.config, "_git_status_before", None)
    if before is None:  # not a git checkout (or no git): nothing to compare
        return
    after = _git_status(session.config.rootpath)
    if after is None or after == before:
        return
    old, new = set(before.splitlines()), set(after.splitlines())
    changed = sorted(new - old) + [f"(no longer) {line}" for line in sorted(old - new)]
    tr = session.config.pluginmanager.get_plugin("terminalreporter")
    msg = ("the test run changed the checkout (`git status --porcelain`); tests must write "
           "to tmp_path or ignored folders (or files were edited during the run):\n  "
           + "\n  ".join(changed[:50]))
    if tr is not None:
        tr.write_sep("=", "checkout modified", red=True)
        tr.write_line(msg)
    else:
        print(msg)
    session.exitstatus = pytest.ExitCode.TESTS_FAILED
