"""The one obvious call: :func:`simulate` a trajectory, asking only for what you need."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _engine as eng
from .params import (
    ParameterError,
    validate_extended,
    validate_finite,
    validate_model,
    validate_phase,
    validate_positive,
)

__all__ = [
    "EVENT_KINDS",
    "EVENT_CODES",
    "RUN_STATUS",
    "EVENT_DTYPE",
    "EventBudgetExceeded",
    "SimulationError",
    "Trajectory",
    "simulate",
]

#: Integer code -> name of an event kind (the ``code`` field of events).
EVENT_KINDS = dict(enumerate(eng.EVENT_NAMES))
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

    Attributes
    ----------
    events : numpy structured array
        Fields ``t``, ``x``, ``v`` (float64, dimensionless), ``kind``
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
        """Forcing period ``2 pi / Omega`` in dimensionless time."""
        return 2 * math.pi / self.Omega


def _check_outputs(outputs):
    outs = set(outputs)
    unknown = outs - OUTPUTS
    if unknown:
        raise ParameterError(
            f"outputs: unknown {sorted(unknown)}; allowed: {sorted(OUTPUTS)}")
    return outs


def simulate(a, Omega, eta, t_end, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0,
             x0=0.0, v0=0.0, transient=0.0,
             phase0=0.0, start_sliding=None, sample_times=None, dt=None,
             strobe_phase=None, outputs=None,
             root_tol=DEFAULT_ROOT_TOL, max_events=DEFAULT_MAX_EVENTS,
             max_stored_events=10_000_000, as_xarray=True):
    """Simulate the block exactly from ``tau = 0`` to ``t_end``.

    Parameters
    ----------
    a : float
        Dimensionless base amplitude ``A / x_s``, ``>= 0``.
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

    zeta, a_A, Omega_A, phi_A : float
        Extended model of the paper's eq. (1) (see :mod:`stickslip.damped`):
        dashpot ratio ``zeta >= 0`` and spring support ``x_A = a_A sin(Omega_A tau +
        phi_A)`` (``Omega_A`` defaults to ``Omega``).  Any ``zeta != 0`` or
        ``a_A != 0`` runs the extended kernel; the defaults run this one.

    Returns
    -------
    Trajectory

    Raises
    ------
    ParameterError
        A parameter outside its range (named in the message), before any work.
    EventBudgetExceeded, SimulationError
        The run could not reach ``t_end``.
    """
    if zeta != 0 or a_A != 0:
        from .damped import simulate_extended

        return simulate_extended(
            a, Omega, eta, t_end, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A, x0=x0,
            v0=v0, transient=transient, phase0=phase0, start_sliding=start_sliding,
            sample_times=sample_times, dt=dt, strobe_phase=strobe_phase, outputs=outputs,
            root_tol=root_tol, max_events=max_events, max_stored_events=max_stored_events,
            as_xarray=as_xarray)
    a, Omega, eta = (float(v) for v in validate_model(a, Omega, eta))
    if Omega_A is not None or phi_A != 0:  # unused here, but refused if out of range
        validate_extended(zeta, a_A, Omega if Omega_A is None else Omega_A, phi_A)
    t_end = validate_positive("t_end", t_end)
    transient = validate_positive("transient", transient, allow_zero=True)
    if transient > t_end:
        raise ParameterError(f"transient must lie in [0, t_end={t_end}], got {transient}")
    phase0 = float(validate_phase("phase0", validate_finite("phase0", phase0)))
    if start_sliding not in (None, 1, -1):
        raise ParameterError(f"start_sliding must be None, +1 or -1, got {start_sliding!r}")
    sig_start = 0.0 if start_sliding is None else float(start_sliding)
    x0 = validate_finite("x0", x0)
    v0 = validate_finite("v0", v0)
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
    outs = _check_outputs(outputs)
    if "dense" in outs:
        if sample_times is None:
            raise ParameterError("outputs contains 'dense': give sample_times or dt")
        dense_t = np.asarray(sample_times, dtype=np.float64)
        if dense_t.ndim != 1 or not np.all(np.isfinite(dense_t)):
            raise ParameterError("sample_times must be a 1-D array of finite times")
        if dense_t.size and (dense_t[0] < 0 or dense_t[-1] > t_end
                             or np.any(np.diff(dense_t) < 0)):
            raise ParameterError("sample_times must be sorted and lie in [0, t_end]")
    else:
        dense_t = np.empty(0)
    k_end, th_end = _split(phase0 + Omega * t_end)
    k_rec, th_rec = _split(phase0 + Omega * transient)
    if "strobe" in outs:
        if strobe_phase is None:
            strobe_phase = 0.0
        strobe_phase = validate_finite("strobe_phase", strobe_phase)
        if not (0.0 <= strobe_phase < 2 * math.pi):
            raise ParameterError(f"strobe_phase must lie in [0, 2 pi), got {strobe_phase}")
        st_first = k_rec if strobe_phase >= th_rec else k_rec + 1
        st_last = int(math.floor((phase0 + Omega * t_end - strobe_phase) / (2 * math.pi)))
        st_buf = np.zeros((max(0, st_last - st_first + 1), 2))
    else:
        strobe_phase = 0.0
        st_buf = np.zeros((0, 2))

    # One pass: the event buffers start at a guess (16 events per recorded
    # forcing period; np.empty only reserves, pages are touched when written)
    # and double inside the kernel when full, up to max_stored_events rows,
    # past which events are counted, not stored.
    max_store = int(max_stored_events)
    guess = int(min(max_store, 1024 + 16 * (Omega * (t_end - transient) / (2 * math.pi) + 1)))
    cap = guess if "events" in outs else 0
    cap_se = guess if "slide_ends" in outs else 0
    dense_buf = np.zeros((dense_t.size, 3))
    final = np.zeros(eng.N_FINAL)
    out = eng.Outputs(np.empty((cap, 4)), np.empty((cap_se, 3)), st_buf, dense_t, dense_buf,
                      np.zeros((0, 2, 2)), np.zeros((0, 3)), final)
    window = eng.Window(k_end, th_end, k_rec, th_rec, strobe_phase)
    status, n_ev, n_se, n_st, n_d, ev_buf, se_buf = eng.run_point(
        a, Omega, eta, x0, v0, phase0, sig_start, window, root_tol, int(max_events), max_store,
        out)
    if max(n_ev, n_se) > max_store:
        raise SimulationError(
            f"{max(n_ev, n_se)} events in the window exceed max_stored_events="
            f"{max_stored_events}; shorten the window (transient) or raise the limit")

    where = f"(a={a}, Omega={Omega}, eta={eta}, stopped at t={final[eng.FINAL_T]:.6g})"
    if status == eng.RUN_EVENT_BUDGET:
        raise EventBudgetExceeded(
            f"event budget max_events={max_events} spent before t_end={t_end} {where}")
    if status == eng.RUN_ROOT_BUDGET:
        raise SimulationError(f"a sliding phase exhausted its safe-step budget {where}")
    if status == eng.RUN_DEGENERATE:
        raise SimulationError(
            f"v_rel stays identically zero while sliding is required (a degenerate "
            f"initial state) {where}")

    events = event_records(ev_buf, n_ev)

    final_state = {
        "t": float(final[eng.FINAL_T]),
        "x": float(final[eng.FINAL_X]),
        "v": float(final[eng.FINAL_V]),
        "phase": "stick" if final[eng.FINAL_PHASE] == eng.PHASE_STICK else "slide",
        "sign": float(final[eng.FINAL_SIGN]),
    }
    traj = Trajectory(
        a=a, Omega=Omega, eta=eta, t_end=t_end, transient=transient, events=events,
        stuck_forever=status == eng.RUN_STUCK_FOREVER, final_state=final_state,
        status=RUN_STATUS[status], n_events=int(final[eng.FINAL_EVENTS]),
        n_vrel_evals=int(final[eng.FINAL_EVALS]))
    if "slide_ends" in outs:
        se = np.zeros(n_se, dtype=[("t", "f8"), ("x", "f8"), ("sticks", "?")])
        se["t"] = se_buf[:n_se, 0]
        se["x"] = se_buf[:n_se, 1]
        se["sticks"] = se_buf[:n_se, 2] == eng.EV_STICK_START
        traj.slide_ends = se
    if ("strobe" in outs or "dense" in outs) and not as_xarray:
        if "strobe" in outs:
            n_idx = st_first + np.arange(n_st)
            traj.strobe = {"n": n_idx, "t": (2 * math.pi * n_idx + strobe_phase - phase0)
                           / Omega, "x": st_buf[:n_st, 0], "v": st_buf[:n_st, 1]}
        if "dense" in outs:
            traj.dense = {"t": dense_t[:n_d], "x": dense_buf[:n_d, 0],
                          "v": dense_buf[:n_d, 1], "sticking": dense_buf[:n_d, 2] > 0}
    elif "strobe" in outs or "dense" in outs:
        import xarray as xr

        attrs = {"a": a, "Omega": Omega, "eta": eta}
        if "strobe" in outs:
            n_idx = st_first + np.arange(n_st)
            t_st = (2 * math.pi * n_idx + strobe_phase - phase0) / Omega
            traj.strobe = xr.Dataset(
                {"x": ("n", st_buf[:n_st, 0], {"long_name": "position at the section",
                                                "units": "1"}),
                 "v": ("n", st_buf[:n_st, 1], {"long_name": "velocity at the section",
                                                "units": "1"})},
                coords={"n": ("n", n_idx, {"long_name": "forcing period index",
                                           "units": "1"}),
                        "t": ("n", t_st, {"long_name": "dimensionless time", "units": "1"})},
                attrs={**attrs, "strobe_phase": strobe_phase})
        if "dense" in outs:
            traj.dense = xr.Dataset(
                {"x": ("t", dense_buf[:n_d, 0], {"long_name": "position x/x_s",
                                                  "units": "1"}),
                 "v": ("t", dense_buf[:n_d, 1], {"long_name": "velocity v/(omega x_s)",
                                                  "units": "1"}),
                 "sticking": ("t", dense_buf[:n_d, 2].astype(bool),
                              {"long_name": "block sticks to the support"})},
                coords={"t": ("t", dense_t[:n_d], {"long_name": "dimensionless time tau",
                                                    "units": "1"})},
                attrs=attrs)
    return traj
