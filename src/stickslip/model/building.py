"""A shear building on a friction base, with friction dampers between storeys: the model.

:class:`Building` is the one description of the building (SI units), validated once
at construction; the solver sees its matrices through :meth:`Building.dimensionless`.

The model (``docs/building.md``).  ``n`` storeys (``1 <= n <= 10``): floor ``i``
carries ``masses[i]`` and storey ``i`` is the spring ``stiffnesses[i]`` between floor
``i`` and floor ``i - 1`` (floor ``-1`` is the base slab).  The base slab (``base_mass``;
``None``: as heavy as the first floor) rides on a friction slider that carries the whole
weight ``M_tot g`` (``M_tot = m_b + sum(masses)``): kinetic force ``mu M_tot g``, static
``mu_static M_tot g``; beside it an optional restoring spring ``k_b = M_tot omega_b^2``
(``omega_b = 2 pi / base_period``) and a dashpot ``c_b = 2 base_zeta M_tot omega_b``.
Coordinates are relative to the ground, ``q = (u_b, x_0, ..., x_{n-1})``, and::

    M q'' + C q' + K q = -M 1 a_g + G^T f,
    K = T^T K_s T + k_b e_0 e_0^T,   C = T^T C_s T + c_b e_0 e_0^T,   T = [-1 | I],

``K_s`` the fixed-base shear stiffness, ``C_s = M_s Phi diag(2 zeta_r omega_r) Phi^T M_s``
the fixed-base modal damping (the same in every phase), ``f`` the contact forces along
the rows of ``G``: row 0 the base slider (``e_0``), then one row per damper, a damper in
storey ``j`` acting on its drift (``e_{j+1} - e_j``).

Dimensionless form: ``tau = omega_1 t`` with ``omega_1`` the fixed-base fundamental
circular frequency, lengths in ``g / omega_1^2``, masses in ``M_tot``, forces in
``M_tot g`` (so accelerations in ``g`` and energies in ``M_tot g^2 / omega_1^2``).
"""

from __future__ import annotations

import math
import numbers
from typing import NamedTuple

import numpy as np

from .params import ParameterError

__all__ = ["Building", "BuildingMatrices", "G", "MAX_STOREYS"]

#: standard gravity (m/s^2), the value of :data:`stickslip.records.io.G_STANDARD`
#: (a test checks they agree; this layer may not import the records layer)
G = 9.80665
#: the most storeys a building may have
MAX_STOREYS = 10


class BuildingMatrices(NamedTuple):
    """The equations of motion's coefficients: SI, or dimensionless (see :class:`Building`).

    ``mass`` (N,), the diagonal of ``M``; ``K``, ``C`` (N, N); ``G`` (n_c, N) the contact
    directions, row 0 the base; ``f_kin``, ``f_static`` (n_c,) the kinetic and static
    friction forces of the contacts.
    """

    mass: np.ndarray
    K: np.ndarray
    C: np.ndarray
    G: np.ndarray
    f_kin: np.ndarray
    f_static: np.ndarray


def _real(name, value, ok, allowed):
    """``float(value)``, refused unless finite and ``ok(value)``; ``allowed`` says the range."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name} must be {allowed}, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and ok(v)):
        raise ParameterError(f"{name} must be {allowed}, got {value!r}")
    return v


def _real_list(name, values, allowed, ok):
    """A tuple of floats from a sequence of numbers, each checked (named with its index)."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise ParameterError(f"{name} must be a list of numbers, got {values!r}")
    if isinstance(values, np.ndarray):
        if values.ndim != 1:
            raise ParameterError(f"{name} must be a list of numbers, got an array of shape "
                                 f"{values.shape}")
        values = values.tolist()
    return tuple(_real(f"{name}[{i}]", v, ok, allowed) for i, v in enumerate(values))


