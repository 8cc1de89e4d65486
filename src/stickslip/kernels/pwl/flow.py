"""The exact flow of one phase of a piecewise-linear system, and its event roots.

A phase of any system the engine runs is a linear, autonomous system ``Y' = M Y``
in an augmented state: the mechanical state (positions, velocities, internal
element states such as a spring's plastic part) followed by the forcing's own
state (the sin and cos of each harmonic, a constant 1), so that the forcing is
part of the flow and not a term beside it.  Over a step the Taylor series of
``exp(M s) Y0`` is summed to ``N_TERMS`` terms, the step chosen from the series
itself (:func:`step_length`) so that the truncated tail is below ``TAIL`` of the
state and no term outgrows it by more than ``GROWTH``: the series *is* the
closed-form flow to the last bit that matters, for any matrix -- defective ones
(a free mass, a sticking constraint, critical damping) included, which modal forms
cannot take.

An event function is a row ``c`` of the augmented state: ``g(s) = c . Y(s)``, so on
a step it is the polynomial ``sum_j (c . T_j) s**j`` and its derivatives are
bounded on the whole step by sums of its coefficients' magnitudes
(:func:`majorant`).  :func:`first_exit` walks a step with steps proven
free of zeros by the second-derivative bound, so no zero is skipped, however
close two zeros are: they are found in order, or found to be a touch.
"""

import math

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

#: Terms of the Taylor series of the flow over one step.
N_TERMS = 30
#: The longest step in units of 1/|M|_inf: with |M| h <= N_TERMS / 2 each term past
#: the last computed one is at most half the one before.
STEP_NORM = N_TERMS / 2
#: A step's terms may grow to GROWTH times the state (rounding then stays ~GROWTH eps).
GROWTH = 4.0
#: The last computed term (a bound on the truncated tail) is at most TAIL of the state.
TAIL = 1e-17
#: Iterations of one root search (each at least halves the distance to a zero or
#: proves a step free of one); past it the search reports ROOT_BUDGET.
ROOT_ITERATIONS = 400

# outcomes of first_exit
NO_EXIT = 0  # g stays > 0 on the whole step
EXIT = 1  # g reaches 0 and leaves the allowed side (or touches it, where a touch counts)
ROOT_BUDGET = 2  # the iteration budget ran out
EPS = 2.220446049250313e-16


@njit(cache=True)
def compress(M, rows, n_rows, act, Mc, rows_c):
    """M and the event rows restricted to the active states ``act`` (contiguous copies).

    The states outside ``act`` (a support that does not move) are zero in every
    phase, so the flow and the rows never need them; the small dense copies keep the
    series' loops short and contiguous.
    """
    na = act.shape[0]
    for i in range(na):
        for k in range(na):
            Mc[i, k] = M[act[i], act[k]]
    for r in range(n_rows):
        for k in range(na):
            rows_c[r, k] = rows[r, act[k]]


@njit(cache=True)
def matrix_norm(Mc, d):
    """The infinity norm (max row sum) of the d x d matrix Mc."""
    best = 0.0
    for i in range(d):
        row = 0.0
        for j in range(d):
            row += abs(Mc[i, j])
        if row > best:
            best = row
    return best


@njit(cache=True)
def taylor_terms(Mc, d, y0, T, norm_m, h_cap):
    """T[j] = Mc^j y0 / j! for j < n; returns n, the terms a step up to ``h_cap`` needs.

    The series stops at the first term ``j`` with ``|T_j| h_cap^j <= TAIL |y0|`` once
    ``2 |M| h_cap <= j + 1`` (every later term at most half the one before, so the
    tail is below it), at ``N_TERMS`` at most: a short step (a record's sample
    interval) costs a few terms, a long one all.
    """
    ref = 0.0
    for i in range(d):
        T[0, i] = y0[i]
        ref = max(ref, abs(y0[i]))
    hp = 1.0
    for j in range(1, N_TERMS):
        inv = 1.0 / j
        nj = 0.0
        for i in range(d):
            acc = 0.0
            for k in range(d):
                acc += Mc[i, k] * T[j - 1, k]
            T[j, i] = acc * inv
            nj = max(nj, abs(T[j, i]))
        hp *= h_cap
        if j >= 2 and 2.0 * norm_m * h_cap <= j + 1 and nj * hp <= TAIL * ref:
            return j + 1
    return N_TERMS


