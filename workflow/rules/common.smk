# The plan of a config: every dataset, chunk, figure and table, from the registry of
# scene kinds.  Pure: nothing here reads, writes or moves result files.
import os
import re
import sys

from stickslip.workflow import job as job_command
from stickslip.workflow import pipeline as wf
from stickslip.workflow.archive import archive_name
from stickslip.workflow.registry import ConfigError, resolve_config


def config_errors(config, first):
    """Every offending scene's first error (and the global settings' first), one each."""
    scenes = config.get("scenes") if isinstance(config, dict) else None
    errors = [str(first)]
    if isinstance(scenes, dict):
        for name, scene in scenes.items():
            try:  # a scene's settings do not depend on the global ones
                resolve_config({"scenes": {name: scene}})
            except ConfigError as exc:
                if str(exc) not in errors:
                    errors.append(str(exc))
    return errors


def plan_or_exit(config):
    """The plan of the config; bad input ends the run with its errors, no traceback."""
    try:
        return wf.plan(config)  # validates; raises ConfigError naming the key
    except ConfigError as exc:
        for line in config_errors(config, exc):
            print(f"ConfigError: {line}", file=sys.stderr)
        sys.exit(2)


PLAN = plan_or_exit(config)
CFG = PLAN.config
RESULTS = CFG["results"]
ARCHIVE_NAME = archive_name(CFG)

# Concurrency hygiene: one numba cache for every job (warmed once before the
# fan-out, see warmup.smk), and no HDF5 file locks, which fail on NFS/Lustre.
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.abspath(CFG["numba_cache_dir"]))
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

# Every rule's job is one command, `python -m stickslip.workflow.job RULE ...`
# (stickslip.workflow.job), which reads this run's config from the environment its
# jobs inherit.  Its `python` is Snakemake's own, as for a `script:` (its folder comes
# first on the jobs' PATH), or the environment's where the rules run in conda.
try:
    job_command.set_job_environment(config, sys.executable)
except ValueError as exc:
    print(f"ConfigError: {exc}", file=sys.stderr)
    sys.exit(2)


def _alternatives(names):
    names = sorted(set(names), key=len, reverse=True)
    return "|".join(re.escape(n) for n in names) if names else "(?!x)x"


SINGLE = {i: d for i, d in PLAN.datasets.items() if not d.chunked}
CHUNKED = {i: d for i, d in PLAN.datasets.items() if d.chunked}
BY_PART = {(d.scene, d.part): i for i, d in CHUNKED.items()}


wildcard_constraints:
    scene=_alternatives(CFG["scenes"]),
    part=_alternatives(d.part for d in CHUNKED.values()),
    idx=r"\d+",
    figure=_alternatives(PLAN.figures),
    single=_alternatives(SINGLE),
    swept=_alternatives(CHUNKED),
    group=_alternatives(d.path.split("/")[1] for d in PLAN.datasets.values()),


def at_results(paths):
    return [f"{RESULTS}/{p}" for p in paths]


def all_targets():
    return at_results(PLAN.targets())


def figure_outputs():
    """The plot rule's outputs: a file per format of ``figure_formats`` (the first one
    shows in the report)."""
    out = {}
    for i, ext in enumerate(CFG["figure_formats"]):
        path = f"{RESULTS}/figures/{{figure}}.{ext}"
        if i == 0:
            path = report(
                path,
                caption="../report/figure.rst",
                category="Figures",
                labels=lambda wc: {"figure": wc.figure},
            )
        out[ext] = path
    return out


def warm_marker(dataset):
    return [f"{RESULTS}/.numba_warm"] if dataset.needs_solver else []


def chunk_dataset(wc):
    return CHUNKED[BY_PART[(wc.scene, wc.part)]]


def scene_dataset_files(scene):
    return at_results(
        PLAN.datasets[i].path for i in PLAN.scene_datasets(scene).values()
    )


# One warm process per local run serves the jobs (stickslip.workflow.support.serve):
# each job's command runs in a fork of it, without ~2 s of imports per job.  The jobs
# compute the same things either way; STICKSLIP_JOB_SERVER=0 turns it off, and
# cluster runs (jobs on other machines) never use it.  `make` starts one before
# Snakemake (support.run_with_server), so it preloads while the DAG is built.
JOB_SERVER = []


onstart:
    from stickslip.workflow.support import server_for_workflow

    server = server_for_workflow(workflow.local_exec)
    if server is not None:
        JOB_SERVER.append(server)


def stop_job_server():
    from stickslip.workflow.support import stop_server

    while JOB_SERVER:
        stop_server(*JOB_SERVER.pop())


onsuccess:
    stop_job_server()


onerror:
    stop_job_server()
