"""What runs the workflow's jobs: their log and threads, and the job server.

Every rule runs ``python -m stickslip.workflow.job`` (:mod:`.job`), whose process hands
the job to the server here (:func:`delegate_to_server`) or runs it (:func:`run`).
Only the standard library is imported at the top: a job's process, which only waits
for the server's fork, imports nothing else.
"""

from __future__ import annotations

import gc
import json
import logging
import os
import socket
import struct
import sys
import time


def setup(snakemake):
    """Log to the rule's log file (and stderr), size numba from the job's threads.

    Returns the logger.
    """
    log = logging.getLogger("stickslip")
    log.handlers.clear()
    log.setLevel(logging.INFO)
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    if snakemake.log:
        fh = logging.FileHandler(snakemake.log[0], mode="w")
        fh.setFormatter(fmt)
        log.addHandler(fh)
    sh = logging.StreamHandler(sys.stderr)
    sh.setFormatter(fmt)
    log.addHandler(sh)
    threads = int(getattr(snakemake, "threads", 1) or 1)
    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    used = _size_numba(threads)
    log.info("rule %s: %d thread(s), numba cache %s", snakemake.rule, used,
             os.environ.get("NUMBA_CACHE_DIR", "(default)"))
    return log


def _size_numba(threads):
    """Give numba the job's ``threads``; returns the count it will use.

    Before numba is imported this is its environment variable (numba then starts a
    pool of that size), so a job that never runs a kernel -- a figure, a table --
    does not import numba at all (~0.3 s); after, :func:`stickslip.solve.sweep.set_threads`.
    """
    if "numba" in sys.modules:
        from stickslip.solve.sweep import set_threads

        return set_threads(threads)
    try:
        cap = int(os.environ.get("NUMBA_NUM_THREADS", ""))
    except ValueError:  # unset (or not a number: numba itself reports that one)
        cap = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
            os.cpu_count() or 1)
    used = max(1, min(threads, cap))
    os.environ["NUMBA_NUM_THREADS"] = str(used)
    return used


def delegate_to_server():
    """Hand this process's job to the job server, where one runs, and leave with its status.

    Where the workflow started a job server (:func:`serve`, named by
    ``$STICKSLIP_JOB_SERVER``), the command that started this process is run in a fork
    of that warm process, with its arguments, directory, environment and standard
    streams: a module run with ``python -m`` by its ``run_job_command()``
    (:mod:`stickslip.workflow.job`), a script by running it again.  This process only
    waits for its exit status: the same code on the same inputs, without ~2 s of
    imports per job.  Returns (``None``) only where this process runs the job itself:
    no server, one that cannot be reached, or this process is the server's fork.
    """
    if _CHILD is None and _server_socket() is not None:
        code = _delegate(_server_socket())
        if code is not None:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)


def run(snakemake, body):
    """Run ``body(log)`` with the log set up; log a traceback before re-raising.

    ``snakemake`` is the job: its ``rule``, ``log`` (a list of paths) and ``threads``.
    It is first handed to the job server where one runs (:func:`delegate_to_server`).

    A job that succeeded leaves without the interpreter's teardown: unloading the
    ~1500 modules of xarray/pandas, matplotlib and numba takes 0.3-0.4 s per job on
    the 2-core benchmark machine, a tenth of a figure's job.  Every output is closed
    by its writer when ``body`` returns; the log and the standard streams are flushed
    first.  A failure raises as usual (its traceback is in the log).
    """
    delegate_to_server()
    t_body = time.perf_counter()
    log = setup(snakemake)
    try:
        body(log)
    except BaseException:
        log.exception("rule %s failed", snakemake.rule)
        raise
    _log_times(log, t_body)
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    _exit(0)


# ---------------------------------------------------------------------------
# where a job's time goes: logged at its end, read by benchmarks/bench_paper.py
# ---------------------------------------------------------------------------

