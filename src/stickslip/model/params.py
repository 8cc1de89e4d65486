"""Parameter validation and the conversion between physical and dimensionless units.

The core is dimensionless (paper, Sec. 2): time ``tau = omega t`` with
``omega = sqrt(k/m)``, lengths in ``x_s = F_s / k``, velocities in
``omega x_s``, and

* ``a = A / x_s``        -- base amplitude, ``a >= 0``;
* ``Omega = omega_b / omega`` -- frequency ratio, ``Omega > 0``;
* ``eta = F_k / F_s``    -- kinetic/static friction ratio, ``0 <= eta <= 1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ParameterError",
    "validate_model",
    "validate_positive",
    "validate_extended",
    "validate_phase",
    "PhysicalSystem",
    "Scales",
]


class ParameterError(ValueError):
    """A parameter lies outside the model; the message names it and the allowed range."""


def _as_array(name, value):
    if isinstance(value, (float, int)):  # Python's and numpy's float64, int, bool
        # the common scalar call: plain float checks, no array reductions
        # (np.all/np.any cost microseconds each, simulate() makes ~14 of them)
        if not math.isfinite(value):
            raise ParameterError(f"{name} must be finite, got {value!r}")
        return np.asarray(float(value))
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} must be a real number, got {value!r}") from exc
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return arr


def _scalar_or_none(value):
    """``float(value)`` for a finite scalar of the fast path's types, else None."""
    if isinstance(value, (float, int)):
        v = float(value)
        if -math.inf < v < math.inf:
            return v
    return None


def _in_model_range(a, Omega, eta):
    """True for floats inside :func:`validate_model`'s ranges (plain float comparisons).

    The scalar fast path: True guarantees that :func:`validate_model` passes; False
    (NaN and infinities included) says only that it must be asked.
    """
    return 0.0 <= a < math.inf and 0.0 < Omega < math.inf and 0.0 <= eta <= 1.0


def _in_extended_range(zeta, a_A, Omega_A, phi_A):
    """True for floats inside :func:`validate_extended`'s ranges (plain float comparisons).

    As :func:`_in_model_range`, for the extended model's parameters (``Omega_A`` a
    float, not None), the undamped resonance of the spring support included.
    """
    if not (0.0 <= zeta < math.inf and 0.0 <= a_A < math.inf and 0.0 < Omega_A < math.inf
            and 0.0 <= phi_A < 2 * math.pi):
        return False
    return not (zeta == 0.0 and a_A > 0.0 and abs((1 - Omega_A) * (1 + Omega_A)) < 1e-6)


def _scalars(*values):
    """The values as floats when every one is a scalar of the fast path's types, else None."""
    for v in values:
        if not isinstance(v, (float, int)):
            return None
    return [float(v) for v in values]


def validate_model(a, Omega, eta):
    """Check (a, Omega, eta) against the model's ranges; arrays are checked element-wise.

    Raises
    ------
    ParameterError
        Naming the first offending parameter and its allowed range.
    """
    v = _scalars(a, Omega, eta)
    if v is not None and _in_model_range(*v):  # scalars in range: no array is checked
        return np.asarray(v[0]), np.asarray(v[1]), np.asarray(v[2])
    a_, om_, eta_ = (_as_array(*nv) for nv in (("a", a), ("Omega", Omega), ("eta", eta)))
    _refuse(a_ < 0, "a (dimensionless base amplitude A/x_s) must be >= 0, got {!r}", a)
    _refuse(om_ <= 0, "Omega (frequency ratio omega_b/omega) must be > 0, got {!r}", Omega)
    _refuse((eta_ < 0) | (eta_ > 1),
            "eta (kinetic/static friction ratio F_k/F_s) must lie in [0, 1], got {!r}", eta)
    return a_, om_, eta_


def _refuse(bad, message, value):
    """Raise ParameterError(message.format(value)) where any element of ``bad`` is true.

    The message is formatted only then: the repr of a sweep's parameter arrays costs
    ~0.4 ms each, and a sweep chunk validates ~100 batches.
    """
    if np.any(bad):
        raise ParameterError(message.format(value))