def _storey_count(masses, stiffnesses):
    """Floor masses and storey stiffnesses, checked: as many of each, 1 to 10."""
    m = _real_list("masses", masses, "a finite mass > 0 (kg)", lambda v: v > 0)
    if not 1 <= len(m) <= MAX_STOREYS:
        raise ParameterError(f"masses must list 1 to {MAX_STOREYS} floor masses (one per "
                             f"storey), got {len(m)}")
    k = _real_list("stiffnesses", stiffnesses, "a finite stiffness > 0 (N/m)",
                   lambda v: v > 0)
    if len(k) != len(m):
        raise ParameterError(f"stiffnesses must list one stiffness per storey ({len(m)}, as "
                             f"masses), got {len(k)}")
    return m, k


def _damping_ratios(damping, n):
    """One modal damping ratio per mode from one number or a list of ``n``."""
    allowed = "a damping ratio in [0, 1)"
    if isinstance(damping, numbers.Real) and not isinstance(damping, (bool, np.bool_)):
        return (_real("damping", damping, lambda v: 0 <= v < 1, allowed),) * n
    z = _real_list("damping", damping, allowed, lambda v: 0 <= v < 1)
    if len(z) != n:
        raise ParameterError(f"damping must be one ratio or one per mode ({n}), got a list "
                             f"of {len(z)}")
    return z


def _damper_list(dampers, n):
    """``(storey, slip_force, static_slip_force)`` per damper, checked (one per storey)."""
    if isinstance(dampers, (str, bytes)) or not hasattr(dampers, "__iter__"):
        raise ParameterError(f"dampers must be a list of (storey, slip_force, "
                             f"static_slip_force), got {dampers!r}")
    out = []
    seen = {}
    for i, d in enumerate(dampers):
        name = f"dampers[{i}]"
        if isinstance(d, (str, bytes)) or not hasattr(d, "__len__") or len(d) not in (2, 3):
            raise ParameterError(f"{name} must be (storey, slip_force[, static_slip_force]), "
                                 f"got {d!r}")
        storey = d[0]
        if (isinstance(storey, (bool, np.bool_)) or not isinstance(storey, numbers.Integral)
                or not 0 <= storey < n):
            raise ParameterError(f"{name}: storey must be an integer in [0, {n - 1}] (storey "
                                 f"0 the first above the base), got {storey!r}")
        storey = int(storey)
        fk = _real(f"{name}: slip_force", d[1], lambda v: v >= 0, "a finite force >= 0 (N)")
        fs = fk if len(d) == 2 or d[2] is None else _real(
            f"{name}: static_slip_force", d[2], lambda v: v >= fk,
            f"a finite force >= slip_force = {fk!r} (N)")
        if storey in seen:
            raise ParameterError(f"{name}: storey {storey} already has a damper "
                                 f"(dampers[{seen[storey]}]); give one per storey, with the "
                                 f"slip forces added")
        seen[storey] = i
        out.append((storey, fk, fs))
    return tuple(out)


def _shear_stiffness(stiffnesses):
    """The fixed-base shear stiffness ``K_s`` (n x n): storey ``i`` joins floors i - 1, i."""
    k = np.asarray(stiffnesses, dtype=np.float64)
    above = np.concatenate((k[1:], [0.0]))  # the storey above each floor (none at the top)
    return np.diag(k + above) - np.diag(k[1:], 1) - np.diag(k[1:], -1)


def shear_building_modes(masses, stiffnesses, damping):
    """Fixed-base modes of a shear building: ``(omega, Phi, C_s)``.

    Parameters
    ----------
    masses, stiffnesses : sequence of float
        Floor masses (kg) and storey stiffnesses (N/m), storey 0 the lowest (checked by
        the caller).
    damping : sequence of float
        One modal damping ratio per mode.

    Returns
    -------
    omega : numpy.ndarray
        Circular frequencies (rad/s), ascending.
    Phi : numpy.ndarray
        Mass-normalised mode shapes as columns, each one's first component positive.
    C_s : numpy.ndarray
        The modal damping matrix ``M Phi diag(2 zeta omega) Phi^T M`` (N s/m).
    """
    from scipy.linalg import eigh

    m = np.asarray(masses, dtype=np.float64)
    w2, Phi = eigh(_shear_stiffness(stiffnesses), np.diag(m))
    Phi = Phi * np.where(Phi[0] < 0, -1.0, 1.0)
    omega = np.sqrt(w2)
    Mphi = m[:, None] * Phi
    Cs = Mphi @ np.diag(2.0 * np.asarray(damping) * omega) @ Mphi.T
    return omega, Phi, 0.5 * (Cs + Cs.T)


