"""Small helpers for the Snakemake scripts (logging, threads, atomic outputs)."""

from __future__ import annotations

import logging
import os
import sys

from .._extras import require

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
    from ..sweep import set_threads

    used = set_threads(threads)
    log.info("rule %s: %d thread(s), numba cache %s", snakemake.rule, used,
             os.environ.get("NUMBA_CACHE_DIR", "(default)"))
    return log


def run(snakemake, body):
    """Run ``body(log)`` with the log set up; log a traceback before re-raising."""
    log = setup(snakemake)
    try:
        body(log)
    except BaseException:
        log.exception("rule %s failed", snakemake.rule)
        raise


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