def validate_extended(zeta, a_A, Omega_A, phi_A):
    """Check the extended model's parameters (dashpot and moving spring support).

    ``zeta >= 0`` (damping ratio c / (2 sqrt(k m))), ``a_A >= 0`` (amplitude of the
    spring support A in x_s), ``Omega_A > 0`` (its frequency ratio), ``phi_A`` in
    ``[0, 2 pi)`` (its phase at tau = 0); all finite.  Arrays are checked
    element-wise.  Within 1e-6 of the undamped resonance of the spring support
    (``zeta = 0``, ``Omega_A = 1``, ``a_A > 0``) the closed form of the forced
    response loses more than ~1e-10 of its accuracy, so it is refused there.

    Raises
    ------
    ParameterError
        Naming the first offending parameter and its allowed range.
    """
    v = _scalars(zeta, a_A, Omega_A, phi_A)
    if v is not None and _in_extended_range(*v):  # scalars in range: no array is checked
        return tuple(np.asarray(x) for x in v)
    z = _as_array("zeta", zeta)
    aa = _as_array("a_A", a_A)
    oa = _as_array("Omega_A", Omega_A)
    ph = validate_phase("phi_A", phi_A, "spring support phase at tau = 0")
    _refuse(z < 0, "zeta (damping ratio c/(2 sqrt(k m))) must be >= 0, got {!r}", zeta)
    _refuse(aa < 0, "a_A (spring support amplitude A_A/x_s) must be >= 0, got {!r}", a_A)
    _refuse(oa <= 0, "Omega_A (spring support frequency ratio omega_A/omega) must be > 0, "
                     "got {!r}", Omega_A)
    z, aa, oa = np.broadcast_arrays(z, aa, oa)
    if np.any((z == 0) & (aa > 0) & (np.abs((1 - oa) * (1 + oa)) < 1e-6)):
        raise ParameterError(
            f"Omega_A must stay 1e-6 away from 1 (undamped resonance of the spring support) "
            f"when zeta = 0 and a_A > 0, got Omega_A={Omega_A!r}")
    return z, aa, oa, ph


def validate_phase(name, value, meaning="forcing phase at tau = 0"):
    """A phase in ``[0, 2 pi)`` (scalar or element-wise); returns it as a float array.

    Raises
    ------
    ParameterError
        Naming the parameter and the allowed range.
    """
    v = _scalar_or_none(value)
    if v is not None and 0.0 <= v < 2 * math.pi:  # a scalar in range: no array checks
        return np.asarray(v)
    ph = _as_array(name, value)
    if np.any((ph < 0) | (ph >= 2 * math.pi)):
        raise ParameterError(f"{name} ({meaning}) must lie in [0, 2 pi), got {value!r}")
    return ph


def validate_positive(name, value, *, allow_zero=False):
    """A finite positive (or non-negative) scalar, else ParameterError."""
    v = _scalar_or_none(value)
    if v is not None and (v > 0.0 or (allow_zero and v == 0.0)):
        return v  # the common call: a plain float comparison
    v = _as_array(name, value)
    if v.ndim != 0:
        raise ParameterError(f"{name} must be a scalar, got {value!r}")
    v = float(v)
    if allow_zero and v < 0:
        raise ParameterError(f"{name} must be >= 0, got {value!r}")
    if not allow_zero and v <= 0:
        raise ParameterError(f"{name} must be > 0, got {value!r}")
    return v


def validate_finite(name, value):
    """A finite scalar, else ParameterError."""
    v = _scalar_or_none(value)
    if v is not None:
        return v
    v = _as_array(name, value)
    if v.ndim != 0:
        raise ParameterError(f"{name} must be a scalar, got {value!r}")
    return float(v)


@dataclass(frozen=True)
class Scales:
    """Scales that turn dimensionless results back into SI units.

    A dimensionless time ``tau`` is ``tau * time`` seconds, a position ``x`` is
    ``x * length`` metres, a velocity ``v * velocity`` m/s and a force ``f * force``
    newtons.
    """

    omega: float  #: natural angular frequency sqrt(k/m), rad/s
    length: float  #: x_s = F_s / k, m
    velocity: float  #: omega * x_s, m/s
    time: float  #: 1 / omega, s (t = tau * time)
    force: float  #: F_s, N


