"""The extended model of the paper's equation (1): a dashpot and a moving spring support.

Dimensionless (``docs/physics.md``, "Beyond the paper")::

    x'' + 2 zeta (x' - x_A') + (x - x_A) = f,   x_A = a_A sin(Omega_A tau + phi_A),

with the base ``x_B = a sin(Omega tau + phase0)`` and the modified Coulomb law
unchanged.  ``zeta = 0, a_A = 0`` is the paper's model: :func:`stickslip.simulate`
and :func:`stickslip.classify` then run today's kernels and only dispatch here
otherwise.  The compiled kernel (``_damped_engine``) is imported -- and compiled on
first use -- only by the functions of this module.
"""

from __future__ import annotations

import math

import numpy as np

from .params import (
    ParameterError,
    validate_extended,
    validate_finite,
    validate_model,
    validate_phase,
    validate_positive,
)

__all__ = ["simulate_extended", "run_sweep_extended", "classify_extended",
           "classify_batch_extended", "extended_attrs"]


def _kernel():
    from . import _damped_engine

    return _damped_engine


def _omega_a(Omega, Omega_A):
    return Omega if Omega_A is None else Omega_A


def extended_attrs(zeta, a_A, Omega_A, phi_A):
    """Dataset attributes that record the extended model's parameters."""
    return {"zeta": float(zeta), "a_A": float(a_A), "Omega_A": float(Omega_A),
            "phi_A": float(phi_A)}


