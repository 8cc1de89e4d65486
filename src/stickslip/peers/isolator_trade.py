"""Speed against accuracy on a recorded earthquake: the exact isolator against OpenSees.

The peer earthquake engineers use (:func:`stickslip.records.opensees.opensees_isolator_response`:
zeroLength + ElasticPP, Newmark average acceleration, Newton with fallbacks) regularises the
friction law with an initial stiffness ``k_i`` and converges as ``k_i`` grows and the step
shrinks.  :func:`isolator_trade_study` runs it over a grid of ``k_i / k`` and steps per
record sample and measures, against the exact response of the same problem, the relative
error of the peak displacement, the error of the residual displacement, and the CPU time
of both sides (``time.process_time``: a loaded machine inflates wall times, not these).
OpenSees's friction has one coefficient, so the study is at ``mu_static = mu`` (eta = 1).
"""

from __future__ import annotations

import numpy as np

from stickslip.model.params import ParameterError

from .trade_study import _timed

__all__ = ["isolator_trade_study", "DEFAULT_K_INIT_FACTORS", "DEFAULT_STEPS_PER_SAMPLE"]

DEFAULT_K_INIT_FACTORS = (1e4, 1e6, 1e8)
DEFAULT_STEPS_PER_SAMPLE = (1, 4, 16, 64)


def _check_grid(name, values, low, integer):
    vals = list(values)
    if not vals or any(not np.isfinite(v) or v < low or (integer and int(v) != v)
                       for v in vals):
        kind = "integers" if integer else "numbers"
        raise ParameterError(f"{name} must be a non-empty list of {kind} >= {low:g}, "
                             f"got {values!r}")
    return [int(v) for v in vals] if integer else [float(v) for v in vals]


def isolator_trade_study(record, period, mu, *, k_init_factors=DEFAULT_K_INIT_FACTORS,
                         steps_per_sample=DEFAULT_STEPS_PER_SAMPLE, repeats=3, log=None):
    """Error against CPU time of OpenSees and the exact solver on one record.

    Parameters
    ----------
    record : Record
        The ground motion.
    period, mu : float
        Isolation period (s) and friction coefficient (``mu_static = mu``).
    k_init_factors : sequence of float
        OpenSees's initial stiffness over the isolator spring's, each >= 1.
    steps_per_sample : sequence of int
        OpenSees analysis steps per record sample (``dt_analysis = dt / n``), each >= 1.
    repeats : int
        Timing repeats of the exact run (median); each OpenSees run is timed once.
    log : callable, optional
        Called with one line per run.

    Returns
    -------
    xarray.Dataset
        Along ``run``: ``method`` (exact, exact_no_energy, opensees), ``k_init_factor``,
        ``steps_per_sample``, ``cpu_seconds``, ``peak_rel_error``, ``residual_error``
        (m), ``newton_failures``, ``ok``; the exact peak and residual as attributes.

    Raises
    ------
    ParameterError
        A grid value out of range, or bad ``period``/``mu``/``repeats``.
    ImportError
        openseespy is missing (the ``[peers]`` extra and Debian's libblas3 liblapack3).
    """
    import xarray as xr

    from stickslip.records import isolator_response
    from stickslip.records.opensees import import_opensees, opensees_isolator_response

    kfs = _check_grid("k_init_factors", k_init_factors, 1.0, False)
    subs = _check_grid("steps_per_sample", steps_per_sample, 1, True)
    if not isinstance(repeats, (int, np.integer)) or not 1 <= repeats <= 100:
        raise ParameterError(f"repeats must be an integer in [1, 100], got {repeats!r}")
    exact = isolator_response(record, period, mu)  # validates record, period and mu
    import_opensees()  # before any timing: a missing peer is one clear error
    peak = float(exact.peak_displacement)
    residual = float(exact.residual_displacement)
    say = log or (lambda msg: None)
    rows = []
    for method, energy in (("exact", True), ("exact_no_energy", False)):
        run = (lambda e=energy: isolator_response(record, period, mu, energy=e))
        run()  # untimed: loads the kernel
        _, cpu = _timed(run, repeats)
        rows.append((method, np.nan, 0, cpu, 0.0, 0.0, 0, 1))
        say(f"{method}: {1e3 * cpu:.3f} ms CPU (median of {repeats})")
    for kf in kfs:
        for n in subs:
            try:
                r = opensees_isolator_response(record, period, mu, dt_analysis=record.dt / n,
                                               k_init_factor=kf)
            except RuntimeError as exc:  # OpenSees gave up: kept as a failed run
                rows.append(("opensees", kf, n, np.nan, np.nan, np.nan, -1, 0))
                say(f"opensees k_i = {kf:.0e} k, {n} steps per sample: failed ({exc})")
                continue
            pe = (r.peak_displacement - peak) / peak
            re = r.residual_displacement - residual
            rows.append(("opensees", kf, n, r.cpu_time, pe, re, r.n_failed_steps, 1))
            say(f"opensees k_i = {kf:.0e} k, {n} steps per sample: peak {pe:+.2e}, "
                f"residual {re:+.2e} m, {r.cpu_time:.3g} s CPU, {r.n_failed_steps} Newton "
                "failures")
    cols = list(zip(*rows))
    run = np.arange(len(rows))
    flags = {"flag_values": np.array([0, 1], np.int8), "flag_meanings": "failed finished"}
    return xr.Dataset(
        {"cpu_seconds": ("run", np.array(cols[3]), {
            "units": "s", "long_name": "CPU time of the run (exact: median of repeats)"}),
         "peak_rel_error": ("run", np.array(cols[4]), {
             "units": "1", "long_name": "relative error of the peak displacement"}),
         "residual_error": ("run", np.array(cols[5]), {
             "units": "m", "long_name": "error of the residual displacement"}),
         "newton_failures": ("run", np.array(cols[6], np.int64), {
             "units": "1", "long_name": "steps on which Newton failed (solved by a fallback; "
                                        "-1: the run failed)"}),
         "ok": ("run", np.array(cols[7], np.int8), {"long_name": "run finished", **flags})},
        coords={
            "run": ("run", run, {"units": "1", "long_name": "run index"}),
            "method": ("run", np.array(cols[0]), {"long_name": "method"}),
            "k_init_factor": ("run", np.array(cols[1], float), {
                "units": "1", "long_name": "OpenSees initial stiffness over k (NaN: exact)"}),
            "steps_per_sample": ("run", np.array(cols[2], np.int64), {
                "units": "1", "long_name": "OpenSees steps per record sample (0: exact)"})},
        attrs={"Conventions": "CF-1.8", "title": f"exact isolator against OpenSees on "
                                                 f"{record.name}",
               "record": record.name, "record_npts": record.npts, "record_dt": record.dt,
               "period": float(period), "mu": float(mu), "exact_peak_displacement": peak,
               "exact_residual_displacement": residual,
               "opensees_model": "zeroLength + ElasticPP, Newmark average acceleration"})
