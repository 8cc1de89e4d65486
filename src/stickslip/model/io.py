"""CF-conventions NetCDF output: provenance attributes, compression, atomic writes."""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import json
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from stickslip import PAPER_DOI, __version__

__all__ = ["atomic_write_path", "write_text_atomic", "config_hash", "git_commit", "cf_attrs",
           "write_netcdf", "check_cf", "open_checked", "verify_file", "quarantine_corrupt",
           "data_checksum", "CorruptDatasetError"]


class CorruptDatasetError(RuntimeError):
    """A NetCDF file is truncated, unreadable or lacks the attributes it must have."""


def _umask() -> int:
    """The process umask, read without changing it where the OS allows."""
    try:  # Linux >= 4.7: read-only, so no window in which other threads see another umask
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)  # elsewhere it can only be read by setting it; restore at once
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_write_path(path):
    """Yield a temporary path next to ``path``; on success it replaces ``path`` atomically.

    The one atomic writer of the project (NetCDF datasets, archives, CSV and text
    tables).  The caller writes the temporary file; when the ``with`` block ends
    without an exception the file is flushed to disk, given the permissions of
    a newly created file under the current umask (0644 under umask 022, not
    ``mkstemp``'s 0600) and renamed onto ``path``.  On any exception the
    temporary file is removed and ``path`` is left as it was (absent, or the
    earlier complete file): a reader never sees a truncated file under the final
    name.  Missing parent folders are created.

    Parameters
    ----------
    path : str or os.PathLike
        The final file.

    Yields
    ------
    pathlib.Path
        The temporary file to write (it exists, empty, when the block starts).

    Raises
    ------
    OSError
        If the folder cannot be created or written (the message names the path).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path, text: str):
    """Write ``text`` to ``path`` through :func:`atomic_write_path` (UTF-8).

    Parameters
    ----------
    path : str or os.PathLike
        The final file (CSV tables, text reports).
    text : str
        The whole content.

    Raises
    ------
    OSError
        If the file cannot be written; ``path`` is then left as it was.
    """
    with atomic_write_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def config_hash(obj) -> str:
    """Stable short SHA-256 of a JSON-able object (a scene's resolved config)."""
    text = json.dumps(obj, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def git_commit() -> str:
    """Commit of the source tree, or 'unknown' outside a git checkout."""
    try:
        root = Path(__file__).resolve().parents[3]
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, timeout=5)
        if out.returncode == 0:
            dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                    "--untracked-files=no"], capture_output=True, text=True,
                                   timeout=5).stdout.strip()
            return out.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        pass
    return "unknown"


def cf_attrs(title: str, *, scene: str | None = None, config=None, history: str | None = None):
    """Global attributes required of every dataset the project writes."""
    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    attrs = {
        "Conventions": "CF-1.10",
        "title": title,
        "institution": "stickslip",
        "source": f"stickslip {__version__} (git {git_commit()})",
        "history": f"{now} {history or 'created by stickslip'}",
        "references": f"Barsotti, Bennati, Migliaccio (2024), CivilEng 5, 420-434, "
                      f"doi:{PAPER_DOI}",
        "comment": "All quantities are dimensionless: tau = omega t, lengths in x_s = F_s/k, "
                   "velocities in omega x_s.",
    }
    if scene is not None:
        attrs["scene"] = scene
    if config is not None:
        attrs["config_hash"] = config_hash(config)
        attrs["config_json"] = json.dumps(config, sort_keys=True, default=str)
    return attrs


def check_cf(ds):
    """Raise CorruptDatasetError unless ``ds`` carries the project's CF metadata."""
    missing = [k for k in ("Conventions", "title", "source", "history", "references")
               if k not in ds.attrs]
    if missing:
        raise CorruptDatasetError(f"missing global attributes {missing}")
    for name, var in list(ds.data_vars.items()) + list(ds.coords.items()):
        if var.dtype.kind in "fiu" and "flag_values" not in var.attrs:
            if "units" not in var.attrs:
                raise CorruptDatasetError(f"variable {name!r} has no 'units'")
        if "long_name" not in var.attrs:
            raise CorruptDatasetError(f"variable {name!r} has no 'long_name'")


def data_checksum(ds) -> str:
    """SHA-256 of every variable's values (sorted by name), independent of the encoding."""
    h = hashlib.sha256()
    for name in sorted(ds.variables):
        var = ds.variables[name]
        vals = np.asarray(var.values)
        if vals.dtype.kind in "OU":  # as a file gives strings back: narrowest unicode
            vals = np.array(vals.tolist(), dtype=str).reshape(vals.shape)
        h.update(name.encode())
        h.update(str(vals.dtype).encode())
        h.update(str(vals.shape).encode())
        if vals.dtype.kind in "OUS":
            h.update("\x1f".join(map(str, vals.ravel())).encode())
        else:
            h.update(np.ascontiguousarray(vals).tobytes())
    return h.hexdigest()


def write_netcdf(ds, path, *, complevel: int = 4):
    """Write ``ds`` to ``path`` atomically (temporary file + rename), zlib-compressed.

    A failed or interrupted write leaves no file at ``path`` (and never a
    truncated one); an earlier complete file there stays untouched until the
    new one is complete.  The file carries ``data_sha256``, a checksum of its
    values, so later corruption is detected (:func:`verify_file`).
    """
    check_cf(ds)
    ds = ds.copy()
    ds.attrs["data_sha256"] = data_checksum(ds)
    encoding = {}
    for name, var in ds.variables.items():
        if var.dtype.kind in "fiub" and var.ndim > 0:
            enc = {"zlib": True, "complevel": complevel, "shuffle": True}
            if var.dtype.kind == "f":
                enc["_FillValue"] = np.nan if name not in ds.coords else None
            encoding[name] = enc
    with atomic_write_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)


def open_checked(path, **kwargs):
    """Open a NetCDF file the project wrote, failing clearly when it is corrupt."""
    import xarray as xr

    try:
        ds = xr.open_dataset(path, engine="netcdf4", **kwargs)
    except Exception as exc:  # netCDF4 raises OSError/RuntimeError/ValueError variously
        raise CorruptDatasetError(f"{path}: cannot be read as NetCDF ({exc})") from exc
    check_cf(ds)
    return ds


def verify_file(path):
    """Raise CorruptDatasetError unless ``path`` opens, has CF metadata and its checksum."""
    with open_checked(path) as ds:
        want = ds.attrs.get("data_sha256")
        if want is None:
            raise CorruptDatasetError(f"{path}: no data_sha256 attribute")
        got = data_checksum(ds.load())
        if got != want:
            raise CorruptDatasetError(f"{path}: data checksum mismatch (file corrupted)")


def quarantine_corrupt(paths, log=None):
    """Move existing files that fail :func:`verify_file` aside (``*.corrupt``).

    Called before the workflow builds its DAG, so a truncated or corrupted
    chunk is recomputed instead of being combined.  Returns the moved paths.
    """
    moved = []
    for p in paths:
        p = Path(p)
        if not p.exists():
            continue
        try:
            verify_file(p)
        except CorruptDatasetError as exc:
            dest = p.with_name(p.name + ".corrupt")
            os.replace(p, dest)
            moved.append(str(p))
            if log:
                log(f"stickslip: {exc}; moved to {dest.name}, it will be recomputed")
    return moved
