# stickslip: regenerate every figure of Barsotti, Bennati & Migliaccio (2024) and the
# comparison of simulations with the analytic maps.  `make paper` runs this file.
from snakemake.utils import min_version, validate

min_version("9.0")


# The default config, unless one is given with --configfile (then only that one is
# used: its scenes replace the defaults instead of being merged into them).
if not config:

    configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/warmup.smk"
include: "workflow/rules/analytic.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/history.smk"
include: "workflow/rules/compare.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/study.smk"
include: "workflow/rules/archive.smk"


rule all:
    default_target: True
    input:
        all_targets(),
