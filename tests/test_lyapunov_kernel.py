"""The compiled Lyapunov loop against the vectorised numpy loop it replaced, and closed forms."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stickslip.analysis.classification import _lyapunov_windows


def numpy_lyapunov(jac, start=(0.8, 0.6)):
    """The classifier's former numpy version (vectorised over points), kept as reference."""
    n, N = jac.shape[:2]
    v0 = np.full(n, float(start[0]))
    v1 = np.full(n, float(start[1]))
    if N > 1:
        J = jac[:, 0]
        w0 = J[:, 0, 0] * v0 + J[:, 0, 1] * v1
        w1 = J[:, 1, 0] * v0 + J[:, 1, 1] * v1
        norm = np.hypot(w0, w1)
        ok = norm > 0
        safe = np.where(ok, norm, 1.0)
        v0 = np.where(ok, w0 / safe, v0)
        v1 = np.where(ok, w1 / safe, v1)
        jac = jac[:, 1:]
        N -= 1
    total = np.zeros(n)
    with np.errstate(divide="ignore", invalid="ignore"):
        for i in range(N):
            w0 = jac[:, i, 0, 0] * v0 + jac[:, i, 0, 1] * v1
            w1 = jac[:, i, 1, 0] * v0 + jac[:, i, 1, 1] * v1
            norm = np.hypot(w0, w1)
            total += np.log(norm)
            safe = np.where(norm > 0, norm, 1.0)
            v0 = w0 / safe
            v1 = w1 / safe
    return total / max(N, 1)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 6), st.integers(0, 40), st.integers(0, 2**32 - 1))
def test_compiled_exponents_equal_the_numpy_loop(n, N, seed):
    rng = np.random.default_rng(seed)
    jac = rng.normal(size=(n, N, 2, 2)) * rng.uniform(0.1, 3.0, size=(n, N, 1, 1))
    if N > 3:  # annihilating and NaN maps (a period ending stuck; a failed run)
        jac[0, N // 2] = 0.0
        jac[-1, N - 1] = np.nan
    h = N // 2
    got = _lyapunov_windows(jac, [(1, N), (1, h), (h, N)])
    ref = (numpy_lyapunov(jac[:, 1:]), numpy_lyapunov(jac[:, 1:h]), numpy_lyapunov(jac[:, h:]))
    for g, r in zip(got, ref):
        np.testing.assert_allclose(g, r, rtol=1e-13, atol=1e-15)
        np.testing.assert_array_equal(np.isnan(g), np.isnan(r))
        np.testing.assert_array_equal(np.isneginf(g), np.isneginf(r))


def test_constant_maps_give_their_spectral_radius():
    """A constant linear map: the exponent tends to log of its largest |eigenvalue|."""
    A = np.array([[0.9, 0.4], [-0.3, 0.5]])
    mu = np.abs(np.linalg.eigvals(A)).max()
    jac = np.broadcast_to(A, (1, 2001, 2, 2)).copy()
    (lam,) = _lyapunov_windows(jac, [(1, 2001)])
    assert lam[0] == pytest.approx(math.log(mu), abs=2e-3)
    R = np.array([[math.cos(0.3), -math.sin(0.3)], [math.sin(0.3), math.cos(0.3)]]) * 2.0
    (lam,) = _lyapunov_windows(np.broadcast_to(R, (1, 50, 2, 2)).copy(), [(0, 50)])
    assert lam[0] == pytest.approx(math.log(2.0), rel=1e-14)  # a scaled rotation: exact
