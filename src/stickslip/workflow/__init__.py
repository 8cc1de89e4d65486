"""Workflow-facing code: the registry of scene kinds, the pipeline steps, archives.

* :mod:`.registry` -- every scene kind, its settings and defaults, the config schema;
* :mod:`.pipeline` -- what the Snakemake rules do (compute, reduce, plot, tables);
* :mod:`.sweeps` -- the general parameter sweep;
* :mod:`.archive` -- archives, ``verify`` and figures from an archive;
* :mod:`.job` -- the jobs' command, ``python -m stickslip.workflow.job RULE ...``;
* :mod:`.support` -- the jobs' log and threads, and the job server.
"""

from stickslip.model.extras import check_installed

# the workflow extra (pip install 'stickslip[workflow]'): a clear message, not a
# ModuleNotFoundError from deep inside, when it is missing; found, not imported (each
# is imported where it is used: a job's own process, which only hands the job to the
# job server, imports neither)
check_installed("workflow", "yaml", "dask", what="stickslip.workflow")