def simulate_extended(a, Omega, eta, t_end, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0,
                      x0=0.0, v0=0.0, transient=0.0, phase0=0.0, start_sliding=None,
                      sample_times=None, dt=None, strobe_phase=None, outputs=None,
                      root_tol=None, max_events=None, max_stored_events=10_000_000,
                      as_xarray=True):
    """Simulate the extended model exactly from ``tau = 0`` to ``t_end``.

    Parameters
    ----------
    a, Omega, eta, t_end, x0, v0, transient, phase0, start_sliding, sample_times, dt,
    strobe_phase, outputs, root_tol, max_events, max_stored_events, as_xarray
        As in :func:`stickslip.simulate`.
    zeta : float
        Damping ratio ``c / (2 sqrt(k m))`` of the dashpot beside the spring, ``>= 0``.
    a_A : float
        Amplitude of the spring support A in ``x_s``, ``>= 0``.
    Omega_A : float, optional
        Its frequency ratio ``omega_A / omega`` (``> 0``; default ``Omega``).
    phi_A : float
        Its phase at ``tau = 0``, in ``[0, 2 pi)``.

    Returns
    -------
    Trajectory
        The type :func:`stickslip.simulate` returns; ``attrs`` holds the extended
        parameters.

    Raises
    ------
    ParameterError
        A parameter outside its range (named in the message), before any work.
    EventBudgetExceeded, SimulationError
        The run could not reach ``t_end`` (see the message).
    """
    from . import _engine as eng
    from . import trajectory as tj

    root_tol = tj.DEFAULT_ROOT_TOL if root_tol is None else root_tol
    max_events = tj.DEFAULT_MAX_EVENTS if max_events is None else max_events
    a, Omega, eta = (float(v) for v in validate_model(a, Omega, eta))
    Omega_A = _omega_a(Omega, Omega_A)
    zeta, a_A, Omega_A, phi_A = (float(v) for v in validate_extended(zeta, a_A, Omega_A,
                                                                      phi_A))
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
    outs = set(outputs)
    if outs - tj.OUTPUTS:
        raise ParameterError(f"outputs: unknown {sorted(outs - tj.OUTPUTS)}; allowed: "
                             f"{sorted(tj.OUTPUTS)}")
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
    k_end, th_end = tj._split(phase0 + Omega * t_end)
    k_rec, th_rec = tj._split(phase0 + Omega * transient)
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
        st_buf = np.zeros((0, 2))

    kern = _kernel()
    cap = 1024 if "events" in outs else 0
    cap_se = 1024 if "slide_ends" in outs else 0
    while True:
        ev_buf = np.zeros((cap, 4))
        se_buf = np.zeros((cap_se, 3))
        dense_buf = np.zeros((dense_t.size, 3))
        final = np.zeros(eng.N_FINAL)
        status, n_ev, n_se, n_st, n_d = kern.run_point_ext(
            a, Omega, eta, zeta, a_A, Omega_A, phi_A, x0, v0, phase0, sig_start, k_end, th_end,
            k_rec, th_rec, root_tol, int(max_events), ev_buf, se_buf, strobe_phase, st_buf,
            dense_t, dense_buf, final, np.zeros((0, 2, 2)), np.zeros((0, 3)))
        if n_ev <= cap and n_se <= cap_se:
            break
        if max(n_ev, n_se) > max_stored_events:
            raise tj.SimulationError(
                f"{max(n_ev, n_se)} events in the window exceed max_stored_events="
                f"{max_stored_events}; shorten the window (transient) or raise the limit")
        cap = n_ev if cap else 0
        cap_se = n_se if cap_se else 0

    where = (f"(a={a}, Omega={Omega}, eta={eta}, zeta={zeta}, a_A={a_A}, Omega_A={Omega_A}, "
             f"stopped at t={final[eng.FINAL_T]:.6g})")
    if status == eng.RUN_EVENT_BUDGET:
        raise tj.EventBudgetExceeded(
            f"event budget max_events={max_events} spent before t_end={t_end} {where}")
    if status == eng.RUN_DEGENERATE:
        raise tj.SimulationError(
            f"v_rel stays identically zero while sliding is required, or a sticking phase "
            f"touches |f_req| = 1 to higher order (degenerate) {where}")

    events = tj.event_records(ev_buf, n_ev)
    final_state = {
        "t": float(final[eng.FINAL_T]), "x": float(final[eng.FINAL_X]),
        "v": float(final[eng.FINAL_V]),
        "phase": "stick" if final[eng.FINAL_PHASE] == eng.PHASE_STICK else "slide",
        "sign": float(final[eng.FINAL_SIGN]),
    }
    ext = extended_attrs(zeta, a_A, Omega_A, phi_A)
    traj = tj.Trajectory(
        a=a, Omega=Omega, eta=eta, t_end=t_end, transient=transient, events=events,
        stuck_forever=status == eng.RUN_STUCK_FOREVER, final_state=final_state,
        status=tj.RUN_STATUS[status], n_events=int(final[eng.FINAL_EVENTS]),
        n_vrel_evals=int(final[eng.FINAL_EVALS]), attrs=dict(ext))
    if "slide_ends" in outs:
        se = np.zeros(n_se, dtype=[("t", "f8"), ("x", "f8"), ("sticks", "?")])
        se["t"] = se_buf[:n_se, 0]
        se["x"] = se_buf[:n_se, 1]
        se["sticks"] = se_buf[:n_se, 2] == eng.EV_STICK_START
        traj.slide_ends = se
    strobe = dense = None
    if "strobe" in outs:
        n_idx = st_first + np.arange(n_st)
        strobe = {"n": n_idx, "t": (2 * math.pi * n_idx + strobe_phase - phase0) / Omega,
                  "x": st_buf[:n_st, 0], "v": st_buf[:n_st, 1]}
    if "dense" in outs:
        dense = {"t": dense_t[:n_d], "x": dense_buf[:n_d, 0], "v": dense_buf[:n_d, 1],
                 "sticking": dense_buf[:n_d, 2] > 0}
    if as_xarray and (strobe is not None or dense is not None):
        import xarray as xr

        attrs = {"a": a, "Omega": Omega, "eta": eta, **ext}
        if strobe is not None:
            strobe = xr.Dataset(
                {"x": ("n", strobe["x"], {"long_name": "position at the section",
                                          "units": "1"}),
                 "v": ("n", strobe["v"], {"long_name": "velocity at the section",
                                          "units": "1"})},
                coords={"n": ("n", strobe["n"], {"long_name": "forcing period index",
                                                 "units": "1"}),
                        "t": ("n", strobe["t"], {"long_name": "dimensionless time",
                                                 "units": "1"})},
                attrs={**attrs, "strobe_phase": strobe_phase})
        if dense is not None:
            dense = xr.Dataset(
                {"x": ("t", dense["x"], {"long_name": "position x/x_s", "units": "1"}),
                 "v": ("t", dense["v"], {"long_name": "velocity v/(omega x_s)",
                                         "units": "1"}),
                 "sticking": ("t", dense["sticking"],
                              {"long_name": "block sticks to the support"})},
                coords={"t": ("t", dense["t"], {"long_name": "dimensionless time tau",
                                                "units": "1"})},
                attrs=attrs)
    traj.strobe = strobe
    traj.dense = dense
    return traj


