"""Speed against accuracy for a shear building on a sliding base: OpenSees against the exact engine.

What a user runs today for a building on friction isolators is OpenSees: storeys as
``zeroLength`` springs with dashpots, the slider regularised by an elastic pre-slide
(``ElasticPP``, initial stiffness ``mu M_tot g / delta``), Newmark average acceleration
with Newton.  Its answer converges to the exact one as the pre-slide ``delta`` and the
step shrink.  :func:`building_trade_study` runs it over a grid of pre-slides x steps per
record sample and measures, against the exact :func:`stickslip.building_response` of the
same building, the relative error of the peak base displacement and of the peak drift
(the worst storey), the error of the residual base displacement, and the CPU time of
both (``time.process_time``: a loaded machine inflates wall times, not these).
:func:`opensees_building_peaks` is the OpenSees model (also
``benchmarks/bench_building_opensees.py``'s: one copy).

The two models are the same building: floor masses and storey stiffnesses, a base slab
(as heavy as the first floor), Coulomb friction ``mu`` on the whole weight with static =
kinetic (OpenSees's slider has one coefficient), no restoring spring and no base
dashpot, and storey dashpots ``c_i = beta k_i`` (stiffness-proportional), which is the
fixed-base modal damping with ratios ``zeta_r = beta omega_r / 2``
(:func:`storey_dashpot_damping`).  The ground acceleration is linear between samples in
both and zero for ``extra_time`` seconds after the record in OpenSees (the exact run goes
on until every contact sticks for good).
"""

from __future__ import annotations

import math
import os
import tempfile

import numpy as np

from stickslip.model.params import ParameterError

from .isolator_trade import _check_grid
from .trade_study import _timed

__all__ = ["building_trade_study", "opensees_building_peaks", "storey_dashpot_damping",
           "cheapest_within", "REPORT_MASSES", "REPORT_STIFFNESSES", "REPORT_ZETA_1",
           "REPORT_MU", "DEFAULT_PRE_SLIDES", "DEFAULT_STEPS_PER_SAMPLE"]

#: the 3-storey building of benchmarks/REPORT-building-opensees.md: floor masses (kg),
#: storey stiffnesses (N/m), the first mode's damping ratio and the base's friction
REPORT_MASSES = (2.0e5, 2.0e5, 2.0e5)
REPORT_STIFFNESSES = (2.6e8, 2.2e8, 1.6e8)
REPORT_ZETA_1 = 0.02
REPORT_MU = 0.06
#: OpenSees's elastic pre-slide of the slider (m) and its steps per record sample
DEFAULT_PRE_SLIDES = (1e-5, 1e-6, 1e-7, 1e-8)
DEFAULT_STEPS_PER_SAMPLE = (4, 16, 64)
#: standard gravity (m s-2), the package's
G = 9.80665
#: OpenSees's convergence test (NormDispIncr, m), its iterations and its step halvings
_TOL, _MAX_ITER, _MAX_HALVINGS = 1e-12, 50, 10


def storey_dashpot_damping(masses, stiffnesses, zeta_1):
    """The storey dashpots ``c_i = beta k_i`` with fundamental damping ratio ``zeta_1``.

    ``C = beta K`` of the fixed-base building is classical: its modal ratios are
    ``zeta_r = beta omega_r / 2``, so ``beta = 2 zeta_1 / omega_1``.

    Parameters
    ----------
    masses, stiffnesses : sequence of float
        Floor masses (kg) and storey stiffnesses (N/m), storey 0 the first above the base.
    zeta_1 : float
        Damping ratio of the fundamental fixed-base mode, in [0, 1).

    Returns
    -------
    beta : float
        Seconds: storey ``i``'s dashpot is ``beta * stiffnesses[i]``.
    zeta : numpy.ndarray
        The modal ratios ``beta omega_r / 2`` (ascending frequency), for
        :class:`stickslip.Building`'s ``damping``.

    Raises
    ------
    ParameterError
        Bad masses or stiffnesses (as :class:`stickslip.Building`), ``zeta_1`` outside
        [0, 1), or a higher mode's ratio reaching 1.
    """
    from stickslip.model.building import Building

    z1 = float(zeta_1) if not isinstance(zeta_1, bool) else math.nan
    if not 0.0 <= z1 < 1.0:
        raise ParameterError(f"zeta_1 must be in [0, 1), got {zeta_1!r}")
    om = np.asarray(Building(list(masses), list(stiffnesses), mu=REPORT_MU)
                    .fixed_base_frequencies, dtype=np.float64)
    beta = 2.0 * z1 / om[0]
    zeta = beta * om / 2.0
    if zeta[-1] >= 1.0:
        raise ParameterError(f"zeta_1 must give every mode a ratio below 1 (beta omega_r / 2; "
                             f"the highest is {zeta[-1]:.3g}), got {zeta_1!r}")
    return float(beta), zeta


