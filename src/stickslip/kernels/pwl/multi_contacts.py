"""The friction contacts of a linear N-DOF system: phase matrices and the law at rest.

A system ``Mass q'' + C q' + K q = -Mass 1 a_g + sum_e g_e f_e`` (``Mass`` diagonal,
``g_e`` row ``e`` of ``G``) with every contact stuck (``g_e . q' = 0``, force
``lambda_e``) or sliding (``f_e = -F_k sigma_e``) is linear in the augmented state
``Y = (q, v, F0, F1, 1)`` (:func:`state_layout`; ``F0, F1`` the forcing's two states,
``a_g = agc Y[F0]``).  :func:`assemble_phase` writes its phase matrix and the stuck
forces as rows of ``Y``: with ``W_S = G_S Mi G_S^T`` (``Mi = Mass^-1``),
``lambda = -W_S^-1 G_S Mi F`` and ``q'' = P F``, ``P = Mi - Mi G_S^T W_S^-1 G_S Mi``,
``F = -K q - C v - Mass 1 a_g + f_sliding``.  The small dense solves are a Cholesky
factorisation (``W_S`` is positive definite for independent rows ``g_e``).

:func:`resolve_at_rest` is the friction law for every contact at rest at one instant:
the accelerations of the at-rest set are ``a = W f + a_free``, and ``|f_e| <= b_e``
with ``a_e = 0`` inside, ``a_e >= 0`` at ``-b_e``, ``a_e <= 0`` at ``+b_e`` are the
optimality conditions of the strictly convex box QP ``min 1/2 f W f + a_free f``:
its unique solution is found exactly by trying the active sets, interior ones first
(in the order of the tests' reference, so that even a degenerate instant resolves
the same way), within a bounded number of candidates; for more than a few contacts
at rest, by a primal active-set method whose result is checked against the law.
"""

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

# numpy's error model: no ZeroDivisionError branch after every division (every divisor
# here is non-zero for valid input: masses, Cholesky pivots, term counts)

from . import flow as F  # noqa: E402

#: At most this many contacts are resolved at one instant.
MAX_AT_REST = 12
#: Candidates (active sets) tried at one instant before giving up (3^8: every set of 8).
MAX_CANDIDATES = 6561
#: Up to this many contacts at rest the active sets are enumerated (the tests'
#: reference's order, which decides a degenerate instant); above, a primal active-set
#: method finds the QP's unique solution and the law's conditions are checked on it,
#: the enumeration (within MAX_CANDIDATES) only where that check fails.  Enumerating 8
#: contacts tries up to 6561 sets, each a Cholesky solve: a 10-storey building with a
#: damper per storey took 60 s on El Centro that way.
MAX_ENUMERATED = 4

# outcomes of resolve_at_rest
LAW_OK = 0
LAW_TOO_MANY = 1  # more than MAX_AT_REST contacts at rest
LAW_NO_SET = 2  # no consistent active set within MAX_CANDIDATES


@njit(cache=True, error_model="numpy")
def state_layout(n):
    """Indices (V0, F0, F1, ONE, d) of the augmented state of n degrees of freedom."""
    return n, 2 * n, 2 * n + 1, 2 * n + 2, 2 * n + 3


@njit(cache=True, error_model="numpy")
def cholesky(A, k):
    """A[:k, :k] = L L^T in place (L in the lower triangle); False if not positive."""
    for j in range(k):
        s = A[j, j]
        for m in range(j):
            s -= A[j, m] * A[j, m]
        if not s > 0.0:
            return False
        d = np.sqrt(s)
        A[j, j] = d
        for i in range(j + 1, k):
            s = A[i, j]
            for m in range(j):
                s -= A[i, m] * A[j, m]
            A[i, j] = s / d
    return True


