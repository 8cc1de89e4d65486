"""Workflow-facing code: the registry of scene kinds, the pipeline steps, archives.

* :mod:`.registry` -- every scene kind, its settings and defaults, the config schema;
* :mod:`.pipeline` -- what the Snakemake rules do (compute, reduce, plot, tables);
* :mod:`.sweeps` -- the general parameter sweep;
* :mod:`.archive` -- archives, ``verify`` and figures from an archive;
* :mod:`.support` -- logging and threads for the workflow scripts.
"""

from stickslip.model.extras import check_installed, require

# the workflow extra (pip install 'stickslip[workflow]'): a clear message, not a
# ModuleNotFoundError from deep inside, when it is missing
require("workflow", "yaml", what="stickslip.workflow")
check_installed("workflow", "dask", what="stickslip.workflow")  # imported where it is used