@njit(cache=True)
def step_length(T, d, n, norm_m):
    """The longest step the computed series ``T`` covers exactly.

    With ``n_j = |T_j|_inf`` (``T_j = M^j y0 / j!``, independent of the step), ``h``
    keeps the last term ``n_{N-1} h^(N-1) <= TAIL n_0`` -- since
    ``|T_{j+1}| <= |M| |T_j| / (j + 1)`` and ``|M| h <= N_TERMS / 2``, every term past
    it is at most half the one before, so the truncated tail is below it -- and every
    term ``n_j h^j <= GROWTH n_0`` (rounding stays a few ulps).  A slow phase (a block
    stuck to a slowly moving support) gets long steps, a fast one short, from the
    state's own series rather than from ``|M|``'s worst case.
    """
    h = STEP_NORM / max(norm_m, 1e-300)
    ref = 0.0
    for i in range(d):
        ref = max(ref, abs(T[0, i]))
    last = 0.0
    for i in range(d):
        last = max(last, abs(T[n - 1, i]))
    if ref == 0.0:
        return h
    if last > 0.0:
        h = min(h, (TAIL * ref / last) ** (1.0 / (n - 1)))
    for _ in range(4):  # shrink h while a term outgrows the state (rare: a few times)
        worst = 0.0
        j_worst = 1
        hp = 1.0
        for j in range(1, n):
            hp *= h
            nj = 0.0
            for i in range(d):
                nj = max(nj, abs(T[j, i]))
            if nj * hp > worst:
                worst = nj * hp
                j_worst = j
        if worst <= GROWTH * ref:
            return h
        h *= 0.99 * (GROWTH * ref / worst) ** (1.0 / j_worst)
    return h


@njit(cache=True)
def state_at(T, d, n, s, y):
    """y = Y(s) = sum_{j<n} T[j] s^j (Horner, from the smallest terms up)."""
    for i in range(d):
        acc = T[n - 1, i]
        for j in range(n - 2, -1, -1):
            acc = acc * s + T[j, i]
        y[i] = acc


@njit(cache=True)
def row_coefficients(T, d, n, c, g):
    """g[j] = c . T[j], j < n: the polynomial of the event function c over the step."""
    for j in range(n):
        acc = 0.0
        for i in range(d):
            acc += c[i] * T[j, i]
        g[j] = acc


@njit(cache=True)
def poly_value(g, n, s):
    """g(s), g'(s) and g''(s) of the step polynomial g of n terms (Horner)."""
    p = g[n - 1]
    dp = 0.0
    d2 = 0.0
    for j in range(n - 2, -1, -1):
        d2 = d2 * s + 2.0 * dp
        dp = dp * s + p
        p = p * s + g[j]
    return p, dp, d2


@njit(cache=True)
def majorant(g, n, h):
    """Bounds over [0, h]: (scale, B1, B2, B3), with B_m >= |g^(m)(s)| for every s.

    The polynomial of the coefficients' magnitudes, sum_j |g_j| s^j, and its first
    three derivatives at s = h (one Horner pass) majorise g's on the whole step;
    the value is the size of g's terms, the level of its rounding.
    """
    p = abs(g[n - 1])
    d1 = 0.0
    d2 = 0.0
    d3 = 0.0
    for j in range(n - 2, -1, -1):
        d3 = d3 * h + 3.0 * d2
        d2 = d2 * h + 2.0 * d1
        d1 = d1 * h + p
        p = p * h + abs(g[j])
    # the series' tail (j >= n) is far below the rounding of these sums
    w = 1.0 + 1e-12
    return p * w, d1 * w, d2 * w, d3 * w


