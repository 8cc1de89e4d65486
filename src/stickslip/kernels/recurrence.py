"""Compiled passes over stroboscopic records: the classifier's period search and statistics.

The smallest period p of a record is the first p with |P[n + p] - P[n]| within
the tolerance for every n.  The numpy version built the whole difference array
for every p up to ``p_max`` (a sixth of a map-comparison chunk); this loop
stops at the first sample that breaks a candidate period, which for all but the
right p is one of the first few.  Same comparisons, same verdicts (a NaN
difference is not within any tolerance).  The record's extent (largest |P|, spread) and
its count of distinct cells are single passes too, where numpy made masked copies
and a lexsort.
"""

import math

import numpy as np

from .cache import configure as _configure_cache

_configure_cache()

from numba import njit  # noqa: E402

DBL_MAX = float(np.finfo(np.float64).max)  # where numpy's nan_to_num puts +-inf


@njit(cache=True)
def _repeats(P, i, p, thr):
    """Whether point i's record repeats after p samples: |P[n+p] - P[n]| <= thr for all n."""
    for n in range(P.shape[1] - p):
        for c in range(P.shape[2]):
            # written as "not <=" so that a NaN difference breaks the period
            if not abs(P[i, n + p, c] - P[i, n, c]) <= thr:
                return False
    return True


@njit(cache=True)
def smallest_periods(P, thr, p_max):
    """Smallest p <= p_max (and <= N - 1) at which each record repeats; 0 if none.

    ``P`` is (n, N, d) float64, ``thr`` (n,) the absolute tolerance per point.
    """
    n, N = P.shape[0], P.shape[1]
    top = min(p_max, N - 1)
    period = np.zeros(n, dtype=np.int64)
    for i in range(n):
        for p in range(1, top + 1):
            if _repeats(P, i, p, thr[i]):
                period[i] = p
                break
    return period


@njit(cache=True)
def record_extent(P):
    """Per record: the largest |P| (0 for an all-NaN record) and the spread.

    The spread is the largest, over the coordinates, of max - min along the
    record, NaN samples ignored (NaN for a coordinate that is NaN throughout,
    and for a record that is NaN throughout) -- numpy's ``nanmax``/``nanmin``
    without their masked copies of the record.
    """
    n, N, d = P.shape
    size = np.zeros(n)
    spread = np.full(n, np.nan)
    for i in range(n):
        for c in range(d):
            hi = -np.inf
            lo = np.inf
            seen = False
            for k in range(N):
                x = P[i, k, c]
                if x == x:  # not NaN
                    seen = True
                    hi = max(hi, x)
                    lo = min(lo, x)
                    size[i] = max(size[i], abs(x))
            if seen:
                s = hi - lo  # NaN when the coordinate is +inf (or -inf) throughout
                if s == s and not spread[i] >= s:  # nanmax over the coordinates
                    spread[i] = s
    return size, spread


@njit(cache=True, error_model="numpy")  # x / 0 is +-inf or NaN, as in numpy, not an error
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


@njit(cache=True)
def distinct_cells(P, res):
    """Distinct (x, v) cells of size ``res[i]`` visited by each record ``P[i]`` (n, N, 2).

    Sorted by the x cell, then each run of equal x cells by its v cells (in
    place, no allocation per run); every change of either counts a new cell.
    NaN samples share one cell (a record cut short counts its missing part once).
    """
    n, N = P.shape[0], P.shape[1]
    out = np.ones(n, dtype=np.int64)
    cx = np.empty(N)
    cv = np.empty(N)
    run = np.empty(N)
    for i in range(n):
        for k in range(N):
            cx[k] = _cell(P[i, k, 0], res[i])
            cv[k] = _cell(P[i, k, 1], res[i])
        order = np.argsort(cx)
        count = 0
        k = 0
        while k < N:
            # the run of samples sharing the x cell of order[k]
            m = 0
            x_cell = cx[order[k]]
            while k < N and cx[order[k]] == x_cell:
                run[m] = cv[order[k]]
                m += 1
                k += 1
            count += 1
            if m > 1:
                vs = run[:m]
                vs.sort()
                for j in range(1, m):
                    if vs[j] != vs[j - 1]:
                        count += 1
        out[i] = max(count, 1)
    return out
