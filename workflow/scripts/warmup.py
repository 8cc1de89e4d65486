"""Compile (or load from cache) every numba kernel once, before the parallel jobs."""
from stickslip.workflow.support import run


def body(log):
    from stickslip.warmup import warm_kernels

    # the extended model's and the baseline's kernels only when a scene asks for them
    extended = {"den_hartog_viscous", "spring_support", "spring_support_bifurcation"}
    kinds = {s.get("kind") for s in snakemake.config["scenes"].values()}  # noqa: F821
    records = {"record_response", "isolator_spectrum"}
    seconds = warm_kernels(extended=bool(extended & kinds), baselines="trade_study" in kinds,
                           records=bool(records & kinds))
    log.info("numba kernels ready in %.1fs", seconds)


run(snakemake, body)  # noqa: F821
