"""The one obvious call: :func:`simulate` a trajectory, asking only for what you need."""

from __future__ import annotations

import contextvars
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from stickslip.kernels import engine as eng
from stickslip.solve.pwl_run import PWL_EVENT_NAMES
from stickslip.model.system import System, as_system
from stickslip.model.params import (
    ParameterError,
    PhysicalSystem,
    validate_finite,
    validate_phase,
    validate_positive,
)

__all__ = [
    "EVENT_KINDS",
    "simulate_extended",
    "EVENT_CODES",
    "RUN_STATUS",
    "EVENT_DTYPE",
    "EventBudgetExceeded",
    "SimulationError",
    "Trajectory",
    "simulate",
]

#: Integer code -> name of an event kind (the ``code`` field of events).
EVENT_KINDS = dict(enumerate(PWL_EVENT_NAMES))
#: Name -> integer code.
EVENT_CODES = {v: k for k, v in EVENT_KINDS.items()}
#: Integer code -> name of a run's outcome.
RUN_STATUS = {
    eng.RUN_OK: "ok",
    eng.RUN_STUCK_FOREVER: "stuck_forever",
    eng.RUN_EVENT_BUDGET: "event_budget_exhausted",
    eng.RUN_ROOT_BUDGET: "root_budget_exhausted",
    eng.RUN_DEGENERATE: "degenerate",
    eng.RUN_BAD_INPUT: "bad_input",
}

#: Events: time, position, velocity (dimensionless), kind name and kind code.
EVENT_DTYPE = np.dtype([("t", "f8"), ("x", "f8"), ("v", "f8"), ("kind", "U11"),
                        ("code", "i1")])

def event_records(ev_buf, n_ev):
    """The public structured events array from the kernel's first ``n_ev`` rows.

    Raises
    ------
    ValueError
        ``ev_buf`` holds fewer than ``n_ev`` rows.
    """
    if ev_buf.shape[0] < n_ev:
        raise ValueError(f"event buffer has {ev_buf.shape[0]} rows, {n_ev} asked")
    events = np.empty(n_ev, dtype=EVENT_DTYPE)
    eng.fill_event_records(ev_buf, n_ev, events)
    return events


DEFAULT_ROOT_TOL = 1e-13
DEFAULT_MAX_EVENTS = 50_000_000
OUTPUTS = frozenset({"events", "slide_ends", "strobe", "dense"})


class SimulationError(RuntimeError):
    """A run stopped before its horizon (see the message for why and where)."""


class EventBudgetExceeded(SimulationError):
    """The event budget ``max_events`` was spent before the horizon."""


def _split(theta):
    """(whole forcing periods, phase in [0, 2 pi)) of a total phase, as the kernel does."""
    k, r = eng.wrap_phase(theta)
    return int(k), float(r)


@dataclass
class Trajectory:
    """Result of :func:`simulate`.

    Times, positions and velocities are dimensionless, or in s, m and m/s for a
    :class:`stickslip.PhysicalSystem`'s run (``t_end``, ``transient``, ``events``,
    ``slide_ends``, ``final_state``, ``strobe``, ``dense``; ``attrs`` then holds the
    physical parameters and the scales); ``a``, ``Omega``, ``eta`` stay dimensionless.

    Attributes
    ----------
    events : numpy structured array
        Fields ``t``, ``x``, ``v`` (float64), ``kind``
        (``"stick_start"``, ``"stick_end"``, ``"reversal"``) and ``code``
        (see :data:`EVENT_KINDS`), for events at ``t >= transient``.
    stuck_forever : bool
        True when the run ends in a sticking phase that never ends.
    final_state : dict
        ``t``, ``x``, ``v``, ``phase`` (``"stick"``/``"slide"``) and
        ``sign`` of v_rel at the end.
    status : str
        ``"ok"`` or ``"stuck_forever"``.
    n_events : int
        All events of the run, the transient included.
    n_vrel_evals : int
        Evaluations of v_rel spent by the sliding-end searches.
    """

    a: float
    Omega: float
    eta: float
    t_end: float
    transient: float
    events: np.ndarray
    stuck_forever: bool
    final_state: dict
    status: str
    n_events: int
    n_vrel_evals: int
    slide_ends: np.ndarray | None = None
    strobe: object | None = None
    dense: object | None = None
    attrs: dict = field(default_factory=dict)

    @property
    def period(self):
        """Forcing period ``2 pi / Omega`` in dimensionless time (in s for a physical run)."""
        return 2 * math.pi / self.Omega * self.attrs.get("time_scale_s", 1.0)


def _check_outputs(outputs):
    outs = set(outputs)
    unknown = outs - OUTPUTS
    if unknown:
        raise ParameterError(
            f"outputs: unknown {sorted(unknown)}; allowed: {sorted(OUTPUTS)}")
    return outs


