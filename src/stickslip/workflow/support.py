"""Small helpers for the Snakemake scripts (logging, threads, atomic outputs)."""

from __future__ import annotations

import logging
import os
import sys

from stickslip.model.extras import require

require("workflow", "snakemake", what="stickslip.workflow.support")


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


def run(snakemake, body):
    """Run ``body(log)`` with the log set up; log a traceback before re-raising.

    A job that succeeded leaves without the interpreter's teardown: unloading the
    ~1500 modules of xarray/pandas, matplotlib and numba takes 0.3-0.4 s per job on
    the 2-core benchmark machine, a tenth of a figure's job.  Every output is closed
    by its writer when ``body`` returns; the log and the standard streams are flushed
    first.  A failure raises as usual (its traceback is in the log).
    """
    log = setup(snakemake)
    try:
        body(log)
    except BaseException:
        log.exception("rule %s failed", snakemake.rule)
        raise
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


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
