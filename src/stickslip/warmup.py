"""Bytecode ahead of time: every module a pipeline job, Snakemake and the CLI import.

The kernels are compiled ahead of time by :func:`stickslip.kernel_warmup.warm_kernels`;
this module sits above the workflow, whose job server's imports it reads.
"""

from __future__ import annotations

__all__ = ["warm_bytecode"]


#: besides what a pipeline job imports (:data:`stickslip.workflow.support.PRELOAD` and
#: :data:`~stickslip.workflow.support.PRELOAD_FIGURES`):
#: Snakemake's own process, the CLI, the records layer
BYTECODE_MODULES = ("snakemake.cli", "snakemake.script", "stickslip.cli", "stickslip.records",
                    "stickslip.records.spectrum", "stickslip.continuation")


def warm_bytecode() -> int:
    """Write the bytecode (``.pyc``) of every module a pipeline job, Snakemake and the CLI
    import; returns the number of modules imported.

    ``make`` installs with ``pip --no-compile`` (half of an install's time), so the
    environment starts without bytecode and Python writes it on first import -- except
    where ``PYTHONDONTWRITEBYTECODE`` is set: there every process compiles some 1000
    source files again (2.7 s CPU per process on a 2-core VM).  Importing them once
    here, with writing on, costs that once.  Modules this process imported before the
    call get no bytecode from it (run it in a fresh process, as ``make`` does).
    """
    import importlib
    import sys

    before = sys.dont_write_bytecode
    sys.dont_write_bytecode = False
    try:
        from stickslip.workflow.support import PRELOAD, PRELOAD_FIGURES

        for name in (*PRELOAD, *PRELOAD_FIGURES, *BYTECODE_MODULES):
            try:
                importlib.import_module(name)
            except Exception:  # noqa: BLE001 -- an extra not installed, or a module that
                pass           # fails here: its bytecode is a speed-up, never a need
    finally:
        sys.dont_write_bytecode = before
    return len(sys.modules)
