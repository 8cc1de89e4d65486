"""The exact response of a sliding isolator (or a friction belt) to a recorded ground motion.

Physical model (``docs/records.md``): a mass ``m`` on a spring ``k`` (period
``T = 2 pi sqrt(m/k)``), a dashpot (damping ratio ``zeta``) and a dry-friction surface
with kinetic and static coefficients ``mu <= mu_static``.  The ground acceleration
``a_g`` is linear between samples and zero after the record.

* ``configuration="isolator"``: spring, dashpot and friction surface on the ground,
  ``u'' + 2 zeta omega u' + omega^2 u = -a_g + F/m`` for ``u = x - x_g``;
* ``configuration="belt"``: the friction surface moves with the ground, the spring and
  dashpot are anchored to a fixed frame (eq. (1) with ``x_A = 0``, ``x_B = x_g``), and
  ``u = x - x_g`` is the slip relative to the surface.

Dimensionless core: ``tau = omega t``, lengths in ``x_s = mu_s g / omega^2``,
``eta = mu / mu_s``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stickslip.model.params import ParameterError
from .io import G_STANDARD, Record, RecordError, read_record
from .event_buffers import run_with_event_buffers

__all__ = ["isolator_response", "record_run", "RecordRun", "RecordSimulationError",
           "CONFIGURATIONS", "EVENT_NAMES"]

CONFIGURATIONS = ("isolator", "belt")
EVENT_NAMES = ("stick_start", "stick_end", "reversal")
STATUS_NAMES = ("rest", "event_budget", "post_record_budget", "search_budget",
                "degenerate", "nonfinite", "interval_event_budget")
DEFAULT_ROOT_TOL = 1e-13
H_POST = 1.0  # interval length after the record (tau): a few per free half-cycle
DEFAULT_MAX_POST = 2_000_000  # intervals after the record (~3e5 free periods)


class RecordSimulationError(RuntimeError):
    """A run ended on a budget (events, post-record time) or a degenerate state."""


@dataclass
class RecordRun:
    """Raw dimensionless output of one kernel run (see :func:`record_run`)."""

    status: int
    omega: float
    x_s: float
    eta: float
    tau_end: float
    event_tau: np.ndarray
    event_y: np.ndarray
    event_kind: np.ndarray
    res: np.ndarray
    samples: np.ndarray

    @property
    def status_name(self):
        return STATUS_NAMES[self.status]


def _check_real(name, value, cond, rng):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(v) or not cond(v):
        raise ParameterError(f"{name} must be {rng}, got {value!r}")
    return v


def as_record(record):
    """``record`` itself, or the record read from a path.

    Raises
    ------
    ParameterError
        If it is neither a :class:`Record` nor a path.
    RecordError
        If the file cannot be read as a record (see :func:`read_record`).
    """
    if isinstance(record, (str, bytes)) or hasattr(record, "__fspath__"):
        record = read_record(record)
    if not isinstance(record, Record):
        raise ParameterError(f"record must be a stickslip Record or a path, got "
                             f"{type(record).__name__}")
    return record


def _validate(record, period, mu, mu_static, zeta, configuration, dt):
    record = as_record(record)
    period = _check_real("period", period, lambda v: v > 0, "a finite number > 0 (s)")
    mu = _check_real("mu", mu, lambda v: v > 0, "a finite number > 0")
    if mu_static is None:
        mu_static = mu
    mu_static = _check_real("mu_static", mu_static, lambda v: v >= mu,
                            f"a finite number >= mu = {mu!r}")
    zeta = _check_real("zeta", zeta, lambda v: v >= 0, "a finite number >= 0")
    if configuration not in CONFIGURATIONS:
        raise ParameterError(f"configuration must be one of {CONFIGURATIONS}, got "
                             f"{configuration!r}")
    if dt is not None:
        dt = _check_real("dt", dt, lambda v: v > 0, "a finite number > 0 (s)")
    return record, period, mu, mu_static, zeta, configuration, dt


def forcing_coefficients(acc_dimless, h, zeta, configuration):
    """Per-interval cubic coefficients of the forcing ``F`` and support displacement ``X``.

    ``acc_dimless`` are the samples ``A_k = a_k / (mu_s g)`` with a zero appended (the
    acceleration returns linearly to zero over one step after the last sample).
    Isolator: ``F = -A(s)``, ``X = 0``.  Belt: ``X'' = A(s)``, ``X'``, ``X`` by exact
    integration from rest, ``F = -X'' - 2 zeta X' - X``.  Returns ``coef, xcoef,
    f_post, x_post, jump`` (the forcing and support displacement after the record,
    and the increment of ``y' = x' - X'`` when the support stops).
    """
    a = np.asarray(acc_dimless, dtype=np.float64)
    n = a.size - 1
    ak = a[:-1]
    da = a[1:] - ak
    coef = np.zeros((n, 4))
    xcoef = np.zeros((n, 4))
    if configuration == "isolator":
        coef[:, 0] = -ak
        coef[:, 1] = -da / h
        return coef, xcoef, 0.0, 0.0, 0.0
    # exact integration of the piecewise-linear acceleration from rest
    dv = h * (ak + 0.5 * da)
    v = np.concatenate(([0.0], np.cumsum(dv)))
    vk = v[:-1]
    dx = h * vk + h * h * (ak / 2.0 + da / 6.0)
    x = np.concatenate(([0.0], np.cumsum(dx)))
    xk = x[:-1]
    xcoef[:, 0] = xk
    xcoef[:, 1] = vk
    xcoef[:, 2] = ak / 2.0
    xcoef[:, 3] = da / (6.0 * h)
    coef[:, 0] = -ak - 2.0 * zeta * vk - xk
    coef[:, 1] = -da / h - 2.0 * zeta * ak - vk
    coef[:, 2] = -zeta * da / h - ak / 2.0
    coef[:, 3] = -da / (6.0 * h)
    return coef, xcoef, -float(x[-1]), float(x[-1]), float(v[-1])


def record_run(record, period, mu, mu_static=None, zeta=0.0, configuration="isolator",
               sample_times=None, energy=True, root_tol=DEFAULT_ROOT_TOL, max_events=None,
               max_post=DEFAULT_MAX_POST):
    """One kernel run in dimensionless form (for tests and benchmarks).

    ``sample_times`` are in s.  Returns a :class:`RecordRun`; inputs are validated as
    in :func:`isolator_response`.

    Raises
    ------
    ParameterError
        An input out of range.
    """
    from . import _kernel as K

    record, period, mu, mu_static, zeta, configuration, _ = _validate(
        record, period, mu, mu_static, zeta, configuration, None)
    omega = 2.0 * math.pi / period
    eta = mu / mu_static
    scale_a = mu_static * G_STANDARD  # omega^2 x_s: the acceleration unit
    x_s = scale_a / (omega * omega)
    h = omega * record.dt
    acc = np.concatenate((record.acceleration / scale_a, [0.0]))
    coef, xcoef, f_post, x_post, jump = forcing_coefficients(acc, h, zeta, configuration)
    kappa = 1.0 if configuration == "isolator" else 0.0
    if sample_times is None:
        st = np.zeros(0)
    else:
        st = np.ascontiguousarray(np.asarray(sample_times, dtype=np.float64) * omega)
    samples = np.zeros((st.size, 4))
    res = np.zeros(K.N_RES)
    prm = np.zeros(K.N_P)
    status, n_ev, ev_t, ev_y, ev_k = run_with_event_buffers(
        lambda ev_t, ev_y, ev_k: K.run_record(
            coef, xcoef, h, kappa, f_post, x_post, jump, H_POST, int(max_post), eta, zeta,
            root_tol, bool(energy), st, samples, ev_t, ev_y, ev_k, res, prm),
        max_events, record.npts, K.ST_EVENT_BUDGET)
    return RecordRun(status=int(status), omega=omega, x_s=x_s, eta=eta,
                     tau_end=coef.shape[0] * h, event_tau=ev_t[:n_ev].copy(),
                     event_y=ev_y[:n_ev].copy(), event_kind=ev_k[:n_ev].copy(),
                     res=res.copy(), samples=samples)


def _raise_status(run, record):
    if run.status != 0:
        raise RecordSimulationError(
            f"{record.source or record.name}: the run ended on '{run.status_name}' "
            "before the mass came to rest for ever (raise max_events / max_post)")


def isolator_response(record, period, mu, mu_static=None, zeta=0.0, configuration="isolator",
                      dt=None, *, energy=True, max_events=None, max_post=DEFAULT_MAX_POST,
                      spring="linear", alpha=None, u_y=None):
    """Exact response of a friction isolator to a ground-motion record.

    Parameters
    ----------
    record : Record or path
        The ground motion (:func:`stickslip.read_record`); a path is read.
    period : float
        Isolation period ``2 pi sqrt(m/k)`` in s (> 0).
    mu : float
        Kinetic friction coefficient (> 0).
    mu_static : float, optional
        Static friction coefficient (>= mu; default mu, i.e. eta = 1, classical Coulomb).
    zeta : float
        Viscous damping ratio (>= 0).
    configuration : {"isolator", "belt"}
        Spring, dashpot and friction on the ground (default), or the friction surface
        moving with the ground and spring/dashpot anchored to a fixed frame.
    dt : float, optional
        Step of a time history (s) from 0 to the later of the record's end and the
        instant the mass comes to rest for ever.
    energy : bool
        Integrate the input and dashpot energies (Gauss-Legendre on every piece,
        ~40 % of a run).  With False, ``input_energy``, ``damping_energy`` and
        ``gross_input_energy`` are left out; every other variable is the same
        (friction and final energies are closed forms either way).
    spring : {"linear", "bilinear"}
        ``"bilinear"``: the hybrid isolator, a bilinear hysteretic bearing (a
        lead-rubber bearing: ``period`` is then its *elastic* period, ``alpha`` its
        post-yield stiffness ratio in [0, 1], ``u_y`` its yield displacement in m)
        beside the slider, run exactly by the records kernel with the bearing (alpha
        >= 0.01, a history's samples included; smaller alpha by the engine that takes
        the system as data: :mod:`stickslip.records.hybrid`;
        ``configuration="isolator"`` only).  The dataset then also has
        ``hysteretic_energy`` (input = friction + damping + hysteretic + final),
        ``peak_spring_force``, ``residual_plastic_displacement`` and
        ``n_yield_starts``, a history also ``spring_force`` and ``plastic_part``;
        events gain the kinds ``yield_start``/``yield_end``.
    alpha, u_y : float
        The bearing's post-yield ratio and yield displacement (m), with
        ``spring="bilinear"`` only.

    Returns
    -------
    xarray.Dataset
        CF: 0-d ``peak_displacement`` (m, max |u|), ``time_of_peak_displacement``,
        ``residual_displacement`` (m, signed), ``rest_time`` (s),
        ``peak_total_acceleration`` (m/s^2, max |x''|), ``n_stick_starts``,
        ``n_stick_ends``, ``n_reversals``, ``input_energy``, ``friction_energy``,
        ``damping_energy``, ``final_energy``, ``gross_input_energy`` (J/kg; input =
        friction + damping + final); the events along ``event``
        (``event_time``, ``event_displacement``, ``event_kind``); with ``dt`` the time
        history along ``time`` (``displacement``, ``velocity``, ``total_acceleration``,
        ``sticking``, ``ground_acceleration``).

    Raises
    ------
    ParameterError
        An input out of range (named, with its range), or an unreadable record
        (:class:`RecordError`).
    RecordSimulationError
        The run ended on a budget before the mass came to rest.
    """
    import xarray as xr

    from . import _kernel as K

    if not isinstance(energy, (bool, np.bool_)):
        raise ParameterError(f"energy must be True or False, got {energy!r}")
    record, period, mu, mu_static, zeta, configuration, dt = _validate(
        record, period, mu, mu_static, zeta, configuration, dt)
    if spring not in ("linear", "bilinear"):
        raise ParameterError(f"spring must be 'linear' or 'bilinear', got {spring!r}")
    if spring == "bilinear":
        return _hybrid_response(record, period, mu, mu_static, zeta, configuration, dt,
                                energy, max_events, max_post, alpha, u_y)
    if alpha is not None or u_y is not None:
        raise ParameterError("alpha and u_y describe the bilinear bearing: give "
                             "spring='bilinear' with them")
    run = record_run(record, period, mu, mu_static, zeta, configuration, energy=bool(energy),
                     max_events=max_events, max_post=max_post)
    _raise_status(run, record)
    om = run.omega
    x_s = run.x_s
    t_rest = run.res[K.R_TAU_REST] / om
    t_rec_end = run.tau_end / om
    data = _summary_variables(run.res, configuration, x_s, om)
    if not energy:  # not integrated: left out rather than stored as zeros
        for name in ("input_energy", "damping_energy", "gross_input_energy"):
            del data[name]
    kinds = run.event_kind.astype(np.int8)
    coords = {}
    data["event_time"] = xr.Variable(("event",), run.event_tau / om,
                                     {"units": "s", "long_name": "time of the event"})
    data["event_displacement"] = xr.Variable(("event",), run.event_y * x_s,
                                             {"units": "m", "long_name": "u at the event"})
    data["event_kind"] = xr.Variable(("event",), kinds, {
        "units": "1", "long_name": "kind of event", "flag_values": np.arange(3, dtype=np.int8),
        "flag_meanings": " ".join(EVENT_NAMES)})
    if dt is not None:
        t_last = max(t_rest, t_rec_end)
        nt = int(math.floor(t_last / dt + 1e-9)) + 1
        t = dt * np.arange(nt)
        hist = record_run(record, period, mu, mu_static, zeta, configuration,
                          sample_times=t, energy=False, max_events=max_events,
                          max_post=max_post)
        _raise_status(hist, record)
        coords["time"] = xr.Variable(("time",), t, {"units": "s", "long_name": "time",
                                                    "standard_name": "time"})
        data.update(_history_variables(hist.samples, record, t, x_s, om))
    attrs = {
        "Conventions": "CF-1.8",
        "title": f"exact {configuration} response to {record.name}",
        "record": record.name, "record_source": str(record.source),
        "record_dt": record.dt, "record_npts": record.npts,
        "period": period, "mu": mu, "mu_static": mu_static, "zeta": zeta, "eta": run.eta,
        "configuration": configuration, "x_s": x_s, "g": G_STANDARD,
        "record_end_time": t_rec_end,
        "source": "stickslip.records (exact piecewise closed forms, event-driven)",
    }
    if coords:
        return xr.Dataset(data, coords=coords, attrs=attrs)
    return dataset_without_coordinates(data, attrs)


def _hybrid_response(record, period, mu, mu_static, zeta, configuration, dt, energy,
                     max_events, max_post, alpha, u_y):
    """:func:`isolator_response` of the hybrid isolator (``spring="bilinear"``).

    With ``alpha >= ALPHA_MIN_KERNEL`` the records kernel runs it
    (:func:`~stickslip.records.hybrid.hybrid_kernel_run`): the summary (peaks,
    energies, events, rest) and a history's (``dt``) samples up to that rest, in the
    same run (samples to one elastic period past the record; a run resting later is
    rerun with its samples to the rest).  A smaller ``alpha``, or a kernel run that
    ended on a budget, runs on the engine alone (which then gives its own outcome, or
    its error).
    """
    from .hybrid import ALPHA_MIN_KERNEL, _check_spring, hybrid_isolator_run, hybrid_kernel_run

    if configuration != "isolator":
        raise ParameterError("spring='bilinear' is the hybrid isolator: configuration must be "
                             "'isolator'")
    if alpha is None or u_y is None:
        raise ParameterError("spring='bilinear' needs alpha (post-yield stiffness ratio) and "
                             "u_y (yield displacement, m)")
    post = None if max_post is None else max_post * H_POST * period / (2 * math.pi)
    t_rec_end = record.npts * record.dt
    run = None
    times = None

    def upto(t_last):  # the history's sample times, 0 to t_last
        return dt * np.arange(int(math.floor(t_last / dt + 1e-9)) + 1)

    if _check_spring(alpha, u_y)[0] >= ALPHA_MIN_KERNEL:
        t_guess = None if dt is None else t_rec_end + period
        run = hybrid_kernel_run(record, period, mu, mu_static, zeta, alpha, u_y,
                                sample_times=None if dt is None else upto(t_guess),
                                max_events=max_events, max_post_time=post)
        if run.status != 0 or not run.rested:
            run = None  # the engine decides (and words a failure)
        elif dt is not None:
            # the samples do not steer the run: those to the rest are kept, or, resting
            # past the guess, the run is made again with its samples to the rest
            times = upto(max(run.obs_rest_time, t_rec_end))
            if times[-1] > t_guess:
                run = hybrid_kernel_run(record, period, mu, mu_static, zeta, alpha, u_y,
                                        sample_times=times, max_events=max_events,
                                        max_post_time=post)
            run.dense = run.dense[:times.size]
    if run is None:
        if dt is not None:
            times = upto(t_rec_end)
        run = hybrid_isolator_run(record, period, mu, mu_static, zeta, alpha, u_y,
                                  sample_times=times, max_events=max_events,
                                  max_post_time=post)
        _raise_hybrid(run, record)
        t_rest = run.obs_rest_time
        if dt is not None and t_rest > t_rec_end:  # the history runs on to the rest
            times = upto(t_rest)
            run = hybrid_isolator_run(record, period, mu, mu_static, zeta, alpha, u_y,
                                      sample_times=times, max_events=max_events,
                                      max_post_time=post)
    ds = _hybrid_dataset(run, record, period, mu, mu_static, zeta, times)
    if not energy:
        ds = ds.drop_vars(["input_energy", "damping_energy", "gross_input_energy"])
    return ds


def _hybrid_dataset(run, record, period, mu, mu_static, zeta, dt_times):
    """The CF dataset of a hybrid run: the isolator's variables, and the spring's.

    The peaks, residual, counts and energies the linear isolator reports (same names,
    units and meanings), plus ``peak_spring_force`` (per unit mass),
    ``hysteretic_energy``, ``n_yield_starts`` and ``residual_plastic_displacement``;
    the energy balance reads ``input = friction + damping + hysteretic + final``.
    """
    import xarray as xr

    from stickslip.kernels.pwl import loop

    from . import _kernel as K

    om, x_s, ob = run.omega, run.x_s, run.obs
    codes = run.events[:, 4].astype(np.int8)
    x_f, v_f, z_f = (run.final[k] for k in (loop.FIN_X, loop.FIN_V, loop.FIN_Z))
    e_final = 0.5 * v_f * v_f + 0.5 * run.alpha * x_f * x_f + 0.5 * (1 - run.alpha) * z_f ** 2
    res = np.zeros(K.N_RES)
    res[K.R_PEAK_Y], res[K.R_TAU_PEAK_Y] = ob[loop.OBS_PEAK_X], ob[loop.OBS_T_PEAK_X]
    res[K.R_PEAK_A], res[K.R_TAU_PEAK_A] = ob[loop.OBS_PEAK_A], ob[loop.OBS_T_PEAK_A]
    res[K.R_E_IN], res[K.R_E_FRIC] = ob[loop.OBS_E_IN], ob[loop.OBS_E_FRIC]
    res[K.R_E_DAMP], res[K.R_E_FINAL] = ob[loop.OBS_E_DAMP], e_final
    res[K.R_Y_FINAL], res[K.R_TAU_REST] = x_f, ob[loop.OBS_T_REST]
    res[K.R_E_GROSS] = ob[loop.OBS_E_GROSS]
    for key, code in ((K.R_N_STICK_START, 0), (K.R_N_STICK_END, 1), (K.R_N_REVERSAL, 2)):
        res[key] = np.count_nonzero(codes == code)
    data = _summary_variables(res, "isolator", x_s, om)
    a_s, e_s = om * om * x_s, (om * x_s) ** 2

    def var(name, value, units, long_name, dims=(), **extra):
        data[name] = xr.Variable(dims, value, {"units": units, "long_name": long_name,
                                                **extra})

    var("final_energy", e_final * e_s, "J kg-1",
        "energy stored at rest per unit mass (spring, elastic and plastic parts)")
    var("hysteretic_energy", ob[loop.OBS_E_HYST] * e_s, "J kg-1",
        "energy dissipated by the bearing's plastic part per unit mass")
    var("peak_spring_force", ob[loop.OBS_PEAK_R] * a_s, "m s-2",
        "largest |bearing force| per unit mass (r = alpha k u + (1 - alpha) k z)")
    var("residual_plastic_displacement", (x_f - z_f) * x_s, "m",
        "plastic deformation u - z of the bearing at rest")
    var("n_yield_starts", np.int64(np.count_nonzero(codes == 3)), "1",
        "number of yield starts of the bearing")
    names = (*EVENT_NAMES, "yield_start", "yield_end")
    var("event_time", run.events[:, 0] / om, "s", "time of the event", dims=("event",))
    var("event_displacement", run.events[:, 1] * x_s, "m", "u at the event", dims=("event",))
    var("event_kind", codes, "1", "kind of event", dims=("event",),
        flag_values=np.arange(len(names), dtype=np.int8), flag_meanings=" ".join(names))
    attrs = {
        "Conventions": "CF-1.8",
        "title": f"exact hybrid isolator response to {record.name}",
        "record": record.name, "record_source": str(record.source),
        "record_dt": record.dt, "record_npts": record.npts, "period": period, "mu": mu,
        "mu_static": mu_static, "zeta": zeta, "eta": run.eta, "configuration": "isolator",
        "spring": "bilinear", "alpha": run.alpha, "u_y": run.u_y * x_s, "x_s": x_s,
        "g": G_STANDARD, "record_end_time": run.tau_end / om,
        "source": f"stickslip.records ({run.source})",
    }
    if dt_times is None:
        return dataset_without_coordinates(data, attrs)
    d = run.dense
    smp = np.stack([d[:, 0], d[:, 1], d[:, 4] - d[:, 3] - 2 * zeta * d[:, 1], d[:, 5]], 1)
    data.update(_history_variables(smp, record, dt_times, x_s, om))
    var("plastic_part", d[:, 2] * x_s, "m", "the bearing's elasto-plastic part z",
        dims=("time",))
    var("spring_force", d[:, 3] * a_s, "m s-2", "bearing force per unit mass",
        dims=("time",))
    coords = {"time": xr.Variable(("time",), dt_times, {"units": "s", "long_name": "time",
                                                         "standard_name": "time"})}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _raise_hybrid(run, record):
    if run.status != 0 or not run.rested:
        why = {2: "its event budget (max_events)", 3: "a root search's budget"}.get(
            run.status, "its time budget after the record (max_post)")
        raise RecordSimulationError(
            f"{record.source or record.name}: the hybrid isolator's run ended on {why} "
            f"before the mass came to rest for ever")


def dataset_without_coordinates(data, attrs):
    """An ``xarray.Dataset`` of ``data`` (name -> ``xarray.Variable``) with no coordinates.

    The public constructor aligns and merges every variable (~0.3 ms for the 20 of a
    response, a quarter of an exact run); with no coordinates there is nothing to align,
    so the dataset is built directly from the variables and their dimension sizes
    (``xarray.Dataset._construct_direct``, xarray's own fast path).  Falls back to the
    public constructor if that is missing.  Identical to ``xr.Dataset(data, attrs=attrs)``
    (a test).

    Raises
    ------
    ValueError
        Two variables disagree on a dimension's size.
    """
    import xarray as xr

    construct = getattr(xr.Dataset, "_construct_direct", None)
    if construct is None:  # pragma: no cover - an xarray without the fast path
        return xr.Dataset(data, attrs=attrs)
    dims = {}
    for name, var in data.items():
        for dim, size in zip(var.dims, var.shape):
            if dims.setdefault(dim, size) != size:
                raise ValueError(f"variable {name!r}: dimension {dim!r} has size {size}, "
                                 f"not {dims[dim]}")
    return construct(dict(data), set(), dims=dims, attrs=dict(attrs))


def _summary_variables(r, configuration, x_s, om):
    """The 0-d CF variables (peaks, residual, counts, energies) from the kernel's results."""
    import xarray as xr

    from . import _kernel as K

    v_s = om * x_s
    a_s = om * om * x_s
    e_s = v_s * v_s
    t_rest = r[K.R_TAU_REST] / om
    data = {}


    def var(name, value, units, long_name, **extra):
        data[name] = xr.Variable((), value, {"units": units, "long_name": long_name, **extra})

    var("peak_displacement", r[K.R_PEAK_Y] * x_s, "m",
        "largest |u|, u = x - x_g the displacement relative to the friction surface")
    var("time_of_peak_displacement", r[K.R_TAU_PEAK_Y] / om, "s",
        "time of the largest |u|")
    var("residual_displacement", r[K.R_Y_FINAL] * x_s, "m",
        "u at which the mass comes to rest for ever after the record")
    var("rest_time", t_rest, "s", "time from which the mass is at rest for ever")
    var("peak_total_acceleration", r[K.R_PEAK_A] * a_s, "m s-2",
        "largest |absolute acceleration of the mass| (base shear per unit mass)")
    var("time_of_peak_total_acceleration", r[K.R_TAU_PEAK_A] / om, "s",
        "time of the largest total acceleration")
    for key, name, ln in ((K.R_N_STICK_START, "n_stick_starts", "number of stick starts"),
                          (K.R_N_STICK_END, "n_stick_ends", "number of stick ends"),
                          (K.R_N_REVERSAL, "n_reversals", "number of reversals")):
        var(name, np.int64(r[key]), "1", ln)
    var("input_energy", r[K.R_E_IN] * e_s, "J kg-1",
        "input energy per unit mass" + (" (relative: -int a_g u' dt)"
                                        if configuration == "isolator"
                                        else " (work of the moving surface's friction)"))
    var("friction_energy", r[K.R_E_FRIC] * e_s, "J kg-1",
        "energy dissipated by friction per unit mass")
    var("damping_energy", r[K.R_E_DAMP] * e_s, "J kg-1",
        "energy dissipated by the dashpot per unit mass")
    var("final_energy", r[K.R_E_FINAL] * e_s, "J kg-1",
        "strain energy stored at rest per unit mass")
    var("gross_input_energy", r[K.R_E_GROSS] * e_s, "J kg-1",
        "sum over phases and sample intervals of |input energy| (the scale of the "
        "energy balance's rounding)")
    return data


def _history_variables(smp, record, t, x_s, om):
    """The time history's CF variables along ``time`` from the kernel's samples
    (dimensionless ``u, u', total acceleration, sticking`` per row)."""
    import xarray as xr

    v_s, a_s = om * x_s, om * om * x_s
    return {
        "displacement": xr.Variable(("time",), smp[:, 0] * x_s, {
            "units": "m", "long_name": "u = x - x_g, relative to the friction surface"}),
        "velocity": xr.Variable(("time",), smp[:, 1] * v_s, {
            "units": "m s-1", "long_name": "u', velocity relative to the friction surface"}),
        "total_acceleration": xr.Variable(("time",), smp[:, 2] * a_s, {
            "units": "m s-2", "long_name": "absolute acceleration of the mass"}),
        "sticking": xr.Variable(("time",), smp[:, 3].astype(np.int8), {
            "units": "1", "long_name": "mass sticking to the friction surface",
            "flag_values": np.array([0, 1], dtype=np.int8),
            "flag_meanings": "sliding sticking"}),
        "ground_acceleration": xr.Variable(("time",), ground_acceleration(record, t), {
            "units": "m s-2", "long_name": "ground acceleration (linear between samples)"}),
    }


def ground_acceleration(record, t):
    """The record's acceleration at times ``t`` (s): linear between samples, then zero.

    The last sample ramps linearly to zero over one step (the kernel's convention).
    """
    acc = np.concatenate((record.acceleration, [0.0]))
    tk = record.dt * np.arange(acc.size)
    return np.interp(np.asarray(t, dtype=np.float64), tk, acc, left=acc[0], right=0.0)


__all__ += ["ground_acceleration", "forcing_coefficients", "RecordError"]
