"""The exact response of a building on a friction base to a recorded ground motion.

:func:`building_response` runs a :class:`stickslip.Building` (SI) through the exact
multi-contact solver (:func:`stickslip.solve.multi_run.run_multi_contact`, dimensionless:
``tau = omega_1 t``, lengths in ``g / omega_1^2``, see :mod:`stickslip.model.building`)
and returns its peaks, residual, stick counts and energies as a CF Dataset in SI units.
The ground acceleration is linear between samples, returns linearly to zero over one
step after the last and is zero afterwards; the run goes on until every contact sticks
for good (``docs/building.md``).
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.building import Building
from stickslip.model.params import ParameterError
from .io import G_STANDARD
from .response import RecordSimulationError, as_record

__all__ = ["building_response", "building_run", "rest_time", "DEFAULT_MAX_POST_TIME",
           "BASE_FLOOR", "EVENT_NAMES"]

#: the default of ``max_post_time``: seconds after the record for every contact to stick
#: for good
DEFAULT_MAX_POST_TIME = 600.0
#: the kinds of event (``event_kind``), by code
EVENT_NAMES = ("stick_start", "stick_end", "reversal")
#: the index of the base slab along the ``floor`` dimension (floor ``i >= 0`` is the one
#: above storey ``i``)
BASE_FLOOR = -1


def _runner():
    """The exact multi-contact runner (imported when a run is asked for)."""
    from stickslip.solve.multi_run import run_multi_contact

    return run_multi_contact


def _peak_rows(building):
    """The peak quantities ``Q = Dq q + Dv v + Da q'' + dg a_g`` (dimensionless rows).

    In order: the base displacement ``u_b``; the drift of each storey ``x_i - x_{i-1}``;
    the absolute acceleration of the base slab and of each floor ``q''_i + a_g``; the
    base shear ``sum_{i >= 1} m_i (q''_i + a_g)`` (over ``M_tot g``: the floors, not the
    base slab).
    """
    n = building.n_storeys
    N = n + 1
    m = building.dimensionless().mass
    nq = 1 + n + N + 1
    Dq, Dv, Da, dg = (np.zeros((nq, N)), np.zeros((nq, N)), np.zeros((nq, N)),
                      np.zeros(nq))
    Dq[0, 0] = 1.0
    for j in range(n):
        Dq[1 + j, j + 1], Dq[1 + j, j] = 1.0, -1.0
    Da[1 + n:1 + n + N] = np.eye(N)
    dg[1 + n:1 + n + N] = 1.0
    Da[-1, 1:] = m[1:]
    dg[-1] = m[1:].sum()
    return {"Dq": Dq, "Dv": Dv, "Da": Da, "dg": dg}


def _check_options(building, dt, max_post_time, max_events):
    if not isinstance(building, Building):
        raise ParameterError(f"building must be a stickslip.Building, got "
                             f"{type(building).__name__}")
    if building.mu <= 0:
        raise ParameterError(f"building.mu must be > 0 under a record (a frictionless base "
                             f"never comes to rest for good), got {building.mu!r}")
    out = []
    for name, value in (("dt", dt), ("max_post_time", max_post_time)):
        if value is None:
            out.append(None)
            continue
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} must be a finite number of seconds > 0, got "
                                 f"{value!r}") from None
        if not (math.isfinite(v) and v > 0):
            raise ParameterError(f"{name} must be a finite number of seconds > 0, got "
                                 f"{value!r}")
        out.append(v)
    if max_events is not None and (isinstance(max_events, bool) or not isinstance(
            max_events, (int, np.integer)) or max_events < 1):
        raise ParameterError(f"max_events must be an integer >= 1 or None, got "
                             f"{max_events!r}")
    return out[0], DEFAULT_MAX_POST_TIME if out[1] is None else out[1]


def building_run(record, building, *, sample_times=None, max_post_time=None,
                 max_events=None):
    """One exact run in dimensionless form (for tests and benchmarks).

    Parameters
    ----------
    record : Record or path or name
        The ground motion.
    building : Building
        The building.
    sample_times : array_like, optional
        Times of a dense history (s).
    max_post_time : float, optional
        Seconds after the record's end for every contact to stick for good
        (default :data:`DEFAULT_MAX_POST_TIME`).
    max_events : int, optional
        The event budget (default: the runner's).

    Returns
    -------
    MultiContactRun
        The runner's result, dimensionless (times in ``1 / omega_1``).

    Raises
    ------
    ParameterError
        An input out of range, or an unreadable record.
    """
    record = as_record(record)
    _, post = _check_options(building, None, max_post_time, max_events)
    dl = building.dimensionless()
    w = building.omega_ref
    t_record = record.npts * record.dt  # the appended zero sample
    st = None if sample_times is None else np.asarray(sample_times, dtype=np.float64) * w
    return _runner()(dl.mass, dl.K, dl.C, dl.G, dl.f_kin, dl.f_static,
                     record=np.asarray(record.acceleration, dtype=np.float64) / G_STANDARD,
                     h_rec=w * record.dt, t_end=w * (t_record + post),
                     outputs=_peak_rows(building), sample_times=st, max_events=max_events)


#: what to do about a run that ended on each status (the runner's status names)
_REMEDY = {"event_budget": "raise max_events",
           "root_budget": "a root search ran out of its budget",
           "step_budget": "the flow ran out of its step budget",
           "degenerate": "a degenerate state: please report the building and the record",
           "too_many_at_rest": "too many contacts at rest at one instant"}


def _raise_unfinished(run, record, post):
    if run.status == 0 and run.rested:
        return
    why = (f"no rest within max_post_time = {post:g} s after the record" if run.status == 0
           else _REMEDY.get(run.status_name, "see the runner's status"))
    raise RecordSimulationError(
        f"{record.source or record.name}: the building's run ended on "
        f"'{run.status_name}' before every contact came to rest for good ({why})")


def building_response(record, building, *, dt=None, max_post_time=None, max_events=None):
    """Exact response of a building on a friction base to a ground-motion record.

    Parameters
    ----------
    record : Record or path
        The ground motion: a :class:`stickslip.Record`, a file, or a name of
        :data:`stickslip.records.NAMED_RECORDS` (``"el_centro"``, ...).
    building : Building
        The building (:class:`stickslip.Building`, with ``mu > 0``).
    dt : float, optional
        Step of the time histories (s), from 0 to the later of the record's end and the
        instant every contact sticks for good.
    max_post_time : float, optional
        Seconds after the record within which every contact must stick for good
        (default :data:`DEFAULT_MAX_POST_TIME`, 600 s).
    max_events : int, optional
        The event budget (default: the runner's).

    Returns
    -------
    xarray.Dataset
        CF, SI units.  Along ``storey`` (0 the lowest), ``floor`` (``-1`` the base slab,
        ``i`` the floor above storey ``i``) and ``damper``: ``peak_base_displacement``
        (m, max ``|u_b|`` relative to the ground), ``residual_base_displacement`` (m,
        signed), ``peak_drift(storey)`` (m), ``peak_floor_acceleration(floor)``
        (m s-2, absolute), ``peak_base_shear`` (N, max ``|sum_i m_i a_i|`` over the
        floors above the base slab, absolute accelerations), the times of the peaks,
        ``rest_time`` (s, the last stick start), ``run_end_time`` (s, where the run
        proved the rest: the damping and final energies are taken there),
        ``n_stick_starts`` (the base's), ``n_damper_stick_starts
        (damper)``, ``input_energy`` (J, relative: ``-int a_g 1^T M q' dt``),
        ``base_friction_energy``, ``damper_friction_energy(damper)``,
        ``damping_energy``, ``final_kinetic_energy``, ``final_strain_energy``,
        ``gross_input_energy`` and ``energy_balance_residual`` (input minus the rest,
        over the gross input); the events along ``event`` (``event_time``,
        ``event_contact``, 0 the base and ``k`` damper ``k - 1``, ``event_kind``,
        ``event_displacement``); with ``dt`` along ``time``: ``base_displacement``,
        ``drift``, ``floor_acceleration`` (absolute), ``base_shear``,
        ``base_friction_force`` (N, on the slab), ``base_sticking``, ``damper_force``,
        ``damper_sticking`` and ``ground_acceleration``.  Peaks are maxima over
        continuous time.

    Raises
    ------
    ParameterError
        An input out of range (named, with its range), or an unreadable record
        (:class:`stickslip.records.RecordError`).
    RecordSimulationError
        The run ended on a budget (events, roots, ``max_post_time``) before every
        contact came to rest for good.
    """
    record = as_record(record)
    dt, post = _check_options(building, dt, max_post_time, max_events)
    t_record = record.npts * record.dt

    def grid(t_last):
        return None if dt is None else dt * np.arange(int(math.floor(t_last / dt + 1e-9)) + 1)

    times = grid(t_record)
    run = building_run(record, building, sample_times=times, max_post_time=post,
                       max_events=max_events)
    _raise_unfinished(run, record, post)
    t_rest = rest_time(run) / building.omega_ref
    if dt is not None and t_rest > t_record:  # the history runs on to the rest
        times = grid(t_rest)
        run = building_run(record, building, sample_times=times, max_post_time=post,
                           max_events=max_events)
        _raise_unfinished(run, record, post)
    return _dataset(run, record, building, times, post)


def rest_time(run):
    """The time (dimensionless) from which every contact sticks for good: the last event.

    The run ends later, where the rest certificate first holds; with no event at all
    (nothing ever slid) it is 0.
    """
    return float(run.events["t"][-1]) if len(run.events) else 0.0


def _var(dims, value, units, long_name, **extra):
    import xarray as xr

    return xr.Variable(dims, value, {"units": units, "long_name": long_name, **extra})


def _dataset(run, record, b, times, post):
    """The CF dataset of a run (SI), see :func:`building_response`."""
    import xarray as xr

    n, N, nd = b.n_storeys, b.n_dof, len(b.dampers)
    L, A, F, E = b.length_scale, b.acceleration_scale, b.force_scale, b.energy_scale
    w = b.omega_ref
    P = np.asarray(run.peaks, dtype=np.float64)
    Pt = np.asarray(run.peak_times, dtype=np.float64) / w
    i_fa, i_sh = 1 + n, 1 + n + N
    stick = np.asarray(run.n_stick_starts, dtype=np.int64)
    e_fr = np.asarray(run.energy_friction, dtype=np.float64) * E
    e_in, e_damp = float(run.energy_input) * E, float(run.energy_damping) * E
    e_kin, e_str = float(run.energy_kinetic_final) * E, float(run.energy_strain_final) * E
    e_gross = float(run.energy_gross) * E
    resid = (e_in - e_damp - e_fr.sum() - e_kin - e_str) / max(e_gross, abs(e_in), 1e-300)
    data = {
        "peak_base_displacement": _var((), P[0] * L, "m",
                                       "largest |u_b|, the base slab's displacement relative "
                                       "to the ground"),
        "time_of_peak_base_displacement": _var((), Pt[0], "s",
                                               "time of the largest |u_b|"),
        "residual_base_displacement": _var((), float(run.q[0]) * L, "m",
                                           "u_b at which the base comes to rest for good "
                                           "(signed, relative to the ground)"),
        "rest_time": _var((), rest_time(run) / w, "s",
                          "time from which every contact sticks for good (the last stick "
                          "start)"),
        "run_end_time": _var((), float(run.t_rest) / w, "s",
                             "time the run ended, proven at rest for good (the final and "
                             "damping energies are taken there)"),
        "peak_drift": _var(("storey",), P[1:1 + n] * L, "m",
                           "largest |x_i - x_{i-1}|, the storey's drift"),
        "time_of_peak_drift": _var(("storey",), Pt[1:1 + n], "s",
                                   "time of the largest drift"),
        "peak_floor_acceleration": _var(("floor",), P[i_fa:i_sh] * A, "m s-2",
                                        "largest absolute acceleration of the floor "
                                        "(floor -1: the base slab)"),
        "time_of_peak_floor_acceleration": _var(("floor",), Pt[i_fa:i_sh], "s",
                                                "time of the largest absolute floor "
                                                "acceleration"),
        "peak_base_shear": _var((), P[i_sh] * F, "N",
                                "largest |sum_i m_i a_i| over the floors above the base "
                                "slab (a_i absolute)"),
        "time_of_peak_base_shear": _var((), Pt[i_sh], "s", "time of the largest base shear"),
        "n_stick_starts": _var((), np.int64(stick[0]), "1",
                               "number of stick starts of the base slider"),
        "n_damper_stick_starts": _var(("damper",), stick[1:], "1",
                                      "number of stick starts of the damper"),
        "input_energy": _var((), e_in, "J",
                             "input energy (relative: -int a_g 1^T M q' dt)"),
        "base_friction_energy": _var((), e_fr[0], "J",
                                     "energy dissipated by the base slider's friction"),
        "damper_friction_energy": _var(("damper",), e_fr[1:], "J",
                                       "energy dissipated by the damper's friction"),
        "damping_energy": _var((), e_damp, "J",
                               "energy dissipated by viscous damping (storeys and base "
                               "dashpot)"),
        "final_kinetic_energy": _var((), e_kin, "J", "kinetic energy at the end of the run"),
        "final_strain_energy": _var((), e_str, "J",
                                    "strain energy (storeys, base spring) at the end of the "
                                    "run"),
        "gross_input_energy": _var((), e_gross, "J",
                                   "sum of |input energy| over phases and sample intervals "
                                   "(the scale of the balance's rounding)"),
        "energy_balance_residual": _var((), resid, "1",
                                        "(input - damping - friction - final kinetic - final "
                                        "strain) / gross input"),
        "damper_storey": _var(("damper",), np.array([d[0] for d in b.dampers], np.int64),
                              "1", "storey of the damper (0 the first above the base)"),
        "damper_slip_force": _var(("damper",), np.array([d[1] for d in b.dampers], float),
                                  "N", "kinetic slip force of the damper"),
        "damper_static_slip_force": _var(("damper",),
                                         np.array([d[2] for d in b.dampers], float), "N",
                                         "static slip force of the damper"),
    }
    ev = run.events
    data["event_time"] = _var(("event",), np.asarray(ev["t"], float) / w, "s",
                              "time of the event")
    data["event_contact"] = _var(("event",), np.asarray(ev["element"], np.int64), "1",
                                 "contact of the event (0 the base slider, k the damper "
                                 "k - 1)")
    data["event_kind"] = _var(("event",), np.asarray(ev["kind"], np.int8), "1",
                              "kind of event", flag_values=np.arange(3, dtype=np.int8),
                              flag_meanings=" ".join(EVENT_NAMES))
    data["event_displacement"] = _var(("event",), np.asarray(ev["displacement"], float) * L,
                                      "m", "the contact's relative displacement at the event "
                                      "(u_b for the base, the storey's drift for a damper)")
    coords = {
        "storey": _var(("storey",), np.arange(n, dtype=np.int64), "1",
                       "storey index (0 the first above the base)"),
        "floor": _var(("floor",), np.arange(-1, n, dtype=np.int64), "1",
                      "floor index (-1 the base slab, i the floor above storey i)"),
        "damper": _var(("damper",), np.arange(nd, dtype=np.int64), "1", "damper index"),
    }
    if times is not None:
        coords["time"] = _var(("time",), times, "s", "time", standard_name="time")
        data.update(_histories(run, record, b, times))
    attrs = {
        "Conventions": "CF-1.8",
        "title": f"exact response of a {n}-storey building on a friction base to "
                 f"{record.name}",
        "record": record.name, "record_source": str(record.source),
        "record_dt": record.dt, "record_npts": record.npts,
        "record_end_time": record.npts * record.dt,
        "masses": np.array(b.masses), "stiffnesses": np.array(b.stiffnesses),
        "damping": np.array(b.damping), "base_mass": b.base_mass,
        "base_period": -1.0 if b.base_period is None else b.base_period,
        "mu": b.mu, "mu_static": b.mu_static, "base_zeta": b.base_zeta,
        "total_mass": b.total_mass, "fixed_base_periods": np.array(b.fixed_base_periods),
        "building": repr(b), "g": G_STANDARD, "omega_ref": w,
        "length_scale": L, "max_post_time": post,
        "rested": np.int8(bool(run.rested)), "status": str(run.status_name),
        "comment": "SI units. base_period -1: a flat slider without spring. Dimensionless "
                   "core: tau = omega_ref t (omega_ref the fixed-base fundamental circular "
                   "frequency), lengths in g / omega_ref^2.",
        "source": "stickslip.records (exact multi-contact phases, event-driven)",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _histories(run, record, b, times):
    """The time histories along ``time`` (SI) from the runner's dense samples."""
    from .response import ground_acceleration

    d = run.dense
    L, A, F = b.length_scale, b.acceleration_scale, b.force_scale
    q = np.asarray(d["q"], dtype=np.float64)  # (time, N)
    a_abs = np.asarray(d["a_abs"], dtype=np.float64)
    m = b.dimensionless().mass
    drift = q[:, 1:] - q[:, :-1]
    force = np.asarray(d["force"], dtype=np.float64)  # (time, n_c), on the upper side
    sticking = (np.asarray(d["phase"]) == 0).astype(np.int8)  # 0 stuck, +-1 sliding
    flags = {"flag_values": np.array([0, 1], dtype=np.int8),
             "flag_meanings": "sliding sticking"}
    return {
        "base_displacement": _var(("time",), q[:, 0] * L, "m",
                                  "u_b, the base slab's displacement relative to the ground"),
        "drift": _var(("time", "storey"), drift * L, "m", "storey drift x_i - x_{i-1}"),
        "floor_acceleration": _var(("time", "floor"), a_abs * A, "m s-2",
                                   "absolute floor acceleration (floor -1: the base slab)"),
        "base_shear": _var(("time",), a_abs[:, 1:] @ m[1:] * F, "N",
                           "sum_i m_i a_i over the floors above the base slab"),
        "base_friction_force": _var(("time",), force[:, 0] * F, "N",
                                    "friction force of the slider on the base slab"),
        "base_sticking": _var(("time",), sticking[:, 0], "1", "the base slider sticking",
                              **flags),
        "damper_force": _var(("time", "damper"), force[:, 1:] * F, "N",
                             "friction force of the damper on the floor above it"),
        "damper_sticking": _var(("time", "damper"), sticking[:, 1:], "1", "the damper "
                                "sticking", **flags),
        "ground_acceleration": _var(("time",), ground_acceleration(record, times), "m s-2",
                                    "ground acceleration (linear between samples)"),
    }