def opensees_building_peaks(ops, masses, stiffnesses, beta, mu, acc, dt_rec, steps_per_sample,
                            pre_slide, log_path, base_mass=None):
    """One OpenSees run of the shear building on a regularised flat slider.

    ``-ndm 1 -ndf 1``; node 1 the fixed ground, node 2 the base slab, nodes 3... the
    floors.  The slider is a ``zeroLength`` with ``ElasticPP`` (yield force ``mu M_tot g``,
    yield displacement ``pre_slide``), each storey a ``zeroLength`` with ``Elastic k_i``
    beside ``Viscous beta k_i``; ``UniformExcitation`` by a ``Path`` series (linear between
    samples); Newmark average acceleration, ``NormDispIncr`` 1e-12 m, Newton, a failed step
    retried with ModifiedNewton, KrylovNewton, then halved (at most 10 times).  Peaks are
    the largest values over the analysis steps of a ``Node`` recorder, as a user reads them.

    Parameters
    ----------
    ops : module
        ``openseespy.opensees`` (:func:`stickslip.records.opensees.import_opensees`).
    masses, stiffnesses : sequence of float
        Floor masses (kg) and storey stiffnesses (N/m).
    beta : float
        Storey dashpots ``beta k_i`` (s).
    mu : float
        Friction coefficient of the slider on the whole weight.
    acc : numpy.ndarray
        Ground acceleration samples (m s-2), ``dt_rec`` apart, trailing zeros included.
    dt_rec : float
        Sample interval (s).
    steps_per_sample : int
        Analysis steps per sample (``dt = dt_rec / steps_per_sample``).
    pre_slide : float
        The slider's elastic displacement before it slides (m).
    log_path : str
        OpenSees's log file (appended to).
    base_mass : float, optional
        Mass of the base slab (kg; default: the first floor's).

    Returns
    -------
    dict
        ``peak_base_displacement`` (m), ``peak_drift`` (storeys, m),
        ``residual_base_displacement`` (m, signed, at the run's end), ``wall_seconds``,
        ``cpu_seconds`` (the transient analysis), ``failed_steps`` (steps Newton failed on).

    Raises
    ------
    stickslip.records.opensees.OpenSeesError
        A step failed after every fallback.
    """
    from stickslip.records.opensees import _timed_analysis, _transient_analysis

    m_b = float(masses[0] if base_mass is None else base_mass)
    n = len(masses)
    fy = mu * (m_b + float(sum(masses))) * G
    ki = fy / pre_slide
    ops.wipe()
    ops.logFile(log_path, "-append", "-noEcho")
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    for i in range(n + 2):
        ops.node(i + 1, 0.0)
    ops.fix(1, 1)
    for i, m in enumerate([m_b, *masses]):
        ops.mass(i + 2, float(m))
    ops.uniaxialMaterial("ElasticPP", 1, ki, fy / ki)  # the regularised slider
    ops.element("zeroLength", 1, 1, 2, "-mat", 1, "-dir", 1)
    for j, k in enumerate(stiffnesses):
        ops.uniaxialMaterial("Elastic", 10 + j, float(k))
        ops.uniaxialMaterial("Viscous", 1000 + j, beta * float(k), 1.0)
        ops.element("zeroLength", 2 + j, 2 + j, 3 + j, "-mat", 10 + j, 1000 + j,
                    "-dir", 1, 1)
    _transient_analysis(ops, dt_rec, acc, _TOL, _MAX_ITER)
    rec_dir = tempfile.mkdtemp(prefix="stickslip-building-opensees-")
    out = os.path.join(rec_dir, "disp.txt")
    ops.recorder("Node", "-file", out, "-precision", 17, "-node", *range(2, n + 3), "-dof", 1,
                 "disp")
    dt = dt_rec / steps_per_sample
    n_steps = (acc.size - 1) * steps_per_sample
    try:
        failed, _, wall, cpu = _timed_analysis(ops, n_steps, dt, _MAX_HALVINGS,
                                               f"{steps_per_sample} steps per sample, "
                                               f"pre-slide {pre_slide:g} m", log_path)
        residual = ops.nodeDisp(2, 1)
        ops.wipe()  # closes the recorder
        u = np.loadtxt(out, ndmin=2)
    finally:
        ops.wipe()
        if os.path.exists(out):
            os.remove(out)
        os.rmdir(rec_dir)
    drift = np.diff(u, axis=1)
    return {"peak_base_displacement": float(np.max(np.abs(u[:, 0]))),
            "peak_drift": np.max(np.abs(drift), axis=0), "residual_base_displacement":
            float(residual), "wall_seconds": wall, "cpu_seconds": cpu,
            "failed_steps": int(failed)}


