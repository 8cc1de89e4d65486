"""Numba's on-disk cache, keyed by a hash of the kernels' sources.

Numba checks a cached kernel against its own source file only, so an edit to a
kernel in another module (``_phases.py`` called from ``_engine.py``) can leave
a stale compiled caller in the cache.  Here the cache directory itself is named
after a SHA-256 of every module of the package that defines kernels: any edit
to any of them selects a fresh, empty directory, so no command (``make test``,
``make paper``, a script) can run a kernel older than its source.

The base directory is ``NUMBA_CACHE_DIR`` when set (the workflow sets it to
the config's ``numba_cache_dir``, ``.numba_cache`` by default).  Else, in a
source checkout (``src/stickslip`` next to ``pyproject.toml`` and the
``Snakefile``: what ``make venv`` and ``pip install -e`` give), it is the
checkout's ``.numba_cache`` -- the pipeline's default -- so the quick start and
the first study share one cache instead of compiling twice; in any other
install it is the package's ``__pycache__/numba`` (or
``~/.cache/stickslip/numba`` where that is not writable).  The cache lives in
``<base>/kernels-<hash>``.  The base is kept in ``STICKSLIP_NUMBA_CACHE_BASE``
so that child processes key their own cache from the same base instead of
nesting.

Every kernel module calls :func:`configure` before importing numba (not
``import stickslip`` itself: the workflow sets ``NUMBA_CACHE_DIR`` after
importing the package, and plotting never loads the kernels).  Importing this
module never imports numba: :func:`configure` sets the environment for
numba's import (and numba's config too when numba is already loaded), then
installs the compile notice: the first time numba actually compiles a kernel (a
cache miss) into a cache directory, in whichever process that happens, one line on
stderr says so (:data:`NOTICE`; once per cache fill, not once per process: a session
of several processes, or a study's parallel jobs, say it once); nothing is printed
when the cache is warm.  Each process's compile time is still recorded
(:func:`estimated_compile_seconds`).
:func:`stickslip.kernel_warmup.warm_kernels` compiles every kernel the pipeline runs, ahead of time
(``stickslip warmup`` and the workflow's ``warm_numba_cache`` rule).

It also holds what makes the kernels compile little (issue 27; measured in
``benchmarks/REPORT-first-use.md``): the options :data:`OUTER` and :data:`INNER`,
:func:`plain_types` (one specialisation per kernel) and :class:`python_entry`.
"""

from __future__ import annotations

import atexit
import hashlib
import json
import os
import re
import sys
import threading
import time
from pathlib import Path

BASE_VAR = "STICKSLIP_NUMBA_CACHE_BASE"
_PKG = Path(__file__).resolve().parents[1]  # the package root (src/stickslip)
_configured: str | None = None
# a module defines kernels when it decorates a function with numba
_KERNEL = re.compile(r"^\s*@(?:numba\.)?(?:njit|jit|vectorize|guvectorize)\b", re.MULTILINE)


def kernel_sources(pkg: Path = _PKG) -> list[Path]:
    """The package's modules that define numba kernels (sorted by name)."""
    return sorted(p for p in pkg.rglob("*.py") if _KERNEL.search(p.read_text(encoding="utf-8")))