@njit(cache=True, error_model="numpy")
def cholesky_solve(Lf, k, b):
    """b[:k] = (L L^T)^-1 b[:k] for the factor of :func:`cholesky`."""
    for i in range(k):
        s = b[i]
        for m in range(i):
            s -= Lf[i, m] * b[m]
        b[i] = s / Lf[i, i]
    for i in range(k - 1, -1, -1):
        s = b[i]
        for m in range(i + 1, k):
            s -= Lf[m, i] * b[m]
        b[i] = s / Lf[i, i]


@njit(cache=True, error_model="numpy")
def stuck_list(ph, active, stuck):
    """stuck[:n] = the active contacts with phase 0, in order; returns n."""
    n = 0
    for e in range(ph.shape[0]):
        if active[e] and ph[e] == 0:
            stuck[n] = e
            n += 1
    return n


@njit(cache=True, error_model="numpy")
def _constraint_solve(mass, G, stuck, n_s, Wf, X):
    """X[:n_s] = W_S^-1 G_S Mi (W_S factored into Wf); False if W_S is singular."""
    N = mass.shape[0]
    for a in range(n_s):
        for b in range(n_s):
            acc = 0.0
            for i in range(N):
                acc += G[stuck[a], i] * G[stuck[b], i] / mass[i]
            Wf[a, b] = acc
    if not cholesky(Wf, n_s):
        return False
    col = np.empty(n_s)
    for i in range(N):
        for a in range(n_s):
            col[a] = G[stuck[a], i] / mass[i]
        cholesky_solve(Wf, n_s, col)
        for a in range(n_s):
            X[a, i] = col[a]
    return True


@njit(cache=True, error_model="numpy")
def assemble_phase(sysm, agc, forcing_block, ph, stuck, n_s, M, lam, work):
    """The phase matrix M and the stuck forces' rows ``lam[:n_s]`` of the phase ``ph``.

    ``sysm = (mass, K, C, G, f_kin, f_static, active)``; ``ph[e]`` is 0 (stuck) or
    the sign of the sliding velocity; ``agc`` maps ``Y[F0]`` to ``a_g``;
    ``forcing_block`` the 2 x 2 flow of (F0, F1).  ``work = (Wf, X, P, f_sl)``.
    Returns False if the stuck rows are dependent (``W_S`` singular).
    """
    mass, G, f_kin = sysm[0], sysm[3], sysm[4]
    active = sysm[6]
    Wf, X, P, f_sl = work
    N = mass.shape[0]
    V0, F0, F1, ONE, d = state_layout(N)
    for i in range(N):
        f_sl[i] = 0.0
    for e in range(ph.shape[0]):
        if active[e] and ph[e] != 0:
            for i in range(N):
                f_sl[i] -= G[e, i] * f_kin[e] * ph[e]
    if not _constraint_solve(mass, G, stuck, n_s, Wf, X):
        return False
    for i in range(N):  # P = Mi - Mi G_S^T X
        for j in range(N):
            acc = 0.0
            for a in range(n_s):
                acc += G[stuck[a], i] * X[a, j]
            P[i, j] = ((1.0 if i == j else 0.0) - acc) / mass[i]
    for i in range(d):
        for j in range(d):
            M[i, j] = 0.0
    for i in range(N):
        M[i, V0 + i] = 1.0
    _force_rows(P, N, sysm, agc, -1.0, M, V0)  # q'' = P F
    for a in range(n_s):  # lambda = -X F
        for j in range(d):
            lam[a, j] = 0.0
    _force_rows(X, n_s, sysm, agc, 1.0, lam, 0)
    for i in range(N):
        acc = 0.0
        for k in range(N):
            acc += P[i, k] * f_sl[k]
        M[V0 + i, ONE] = acc
    for a in range(n_s):
        acc = 0.0
        for k in range(N):
            acc += X[a, k] * f_sl[k]
        lam[a, ONE] = -acc
    M[F0, F0] = forcing_block[0, 0]
    M[F0, F1] = forcing_block[0, 1]
    M[F1, F0] = forcing_block[1, 0]
    M[F1, F1] = forcing_block[1, 1]
    return True


