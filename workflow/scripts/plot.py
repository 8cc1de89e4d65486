"""Adapter: a scene's NetCDF -> its figure (PNG and PDF)."""
from pathlib import Path

from stickslip import pipeline
from stickslip.workflow_support import run


def body(log):
    sm = snakemake  # noqa: F821
    stem = Path(sm.output.png).with_suffix("")
    pipeline.plot_scene(sm.config, sm.wildcards.scene, list(sm.input), stem)
    log.info("wrote %s.png and .pdf", stem)


run(snakemake, body)  # noqa: F821
