"""The energies of a whole sample interval as forms of its start state, one set per phase.

Under a recorded ground motion the multi-contact loop (:mod:`multi_loop`) steps from
sample to sample, and a phase (each contact stuck or sliding with a sign) recurs over
thousands of intervals of the one length ``h``.  Over such an interval the velocities
are ``v(s) = V(s) y`` with ``V(s) = Sv exp(M s)`` (``y`` the augmented start state), so
the interval's energies are forms of ``y`` that depend on the phase alone:

* the input ``-int_0^h a_g (Mass 1 . v) ds`` with ``a_g = agc (G0 + G1 s)`` on the
  interval: ``-agc (G0 J0 . y + G1 J1 . y)``, ``J0 = int mass . V``, ``J1 = int s mass . V``;
* the damping ``int_0^h v^T C v ds = y^T Qd y``.

:func:`build_forms` sums them from the series of ``V``, ``V_k = Sv (M h)^k / k!``, to the
stopping rule of :func:`flow.taylor_terms` for every start state at once, ``Qd`` by the
``n``-point Gauss-Legendre rule (the integrand is a polynomial of degree ``2 (n - 1)``:
exact).  :func:`interval_energies` then costs two dot products and one quadratic form
where :func:`multi_observe.step_energies` sums products of the step's series (``n^2 N / 2``
products).  A phase is built once it has had :data:`BUILD_AFTER` whole intervals (a
short visit is not worth a build), into a direct-mapped cache of :data:`N_SLOTS` phases
keyed by the phase's code (:func:`phase_slot`, :func:`count_interval`); a phase whose
series needs more than :data:`flow.N_TERMS` terms or cancels by more than
:data:`flow.GROWTH` keeps the step's own integrals.
"""

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

# numpy's error model: no ZeroDivisionError branch after every division (every divisor
# here is non-zero: term counts)

from . import flow as F  # noqa: E402
from . import multi_observe as MO  # noqa: E402
from .multi_contacts import state_layout  # noqa: E402

#: Phases kept at once (direct-mapped by the phase's code).
N_SLOTS = 16
#: Whole intervals a phase must have had before its forms are built (a build costs
#: about as much as twenty intervals' integrals).
BUILD_AFTER = 16
# slot states (meta[:, 1])
SLOT_COUNTING = 0
SLOT_BUILT = 1
SLOT_NEVER = -1  # the series too long or cancelling: the step's own integrals


def _gauss_legendre_table(n_max):
    """X[n, :n], W[n, :n]: the n-point Gauss-Legendre rule on [0, 1]."""
    X = np.zeros((n_max + 1, n_max))
    W = np.zeros((n_max + 1, n_max))
    for n in range(1, n_max + 1):
        x, w = np.polynomial.legendre.leggauss(n)
        X[n, :n] = 0.5 * (x + 1.0)
        W[n, :n] = 0.5 * w
    return X, W


GL_X, GL_W = _gauss_legendre_table(F.N_TERMS)


@njit(cache=True, error_model="numpy")
def new_cache(N):
    """The forms' cache ``(meta, J, Qd, work)``: ``meta[slot] = (code, state, count)``,
    ``J`` (two forms of d), ``Qd`` (d x d) per slot; ``work`` the build's buffers."""
    d = 2 * N + 3
    meta = np.zeros((N_SLOTS, 3), dtype=np.int64)
    meta[:, 0] = -1
    work = (np.zeros((F.N_TERMS, N, d)), np.zeros((N, d)), np.zeros((N, d)))
    return meta, np.zeros((N_SLOTS, 2, d)), np.zeros((N_SLOTS, d, d)), work


@njit(cache=True, error_model="numpy")
def phase_slot(cache, ph):
    """The slot of the phase ``ph`` (its contacts' phases as base-3 digits), reset to be
    counted and built again where another phase held it."""
    code = 0
    for e in range(ph.shape[0]):
        code = 3 * code + (ph[e] + 1)
    meta = cache[0]
    slot = code % meta.shape[0]
    if meta[slot, 0] != code:
        meta[slot, 0] = code
        meta[slot, 1] = SLOT_COUNTING
        meta[slot, 2] = 0
    return slot


@njit(cache=True, error_model="numpy")
def _velocity_series(M, N, h, V):
    """V[k] = Sv (M h)^k / k! until every later term is below TAIL (each at most half the
    one before once 2 |M| h <= k + 1); returns the number of terms, 0 if N_TERMS do not
    suffice or the terms cancel by more than GROWTH (1 + |sum|) in a row."""
    V0, _, _, _, d = state_layout(N)
    norm_m = F.matrix_norm(M, d)
    if norm_m * h > F.STEP_NORM:
        return 0
    for i in range(N):
        for c in range(d):
            V[0, i, c] = 1.0 if c == V0 + i else 0.0
    nt = 0
    for k in range(1, F.N_TERMS):
        f = h / k
        worst = 0.0
        for i in range(N):
            row = 0.0
            for c in range(d):
                acc = 0.0
                for a in range(d):
                    acc += V[k - 1, i, a] * M[a, c]
                V[k, i, c] = acc * f
                row += abs(acc * f)
            worst = max(worst, row)
        if k >= 2 and 2.0 * norm_m * h <= k + 1 and worst <= F.TAIL:
            nt = k + 1
            break
    if nt == 0:
        return 0
    for i in range(N):
        big = 0.0
        row = 0.0
        for c in range(d):
            acc = 0.0
            for k in range(nt):
                acc += V[k, i, c]
                big += abs(V[k, i, c])
            row += abs(acc)
        if big > F.GROWTH * (1.0 + row):
            return 0
    return nt


