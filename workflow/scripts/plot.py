"""Adapter: a scene's NetCDF file(s) -> one of its figures (PNG and PDF)."""
from stickslip.workflow.support import run


def body(log):
    from pathlib import Path

    from stickslip.workflow import pipeline

    sm = snakemake  # noqa: F821
    stem = Path(sm.output[0]).with_suffix("")
    pipeline.plot_figure(sm.config, sm.wildcards.figure, list(sm.input), stem)
    log.info("wrote %s", ", ".join(sm.output))


run(snakemake, body)  # noqa: F821