def simulate(a, Omega=None, eta=None, t_end=None, *, zeta=0.0, a_A=0.0, Omega_A=None,
             phi_A=0.0, alpha=1.0, u_y=math.inf, z0=0.0, x0=0.0, v0=0.0, transient=0.0,
             phase0=0.0, start_sliding=None, sample_times=None, dt=None,
             strobe_phase=None, outputs=None,
             root_tol=DEFAULT_ROOT_TOL, max_events=DEFAULT_MAX_EVENTS,
             max_stored_events=10_000_000, as_xarray=True):
    """Simulate the block exactly from ``tau = 0`` to ``t_end``.

    Three ways to give the model: ``simulate(a, Omega, eta, t_end)`` (dimensionless),
    ``simulate(system, t_end)`` with a :class:`stickslip.System`, or
    ``simulate(physical_system, t_end)`` with a :class:`stickslip.PhysicalSystem`.
    A building under the paper's harmonic base,
    ``simulate(HarmonicBuilding(building, a, Omega), t_end)``, returns the
    ``xarray.Dataset`` of :func:`stickslip.solve.building_harmonic.simulate_building`
    (``x0``, ``v0`` its ``q0``, ``v0`` per degree of freedom; ``phase0``, ``transient``,
    ``dt``, ``sample_times``, ``strobe_phase``, ``root_tol``, ``max_events`` as here).
    A physical system's run is in SI units both ways: ``t_end``, ``transient``,
    ``dt`` and ``sample_times`` in s, ``x0`` in m, ``v0`` in m/s; the events, slide
    ends, final state and samples come back in s, m, m/s, and the dense output's
    friction force in N (the datasets' CF ``units`` say so; their attributes hold the
    physical parameters and the scales, :meth:`stickslip.PhysicalSystem.attrs`).
    ``phase0``, ``strobe_phase`` stay phases (rad) and ``root_tol`` dimensionless.

    Parameters
    ----------
    a : float, System or PhysicalSystem
        Dimensionless base amplitude ``A / x_s``, ``>= 0`` -- or the whole model, the
        horizon then as the second argument (no ``Omega``/``eta``, nor ``zeta``,
        ``a_A``, ``Omega_A``, ``phi_A``).
    Omega : float
        Frequency ratio ``omega_b / omega``, ``> 0``.
    eta : float
        Kinetic/static friction ratio ``F_k / F_s`` in ``[0, 1]``.
    t_end : float
        Horizon in dimensionless time ``tau = omega t`` (``> 0``).
    x0, v0 : float
        Initial position and velocity (the paper uses 0, 0).
    phase0 : float
        Forcing phase at ``tau = 0`` in ``[0, 2 pi)``: the base moves as
        ``a sin(Omega tau + phase0)`` (the paper's runs use 0).
    start_sliding : {None, +1, -1}
        When ``v_rel(0) = 0``, start sliding in this direction instead of
        applying the start rule (stick iff ``|f_req(0)| <= 1``); this is how a
        run is started on a reversal point of a sliding cycle.
    transient : float
        Events, slide ends and stroboscopic samples are stored only for
        ``t >= transient``.
    sample_times : array_like, optional
        Times for dense output, evaluated from the closed forms (no
        interpolation).  ``dt`` is a shortcut for a uniform grid from
        ``transient`` to ``t_end``.
    strobe_phase : float, optional
        Forcing phase in ``[0, 2 pi)`` of a stroboscopic (Poincare) section;
        samples ``(x, v)`` at ``Omega t = strobe_phase (mod 2 pi)`` are stored.
    outputs : iterable of str, optional
        Subset of ``{"events", "slide_ends", "strobe", "dense"}``.  Default:
        events, plus dense/strobe when their keywords are given.  Nothing
        else is computed or stored.
    root_tol : float
        Absolute tolerance of sliding end times (default 1e-13).
    max_events : int
        Event budget for the whole run; past it :class:`EventBudgetExceeded`.
    max_stored_events : int
        Upper bound on stored events (memory guard).
    as_xarray : bool
        Return ``dense`` and ``strobe`` as ``xarray.Dataset`` (default) or, for
        speed in tight loops, as dicts of numpy arrays with the same names.

    alpha, u_y, z0 : float
        A bilinear hysteretic spring (``docs/physics.md``): post-yield stiffness ratio
        in ``[0, 1]``, yield displacement ``> 0`` (in x_s) and the plastic part's
        initial state ``|z0| <= u_y``.  ``alpha < 1`` with a finite ``u_y`` runs the
        extended model's closed-form driver with the spring (``alpha >= 1e-3``) or the
        engine that takes the system as data (smaller ``alpha``; ``docs/engine.md``);
        its events add the kinds ``"yield_start"``/``"yield_end"`` and a field ``z``,
        its samples ``z`` and the spring force ``r``.
    zeta, a_A, Omega_A, phi_A : float
        Extended model of the paper's eq. (1) (see :mod:`stickslip.damped`):
        dashpot ratio ``zeta >= 0`` and spring support ``x_A = a_A sin(Omega_A tau +
        phi_A)`` (``Omega_A`` defaults to ``Omega``).  Any ``zeta != 0`` or
        ``a_A != 0`` runs the extended kernel; the defaults run this one.

    Returns
    -------
    Trajectory
        Dense output: ``x``, ``v``, ``sticking`` and ``f``, the friction force on the
        block (``-eta sgn v_rel`` while sliding, the force that holds it while sticking).

    Raises
    ------
    ParameterError
        A parameter outside its range (named in the message), before any work; a
        system given together with ``eta`` or model keywords, or with the horizon
        twice; no horizon.
    EventBudgetExceeded, SimulationError
        The run could not reach ``t_end``.
    """
    from stickslip.solve import building_harmonic as BH

    phys = None
    if isinstance(a, BH.HarmonicBuilding):  # a building under the harmonic base: a Dataset
        if eta is not None or (Omega is not None and t_end is not None):
            raise ParameterError("simulate(HarmonicBuilding, t_end) takes the horizon alone "
                                 "after the model")
        try:
            return BH.simulate_building(a, Omega if t_end is None else t_end, q0=x0, v0=v0,
                                        phase0=phase0, transient=transient, dt=dt,
                                        sample_times=sample_times,
                                        strobe_phase=strobe_phase, root_tol=root_tol,
                                        max_events=max_events)
        except BH.HarmonicRunError as exc:
            raise SimulationError(str(exc)) from None
    if isinstance(a, _MODELS):  # simulate(system, t_end): the horizon comes second
        phys, a, t_end = _model_and_horizon(a, Omega, eta, t_end)
        Omega = eta = None
        if phys is not None:
            t_end, transient, dt, sample_times, x0, v0 = _dimensionless_run(
                phys, t_end, transient, dt, sample_times, x0, v0)
    elif t_end is None:
        raise ParameterError("t_end (the horizon) is required: simulate(a, Omega, eta, "
                             "t_end) or simulate(system, t_end)")
    system = as_system(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A,
                       alpha=alpha, u_y=u_y, z0=z0, hysteretic=True)
    req = _run_request(system.Omega, t_end, transient=transient, phase0=phase0,
                       start_sliding=start_sliding, x0=x0, v0=v0, root_tol=root_tol,
                       max_events=max_events, max_stored_events=max_stored_events, dt=dt,
                       sample_times=sample_times, strobe_phase=strobe_phase, outputs=outputs)
    if system.is_hysteretic:
        return _simulate_hysteretic(system, req, as_xarray)
    traj = _simulate(system, req, _run_paper if system.is_paper_model else _run_extended,
                     as_xarray and phys is None)
    if phys is not None:
        _to_si(traj, phys, 0.0 if strobe_phase is None else float(strobe_phase), as_xarray)
    return traj