@njit(cache=True, error_model="numpy")
def _force_rows(A, n_rows, sysm, agc, sgn, out, r0):
    """out[r0 + r] (q, v, F0 columns) = sgn A[r] (K, C, Mass agc): the rows of -+A F."""
    mass, K, C = sysm[0], sysm[1], sysm[2]
    N = mass.shape[0]
    V0, F0, _, _, _ = state_layout(N)
    for r in range(n_rows):
        am = 0.0
        for k in range(N):
            am += A[r, k] * mass[k]
        for j in range(N):
            ak = 0.0
            ac = 0.0
            for k in range(N):
                ak += A[r, k] * K[k, j]
                ac += A[r, k] * C[k, j]
            out[r0 + r, j] = sgn * ak
            out[r0 + r, V0 + j] = sgn * ac
        out[r0 + r, F0] = sgn * am * agc


@njit(cache=True, error_model="numpy")
def _order(code, k, leaving, digits):
    """Digits of ``code`` (base 3, the first contact most significant: 0, +1, -1) and
    its order: the number of contacts departing, less those just broken loose."""
    c = code
    for i in range(k - 1, -1, -1):
        r = c % 3
        c //= 3
        digits[i] = 0 if r == 0 else (1 if r == 1 else -1)
    o = 0
    for i in range(k):
        if digits[i] != 0:
            o += -1 if leaving[i] else 1
    return o


@njit(cache=True, error_model="numpy")
def _try_set(W, a_free, b, leaving, k, mo, tol, f, a, Ws, rhs, idx):
    """Whether the active set ``mo`` solves the law; f and a are then its solution."""
    n_in = 0
    for i in range(k):
        if mo[i] == 0:
            idx[n_in] = i
            n_in += 1
        else:
            f[i] = -b[i] * mo[i]
    if n_in > 0:
        for p in range(n_in):
            acc = a_free[idx[p]]
            for j in range(k):
                if mo[j] != 0:
                    acc += W[idx[p], j] * f[j]
            rhs[p] = -acc
            for r in range(n_in):
                Ws[p, r] = W[idx[p], idx[r]]
        if not cholesky(Ws, n_in):
            return False
        cholesky_solve(Ws, n_in, rhs)
        for p in range(n_in):
            # inside the bound up to the level at which departing is decided (tol on
            # a), so that no instant falls between sticking and departing
            if abs(rhs[p]) > b[idx[p]] * (1.0 + 1e-12) + tol / W[idx[p], idx[p]]:
                return False
            f[idx[p]] = rhs[p]
    for i in range(k):
        acc = a_free[i]
        for j in range(k):
            acc += W[i, j] * f[j]
        a[i] = acc
    for i in range(k):
        if mo[i] != 0:
            need = -tol if leaving[i] else tol
            if not a[i] * mo[i] > need:
                return False
    for p in range(n_in):
        a[idx[p]] = 0.0
    return True