@njit(cache=True)
def departure(g, n, h, tol_g):
    """How g leaves a zero at s = 0: (sign, order).

    ``sign`` is the sign of the first derivative of order 1..3 whose term over the step
    stands above the rounding level ``tol_g`` (``|g^(k)| h^k / k! > tol_g``), ``order``
    that k; (0, 0) if none does (g vanishes to third order).  The terms below it are
    rounding: over the whole step they add less than ``k tol_g``.
    """
    for k in range(1, 4):
        if k >= n:
            break  # the step's series has no such term: g is a polynomial of lower degree
        # g[k] = g^(k)(0) / k!: its term over the step against the rounding level
        if abs(g[k]) * h ** k > tol_g:
            return (1.0 if g[k] > 0.0 else -1.0), k
    return 0.0, 0


@njit(cache=True)
def decided_end(g, k, h, tol_g, root_tol):
    """The end of a slide the law started where g's order-k term points back (``s_e``).

    The law (|f_req| > eta) made the row's rate ``g[1]`` >= 0, but ``g[1..k-1]`` are
    rounding (``|g_j| h^j <= tol_g``) and ``g[k] < 0``: the true slide ends within the
    time the order-k term takes to outweigh them.  From
    ``s_e = max_j (2k tol_g / (h^j |g_k|))^(1/(k-j))`` on, ``|g_k| s^(k-j)`` is at least
    2k times each bound ``tol_g / h^j``, so ``g'(s) < 0`` there: the rate
    ``|f_req| - eta`` is negative beyond rounding and the law, at the end, sticks.
    Without such a k (g flat to third order) the law decides again after ``root_tol``.
    """
    s = root_tol
    gk = abs(g[k]) if k > 0 else 0.0
    if gk > 0.0:
        for j in range(1, k):
            s = max(s, (2.0 * k * tol_g / (h ** j * gk)) ** (1.0 / (k - j)))
    return min(h, s)


@njit(cache=True)
def _safe_step(p, dp, b2):
    """The longest step over which g > 0 is proven from g, g' and |g''| <= b2."""
    if b2 <= 0.0:
        return math.inf if dp >= 0.0 else p / -dp
    r = math.sqrt(dp * dp + 2.0 * b2 * p)
    if dp < 0.0:
        # the same root, rationalised: dp + r cancels when b2 p << dp^2
        return 2.0 * p / (r - dp)
    return (dp + r) / b2


@njit(cache=True)
def first_exit(g, n, s0, h, b2, b3, touch_counts, root_tol, tol_g):
    """The first s in [s0, h] where the step polynomial g (> 0 at s0) reaches 0.

    Returns ``(outcome, s)``: ``EXIT`` with the root (to ``root_tol``, then one
    Newton step), ``NO_EXIT`` with ``h``, or ``ROOT_BUDGET``.  A touch (g comes
    within its rounding level of 0 and turns back) is an exit only where
    ``touch_counts``; else the walk steps over it.  ``b2, b3`` bound the second and
    third derivatives on [0, h] (:func:`majorant`).
    """
    s = s0
    for _ in range(ROOT_ITERATIONS):
        p, dp, d2 = poly_value(g, n, s)
        if p <= tol_g:
            if dp < 0.0 and dp * dp >= b2 * tol_g:
                # a transversal zero within rounding of s: one Newton step
                return EXIT, min(h, s + max(p, 0.0) / -dp)
            if dp > 0.0 and dp * dp >= b2 * tol_g:
                # leaving a zero (the start of a phase): no touch, step on
                step = _safe_step(max(p, 0.0), dp, b2)
                if s + step >= h:
                    return NO_EXIT, h
                s = s + step
                continue
            if touch_counts:
                return EXIT, s
            if d2 > 0.0 and b3 > 0.0:
                # a touch: past s + 1.5 g''/B3 the curvature carries g up again
                s = s + max(1.5 * d2 / b3, root_tol)
            else:
                s = s + root_tol
            if s >= h:
                return NO_EXIT, h
            continue
        step = _safe_step(p, dp, b2)
        if s + step >= h:
            return NO_EXIT, h
        if step < root_tol and dp < 0.0:
            return EXIT, min(h, s + p / -dp)
        s = s + step
    return ROOT_BUDGET, s