_MODELS = (System, PhysicalSystem)


def _model_and_horizon(model, Omega, eta, t_end):
    """``(physical system or None, System, t_end)`` of ``simulate(model, t_end)``."""
    if eta is not None or (Omega is not None and t_end is not None):
        raise ParameterError(
            f"simulate({type(model).__name__}, t_end) takes the horizon alone after the "
            f"system, not Omega and eta (they are the system's)")
    t_end = Omega if t_end is None else t_end
    if t_end is None:
        raise ParameterError("t_end (the horizon) is required: simulate(system, t_end)")
    if isinstance(model, PhysicalSystem):
        return model, System(**model.model_parameters()), t_end
    return None, model, t_end


def _dimensionless_run(phys, t_end, transient, dt, sample_times, x0, v0):
    """A physical run's SI times (s), position (m) and velocity (m/s) in the core's units."""
    t_end = validate_positive("t_end", t_end)  # named with its value in s
    transient = validate_positive("transient", transient, allow_zero=True)
    sc = phys.scales
    if dt is not None:
        dt = validate_positive("dt", dt) / sc.time
    if sample_times is not None:
        sample_times = np.asarray(sample_times, dtype=np.float64) / sc.time
    return (t_end / sc.time, transient / sc.time, dt, sample_times,
            validate_finite("x0", x0) / sc.length, validate_finite("v0", v0) / sc.velocity)


def _to_si(traj, phys, strobe_phase, as_xarray):
    """Turn a physical system's dimensionless Trajectory (dict samples) into SI, in place."""
    sc = phys.scales
    traj.t_end *= sc.time
    traj.transient *= sc.time
    for rec in (traj.events, traj.slide_ends):
        if rec is not None:
            rec["t"] *= sc.time
            rec["x"] *= sc.length
            if "v" in rec.dtype.names:
                rec["v"] *= sc.velocity
    fs = traj.final_state
    fs.update(t=fs["t"] * sc.time, x=fs["x"] * sc.length, v=fs["v"] * sc.velocity)
    traj.attrs.update(phys.attrs())
    for d in (traj.strobe, traj.dense):
        if d is not None:
            d["t"], d["x"], d["v"] = d["t"] * sc.time, d["x"] * sc.length, d["v"] * sc.velocity
    if traj.dense is not None:
        traj.dense["f"] = traj.dense["f"] * sc.force
    if as_xarray:
        attrs = {"a": traj.a, "Omega": traj.Omega, "eta": traj.eta, **traj.attrs}
        traj.strobe, traj.dense = _datasets(traj.strobe, traj.dense, attrs, strobe_phase,
                                            _SI_ATTRS)