@njit(cache=True, error_model="numpy")
def _active_set(W, a_free, b, k, f, state, Ws, rhs, idx):
    """The box QP ``min 1/2 f W f + a_free f``, ``|f| <= b``, by a primal active-set
    method from f = 0; ``state[i]`` 0 (free), +1 (held at -b), -1 (held at +b).

    Each iteration either fixes a blocking bound or frees the bound with the most
    negative multiplier; a strictly convex QP ends in finitely many (bounded here by
    ``20 k + 20``).  Returns whether it ended at the optimum.
    """
    for i in range(k):
        f[i] = 0.0
        state[i] = 0
    for _ in range(20 * k + 20):
        n_in = 0
        for i in range(k):
            if state[i] == 0:
                idx[n_in] = i
                n_in += 1
        for p in range(n_in):
            acc = a_free[idx[p]]
            for j in range(k):
                if state[j] != 0:
                    acc += W[idx[p], j] * f[j]
            rhs[p] = -acc
            for r in range(n_in):
                Ws[p, r] = W[idx[p], idx[r]]
        if n_in > 0:
            if not cholesky(Ws, n_in):
                return False
            cholesky_solve(Ws, n_in, rhs)
        alpha = 1.0
        block = -1
        up = False
        for p in range(n_in):  # the longest feasible step towards the subproblem's optimum
            i = idx[p]
            step = rhs[p] - f[i]
            if step > 0.0 and f[i] + step > b[i]:
                al = (b[i] - f[i]) / step
            elif step < 0.0 and f[i] + step < -b[i]:
                al = (-b[i] - f[i]) / step
            else:
                continue
            if al < alpha:
                alpha = al
                block = p
                up = step > 0.0
        for p in range(n_in):
            f[idx[p]] += alpha * (rhs[p] - f[idx[p]])
        if block >= 0:
            i = idx[block]
            state[i] = -1 if up else 1  # held at +b (it departs downwards) or at -b
            f[i] = -b[i] * state[i]
            continue
        worst = -1
        wv = 0.0
        for i in range(k):  # the multipliers of the held bounds: g_i state_i >= 0
            if state[i] != 0:
                g = a_free[i]
                for j in range(k):
                    g += W[i, j] * f[j]
                if g * state[i] < wv:
                    wv = g * state[i]
                    worst = i
        if worst < 0:
            return True
        state[worst] = 0
    return False


@njit(cache=True, error_model="numpy")
def _resolve_by_active_set(W, a_free, b, leaving, k, tol, f, a, modes, Ws, rhs, idx,
                           digits):
    """The law for many contacts at rest: the QP's solution, checked by :func:`_try_set`.

    Tried in turn: the solution with the contacts just broken loose that sit on their
    bound departing (the enumeration's preference), the solution as it is, and the
    solution with every held contact whose acceleration is within the tolerance
    sticking.
    """
    state = np.empty(k, dtype=np.int64)
    if not _active_set(W, a_free, b, k, f, state, Ws, rhs, idx):
        return LAW_NO_SET
    fq = f[:k].copy()
    for attempt in range(3):
        for i in range(k):
            digits[i] = state[i]
            if attempt == 0 and leaving[i] and state[i] == 0 and abs(fq[i]) >= b[i] * (
                    1.0 - 1e-12):
                digits[i] = -1 if fq[i] > 0.0 else 1
            if attempt == 2 and state[i] != 0 and not leaving[i]:
                g = a_free[i]
                for j in range(k):
                    g += W[i, j] * fq[j]
                if abs(g) <= tol:
                    digits[i] = 0
        if _try_set(W, a_free, b, leaving, k, digits, tol, f, a, Ws, rhs, idx):
            for i in range(k):
                modes[i] = digits[i]
            return LAW_OK
    return LAW_NO_SET


@njit(cache=True, error_model="numpy")
def resolve_at_rest(W, a_free, b, leaving, k, f, a, modes):
    """The friction law for k contacts at rest: modes[i] 0 (sticks) or the sign it departs.

    ``a = W f + a_free`` (W positive definite), bounds ``b``; ``leaving[i]`` marks a
    contact just broken loose, tried departing first and allowed to depart with
    ``a_i = 0`` (a kinetic bound equal to the static one: the force it needs is still
    growing).  Up to :data:`MAX_ENUMERATED` contacts the active sets are tried in
    order of the number of contacts departing (less those leaving), each order in
    lexicographic order of (0, +1, -1) per contact; above, the QP's solution by an
    active-set method is checked first.  Returns ``LAW_OK`` (``f``, ``a``, ``modes``
    set), ``LAW_TOO_MANY`` or ``LAW_NO_SET``.
    """
    if k == 0:
        return LAW_OK
    if k > MAX_AT_REST:
        return LAW_TOO_MANY
    scale = 1e-300
    n_leave = 0
    for i in range(k):
        scale = max(scale, abs(a_free[i]))
        for j in range(k):
            scale = max(scale, abs(W[i, j]) * b[j])
        if leaving[i]:
            n_leave += 1
    tol = 1e-11 * scale
    Ws = np.empty((k, k))
    rhs = np.empty(k)
    idx = np.empty(k, dtype=np.int64)
    digits = np.empty(k, dtype=np.int64)
    if k > MAX_ENUMERATED:
        out = _resolve_by_active_set(W, a_free, b, leaving, k, tol, f, a, modes, Ws, rhs,
                                     idx, digits)
        if out == LAW_OK:
            return out
    n_codes = 3 ** k
    tried = 0
    for level in range(-n_leave, k - n_leave + 1):
        for code in range(n_codes):
            if _order(code, k, leaving, digits) != level:
                continue
            tried += 1
            if _try_set(W, a_free, b, leaving, k, digits, tol, f, a, Ws, rhs, idx):
                for i in range(k):
                    modes[i] = digits[i]
                return LAW_OK
            if tried >= MAX_CANDIDATES:
                return LAW_NO_SET
    return LAW_NO_SET


