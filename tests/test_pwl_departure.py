"""The engine's departure from v_rel = 0 after a slide end at |f_req| ~ eta, against truths.

At a slide end the modified Coulomb law decides from ``f_req`` alone: the block sticks
iff ``|f_req| <= eta``, else it reverses with ``sgn v_rel = -sgn f_req``.  The new slide's
relative velocity then leaves zero as ``g(s) = delta s + (g''/2) s^2 + ...`` with
``delta = |f_req| - eta``: however small ``delta``, the slide goes on (``g'' > 0``) or
ends after ``s* ~ 2 delta / |g''|`` in a stick start (``g'' < 0``, ``|f_req|`` falling
through ``eta``) -- never a cascade of reversals.

Truths that do not rest on the engine:

* closed forms: the linear spring (``r = x``: the yielding spring kept elastic, z = x) and
  ``zeta = 0``, where a slide is ``x = -eta sigma + C cos s + D sin s`` and sticking is
  ``x = x_B + const``.  A start is built backwards from a slide end at forcing phase
  ``theta1`` with ``f_req = s_f (eta + delta)``; the next event (the slide's next zero of
  ``v_rel``, found on ``g(s)/s`` in a form free of cancellation, or sticking's
  ``|f_req| = 1``) is the truth, for ``delta`` from +-1e-4 to +-1e-12, both signs of
  ``f_req`` and of ``d|f_req|/ds``;
* the independent reference ``tests/reference_hysteretic.py`` (solve_ivp) on the yielding
  orbit where alpha continuation used to end (alpha ~ 0.76350, u_y = 1, Omega = 0.9);
* the root search itself (``flow.row_exit``) on polynomials given as coefficients: the
  first positive root from ``numpy.roots``, and where the law's decided slide meets a
  rate below rounding, an end past the true zero with the rate negative there.
"""

import math

import numpy as np
import pytest
from reference_hysteretic import reference_run
from scipy.optimize import brentq

from stickslip import System
from stickslip.kernels.pwl import flow
from stickslip.solve.pwl_run import run_pwl
from stickslip.solve.trajectory import _run_request

A, OM, ETA = 10.0, 0.9, 1.0 / 3.0
T1 = 0.4  # the slide end's time in the built runs
ELASTIC = {"alpha": 0.5, "u_y": 1e6}  # r = alpha x + (1 - alpha) z = x while z = x


def _slide(th1, x1, sigma):
    """Closed form of a slide through (x1, v1 = x_B') at phase th1: x(s), v(s), q(s) = g/s.

    ``g = sigma (v - x_B')`` and ``q = g / s`` are written with ``sin(ks)/s`` and
    ``2 sin(ks/2)^2 / s`` so that no term cancels near ``s = 0``.
    """
    v1 = A * OM * math.cos(th1)
    c = x1 + ETA * sigma

    def x(s):
        return -ETA * sigma + c * math.cos(s) + v1 * math.sin(s)

    def v(s):
        return -c * math.sin(s) + v1 * math.cos(s)

    def q(s):
        if s == 0.0:
            return sigma * (-c + A * OM * OM * math.sin(th1))
        si = math.sin(s) / s
        hv = 2.0 * math.sin(0.5 * s) ** 2 / s
        hb = 2.0 * math.sin(0.5 * OM * s) ** 2 / s
        sb = math.sin(OM * s) / s
        return sigma * (-c * si - v1 * hv + A * OM * (math.cos(th1) * hb + math.sin(th1) * sb))

    return x, v, q


def _start(th1, s_f, delta):
    """simulate's keywords of a start at tau = 0 whose slide ends at T1 with f_req =
    s_f (eta + delta) (the arriving slide's closed form, backwards), and that x there."""
    x1 = s_f * (ETA + delta) + A * OM * OM * math.sin(th1)
    x, v, _ = _slide(th1, x1, s_f)  # the arriving slide, sigma = sgn f_req
    s0 = -T1
    # the arriving slide has v_rel of sign s_f on [0, T1): no earlier event
    for s in np.linspace(s0, -1e-3, 400):
        assert s_f * (v(s) - A * OM * math.cos(th1 + OM * s)) > 0.0
    return dict(x0=x(s0), v0=v(s0), z0=x(s0), phase0=(th1 - OM * T1) % (2 * math.pi), **ELASTIC), x1