def _check_inputs(masses, stiffnesses, mu, extra_time, repeats, duration, record):
    if not (isinstance(mu, (int, float, np.floating)) and not isinstance(mu, bool)
            and math.isfinite(mu) and mu > 0):
        raise ParameterError(f"mu must be a finite number > 0, got {mu!r}")
    for name, v, low in (("extra_time", extra_time, 0.0), ("duration", duration, None)):
        if v is None and name == "duration":
            continue
        ok = isinstance(v, (int, float, np.floating)) and not isinstance(v, bool) \
            and math.isfinite(v) and (v >= low if low is not None else v > 0)
        if not ok:
            rng = ">= 0" if low is not None else "> 0 (or None: the whole record)"
            raise ParameterError(f"{name} must be a finite number {rng} (s), got {v!r}")
    if not isinstance(repeats, (int, np.integer)) or isinstance(repeats, bool) \
            or not 1 <= repeats <= 100:
        raise ParameterError(f"repeats must be an integer in [1, 100], got {repeats!r}")
    if duration is not None and duration < 2 * record.dt:
        raise ParameterError(f"duration must be at least two samples ({2 * record.dt:g} s), "
                             f"got {duration!r}")


def _truncated(record, duration):
    """The record's first ``duration`` seconds (itself when ``None``)."""
    from stickslip.records.io import Record

    if duration is None:
        return record
    n = min(record.acceleration.size, int(math.floor(duration / record.dt + 1e-9)) + 1)
    if n == record.acceleration.size:
        return record
    return Record(f"{record.name}[0, {(n - 1) * record.dt:g} s]", record.dt,
                  np.array(record.acceleration[:n]), source=record.source,
                  source_units=record.source_units)


