"""Fixed points of the p-fold stroboscopic map, their derivatives and their event structure.

The map is ``P^p``: ``p`` forcing periods from forcing phase 0, evaluated by the
compiled batch kernel (:func:`stickslip.solve.sweep.run_sweep`).  Everything a
continuation step needs comes from here:

* the residual ``R(y, lam) = P^p(y; lam) - y`` -- the kernel's exact
  event-driven solution, so a point with a small residual *is* an orbit;
* the state Jacobian ``dR/dy = M - I`` with ``M`` the exact monodromy
  (product of the kernel's one-period tangent maps: phase flows and
  saltation matrices);
* the parameter derivative ``dR/dlam`` by central differences of the kernel;
* the event signature over ``p`` periods and the margins of every event-
  structure boundary (test functions of the non-smooth bifurcations).
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.kernels import engine as eng
from stickslip.model.params import ParameterError
from stickslip.solve.sweep import run_sweep
from stickslip.solve.trajectory import simulate

__all__ = ["PARAMETERS", "Model", "Evaluation", "MARGIN_NAMES"]

#: Continuation parameters: name -> (lower bound, lower bound included, upper bound, meaning).
PARAMETERS = {
    "a": (0.0, True, math.inf, "dimensionless base amplitude A/x_s"),
    "Omega": (0.0, False, math.inf, "frequency ratio omega_b/omega"),
    "eta": (0.0, True, 1.0, "kinetic/static friction ratio F_k/F_s"),
    "zeta": (0.0, True, math.inf, "dashpot ratio c/(2 sqrt(k m))"),
    "a_A": (0.0, True, math.inf, "spring-support amplitude A_A/x_s"),
    "Omega_A": (0.0, False, math.inf, "spring-support frequency ratio"),
}

#: Event letters of a signature: stick start, stick end, reversal.
EVENT_LETTERS = {eng.EV_STICK_START: "S", eng.EV_STICK_END: "E", eng.EV_REVERSAL: "R"}

#: Event-structure margins (test functions of the non-smooth boundaries); each is
#: positive on the branch and zero where the event sequence changes.
MARGIN_NAMES = ("graze", "reversal", "stick_start", "slide_length", "stick_graze", "stick_end")


def canonical_signature(signature):
    """The signature up to rotation (its smallest rotation): the same orbit whose events
    have moved across the section at forcing phase 0 has the same canonical form."""
    if not signature:
        return signature
    return min(signature[k:] + signature[:k] for k in range(len(signature)))

#: Relative step of the central differences in the parameter.
FD_STEP = 1e-6
# |v - v_B(0)| <= STUCK_SNAP (1 + |v_B(0)|): the section point sticks to the support
# (Newton's v equation is linear there, v = a Omega, so its iterates land on it to rounding)
STUCK_SNAP = 1e-9


def _plain(value):
    """A number as Python writes a float or an int (``0.01``, not ``np.float64(0.01)``).

    Messages quote values with it; anything but a numpy scalar keeps its ``repr``.
    """
    if isinstance(value, np.generic):
        value = value.item()
    return repr(value)


def check_parameter(name, value, label=None):
    """Raise :class:`ParameterError` unless ``value`` is allowed for parameter ``name``.

    Raises
    ------
    ParameterError
        ``name`` is not a continuation parameter or ``value`` lies outside its range.
    """
    return check_in_table(name, value, label, PARAMETERS)


def check_in_table(name, value, label, table, of=""):
    """``value`` as a float if it lies in ``table[name]``'s range, else a ParameterError.

    An entry is ``(lo, lo_in, hi, meaning)`` (``hi`` included) or ``(lo, lo_in, hi,
    hi_in, meaning)``; ``of`` qualifies the list of names in the message (" with a
    yielding spring").

    Raises
    ------
    ParameterError
        ``name`` is not in ``table``, or ``value`` is not a finite number in its range.
    """
    if name not in table:
        raise ParameterError(f"parameter must be one of {sorted(table)}{of}, got {name!r}")
    entry = table[name]
    lo, lo_in, hi = entry[:3]
    hi_in, meaning = (True, entry[3]) if len(entry) == 4 else entry[3:]
    label = label or name
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{label} ({meaning}) must be a finite number, got {_plain(value)}") \
            from None
    ok = (math.isfinite(v) and (v >= lo if lo_in else v > lo)
          and (v <= hi if hi_in else v < hi))
    if not ok:
        left, right = ("[" if lo_in else "("), ("]" if hi_in else ")")
        rng = (f"in {left}{lo:g}, {hi:g}{right}" if hi < math.inf else
               (f">= {lo:g}" if lo_in else f"> {lo:g}"))
        raise ParameterError(f"{label} ({meaning}) must be finite and {rng}, got {_plain(value)}")
    return v


def support_velocity(q):
    """The friction support's velocity at forcing phase 0, ``a Omega`` (parameters ``q``)."""
    return q["a"] * q["Omega"]


def stuck_to_support(v, q):
    """``v`` within STUCK_SNAP of :func:`support_velocity`: the section point sticks."""
    v_b = support_velocity(q)
    return abs(v - v_b) <= STUCK_SNAP * (1.0 + abs(v_b))


def start_velocity(v, q):
    """The velocity a run from a section point starts with: the support's if stuck (see
    ``Model._run``), else ``v``."""
    return support_velocity(q) if stuck_to_support(v, q) else float(v)


class Model:
    """One model point (paper model or extended) with a free parameter and a period.

    Parameters
    ----------
    params : dict
        ``a, Omega, eta`` and optionally ``zeta, a_A, Omega_A, phi_A``.
    parameter : str
        The free parameter (a key of :data:`PARAMETERS`).
    period : int
        ``p``: the orbit is a fixed point of ``P^p``.
    """

    #: the free parameters' ranges, the margins' names, the section's dimension and
    #: the signature's letters (the yielding spring's model has its own)
    table = PARAMETERS
    margin_names = MARGIN_NAMES
    dim = 2
    letters = "S stick start, E stick end, R reversal"

    def __init__(self, params, parameter, period):
        self.params = dict(params)
        self.parameter = parameter
        self.p = int(period)
        self.n_runs = 0  # kernel runs (cost accounting)

    @property
    def extended(self):
        return bool(self.params.get("zeta", 0.0) or self.params.get("a_A", 0.0)
                    or self.parameter in ("zeta", "a_A"))

    def at(self, lam, parameter=None):
        """The full parameter dict with the free parameter (or ``parameter``) set to ``lam``."""
        q = dict(self.params)
        q[parameter or self.parameter] = float(lam)
        if q.get("Omega_A") is None:
            q.pop("Omega_A", None)
        return q

    def stuck(self, y, lam):
        """Whether section point ``y`` sticks to the support at ``lam`` (see ``_run``)."""
        return stuck_to_support(y[1], self.at(lam))

    #: The range check of a parameter value (``check_parameter(name, value)``).
    parameter_check = staticmethod(check_parameter)

    def check(self, lam):
        """``lam`` as a float, when allowed for the free parameter.

        Raises
        ------
        ParameterError
            ``lam`` outside the free parameter's range.
        """
        return self.parameter_check(self.parameter, lam)

    def moved(self, y, lam, at):
        """The section point ``y`` (an orbit's at ``lam``) as it starts at parameter ``at``:
        a stuck one moves with the support's velocity (see ``_run``)."""
        if not self.stuck(y, lam):
            return y
        return (y[0], support_velocity(self.at(at)))

    def _run(self, y, q, n_periods, outputs):
        self.n_runs += 1
        # A section point that sticks to the support (v = v_B(0) = a Omega, the friction
        # support's velocity at phase 0) stays stuck when the parameter moves v_B: the
        # modified Coulomb law makes "stuck" and "sliding with v_rel = 0+" different
        # states (a sliding block can start to stick only where |f_req| <= eta), so a
        # stuck orbit's image at a neighbouring a or Omega must start stuck as well.
        return run_sweep(q["a"], q["Omega"], q["eta"], x0=y[0], v0=start_velocity(y[1], q),
                         n_transient=0,
                         n_record=n_periods + 1, outputs=outputs, threads=1,
                         **{k: q[k] for k in ("zeta", "a_A", "Omega_A", "phi_A") if k in q})

    def image(self, y, lam, parameter=None):
        """``P^p(y)`` at ``lam`` (NaN where the run fails) and its per-period event counts."""
        r = self._run(y, self.at(lam, parameter), self.p, ("counts",))
        if r["status"][0] != eng.RUN_OK:
            return np.full(2, np.nan), None
        counts = tuple(int(round(c)) for c in
                       np.concatenate([r["stick_starts"][0, 1:], r["reversals"][0, 1:]]))
        return np.array([r["strobe_x"][0, self.p], r["strobe_v"][0, self.p]]), counts

    def evaluate(self, y, lam):
        """Residual, monodromy and per-period event counts at ``(y, lam)``.

        Returns
        -------
        Evaluation
        """
        r = self._run(y, self.at(lam), self.p, ("tangent", "counts"))
        ok = r["status"][0] == eng.RUN_OK
        S = np.stack([r["strobe_x"][0], r["strobe_v"][0]], axis=-1)
        M = np.eye(2)
        for j in range(1, self.p + 1):
            M = r["jacobian"][0, j] @ M
        counts = tuple(int(round(c)) for c in
                       np.concatenate([r["stick_starts"][0, 1:], r["reversals"][0, 1:]]))
        return Evaluation(ok=bool(ok and np.all(np.isfinite(S))), image=S[self.p],
                          residual=S[self.p] - np.asarray(y, float), monodromy=M,
                          counts=counts)

    def d_lambda(self, y, lam, counts):
        """``dP^p/dlam`` at ``(y, lam)`` by central differences, on the branch of ``counts``.

        The step is ``FD_STEP * max(1, |lam|)``: truncation ~ step^2, rounding
        ~ eps / step, both ~1e-10 relative.  A side whose run has other
        per-period event counts than ``counts`` (the step crosses an
        event-structure boundary, e.g. next to a grazing) is not used: the
        difference becomes one-sided (second order) on the other side; when
        both sides cross, or the two one-sided differences disagree by more
        than 1e-3 relative (the map jumps inside the step with the same
        counts), the step is divided by 10 (at most 6 times).
        Only Newton's convergence rate depends on this derivative; the
        converged points are zeros of the exact residual.

        Returns
        -------
        numpy.ndarray (``dim``,), NaN when no step stays on the branch.
        """
        h = FD_STEP * max(1.0, abs(lam))
        lo, lo_in, hi = self.table[self.parameter][:3]
        f0 = None

        def img(at):
            # a stuck section point moves with the support's velocity (see _run)
            return self.image(self.moved(y, lam, at), at)

        for _ in range(7):
            up = lam + 2 * h <= hi
            dn = lam - 2 * h > lo or (lam - 2 * h == lo and lo_in)
            fp = img(lam + h) if up else (None, None)
            fm = img(lam - h) if dn else (None, None)
            ok_p, ok_m = fp[1] == counts, fm[1] == counts
            if f0 is None and (ok_p or ok_m):
                f0 = self.image(y, lam)[0]
            if ok_p and ok_m:
                # the map can jump with the same event counts (a sticking phase whose
                # |f_req| touches 1 inside ends there instead of later): the one-sided
                # differences must agree, else the step is shortened
                dp, dm = (fp[0] - f0) / h, (f0 - fm[0]) / h
                if np.max(np.abs(dp - dm)) <= 1e-3 * (1.0 + np.max(np.abs(dp) + np.abs(dm))):
                    return (fp[0] - fm[0]) / (2.0 * h)
                h /= 10.0
                continue
            if ok_p:
                f2 = img(lam + 2 * h)
                if f2[1] == counts:
                    return (-3.0 * f0 + 4.0 * fp[0] - f2[0]) / (2.0 * h)
            if ok_m:
                f2 = img(lam - 2 * h)
                if f2[1] == counts:
                    return (3.0 * f0 - 4.0 * fm[0] + f2[0]) / (2.0 * h)
            h /= 10.0
        return np.full(self.dim, np.nan)

    # -- event structure ---------------------------------------------------------
    def events(self, y, lam, n_periods=None):
        """Events of ``n_periods`` (default ``2 p``) forcing periods from ``y`` at phase 0."""
        q = self.at(lam)
        n = 2 * self.p if n_periods is None else n_periods
        kw = {k: q[k] for k in ("zeta", "a_A", "Omega_A", "phi_A") if k in q}
        tr = simulate(q["a"], q["Omega"], q["eta"], n * 2.0 * math.pi / q["Omega"],
                      x0=float(y[0]), v0=start_velocity(y[1], q), outputs=("events",),
                      as_xarray=False,
                      **kw)
        return tr.events, q

    def structure(self, y, lam):
        """Signature (event letters over ``p`` periods) and the event-structure margins.

        Margins (for the extended model from its closed forms, see
        :func:`_margins_extended`):

        * ``graze``: smallest interior minimum of ``sigma v_rel`` over the
          sliding phases (0: a sliding phase touches the support's velocity,
          a sticking phase is born);
        * ``reversal``: smallest ``|f_req| - eta`` at a reversal (0: the
          reversal turns into a stick start);
        * ``stick_start``: smallest ``eta - |f_req|`` at a stick start (0: the
          stick start turns into a reversal);
        * ``slide_length``: the shortest sliding phase between a stick end and
          the next stick start (0: two sticking phases merge);
        * ``stick_graze``: smallest ``1 - |f_req|`` at an interior extremum of
          ``f_req = alpha sin(theta) + lam`` inside a sticking phase (0: the
          sticking phase touches the static limit inside and splits);
        * ``stick_end``: smallest ``|f_req| - 1`` at the first extremum of the
          sticking phase's ``f_req`` at or after its end (0: the phase ends at a
          tangential touch of the static limit; beyond, ``f_req`` no longer
          reaches it there and the phase lasts until a later crossing -- the
          mirror of ``stick_graze``, and as there the map jumps).

        Returns
        -------
        signature : str
        margins : dict of float (``inf`` where the orbit has no such event)
        """
        ev, q = self.events(y, lam)
        T = self.p * 2.0 * math.pi / q["Omega"]
        t = ev["t"]
        one = (t >= 0.0) & (t < T)
        sig = "".join(EVENT_LETTERS[int(c)] for c in ev["code"][one])
        margins = dict.fromkeys(MARGIN_NAMES, math.inf)
        if self.extended:
            return sig, _margins_extended(ev, one, q)
        a, om, eta = q["a"], q["Omega"], q["eta"]
        aw, aw2 = a * om, a * om * om
        codes = ev["code"]
        for i in np.flatnonzero(one):
            code = int(codes[i])
            th = om * t[i]
            freq = -aw2 * math.sin(th) + ev["x"][i]
            if code == eng.EV_REVERSAL:
                margins["reversal"] = min(margins["reversal"], abs(freq) - eta)
            elif code == eng.EV_STICK_START:
                margins["stick_start"] = min(margins["stick_start"], eta - abs(freq))
                if i + 1 < t.size:
                    lam_ = ev["x"][i] - a * math.sin(th)
                    al = a * (1.0 - om * om)
                    th1 = om * t[i + 1]
                    # extrema of alpha sin(theta) at theta = pi/2 + k pi strictly inside
                    k = math.floor((th - 0.5 * math.pi) / math.pi) + 1
                    while 0.5 * math.pi + k * math.pi < th1 - 1e-9:
                        ext = al * (1.0 if k % 2 == 0 else -1.0) + lam_
                        margins["stick_graze"] = min(margins["stick_graze"], 1.0 - abs(ext))
                        k += 1
                    if int(codes[i + 1]) == eng.EV_STICK_END:
                        ext = al * (1.0 if k % 2 == 0 else -1.0) + lam_
                        margins["stick_end"] = min(margins["stick_end"], abs(ext) - 1.0)
                continue
            if i + 1 >= t.size:
                continue  # the phase runs past the simulated horizon (never for p >= 1 orbits)
            length = t[i + 1] - t[i]
            if code == eng.EV_STICK_END and int(codes[i + 1]) == eng.EV_STICK_START:
                margins["slide_length"] = min(margins["slide_length"], length)
            sgm = -1.0 if freq > 0 else 1.0  # sliding sign after a reversal or stick end
            gmin = _interior_min(ev["x"][i], ev["v"][i], sgm, th, length, aw, om, eta)
            margins["graze"] = min(margins["graze"], gmin)
        return sig, margins


def _interior_min(x0, v0, sgm, th0, length, aw, om, eta):
    """Smallest interior local minimum of ``sigma v_rel`` over one sliding phase (inf if none).

    Closed form of the phase (docs/physics.md): with ``c = x0 + eta sigma``,
    ``v = -c sin s + v0 cos s`` and ``u = a Omega cos(th0 + Omega s)``.  The
    minima are the - to + sign changes of the (closed-form) derivative on a
    grid of >= 64 points <= 0.05 apart, refined geometrically towards both
    ends of the phase (down to 1e-9 of its length: a dip next to a reversal,
    as on the sliding cycle near Omega = 1/2, is found), each refined by
    Newton on the derivative inside its bracket.
    """
    c = x0 + eta * sgm
    n = int(min(max(64, math.ceil(length / 0.05)), 100_000))
    ends = length * np.logspace(-9, -1.5, 16)
    s = np.unique(np.concatenate([np.linspace(0.0, length, n + 1), ends, length - ends]))
    s = s[(s > 0.0) & (s < length)]

    def d1f(z):
        return sgm * (-c * np.cos(z) - v0 * np.sin(z) + aw * om * np.sin(th0 + om * z))

    d = d1f(s)
    idx = np.flatnonzero((d[:-1] < 0.0) & (d[1:] >= 0.0))
    best = math.inf
    for k in idx:
        lo, hi = s[k], s[k + 1]
        z = 0.5 * (lo + hi)
        for _ in range(60):  # Newton on g'(z) = 0 inside its bracket; ~5 steps
            g1 = sgm * (-c * math.cos(z) - v0 * math.sin(z) + aw * om * math.sin(th0 + om * z))
            g2 = sgm * (c * math.sin(z) - v0 * math.cos(z) + aw * om * om * math.cos(th0 + om * z))
            if g1 > 0.0:
                hi = z
            else:
                lo = z
            zn = z - g1 / g2 if g2 > 0.0 else math.nan
            if not (lo < zn < hi):
                zn = 0.5 * (lo + hi)
            if abs(zn - z) <= 4e-16 * max(1.0, abs(z)):
                z = zn
                break
            z = zn
        val = sgm * (-c * math.sin(z) + v0 * math.cos(z) - aw * math.cos(th0 + om * z))
        best = min(best, val)
    return best


class Evaluation:
    """Result of :meth:`Model.evaluate`."""

    __slots__ = ("ok", "image", "residual", "monodromy", "counts")

    def __init__(self, ok, image, residual, monodromy, counts):
        self.ok, self.image, self.residual = ok, image, residual
        self.monodromy, self.counts = monodromy, counts

    def rnorm(self, y):
        """Scaled residual ``max|R| / (1 + max|y|)``."""
        return float(np.max(np.abs(self.residual)) / (1.0 + np.max(np.abs(y))))


def _damped_slide(q, x0, v0, sgm, tau0, s):
    """``sigma v_rel`` along a sliding phase of the extended model (closed form, docs/physics.md).

    ``x = -eta sigma + x_p + y`` with the forced response of the spring support
    ``x_p = Im(P e^{i psi})``, ``P = a_A (1 + 2 i zeta Omega) / (1 - Omega^2 + 2 i zeta Omega)``
    (``Omega_A = Omega``, ``psi = Omega tau + phi_A``) and ``y`` a free damped
    oscillation, ``y'(s) = e^{-zeta s} (-S y0 + (C - zeta S) y1)``.
    """
    a, om, eta = q["a"], q["Omega"], q["eta"]
    zeta, a_A, phi = q.get("zeta", 0.0), q.get("a_A", 0.0), q.get("phi_A", 0.0)
    P = a_A * (1 + 2j * zeta * om) / (1 - om * om + 2j * zeta * om) if a_A else 0.0
    e0 = np.exp(1j * (om * tau0 + phi))
    xp0, xp1 = (P * e0).imag, (1j * om * P * e0).imag
    y0, y1 = x0 + eta * sgm - xp0, v0 - xp1
    qq = (1.0 - zeta) * (1.0 + zeta)
    if qq > 0:
        w = math.sqrt(qq)
        E = np.exp(-zeta * s)
        eC, eS = E * np.cos(w * s), E * np.sin(w * s) / w
    elif qq == 0:
        E = np.exp(-zeta * s)
        eC, eS = E, E * s
    else:
        k = math.sqrt(-qq)
        up, dn = np.exp((k - zeta) * s), np.exp(-(k + zeta) * s)
        eC, eS = 0.5 * (up + dn), 0.5 * (up - dn) / k
    yd = -eS * y0 + (eC - zeta * eS) * y1
    xp_d = (1j * om * P * e0 * np.exp(1j * om * s)).imag
    u = a * om * np.cos(om * (tau0 + s))
    return sgm * (yd + xp_d - u)


def _margins_extended(ev, one, q):
    """The margins of :meth:`Model.structure` for the extended model (``Omega_A = Omega``).

    ``f_req = -a Omega^2 sin th + 2 zeta (a Omega cos th - a_A Omega cos psi) + x - a_A sin psi``
    at ``v = u``; while sticking (``x = a sin th + lam``) it is
    ``A sin th + B cos th + lam`` with ``A = alpha - a_A (cos phi_A - 2 zeta Omega sin phi_A)``,
    ``B = 2 zeta a Omega - a_A (sin phi_A + 2 zeta Omega cos phi_A)``: its extrema are at
    ``th = atan2(A, B) + k pi``.  The sliding phases' interior minima of ``sigma v_rel``
    are refined by golden-section search on the closed form (:func:`_damped_slide`).
    """
    margins = dict.fromkeys(MARGIN_NAMES, math.inf)
    a, om, eta = q["a"], q["Omega"], q["eta"]
    zeta, a_A, phi = q.get("zeta", 0.0), q.get("a_A", 0.0), q.get("phi_A", 0.0)
    A = a * (1 - om * om) - a_A * (math.cos(phi) - 2 * zeta * om * math.sin(phi))
    B = 2 * zeta * a * om - a_A * (math.sin(phi) + 2 * zeta * om * math.cos(phi))
    th_ext = math.atan2(A, B)
    t, codes = ev["t"], ev["code"]
    for i in np.flatnonzero(one):
        code = int(codes[i])
        th = om * t[i]
        psi = th + phi
        x = ev["x"][i]
        freq = (-a * om * om * math.sin(th) + 2 * zeta * (a * om * math.cos(th)
                - a_A * om * math.cos(psi)) + x - a_A * math.sin(psi))
        if code == eng.EV_REVERSAL:
            margins["reversal"] = min(margins["reversal"], abs(freq) - eta)
        elif code == eng.EV_STICK_START:
            margins["stick_start"] = min(margins["stick_start"], eta - abs(freq))
            if i + 1 < t.size:
                lam_ = x - a * math.sin(th)
                th1 = om * t[i + 1]
                k = math.floor((th - th_ext) / math.pi) + 1
                while th_ext + k * math.pi < th1 - 1e-9:
                    tk = th_ext + k * math.pi
                    ext = A * math.sin(tk) + B * math.cos(tk) + lam_
                    margins["stick_graze"] = min(margins["stick_graze"], 1.0 - abs(ext))
                    k += 1
                if int(codes[i + 1]) == eng.EV_STICK_END:
                    tk = th_ext + k * math.pi
                    ext = A * math.sin(tk) + B * math.cos(tk) + lam_
                    margins["stick_end"] = min(margins["stick_end"], abs(ext) - 1.0)
            continue
        if i + 1 >= t.size:
            continue
        length = t[i + 1] - t[i]
        if code == eng.EV_STICK_END and int(codes[i + 1]) == eng.EV_STICK_START:
            margins["slide_length"] = min(margins["slide_length"], length)
        sgm = -1.0 if freq > 0 else 1.0
        n = int(min(max(64, math.ceil(length / 0.05)), 100_000))
        ends = length * np.logspace(-9, -1.5, 16)
        s = np.unique(np.concatenate([np.linspace(0.0, length, n + 1), ends, length - ends]))
        s = s[(s > 0.0) & (s < length)]
        g = _damped_slide(q, x, ev["v"][i], sgm, t[i], s)
        for k in np.flatnonzero((g[1:-1] <= g[:-2]) & (g[1:-1] <= g[2:])) + 1:
            lo, hi = s[k - 1], s[k + 1]
            gr = (math.sqrt(5.0) - 1.0) / 2.0
            c_, d_ = hi - gr * (hi - lo), lo + gr * (hi - lo)
            fc, fd = (float(_damped_slide(q, x, ev["v"][i], sgm, t[i], np.array([z]))[0])
                      for z in (c_, d_))
            for _ in range(80):  # golden section, bounded: 0.618^80 of the bracket
                if hi - lo <= 1e-15 * max(1.0, hi):
                    break
                if fc < fd:
                    hi, d_, fd = d_, c_, fc
                    c_ = hi - gr * (hi - lo)
                    fc = float(_damped_slide(q, x, ev["v"][i], sgm, t[i], np.array([c_]))[0])
                else:
                    lo, c_, fc = c_, d_, fd
                    d_ = lo + gr * (hi - lo)
                    fd = float(_damped_slide(q, x, ev["v"][i], sgm, t[i], np.array([d_]))[0])
            margins["graze"] = min(margins["graze"], fc, fd, g[k])
    return margins