def _case(th1, s_f, delta):
    """The start of :func:`_start` and the truth after its slide end, from closed forms.

    Returns ``(kw, t2, kind1, kind2)``: simulate's keywords, the slide end's kind and the
    next event's time and kind.
    """
    kw, x1 = _start(th1, s_f, delta)
    if delta <= 0.0:  # sticks: x = x1 + x_B - x_B1 until |f_req| = 1
        def f_stuck(s):
            th = th1 + OM * s
            return x1 - A * math.sin(th1) + A * (1.0 - OM * OM) * math.sin(th)
        grid = np.linspace(0.0, 8.0, 8001)
        fv = np.array([abs(f_stuck(s)) - 1.0 for s in grid])
        i = int(np.argmax(fv >= 0.0))
        s2 = brentq(lambda s: abs(f_stuck(s)) - 1.0, grid[i - 1], grid[i], xtol=1e-15)
        return kw, T1 + s2, "stick_start", "stick_end"
    sig = -s_f
    _, _, q = _slide(th1, x1, sig)
    g2 = s_f * A * OM * math.cos(th1) * (1.0 - OM * OM)  # g'' = d|f_req|/ds at the slide end
    if g2 < 0.0:  # the slide ends near 2 delta / |g''|
        s_est = 2.0 * delta / -g2
        s2 = brentq(q, 0.5 * s_est, 2.0 * s_est, xtol=1e-16 + 1e-12 * s_est)
    else:
        grid = np.linspace(1e-3, 8.0, 8000)
        qv = np.array([q(s) for s in grid])
        i = int(np.argmax(qv <= 0.0))
        s2 = brentq(q, grid[i - 1], grid[i], xtol=1e-15)
    # the law at the next slide end (v = x_B'): |f_req| there against eta
    x2 = -ETA * sig + (x1 + ETA * sig) * math.cos(s2) + A * OM * math.cos(th1) * math.sin(s2)
    f2 = -A * OM * OM * math.sin(th1 + OM * s2) + x2
    return kw, T1 + s2, "reversal", ("stick_start" if abs(f2) <= ETA else "reversal")


def _engine(kw, t_end):
    """The events of the engine's run (``kernels/pwl``, whatever simulate dispatches to)."""
    kw = dict(kw)
    start = {k: kw.pop(k) for k in ("x0", "v0", "phase0") if k in kw}
    req = _run_request(OM, t_end, transient=0.0, start_sliding=None, root_tol=1e-13,
                       max_events=10**5, max_stored_events=10**5, dt=None, sample_times=None,
                       strobe_phase=None, outputs=("events",),
                       **{"x0": 0.0, "v0": 0.0, "phase0": 0.0, **start})
    run = run_pwl(System(A, OM, ETA, **kw), req)
    assert run.status == 0
    return run.events


def _events(kw, t_end):
    ev = _engine(kw, t_end)
    keep = np.isin(ev["kind"], ["stick_start", "stick_end", "reversal"])
    return ev["t"][keep], list(ev["kind"][keep])


DELTAS = [s * 10.0 ** -k for k in range(4, 13) for s in (1.0, -1.0)]
SIDES = [(0.3, 1.0), (0.3, -1.0), (math.pi - 0.3, 1.0), (math.pi - 0.3, -1.0)]


@pytest.mark.parametrize("th1,s_f", SIDES)
@pytest.mark.parametrize("delta", DELTAS)
def test_a_slide_end_at_f_req_near_eta_is_one_event_and_the_closed_form_next(th1, s_f, delta):
    kw, t2, kind1, kind2 = _case(th1, s_f, delta)
    t, kinds = _events(kw, T1 + 1.0 + (t2 - T1))
    assert kinds[0] == kind1
    assert abs(t[0] - T1) <= 1e-10
    # one transition, not a cascade: the next one is the closed form's
    assert kinds[1] == kind2
    tol = 1e-10 if (t2 - T1) > 1e-6 else 1e-12 + 1e-3 * (t2 - T1)
    assert abs(t[1] - t2) <= tol, (t[1] - t2, t2 - T1)
    # no two reversals closer than 1e-6
    rev = t[np.array(kinds) == "reversal"]
    assert np.all(np.diff(rev) > 1e-6)


