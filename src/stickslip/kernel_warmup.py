"""Compile every kernel ahead of time: ``stickslip warmup`` and the workflow's warm-up rule.

It sits above every layer it warms (solver, classifier, scenes, baselines, records) and
below the workflow, whose warm-up job calls it, so that
:mod:`stickslip.kernels.cache`, which every kernel imports, imports none of them.
"""

from __future__ import annotations

import time

from stickslip.kernels.cache import record_compile_time

__all__ = ["warm_kernels"]


def warm_kernels(extended: bool = True, baselines: bool = True, records: bool = False,
                 pwl: bool = False) -> float:
    """Compile (or load from the cache) every kernel the pipeline runs; returns seconds.

    The solver with every output, the classifier, the bifurcation chunks, with
    ``extended`` the extended model (dashpot, moving spring support) and with
    ``baselines`` the trade study's time-stepping baseline.  Called by
    ``stickslip warmup`` and by the workflow's ``warm_numba_cache`` rule (before
    any parallel job, which would otherwise race on the cache).

    Parameters
    ----------
    extended : bool
        Also compile the extended model's kernels (the scenes
        ``den_hartog_viscous``, ``spring_support*`` and ``zeta``/``a_A`` sweeps).
    baselines : bool
        Also compile :func:`stickslip.peers.baselines.moreau_jean` (the ``trade_study``
        scene; the optional peers of ``stickslip[peers]`` are not compiled here).
    records : bool
        Also compile the recorded-ground-motion kernel (:func:`stickslip.isolator_response`,
        both configurations, and the spectrum's batch drivers), on a synthetic record.
    pwl : bool
        Also compile the engine that takes the system as data (the hysteretic spring's
        :func:`stickslip.simulate` with every output, its classification on the
        section of ``(x, v, z)`` with the tangent maps, the hybrid isolator of
        :func:`stickslip.isolator_response` on a synthetic record, and the multi-contact
        kernels of the building scenes: :func:`stickslip.building_response` on a
        2-sample record and a short run under the harmonic base).

    Returns
    -------
    float
        Wall time in seconds.
    """
    t0 = time.perf_counter()
    from stickslip.analysis.classification import classify_batch
    from stickslip.paper.scenes import bifurcation_chunk
    from stickslip.solve.trajectory import simulate

    simulate(10.0, 0.6, 1 / 3, 50.0, dt=1.0, strobe_phase=0.0,
             outputs=("events", "dense", "strobe", "slide_ends"))
    classify_batch([10.0, 10.0], [0.6, 0.09], 1 / 3, n_transient=2, n_record=16, threads=1,
                   progress=False)
    bifurcation_chunk("Omega", [0.6, 0.3], {"a": 10.0, "eta": 1 / 3}, n_transient=2,
                      n_record=2, threads=1)
    if extended:
        simulate(10.0, 0.6, 1 / 3, 50.0, zeta=0.1, a_A=1.0, Omega_A=0.7, dt=1.0)
        classify_batch([10.0], [0.6], 1 / 3, zeta=0.1, n_transient=2, n_record=16, threads=1,
                       progress=False)
    if baselines:
        from stickslip.peers.baselines import moreau_jean

        moreau_jean(10.0, 0.6, 1 / 3, 10.0, h=0.1)
    if records:
        import numpy as np

        from stickslip.records import Record, isolator_response
        from stickslip.records.spectrum import spectrum_points

        rec = Record("warmup", 0.01, 2.0 * np.sin(np.linspace(0.0, 20.0, 400)))
        for configuration in ("isolator", "belt"):
            isolator_response(rec, 2.0, 0.05, zeta=0.05, configuration=configuration, dt=0.1)
        for threads in (1, 2):  # the spectrum's batch: serial and parallel drivers
            spectrum_points([rec], [0, 0], [2.0, 3.0], [0.05, 0.1], threads=threads)
    if pwl:
        import numpy as np

        from stickslip.records import Record, isolator_response

        simulate(10.0, 0.6, 1 / 3, 50.0, alpha=0.1, u_y=1.0, dt=1.0, strobe_phase=0.0,
                 outputs=("events", "dense", "strobe", "slide_ends"))
        # the section of (x, v, z): the tangent maps (kernels/pwl/tangent.py)
        classify_batch([10.0], [0.9], 1 / 3, alpha=0.1, u_y=1.0, n_transient=2, n_record=16,
                       progress=False)
        rec = Record("warmup", 0.01, 2.0 * np.sin(np.linspace(0.0, 20.0, 400)))
        isolator_response(rec, 2.0, 0.05, zeta=0.05, spring="bilinear", alpha=0.1, u_y=0.01,
                          dt=0.1)
        _warm_multi_contact()
    record_compile_time()
    return time.perf_counter() - t0


def _warm_multi_contact():
    """The multi-contact kernels (``kernels/pwl/multi_*.py``): one tiny
    :func:`stickslip.building_response` with time histories (a 2-storey building with a
    friction damper on a 2-sample record) and, where the package has it, a short run of
    the same kind of building under the harmonic base (:mod:`stickslip.solve.building_harmonic`)."""
    import importlib.util

    import numpy as np

    from stickslip.model.building import Building
    from stickslip.records import Record
    from stickslip.records.building_response import building_response

    rec = Record("warmup", 0.01, np.array([0.0, 3.0]))
    b = Building([1.0e5, 1.0e5], [5.0e7, 4.0e7], mu=0.05, base_period=2.0,
                 dampers=[(1, 2.0e4, 3.0e4)])
    building_response(rec, b, dt=0.005)
    if importlib.util.find_spec("stickslip.solve.building_harmonic") is not None:
        from stickslip.solve.building_harmonic import HarmonicBuilding, simulate_building

        hb = HarmonicBuilding(Building([1.0e5], [3.55e7], base_period=2.0, mu=0.05,
                                       mu_static=0.15), a=10.0, Omega=0.6)
        simulate_building(hb, 20.0, dt=1.0, strobe_phase=0.0)