def _simulate_hysteretic(system, req, as_xarray):
    """One validated run of a hysteretic ``system``; the Trajectory.

    ``FAST_ALPHA_MIN <= alpha < 1`` runs the extended model's closed-form driver with
    the spring (:func:`_run_spring`); a smaller ``alpha`` (``alpha = 0``: no oscillator
    while yielding) the engine that takes the system as data (``solve.pwl_run.run_pwl``).
    Both give the same fields.
    """
    from .pwl_run import run_pwl

    if system.alpha >= FAST_ALPHA_MIN and not _ON_ENGINE.get():
        run, n_evals = _run_spring(system, req)
    else:
        run, n_evals = run_pwl(system, req), 0
    _check_stored(run.events.size, 0, req.max_store)
    final = np.zeros(eng.N_FINAL)
    final[eng.FINAL_T], final[eng.FINAL_X] = run.final["t"], run.final["x"]
    _raise_on_failure(run.status, system, req, final)
    events = run.events
    slide_ends = None
    if "slide_ends" in req.outs:
        ends = events[(events["code"] == eng.EV_STICK_START)
                      | (events["code"] == eng.EV_REVERSAL)]
        slide_ends = np.zeros(ends.size, dtype=[("t", "f8"), ("x", "f8"), ("sticks", "?")])
        slide_ends["t"], slide_ends["x"] = ends["t"], ends["x"]
        slide_ends["sticks"] = ends["code"] == eng.EV_STICK_START
    if "events" not in req.outs:
        events = events[:0]
    attrs = {"a": system.a, "Omega": system.Omega, "eta": system.eta,
             **extended_attrs(system.zeta, system.a_A, system.omega_a, system.phi_A),
             "alpha": system.alpha, "u_y": system.u_y, "z0": system.z0}
    traj = Trajectory(
        a=system.a, Omega=system.Omega, eta=system.eta, t_end=req.t_end,
        transient=req.transient, events=events, stuck_forever=False, final_state=run.final,
        status=RUN_STATUS[run.status], n_events=run.n_events, n_vrel_evals=n_evals,
        slide_ends=slide_ends, attrs=dict(attrs))
    strobe = dense = None
    if "strobe" in req.outs:
        n_idx = req.st_first + np.arange(run.n_strobe)
        strobe = {"n": n_idx, "t": (2 * math.pi * n_idx + req.window.st_phase - req.phase0)
                  / system.Omega, "x": run.strobe[:run.n_strobe, 0],
                  "v": run.strobe[:run.n_strobe, 1], "z": run.strobe[:run.n_strobe, 2]}
    if "dense" in req.outs:
        d = run.dense[:run.n_dense]
        dense = {"t": req.dense_t[:run.n_dense], "x": d[:, 0], "v": d[:, 1], "z": d[:, 2],
                 "r": d[:, 3], "f": d[:, 4], "sticking": d[:, 5] > 0}
    if as_xarray:
        strobe_ds, dense_ds = _datasets(strobe, dense, attrs, req.window.st_phase,
                                        _DIMENSIONLESS_ATTRS)
        plastic = {"long_name": "plastic part of the spring z/x_s", "units": "1"}
        if strobe_ds is not None:
            strobe_ds["z"] = ("n", strobe["z"], plastic)
        if dense_ds is not None:
            dense_ds["z"] = ("t", dense["z"], plastic)
            dense_ds["r"] = ("t", dense["r"], {"long_name": "spring force r/F_s",
                                               "units": "1"})
        strobe, dense = strobe_ds, dense_ds
    traj.strobe, traj.dense = strobe, dense
    return traj


#: The smallest post-yield stiffness ratio the closed-form driver takes: a yielding
#: phase runs in the time sqrt(alpha) tau, where the forcing's rates are 1 / sqrt(alpha)
#: times faster (30 here); below it, and at alpha = 0, the engine runs.
FAST_ALPHA_MIN = 1e-3
# set by simulate_on_engine: the yielding spring's runs stay on the engine
_ON_ENGINE = contextvars.ContextVar("stickslip_spring_on_engine", default=False)


def simulate_on_engine(*args, **kwargs):
    """:func:`simulate` with a yielding spring run by the engine (``kernels/pwl``) at any
    ``alpha``, as the analyses whose tangent maps come from the engine need it (the
    continuation of the yielding spring: its event structures and checks come from the
    same code as its Newton steps, also at grazes that rounding decides).

    Raises
    ------
    ParameterError, EventBudgetExceeded, SimulationError
        As :func:`simulate`.
    """
    token = _ON_ENGINE.set(True)
    try:
        return simulate(*args, **kwargs)
    finally:
        _ON_ENGINE.reset(token)