def _process_wall():
    """Seconds since this process started (``/proc``; ``nan`` elsewhere)."""
    try:
        with open("/proc/self/stat") as fh:
            start = int(fh.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime") as fh:
            up = float(fh.read().split()[0])
        return up - start / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return float("nan")


def _log_times(log, t_body):
    """One line: the job's wall and CPU seconds, and how much of it was physics."""
    t = os.times()
    if _CHILD is None:
        since, cpu = _process_wall(), t.user + t.system
    else:  # the job process's wall and CPU, and this fork's
        since, cpu = time.time() - _CLIENT["started"], _CLIENT["cpu"] + t.user + t.system
    inside = getattr(sys.modules.get("stickslip.workflow.pipeline"), "TIME_INSIDE", {})
    solver, analytic = inside.get("solver", (0.0, 0.0)), inside.get("analytic", (0.0, 0.0))
    log.info("job times: wall %.3f s, cpu %.3f s, body wall %.3f s, solver wall %.3f s, "
             "solver cpu %.3f s, analytic wall %.3f s, analytic cpu %.3f s, server %s",
             since, cpu, time.perf_counter() - t_body, solver[0], solver[1], analytic[0],
             analytic[1], "yes" if _CHILD is not None else "no")


# ---------------------------------------------------------------------------
# the job server: one warm process per workflow run, a fork per job
# ---------------------------------------------------------------------------

SERVER_VAR = "STICKSLIP_JOB_SERVER"
SERVER_PID_VAR = "STICKSLIP_JOB_SERVER_PID"
_CHILD = None      # in a forked job: the connection to the waiting job process
_CLIENT = {}       # in a forked job: the job process's start (epoch s) and CPU s so far
# what every job imports anyway (xarray probes dask.array; numba's CPU target is
# ~0.75 s to set up; every NetCDF write asks dask for its scheduler, which imports
# distributed where it is installed, ~0.35 s; every job validates its config with
# jsonschema, ~0.14 s to import); nothing here starts a thread, so
# forking stays safe.  Imported before the server listens: the first jobs, which
# compute datasets, wait for it.
PRELOAD = ("numpy", "pandas", "xarray", "netCDF4", "dask", "dask.array", "distributed",
           "scipy.optimize", "argparse", "jsonschema", "stickslip.workflow.job",
           "stickslip.model.io", "stickslip.workflow.pipeline", "stickslip.workflow.archive",
           "stickslip.solve.sweep", "stickslip.analysis.classification", "numba")
# what only figure jobs need (~2.5 s with the warm-up drawing): imported once the
# server listens, one module at a time while no job is waiting, so no dataset job
# waits for matplotlib; the figure jobs come after their datasets
PRELOAD_FIGURES = ("matplotlib", "matplotlib.pyplot", "matplotlib.backends.backend_agg",
                   "matplotlib.backends.backend_pdf", "fontTools.subset", "PIL.PngImagePlugin",
                   "contourpy", "stickslip.paper.plotting")


def _exit(code):
    """Leave at once; a forked job first tells its waiting job process the status."""
    if _CHILD is not None:
        try:
            _CHILD.sendall(struct.pack("!i", code))
        except OSError:
            pass
    os._exit(code)


def _send(sock, obj, fds=()):
    data = json.dumps(obj).encode()
    socket.send_fds(sock, [struct.pack("!I", len(data)) + data], list(fds))


def _delegate(path, wait=30.0):
    """Hand this job's script to the server at ``path``; its exit status, or None.

    A server that is still starting (its process alive, no socket yet: it preloads
    for a few seconds) is waited for, up to ``wait`` seconds.
    """
    try:
        pid = int(os.environ.get(SERVER_PID_VAR, ""))
    except ValueError:
        pid = None
    t0 = time.monotonic()
    while (not os.path.exists(path) and pid is not None and _alive(pid)
           and time.monotonic() - t0 < wait):
        time.sleep(0.05)
    try:
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        sock.connect(path)
        sys.stdout.flush()
        sys.stderr.flush()
        t = os.times()
        spec = getattr(sys.modules.get("__main__"), "__spec__", None)
        _send(sock, {"argv": sys.argv, "cwd": os.getcwd(), "env": dict(os.environ),
                     "script": os.path.abspath(sys.argv[0]),
                     # run with `python -m`: the fork calls its run_job_command()
                     "module": spec.name if spec is not None else None,
                     "started": time.time() - _process_wall(), "cpu": t.user + t.system},
              (0, 1, 2))
    except OSError:
        return None  # no server (not started yet, or gone): run here
    got = b""
    while len(got) < 4:
        try:
            part = sock.recv(4 - len(got))
        except InterruptedError:
            continue
        if not part:
            print("stickslip job server: the job's process ended without a status",
                  file=sys.stderr)
            return 1
        got += part
    return struct.unpack("!i", got)[0]


def _recv_request(conn):
    msg, fds, _, _ = socket.recv_fds(conn, 1 << 20, 3)
    size = struct.unpack("!I", msg[:4])[0]
    while len(msg) < 4 + size:
        more = conn.recv(4 + size - len(msg))
        if not more:
            raise ConnectionError("request cut short")
        msg += more
    return json.loads(msg[4:4 + size]), fds


def _serve_job(conn):
    """In the fork: become the job (its streams, directory, environment, arguments), run
    its module's ``run_job_command()`` or its script."""
    global _CHILD
    import importlib
    import runpy
    import signal
    import threading
    import traceback

    code = 1
    try:
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGCHLD):
            signal.signal(sig, signal.SIG_DFL)
        req, fds = _recv_request(conn)
        for i, fd in enumerate(fds):
            os.dup2(fd, i)
            os.close(fd)
        sys.stdin, sys.stdout, sys.stderr = (os.fdopen(0, "r", closefd=False),
                                             os.fdopen(1, "w", closefd=False),
                                             os.fdopen(2, "w", closefd=False))
        os.chdir(req["cwd"])
        os.environ.clear()
        os.environ.update(req["env"])
        sys.argv = list(req["argv"])
        _CLIENT.update(started=float(req["started"]), cpu=float(req["cpu"]))
        _CHILD = conn

        def watch():  # the job process gone (cancelled, killed): stop the job
            try:
                while conn.recv(64):
                    pass
            except OSError:
                pass
            os._exit(1)

        threading.Thread(target=watch, daemon=True).start()
        if req.get("module"):  # run with `python -m`: the module's entry point
            importlib.import_module(req["module"]).run_job_command()
        else:
            runpy.run_path(req["script"], run_name="__main__")
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        if not isinstance(exc.code, (int, type(None))):
            print(exc.code, file=sys.stderr)
    except BaseException:
        traceback.print_exc()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except OSError:
        pass
    _exit(code)


