"""Compile (or load from cache) every numba kernel once, before the parallel jobs."""
from stickslip.workflow.support import run


def body(log):
    import time

    from stickslip import classify_batch, simulate

    t0 = time.time()
    simulate(10.0, 0.6, 1 / 3, 50.0, dt=1.0, strobe_phase=0.0,
             outputs=("events", "dense", "strobe", "slide_ends"))
    classify_batch([10.0, 10.0], [0.6, 0.09], 1 / 3, n_transient=2, n_record=16, threads=1)
    from stickslip.scenes import bifurcation_chunk

    bifurcation_chunk("Omega", [0.6, 0.3], {"a": 10.0, "eta": 1 / 3}, n_transient=2,
                      n_record=2, threads=1)
    extended = {"den_hartog_viscous", "spring_support", "spring_support_bifurcation"}
    if extended & {s.get("kind") for s in snakemake.config["scenes"].values()}:  # noqa: F821
        # the extended model's kernels, compiled only when a scene asks for them
        simulate(10.0, 0.6, 1 / 3, 50.0, zeta=0.1, a_A=1.0, Omega_A=0.7, dt=1.0)
        classify_batch([10.0], [0.6], 1 / 3, zeta=0.1, n_transient=2, n_record=16, threads=1)
    log.info("numba kernels ready in %.1fs", time.time() - t0)


run(snakemake, body)  # noqa: F821
