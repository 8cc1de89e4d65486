"""A slow, independent reference for the block on a hysteretic (bilinear) spring (tests only).

The model (dimensionless: lengths in F_s/k, time tau = omega t)::

    x'' + 2 zeta (x' - x_A') + r = f,   r = alpha u + (1 - alpha) z,   u = x - x_A,

with the elasto-plastic part ``z`` (``|z| <= u_y``): ``z' = u'`` (elastic) unless
``|z| = u_y`` and ``z u' > 0`` (yielding, ``z' = 0``).  Support B moves as
``x_B = a sin(Omega tau + phase0)``, support A as ``x_A = a_A sin(Omega_A tau + phi_A)``
(fixed by default).  Friction with B: modified Coulomb law (sliding ``f = -eta sgn
v_rel``, ``v_rel = x' - x_B'``; sticking while ``|f_req| <= 1`` with
``f_req = x_B'' + 2 zeta (x_B' - x_A') + r``, the force that keeps ``x' = x_B'``; at
the end of a slide sticking starts iff ``|f_req| <= eta``, otherwise the block reverses
with ``sgn v_rel = -sgn f_req``).

It shares no code with ``stickslip``: absolute time, the equation of motion and the
plastic flow integrated by ``scipy.integrate.solve_ivp`` (DOP853, rtol = atol = 1e-12)
phase by phase, each phase (stuck or sliding x elastic or yielding) ending at the first
zero of its event functions (``sigma v_rel``; ``1 -+ f_req``; ``u_y -+ z``; ``s u'``),
located by solve_ivp.  The transition rules are written from the model above, not from
the package's closed forms or kernels.  At every event the whole state is re-resolved
(friction first, then the spring), so events that fall on the same instant (with
``x_A = x_B`` a slide end is a yield end) are all applied.

Energy.  With ``E = v^2/2 + alpha u^2/2 + (1 - alpha) z^2/2`` (kinetic, the elastic
part, the elastic energy stored in the elasto-plastic part), the equation of motion
times ``x'`` gives::

    E' = f x_B' - (r + 2 zeta u') x_A'  -  (-f v_rel)  -  2 zeta u'^2  -  (1 - alpha) z (u' - z').

The first two terms are the input (work of B through friction, of A through spring and
dashpot); ``-f v_rel = eta |v_rel|`` (>= 0, zero while stuck) is the friction
dissipation; ``2 zeta u'^2`` the dashpot's.  The last is the hysteretic dissipation: the
plastic part carries the force ``(1 - alpha) z`` through the plastic deformation
``p = u - z``, so ``E_h = int (1 - alpha) z dp``; ``dp = 0`` while elastic and
``z = s u_y`` while yielding (``u'`` of sign ``s``), hence

    E_h = (1 - alpha) u_y  sum over yielding phases |u(end) - u(start)|   (>= 0),

which the reference also sums in closed form (``hysteretic_closed``).  Over an interval
``int r du = E_h + Delta(alpha u^2/2 + (1 - alpha) z^2/2)``: on a closed cycle the area
of the r-u loop is the hysteretic energy.
"""

from __future__ import annotations

import bisect
import math

import numpy as np
from scipy.integrate import solve_ivp

RTOL = ATOL = 1e-12
MAX_STEP = 0.05  # keeps two zeros of an event function from sharing one step
GUARD = 1e-9  # a phase started at v_rel = 0 ignores that zero for this long
COINCIDE_V = 1e-9  # |v_rel| below this at a spring event is also a slide end
# state: x, v, z, then the running integrals
IX, IV, IZ, IWB, IWA, IEF, IED, IEH = range(8)


class _Model:
    """The forcing and the spring law of one run (absolute time)."""

    def __init__(self, a, Om, eta, zeta, alpha, u_y, phase0, a_A, Om_A, phi_A):
        self.a, self.Om, self.eta, self.zeta = a, Om, eta, zeta
        self.alpha, self.u_y, self.phase0 = alpha, u_y, phase0
        self.a_A, self.Om_A, self.phi_A = a_A, Om_A, phi_A
        self.plastic = math.isfinite(u_y)

    def B(self, t):
        """x_B and its first three derivatives."""
        th = self.Om * t + self.phase0
        s, c, w = math.sin(th), math.cos(th), self.Om
        return self.a * s, self.a * w * c, -self.a * w * w * s, -self.a * w ** 3 * c

    def A(self, t):
        """x_A and its first three derivatives."""
        th = self.Om_A * t + self.phi_A
        s, c, w = math.sin(th), math.cos(th), self.Om_A
        return (self.a_A * s, self.a_A * w * c, -self.a_A * w * w * s,
                -self.a_A * w ** 3 * c)

    def r(self, x, z, t):
        return self.alpha * (x - self.A(t)[0]) + (1.0 - self.alpha) * z

    def f_req(self, t, x, z):
        """Force that keeps the block on B: x_B'' + 2 zeta (x_B' - x_A') + r."""
        _, uB, aB, _ = self.B(t)
        return aB + 2 * self.zeta * (uB - self.A(t)[1]) + self.r(x, z, t)