def serve(path, parent, idle=3600.0, preload=PRELOAD, later=PRELOAD_FIGURES):
    """The job server: import ``preload``, then fork one process per job.

    Listens on the Unix socket ``path`` (its folder should be private); ends when
    the process ``parent`` (the workflow) is gone, on SIGTERM, or after ``idle``
    seconds without a job.  ``later`` is imported once it listens, a step at a
    time while no job waits, then matplotlib is warmed up (:func:`_preload_steps`).
    """
    for step in _preload_steps(preload):
        step()
    if "numba" in sys.modules:
        from numba.core.registry import cpu_target

        cpu_target.target_context  # noqa: B018 -- sets up the compiler target once
        # the typing and lowering registries, which numba otherwise loads at a job's
        # first kernel call, even one read from the cache (~0.3 s)
        cpu_target.typing_context.refresh()
        cpu_target.target_context.refresh()
    pending = _preload_steps(later)
    tmp = f"{path}.{os.getpid()}"
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    sock.bind(tmp)
    sock.listen(64)
    os.replace(tmp, path)  # clients see the socket only once it listens
    last = time.monotonic()
    while True:
        try:
            while os.waitpid(-1, os.WNOHANG)[0]:
                pass
        except ChildProcessError:
            pass
        if not _alive(parent) or time.monotonic() - last > idle:
            break
        # a job that waits is served first; with none, the next import step
        sock.settimeout(0.0 if pending else 1.0)
        try:
            conn, _ = sock.accept()
        except (TimeoutError, BlockingIOError):
            if pending:
                pending.pop(0)()
            continue
        last = time.monotonic()
        conn.setblocking(True)
        # what the server holds is moved out of the collector's reach: the job's garbage
        # collections skip it (in a figure job, 0.2 s less of them per 15 figures) and
        # so leave the pages it shares with the server uncopied
        gc.freeze()
        pid = os.fork()
        if pid == 0:
            sock.close()
            _serve_job(conn)  # never returns
        conn.close()
    sock.close()
    try:
        os.unlink(path)
    except OSError:
        pass


