"""The workflow's job server (stickslip.workflow.support.serve): one warm process per local
run, each job's script run in a fork of it.  A job behaves as in its own process: its
streams, exit status, log, failure and cancellation; and the pipeline's results do not
depend on the server (same datasets and figures with STICKSLIP_JOB_SERVER=0).
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from stickslip.workflow import support

ROOT = Path(__file__).resolve().parents[1]

JOB = """
import os, sys, time
from types import SimpleNamespace
from stickslip.workflow import support
out, log, mode = sys.argv[1], sys.argv[2], sys.argv[3]
sm = SimpleNamespace(log=[log], threads=1, rule="demo")
def body(log):
    open(out, "w").write(f"{os.getpid()} {os.getppid()} {os.getcwd()} {os.environ.get('DEMO')}")
    print("job stdout", end="")
    print("job stderr", file=sys.stderr)
    log.info("body ran")
    if mode == "fail":
        raise ValueError("bad chunk")
    if mode == "exit3":
        raise SystemExit(3)
    if mode == "sleep":
        time.sleep(120)
    if mode == "gc":
        import gc
        open(out, "w").write(str(gc.get_freeze_count()))
support.run(sm, body)
raise SystemExit("unreachable: run() returned")
"""


def _wait(cond, timeout=60.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if cond():
            return True
        time.sleep(0.05)
    return False


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    # nothing preloaded: the jobs import what they use (the pipeline's runs preload)
    proc, path = support.start_server(str(tmp_path_factory.mktemp("server")), preload=False)
    try:
        assert _wait(lambda: os.path.exists(path), 300), "the server never listened"
        yield proc, path
    finally:
        support.stop_server(proc, path)
        assert not os.path.exists(os.path.dirname(path))


def _job(tmp_path, mode, server=None, wait=True):
    script = tmp_path / "job.py"
    script.write_text(JOB)
    env = {k: v for k, v in os.environ.items()
           if k not in (support.SERVER_VAR, support.SERVER_PID_VAR)}
    env["DEMO"] = "from the job"
    if server is not None:
        env[support.SERVER_VAR] = server[1]
        env[support.SERVER_PID_VAR] = str(server[0].pid)
    args = [sys.executable, str(script), str(tmp_path / "out.txt"), str(tmp_path / "job.log"),
            mode]
    if not wait:
        return subprocess.Popen(args, cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
    return subprocess.run(args, cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)


def test_a_job_runs_in_a_fork_of_the_server_with_its_streams_and_environment(server, tmp_path):
    r = _job(tmp_path, "ok", server)
    assert r.returncode == 0, r.stderr[-2000:]
    pid, ppid, cwd, demo = (tmp_path / "out.txt").read_text().split(" ", 3)
    assert int(ppid) == server[0].pid  # forked by the server, not the job's own process
    assert Path(cwd) == tmp_path and demo == "from the job"
    assert r.stdout == "job stdout" and "job stderr" in r.stderr
    log = (tmp_path / "job.log").read_text()
    assert "body ran" in log and "server yes" in log


def test_a_job_finds_what_the_server_held_frozen_out_of_its_garbage_collections(
        server, tmp_path):
    # gc.freeze() before the fork: the job's collections skip the server's objects
    r = _job(tmp_path, "gc", server)
    assert r.returncode == 0, r.stderr[-2000:]
    assert int((tmp_path / "out.txt").read_text()) > 1000
    r = _job(tmp_path, "gc")  # in its own process, nothing is frozen
    assert r.returncode == 0, r.stderr[-2000:]
    assert int((tmp_path / "out.txt").read_text()) == 0


def test_a_failing_job_exits_non_zero_with_its_traceback(server, tmp_path):
    r = _job(tmp_path, "fail", server)
    assert r.returncode == 1
    assert "ValueError: bad chunk" in r.stderr
    assert "ValueError: bad chunk" in (tmp_path / "job.log").read_text()


def test_a_jobs_exit_status_is_passed_on(server, tmp_path):
    assert _job(tmp_path, "exit3", server).returncode == 3


def test_without_a_server_the_job_runs_in_its_own_process(tmp_path):
    gone = subprocess.Popen(["true"])
    gone.wait()
    r = _job(tmp_path, "ok", (gone, str(tmp_path / "none.sock")))
    assert r.returncode == 0, r.stderr[-2000:]
    assert "server no" in (tmp_path / "job.log").read_text()


def test_a_cancelled_job_stops_its_fork(server, tmp_path):
    p = _job(tmp_path, "sleep", server, wait=False)
    out = tmp_path / "out.txt"
    assert _wait(lambda: out.exists() and out.read_text().count(" ") >= 3)
    fork = int(out.read_text().split()[0])
    p.send_signal(signal.SIGTERM)  # what Snakemake does to a job it cancels
    p.wait(timeout=60)
    assert _wait(lambda: not support._alive(fork), 30), "the fork outlived its job"


def test_the_server_ends_with_the_workflow(tmp_path):
    code = ("import os, time\nfrom stickslip.workflow import support\n"
            f"proc, path = support.start_server({str(tmp_path)!r}, preload=False)\n"
            "print(proc.pid, path, flush=True)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    pid, path = r.stdout.split()
    assert _wait(lambda: not support._alive(int(pid)), 300), "the server outlived its parent"
    assert not os.path.exists(path)


JOB_MODULES = """
import sys, time
from types import SimpleNamespace
from stickslip.workflow import support
sm = SimpleNamespace(log=[sys.argv[2]], threads=1, rule="demo")
def body(log):
    have = [m for m in ("slow_first", "slow_a", "slow_b") if m in sys.modules]
    open(sys.argv[1], "w").write(" ".join([repr(time.time()), *have]))
