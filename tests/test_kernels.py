"""The phase kernels against independent truths: a grid scan + brentq, and libm.

The sliding-end search returns the end point's trig (for the state there)
without evaluating it when its certificate holds; these tests check the zero
is the *first* one to the tolerance and the trig is that of the zero.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from stickslip.kernels import phases as ph

ROOT_TOL = 1e-13


def textbook_vrel(s, th0, x0, v0, sig, a, om, eta):
    """v_rel in a sliding phase, the plain textbook form (no shared code)."""
    c1 = x0 + eta * sig
    return -c1 * np.sin(s) + v0 * np.cos(s) - a * om * np.cos(th0 + om * s)


def first_zero(th0, x0, v0, sig, a, om, eta, s_from, s_max, h=1e-3):
    """First sign change of v_rel after s_from on a fine grid, refined by brentq."""
    s = np.arange(s_from, s_max, h)
    g = sig * textbook_vrel(s, th0, x0, v0, sig, a, om, eta)
    bad = np.flatnonzero(g <= 0.0)
    if bad.size == 0:
        return None
    i = bad[0]
    assert i > 0
    return brentq(textbook_vrel, s[i - 1], s[i], args=(th0, x0, v0, sig, a, om, eta),
                  xtol=1e-15, rtol=8.9e-16)


def random_phase(rng, at_event):
    a = rng.uniform(0.5, 12.0)
    om = rng.uniform(0.05, 2.0)
    eta = rng.uniform(0.1, 1.0)
    th0 = rng.uniform(0.0, 2 * math.pi)
    x0 = rng.uniform(-4.0, 4.0)
    if at_event:
        # v on the support's velocity; slide the way the relative acceleration points
        v0 = a * om * math.cos(th0)
        zpp = -x0 + a * om * om * math.sin(th0)  # -f_req; -eta sig added below
        sig = 1.0 if zpp > 0 else -1.0
        if sig * (zpp - eta * sig) <= 0.05:
            return None  # would stick or leave zero too slowly for a coarse scan
    else:
        v0 = a * om * math.cos(th0) + rng.uniform(-3.0, 3.0)
        sig = 1.0 if v0 > a * om * math.cos(th0) else -1.0
    return th0, x0, v0, sig, a, om, eta


@pytest.mark.parametrize("at_event", [False, True])
def test_slide_end_is_the_first_zero_to_root_tol(at_event):
    rng = np.random.default_rng(12 + at_event)
    checked = 0
    while checked < 150:
        p = random_phase(rng, at_event)
        if p is None:
            continue
        th0, x0, v0, sig, a, om, eta = p
        s_max = 40.0
        s_end, status, n_eval, sin_s, cos_s, sin_th, cos_th = ph.slide_end_time(
            math.sin(th0), math.cos(th0), x0, v0, sig, a, om, eta, s_max, ROOT_TOL)
        ref = first_zero(th0, x0, v0, sig, a, om, eta, 1e-4 if at_event else 0.0, s_max)
        if ref is None:
            assert status == ph.SLIDE_HORIZON
            continue
        assert status == ph.SLIDE_ROOT
        assert abs(s_end - ref) <= ROOT_TOL + 1e-14 * (1 + ref)
        # the trig handed to the driver is that of the zero (rotated or evaluated)
        th = th0 + om * s_end
        assert max(abs(sin_s - math.sin(s_end)), abs(cos_s - math.cos(s_end))) <= 4e-15 * (
            1 + s_end)
        assert max(abs(sin_th - math.sin(th)), abs(cos_th - math.cos(th))) <= 4e-15 * (1 + th)
        assert 0 < n_eval <= 60
        checked += 1


def test_refinement_certificate_does_not_loosen_the_tolerance():
    """A looser root_tol is honoured too, and the zero stays inside it."""
    rng = np.random.default_rng(5)
    for _ in range(100):
        p = random_phase(rng, False)
        th0, x0, v0, sig, a, om, eta = p
        for tol in (1e-8, 1e-11):
            s_end, status, *_ = ph.slide_end_time(math.sin(th0), math.cos(th0), x0, v0, sig,
                                                  a, om, eta, 40.0, tol)
            ref = first_zero(th0, x0, v0, sig, a, om, eta, 0.0, 40.0)
            if ref is not None:
                assert status == ph.SLIDE_ROOT and abs(s_end - ref) <= tol


def test_stick_end_closed_form_trig():
    """sin and cos of the end phase from the closed form match libm and |f_req| = 1."""
    rng = np.random.default_rng(3)
    ended = 0
    for _ in range(400):
        alpha = rng.uniform(-8.0, 8.0)
        lam = rng.uniform(-1.0, 1.0)
        th0 = rng.uniform(0.0, 2 * math.pi)
        if abs(alpha * math.sin(th0) + lam) > 1.0:
            continue  # not a sticking state
        dth, b, s_e, c_e = ph.stick_end_phase(th0, math.sin(th0), math.cos(th0), lam, alpha)
        if not math.isfinite(dth):
            assert abs(alpha) + abs(lam) <= 1.0 + 1e-12  # the endless diamond
            continue
        th = th0 + dth
        assert abs(s_e - math.sin(th)) <= 1e-12 and abs(c_e - math.cos(th)) <= 1e-12
        assert alpha * s_e + lam == pytest.approx(b, abs=1e-12)
        assert b * alpha * c_e > 0  # outward crossing
        ended += 1
    assert ended > 100


def test_rotation_series_match_libm():
    p = ph.slide_point(1.3, ph.SlidePhase(1.0, 0.3, 0.0, 0.5, 0.5, 0.6, 0.36, 0.216,
                                          math.sin(0.2), math.cos(0.2), 0.6))
    for t in (1e-3, -1e-3, 3e-7, 0.0):
        s, c, st, ct = ph._rotate(p, t, 0.6)
        th = 0.2 + 0.6 * (1.3 + t)
        assert abs(s - math.sin(1.3 + t)) <= 4e-16 and abs(c - math.cos(1.3 + t)) <= 4e-16
        assert abs(st - math.sin(th)) <= 8e-16 and abs(ct - math.cos(th)) <= 8e-16


def test_shallow_crossings_first_of_two_close_zeros():
    """v_rel dips 1e-6 below zero: two zeros ~3e-3 apart with slopes ~1e-3 there.  The
    first is returned, to root_tol or to its conditioning (a zero where |v_rel'| is
    small is known only to ~ rounding of v_rel / |v_rel'|, for any method)."""
    rng = np.random.default_rng(21)
    checked = 0
    while checked < 40:
        a, om, eta = rng.uniform(1.0, 10.0), rng.uniform(0.1, 1.5), rng.uniform(0.2, 0.9)
        th0, s_star = rng.uniform(0.0, 2 * math.pi), rng.uniform(1.0, 3.0)
        dip = 1e-6 * a * om
        # v_rel(s*) = -dip and v_rel'(s*) = 0: two linear equations for (c1, v0)
        th = th0 + om * s_star
        m = np.array([[-math.sin(s_star), math.cos(s_star)],
                      [-math.cos(s_star), -math.sin(s_star)]])
        c1, v0 = np.linalg.solve(m, [a * om * math.cos(th) - dip,
                                     -a * om * om * math.sin(th)])
        sig = 1.0
        x0 = c1 - eta * sig
        s = np.linspace(0.0, s_star, 4001)
        if np.any(textbook_vrel(s[:-400], th0, x0, v0, sig, a, om, eta) <= 0.0):
            continue  # an earlier zero: not the constructed dip
        if textbook_vrel(s_star + 1.0, th0, x0, v0, sig, a, om, eta) <= 0.0:
            continue  # v_rel'' <= 0 at s*: not a dip
        ref = first_zero(th0, x0, v0, sig, a, om, eta, 0.0, s_star + 1e-9, h=2e-4)
        assert ref is not None and ref < s_star
        s_end, status, *_ = ph.slide_end_time(math.sin(th0), math.cos(th0), x0, v0, sig, a,
                                              om, eta, 40.0, ROOT_TOL)
        assert status == ph.SLIDE_ROOT
        vscale = abs(c1) + abs(v0) + a * om + eta
        h = 1e-7
        slope = abs(textbook_vrel(ref + h, th0, x0, v0, sig, a, om, eta)
                    - textbook_vrel(ref - h, th0, x0, v0, sig, a, om, eta)) / (2 * h)
        conditioning = 256 * 2.2e-16 * vscale / slope
        assert abs(s_end - ref) <= ROOT_TOL + conditioning
        assert conditioning < 1e-9  # still a sharp check
        second = s_star + (s_star - ref)
        assert abs(s_end - second) > 1e-3  # the first zero, not the second
        checked += 1