@njit(cache=True, error_model="numpy")
def _damping_form(V, nt, N, h, C, Qd, Vg, U):
    """Qd = int_0^h V(s)^T C V(s) ds by the nt-point Gauss-Legendre rule."""
    d = Qd.shape[0]
    for a in range(d):
        for b in range(d):
            Qd[a, b] = 0.0
    for g in range(nt):
        x = GL_X[nt, g]
        w = GL_W[nt, g] * h
        for i in range(N):  # V(x h) = sum_k V_k x^k (Horner)
            for c in range(d):
                acc = V[nt - 1, i, c]
                for k in range(nt - 2, -1, -1):
                    acc = acc * x + V[k, i, c]
                Vg[i, c] = acc
        for i in range(N):
            for c in range(d):
                acc = 0.0
                for r in range(N):
                    acc += C[i, r] * Vg[r, c]
                U[i, c] = acc
        for a in range(d):
            for b in range(a, d):
                acc = 0.0
                for i in range(N):
                    acc += Vg[i, a] * U[i, b]
                Qd[a, b] += w * acc
    for a in range(d):  # symmetric
        for b in range(a):
            Qd[a, b] = Qd[b, a]


@njit(cache=True, error_model="numpy")
def build_forms(cache, slot, M, h, sysm):
    """The forms of the phase M over an interval of length h, into ``slot``."""
    meta, J, Qd, work = cache
    V, Vg, U = work
    mass, C = sysm[0], sysm[2]
    N = mass.shape[0]
    meta[slot, 1] = SLOT_NEVER
    nt = _velocity_series(M, N, h, V)
    if nt == 0:
        return
    d = 2 * N + 3
    for c in range(d):  # int_0^h (s/h)^k ds = h / (k + 1), int s (s/h)^k = h^2 / (k + 2)
        j0 = 0.0
        j1 = 0.0
        for k in range(nt):
            mv = 0.0
            for i in range(N):
                mv += mass[i] * V[k, i, c]
            j0 += mv / (k + 1)
            j1 += mv / (k + 2)
        J[slot, 0, c] = j0 * h
        J[slot, 1, c] = j1 * h * h
    if sysm[7][0] != 0.0:
        _damping_form(V, nt, N, h, C, Qd[slot], Vg, U)
    meta[slot, 1] = SLOT_BUILT


@njit(cache=True, error_model="numpy")
def count_interval(cache, slot, M, h, sysm):
    """Count a whole interval of the phase in ``slot`` (still counting), building its forms
    once it has had BUILD_AFTER; the loop reads ``meta[slot, 1]`` itself (a call with the
    cache and the system's tuples costs more than the forms' sums)."""
    meta = cache[0]
    meta[slot, 2] += 1
    if meta[slot, 2] >= BUILD_AFTER:
        build_forms(cache, slot, M, h, sysm)


@njit(cache=True, error_model="numpy")
def interval_energies(J, Qd, slot, damped, agc, y0, obs):
    """Add a whole interval's input and damping energies (start state y0) to obs, from the
    forms of the phase in ``slot``, as :func:`multi_observe.step_energies` does from the
    step's series."""
    d = y0.shape[0]
    F0 = d - 3
    j0 = 0.0
    j1 = 0.0
    for c in range(d):
        j0 += J[slot, 0, c] * y0[c]
        j1 += J[slot, 1, c] * y0[c]
    acc = agc * (y0[F0] * j0 + y0[F0 + 1] * j1)
    obs[MO.OBS_E_IN] -= acc
    obs[MO.OBS_E_GROSS] += abs(acc)
    if damped:
        acc = 0.0
        for a in range(d):  # y^T Qd y over the upper half (Qd symmetric)
            row = 0.5 * Qd[slot, a, a] * y0[a]
            for b in range(a + 1, d):
                row += Qd[slot, a, b] * y0[b]
            acc += y0[a] * row
        obs[MO.OBS_E_DAMP] += 2.0 * acc


@njit(cache=True, error_model="numpy")
def friction_energies(G, f_kin, active, ph, y0, y1, e_fric):
    """Add a step's friction energies ``F_k sigma (g_e . dq)`` of the sliding contacts."""
    N = G.shape[1]
    for e in range(ph.shape[0]):
        if active[e] and ph[e] != 0:
            du = 0.0
            for i in range(N):
                du += G[e, i] * (y1[i] - y0[i])
            e_fric[e] += f_kin[e] * ph[e] * du
