"""Numba's on-disk cache, keyed by a hash of the kernels' sources.

Numba checks a cached kernel against its own source file only, so an edit to a
kernel in another module (``_phases.py`` called from ``_engine.py``) can leave
a stale compiled caller in the cache.  Here the cache directory itself is named
after a SHA-256 of every module of the package that defines kernels: any edit
to any of them selects a fresh, empty directory, so no command (``make test``,
``make paper``, a script) can run a kernel older than its source.

The base directory is ``NUMBA_CACHE_DIR`` when set (the workflow sets it),
else the package's ``__pycache__`` (or ``~/.cache/stickslip`` where that is
not writable); the cache lives in ``<base>/kernels-<hash>``.  The base is kept
in ``STICKSLIP_NUMBA_CACHE_BASE`` so that child processes key their own cache
from the same base instead of nesting.

Every kernel module calls :func:`configure` before importing numba (not
``import stickslip`` itself: the workflow sets ``NUMBA_CACHE_DIR`` after
importing the package, and plotting never loads the kernels).  This module
never imports numba: it sets the environment for numba's import, and numba's
config too when numba is already loaded.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from pathlib import Path

BASE_VAR = "STICKSLIP_NUMBA_CACHE_BASE"
_PKG = Path(__file__).resolve().parent
_configured: str | None = None
# a module defines kernels when it decorates a function with numba
_KERNEL = re.compile(r"^\s*@(?:numba\.)?(?:njit|jit|vectorize|guvectorize)\b", re.MULTILINE)


def kernel_sources(pkg: Path = _PKG) -> list[Path]:
    """The package's modules that define numba kernels (sorted by name)."""
    return sorted(p for p in pkg.glob("*.py") if _KERNEL.search(p.read_text(encoding="utf-8")))


def source_key(pkg: Path = _PKG) -> str:
    """Hex SHA-256 (16 digits) of the names and contents of :func:`kernel_sources`."""
    h = hashlib.sha256()
    for p in kernel_sources(pkg):
        h.update(p.name.encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def _default_base() -> str:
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
    return path
