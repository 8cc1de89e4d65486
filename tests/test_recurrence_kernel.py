"""The compiled period search and record extent equal their numpy definitions.

References are the numpy formulas the classifier used before the loops were
compiled; records are built to have exact periods, near misses at the tolerance,
NaN and infinite samples.
"""

import warnings

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from stickslip.analysis.classification import _count_distinct, _extent, _period


def _period_numpy(P, scale, tol, p_max):
    n, N = P.shape[:2]
    period = np.zeros(n, dtype=np.int64)
    with np.errstate(invalid="ignore"):  # inf - inf: NaN, within no tolerance
        for p in range(1, min(p_max, N - 1) + 1):
            d = np.max(np.abs(P[:, p:] - P[:, :-p]), axis=(1, 2))
            period[(period == 0) & (d <= tol * scale)] = p
    return period


def _extent_numpy(P):
    n = P.shape[0]
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN slices: values compared
        size = np.nanmax(np.abs(P.reshape(n, -1)), axis=1, initial=0.0)
        spread = np.nanmax(np.nanmax(P, axis=1) - np.nanmin(P, axis=1), axis=1)
    return size, spread


def _records(n, N, seed, tol):
    """Records with periods 1..5, jittered below or just above the tolerance, and bad samples."""
    rng = np.random.default_rng(seed)
    P = np.empty((n, N, 2))
    for i in range(n):
        p = rng.integers(1, 6)
        base = rng.normal(size=(p, 2)) * 10.0 ** rng.integers(-3, 4)
        P[i] = np.tile(base, (N // p + 1, 1))[:N]
        kind = rng.integers(0, 5)
        if kind == 1:  # within the tolerance of the scale
            P[i] += rng.uniform(-0.49, 0.49, size=(N, 2)) * tol
        elif kind == 2:  # one sample breaks the period just above the tolerance
            P[i, rng.integers(0, N)] += rng.choice([-1, 1]) * 3 * tol * (1 + np.abs(P[i]).max())
        elif kind == 3:  # a NaN sample (a failed run, or a record cut short)
            P[i, rng.integers(0, N), rng.integers(0, 2)] = np.nan
        elif kind == 4:
            P[i] = rng.normal(size=(N, 2))  # aperiodic
    bad = rng.integers(0, n)
    P[bad, :, rng.integers(0, 2)] = rng.choice([np.nan, np.inf, -np.inf])
    return P


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 12), N=st.integers(1, 40), seed=st.integers(0, 2**32 - 1),
       p_max=st.integers(1, 25))
def test_compiled_period_search_equals_the_numpy_definition(n, N, seed, p_max):
    tol = 1e-6
    P = _records(n, N, seed, tol)
    size, _ = _extent_numpy(P)
    scale = 1.0 + size
    np.testing.assert_array_equal(_period(P, scale, tol, p_max),
                                  _period_numpy(P, scale, tol, p_max))


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 12), N=st.integers(1, 40), seed=st.integers(0, 2**32 - 1))
def test_compiled_extent_equals_nanmax_and_nanmin(n, N, seed):
    P = _records(n, N, seed, 1e-6)
    rng = np.random.default_rng(seed + 1)
    P[rng.integers(0, n)] = np.nan  # a record that is NaN throughout
    got, want = _extent(P), _extent_numpy(P)
    for g, w in zip(got, want):
        np.testing.assert_array_equal(g, w)


def test_period_is_the_smallest_and_a_single_break_ends_it():
    base = np.array([[0.0, 1.0], [2.0, -1.0], [0.5, 0.5]])
    P = np.tile(base, (10, 1))[None]  # period 3, N = 30
    scale = np.array([1.0])
    assert _period(P, scale, 1e-9, 10)[0] == 3
    assert _period(P, scale, 1e-9, 2)[0] == 0  # beyond p_max: none
    Q = P.copy()
    Q[0, 17, 1] += 1e-6  # one sample off by more than the tolerance
    assert _period(Q, scale, 1e-9, 10)[0] == 0
    assert _period(Q, scale, 1e-5, 10)[0] == 3  # within a looser one
    Q[0, 17, 1] = np.nan
    assert _period(Q, scale, 1.0, 10)[0] == 0  # NaN is within no tolerance


def _count_distinct_numpy(P, res):
    with np.errstate(invalid="ignore", divide="ignore"):
        cx = np.floor(P[:, :, 0] / res[:, None])
        cv = np.floor(P[:, :, 1] / res[:, None])
    cx = np.nan_to_num(cx, nan=-1e300)
    cv = np.nan_to_num(cv, nan=-1e300)
    order = np.lexsort((cv, cx), axis=-1)
    sx = np.take_along_axis(cx, order, axis=1)
    sv = np.take_along_axis(cv, order, axis=1)
    new = (sx[:, 1:] != sx[:, :-1]) | (sv[:, 1:] != sv[:, :-1])
    return 1 + new.sum(axis=1)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 12), N=st.integers(1, 40), seed=st.integers(0, 2**32 - 1),
       log_res=st.floats(-9, 1))
def test_compiled_cell_count_equals_the_lexsort_definition(n, N, seed, log_res):
    P = _records(n, N, seed, 1e-6)
    rng = np.random.default_rng(seed + 2)
    res = 10.0 ** (log_res + rng.uniform(-1, 1, size=n))
    res[rng.integers(0, n)] = 0.0  # x / 0: infinite cells (and NaN for 0 / 0)
    np.testing.assert_array_equal(_count_distinct(P, res), _count_distinct_numpy(P, res))


def test_cell_count_of_a_period_three_orbit_and_of_a_cloud():
    base = np.array([[0.0, 1.0], [2.0, -1.0], [0.5, 0.5]])
    P = np.tile(base, (10, 1))[None]
    assert _count_distinct(P, np.array([1e-6]))[0] == 3
    assert _count_distinct(P, np.array([10.0]))[0] == 2  # (0, 0) and (0, -1) cells
    cloud = np.random.default_rng(3).uniform(size=(1, 500, 2))
    assert _count_distinct(cloud, np.array([1e-9]))[0] == 500
