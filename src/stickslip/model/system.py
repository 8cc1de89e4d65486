"""One description of the oscillator: :class:`System`, passed to every analysis.

The model of the paper's equation (1), dimensionless (``docs/physics.md``)::

    x'' + 2 zeta (x' - x_A') + (x - x_A) = f,
    x_B = a sin(Omega tau + phase0),   x_A = a_A sin(Omega_A tau + phi_A),

with the modified Coulomb law on the relative velocity ``x' - x_B'``.  ``zeta = 0``
and ``a_A = 0`` is the paper's model, whose closed forms the engine then uses;
anything else runs the extended kernel.  Which kernel runs is decided below the
API, from the system (:meth:`System.kernel_kind`), never by the caller.

A system is validated once, when it is made; it is immutable and hashable, so it
can key caches and travel to worker processes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

from .metadata import MODEL_ATTRS  # noqa: F401 (re-exported)
from .params import (ParameterError, _in_extended_range, _in_model_range, validate_extended,
                     validate_model, validate_spring)

__all__ = ["System", "as_system", "MODEL_ATTRS", "common_periods", "COMMON_PERIOD_MAX",
           "COMMON_PERIOD_RTOL"]

#: Longest common forcing period looked for, in base periods (``q`` of Omega_A/Omega = p/q).
COMMON_PERIOD_MAX = 64
#: Relative tolerance of ``Omega_A / Omega = p / q`` for the forcing to count as periodic.
COMMON_PERIOD_RTOL = 1e-12
# the fields converted to float and validated when a System is made
_FIELDS = ("a", "Omega", "eta", "zeta", "a_A", "phi_A", "Omega_A")


@dataclass(frozen=True)
class System:
    """The oscillator: base amplitude and frequency, friction ratio, dashpot, spring support.

    Parameters
    ----------
    a : float
        Base (friction support B) amplitude ``A / x_s``, ``>= 0``.
    Omega : float
        Base frequency ratio ``omega_b / omega``, ``> 0``.
    eta : float
        Kinetic/static friction ratio ``F_k / F_s`` in ``[0, 1]``.
    zeta : float
        Damping ratio ``c / (2 sqrt(k m))`` of a dashpot beside the spring, ``>= 0``.
    a_A : float
        Amplitude of the spring support A, ``>= 0`` (0: fixed).
    Omega_A : float, optional
        Its frequency ratio (``> 0``; default ``Omega``).
    phi_A : float
        Its phase at ``tau = 0``, in ``[0, 2 pi)``.
    alpha : float
        Post-yield stiffness ratio of a bilinear hysteretic spring, in ``[0, 1]``
        (1: the linear spring).  The spring force is ``alpha u + (1 - alpha) z``,
        ``u = x - x_A``, with the elasto-plastic part ``|z| <= u_y``.
    u_y : float
        Yield displacement ``> 0`` in ``x_s`` (``inf``: the linear spring).
    z0 : float
        The plastic part's state at ``tau = 0``, ``|z0| <= u_y`` (0 for a linear spring).

    Raises
    ------
    ParameterError
        A parameter outside its range, named with the allowed range.

    Examples
    --------
    >>> from stickslip import System, classify
    >>> s = System(10.0, 0.6, 1/3, zeta=0.05)
    >>> s.kernel_kind, s.common_period
    ('extended', 1)
    """

    a: float
    Omega: float
    eta: float
    zeta: float = 0.0
    a_A: float = 0.0
    Omega_A: float | None = None
    phi_A: float = 0.0
    alpha: float = 1.0
    u_y: float = math.inf
    z0: float = 0.0
    _q: int = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        a, om, om_A = self.a, self.Omega, self.Omega_A
        # the common call gives floats: one chain of type checks, nothing to convert
        if not (type(a) is type(om) is type(self.eta) is type(self.zeta) is type(self.a_A)
                is type(self.phi_A) is float and (om_A is None or type(om_A) is float)):
            self._to_floats()
            a, om, om_A = self.a, self.Omega, self.Omega_A
        om_A = om if om_A is None else om_A
        # plain float comparisons first; the validators (their messages, their
        # array checks) only for a point outside the ranges
        if not (_in_model_range(a, om, self.eta)
                and _in_extended_range(self.zeta, self.a_A, om_A, self.phi_A)):
            validate_model(a, om, self.eta)
            validate_extended(self.zeta, self.a_A, om_A, self.phi_A)
        if not (self.alpha == 1.0 and self.u_y == math.inf and self.z0 == 0.0):
            alpha, u_y, z0 = validate_spring(self.alpha, self.u_y, self.z0)
            object.__setattr__(self, "alpha", alpha)
            object.__setattr__(self, "u_y", u_y)
            object.__setattr__(self, "z0", z0)
        object.__setattr__(self, "_q", _common_period(self.a_A, self.Omega, self.omega_a))

    def _to_floats(self):
        """The model's fields as floats (``Omega_A`` may stay None)."""
        for name in _FIELDS:
            value = getattr(self, name)
            if value is None and name == "Omega_A":
                continue
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise ParameterError(f"{name} must be a real number, got {value!r}") from None
            object.__setattr__(self, name, number)

    @property
    def omega_a(self):
        """The spring support's frequency ratio (``Omega`` when not given)."""
        return self.Omega if self.Omega_A is None else self.Omega_A

    @property
    def is_hysteretic(self):
        """True when the spring yields (``alpha < 1`` and a finite ``u_y``)."""
        return self.alpha < 1.0 and self.u_y < math.inf

    @property
    def is_paper_model(self):
        """True for the paper's model (no dashpot, fixed spring support, linear spring)."""
        return self.zeta == 0.0 and self.a_A == 0.0 and not self.is_hysteretic

    @property
    def kernel_kind(self):
        """``"paper"`` (the closed forms of Sec. 2), ``"extended"`` or ``"hysteretic"``.

        The hysteretic spring runs the engine that takes the system as data
        (``docs/engine.md``); the linear spring its two closed-form fast paths.
        """
        if self.is_hysteretic:
            return "hysteretic"
        return "paper" if self.is_paper_model else "extended"

    def require_linear_spring(self, what):
        """Refuse a hysteretic system where ``what`` supports only the linear spring.

        Raises
        ------
        ParameterError
            The system's spring yields (``alpha < 1`` and a finite ``u_y``).
        """
        if self.is_hysteretic:
            raise ParameterError(
                f"{what} supports the linear spring only (alpha = 1 or u_y = inf), got "
                f"alpha={self.alpha!r}, u_y={self.u_y!r}; simulate() runs the hysteretic "
                f"spring")

    @property
    def common_period(self):
        """Forcing period in base periods: ``q`` where ``Omega_A / Omega = p / q``.

        1 for a fixed spring support; 0 where the ratio is not ``p / q`` with
        ``q <= COMMON_PERIOD_MAX`` within ``COMMON_PERIOD_RTOL`` (the forcing is
        then quasi-periodic and no stroboscopic map exists).
        """
        return self._q

    def model_kwargs(self):
        """The extended-model keywords of the engine's functions (``zeta``, ``a_A``, ...)."""
        return {"zeta": self.zeta, "a_A": self.a_A, "Omega_A": self.Omega_A,
                "phi_A": self.phi_A}