def _run_spring(system, req):
    """The yielding spring (``0 < alpha < 1``) on the extended model's closed-form driver
    (``kernels.damped_engine.run_point_spring``): the engine's :class:`PwlRun` fields and
    the signal evaluations spent."""
    from stickslip.kernels import damped_engine as kern

    from .pwl_run import HYSTERETIC_EVENT_DTYPE, PwlRun

    w = req.window
    store = "events" in req.outs or "slide_ends" in req.outs
    final = np.zeros(kern.N_FINAL_SPRING)
    st_buf = np.zeros((req.st_buf.shape[0], 3))
    dense_buf = np.zeros((req.dense_t.size, 4))
    status, n_ev, _, n_st, n_d, ev_buf, _ = kern.run_point_spring(
        system.a, system.Omega, system.eta, system.zeta, system.a_A, system.omega_a,
        system.phi_A, system.alpha, system.u_y, system.z0, req.x0, req.v0, req.phase0,
        req.sig_start, w.k_end, w.th_end, w.k_rec, w.th_rec, req.root_tol, req.max_events,
        req.max_store, np.empty((_store_guess(system, req) if store else 0, 5)), _NO_ROWS_3,
        w.st_phase, st_buf, req.dense_t, dense_buf, final)
    _check_stored(n_ev, 0, req.max_store)
    if status == eng.RUN_STUCK_FOREVER:
        status = eng.RUN_OK  # the engine's outcome (it does not tell endless sticking)
    events = np.empty(n_ev, dtype=HYSTERETIC_EVENT_DTYPE)
    for j, name in ((0, "t"), (1, "x"), (2, "v"), (4, "z")):
        events[name] = ev_buf[:n_ev, j]
    codes = ev_buf[:n_ev, 3].astype(np.int8)
    events["code"] = codes
    events["kind"] = np.asarray(PWL_EVENT_NAMES)[codes] if n_ev else []
    rho = float(final[kern.FINAL_RHO])
    fin = {"t": float(final[eng.FINAL_T]), "x": float(final[eng.FINAL_X]),
           "v": float(final[eng.FINAL_V]), "z": float(final[kern.FINAL_Z]),
           "phase": "stick" if final[eng.FINAL_PHASE] == eng.PHASE_STICK else "slide",
           "sign": float(final[eng.FINAL_SIGN]),
           "spring": "yielding" if rho != 0.0 else "elastic", "rho": rho}
    return PwlRun(int(status), events, fin, int(final[eng.FINAL_EVENTS]), st_buf, int(n_st),
                  _spring_dense(system, req, dense_buf[:n_d]), int(n_d)), \
        int(final[eng.FINAL_EVALS])


def _spring_dense(system, req, d):
    """The engine's dense columns (x, v, z, r, f, sticking) from the driver's (x, v,
    sticking, z): the spring force r and the friction force f (-eta sgn v_rel while
    sliding; while sticking the force that holds the block, eq. (1) with x'' = x_B'')."""
    t = req.dense_t[:d.shape[0]]
    x, v, stick, z = d[:, 0], d[:, 1], d[:, 2] > 0, d[:, 3]
    x_A = system.a_A * np.sin(system.omega_a * t + system.phi_A)
    v_A = system.a_A * system.omega_a * np.cos(system.omega_a * t + system.phi_A)
    theta = system.Omega * t + req.phase0
    r = system.alpha * (x - x_A) + (1.0 - system.alpha) * z
    f = -system.eta * np.sign(v - system.a * system.Omega * np.cos(theta))
    f[stick] = (-system.a * system.Omega**2 * np.sin(theta[stick])
                + 2.0 * system.zeta * (v[stick] - v_A[stick]) + r[stick])
    return np.column_stack([x, v, z, r, f, stick.astype(np.float64)])


def _simulate(system, req, run, as_xarray):
    """One validated run of ``system`` through the kernel ``run``; the Trajectory."""
    status, n_ev, n_se, n_st, n_d, ev_buf, se_buf, final = run(system, req)
    _raise_on_failure(status, system, req, final)
    ext = {} if system.is_paper_model else extended_attrs(system.zeta, system.a_A,
                                                          system.omega_a, system.phi_A)
    traj = Trajectory(
        a=system.a, Omega=system.Omega, eta=system.eta, t_end=req.t_end,
        transient=req.transient,
        events=event_records(ev_buf, n_ev) if n_ev else np.empty(0, dtype=EVENT_DTYPE),
        stuck_forever=status == eng.RUN_STUCK_FOREVER, final_state=_final_state(final),
        status=RUN_STATUS[status], n_events=int(final[eng.FINAL_EVENTS]),
        n_vrel_evals=int(final[eng.FINAL_EVALS]), attrs=dict(ext))
    if "slide_ends" in req.outs:
        se = np.zeros(n_se, dtype=[("t", "f8"), ("x", "f8"), ("sticks", "?")])
        se["t"] = se_buf[:n_se, 0]
        se["x"] = se_buf[:n_se, 1]
        se["sticks"] = se_buf[:n_se, 2] == eng.EV_STICK_START
        traj.slide_ends = se
    attrs = {"a": system.a, "Omega": system.Omega, "eta": system.eta, **ext}
    traj.strobe, traj.dense = _samples(req, n_st, n_d, system.Omega, attrs, as_xarray)
    return traj