def _preload_steps(names):
    """One callable per module of ``names`` (a failed import is skipped: the job
    imports it itself); where ``names`` hold the plotting module, a last one that
    selects matplotlib's Agg backend and puts the steps of
    :func:`stickslip.paper.plotting.warm_matplotlib_steps` next in the returned list
    (the server runs them one at a time, as the others)."""
    import importlib

    def load(name):
        try:
            importlib.import_module(name)
        except Exception:  # noqa: BLE001 -- an optional module: the job imports it itself
            pass

    def guarded(step):
        def run():
            try:
                step()
            except Exception:  # noqa: BLE001 -- a speed-up only: a figure job draws anyway
                pass
        return run

    def warm():
        if "matplotlib" in sys.modules:
            sys.modules["matplotlib"].use("Agg", force=False)
        plotting = sys.modules.get("stickslip.paper.plotting")
        if plotting is not None:
            steps[0:0] = [guarded(step) for step in plotting.warm_matplotlib_steps()]

    steps = [lambda n=name: load(n) for name in names]
    if "stickslip.paper.plotting" in names:
        steps.append(warm)
    return steps


def _alive(pid):
    """Whether process ``pid`` runs (a zombie, exited but not yet reaped, does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def start_server(folder=None, preload=True):
    """Start a job server for this process (the workflow); returns (process, socket path).

    Called by the Snakefile's ``onstart`` for local runs; jobs find it through
    ``$STICKSLIP_JOB_SERVER``, which this sets.  Jobs that start while it preloads
    wait for it (:func:`_delegate`).  ``preload=False``: nothing imported up front
    (the tests of the server itself).
    """
    import subprocess
    import tempfile

    folder = tempfile.mkdtemp(prefix="stickslip-jobs-", dir=folder)
    path = os.path.join(folder, "server.sock")
    proc = subprocess.Popen([sys.executable, "-m", "stickslip.workflow.support", "serve",
                             path, str(os.getpid()), *([] if preload else ["--no-preload"])],
                            stdin=subprocess.DEVNULL, start_new_session=True)
    os.environ[SERVER_VAR] = path
    os.environ[SERVER_PID_VAR] = str(proc.pid)
    return proc, path


def stop_server(proc, path):
    """Stop the server of :func:`start_server` and remove its socket folder."""
    import shutil

    os.environ.pop(SERVER_VAR, None)
    os.environ.pop(SERVER_PID_VAR, None)
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except Exception:  # noqa: BLE001
            proc.kill()
    shutil.rmtree(os.path.dirname(path), ignore_errors=True)


def server_running():
    """Whether ``$STICKSLIP_JOB_SERVER`` names a server whose process runs (one started
    before the workflow, by :func:`run_with_server`)."""
    try:
        pid = int(os.environ.get(SERVER_PID_VAR, ""))
    except ValueError:
        return False
    return _server_socket() is not None and _alive(pid)


def _server_socket():
    """The socket ``$STICKSLIP_JOB_SERVER`` names, or None (unset, empty or ``0``)."""
    value = os.environ.get(SERVER_VAR, "")
    return None if value in ("", "0") else value


def _server_turned_off():
    """Whether ``$STICKSLIP_JOB_SERVER`` is ``0``: no server is started."""
    return os.environ.get(SERVER_VAR) == "0"


def forget_server():
    """Drop the server's variables from this process's environment (a cluster run: its
    jobs, on other machines, must not wait for a local socket)."""
    os.environ.pop(SERVER_VAR, None)
    os.environ.pop(SERVER_PID_VAR, None)


def server_for_workflow(local_exec):
    """The job server a workflow run starts at its ``onstart``: ``(process, socket)``, or
    None where it starts none.

    None for a cluster run (``local_exec`` false: its jobs run elsewhere, and the
    server's variables are dropped from the environment they inherit), where
    ``$STICKSLIP_JOB_SERVER`` is ``0``, or where a server already runs (started
    before Snakemake by :func:`run_with_server`).
    """
    if not local_exec:
        forget_server()
        return None
    if _server_turned_off() or server_running():
        return None
    return start_server()


def run_with_server(argv):
    """Run the command ``argv`` (a workflow) beside a job server started first; its
    exit status.

    ``make paper`` runs Snakemake so: the server imports the jobs' modules (~2 s)
    while Snakemake starts and builds its DAG, instead of after, when the first jobs
    wait for it.  The workflow's ``onstart`` finds it (:func:`server_running`) and
    starts none; the server ends with this process.  SIGTERM and SIGHUP are passed
    on to the command.
    """
    import signal
    import subprocess

    if not argv:
        raise SystemExit("usage: python -m stickslip.workflow.support with-server "
                         "COMMAND [ARG ...]")
    proc = path = None
    if not _server_turned_off():
        try:
            proc, path = start_server()
        except OSError as exc:  # a speed-up only: the workflow starts its own, or none
            print(f"stickslip: no job server ({exc}); the workflow starts its own",
                  file=sys.stderr)
            forget_server()
    try:
        child = subprocess.Popen(argv)
        for sig in (signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, lambda signum, _frame: child.send_signal(signum))
        while True:
            try:
                code = child.wait()
                break
            except KeyboardInterrupt:  # the command has the same terminal: it stops too
                continue
        return 128 - code if code < 0 else code  # killed by signal N: 128 + N, as a shell
    finally:
        if proc is not None:
            stop_server(proc, path)


def sized_dask(config, threads, log=None):
    """A copy of ``config`` whose dask workers never exceed the job's ``threads``."""
    cfg = dict(config)
    dask_cfg = dict(cfg.get("dask") or {})
    dask_cfg["workers"] = max(1, min(int(dask_cfg.get("workers", threads)), int(threads)))
    cfg["dask"] = dask_cfg
    if log is not None:
        log.info("dask scheduler %s with %d workers", dask_cfg.get("scheduler", "threads"),
                 dask_cfg["workers"])
    return cfg


if __name__ == "__main__":
    if sys.argv[1:2] == ["with-server"]:
        sys.exit(run_with_server(sys.argv[2:]))
    if len(sys.argv) in (4, 5) and sys.argv[1] == "serve" and sys.argv[4:] in ([],
                                                                            ["--no-preload"]):
        # the module's own copy, not __main__'s: the forked jobs import it by name
        from stickslip.workflow import support as _support

        _support.serve(sys.argv[2], int(sys.argv[3]),
                       preload=() if sys.argv[4:] else _support.PRELOAD,
                       later=() if sys.argv[4:] else _support.PRELOAD_FIGURES)
    else:
        sys.exit("usage: python -m stickslip.workflow.support serve SOCKET PARENT_PID "
                 "[--no-preload] | with-server COMMAND [ARG ...]")
