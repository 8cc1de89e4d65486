"""A slow, independent switch-model reference for the extended model (tests only).

Shares no code with ``stickslip``: absolute time, the equation of motion integrated
by ``scipy.integrate.solve_ivp`` (DOP853, rtol = atol = 1e-12) while sliding with a
terminal event at v_rel = 0, and while sticking a grid scan of |f_req| - 1 plus
``brentq`` on the exact f_req (no closed form, no arcsin, no safe steps).
"""

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


class Model:
    def __init__(self, a, Om, eta, zeta, a_A, Om_A, phi_A, phase0=0.0):
        self.a, self.Om, self.eta, self.zeta = a, Om, eta, zeta
        self.a_A, self.Om_A, self.phi_A, self.phase0 = a_A, Om_A, phi_A, phase0

    def xB(self, t):
        return self.a * math.sin(self.Om * t + self.phase0)

    def uB(self, t):
        return self.a * self.Om * math.cos(self.Om * t + self.phase0)

    def aB(self, t):
        return -self.a * self.Om**2 * math.sin(self.Om * t + self.phase0)

    def xA(self, t):
        return self.a_A * math.sin(self.Om_A * t + self.phi_A)

    def uA(self, t):
        return self.a_A * self.Om_A * math.cos(self.Om_A * t + self.phi_A)

    def f_req(self, t, x):
        """Force that keeps the block on B (v = u_B): x_B'' + 2 zeta (u_B - x_A') + x - x_A."""
        return self.aB(t) + 2 * self.zeta * (self.uB(t) - self.uA(t)) + x - self.xA(t)


def reference_events_damped(m, t_end, x0=0.0, v0=0.0, h=2e-3):
    """(t, x, v, kind) events of the switch model from (x0, v0) at t = 0."""
    t, x, v = 0.0, x0, v0
    events = []
    w = v - m.uB(t)
    if w == 0 and abs(m.f_req(t, x)) <= 1:
        mode, sig = "stick", 0.0
    else:
        mode = "slide"
        sig = math.copysign(1.0, w) if w != 0 else -math.copysign(1.0, m.f_req(t, x))
    while t < t_end and len(events) < 20000:
        if mode == "stick":
            lam = x - m.xB(t)

            def over(tt):
                return abs(m.f_req(tt, m.xB(tt) + lam)) - 1.0

            tt, found = t, None
            while tt < t_end:
                t2 = min(tt + h, t_end)
                if over(t2) > 0:
                    found = brentq(over, tt, t2, xtol=1e-14, rtol=1e-15)
                    break
                tt = t2
            if found is None:
                return events
            t = found
            x = m.xB(t) + lam
            v = m.uB(t)
            sig = -math.copysign(1.0, m.f_req(t, x))
            events.append((t, x, v, "stick_end"))
            mode = "slide"
            continue
        s0 = sig

        def rhs(tt, y):
            return [y[1], -m.eta * s0 - 2 * m.zeta * (y[1] - m.uA(tt)) - (y[0] - m.xA(tt))]

        t_start = t

        def ev(tt, y):
            # v_rel with sig's sign; ignore the zero the phase starts on
            return s0 * (y[1] - m.uB(tt)) if tt > t_start + 1e-9 else 1.0

        ev.terminal = True
        ev.direction = -1
        sol = solve_ivp(rhs, (t, t_end), [x, v], method="DOP853", rtol=1e-12, atol=1e-12,
                        events=ev, max_step=0.05)
        if sol.t_events[0].size == 0:
            return events
        t = float(sol.t_events[0][0])
        x = float(sol.y_events[0][0][0])
        v = m.uB(t)
        fr = m.f_req(t, x)
        if abs(fr) <= m.eta:
            events.append((t, x, v, "stick_start"))
            mode = "stick"
        else:
            sig = -math.copysign(1.0, fr)
            events.append((t, x, v, "reversal"))
    return events


def as_arrays(events):
    t = np.array([e[0] for e in events])
    kinds = [e[3] for e in events]
    return t, kinds