def _common_period(a_A, Omega, Omega_A):
    if a_A == 0.0:
        return 1
    ratio = Omega_A / Omega
    frac = Fraction(ratio).limit_denominator(COMMON_PERIOD_MAX)
    if abs(frac.numerator / frac.denominator - ratio) <= COMMON_PERIOD_RTOL * ratio:
        return int(frac.denominator)
    return 0


def common_periods(a_A, Omega, Omega_A):
    """:meth:`System.common_period` of arrays of points (numpy in, int64 numpy out)."""
    import numpy as np

    a_A, Omega, Omega_A = np.broadcast_arrays(np.asarray(a_A, float), np.asarray(Omega, float),
                                              np.asarray(Omega_A, float))
    out = np.empty(a_A.shape, dtype=np.int64)
    for i in np.ndindex(a_A.shape):
        out[i] = _common_period(float(a_A[i]), float(Omega[i]), float(Omega_A[i]))
    return out



def as_system(a, Omega=None, eta=None, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0,
              alpha=1.0, u_y=math.inf, z0=0.0, hysteretic=False):
    """The :class:`System` of an entry point's arguments: a system, or today's keywords.

    ``hysteretic=False`` (the analyses that support the linear spring only) refuses a
    system whose spring yields.

    Raises
    ------
    ParameterError
        A system given together with model parameters, a missing ``Omega`` or
        ``eta``, a parameter outside its range, or a hysteretic spring where
        ``hysteretic`` is False.
    """
    if isinstance(a, System):
        if Omega is not None or eta is not None or zeta != 0.0 or a_A != 0.0 \
                or Omega_A is not None or phi_A != 0.0 or alpha != 1.0 or u_y != math.inf \
                or z0 != 0.0:
            raise ParameterError("give either a System or the model parameters (a, Omega, "
                                 "eta, zeta, a_A, Omega_A, phi_A, alpha, u_y, z0), not both")
        if not hysteretic:
            a.require_linear_spring("this analysis")
        return a
    if Omega is None or eta is None:
        raise ParameterError("Omega and eta are required (or pass a System as the first "
                             "argument)")
    system = System(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A,
                    alpha=alpha, u_y=u_y, z0=z0)
    if not hysteretic:
        system.require_linear_spring("this analysis")
    return system
