# stickslip: regenerate every figure of Barsotti, Bennati & Migliaccio (2024), the
# comparison of simulations with the analytic maps, and any study of your own.
# `make paper` runs this file; `make study CONFIG=...` runs it on another config.
from snakemake.utils import min_version

min_version("9.0")


# The default config, unless one is given with --configfile (then only that one is
# used: its scenes replace the defaults instead of being merged into them).  It is
# validated against the registry of scene kinds (stickslip.workflow.registry) in
# common.smk, before any job runs; parsing never writes, moves or deletes a file.
if not config:

    configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/warmup.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/archive.smk"


rule all:
    default_target: True
    input:
        all_targets(),
