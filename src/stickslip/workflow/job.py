"""The workflow's jobs: ``python -m stickslip.workflow.job RULE [options]``.

Every rule of the Snakefile runs its job as this shell command (``workflow/rules/*.smk``),
for example::

    python -m stickslip.workflow.job plot_figure --figure fig05 --log results/logs/plot/fig05.log \\
        --output results/figures/fig05.png results/figures/fig05.pdf --input results/data/...

Where the workflow runs a job server (:mod:`stickslip.workflow.support`), the command hands
itself to it before importing anything but the standard library, and a fork of that warm
process runs the job; elsewhere (a cluster node, ``STICKSLIP_JOB_SERVER=0``) it runs here.
Either way the same body (one function per rule, below) computes the same files.

Why a shell command and not Snakemake's ``script:``: a script job's process first runs
Snakemake's preamble, which unpickles the job's ``snakemake`` object and so imports
Snakemake (~0.25 s of the ~0.3 s a delegated job's process took); this module's own
process costs ~0.05 s.

The config is the workflow's (``--configfile``, ``--config`` and all): the Snakefile puts
it, as JSON, in ``$STICKSLIP_WORKFLOW_CONFIG`` (:func:`config_for_jobs`), which every job
inherits.  To rerun a job by hand, copy its command from ``snakemake -p`` and give the
config file: ``--configfile config/config.yaml``.
"""

from __future__ import annotations

import json
import os
import sys

CONFIG_VAR = "STICKSLIP_WORKFLOW_CONFIG"


def config_for_jobs(config):
    """The workflow's ``config``, as the JSON its jobs read from ``$STICKSLIP_WORKFLOW_CONFIG``.

    Raises
    ------
    ValueError
        If the config does not survive JSON unchanged (a key that is not a string, a
        value that is not a number, string, boolean, null, list or mapping), so that no
        job would compute with another config than the workflow's.
    """
    why = ("the config holds values JSON cannot carry unchanged to the jobs (keys must be "
           "strings; values numbers, strings, booleans, null, lists or mappings)")
    try:
        text = json.dumps(config, sort_keys=True)
    except (TypeError, ValueError) as exc:  # a date, a set, a float key's NaN, ...
        raise ValueError(f"{why}: {exc}") from exc
    if json.loads(text) != config:
        raise ValueError(why)
    return text


def path_with_python(python, path=None):
    """``path`` (a ``$PATH``; by default this process's) with the folder of the
    interpreter ``python`` first, once.

    The rules' commands say ``python``: this makes it the interpreter running Snakemake
    (a conda environment's activation, for rules run in one, puts its own first).

    Raises
    ------
    ValueError
        If that folder has no ``python`` (an interpreter outside a virtual or conda
        environment, installed as ``python3`` only).
    """
    folder = os.path.dirname(os.path.abspath(python))
    if not os.access(os.path.join(folder, "python"), os.X_OK):
        raise ValueError(f"{folder} has no 'python' for the workflow's jobs: run Snakemake "
                         "from a virtual or conda environment (make paper makes one)")
    if path is None:
        path = os.environ.get("PATH", "")
    rest = [p for p in path.split(os.pathsep) if p and p != folder]
    return os.pathsep.join([folder, *rest])


def set_job_environment(config, python):
    """Set what the workflow's jobs inherit: its ``config`` (``$STICKSLIP_WORKFLOW_CONFIG``,
    :func:`config_for_jobs`) and, first on ``$PATH``, the folder of ``python``
    (:func:`path_with_python`).  Called by the Snakefile as it is parsed.

    Raises
    ------
    ValueError
        As :func:`config_for_jobs` and :func:`path_with_python` do; nothing is set then.
    """
    text, path = config_for_jobs(config), path_with_python(python)
    os.environ[CONFIG_VAR] = text
    os.environ["PATH"] = path


def _job_config(configfile):
    """The config the job computes with: ``--configfile``, else the workflow's."""
    if configfile:
        import yaml

        with open(configfile) as fh:
            return yaml.safe_load(fh) or {}
    text = os.environ.get(CONFIG_VAR)
    if text is None:
        raise SystemExit(f"stickslip.workflow.job: ${CONFIG_VAR} is not set (the Snakefile "
                         "sets it for its jobs); to run a job by hand, give --configfile")
    return json.loads(text)