def extended_attrs(zeta, a_A, Omega_A, phi_A):
    """Dataset attributes that record the extended model's parameters."""
    return {"zeta": float(zeta), "a_A": float(a_A), "Omega_A": float(Omega_A),
            "phi_A": float(phi_A)}


class _Request(NamedTuple):
    """A validated run: horizon, window, start, budgets, sample buffers (both kernels)."""

    t_end: float
    transient: float
    phase0: float
    sig_start: float
    x0: float
    v0: float
    root_tol: float
    max_events: int
    max_store: int
    outs: frozenset
    window: object  # eng.Window
    st_first: int
    st_buf: np.ndarray
    dense_t: np.ndarray
    dense_buf: np.ndarray


def _run_request(Omega, t_end, *, transient, phase0, start_sliding, x0, v0, root_tol,
                 max_events, max_stored_events, dt, sample_times, strobe_phase, outputs):
    """Validate everything but the model and lay out the run (see :func:`simulate`)."""
    t_end = validate_positive("t_end", t_end)
    transient = validate_positive("transient", transient, allow_zero=True)
    if transient > t_end:
        raise ParameterError(f"transient must lie in [0, t_end={t_end}], got {transient}")
    phase0 = float(validate_phase("phase0", validate_finite("phase0", phase0)))
    if start_sliding not in (None, 1, -1):
        raise ParameterError(f"start_sliding must be None, +1 or -1, got {start_sliding!r}")
    root_tol = validate_positive("root_tol", root_tol)
    if not (1e-16 <= root_tol <= 1e-2):
        raise ParameterError(f"root_tol must lie in [1e-16, 1e-2], got {root_tol}")
    if int(max_events) < 1:
        raise ParameterError(f"max_events must be >= 1, got {max_events}")
    if int(max_stored_events) < 1:
        raise ParameterError(f"max_stored_events must be >= 1, got {max_stored_events}")
    if dt is not None and sample_times is not None:
        raise ParameterError("give either sample_times or dt, not both")
    if dt is not None:
        dt = validate_positive("dt", dt)
        n = int(math.floor((t_end - transient) / dt + 1e-9)) + 1
        if n > 50_000_000:
            raise ParameterError(f"dt={dt} asks for {n} samples; the limit is 5e7")
        sample_times = transient + dt * np.arange(n)
    if outputs is None:
        outputs = {"events"}
        if sample_times is not None:
            outputs.add("dense")
        if strobe_phase is not None:
            outputs.add("strobe")
    outs = frozenset(_check_outputs(outputs))
    dense_t = _dense_times(outs, sample_times, t_end)
    k_end, th_end = _split(phase0 + Omega * t_end)
    k_rec, th_rec = _split(phase0 + Omega * transient)
    st_first, st_buf = 0, _NO_ROWS_2
    if "strobe" in outs:
        strobe_phase = validate_finite("strobe_phase",
                                       0.0 if strobe_phase is None else strobe_phase)
        if not (0.0 <= strobe_phase < 2 * math.pi):
            raise ParameterError(f"strobe_phase must lie in [0, 2 pi), got {strobe_phase}")
        st_first = k_rec if strobe_phase >= th_rec else k_rec + 1
        st_last = int(math.floor((phase0 + Omega * t_end - strobe_phase) / (2 * math.pi)))
        st_buf = np.zeros((max(0, st_last - st_first + 1), 2))
    else:
        strobe_phase = 0.0
    return _Request(t_end, transient, phase0, 0.0 if start_sliding is None
                    else float(start_sliding), validate_finite("x0", x0),
                    validate_finite("v0", v0), root_tol, int(max_events),
                    int(max_stored_events), outs,
                    eng.Window(k_end, th_end, k_rec, th_rec, strobe_phase), st_first, st_buf,
                    dense_t, np.zeros((dense_t.size, 3)) if dense_t.size else _NO_ROWS_3)


def _dense_times(outs, sample_times, t_end):
    if "dense" not in outs:
        return np.empty(0)
    if sample_times is None:
        raise ParameterError("outputs contains 'dense': give sample_times or dt")
    dense_t = np.asarray(sample_times, dtype=np.float64)
    if dense_t.ndim != 1 or not np.all(np.isfinite(dense_t)):
        raise ParameterError("sample_times must be a 1-D array of finite times")
    if dense_t.size and (dense_t[0] < 0 or dense_t[-1] > t_end
                         or np.any(np.diff(dense_t) < 0)):
        raise ParameterError("sample_times must be sorted and lie in [0, t_end]")
    return dense_t