def building_trade_study(record, *, masses=REPORT_MASSES, stiffnesses=REPORT_STIFFNESSES,
                         zeta_1=REPORT_ZETA_1, mu=REPORT_MU, pre_slides=DEFAULT_PRE_SLIDES,
                         steps_per_sample=DEFAULT_STEPS_PER_SAMPLE, extra_time=10.0,
                         duration=None, repeats=3, opensees=True, log=None):
    """Error against CPU time of OpenSees and of the exact engine for a building on a slider.

    Parameters
    ----------
    record : Record or str
        The ground motion (a :class:`stickslip.Record`, a file or a named record).
    masses, stiffnesses : sequence of float
        Floor masses (kg) and storey stiffnesses (N/m); default the 3-storey building of
        ``benchmarks/REPORT-building-opensees.md``.
    zeta_1 : float
        Fundamental damping ratio of the storey dashpots ``beta k_i``
        (:func:`storey_dashpot_damping`).
    mu : float
        Friction coefficient of the flat slider (static = kinetic).
    pre_slides : sequence of float
        OpenSees's elastic pre-slide of the slider (m), each > 0.
    steps_per_sample : sequence of int
        OpenSees analysis steps per record sample, each >= 1.
    extra_time : float
        Seconds of zero ground motion after the record in OpenSees (>= 0).
    duration : float, optional
        Use only the record's first ``duration`` seconds (the tests' quick settings).
    repeats : int
        Timing repeats of the exact run (median); each OpenSees run is timed once.
    opensees : bool
        Run OpenSees (False: the exact engine only, every OpenSees run marked not run,
        ``ok = 0`` and ``failed_steps = -1``; for a machine without openseespy).
    log : callable, optional
        Called with one line per run.

    Returns
    -------
    xarray.Dataset
        CF.  Along ``(pre_slide, steps_per_sample)``: ``base_rel_error`` and
        ``drift_rel_error`` (signed, the worst storey's), ``residual_error`` (m),
        ``cpu_seconds``, ``wall_seconds``, ``failed_steps``, ``ok`` and the OpenSees peaks;
        scalars: the exact engine's peaks (``exact_peak_base_displacement``,
        ``exact_peak_drift(storey)``, ``exact_residual_base_displacement``),
        ``exact_n_stick_starts`` and ``engine_cpu_seconds`` (median of ``repeats``).

    Raises
    ------
    ParameterError
        A grid value, the building, ``mu``, ``extra_time``, ``duration`` or ``repeats``
        out of range (one line naming it).
    ImportError
        ``opensees`` and openseespy is missing (the ``[peers]`` extra and Debian's
        libblas3 liblapack3).
    """
    from stickslip.model.building import Building
    from stickslip.records.building_response import building_response
    from stickslip.records.opensees import OpenSeesError, import_opensees
    from stickslip.records.response import as_record

    deltas = _check_grid("pre_slides", pre_slides, 0.0, False)
    if any(d <= 0 for d in deltas):
        raise ParameterError(f"pre_slides must be a non-empty list of numbers > 0 (m), got "
                             f"{pre_slides!r}")
    subs = _check_grid("steps_per_sample", steps_per_sample, 1, True)
    rec = as_record(record)
    _check_inputs(masses, stiffnesses, mu, extra_time, repeats, duration, rec)
    rec = _truncated(rec, duration)
    beta, zeta = storey_dashpot_damping(masses, stiffnesses, zeta_1)
    building = Building(list(masses), list(stiffnesses), damping=list(zeta), mu=float(mu))
    ops = import_opensees() if opensees else None  # before any timing: one clear error
    say = log or (lambda msg: None)

    def exact():
        return building_response(rec, building)

    ds_exact = exact()  # untimed: loads (or compiles) the kernels
    _, engine_cpu = _timed(exact, repeats)
    pb = float(ds_exact.peak_base_displacement)
    pd = np.asarray(ds_exact.peak_drift.values, dtype=np.float64)
    rb = float(ds_exact.residual_base_displacement)
    say(f"exact engine: peak base displacement {pb:.12g} m, worst drift {pd.max():.12g} m, "
        f"{int(ds_exact.n_stick_starts)} stick starts, {1e3 * engine_cpu:.3f} ms CPU "
        f"(median of {repeats})")
    n_extra = int(math.ceil(extra_time / rec.dt - 1e-9))
    acc = np.concatenate((np.asarray(rec.acceleration, dtype=np.float64),
                          np.zeros(n_extra + 1)))
    shape = (len(deltas), len(subs))
    nan = np.full(shape, np.nan)
    out = {k: nan.copy() for k in ("base_rel_error", "drift_rel_error", "residual_error",
                                   "cpu_seconds", "wall_seconds", "opensees_peak_base",
                                   "opensees_residual")}
    peak_drift = np.full((*shape, pd.size), np.nan)
    failed = np.full(shape, -1, dtype=np.int64)
    ok = np.zeros(shape, dtype=np.int8)
    log_path = tempfile.mkstemp(prefix="stickslip-building-opensees-", suffix=".log")[1]
    try:
        for i, delta in enumerate(deltas if opensees else ()):
            for j, nsub in enumerate(subs):
                try:
                    r = opensees_building_peaks(ops, masses, stiffnesses, beta, float(mu), acc,
                                                rec.dt, nsub, delta, log_path)
                except OpenSeesError as exc:  # kept as a failed run
                    say(f"opensees pre-slide {delta:.0e} m, {nsub} steps per sample: "
                        f"failed ({exc})")
                    continue
                ed = (r["peak_drift"] - pd) / pd
                out["base_rel_error"][i, j] = (r["peak_base_displacement"] - pb) / pb
                out["drift_rel_error"][i, j] = ed[int(np.argmax(np.abs(ed)))]
                out["residual_error"][i, j] = r["residual_base_displacement"] - rb
                out["cpu_seconds"][i, j] = r["cpu_seconds"]
                out["wall_seconds"][i, j] = r["wall_seconds"]
                out["opensees_peak_base"][i, j] = r["peak_base_displacement"]
                out["opensees_residual"][i, j] = r["residual_base_displacement"]
                peak_drift[i, j] = r["peak_drift"]
                failed[i, j] = r["failed_steps"]
                ok[i, j] = 1
                say(f"opensees pre-slide {delta:.0e} m, {nsub} steps per sample: base "
                    f"{out['base_rel_error'][i, j]:+.2e}, drift "
                    f"{out['drift_rel_error'][i, j]:+.2e}, {r['cpu_seconds']:.3g} s CPU, "
                    f"{r['failed_steps']} failed steps")
    finally:
        if os.path.exists(log_path):
            os.remove(log_path)
    return _dataset(out, peak_drift, failed, ok, deltas, subs, rec, ds_exact, engine_cpu,
                    {"masses": list(map(float, masses)),
                     "stiffnesses": list(map(float, stiffnesses)), "zeta_1": float(zeta_1),
                     "beta": beta, "mu": float(mu), "extra_time": float(extra_time),
                     "opensees_run": int(bool(opensees))})