class _Phase:
    """Friction mode (``stick`` or sliding with ``sig``) and spring mode (``s``: 0 elastic)."""

    def __init__(self, stick, sig, s, lam=0.0, guard_until=-math.inf):
        self.stick, self.sig, self.s = stick, sig, s
        self.lam, self.guard_until = lam, guard_until


def _rhs(m, ph):
    """The right-hand side of the state (x, v, z, W_B, W_A, E_f, E_d, E_h) in phase ``ph``."""
    al, ze, eta = m.alpha, m.zeta, m.eta

    def rhs(t, y):
        x, v, z = y[IX], y[IV], y[IZ]
        xA, uA, _, _ = m.A(t)
        _, uB, aB, _ = m.B(t)
        r = al * (x - xA) + (1.0 - al) * z
        if ph.stick:  # the block moves with B: v = x_B', no friction dissipation
            v = uB
            f = aB + 2 * ze * (uB - uA) + r
            acc = aB
        else:
            f = -eta * ph.sig
            acc = f - 2 * ze * (v - uA) - r
        du = v - uA
        zdot = du if ph.s == 0 else 0.0
        return [v, acc, zdot, f * uB, -(r + 2 * ze * du) * uA, -f * (v - uB),
                2 * ze * du * du, (1.0 - al) * z * (du - zdot)]

    return rhs


def _events(m, ph):
    """Terminal event functions of phase ``ph`` (positive inside, direction -1), with names."""
    evs = []
    if ph.stick:
        evs.append(("stick_end", lambda t, y: 1.0 - m.f_req(t, y[IX], y[IZ])))
        evs.append(("stick_end", lambda t, y: 1.0 + m.f_req(t, y[IX], y[IZ])))
    else:
        sig, g0 = ph.sig, ph.guard_until
        evs.append(("slide_end", lambda t, y: 1.0 if t < g0 else sig * (y[IV] - m.B(t)[1])))
    if m.plastic:
        if ph.s == 0:  # z resting on a bound (stuck with x_A = x_B: u' = 0) is inside
            evs.append(("yield", lambda t, y: (m.u_y - y[IZ]) or 1e-300))
            evs.append(("yield", lambda t, y: (m.u_y + y[IZ]) or 1e-300))
        else:
            s = ph.s
            evs.append(("unyield", lambda t, y: s * (y[IV] - m.A(t)[1])))
    for _, fn in evs:
        fn.terminal = True
        fn.direction = -1
    return evs


def _du_after(m, t, x, v, z, ph):
    """Sign of u' just after ``t`` in the friction mode of ``ph`` (u', else u'', else u''')."""
    _, uA, aA, jA = m.A(t)
    _, uB, aB, jB = m.B(t)
    du = v - uA
    scale = 1.0 + abs(m.a * m.Om) + abs(m.a_A * m.Om_A)
    if abs(du) > 1e-10 * scale:
        return math.copysign(1.0, du)
    if ph.stick:
        d2, d3 = aB - aA, jB - jA
    else:
        d2 = -m.eta * ph.sig - 2 * m.zeta * du - m.r(x, z, t) - aA
        d3 = -2 * m.zeta * d2 - jA
    if abs(d2) > 1e-10 * scale:
        return math.copysign(1.0, d2)
    return math.copysign(1.0, d3) if d3 != 0 else 0.0


def _slide_end(m, t, y, events):
    """The modified Coulomb law at v_rel = 0: the new friction mode (v set to x_B')."""
    _, uB, _, _ = m.B(t)
    y[IV] = uB
    fr = m.f_req(t, y[IX], y[IZ])
    if abs(fr) <= m.eta:
        events.append((t, "stick_start"))
        return _Phase(True, 0.0, 0, lam=y[IX] - m.B(t)[0])
    events.append((t, "reversal"))
    return _Phase(False, -math.copysign(1.0, fr), 0, guard_until=t + GUARD)