@njit(cache=True, error_model="numpy")
def _at_rest_set(sysm, y, ph, vtol, R, F):
    """R[:k] = the contacts at rest (stuck, or |g_e . v| <= vtol); adds to F.

    F enters as ``-Mass 1 a_g`` and leaves as the free force ``F = -K q - C v -
    Mass 1 a_g + f_moving``, with the kinetic forces of the contacts still moving.
    """
    mass, K, C, G, f_kin = sysm[0], sysm[1], sysm[2], sysm[3], sysm[4]
    active = sysm[6]
    N = mass.shape[0]
    V0 = N
    k = 0
    for e in range(ph.shape[0]):
        if not active[e]:
            continue
        w = 0.0
        for i in range(N):
            w += G[e, i] * y[V0 + i]
        if ph[e] == 0 or abs(w) <= vtol:
            R[k] = e
            k += 1
        else:
            s = 1.0 if w > 0.0 else -1.0
            for i in range(N):
                F[i] -= G[e, i] * f_kin[e] * s
    for i in range(N):
        acc = 0.0
        for j in range(N):
            acc += K[i, j] * y[j] + C[i, j] * y[V0 + j]
        F[i] -= acc
    return k


@njit(cache=True, error_model="numpy")
def resolve_event(sysm, y, ag, vtol, ph, broken, new_ph):
    """The phase after an event: every contact at rest resolved together.

    A contact held to its static bound that the solution moves has broken loose: its
    bound drops to the kinetic one (``broken`` is set) and the set is solved again,
    until nothing changes (at most once per contact).  The contacts at rest keep
    ``g_e . v = 0`` exactly afterwards (the Mi-orthogonal projection of v), those
    still moving their sign.  Returns a ``LAW_*`` outcome.
    """
    mass, G, f_kin, f_static = sysm[0], sysm[3], sysm[4], sysm[5]
    N = mass.shape[0]
    n_c = ph.shape[0]
    R = np.empty(n_c, dtype=np.int64)
    F = np.empty(N)
    for i in range(N):
        F[i] = -mass[i] * ag
    k = _at_rest_set(sysm, y, ph, vtol, R, F)
    for e in range(n_c):
        new_ph[e] = ph[e]
    for e in range(n_c):  # those moving keep their sign (ph[e] = sign of w)
        if sysm[6][e] and ph[e] != 0:
            w = 0.0
            for i in range(N):
                w += G[e, i] * y[N + i]
            new_ph[e] = 1 if w > 0.0 else -1
    if k == 0:
        return LAW_OK
    if k > MAX_AT_REST:
        return LAW_TOO_MANY
    W = np.empty((k, k))
    a_free = np.empty(k)
    b = np.empty(k)
    lv = np.empty(k, dtype=np.bool_)
    f = np.empty(k)
    a = np.empty(k)
    modes = np.zeros(k, dtype=np.int64)
    for p in range(k):
        acc = 0.0
        for i in range(N):
            acc += G[R[p], i] * F[i] / mass[i]
        a_free[p] = acc
        for r in range(k):
            acc = 0.0
            for i in range(N):
                acc += G[R[p], i] * G[R[r], i] / mass[i]
            W[p, r] = acc
    for _ in range(k + 1):
        for p in range(k):
            e = R[p]
            static = ph[e] == 0 and not broken[e]
            b[p] = f_static[e] if static else f_kin[e]
            lv[p] = broken[e]
        out = resolve_at_rest(W, a_free, b, lv, k, f, a, modes)
        if out != LAW_OK:
            return out
        newly = False
        for p in range(k):
            e = R[p]
            if ph[e] == 0 and not broken[e] and modes[p] != 0:
                broken[e] = True
                newly = True
        if not newly:
            break
    for p in range(k):
        new_ph[R[p]] = modes[p]
    _project(mass, G, R, k, y)
    return LAW_OK


