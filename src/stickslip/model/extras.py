"""Optional dependencies: a clear message naming the extra to install when one is missing.

``pip install stickslip`` brings the solver, the analytic maps and the classification
(numpy, numba, scipy, xarray, netCDF4).  The pipeline needs ``stickslip[workflow]``
(Snakemake, dask, distributed, PyYAML, jsonschema), the figures ``stickslip[plot]``
(matplotlib), SLURM ``stickslip[cluster]``.
"""

from __future__ import annotations

import importlib
import importlib.util


def require(extra: str, *modules: str, what: str = "this module"):
    """Import ``modules``; raise ImportError naming ``stickslip[extra]`` if one is missing.

    Parameters
    ----------
    extra : str
        The pip extra that provides the modules (``"workflow"``, ``"plot"``, ...).
    *modules : str
        Importable module names.
    what : str
        What needs them (for the message).

    Returns
    -------
    list of module
        The imported modules, in order.

    Raises
    ------
    ImportError
        If a module cannot be imported; the message says ``pip install 'stickslip[extra]'``.
    """
    out = []
    for name in modules:
        try:
            out.append(importlib.import_module(name))
        except ImportError as exc:
            raise _missing(extra, name, what) from exc
    return out


def check_installed(extra: str, *modules: str, what: str = "this module"):
    """Check that ``modules`` are installed, without importing them.

    For a package that needs a module only in some functions: the clear message at
    import time, without the import's cost (dask alone is ~0.15 s of every job).

    Parameters
    ----------
    extra, *modules, what
        As for :func:`require`.

    Raises
    ------
    ImportError
        If a module cannot be found; the message says ``pip install 'stickslip[extra]'``.
    """
    for name in modules:
        if importlib.util.find_spec(name) is None:
            raise _missing(extra, name, what)


def _missing(extra, name, what):
    """The ImportError naming the pip extra that brings ``name``."""
    return ImportError(f"{what} needs {name!r}, which is not installed: "
                       f"pip install 'stickslip[{extra}]'", name=name)
