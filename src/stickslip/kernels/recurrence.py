"""Compiled passes over stroboscopic records: the classifier's period search and statistics.

The smallest period p of a record is the first p with |P[n + p] - P[n]| within
the tolerance for every n.  The numpy version built the whole difference array
for every p up to ``p_max`` (a sixth of a map-comparison chunk); this loop
stops at the first sample that breaks a candidate period, which for all but the
right p is one of the first few.  Same comparisons, same verdicts (a NaN
difference is not within any tolerance).  The record's extent (largest |P|, spread) and
its count of distinct cells are single passes too, where numpy made masked copies
and a lexsort.

A single record (every call of :func:`stickslip.classify`, one point) goes through
numpy instead, the same comparisons on one record: microseconds more per call and
nothing to compile, where the three kernels and their helpers take about a second
of a first ``classify``'s compilation (``benchmarks/REPORT-first-use.md``).  The
verdicts are the same either way (exact comparisons, ``floor``, max and min;
``tests/test_recurrence_kernel.py`` draws one to twelve records).
"""

import math

import numpy as np

from .cache import configure as _configure_cache
from .cache import INNER, OUTER, plain_types

_configure_cache()

from numba import njit  # noqa: E402

DBL_MAX = float(np.finfo(np.float64).max)  # where numpy's nan_to_num puts +-inf


@plain_types
@njit(**INNER)
def _repeats(P, i, p, thr):
    """Whether point i's record repeats after p samples: |P[n+p] - P[n]| <= thr for all n."""
    for n in range(P.shape[1] - p):
        for c in range(P.shape[2]):
            # written as "not <=" so that a NaN difference breaks the period
            if not abs(P[i, n + p, c] - P[i, n, c]) <= thr:
                return False
    return True


def smallest_periods(P, thr, p_max):
    """Smallest p <= p_max (and <= N - 1) at which each record repeats; 0 if none.

    ``P`` is (n, N, d) float64, ``thr`` (n,) the absolute tolerance per point.
    """
    if P.shape[0] != 1:
        return _smallest_periods(P, thr, p_max)
    x = P[0]
    with np.errstate(invalid="ignore"):  # inf - inf: NaN, within no tolerance
        for p in range(1, min(p_max, x.shape[0] - 1) + 1):
            if np.all(np.abs(x[p:] - x[:-p]) <= thr[0]):
                return np.array([p], dtype=np.int64)
    return np.zeros(1, dtype=np.int64)


@plain_types
@njit(**OUTER)
def _smallest_periods(P, thr, p_max):
    """:func:`smallest_periods`, compiled (any number of records)."""
    n, N = P.shape[0], P.shape[1]
    # (conditional expressions, not min/max: a builtin min/max on a new type compiles
    # an overload of its own; min(a, b) is ``b if b < a else a``, NaN included)
    top = N - 1 if N - 1 < p_max else p_max
    period = np.empty(n, dtype=np.int64)  # np.empty + a loop: np.zeros compiles more
    for i in range(n):
        period[i] = 0
        for p in range(1, top + 1):
            if _repeats(P, i, p, thr[i]):
                period[i] = p
                break
    return period


def record_extent(P):
    """Per record: the largest |P| (0 for an all-NaN record) and the spread.

    The spread is the largest, over the coordinates, of max - min along the
    record, NaN samples ignored (NaN for a coordinate that is NaN throughout,
    and for a record that is NaN throughout) -- numpy's ``nanmax``/``nanmin``
    without their masked copies of the record.
    """
    if P.shape[0] != 1:
        return _record_extent(P)
    x = P[0]
    seen = x == x  # not NaN
    size = np.abs(x[seen]).max(initial=0.0)
    spread = math.nan
    for c in range(x.shape[1]):
        col = x[seen[:, c], c]
        if col.size:
            with np.errstate(invalid="ignore"):  # inf - inf: NaN
                s = col.max() - col.min()
            if s == s and not spread >= s:  # nanmax over the coordinates
                spread = s
    return np.array([size], dtype=np.float64), np.array([spread], dtype=np.float64)