# Zero-length buffers of the outputs not asked for (nothing is ever written into them,
# so every run shares these; a fresh np.zeros costs ~0.15 us each, a call makes five)
_NO_ROWS_2 = np.zeros((0, 2))
_NO_ROWS_3 = np.zeros((0, 3))
_NO_MAPS = np.zeros((0, 2, 2))


def _store_guess(system, req):
    """Initial rows of the event buffers: 16 events per recorded forcing period.

    ``np.empty`` only reserves; the kernels double a full buffer up to
    ``max_stored_events``, so the guess costs a pass nothing when it is short.
    """
    periods = system.Omega * (req.t_end - req.transient) / (2 * math.pi) + 1
    return int(min(req.max_store, 1024 + 16 * periods))


def _run_paper(system, req):
    """The paper's kernel (closed forms of Sec. 2): one pass, buffers grown in the kernel."""
    w = req.window
    guess = _store_guess(system, req)
    final = np.zeros(eng.N_FINAL)
    out = eng.Outputs(np.empty((guess if "events" in req.outs else 0, 4)),
                      np.empty((guess if "slide_ends" in req.outs else 0, 3)), req.st_buf,
                      req.dense_t, req.dense_buf, _NO_MAPS, _NO_ROWS_3, final)
    status, n_ev, n_se, n_st, n_d, ev_buf, se_buf = eng.run_point(
        system.a, system.Omega, system.eta, req.x0, req.v0, req.phase0, req.sig_start, w,
        req.root_tol, req.max_events, req.max_store, out)
    _check_stored(n_ev, n_se, req.max_store)
    return status, n_ev, n_se, n_st, n_d, ev_buf, se_buf, final


def _run_extended(system, req):
    """The extended kernel (dashpot, moving spring support): one pass, buffers grown in
    the kernel as in :func:`_run_paper`."""
    from stickslip.kernels import damped_engine as kern

    w = req.window
    guess = _store_guess(system, req)
    final = np.zeros(eng.N_FINAL)
    status, n_ev, n_se, n_st, n_d, ev_buf, se_buf = kern.run_point_ext(
        system.a, system.Omega, system.eta, system.zeta, system.a_A, system.omega_a,
        system.phi_A, req.x0, req.v0, req.phase0, req.sig_start, w.k_end, w.th_end,
        w.k_rec, w.th_rec, req.root_tol, req.max_events, req.max_store,
        np.empty((guess if "events" in req.outs else 0, 4)),
        np.empty((guess if "slide_ends" in req.outs else 0, 3)), w.st_phase, req.st_buf,
        req.dense_t, req.dense_buf, final, _NO_MAPS, _NO_ROWS_3)
    _check_stored(n_ev, n_se, req.max_store)
    return status, n_ev, n_se, n_st, n_d, ev_buf, se_buf, final


def _check_stored(n_ev, n_se, max_store):
    if max(n_ev, n_se) > max_store:
        raise SimulationError(
            f"{max(n_ev, n_se)} events in the window exceed max_stored_events={max_store}; "
            f"shorten the window (transient) or raise the limit")


def _raise_on_failure(status, system, req, final):
    if status == eng.RUN_OK or status == eng.RUN_STUCK_FOREVER:
        return  # (the message below is built only for a failure)
    model = "" if system.is_paper_model else (f", zeta={system.zeta}, a_A={system.a_A}, "
                                              f"Omega_A={system.omega_a}")
    where = (f"(a={system.a}, Omega={system.Omega}, eta={system.eta}{model}, stopped at "
             f"t={final[eng.FINAL_T]:.6g})")
    if status == eng.RUN_EVENT_BUDGET:
        raise EventBudgetExceeded(
            f"event budget max_events={req.max_events} spent before t_end={req.t_end} {where}")
    if status == eng.RUN_ROOT_BUDGET:
        raise SimulationError(f"a sliding phase exhausted its safe-step budget {where}")
    if status == eng.RUN_DEGENERATE:
        raise SimulationError(
            f"v_rel stays identically zero while sliding is required (a degenerate "
            f"initial state), or a sticking phase touches |f_req| = 1 to higher order {where}")


def _final_state(final):
    return {"t": float(final[eng.FINAL_T]), "x": float(final[eng.FINAL_X]),
            "v": float(final[eng.FINAL_V]),
            "phase": "stick" if final[eng.FINAL_PHASE] == eng.PHASE_STICK else "slide",
            "sign": float(final[eng.FINAL_SIGN])}


def _samples(req, n_st, n_d, Omega, attrs, as_xarray):
    """The strobe and dense outputs (None where not asked for), as datasets or dicts."""
    strobe = dense = None
    if "strobe" in req.outs:
        n_idx = req.st_first + np.arange(n_st)
        strobe = {"n": n_idx, "t": (2 * math.pi * n_idx + req.window.st_phase - req.phase0)
                  / Omega, "x": req.st_buf[:n_st, 0], "v": req.st_buf[:n_st, 1]}
    if "dense" in req.outs:
        dense = {"t": req.dense_t[:n_d], "x": req.dense_buf[:n_d, 0],
                 "v": req.dense_buf[:n_d, 1], "sticking": req.dense_buf[:n_d, 2] > 0}
        dense["f"] = _friction_force(dense, Omega, req.phase0, attrs)
    if not as_xarray:
        return strobe, dense
    return _datasets(strobe, dense, attrs, req.window.st_phase, _DIMENSIONLESS_ATTRS)