@dataclass(frozen=True)
class PhysicalSystem:
    """The oscillator of the paper's eq. (1) in SI units (Fig. 4 by default: c = 0, A fixed).

    A block of mass ``m`` on a spring ``k`` (and a dashpot ``c`` beside it) whose far
    end, the support A, moves as ``A_A sin(omega_A t + phi_A)`` (fixed by default),
    dragged by dry friction (static ``F_s``, kinetic ``F_k``) over a support B that
    moves as ``A sin(omega_b t)``.  ``System(**p.model_parameters())`` is its
    dimensionless :class:`stickslip.System`; ``simulate(physical_system, t_end)`` takes
    ``t_end`` in seconds and returns SI results.

    Parameters
    ----------
    m : float
        Mass of the block, kg (> 0).
    k : float
        Spring stiffness, N/m (> 0).
    F_s : float
        Static friction force, N (> 0).
    F_k : float
        Kinetic friction force, N (0 <= F_k <= F_s).
    A : float
        Amplitude of the support B's motion, m (>= 0).
    omega_b : float
        Angular frequency of the support B's motion, rad/s (> 0).
    c : float
        Viscous damping of a dashpot beside the spring, N s/m (>= 0, default 0):
        ``zeta = c / (2 sqrt(k m))``.
    A_A : float
        Amplitude of the spring support A's motion, m (>= 0, default 0: fixed).
    omega_A : float, optional
        Its angular frequency, rad/s (> 0; default ``omega_b``).
    phi_A : float
        Its phase at t = 0, rad, in [0, 2 pi) (default 0).

    Raises
    ------
    ParameterError
        A parameter outside its range, named with the allowed range.
    """

    m: float
    k: float
    F_s: float
    F_k: float
    A: float
    omega_b: float
    c: float = 0.0
    A_A: float = 0.0
    omega_A: float | None = None
    phi_A: float = 0.0

    def __post_init__(self):
        for name in ("m", "k", "F_s", "omega_b"):
            validate_positive(name, getattr(self, name))
        for name in ("A", "F_k", "c", "A_A"):
            validate_positive(name, getattr(self, name), allow_zero=True)
        if self.omega_A is not None:
            validate_positive("omega_A", self.omega_A)
        validate_phase("phi_A", self.phi_A, "spring support phase at t = 0, rad")
        if self.F_k > self.F_s:
            raise ParameterError(
                f"F_k must not exceed F_s (eta = F_k/F_s in [0, 1]); got F_k={self.F_k!r}, "
                f"F_s={self.F_s!r}")

    @property
    def scales(self) -> Scales:
        """The SI scales of time, length, velocity and force (:class:`Scales`)."""
        omega = math.sqrt(self.k / self.m)
        x_s = self.F_s / self.k
        return Scales(omega=omega, length=x_s, velocity=omega * x_s, time=1.0 / omega,
                      force=self.F_s)

    def dimensionless(self):
        """Return ``(a, Omega, eta)``."""
        sc = self.scales
        return self.A / sc.length, self.omega_b / sc.omega, self.F_k / self.F_s

    def model_parameters(self):
        """The dimensionless model: ``{a, Omega, eta, zeta, a_A, Omega_A, phi_A}``.

        ``zeta = c / (2 sqrt(k m))``, ``a_A = A_A / x_s``, ``Omega_A = omega_A / omega``
        (None when ``omega_A`` is not given): ``System(**p.model_parameters())``.
        """
        sc = self.scales
        a, Omega, eta = self.dimensionless()
        return {"a": a, "Omega": Omega, "eta": eta,
                "zeta": self.c / (2.0 * math.sqrt(self.k * self.m)), "a_A": self.A_A / sc.length,
                "Omega_A": None if self.omega_A is None else self.omega_A / sc.omega,
                "phi_A": self.phi_A}

    def attrs(self):
        """The physical parameters and scales as Dataset attributes (SI units in the names).

        Only the parameters that are set (``c``, ``A_A``, ``omega_A``, ``phi_A`` when
        not their defaults) are listed beside the paper's six.
        """
        sc = self.scales
        out = {"m_kg": float(self.m), "k_N_per_m": float(self.k), "F_s_N": float(self.F_s),
               "F_k_N": float(self.F_k), "A_m": float(self.A),
               "omega_b_rad_per_s": float(self.omega_b)}
        if self.c:
            out["c_N_s_per_m"] = float(self.c)
        if self.A_A:
            out["A_A_m"] = float(self.A_A)
            out["omega_A_rad_per_s"] = float(self.omega_b if self.omega_A is None
                                             else self.omega_A)
            out["phi_A_rad"] = float(self.phi_A)
        out.update({"time_scale_s": sc.time, "length_scale_m": sc.length,
                    "velocity_scale_m_per_s": sc.velocity, "force_scale_N": sc.force})
        return out


def validate_spring(alpha, u_y, z0):
    """Check the bilinear hysteretic spring's parameters; returns them as floats.

    ``alpha`` in ``[0, 1]`` (post-yield stiffness ratio; 1 is the linear spring),
    ``u_y > 0`` (yield displacement in x_s; ``inf`` is the linear spring) and
    ``|z0| <= u_y`` (the plastic part's initial state; it must be 0 for a linear
    spring, where it would have no effect).

    Raises
    ------
    ParameterError
        Naming the offending parameter and its allowed range.
    """
    values = []
    for name, value in (("alpha", alpha), ("u_y", u_y), ("z0", z0)):
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} must be a real number, got {value!r}") from None
        if math.isnan(number):
            raise ParameterError(f"{name} must be a number, got {value!r}")
        values.append(number)
    alpha, u_y, z0 = values
    if not 0.0 <= alpha <= 1.0:
        raise ParameterError(f"alpha (post-yield stiffness ratio) must lie in [0, 1], "
                             f"got {alpha!r}")
    if not u_y > 0.0:
        raise ParameterError(f"u_y (yield displacement in x_s) must be > 0 (inf: a linear "
                             f"spring), got {u_y!r}")
    if not math.isfinite(z0) or abs(z0) > u_y:
        raise ParameterError(f"z0 (initial plastic state) must satisfy |z0| <= u_y = {u_y!r}, "
                             f"got {z0!r}")
    if z0 != 0.0 and (alpha == 1.0 or math.isinf(u_y)):
        raise ParameterError(f"z0 must be 0 for a linear spring (alpha = 1 or u_y = inf), "
                             f"got {z0!r}")
    return alpha, u_y, z0