@njit(cache=True)
def row_exit(g, n, h, touch_counts, starting, root_tol, rate_level, decided=False):
    """The first exit in [0, h] of one event row's step polynomial g: ``(outcome, s)``.

    A row at zero at a phase's start (``starting``) is decided by how it leaves zero
    (:func:`departure`; its rate counts as zero within ``rate_level``, its rounding, and
    ``g[1]`` is then zeroed in place; -1: never); elsewhere a row already below zero
    exits at once (rounding at a reset).  ``EXIT`` at exactly 0 is such an immediate
    exit; a row that vanishes to third order where a touch is no event is ``NO_EXIT``.
    ``decided``: the law has started this row's phase leaving zero into ``g > 0`` (a
    slide's ``v_rel`` after a reversal or a stick end), which no departure overturns.
    """
    scale, _, b2, b3 = majorant(g, n, h)
    tol_g = 64.0 * EPS * scale
    if g[0] > tol_g:
        return first_exit(g, n, 0.0, h, b2, b3, touch_counts, root_tol, tol_g)
    if not starting and g[0] < -tol_g:
        return EXIT, 0.0  # already past: rounding at a reset
    if starting and n > 1 and abs(g[1]) <= rate_level:
        g[1] = 0.0  # the rate is zero to its rounding: the next orders decide
    sgn, k = departure(g, n, h, tol_g)
    if sgn > 0.0:
        # g = s^k q(s) + rounding: its zeros in (0, h] are q's, and q(0) = g[k] stands
        # clear of q's rounding, so a slow departure (g[k] s^k below tol_g for a while)
        # is not taken for a touch of zero
        q = g[k:]
        scale_q, _, b2q, b3q = majorant(q, n - k, h)
        tol_q = min(64.0 * EPS * scale_q, 0.5 * q[0])
        return first_exit(q, n - k, 0.0, h, b2q, b3q, touch_counts, root_tol, tol_q)
    if decided:
        # the rate is rounding and a higher order turns g back: a slide of rounding
        # length, ended where the law finds |f_req| < eta (never a touch at s = 0,
        # where the law would decide the same slide again)
        return EXIT, decided_end(g, k, h, tol_g, root_tol)
    if sgn < 0.0 or touch_counts:
        return EXIT, 0.0
    return NO_EXIT, h  # vanishes to third order and a touch is no event


@njit(cache=True)
def earliest_exit(T, nt, rows, touch, n_rows, starting, h, root_tol, g, rate_level, mirror,
                  decided=-1):
    """(status, s, index) of the earliest exit of the event rows in [0, h] (index -1: none).

    Each row's polynomial over the step (series ``T`` of ``nt`` terms) is searched by
    :func:`row_exit` only up to the earliest exit found so far; ``rate_level[k]`` is row
    k's rate rounding level at a phase's start (-1: none), ``mirror[k] = c`` where row
    k is ``c`` less row k - 1 (its polynomial mirrored, not formed; 0: formed);
    ``decided`` the row the law has just set leaving zero upwards (-1: none).  Two
    exits within 4 ``root_tol`` are one instant: the row first in order keeps it (the
    loop then decides the others at the new phase's start).
    """
    best = h
    who = -1
    for k in range(n_rows):
        if mirror[k] != 0.0:
            # the same polynomial, mirrored about c / 2
            g[0] = mirror[k] - g[0]
            for j in range(1, nt):
                g[j] = -g[j]
        else:
            row_coefficients(T, T.shape[1], nt, rows[k], g)
        out, s = row_exit(g, nt, best, touch[k], starting, root_tol, rate_level[k],
                          k == decided)
        if out == ROOT_BUDGET or (out == EXIT and s == 0.0):
            return out, s, k
        if out == EXIT and (who < 0 or s < best - 4.0 * root_tol):
            best = s
            who = k
    return EXIT if who >= 0 else NO_EXIT, best, who
