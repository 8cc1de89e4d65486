"""The extended kernel's search pieces against independent truths.

* the one-sincos damped basis against ``damped_basis`` (and so ``mpmath.expm``);
* a signal's value and first three derivatives against a 40-digit reference;
* the series rotation of a certified root against a fresh evaluation there;
* the free-part envelope step: g stays positive over every step it takes;
* certified roots against an independent bracketing solver (mpmath);
* the parallel batch kernel against the single-point kernel, point by point.
"""

import math

import mpmath
import numpy as np
import pytest

from stickslip.damped import run_sweep_extended, simulate_extended
from stickslip.kernels import damped_phases as dp

ZETAS = [0.0, 0.05, 0.3, 0.99, 1.0, 1.2, 2.5, 40.0]


def _signal(zeta, base=0.0, sgn=1.0, y0=0.4, y1=-0.2, harm=((0.7, 0.3, 0.1), (1.3, -0.2, 0.05)),
            touch=True):
    """A sliding signal of the kernel's kind (free damped part plus up to two harmonics)."""
    (w1, p1, q1), (w2, p2, q2) = harm
    return dp.signal_bundle(dp.damper(zeta), 1.0, 1.0 if touch else 0.0, base, sgn, y0, y1, w1,
                            p1, q1, math.hypot(p1, q1), w2, p2, q2, math.hypot(p2, q2))


def _reference(zeta, s, y0=0.4, y1=-0.2, harm=((0.7, 0.3, 0.1), (1.3, -0.2, 0.05))):
    """40 digits: g(s) = Dy'(s) + sum D h_k(s) (base 0, sgn 1) and its first three derivatives."""
    mpmath.mp.dps = 40
    A = mpmath.matrix([[0, 1], [-1, -2 * mpmath.mpf(zeta)]])
    s = mpmath.mpf(s)
    E = mpmath.expm(A * s) * mpmath.matrix([y0, y1])
    out = []
    for k in range(4):
        yk = (A**k * E)[1]  # k-th derivative of y'
        val = yk - (mpmath.mpf(y1) if k == 0 else 0)
        for w, p, q in harm:
            ph = w * s + k * mpmath.pi / 2
            val += w**k * (p * mpmath.sin(ph) + q * mpmath.cos(ph)) - (q if k == 0 else 0)
        out.append(float(val))
    return out


@pytest.mark.parametrize("zeta", ZETAS)
def test_free_basis_matches_damped_basis(zeta):
    """One sincos of the half angle and one exp/expm1 give damped_basis to rounding."""
    sg = _signal(zeta)
    for s in (0.0, 1e-12, 1e-6, 0.3, 0.5 / max(zeta, 1e-3), 2.0, 17.0, 300.0):
        got = dp._free_basis(s, sg)
        want = dp.damped_basis(s, zeta, sg.q, sg.rt)
        np.testing.assert_allclose(got[:2], want[:2], rtol=0, atol=4e-16 * (1 + s))
        # e^{-zeta s} C - 1 keeps its relative accuracy as s -> 0
        assert abs(got[2] - want[2]) <= 1e-15 * abs(want[2]) + 4e-16 * (1 + s) * (s > 1e-3)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.3, 1.0, 2.5])
def test_evaluate_against_40_digits(zeta):
    """g, g', g'', g''' of a two-harmonic damped signal: the kernel's evaluation."""
    sg = _signal(zeta)
    for s in (0.0, 1e-7, 0.4, 3.1, 11.0):
        pt = dp.evaluate(s, sg) if s > 0 else dp._point0(sg)
        want = _reference(zeta, s)
        got = [pt.g, pt.d1, pt.d2, pt.d3]
        np.testing.assert_allclose(got, want, rtol=1e-15, atol=2e-15)
        if s == 1e-7:  # the O(s) increment right after an event keeps its digits
            assert pt.g == pytest.approx(want[0], rel=1e-8)