support.run(sm, body)
"""


def test_the_figure_modules_load_after_the_server_listens_and_never_before_a_waiting_job(
        tmp_path):
    # modules that take a second or more to import, and write when they start
    for name, pause in (("slow_first", 0.5), ("slow_a", 1.5), ("slow_b", 1.0)):
        (tmp_path / f"{name}.py").write_text(
            f"import time\nopen({str(tmp_path / name)!r} + '.t', 'w').write(repr(time.time()))"
            f"\ntime.sleep({pause})\n")
    sock = str(tmp_path / "s" / "server.sock")
    os.mkdir(tmp_path / "s")
    code = (f"import sys; sys.path.insert(0, {str(tmp_path)!r})\n"
            "from stickslip.workflow import support\n"
            f"support.serve({sock!r}, {os.getpid()}, idle=120, preload=('slow_first',),"
            " later=('slow_a', 'slow_b'))\n")
    script = tmp_path / "job.py"
    script.write_text(JOB_MODULES)

    def job(name, server_pid):
        env = {**os.environ, support.SERVER_VAR: sock, support.SERVER_PID_VAR: server_pid}
        return subprocess.Popen([sys.executable, str(script), str(tmp_path / name),
                                 str(tmp_path / f"{name}.log")], env=env)

    # the first job waits for the socket before the server even starts (a live process
    # as its server: this test's), as Snakemake's first jobs wait for the server
    first = job("first", str(os.getpid()))
    time.sleep(1.0)
    srv = subprocess.Popen([sys.executable, "-c", code])
    try:
        assert first.wait(timeout=120) == 0
        seen = (tmp_path / "first").read_text().split()[1:]
        # the first stage was in before the server listened; the fork came before the
        # last module's import began (a module is in sys.modules from its first line)
        assert "slow_first" in seen and "slow_b" not in seen
        assert "server yes" in (tmp_path / "first.log").read_text()
        assert _wait(lambda: (tmp_path / "slow_b.t").exists(), 60)
        time.sleep(1.5)  # slow_b imported
        assert job("later", str(srv.pid)).wait(timeout=120) == 0
        assert (tmp_path / "later").read_text().split()[1:] == ["slow_first", "slow_a",
                                                                "slow_b"]
        assert "server yes" in (tmp_path / "later.log").read_text()
    finally:
        srv.terminate()
        srv.wait(timeout=60)


def test_a_job_inherits_numbas_registries_from_the_server(tmp_path):
    # numba loads its typing and lowering registries at the first kernel call (~0.3 s);
    # the server loads them before it forks, so a job's first call does not
    sock = str(tmp_path / "s" / "server.sock")
    os.mkdir(tmp_path / "s")
    code = ("from stickslip.workflow import support\n"
            f"support.serve({sock!r}, {os.getpid()}, idle=120, preload=('numba',), later=())\n")
    srv = subprocess.Popen([sys.executable, "-c", code])
    script = tmp_path / "job.py"
    script.write_text(JOB_MODULES.replace('("slow_first", "slow_a", "slow_b")',
                                          '("numba", "numba.cpython.mathimpl")'))
    env = {**os.environ, support.SERVER_VAR: sock, support.SERVER_PID_VAR: str(srv.pid)}
    try:
        r = subprocess.run([sys.executable, str(script), str(tmp_path / "out"),
                            str(tmp_path / "job.log")], env=env, timeout=300)
        assert r.returncode == 0
        assert (tmp_path / "out").read_text().split()[1:] == ["numba", "numba.cpython.mathimpl"]
        assert "server yes" in (tmp_path / "job.log").read_text()
    finally:
        srv.terminate()
        srv.wait(timeout=60)


def test_with_server_runs_the_command_beside_a_server_it_stops_after(tmp_path):
    # what `make paper` does: the server is up before Snakemake starts, and the
    # workflow's onstart sees it (server_running) instead of starting its own
    probe = ("import os, sys\nfrom stickslip.workflow import support\n"
             "open(sys.argv[1], 'w').write(f'{support.server_running()} '"
             " f'{os.environ[support.SERVER_PID_VAR]} {os.environ[support.SERVER_VAR]}')\n"
             "sys.exit(7)\n")
    env = {k: v for k, v in os.environ.items()
           if k not in (support.SERVER_VAR, support.SERVER_PID_VAR)}
    r = subprocess.run([sys.executable, "-m", "stickslip.workflow.support", "with-server",
                        sys.executable, "-c", probe, str(tmp_path / "seen")], env=env,
                       timeout=300)
    assert r.returncode == 7  # the command's status
    running, pid, path = (tmp_path / "seen").read_text().split()
    assert running == "True"
    assert not support._alive(int(pid)) and not os.path.exists(os.path.dirname(path))
    # turned off: no server, the command still runs
    r = subprocess.run([sys.executable, "-m", "stickslip.workflow.support", "with-server",
                        sys.executable, "-c", "import os, sys; sys.exit("
                        f"0 if os.environ.get({support.SERVER_VAR!r}) == '0' "
                        f"and {support.SERVER_PID_VAR!r} not in os.environ else 1)"],
                       env={**env, support.SERVER_VAR: "0"}, timeout=120)
    assert r.returncode == 0
    # a command killed by a signal: the shell's 128 + N, as make expects
    r = subprocess.run([sys.executable, "-m", "stickslip.workflow.support", "with-server",
                        "sh", "-c", "kill -TERM $$"], env={**env, support.SERVER_VAR: "0"},
                       timeout=120)
    assert r.returncode == 128 + signal.SIGTERM


def test_server_running_needs_a_live_server_process(monkeypatch):
    gone = subprocess.Popen(["true"])
    gone.wait()
    monkeypatch.setenv(support.SERVER_VAR, "/nonexistent/server.sock")
    monkeypatch.setenv(support.SERVER_PID_VAR, str(gone.pid))
    assert not support.server_running()
    monkeypatch.setenv(support.SERVER_PID_VAR, str(os.getpid()))
    assert support.server_running()
    monkeypatch.setenv(support.SERVER_VAR, "0")
    assert not support.server_running()
    support.forget_server()
    assert support.SERVER_VAR not in os.environ and not support.server_running()


def test_the_workflow_starts_a_server_only_where_none_runs_and_never_for_a_cluster(
        monkeypatch):
    started = []
    monkeypatch.setattr(support, "start_server", lambda: started.append(1) or ("p", "s"))
    for var in (support.SERVER_VAR, support.SERVER_PID_VAR):
        monkeypatch.delenv(var, raising=False)
    assert support.server_for_workflow(True) == ("p", "s")  # none runs: it starts one
    # one started before Snakemake (make's with-server) is reused
    monkeypatch.setenv(support.SERVER_VAR, "/x/server.sock")
    monkeypatch.setenv(support.SERVER_PID_VAR, str(os.getpid()))
    assert support.server_for_workflow(True) is None
    # a cluster run: none, and its jobs do not inherit the local one's variables
    assert support.server_for_workflow(False) is None
    assert support.SERVER_VAR not in os.environ and support.SERVER_PID_VAR not in os.environ
    monkeypatch.setenv(support.SERVER_VAR, "0")  # turned off
    assert support.server_for_workflow(True) is None
    assert started == [1]


@pytest.mark.slow
def test_results_do_not_depend_on_the_server(tmp_path):
    """The same datasets (values and metadata) and PNG figures with and without it."""
    import xarray as xr

    from stickslip.model import io

    cfg = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())
    cfg["scenes"] = {k: v for k, v in cfg["scenes"].items()
                     if k in ("fig05", "fig07", "fig11", "map_comparison")}
    runs = {}
    for flag in ("1", "0"):
        res = tmp_path / f"results-{flag}"
        path = tmp_path / f"cfg-{flag}.yaml"
        path.write_text(yaml.safe_dump(dict(cfg, results=str(res))))
        env = dict(os.environ, NUMBA_CACHE_DIR=str(ROOT / ".numba_cache"))
        env.pop(support.SERVER_VAR, None)
        if flag == "0":
            env[support.SERVER_VAR] = "0"
        r = subprocess.run([sys.executable, "-m", "snakemake", "--configfile", str(path),
                            "--cores", "2", "-q"], cwd=ROOT, env=env, capture_output=True,
                           text=True, timeout=900)
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        logs = [p.read_text() for p in (res / "logs").rglob("*.log")]
        assert any("server yes" in t for t in logs) == (flag == "1")
        runs[flag] = res
    data = sorted(p.relative_to(runs["1"]) for p in runs["1"].rglob("*.nc"))
    assert len(data) >= 5
    for rel in data:
        a, b = (io.open_checked(runs[f] / rel).load() for f in ("1", "0"))
        for ds in (a, b):
            ds.attrs.pop("history", None)
        xr.testing.assert_identical(a, b)
    figures = sorted(p.relative_to(runs["1"]) for p in runs["1"].rglob("*.png"))
    assert figures
    for rel in figures:
        assert (runs["1"] / rel).read_bytes() == (runs["0"] / rel).read_bytes(), rel


def test_the_servers_matplotlib_warm_up_writes_nothing_and_leaves_no_figure(tmp_path,
                                                                           monkeypatch):
    import matplotlib.pyplot as plt

    from stickslip.paper import plotting

    monkeypatch.chdir(tmp_path)
    import matplotlib.mathtext as mathtext

    # unbuilt, as in a fresh server (another test in this process may have drawn)
    monkeypatch.setattr(mathtext.MathTextParser, "_parser", None)
    before = set(plt.get_fignums())
    plotting.warm_matplotlib()
    assert set(plt.get_fignums()) == before
    assert list(tmp_path.iterdir()) == []
    # the mathtext grammar is built: a job's fork inherits it instead of building it
    assert mathtext.MathTextParser._parser is not None