@plain_types
@njit(**OUTER)
def _record_extent(P):
    """:func:`record_extent`, compiled (any number of records)."""
    n, N, d = P.shape
    size = np.empty(n)  # np.empty + a loop: np.zeros and np.full compile more
    spread = np.empty(n)
    for i in range(n):
        size[i] = 0.0
        spread[i] = np.nan
        for c in range(d):
            hi = -np.inf
            lo = np.inf
            seen = False
            for k in range(N):
                x = P[i, k, c]
                if x == x:  # not NaN
                    seen = True
                    hi = x if x > hi else hi  # max(hi, x)
                    lo = x if x < lo else lo  # min(lo, x)
                    ax = abs(x)
                    size[i] = ax if ax > size[i] else size[i]  # max(size[i], |x|)
            if seen:
                s = hi - lo  # NaN when the coordinate is +inf (or -inf) throughout
                if s == s and not spread[i] >= s:  # nanmax over the coordinates
                    spread[i] = s
    return size, spread


@plain_types
@njit(**INNER)  # (numpy's error model: x / 0 is +-inf or NaN, as in numpy, not an error)
def _cell(x, res):
    """Index of the cell of size ``res`` holding x, as numpy's floor + nan_to_num(nan=-1e300)."""
    c = np.floor(x / res)  # a float (math.floor would be an int64, undefined for NaN, inf)
    if c != c:
        return -1e300
    if c == math.inf:
        return DBL_MAX
    if c == -math.inf:
        return -DBL_MAX
    return c


@plain_types
@njit(**INNER)
def _sift(cx, cv, root, end):
    """Sift pair ``root`` down the max-heap of the pairs ``k < end`` (by cx, then cv)."""
    while True:
        child = 2 * root + 1
        if child >= end:
            return
        if child + 1 < end and (cx[child] < cx[child + 1] or (
                cx[child] == cx[child + 1] and cv[child] < cv[child + 1])):
            child += 1
        if not (cx[root] < cx[child] or (cx[root] == cx[child] and cv[root] < cv[child])):
            return
        cx[root], cx[child] = cx[child], cx[root]
        cv[root], cv[child] = cv[child], cv[root]
        root = child


@plain_types
@njit(**INNER)
def _sort_cells(cx, cv, n):
    """Sort the pairs ``(cx[k], cv[k])``, ``k < n``, by cx then cv, in place (heapsort).

    Written out rather than ``np.argsort`` and ``ndarray.sort``: those compile numba's
    quicksort for each array type, seconds of compile time for a record of a few
    hundred cells.  The keys are finite (:func:`_cell`), so ``<`` is a total order.
    """
    for root in range(n // 2 - 1, -1, -1):
        _sift(cx, cv, root, n)
    for end in range(n - 1, 0, -1):  # the heap's largest pair goes to the end
        cx[0], cx[end] = cx[end], cx[0]
        cv[0], cv[end] = cv[end], cv[0]
        _sift(cx, cv, 0, end)


def distinct_cells(P, res):
    """Distinct (x, v) cells of size ``res[i]`` visited by each record ``P[i]`` (n, N, 2).

    The cells are sorted by x cell, then v cell; every change of either between
    neighbours counts a new cell.  NaN samples share one cell (a record cut short
    counts its missing part once).
    """
    if P.shape[0] != 1:
        return _distinct_cells(P, res)
    with np.errstate(invalid="ignore", divide="ignore"):  # x / 0: +-inf, 0 / 0: NaN
        cx = np.nan_to_num(np.floor(P[0, :, 0] / res[0]), nan=-1e300)  # as _cell
        cv = np.nan_to_num(np.floor(P[0, :, 1] / res[0]), nan=-1e300)
    order = np.lexsort((cv, cx))
    cx, cv = cx[order], cv[order]
    new = np.count_nonzero((cx[1:] != cx[:-1]) | (cv[1:] != cv[:-1]))
    return np.array([1 + new], dtype=np.int64)


@plain_types
@njit(**OUTER)
def _distinct_cells(P, res):
    """:func:`distinct_cells`, compiled (any number of records): sorted in place by
    :func:`_sort_cells`, no allocation per record."""
    n, N = P.shape[0], P.shape[1]
    out = np.empty(n, dtype=np.int64)  # every entry written below
    cx = np.empty(N)
    cv = np.empty(N)
    for i in range(n):
        for k in range(N):
            cx[k] = _cell(P[i, k, 0], res[i])
            cv[k] = _cell(P[i, k, 1], res[i])
        _sort_cells(cx, cv, N)
        count = 1 if N > 0 else 0
        for k in range(1, N):
            if cx[k] != cx[k - 1] or cv[k] != cv[k - 1]:
                count += 1
        out[i] = count if count > 1 else 1  # max(count, 1)
    return out