@pytest.mark.parametrize("zeta", ZETAS)
def test_rotation_matches_evaluation(zeta):
    """A certified root's basis and trig by series (|t| wrot = ROT_MAX) = a fresh evaluation."""
    sg = _signal(zeta)
    for s in (0.0, 0.9, 6.0):
        x = dp.evaluate(s, sg) if s > 0 else dp._point0(sg)
        for t in (dp.ROT_MAX / sg.wrot, -dp.ROT_MAX / sg.wrot, 1e-7):
            r = dp._rotate(x, t, sg)
            e = dp.evaluate(s + t, sg)
            assert r.s == s + t
            for f in ("c", "ss", "sn1", "cs1", "sn2", "cs2"):
                assert abs(getattr(r, f) - getattr(e, f)) <= 2e-16 * (2 + s), (f, t)


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.2, 0.7, 1.0, 3.0])
def test_envelope_step_never_skips(zeta):
    """Over every envelope step, g stays positive (dense float scan with a margin).

    Random signals where the harmonics dominate a decaying free oscillation: the
    steps are long (the point of the bound), so they are scanned at 2000 points each.
    """
    rng = np.random.default_rng(7)
    n_long = 0
    for _ in range(40):
        w1 = rng.uniform(0.02, 0.8)
        y0, y1 = rng.normal(0, 0.3, 2)
        p1, q1 = rng.normal(0, 1.0, 2)
        base = rng.uniform(0.5, 2.0)
        sg = _signal(zeta, base=base, y0=y0, y1=y1, harm=((w1, p1, q1), (0.0, 0.0, 0.0)))
        s = 0.0
        for _ in range(6):
            pt = dp.evaluate(s, sg) if s > 0 else dp._point0(sg)
            if pt.g <= 0:
                break
            t = dp._envelope_step(pt, sg)
            if not (0 < t < 200):
                break
            grid = s + t * np.linspace(0, 1, 2001)[1:]
            g = np.array([dp.evaluate(u, sg).g for u in grid])
            assert g.min() > -1e-14, (zeta, s, t)
            n_long += t > 2.0
            s += t
    assert n_long > 10  # the bound does take long steps


def _mp_root(sg, lo, hi):
    """The zero of the signal in [lo, hi] (sign change), by mpmath's Anderson-Bjorck."""
    mpmath.mp.dps = 30
    y0, y1 = sg.y0, sg.y1
    harm = [(sg.w1, sg.p1, sg.q1), (sg.w2, sg.p2, sg.q2)]

    def g(s):
        A = mpmath.matrix([[0, 1], [-1, -2 * mpmath.mpf(sg.zeta)]])
        val = (mpmath.expm(A * s) * mpmath.matrix([y0, y1]))[1] - y1
        for w, p, q in harm:
            val += p * mpmath.sin(w * s) + q * (mpmath.cos(w * s) - 1)
        return sg.base + sg.sgn * val

    return float(mpmath.findroot(g, (mpmath.mpf(lo), mpmath.mpf(hi)), solver="anderson"))


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.4, 1.5])
def test_certified_roots_against_mpmath(zeta):
    """find_zero's first zero is the true first zero to root_tol (a grid bracket + mpmath)."""
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(12):
        y0, y1 = rng.normal(0, 0.5, 2)
        w1 = rng.uniform(0.1, 1.5)
        p1, q1 = rng.normal(0, 0.5, 2)
        sg = _signal(zeta, base=0.3, y0=y0, y1=y1, harm=((w1, p1, q1), (0.0, 0.0, 0.0)))
        grid = np.linspace(0, 40, 8001)
        g = np.array([dp.evaluate(u, sg).g for u in grid[1:]])
        neg = np.nonzero(g < 0)[0]
        s, st, _, pt = dp.find_zero(sg, 0.0, 40.0, 1e-13)
        if len(neg) == 0:
            assert st == dp.Z_HORIZON
            continue
        k = neg[0] + 1
        want = _mp_root(sg, grid[k - 1], grid[k])
        assert st == dp.Z_ROOT
        assert abs(s - want) <= 2e-13 * (1 + want)
        fresh = dp.evaluate(s, sg)
        for f in ("c", "ss", "sn1", "cs1"):
            assert abs(getattr(pt, f) - getattr(fresh, f)) <= 1e-15 * (1 + s)
        checked += 1
    assert checked >= 6


def test_parallel_batch_equals_single_runs():
    """run_batch_ext (prange, numba threads) gives each point's single-run results exactly."""
    om = 0.6
    zeta = [0.05, 0.2, 1.0, 0.05, 0.3]
    a_A = [0.0, 1.0, 1.0, 1.0, 0.0]
    om_A = [om, om, 0.85, om * math.sqrt(2), om]
    r = run_sweep_extended(10.0, om, 1 / 3, zeta=zeta, a_A=a_A, Omega_A=om_A, n_transient=30,
                           n_record=6, outputs=("slide_ends", "strobe", "tangent"), threads=2)
    r1 = run_sweep_extended(10.0, om, 1 / 3, zeta=zeta, a_A=a_A, Omega_A=om_A, n_transient=30,
                            n_record=6, outputs=("slide_ends", "strobe", "tangent"), threads=1)
    for k in r:
        np.testing.assert_array_equal(np.asarray(r[k]), np.asarray(r1[k]), err_msg=k)
    T = 2 * math.pi / om
    for i in range(len(zeta)):
        tr = simulate_extended(10.0, om, 1 / 3, 36 * T, zeta=zeta[i], a_A=a_A[i],
                               Omega_A=om_A[i], transient=30 * T, outputs=("slide_ends",),
                               as_xarray=False)
        n = int(r["n_slide_ends"][i])
        assert n == len(tr.slide_ends)
        np.testing.assert_allclose(r["slide_x"][i, :n], tr.slide_ends["x"], rtol=0, atol=1e-12)