def _spring_mode(m, t, y, ph, forced, events, s_old):
    """Set ``ph.s`` from the state at ``t``; record yield_start / yield_end."""
    if not m.plastic:
        ph.s = 0
        return
    z = y[IZ]
    if forced or abs(z) >= m.u_y * (1.0 - 1e-12):
        s = 1 if z > 0 else -1
        y[IZ] = s * m.u_y
        d = _du_after(m, t, y[IX], y[IV], y[IZ], ph)
        ph.s = s if s * d > 0 else 0
    else:
        ph.s = 0
    if s_old == 0 and ph.s != 0:
        events.append((t, "yield_start"))
    elif s_old != 0 and ph.s == 0:
        events.append((t, "yield_end"))


def _initial_phase(m, y):
    xB, uB, _, _ = m.B(0.0)
    w = y[IV] - uB
    fr = m.f_req(0.0, y[IX], y[IZ])
    if w == 0 and abs(fr) <= 1:
        ph = _Phase(True, 0.0, 0, lam=y[IX] - xB)
    elif w != 0:
        ph = _Phase(False, math.copysign(1.0, w), 0)
    else:
        ph = _Phase(False, -math.copysign(1.0, fr), 0, guard_until=GUARD)
    return ph


class ReferenceRun:
    """One reference run: its events, a dense evaluator and the energies.

    ``events`` is a list of ``(t, kind, x, v, z)``; kinds ``stick_start``, ``stick_end``,
    ``reversal``, ``yield_start``, ``yield_end`` (events on one instant in the order
    friction, spring).  ``yield_phases`` lists ``(t0, t1, s, u0, u1)``.
    """

    def __init__(self, model):
        self.model = model
        self.events = []
        self.yield_phases = []
        self._t0 = []
        self._segs = []

    def _segment(self, t):
        i = max(0, bisect.bisect_right(self._t0, t) - 1)
        return self._segs[i]

    def _y(self, t):
        sol, ph, t1 = self._segment(t)
        return sol(min(t, t1)), ph

    def state(self, t):
        """``(x, v, z, r, sticking)`` at ``t`` (sticking kinematics exact: x = x_B + lambda)."""
        m = self.model
        y, ph = self._y(t)
        x, v, z = y[IX], y[IV], y[IZ]
        if ph.stick:
            xB, uB, _, _ = m.B(t)
            x, v = xB + ph.lam, uB
        return x, v, z, m.r(x, z, t), bool(ph.stick)

    def u(self, t):
        """Spring elongation ``x - x_A`` at ``t``."""
        return self.state(t)[0] - self.model.A(t)[0]

    def energies(self, t=None):
        """Integrals from 0 to ``t`` (default the end): ``input_B``, ``input_A``, ``input``,
        ``friction``, ``damping``, ``hysteretic``; ``energy`` (E at t) and ``energy0``."""
        t = self.t_end if t is None else t
        y, _ = self._y(t)
        x, v, z, _, _ = self.state(t)
        return {"input_B": y[IWB], "input_A": y[IWA], "input": y[IWB] + y[IWA],
                "friction": y[IEF], "damping": y[IED], "hysteretic": y[IEH],
                "energy": self._E(t, x, v, z), "energy0": self.energy0}

    def _E(self, t, x, v, z):
        al = self.model.alpha
        u = x - self.model.A(t)[0]
        return 0.5 * v * v + 0.5 * al * u * u + 0.5 * (1.0 - al) * z * z

    @property
    def hysteretic_closed(self):
        """``(1 - alpha) u_y sum |u1 - u0|`` over the yielding phases (closed form)."""
        m = self.model
        if not m.plastic:
            return 0.0
        return (1.0 - m.alpha) * m.u_y * sum(abs(u1 - u0) for *_, u0, u1 in self.yield_phases)

    def kinds(self, drop_yield=False):
        return [e[1] for e in self.events
                if not (drop_yield and e[1] in ("yield_start", "yield_end"))]

    def times(self, drop_yield=False):
        return np.array([e[0] for e in self.events
                         if not (drop_yield and e[1] in ("yield_start", "yield_end"))])