def _parser():
    import argparse

    p = argparse.ArgumentParser(prog="python -m stickslip.workflow.job",
                                description="Run one job of the stickslip workflow.")
    p.add_argument("rule", choices=sorted(BODIES))
    p.add_argument("--log", required=True, help="the job's log file")
    p.add_argument("--output", nargs="+", required=True, help="the job's output file(s)")
    p.add_argument("--input", nargs="*", default=[], help="the job's input file(s)")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--scene")
    p.add_argument("--part", default="main")
    p.add_argument("--idx", type=int, help="the chunk's index (sweep_chunk)")
    p.add_argument("--figure")
    p.add_argument("--configfile", help="run by hand: the config, instead of the workflow's")
    return p


# ---------------------------------------------------------------------------
# one body per rule: ``body(job, log)``; ``job`` holds the parsed command and the config
# ---------------------------------------------------------------------------

def _warm_numba_cache(job, log):
    from stickslip.kernel_warmup import warm_kernels
    from stickslip.workflow import pipeline

    # the extended model's, the baselines' and the records' kernels only where a scene
    # runs them (each kind declares which, SceneKind.kernels)
    families = pipeline.plan(job.config).kernel_families()
    seconds = warm_kernels(extended="extended" in families, baselines="baselines" in families,
                           records="records" in families, pwl="pwl" in families)
    log.info("numba kernels ready in %.1fs", seconds)


def _scene_dataset(job, log):
    from stickslip.model import io
    from stickslip.workflow import pipeline

    ds = pipeline.compute_dataset(job.config, job.scene, job.part, log=log.info)
    io.write_netcdf(ds, job.output[0])
    log.info("wrote %s", job.output[0])


def _sweep_chunk(job, log):
    from stickslip.model import io
    from stickslip.workflow import pipeline

    ds = pipeline.compute_chunk(job.config, job.scene, job.idx, part=job.part,
                                threads=job.threads, log=log.info)
    io.write_netcdf(ds, job.output[0])
    log.info("wrote %s", job.output[0])


def _reduce_sweep(job, log):
    from stickslip.model import io
    from stickslip.workflow import pipeline
    from stickslip.workflow.support import sized_dask

    cfg = sized_dask(job.config, job.threads, log)  # never more dask workers than threads
    ds = pipeline.reduce_chunks(cfg, job.scene, job.input, part=job.part, log=log.info)
    io.write_netcdf(ds, job.output[0])
    log.info("reduced %d chunks into %s", len(job.input), job.output[0])


def _plot_figure(job, log):
    from pathlib import Path

    from stickslip.workflow import pipeline

    stem = Path(job.output[0]).with_suffix("")
    pipeline.plot_figure(job.config, job.figure, job.input, stem)
    log.info("wrote %s", ", ".join(job.output))


def _scene_tables(job, log):
    from stickslip.workflow import pipeline

    pipeline.write_tables(job.config, job.scene, job.input, job.output[0], log=log.info)
    log.info("wrote %s", job.output[0])


def _archive(job, log):
    from stickslip.workflow.archive import make_archive

    out = make_archive(job.config, None, job.output[0], environment_file="environment.yml")
    log.info("wrote %s", out)


BODIES = {"warm_numba_cache": _warm_numba_cache, "scene_dataset": _scene_dataset,
          "sweep_chunk": _sweep_chunk, "reduce_sweep": _reduce_sweep,
          "plot_figure": _plot_figure, "scene_tables": _scene_tables, "archive": _archive}
NEEDS = {"scene_dataset": ("scene",), "sweep_chunk": ("scene", "idx"),
         "reduce_sweep": ("scene",), "plot_figure": ("figure",), "scene_tables": ("scene",)}


def run_job_command():
    """Run the job this process's command line (``sys.argv``) names (see the module's
    docstring).

    Hands it to the job server first where one runs (this process then only waits for
    its exit status; the server's fork runs this with the same ``sys.argv``); parses the
    command after that, so a fork parses it too.

    Raises
    ------
    SystemExit
        Status 2 for a bad command line (argparse's message), 1 for a failed job (its
        traceback is in its log), 0 once it succeeded.
    """
    from types import SimpleNamespace

    from stickslip.workflow import support

    support.delegate_to_server()  # returns only where this process runs the job itself
    parser = _parser()
    args = parser.parse_args(sys.argv[1:])
    missing = [f"--{k}" for k in NEEDS.get(args.rule, ()) if getattr(args, k) is None]
    if missing:
        parser.error(f"{args.rule} needs {', '.join(missing)}")
    job = SimpleNamespace(**vars(args), config=_job_config(args.configfile))
    job.log = [args.log]
    support.run(job, lambda log: BODIES[args.rule](job, log))


if __name__ == "__main__":
    run_job_command()