def _rebuild(kwargs):
    """A :class:`Building` from :meth:`Building.parameters` (unpickling, copies)."""
    return Building(**kwargs)


def _frozen(a):
    a = np.array(a, dtype=np.float64)
    a.flags.writeable = False
    return a


class Building:
    """A shear building of 1 to 10 storeys on a friction base, with optional friction dampers.

    SI units throughout.  Validated once, here; immutable afterwards.

    Parameters
    ----------
    masses : sequence of float
        Floor masses (kg, > 0); ``masses[i]`` is the floor above storey ``i`` (``i = 0``
        the first storey above the base).  Their number is the number of storeys, 1 to 10.
    stiffnesses : sequence of float
        Storey stiffnesses (N/m, > 0), one per storey.
    damping : float or sequence of float
        Modal damping ratio of the fixed-base building, in [0, 1): one for every mode, or
        one per mode (ascending frequency).
    base_mass : float, optional
        Mass of the base slab (kg, > 0); ``None``: as heavy as the first floor.
    base_period : float, optional
        Period of the base's restoring spring, ``2 pi sqrt(M_tot / k_b)`` with the total
        mass (s, > 0); ``None``: a flat slider without spring.
    mu : float
        Kinetic friction coefficient of the base slider (>= 0).  Required: there is no
        typical value to assume (flat PTFE-steel sliders run from ~0.03 to ~0.12).
    mu_static : float, optional
        Static friction coefficient (>= mu; ``None``: mu, classical Coulomb).
    base_zeta : float
        Damping ratio of the base dashpot, ``c_b = 2 base_zeta M_tot omega_b`` (>= 0;
        non-zero only with a ``base_period``).
    dampers : sequence of tuple
        Friction dampers, ``(storey, slip_force, static_slip_force)`` each (forces in N,
        ``0 <= slip_force <= static_slip_force``; a pair ``(storey, slip_force)`` means
        equal forces), at most one per storey; each acts on its storey's drift.

    Raises
    ------
    ParameterError
        On one line naming the item and its allowed range: a non-positive or non-finite
        mass or stiffness (with its index), fewer than 1 or more than 10 storeys,
        mismatched list lengths, a damping ratio outside [0, 1) or a list of the wrong
        length, ``base_mass <= 0``, ``base_period <= 0``, ``base_zeta < 0`` or non-zero
        without a ``base_period``, ``mu < 0``, ``mu_static < mu``, a damper's storey out of
        range or taken twice, a negative slip force, a static slip force below the kinetic.

    Examples
    --------
    >>> b = Building([2e5, 2e5], [4e8, 3e8], base_period=2.5, mu=0.06)
    >>> b.n_storeys, b.total_mass
    (2, 600000.0)
    """

    __slots__ = ("masses", "stiffnesses", "damping", "base_mass", "base_period", "mu",
                 "mu_static", "base_zeta", "dampers", "_given_base_mass", "_omega", "_Phi",
                 "_Cs", "_si", "_frozen_done")

    def __init__(self, masses, stiffnesses, damping=0.02, base_mass=None, base_period=None,
                 *, mu, mu_static=None, base_zeta=0.0, dampers=()):
        set_ = super().__setattr__
        m, k = _storey_count(masses, stiffnesses)
        n = len(m)
        z = _damping_ratios(damping, n)
        mb = m[0] if base_mass is None else _real(
            "base_mass", base_mass, lambda v: v > 0, "a finite mass > 0 (kg) or None")
        tb = None if base_period is None else _real(
            "base_period", base_period, lambda v: v > 0, "a finite period > 0 (s) or None")
        mu_ = _real("mu", mu, lambda v: v >= 0, "a finite friction coefficient >= 0")
        mus = mu_ if mu_static is None else _real(
            "mu_static", mu_static, lambda v: v >= mu_, f"a finite number >= mu = {mu!r}")
        zb = _real("base_zeta", base_zeta, lambda v: v >= 0, "a finite damping ratio >= 0")
        if zb > 0 and tb is None:
            raise ParameterError(f"base_zeta = {base_zeta!r} needs a base_period: the base "
                                 "dashpot is 2 base_zeta M_tot omega_b")
        for name, value in (("masses", m), ("stiffnesses", k), ("damping", z), ("base_mass", mb),
                            ("base_period", tb), ("mu", mu_), ("mu_static", mus),
                            ("base_zeta", zb), ("dampers", _damper_list(dampers, n)),
                            ("_given_base_mass", None if base_mass is None else mb)):
            set_(name, value)
        om, Phi, Cs = shear_building_modes(m, k, z)
        set_("_omega", _frozen(om))
        set_("_Phi", _frozen(Phi))
        set_("_Cs", _frozen(Cs))
        set_("_si", self._assemble())

    def __setattr__(self, name, value):
        raise AttributeError(f"a Building is immutable: make a new one (cannot set {name})")

    def __reduce__(self):
        # pickle and copy rebuild it from its arguments (its attributes cannot be set)
        return (_rebuild, ({**self.parameters(), "base_mass": self._given_base_mass},))

    def __delattr__(self, name):
        raise AttributeError(f"a Building is immutable (cannot delete {name})")

    def _key(self):
        return (self.masses, self.stiffnesses, self.damping, self.base_mass, self.base_period,
                self.mu, self.mu_static, self.base_zeta, self.dampers)

    def __eq__(self, other):
        if not isinstance(other, Building):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    def __repr__(self):
        def num(v):  # short where that is exact, else the shortest exact repr
            short = f"{v:g}"
            return short if float(short) == v else repr(v)

        def seq(vs):
            if len(set(vs)) == 1 and len(vs) > 1:
                return f"[{num(vs[0])}] * {len(vs)}"
            return "[" + ", ".join(num(v) for v in vs) + "]"

        damping = num(self.damping[0]) if len(set(self.damping)) == 1 else seq(self.damping)
        parts = [f"masses={seq(self.masses)}", f"stiffnesses={seq(self.stiffnesses)}",
                 f"damping={damping}"]
        if self._given_base_mass is not None:
            parts.append(f"base_mass={num(self.base_mass)}")
        if self.base_period is not None:
            parts.append(f"base_period={num(self.base_period)}")
        parts.append(f"mu={num(self.mu)}")
        if self.mu_static != self.mu:
            parts.append(f"mu_static={num(self.mu_static)}")
        if self.base_zeta:
            parts.append(f"base_zeta={num(self.base_zeta)}")
        if self.dampers:
            parts.append("dampers=[" + ", ".join(f"({s}, {num(fk)}, {num(fs)})"
                                                 for s, fk, fs in self.dampers) + "]")
        return "Building(" + ", ".join(parts) + ")"

    # ----------------------------------------------------------------- the building
    @property
    def n_storeys(self):
        """Number of storeys ``n`` (floors above the base slab)."""
        return len(self.masses)

    @property
    def n_dof(self):
        """Degrees of freedom ``N = n + 1``: the base slab and each floor."""
        return len(self.masses) + 1

    @property
    def n_contacts(self):
        """Friction contacts: the base slider, then each damper."""
        return 1 + len(self.dampers)

    @property
    def total_mass(self):
        """``M_tot = base_mass + sum(masses)`` (kg), the weight on the slider over g."""
        return float(self.base_mass + math.fsum(self.masses))

    @property
    def fixed_base_frequencies(self):
        """Circular frequencies of the fixed-base building (rad/s, ascending)."""
        return self._omega

    @property
    def fixed_base_periods(self):
        """Periods of the fixed-base building (s, the fundamental first)."""
        return _frozen(2.0 * np.pi / self._omega)

    @property
    def fixed_base_modes(self):
        """Mass-normalised mode shapes of the fixed-base building (n x n, columns)."""
        return self._Phi

    @property
    def base_stiffness(self):
        """``k_b = M_tot omega_b^2`` (N/m; 0 without a base_period)."""
        if self.base_period is None:
            return 0.0
        return self.total_mass * (2.0 * math.pi / self.base_period) ** 2

    @property
    def base_damping(self):
        """``c_b = 2 base_zeta M_tot omega_b`` (N s/m; 0 without a base_period)."""
        if self.base_period is None:
            return 0.0
        return 2.0 * self.base_zeta * self.total_mass * 2.0 * math.pi / self.base_period

    def _assemble(self):
        n = self.n_storeys
        N = n + 1
        mass = np.concatenate(([self.base_mass], self.masses))
        T = np.hstack((-np.ones((n, 1)), np.eye(n)))
        K = T.T @ _shear_stiffness(self.stiffnesses) @ T
        K[0, 0] += self.base_stiffness
        C = T.T @ np.asarray(self._Cs) @ T
        C[0, 0] += self.base_damping
        G_ = np.zeros((self.n_contacts, N))
        G_[0, 0] = 1.0
        weight = self.total_mass * G
        f_kin = [self.mu * weight]
        f_static = [self.mu_static * weight]
        for row, (storey, fk, fs) in enumerate(self.dampers, start=1):
            G_[row, storey + 1], G_[row, storey] = 1.0, -1.0  # the storey's drift
            f_kin.append(fk)
            f_static.append(fs)
        return BuildingMatrices(_frozen(mass), _frozen(K), _frozen(0.5 * (C + C.T)),
                                _frozen(G_), _frozen(f_kin), _frozen(f_static))

    @property
    def matrices(self):
        """The SI coefficients (:class:`BuildingMatrices`: kg, N/m, N s/m, 1, N, N)."""
        return self._si

    # ------------------------------------------------------ the dimensionless scales
    @property
    def omega_ref(self):
        """The reference circular frequency: the fixed-base fundamental one (rad/s)."""
        return float(self._omega[0])

    @property
    def time_scale(self):
        """Seconds per unit of ``tau = omega_ref t``: ``1 / omega_ref``."""
        return 1.0 / self.omega_ref

    @property
    def length_scale(self):
        """Metres per dimensionless length: ``g / omega_ref^2``."""
        return G / self.omega_ref ** 2

    @property
    def velocity_scale(self):
        """m/s per dimensionless velocity: ``g / omega_ref``."""
        return G / self.omega_ref

    @property
    def acceleration_scale(self):
        """m/s^2 per dimensionless acceleration: ``g``."""
        return G

    @property
    def force_scale(self):
        """Newtons per dimensionless force: ``M_tot g``."""
        return self.total_mass * G

    @property
    def energy_scale(self):
        """Joules per dimensionless energy: ``M_tot g^2 / omega_ref^2``."""
        return self.total_mass * G * self.length_scale

    def dimensionless(self):
        """The coefficients in the dimensionless form the solver runs.

        Masses over ``M_tot``, stiffnesses over ``M_tot omega_ref^2``, damping over
        ``M_tot omega_ref``, forces over ``M_tot g`` (``G`` unchanged): with ``q`` in
        :attr:`length_scale` and ``tau = omega_ref t`` the equations of motion keep
        their form, the ground acceleration in units of ``g``.

        Returns
        -------
        BuildingMatrices
            New arrays (writeable).
        """
        si = self._si
        mt, w = self.total_mass, self.omega_ref
        return BuildingMatrices(si.mass / mt, si.K / (mt * w * w), si.C / (mt * w),
                                np.array(si.G), si.f_kin / self.force_scale,
                                si.f_static / self.force_scale)

    def parameters(self):
        """The constructor's arguments as plain Python values (``base_mass`` resolved).

        ``Building(**b.parameters()) == b``.
        """
        return {"masses": list(self.masses), "stiffnesses": list(self.stiffnesses),
                "damping": list(self.damping), "base_mass": self.base_mass,
                "base_period": self.base_period, "mu": self.mu, "mu_static": self.mu_static,
                "base_zeta": self.base_zeta, "dampers": [list(d) for d in self.dampers]}
