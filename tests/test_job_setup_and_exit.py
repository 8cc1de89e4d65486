"""What every workflow job does around its body: numba sized without importing it, a quick exit.

Each case runs in a fresh interpreter (numba's thread count is fixed at its import).
"""

import subprocess
import sys

import pytest

RUN = """
import logging, os, sys
from types import SimpleNamespace
from stickslip.workflow import support
"""


def _python(code, env_extra=None, timeout=300):
    import os

    # without PYTHONUNBUFFERED, stdout to a pipe is block-buffered, as in a job
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_NUM_THREADS", "PYTHONUNBUFFERED")}
    env.update(env_extra or {})
    return subprocess.run([sys.executable, "-c", RUN + code], capture_output=True, text=True,
                          timeout=timeout, env=env)


@pytest.mark.parametrize("threads,cap,want", [(1, None, 1), (2, "1", 1), (3, "2", 2)])
def test_numba_is_sized_from_the_job_without_being_imported(threads, cap, want):
    r = _python(f"""
used = support._size_numba({threads})
assert "numba" not in sys.modules
print(used, os.environ["NUMBA_NUM_THREADS"])
import numba
print(numba.config.NUMBA_NUM_THREADS)
""", {"NUMBA_NUM_THREADS": cap} if cap else None)
    assert r.returncode == 0, r.stderr[-2000:]
    used, env_value, numba_threads = r.stdout.split()
    assert int(used) == int(env_value) == int(numba_threads) == want


def test_numba_already_loaded_is_set_through_its_api():
    r = _python("""
import numba
print(support._size_numba(1), numba.get_num_threads())
""", {"NUMBA_NUM_THREADS": "2"})
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.split() == ["1", "1"]


def test_a_job_that_succeeds_exits_at_once_with_its_log_flushed(tmp_path):
    log = tmp_path / "job.log"
    out = tmp_path / "out.txt"
    r = _python(f"""
sm = SimpleNamespace(log=[{str(log)!r}], threads=1, rule="demo")
def body(log):
    open({str(out)!r}, "w").write("done")
    log.info("body finished")
    print("on stdout", end="")  # no newline: flushed by the exit, not by a line buffer
support.run(sm, body)
raise SystemExit("unreachable: run() returned")
""")
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout == "on stdout"
    assert out.read_text() == "done"
    assert "body finished" in log.read_text()


def test_a_job_that_fails_raises_and_logs_its_traceback(tmp_path):
    log = tmp_path / "job.log"
    r = _python(f"""
sm = SimpleNamespace(log=[{str(log)!r}], threads=1, rule="demo")
def body(log):
    raise ValueError("bad chunk")
support.run(sm, body)
""")
    assert r.returncode == 1
    assert "ValueError: bad chunk" in r.stderr
    text = log.read_text()
    assert "rule demo failed" in text and "ValueError: bad chunk" in text