def reference_run(a, Omega, eta, t_end, *, zeta=0.0, alpha=1.0, u_y=math.inf, z0=0.0,
                  x0=0.0, v0=0.0, phase0=0.0, a_A=0.0, Omega_A=None, phi_A=0.0,
                  max_events=20000):
    """Integrate the hysteretic model from ``tau = 0`` to ``t_end``; a :class:`ReferenceRun`.

    Keywords as the model of the module's docstring (``Omega_A`` defaults to ``Omega``).

    Raises
    ------
    ValueError
        ``|z0| > u_y``, ``alpha`` outside [0, 1], ``u_y <= 0``, or the event budget spent.
    """
    if not 0.0 <= alpha <= 1.0:
        raise ValueError(f"alpha must be in [0, 1], got {alpha!r}")
    if not u_y > 0:
        raise ValueError(f"u_y must be > 0, got {u_y!r}")
    if abs(z0) > u_y:
        raise ValueError(f"|z0| must be <= u_y, got z0 = {z0!r}")
    m = _Model(float(a), float(Omega), float(eta), float(zeta), float(alpha), float(u_y),
               float(phase0), float(a_A), float(Omega if Omega_A is None else Omega_A),
               float(phi_A))
    run = ReferenceRun(m)
    run.t_end = float(t_end)
    y = np.zeros(8)
    y[IX], y[IV], y[IZ] = x0, v0, z0 if m.plastic else x0 - m.A(0.0)[0]
    run.energy0 = run._E(0.0, y[IX], y[IV], y[IZ])
    ph = _initial_phase(m, y)
    stamps = []
    _spring_mode(m, 0.0, y, ph, False, stamps, 0)
    _record(run, stamps, y)
    t = 0.0
    yield_start = (t, y[IX] - m.A(t)[0]) if ph.s else None
    stalled = 0
    while t < t_end:
        if len(run.events) > max_events or stalled > 8:
            raise ValueError(f"event budget {max_events} spent, or no progress, at t = {t}")
        evs = _events(m, ph)
        sol = solve_ivp(_rhs(m, ph), (t, t_end), y, method="DOP853", rtol=RTOL, atol=ATOL,
                        events=[fn for _, fn in evs], dense_output=True, max_step=MAX_STEP)
        if sol.status < 0:
            raise ValueError(f"solve_ivp failed at t = {t}: {sol.message}")
        hit = [(float(te[0]), i) for i, te in enumerate(sol.t_events) if te.size]
        t_new = min(hit)[0] if hit else float(sol.t[-1])
        run._t0.append(t)
        run._segs.append((sol.sol, ph, t_new))
        y = np.array(sol.sol(t_new)) if hit else sol.y[:, -1].copy()
        if ph.stick:  # sticking kinematics, exact
            xB, uB, _, _ = m.B(t_new)
            y[IX], y[IV] = xB + ph.lam, uB
        stalled = stalled + 1 if t_new == t else 0
        t = t_new
        if not hit:
            break
        names = {evs[i][0] for te, i in hit if te == t_new}
        s_old = ph.s
        stamps = []
        new = _Phase(ph.stick, ph.sig, ph.s, ph.lam)
        if "slide_end" in names or (not ph.stick and abs(y[IV] - m.B(t)[1]) < COINCIDE_V):
            new = _slide_end(m, t, y, stamps)
        elif "stick_end" in names:
            fr = m.f_req(t, y[IX], y[IZ])
            stamps.append((t, "stick_end"))
            new = _Phase(False, -math.copysign(1.0, fr), 0, guard_until=t + GUARD)
        _spring_mode(m, t, y, new, bool(names & {"yield", "unyield"}), stamps, s_old)
        if s_old != 0 and new.s != s_old:
            run.yield_phases.append((yield_start[0], t, s_old, yield_start[1],
                                     y[IX] - m.A(t)[0]))
        if new.s != 0 and new.s != s_old:
            yield_start = (t, y[IX] - m.A(t)[0])
        _record(run, stamps, y)
        ph = new
    if ph.s != 0:  # a yielding phase cut by t_end
        run.yield_phases.append((yield_start[0], t, ph.s, yield_start[1], y[IX] - m.A(t)[0]))
    return run


def _record(run, stamps, y):
    for t, kind in stamps:
        run.events.append((t, kind, float(y[IX]), float(y[IV]), float(y[IZ])))


def assert_events_as_reference(events, ref, t_tol=1e-9, state_tol=1e-8):
    """``events`` (kinds, ``t``, ``x``, ``z`` fields) are the reference's ``ref`` events:
    the same kinds in order, times within ``t_tol``, ``x`` and ``z`` within ``state_tol``,
    with at least one yield start and one yield end among them."""
    assert [e[1] for e in ref] == list(events["kind"])
    assert {"yield_start", "yield_end"} <= set(events["kind"])
    for got, want in zip(events, ref):
        assert abs(got["t"] - want[0]) <= t_tol, (got["kind"], got["t"], want[0])
        assert abs(got["x"] - want[2]) <= state_tol, (got["kind"], got["x"], want[2])
        assert abs(got["z"] - want[4]) <= state_tol, (got["kind"], got["z"], want[4])
