"""A slow, independent reference solver written for the tests only.

It shares no code with ``stickslip``: absolute time (no phase reduction), the
textbook form of v_rel, a dense grid scan plus ``scipy.optimize.brentq`` for
sliding ends (with a scan of v_rel' to catch pairs of zeros inside one grid
cell), and the same scan for the end of sticking instead of the arcsin.
"""

import math

from scipy.optimize import brentq


def _cells(t, t_end, h):
    """The grid cells ``(start, end)`` of step ``h`` from ``t`` to ``t_end`` (last one cut)."""
    while t < t_end:
        t2 = min(t + h, t_end)
        yield t, t2
        t = t2


def reference_events(a, Om, eta, t_end, x0=0.0, v0=0.0, h=2e-3, xtol=1e-14):
    """Return a list of (t, x, v, kind) with kind in stick_start/stick_end/reversal."""
    alpha = a * (1 - Om**2)
    t = 0.0
    x, v = x0, v0
    events = []
    w = v - a * Om * math.cos(Om * t)
    if w == 0 and abs(x) <= 1:
        mode, sig = "stick", 0.0
    else:
        mode = "slide"
        sig = math.copysign(1.0, w) if w != 0 else -math.copysign(1.0, x)
    while t < t_end and len(events) < 100000:
        if mode == "stick":
            lam = x - a * math.sin(Om * t)

            def over(tt):
                return abs(alpha * math.sin(Om * tt) + lam) - 1.0

            found = next((brentq(over, tt, t2, xtol=xtol, rtol=1e-15)
                          for tt, t2 in _cells(t, t_end, h) if over(t2) > 0), None)
            if found is None:
                return events, True
            t = found
            fr = alpha * math.sin(Om * t) + lam
            x = a * math.sin(Om * t) + lam
            v = a * Om * math.cos(Om * t)
            sig = -math.copysign(1.0, fr)
            events.append((t, x, v, "stick_end"))
            mode = "slide"
            continue
        # sliding from (t, x, v) with direction sig
        c1 = x + eta * sig
        c2 = v
        t0 = t

        def vrel(tt):
            s = tt - t0
            return -c1 * math.sin(s) + c2 * math.cos(s) - a * Om * math.cos(Om * tt)

        def dvrel(tt):
            s = tt - t0
            return -c1 * math.cos(s) - c2 * math.sin(s) + a * Om**2 * math.sin(Om * tt)

        # leave the starting zero: first grid point where sig*vrel > 0
        found = None
        for tt, t2 in _cells(t0 + 1e-7, t_end, h):
            g1, g2 = sig * vrel(tt), sig * vrel(t2)
            if g2 <= 0 < g1 or (g1 <= 0 and tt > t0 + 1e-7):
                found = brentq(vrel, tt, t2, xtol=xtol, rtol=1e-15)
                break
            d1, d2 = sig * dvrel(tt), sig * dvrel(t2)
            if d1 < 0 < d2:  # a minimum of sig*vrel inside the cell
                tm = brentq(dvrel, tt, t2, xtol=xtol, rtol=1e-15)
                if sig * vrel(tm) <= 0:
                    found = brentq(vrel, tt, tm, xtol=xtol, rtol=1e-15)
                    break
        if found is None:
            return events, False
        t = found
        s = t - t0
        x = -eta * sig + c1 * math.cos(s) + c2 * math.sin(s)
        v = a * Om * math.cos(Om * t)
        fr = x - a * Om**2 * math.sin(Om * t)
        if abs(fr) <= eta:
            events.append((t, x, v, "stick_start"))
            mode = "stick"
        else:
            sig = -math.copysign(1.0, fr)
            events.append((t, x, v, "reversal"))
    return events, False


def stick_end_by_root(alpha, lam, Om, th0, h=1e-3, xtol=1e-15):
    """Duration (tau) of sticking from forcing phase th0: the first theta > th0 where
    |f_req| = |alpha sin(theta) + lam| exceeds 1, by a grid scan plus brentq on f_req.

    Returns math.inf when f_req stays in [-1, 1] over a whole forcing period (it is
    periodic, so it then stays forever) and math.nan when sticking is impossible at th0.
    """

    def over(th):
        return abs(alpha * math.sin(th) + lam) - 1.0

    if over(th0) > 0:
        return math.nan
    th = th0
    while th < th0 + 2 * math.pi + h:
        th2 = th + h
        if over(th2) > 0:
            b = 1.0 if alpha * math.sin(th2) + lam > 0 else -1.0
            root = brentq(lambda t: alpha * math.sin(t) + lam - b, th, th2, xtol=xtol,
                          rtol=1e-15)
            return (root - th0) / Om
        th = th2
    return math.inf