@njit(cache=True, error_model="numpy")
def _project(mass, G, R, k, y):
    """v -= Mi G_R^T W_R^-1 G_R v: the contacts R at rest to the last bit."""
    N = mass.shape[0]
    Wf = np.empty((k, k))
    r = np.empty(k)
    for p in range(k):
        acc = 0.0
        for i in range(N):
            acc += G[R[p], i] * y[N + i]
        r[p] = acc
        for s in range(k):
            acc = 0.0
            for i in range(N):
                acc += G[R[p], i] * G[R[s], i] / mass[i]
            Wf[p, s] = acc
    if not cholesky(Wf, k):
        return
    cholesky_solve(Wf, k, r)
    for i in range(N):
        acc = 0.0
        for p in range(k):
            acc += G[R[p], i] * r[p]
        y[N + i] -= acc / mass[i]


@njit(cache=True, error_model="numpy")
def series_state(T, d, n, s, y):
    """y = sum_{j<n} T[j] s^j: :func:`flow.state_at` (the same Horner sums, bit for bit)
    with the components inner, d independent chains instead of d chains in turn."""
    for i in range(d):
        y[i] = T[n - 1, i]
    for j in range(n - 2, -1, -1):
        for i in range(d):
            y[i] = y[i] * s + T[j, i]


@njit(cache=True, error_model="numpy")
def series_terms(M, N, y0, T, norm_m, h_cap):
    """:func:`flow.taylor_terms` of a phase matrix of :func:`assemble_phase`'s shape.

    The same terms and the same stopping rule, with the products done by blocks: the
    q rows of M are ``q' = v`` (a copy), only the v rows are full (their F1 column is
    zero: a_g enters through F0), the forcing's block is 2 x 2 and the constant's row
    zero -- ``N (2 N + 2)`` products per term instead of ``(2 N + 3)^2``.
    """
    V0, F0, F1, ONE, d = state_layout(N)
    ref = 0.0
    for i in range(d):
        T[0, i] = y0[i]
        ref = max(ref, abs(y0[i]))
    hp = 1.0
    for j in range(1, F.N_TERMS):
        inv = 1.0 / j
        nj = 0.0
        for i in range(N):
            T[j, i] = T[j - 1, V0 + i] * inv
            nj = max(nj, abs(T[j, i]))
        for i in range(N):
            acc = M[V0 + i, F0] * T[j - 1, F0] + M[V0 + i, ONE] * T[j - 1, ONE]
            for k in range(2 * N):
                acc += M[V0 + i, k] * T[j - 1, k]
            T[j, V0 + i] = acc * inv
            nj = max(nj, abs(T[j, V0 + i]))
        f0 = (M[F0, F0] * T[j - 1, F0] + M[F0, F1] * T[j - 1, F1]) * inv
        f1 = (M[F1, F0] * T[j - 1, F0] + M[F1, F1] * T[j - 1, F1]) * inv
        T[j, F0] = f0
        T[j, F1] = f1
        T[j, ONE] = 0.0
        nj = max(nj, max(abs(f0), abs(f1)))
        hp *= h_cap
        if j >= 2 and 2.0 * norm_m * h_cap <= j + 1 and nj * hp <= F.TAIL * ref:
            return j + 1
    return F.N_TERMS