def _dataset(out, peak_drift, failed, ok, deltas, subs, rec, ds_exact, engine_cpu, attrs):
    """The study as a CF Dataset (see :func:`building_trade_study`)."""
    import xarray as xr

    grid = ("pre_slide", "steps_per_sample")
    n = peak_drift.shape[-1]

    def var(dims, values, long_name, units, **extra):
        return (dims, values, {"long_name": long_name, "units": units, **extra})

    data = {
        "base_rel_error": var(grid, out["base_rel_error"], "relative error of OpenSees's "
                              "peak base displacement (signed)", "1"),
        "drift_rel_error": var(grid, out["drift_rel_error"], "relative error of OpenSees's "
                               "peak drift, the worst storey's (signed)", "1"),
        "residual_error": var(grid, out["residual_error"], "error of OpenSees's residual "
                              "base displacement", "m"),
        "cpu_seconds": var(grid, out["cpu_seconds"], "CPU time of OpenSees's transient "
                           "analysis", "s"),
        "wall_seconds": var(grid, out["wall_seconds"], "wall time of OpenSees's transient "
                            "analysis", "s"),
        "failed_steps": var(grid, failed, "steps Newton failed on (solved by a fallback; "
                            "-1: the run failed)", "1"),
        "ok": (grid, ok, {"long_name": "OpenSees run finished",
                          "flag_values": np.array([0, 1], np.int8),
                          "flag_meanings": "failed finished"}),
        "opensees_peak_base_displacement": var(grid, out["opensees_peak_base"],
                                               "OpenSees's peak base displacement", "m"),
        "opensees_residual_base_displacement": var(grid, out["opensees_residual"],
                                                   "OpenSees's base displacement at its "
                                                   "run's end (signed)", "m"),
        "opensees_peak_drift": var((*grid, "storey"), peak_drift,
                                   "OpenSees's peak drift of each storey", "m"),
        "exact_peak_base_displacement": var((), float(ds_exact.peak_base_displacement),
                                            "exact peak base displacement "
                                            "(stickslip.building_response)", "m"),
        "exact_peak_drift": var(("storey",), np.asarray(ds_exact.peak_drift.values,
                                                        dtype=np.float64),
                                "exact peak drift of each storey", "m"),
        "exact_residual_base_displacement": var((), float(ds_exact.residual_base_displacement),
                                                "exact base displacement at rest for good "
                                                "(signed)", "m"),
        "exact_n_stick_starts": var((), int(ds_exact.n_stick_starts),
                                    "stick starts of the base (exact)", "1"),
        "engine_cpu_seconds": var((), float(engine_cpu), "CPU time of one exact "
                                  "stickslip.building_response call (median of repeats)",
                                  "s"),
    }
    coords = {
        "pre_slide": ("pre_slide", np.asarray(deltas, dtype=np.float64),
                      {"long_name": "OpenSees's elastic pre-slide of the slider "
                                    "(mu M_tot g / initial stiffness)", "units": "m"}),
        "steps_per_sample": ("steps_per_sample", np.asarray(subs, dtype=np.int64),
                             {"long_name": "OpenSees analysis steps per record sample",
                              "units": "1"}),
        "storey": ("storey", np.arange(n, dtype=np.int64),
                   {"long_name": "storey (0: the first above the base)", "units": "1"}),
    }
    ds = xr.Dataset(data, coords=coords)
    ds["analysis_dt"] = (("steps_per_sample",), rec.dt / np.asarray(subs, dtype=np.float64),
                         {"long_name": "OpenSees analysis step", "units": "s"})
    ds.attrs.update({"Conventions": "CF-1.8",
                     "title": f"OpenSees against the exact building response on {rec.name}",
                     "record": rec.name, "record_npts": int(rec.acceleration.size),
                     "record_dt": float(rec.dt),
                     "opensees_model": "zeroLength storeys (Elastic + Viscous beta k), "
                                       "zeroLength ElasticPP slider, Newmark average "
                                       "acceleration, Newton with fallbacks",
                     **{k: (v if not isinstance(v, list) else np.asarray(v))
                        for k, v in attrs.items()}})
    return ds