def _friction_force(dense, Omega, phase0, attrs):
    """The friction force f on the block at the dense samples (units of F_s).

    Sliding: ``-eta sgn(v - x_B')``; sticking: the force that keeps the block on the
    support, ``f = x_B'' + 2 zeta (v - x_A') + x - x_A`` (eq. (1) with ``x'' = x_B''``).
    """
    t, x, v = dense["t"], dense["x"], dense["v"]
    a, eta = attrs["a"], attrs["eta"]
    theta = Omega * t + phase0
    f = -eta * np.sign(v - a * Omega * np.cos(theta))
    stick = dense["sticking"]
    if np.any(stick):
        ts, th = t[stick], theta[stick]
        zeta, a_A = attrs.get("zeta", 0.0), attrs.get("a_A", 0.0)
        om_A, ph_A = attrs.get("Omega_A", Omega), attrs.get("phi_A", 0.0)
        x_A = a_A * np.sin(om_A * ts + ph_A)
        v_A = a_A * om_A * np.cos(om_A * ts + ph_A)
        f[stick] = (-a * Omega**2 * np.sin(th) + 2.0 * zeta * (v[stick] - v_A)
                    + x[stick] - x_A)
    return f


#: (long_name, units) of the sample variables: dimensionless, and a physical run's SI
_DIMENSIONLESS_ATTRS = {
    "t_dense": ("dimensionless time tau", "1"), "t_strobe": ("dimensionless time", "1"),
    "x_dense": ("position x/x_s", "1"), "v_dense": ("velocity v/(omega x_s)", "1"),
    "x_strobe": ("position at the section", "1"), "v_strobe": ("velocity at the section", "1"),
    "f": ("friction force on the block f/F_s", "1")}
_SI_ATTRS = {
    "t_dense": ("time", "s"), "t_strobe": ("time", "s"),
    "x_dense": ("position of the block", "m"), "v_dense": ("velocity of the block", "m s-1"),
    "x_strobe": ("position of the block at the section", "m"),
    "v_strobe": ("velocity of the block at the section", "m s-1"),
    "f": ("friction force on the block", "N")}


def _datasets(strobe, dense, attrs, strobe_phase, names):
    """The strobe and dense dicts as CF-attributed ``xarray.Dataset`` (None stays None)."""
    import xarray as xr

    def cf(key):
        long_name, units = names[key]
        return {"long_name": long_name, "units": units}

    if strobe is not None:
        strobe = xr.Dataset(
            {"x": ("n", strobe["x"], cf("x_strobe")), "v": ("n", strobe["v"], cf("v_strobe"))},
            coords={"n": ("n", strobe["n"], {"long_name": "forcing period index",
                                             "units": "1"}),
                    "t": ("n", strobe["t"], cf("t_strobe"))},
            attrs={**attrs, "strobe_phase": strobe_phase})
    if dense is not None:
        dense = xr.Dataset(
            {"x": ("t", dense["x"], cf("x_dense")), "v": ("t", dense["v"], cf("v_dense")),
             "sticking": ("t", dense["sticking"], {"long_name": "block sticks to the support"}),
             "f": ("t", dense["f"], cf("f"))},
            coords={"t": ("t", dense["t"], cf("t_dense"))},
            attrs=attrs)
    return strobe, dense


def simulate_extended(a, Omega, eta, t_end, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0,
                      as_xarray=True, **run):
    """:func:`stickslip.simulate` through the extended kernel, whatever the parameters.

    At ``zeta = a_A = 0`` :func:`stickslip.simulate` runs the paper's closed forms;
    this runs the extended kernel there too (a check of one against the other).
    Keywords as :func:`stickslip.simulate`; given as None they take its defaults.

    Raises
    ------
    ParameterError, EventBudgetExceeded, SimulationError
        As :func:`stickslip.simulate`.
    """
    import inspect

    from stickslip.model.system import System

    system = System(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A)
    defaults = {k: p.default for k, p in inspect.signature(simulate).parameters.items()
                if p.kind is p.KEYWORD_ONLY}
    unknown = set(run) - set(defaults)
    if unknown:
        raise TypeError(f"simulate_extended() got unexpected keywords {sorted(unknown)}")
    opts = {k: defaults[k] if run.get(k) is None else run[k]
            for k in ("transient", "phase0", "start_sliding", "x0", "v0", "root_tol",
                      "max_events", "max_stored_events", "dt", "sample_times",
                      "strobe_phase", "outputs")}
    if run.get("start_sliding") is None:
        opts["start_sliding"] = None
    req = _run_request(system.Omega, t_end, **opts)
    return _simulate(system, req, _run_extended, as_xarray)