def run_sweep_extended(a, Omega, eta, *, n_transient, n_record, zeta=0.0, a_A=0.0,
                       Omega_A=None, phi_A=0.0, x0=0.0, v0=0.0, outputs=("slide_ends",),
                       strobe_phase=0.0, root_tol=None, max_events_per_period=100_000,
                       max_slide_ends_per_period=None, threads=None, phase0=0.0):
    """:func:`stickslip.sweep.run_sweep` for the extended model (same outputs).

    ``zeta``, ``a_A``, ``Omega_A`` (default: ``Omega`` of each point), ``phi_A``
    and ``phase0`` (the base's phase at tau = 0; the window counts whole forcing
    periods from forcing phase 0, as in ``run_sweep``) broadcast with the other
    parameters.

    Raises
    ------
    ParameterError
        A parameter outside its range (named in the message).
    """
    from . import _engine as eng
    from . import sweep as sw
    from .trajectory import DEFAULT_ROOT_TOL

    root_tol = DEFAULT_ROOT_TOL if root_tol is None else root_tol
    if max_slide_ends_per_period is None:
        max_slide_ends_per_period = sw.DEFAULT_MAX_SLIDE_ENDS_PER_PERIOD
    if Omega_A is None:
        Omega_A = Omega
    arrs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in
                                 (a, Omega, eta, zeta, a_A, Omega_A, phi_A, x0, v0, phase0)))
    a, Omega, eta, zeta, a_A, Omega_A, phi_A, x0, v0, phase0 = (
        np.ascontiguousarray(v.ravel()) for v in arrs)
    validate_model(a, Omega, eta)
    validate_phase("phase0", phase0)
    validate_extended(zeta, a_A, Omega_A, phi_A)
    n_transient, n_record, outs = sw._check_run(x0, v0, n_transient, n_record, outputs,
                                                strobe_phase)
    buf = sw._allocate(a.size, n_record, outs, max_slide_ends_per_period)
    k_end = n_transient + n_record
    win = eng.Window(k_end, 0.0, n_transient, 0.0, float(strobe_phase))
    kern = _kernel()
    sw._launch(kern.run_batch_ext, kern.run_batch_ext_serial, threads, a, Omega, eta, zeta,
               a_A, Omega_A, phi_A, x0, v0, phase0, win, root_tol,
               max_events_per_period * k_end, buf)
    return sw._batch_records(buf, outs)


def _deprecated(name, target):
    import warnings

    warnings.warn(f"stickslip.damped.{name} is deprecated: stickslip.{target} settles the "
                  f"extended model itself (pass zeta, a_A, Omega_A, phi_A or a System)",
                  DeprecationWarning, stacklevel=3)


def classify_extended(a, Omega, eta, **kw):
    """Deprecated alias of :func:`stickslip.classify` (which settles the extended model).

    Keywords given as None take :func:`stickslip.classify`'s defaults.
    """
    from .classification import classify

    _deprecated("classify_extended", "classify")
    return classify(a, Omega, eta, **{k: v for k, v in kw.items() if v is not None})


def classify_batch_extended(a, Omega, eta, **kw):
    """Deprecated alias of :func:`stickslip.classify_batch`.

    Keywords given as None take :func:`stickslip.classify_batch`'s defaults.
    """
    from .classification import classify_batch

    _deprecated("classify_batch_extended", "classify_batch")
    return classify_batch(a, Omega, eta, **{k: v for k, v in kw.items() if v is not None})