def cheapest_within(ds, target=1e-4):
    """The cheapest OpenSees run within ``target`` on both peaks, against the engine.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`building_trade_study`'s.
    target : float
        Relative error bound on the peak base displacement and on the worst peak drift
        (> 0).

    Returns
    -------
    dict or None
        ``pre_slide``, ``steps_per_sample``, ``analysis_dt``, ``base_rel_error``,
        ``drift_rel_error``, ``cpu_seconds``, ``failed_steps``, ``engine_cpu_seconds`` and
        ``cost_ratio`` (OpenSees CPU over the engine's); None when no run is within
        ``target``.

    Raises
    ------
    ParameterError
        ``target`` not a finite number > 0.
    """
    if isinstance(target, bool) or not (isinstance(target, (int, float, np.floating))
                                        and math.isfinite(target) and target > 0):
        raise ParameterError(f"target must be a finite number > 0, got {target!r}")
    eb = np.abs(ds["base_rel_error"].values)
    ed = np.abs(ds["drift_rel_error"].values)
    cpu = ds["cpu_seconds"].values
    good = (ds["ok"].values == 1) & (eb <= target) & (ed <= target)
    if not good.any():
        return None
    flat = np.flatnonzero(good.ravel())
    k = flat[int(np.argmin(cpu.ravel()[flat]))]
    i, j = np.unravel_index(k, good.shape)
    engine = float(ds["engine_cpu_seconds"])
    return {"pre_slide": float(ds["pre_slide"].values[i]),
            "steps_per_sample": int(ds["steps_per_sample"].values[j]),
            "analysis_dt": float(ds["analysis_dt"].values[j]),
            "base_rel_error": float(ds["base_rel_error"].values[i, j]),
            "drift_rel_error": float(ds["drift_rel_error"].values[i, j]),
            "cpu_seconds": float(cpu[i, j]),
            "failed_steps": int(ds["failed_steps"].values[i, j]),
            "engine_cpu_seconds": engine, "cost_ratio": float(cpu[i, j]) / engine}
