"""The building under the paper's harmonic base: its model in the paper's units, and runs.

The paper's block is the building's base slab.  Support B is the moving ground, the
paper's spring is the base's restoring spring ``k_b`` (so the building needs a
``base_period``), and the friction is the base slider's: static ``F_s = mu_static M_tot
g``, kinetic ``eta F_s`` with ``eta = mu / mu_static``.  :class:`HarmonicBuilding` puts a
:class:`stickslip.Building` under the ground displacement ``A sin(omega t + phase)`` in the
paper's dimensionless units:

* time ``tau = omega_b t``, ``omega_b = 2 pi / base_period`` (the paper's omega);
* lengths in ``x_s = F_s / k_b = mu_static g / omega_b^2``; velocities in
  ``omega_b x_s``; masses in ``M_tot``; forces in ``F_s``;
* ``a = A / x_s`` and ``Omega = omega / omega_b``, the paper's parameters.

Coordinates are relative to the ground, as in :func:`stickslip.building_response`:
``q = (u_b, x_0, ..., x_{n-1})``, the base slab first.  The base spring and dashpot join
the slab to the ground, as an isolator's do.  So the building with a rigid superstructure
(``rigid_superstructure=True``: every floor moves with the slab, one degree of
freedom of mass ``M_tot``) is the paper's eq. (1) with the spring's support moving with
the ground, ``stickslip.System(a, Omega, eta, a_A=a, Omega_A=Omega, zeta=base_zeta)``, and
``u_b = x - x_B``.  It is *not* the paper's Fig. 7 model, whose spring is anchored to a
fixed support A: in the relative coordinate ``z = x - x_B`` that model obeys
``z'' + z = -a (1 - Omega^2) sin theta + f``, this one ``z'' + z = a Omega^2 sin theta + f``,
so the rigid building at ``a`` is Fig. 7's model at the amplitude ``a Omega^2 / |1 -
Omega^2|`` (a half-period shift of the forcing when ``Omega < 1``), from another start.

:func:`simulate_building` runs the model exactly with
:func:`stickslip.solve.multi_run.run_multi_contact` and returns an ``xarray.Dataset``
(events, dense output, Poincare samples); ``stickslip.simulate(model, t_end, ...)``
dispatches here.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.building import G as GRAVITY
from stickslip.model.building import Building
from stickslip.model.params import ParameterError

__all__ = ["HarmonicBuilding", "simulate_building", "section_instants", "BUILDING_EVENT_KINDS",
           "HarmonicRunError"]

#: Codes of the multi-contact runner's events (``kernels/pwl/layout.EV_*``).
BUILDING_EVENT_KINDS = {0: "stick_start", 1: "stick_end", 2: "reversal"}


class HarmonicRunError(RuntimeError):
    """A run of the building stopped on a budget before its horizon
    (``stickslip.simulate`` raises it as :class:`stickslip.SimulationError`)."""


def _finite(name, value, ok, allowed):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be {allowed}, got {value!r}") from None
    if isinstance(value, bool) or not math.isfinite(v) or not ok(v):
        raise ParameterError(f"{name} must be {allowed}, got {value!r}")
    return v


def _rebuild_harmonic(building, a, Omega, rigid):
    """A :class:`HarmonicBuilding` from its arguments (unpickling, copies)."""
    return HarmonicBuilding(building, a, Omega, rigid_superstructure=rigid)


class HarmonicBuilding:
    """A :class:`stickslip.Building` under the paper's harmonic base, dimensionless.

    Parameters
    ----------
    building : stickslip.Building
        The building (SI); it needs a ``base_period`` (the paper's spring) and
        ``mu_static > 0`` (the paper's length scale ``x_s``).
    a : float
        Ground amplitude in ``x_s = F_s / k_b`` (>= 0), the paper's ``a``.
    Omega : float
        Ground circular frequency over ``omega_b = 2 pi / base_period`` (> 0).
    rigid_superstructure : bool
        Every floor moves with the base slab: one degree of freedom of mass ``M_tot``
        (the storey dampers never slip and are left out).

    Raises
    ------
    ParameterError
        ``building`` not a Building, without a ``base_period`` or with ``mu_static = 0``;
        ``a < 0``, ``Omega <= 0`` or either not finite (one line naming it).

    Examples
    --------
    >>> from stickslip import Building
    >>> b = Building([1e5], [3.55e7], base_period=2.0, mu=0.05, mu_static=0.15)
    >>> m = HarmonicBuilding(b, a=10.0, Omega=0.6)
    >>> round(m.eta, 12), m.n_dof
    (0.333333333333, 2)
    """

    __slots__ = ("building", "a", "Omega", "rigid_superstructure", "_mat")

    def __init__(self, building, a, Omega, *, rigid_superstructure=False):
        if not isinstance(building, Building):
            raise ParameterError(f"building must be a stickslip.Building, got "
                                 f"{type(building).__name__}")
        if building.base_period is None:
            raise ParameterError("building.base_period must be a period > 0 (s): the paper's "
                                 "spring is the base's restoring spring, got None")
        if not building.mu_static > 0:
            raise ParameterError(f"building.mu_static must be > 0 (the paper's length x_s = "
                                 f"F_s / k_b), got {building.mu_static!r}")
        set_ = super().__setattr__
        set_("building", building)
        set_("a", _finite("a", a, lambda v: v >= 0, "a finite amplitude >= 0 (in x_s)"))
        set_("Omega", _finite("Omega", Omega, lambda v: v > 0,
                              "a finite frequency ratio > 0 (omega / omega_b)"))
        set_("rigid_superstructure", bool(rigid_superstructure))
        set_("_mat", self._assemble())

    def __setattr__(self, name, value):
        raise AttributeError(f"a HarmonicBuilding is immutable (cannot set {name})")

    def __reduce__(self):
        # pickle and copy rebuild it from its arguments (its attributes cannot be set)
        return (_rebuild_harmonic, (self.building, self.a, self.Omega,
                                    self.rigid_superstructure))

    def __eq__(self, other):
        if not isinstance(other, HarmonicBuilding):
            return NotImplemented
        return (self.building, self.a, self.Omega, self.rigid_superstructure) == (
            other.building, other.a, other.Omega, other.rigid_superstructure)

    def __hash__(self):
        return hash((self.building, self.a, self.Omega, self.rigid_superstructure))

    def __repr__(self):
        rigid = ", rigid_superstructure=True" if self.rigid_superstructure else ""
        return f"HarmonicBuilding({self.building!r}, a={self.a!r}, Omega={self.Omega!r}{rigid})"

    # -------------------------------------------------------------- the scales
    @property
    def eta(self):
        """``F_k / F_s = mu / mu_static``, the paper's eta."""
        return self.building.mu / self.building.mu_static

    @property
    def omega_b(self):
        """The base's circular frequency ``2 pi / base_period`` (rad/s), the paper's omega."""
        return 2.0 * math.pi / self.building.base_period

    @property
    def length_scale(self):
        """Metres per dimensionless length: ``x_s = mu_static g / omega_b^2``."""
        return self.building.mu_static * GRAVITY / self.omega_b ** 2

    @property
    def time_scale(self):
        """Seconds per unit of ``tau = omega_b t``."""
        return 1.0 / self.omega_b

    @property
    def period(self):
        """The forcing period ``2 pi / Omega`` in ``tau``."""
        return 2.0 * math.pi / self.Omega

    @property
    def n_dof(self):
        """Degrees of freedom: the base slab and each floor (1 with a rigid superstructure)."""
        return self._mat[0].size

    @property
    def dof(self):
        """The degrees of freedom's labels: -1 the base slab, ``i`` floor ``i``."""
        return np.arange(-1, self.n_dof - 1)

    @property
    def storey_frequency_ratios(self):
        """The fixed-base building's circular frequencies over ``omega_b`` (ascending)."""
        return np.asarray(self.building.fixed_base_frequencies) / self.omega_b

    def _assemble(self):
        b = self.building
        si = b.matrices
        mt, wb = b.total_mass, self.omega_b
        fs = b.mu_static * mt * GRAVITY
        if self.rigid_superstructure:  # one mass M_tot on the base spring and dashpot
            return self._rigid(b, mt, wb)
        return (si.mass / mt, si.K / (mt * wb * wb), si.C / (mt * wb), np.array(si.G),
                si.f_kin / fs, si.f_static / fs)

    def _rigid(self, b, mt, wb):
        c = b.base_damping / (mt * wb)  # 2 base_zeta
        return (np.ones(1), np.ones((1, 1)), np.full((1, 1), c), np.ones((1, 1)),
                np.array([self.eta]), np.ones(1))

    def matrices(self):
        """``(mass, K, C, G, f_kin, f_static)`` in the paper's units (new arrays).

        ``mass q'' + C q' + K q = -mass 1 a_g + G^T f`` with ``a_g = -a Omega^2
        sin(Omega tau + phase)``; ``K[0, 0]`` holds the base spring (1 plus the first
        storey's stiffness), ``f_static[0] = 1`` and ``f_kin[0] = eta``.
        """
        return tuple(np.array(x) for x in self._mat)

    def attrs(self):
        """The model's parameters and scales, for a dataset's attributes."""
        b = self.building
        return {"a": self.a, "Omega": self.Omega, "eta": self.eta,
                "rigid_superstructure": int(self.rigid_superstructure),
                "n_storeys": b.n_storeys, "base_period_s": b.base_period, "mu": b.mu,
                "mu_static": b.mu_static, "base_zeta": b.base_zeta,
                "length_scale_m": self.length_scale, "time_scale_s": self.time_scale,
                "building": repr(b)}


def section_instants(Omega, first, count, phase0=0.0, strobe_phase=0.0):
    """Times of forcing phase ``strobe_phase`` from period ``first`` on, ``count`` of them.

    The forcing phase is ``Omega tau + phase0``; sample ``k`` is at phase
    ``strobe_phase + 2 pi (first + k)``.
    """
    k = np.arange(first, first + count, dtype=np.float64)
    return (2.0 * math.pi * k + (strobe_phase - phase0)) / Omega


def run_harmonic(model, t_end, *, q0=None, v0=None, phase0=0.0, sample_times=None,
                 root_tol=1e-13, max_events=None):
    """One exact run of ``model`` (:class:`HarmonicBuilding`); the runner's outcome.

    A thin call of :func:`stickslip.solve.multi_run.run_multi_contact` with the model's
    matrices and ``harmonic=(a, Omega, phase0)``, runs to ``t_end`` (no rest
    certificate: the ground never rests).

    Raises
    ------
    ParameterError
        A start, horizon or sample time out of range (from the runner).
    """
    from stickslip.solve.multi_run import run_multi_contact

    mass, K, C, G, fk, fs = model._mat
    return run_multi_contact(mass, K, C, G, fk, fs, harmonic=(model.a, model.Omega, phase0),
                             t_end=t_end, q0=q0, v0=v0, sample_times=sample_times,
                             root_tol=root_tol, max_events=max_events, rest_certificate=False)


def _start(name, value, n):
    if value is None:
        return np.zeros(n)
    arr = np.ravel(np.asarray(value, dtype=np.float64)) if np.ndim(value) else np.full(
        n, float(value))
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be {n} finite numbers (one per degree of freedom, "
                             f"the base slab first), got {value!r}")
    return arr


def simulate_building(model, t_end, *, q0=None, v0=None, phase0=0.0, transient=0.0,
                      dt=None, sample_times=None, strobe_phase=None, root_tol=1e-13,
                      max_events=None):
    """Simulate the building under the harmonic base exactly from ``tau = 0`` to ``t_end``.

    Parameters
    ----------
    model : HarmonicBuilding
        The building, the ground's ``a`` and ``Omega`` (the paper's units).
    t_end : float
        Horizon in ``tau = omega_b t`` (> 0).
    q0, v0 : float or array (n_dof,), optional
        Start, relative to the ground, the base slab first (default rest).
    phase0 : float
        Forcing phase at ``tau = 0``: the ground moves as ``a sin(Omega tau + phase0)``.
    transient : float
        Events and Poincare samples are kept for ``tau >= transient`` only.
    dt, sample_times : float, array, optional
        Dense output: a uniform grid of step ``dt`` from ``transient`` to ``t_end``, or
        the given sorted times in ``[0, t_end]``.
    strobe_phase : float, optional
        Forcing phase of Poincare samples of the whole state ``(q, v)``.
    root_tol : float
        Tolerance of the event times.
    max_events : int, optional
        Transitions before the run stops (a :class:`HarmonicRunError`).

    Returns
    -------
    xarray.Dataset
        Along ``event``: ``event_time``, ``event_contact`` (0 the base, ``k`` damper
        ``k - 1``), ``event_kind`` (flags ``stick_start``, ``stick_end``, ``reversal``)
        and ``event_displacement`` (the contact's relative displacement).  Along
        ``time`` (dense output): ``q(time, dof)``, ``v(time, dof)`` relative to the ground,
        ``a_abs(time, dof)`` absolute accelerations, ``contact_force(time, contact)`` and
        ``sticking(time, contact)``.  Along ``n`` (Poincare samples):
        ``strobe_q(n, dof)``, ``strobe_v(n, dof)``.  ``final_q``, ``final_v``,
        ``final_contact_phase``; ``dof`` -1 is the base slab.  Attributes: the model's
        (:meth:`HarmonicBuilding.attrs`), ``t_end``, ``transient``, ``n_events`` (all, the
        transient's included).

    Raises
    ------
    ParameterError
        A setting out of range (one line naming it).
    HarmonicRunError
        The run stopped on a budget before ``t_end``.
    """
    import xarray as xr

    from stickslip.model.metadata import flag_attrs

    if not isinstance(model, HarmonicBuilding):
        raise ParameterError(f"model must be a HarmonicBuilding, got {type(model).__name__}")
    t_end = _finite("t_end", t_end, lambda v: v > 0, "a finite horizon > 0 (tau)")
    transient = _finite("transient", transient, lambda v: 0 <= v <= t_end,
                        f"in [0, t_end = {t_end!r}]")
    phase0 = _finite("phase0", phase0, lambda v: True, "a finite phase (rad)")
    N = model.n_dof
    q0, v0 = _start("q0", q0, N), _start("v0", v0, N)
    if dt is not None and sample_times is not None:
        raise ParameterError("give dt or sample_times, not both")
    dense_t = None
    if dt is not None:
        dt = _finite("dt", dt, lambda v: v > 0, "a finite step > 0 (tau)")
        n = int(math.floor((t_end - transient) / dt * (1 + 1e-12))) + 1
        dense_t = transient + dt * np.arange(n)
    elif sample_times is not None:
        dense_t = np.ravel(np.asarray(sample_times, dtype=np.float64))
    strobe_t = np.zeros(0)
    if strobe_phase is not None:
        sp = _finite("strobe_phase", strobe_phase, lambda v: 0 <= v < 2 * math.pi,
                     "a phase in [0, 2 pi)")
        k0 = math.ceil((model.Omega * transient + phase0 - sp) / (2 * math.pi) - 1e-12)
        k1 = math.floor((model.Omega * t_end + phase0 - sp) / (2 * math.pi) + 1e-12)
        strobe_t = section_instants(model.Omega, k0, max(k1 - k0 + 1, 0), phase0, sp)
        strobe_t = strobe_t[(strobe_t >= 0) & (strobe_t <= t_end)]
    times = strobe_t if dense_t is None else np.concatenate((dense_t, strobe_t))
    order = np.argsort(times, kind="stable")
    r = run_harmonic(model, t_end, q0=q0, v0=v0, phase0=phase0,
                     sample_times=times[order] if times.size else None, root_tol=root_tol,
                     max_events=max_events)
    if r.status != 0:
        raise HarmonicRunError(f"the building's run stopped on {r.status_name} at tau = "
                              f"{r.t_end:.6g} before t_end = {t_end!r}")
    back = np.empty_like(order)
    back[order] = np.arange(order.size)

    def part(key, lo, hi):
        return r.dense[key][back[lo:hi]] if times.size else np.zeros((0, N))

    ev = r.events[r.events["t"] >= transient]
    n_c = model._mat[3].shape[0]
    lab = {"units": "1"}
    data = {
        "event_time": ("event", ev["t"], {"long_name": "event time (tau = omega_b t)", **lab}),
        "event_contact": ("event", ev["element"].astype(np.int32),
                          {"long_name": "contact (0 the base, k damper k - 1)", **lab}),
        "event_kind": ("event", ev["kind"].astype(np.int8),
                       flag_attrs(BUILDING_EVENT_KINDS, "kind of event")),
        "event_displacement": ("event", ev["displacement"],
                               {"long_name": "the contact's relative displacement (x_s)",
                                **lab}),
        "final_q": ("dof", r.q, {"long_name": "displacement at t_end, relative to the ground",
                                 **lab}),
        "final_v": ("dof", r.v, {"long_name": "velocity at t_end, relative to the ground",
                                 **lab}),
        "final_contact_phase": ("contact", r.contact_phase.astype(np.int8),
                                {"long_name": "contact at t_end: 0 stuck, +-1 sliding sign",
                                 **lab}),
    }
    coords = {"dof": ("dof", model.dof, {"long_name": "degree of freedom (-1 the base slab, "
                                                      "i floor i)", **lab}),
              "contact": ("contact", np.arange(n_c), {"long_name": "contact", **lab})}
    nd = 0 if dense_t is None else dense_t.size
    if dense_t is not None:
        coords["time"] = ("time", dense_t, {"long_name": "tau = omega_b t", **lab})
        data.update({
            "q": (("time", "dof"), part("q", 0, nd),
                  {"long_name": "displacement relative to the ground (x_s)", **lab}),
            "v": (("time", "dof"), part("v", 0, nd),
                  {"long_name": "velocity relative to the ground (omega_b x_s)", **lab}),
            "a_abs": (("time", "dof"), part("a_abs", 0, nd),
                      {"long_name": "absolute acceleration (omega_b^2 x_s)", **lab}),
            "contact_force": (("time", "contact"), part("force", 0, nd),
                              {"long_name": "friction force of the contact (F_s)", **lab}),
            "sticking": (("time", "contact"), (part("phase", 0, nd) == 0).astype(np.int8),
                         flag_attrs({0: "sliding", 1: "stuck"}, "contact stuck")),
        })
    if strobe_phase is not None:
        coords["n"] = ("n", np.arange(strobe_t.size), {"long_name": "Poincare sample", **lab})
        coords["strobe_time"] = ("n", strobe_t, {"long_name": "time of the sample (tau)",
                                                 **lab})
        data["strobe_q"] = (("n", "dof"), part("q", nd, times.size),
                            {"long_name": "displacement at the section (x_s)", **lab})
        data["strobe_v"] = (("n", "dof"), part("v", nd, times.size),
                            {"long_name": "velocity at the section (omega_b x_s)", **lab})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(model.attrs())
    ds.attrs.update({"t_end": t_end, "transient": transient, "phase0": phase0,
                     "n_events": int(r.events.size),
                     "coordinates": "relative to the ground; tau = omega_b t, lengths in "
                                    "x_s = F_s / k_b"})
    if strobe_phase is not None:
        ds.attrs["strobe_phase"] = float(strobe_phase)
    return ds