def source_key(pkg: Path = _PKG) -> str:
    """Hex SHA-256 (16 digits) of the names and contents of :func:`kernel_sources`.

    This module is hashed too: the kernels' compile options (:data:`OUTER`,
    :data:`INNER`) live here, and a kernel compiled with other options must not be
    served either.
    """
    h = hashlib.sha256()
    options = pkg / "kernels" / "cache.py"
    for p in kernel_sources(pkg) + ([options] if options.is_file() else []):
        h.update(p.relative_to(pkg).as_posix().encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def checkout_root(pkg: Path = _PKG) -> Path | None:
    """The source checkout holding the package (``<root>/src/stickslip``), else None.

    A checkout has ``pyproject.toml`` and the ``Snakefile`` in ``<root>``.
    """
    root = pkg.parent.parent
    if pkg.parent.name == "src" and (root / "pyproject.toml").is_file() and (
            root / "Snakefile").is_file():
        return root
    return None


def _default_base() -> str:
    root = checkout_root()
    if root is not None and os.access(root, os.W_OK):
        # the pipeline's default numba_cache_dir (config/*.yaml), run from the checkout
        return str(root / ".numba_cache")
    cache = _PKG / "__pycache__"
    if os.access(_PKG, os.W_OK) and (not cache.exists() or os.access(cache, os.W_OK)):
        return str(cache / "numba")
    return str(Path.home() / ".cache" / "stickslip" / "numba")


def configure() -> str:
    """Point numba's cache at ``<base>/kernels-<source_key()>``; returns that path.

    Idempotent; called by every kernel module before it imports numba.
    """
    global _configured
    if _configured is not None:
        return _configured
    base = (os.environ.get(BASE_VAR) or os.environ.get("NUMBA_CACHE_DIR")
            or _default_base())
    path = os.path.join(os.path.abspath(base), "kernels-" + source_key())
    os.environ[BASE_VAR] = base
    os.environ["NUMBA_CACHE_DIR"] = path
    cfg = sys.modules.get("numba.core.config")
    if cfg is not None:
        # numba already imported (by the caller): its config read the old value
        cfg.CACHE_DIR = path
    _configured = path
    _install_compile_notice()
    return path


#: ``@njit`` options of a kernel called from Python.  No C entry point
#: (``no_cfunc_wrapper``: one for first-class function objects, never used here),
#: and numpy's error model: a float division by zero gives inf or NaN instead of
#: a branch to a ZeroDivisionError after every division (code to compile, and to
#: run).  Every division in the kernels has a non-zero divisor for valid input
#: (guarded, or Omega > 0 as validated), so no result changes.
OUTER = {"cache": True, "no_cfunc_wrapper": True, "error_model": "numpy"}
#: ``@njit`` options of a kernel that only other kernels call: :data:`OUTER` without
#: a Python entry point (``no_cpython_wrapper``: the wrapper unboxes and boxes every
#: argument, half the compile time of a small kernel taking tuples and arrays), and
#: not cached on its own: a cached caller holds its code, so only a compilation of a
#: new caller in a later process could load it, and looking it up and saving it cost
#: more (about 15 ms a kernel) than compiling such a helper again.
INNER = {**OUTER, "cache": False, "no_cpython_wrapper": True}


def plain_types(dispatcher):
    """One compiled specialisation of a kernel however its callers type their arguments.

    A kernel called from another kernel is compiled for the types at the call site,
    literal constants included: ``f(x, 0)`` and ``f(x, 1)`` are two compilations
    (``Literal[int](0)``, ``Literal[int](1)``), and so is every intermediate type the
    caller's type inference tries (a counter ``n = 0`` is ``Literal[int](0)`` before it
    is ``int64``).  Each compilation is a whole function, its callees' code linked
    in and optimised again.  With this decorator (over ``@njit``) nested calls are
    compiled for the plain types of their arguments (``int64``, ``bool``), which every
    call site converts to; calls from Python already are.  The code is the same
    (constants are still constants at the call site, where LLVM inlines), the
    compilations fewer (measured in ``benchmarks/REPORT-first-use.md``).
    """
    from numba.core import types

    get_call_template = dispatcher.get_call_template

    def plain_call_template(args, kws):
        return get_call_template(tuple(types.unliteral(a) for a in args),
                                 {k: types.unliteral(v) for k, v in kws.items()})

    dispatcher.get_call_template = plain_call_template
    return dispatcher


class python_entry:
    """An :data:`INNER` kernel (no Python wrapper) that Python may call all the same.

    Kernels calling it see the wrapper-less dispatcher (numba types this object by
    its ``_numba_type_``), so compiling a caller compiles no Python entry point for
    it.  A call from Python (tests, benchmarks, a debugging session) compiles, on
    first use, a second dispatcher of the same function with one (:data:`OUTER`).
    For kernels that the package calls only from other kernels; one the package
    calls from Python too would compile twice.
    """

    def __init__(self, kernel):
        self.kernel = kernel
        self._entry = None
        self.__doc__ = kernel.py_func.__doc__
        self.__name__ = kernel.py_func.__name__
        self.__qualname__ = kernel.py_func.__qualname__
        self.__module__ = kernel.py_func.__module__
        self.__wrapped__ = kernel.py_func

    @property
    def _numba_type_(self):
        return self.kernel._numba_type_

    def __call__(self, *args, **kws):
        if self._entry is None:
            from numba import njit

            self._entry = njit(**OUTER)(self.kernel.py_func)
        return self._entry(*args, **kws)

    def __getattr__(self, name):  # py_func, overloads, ... of the kernel
        return getattr(self.kernel, name)


# ---------------------------------------------------------------------------
# the compile notice: a cache miss is said once per process, never a silent minute
# ---------------------------------------------------------------------------

#: The estimate shown before any compilation was ever timed under the cache base:
#: numba's compile time (wall) of the README quick start's first simulate + classify
#: on the 2-core development VM, 9.5 s, median of 3 at load 5-6
#: (``benchmarks/REPORT-first-use.md``; 62 s before issue 27 cut the compilation);
#: replaced by the measured time once one ran.  ``stickslip warmup`` (every kernel,
#: the extended model's, the baselines' and the records' included) takes longer.
FIRST_COMPILE_ESTIMATE_S = 10.0
_TIMES_FILE = "compile-seconds.json"
_KEEP_KEYS = 3
_notice = None


def _read_times(base: str) -> dict:
    try:
        with open(os.path.join(base, _TIMES_FILE), encoding="utf-8") as fh:
            times = json.load(fh)
        return {str(k): float(v) for k, v in times.items() if float(v) > 0}
    except (OSError, ValueError, AttributeError, TypeError):
        return {}


def estimated_compile_seconds(base: str | None = None) -> float:
    """Seconds a compilation of the kernels takes here (an estimate).

    The compilation recorded last in ``<base>/compile-seconds.json``: the longest
    process (its total time in numba's compiler) of the most recent version of the
    kernels that compiled here, else :data:`FIRST_COMPILE_ESTIMATE_S`.  Not the
    longest over the versions kept: a version that compiles faster (issue 27 cut
    a minute to seconds) would go on announcing the old time.
    """
    times = _read_times(base or os.environ.get(BASE_VAR) or _default_base())
    return list(times.values())[-1] if times else FIRST_COMPILE_ESTIMATE_S


def _record_compile_seconds(base: str, key: str, seconds: float) -> None:
    """Keep the longest compilation of ``key`` in ``<base>/compile-seconds.json``.

    One entry per version of the kernels (``key``), the last :data:`_KEEP_KEYS`
    kept.  Written atomically; any failure is ignored (it is only an estimate).
    """
    times = _read_times(base)
    if times.get(key, 0.0) >= seconds:
        return
    times.pop(key, None)
    times[key] = round(seconds, 1)
    times = dict(list(times.items())[-_KEEP_KEYS:])
    path = os.path.join(base, _TIMES_FILE)
    try:
        os.makedirs(base, exist_ok=True)
        tmp = f"{path}.{os.getpid()}.tmp"
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(times, fh)
        os.replace(tmp, path)
    except OSError:
        pass


#: The compile notice, said once per cache fill (per version of the kernels and cache).
#: No time estimate: which kernels a process compiles depends on what it calls (a
#: quick start's simulate, ~4 s; a classify, ~12 s; ``stickslip warmup``, all of
#: them), so no one number is true of the process it would be printed by.
NOTICE = ("stickslip: compiling kernels, once for this version: each kernel compiles on "
          "its first call (seconds each) into {cache}; later calls and processes load it "
          "from there...")
_NOTICE_STAMP = "compile-notice-shown"


def _first_notice_in_cache(cache: str) -> bool:
    """True for the first process to claim ``<cache>/compile-notice-shown`` (atomic).

    Parallel jobs filling one cache race on ``O_EXCL``: exactly one wins.  Where the
    stamp cannot be written (a read-only cache) every process says it.
    """
    try:
        os.makedirs(cache, exist_ok=True)
        fd = os.open(os.path.join(cache, _NOTICE_STAMP), os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    except OSError:
        return True
    os.close(fd)
    return True


class _CompileNotice:
    """Says on stderr, once per cache fill, that numba compiles; times the compilation."""

    def __init__(self, base: str, key: str):
        self.base, self.key = base, key
        self.depth = 0
        self.t0 = 0.0
        self.seconds = 0.0
        self.announced = False
        self.lock = threading.Lock()

    def on_start(self, event):
        with self.lock:
            if self.depth == 0:
                self.t0 = time.perf_counter()
                if not self.announced:
                    self.announced = True
                    cache = os.path.join(self.base, "kernels-" + self.key)
                    if _first_notice_in_cache(cache):
                        print(NOTICE.format(cache=cache), file=sys.stderr, flush=True)
                    atexit.register(self.record)
            self.depth += 1

    def on_end(self, event):
        with self.lock:
            self.depth = max(0, self.depth - 1)
            if self.depth == 0:
                self.seconds += time.perf_counter() - self.t0

    def record(self):
        if self.seconds > 0:
            _record_compile_seconds(self.base, self.key, self.seconds)


def _ours(ev) -> bool:
    """Whether a compile event is for a kernel of this package (not the user's own)."""
    data = ev.data if isinstance(ev.data, dict) else {}
    func = getattr(data.get("dispatcher"), "py_func", None)
    # functions made at run time (numbalsoda's cfuncs, exec'd code) have __module__ None
    module = getattr(func, "__module__", None)
    return isinstance(module, str) and module.partition(".")[0] == __name__.partition(".")[0]


def _install_compile_notice() -> None:
    """Register :class:`_CompileNotice` for numba's ``numba:compile`` events (once).

    Numba fires that event only when it compiles (a miss of the on-disk cache),
    not when it loads a cached kernel; only the package's own kernels count (a
    user's ``@njit`` function compiling in the same process says nothing).
    """
    global _notice
    if _notice is not None:
        return
    from numba.core import event

    class Listener(event.Listener):
        def on_start(self, ev):
            if _ours(ev):
                _notice.on_start(ev)

        def on_end(self, ev):
            if _ours(ev):
                _notice.on_end(ev)

    _notice = _CompileNotice(os.environ[BASE_VAR], source_key())
    event.register("numba:compile", Listener())


def record_compile_time() -> None:
    """Store this process's compile time now (a workflow job leaves through ``os._exit``,
    which skips ``atexit``)."""
    if _notice is not None:
        _notice.record()