@pytest.mark.parametrize("th1,s_f", SIDES)
@pytest.mark.parametrize("delta", [3e-14, 1e-14, 0.0, -1e-14, 3e-15])
def test_a_slide_end_within_rounding_of_eta_gives_no_cascade(th1, s_f, delta):
    """Below the rate's rounding either outcome is the law's; a cascade is neither."""
    kw, _ = _start(th1, s_f, delta)
    t, kinds = _events(kw, T1 + 0.5)
    near = (t > T1 - 1e-9) & (t < T1 + 1e-6)
    assert 1 <= near.sum() <= 2
    if near.sum() == 2:  # a slide of (near) zero length: it ends in a stick start
        assert [kinds[i] for i in np.flatnonzero(near)] == ["reversal", "stick_start"]


# the yielding orbit where alpha continuation ended (its last point, from continue_orbit)
ORBIT_Y = (-0.17925184, 8.62501205, 1.0)
ORBIT_ALPHA = 0.7634997258974637


@pytest.mark.parametrize("d_alpha", [0.0, 1e-8, 3e-8, 1e-7, 3e-7])
def test_the_orbit_near_alpha_0_7635_follows_the_independent_reference(d_alpha):
    x0, v0, z0 = ORBIT_Y
    kw = dict(x0=x0, v0=v0, z0=z0, alpha=ORBIT_ALPHA + d_alpha, u_y=1.0)
    T = 2 * math.pi / OM
    ev = _engine(kw, T)
    ref = reference_run(A, OM, ETA, T, **kw)
    later = [e for e in ref.events if e[0] > 0.0]  # the reference also names the start's yielding
    assert list(ev["kind"]) == [e[1] for e in later]
    assert np.allclose(ev["t"], [e[0] for e in later], rtol=0.0, atol=1e-8)


def _first_root(c, h):
    """The first root in (0, h] of sum_j c_j s^j (numpy.roots), or None."""
    r = np.roots(c[::-1])
    r = r[(np.abs(r.imag) < 1e-9 * np.abs(r)) & (r.real > 0) & (r.real <= h)].real
    return r.min() if r.size else None


def _poly(rate, curv, n=12):
    """g(s) = rate s + curv s^2 + a slow tail: a row leaving zero at s = 0."""
    g = np.zeros(flow.N_TERMS)
    g[1], g[2], g[3], g[5] = rate, curv, -0.02, 3e-3
    return g, n


@pytest.mark.parametrize("curv", [0.5, -0.5])
@pytest.mark.parametrize("rate", [1e-4, 1e-7, 1e-9, 1e-11, 1e-12])
@pytest.mark.parametrize("decided", [False, True])
def test_a_slow_departure_is_searched_to_its_true_zero(rate, curv, decided):
    """A row leaving zero at rate 1e-4..1e-12 is no touch: its first zero (or none)."""
    h = 2.0
    g, n = _poly(rate, curv)
    c = g[:n].copy()
    out, s = flow.row_exit(g, n, h, True, True, 1e-13, -1.0, decided)
    root = _first_root(c[1:], h)  # g / s
    if root is None:
        assert out == flow.NO_EXIT
    else:
        assert out == flow.EXIT
        assert abs(s - root) <= 1e-12 + 1e-9 * root


@pytest.mark.parametrize("rate", [1e-15, 0.0, -1e-15])
def test_a_decided_slide_whose_rate_is_rounding_ends_past_its_zero(rate):
    """The law's slide meets g'' < 0 with the rate below rounding: it ends at once, but
    not at s = 0 (the law would decide the same slide again): past the true zero, where
    the rate (|f_req| - eta) is negative, within a rounding time."""
    h = 2.0
    g, n = _poly(rate, -0.5)
    c = g[:n].copy()
    out, s = flow.row_exit(g.copy(), n, h, True, True, 1e-13, -1.0, False)
    assert (out, s) == (flow.EXIT, 0.0)  # undecided: a touch, the element decides
    out, s = flow.row_exit(g, n, h, True, True, 1e-13, -1.0, True)
    assert out == flow.EXIT and 0.0 < s <= 1e-11
    q = c[1:].copy()
    q[0] = abs(rate)  # g / s, at the law's rate (>= 0)
    root = _first_root(q, h)
    assert root is None or s >= root
    rate_at = sum(j * c[j] * s ** (j - 1) for j in range(1, n))
    assert rate_at < 0.0
