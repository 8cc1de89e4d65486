"""What a run of the N-DOF friction system observes: peaks, energies, samples, rest.

Output quantities are rows of the augmented state of the current phase
(``Q_j = Dq_j . q + Dv_j . v + Da_j . q'' + dg_j a_g``, with ``q''`` the phase's
acceleration rows), so on a step each is the step polynomial of its row and its
extrema over continuous time are the zeros of that polynomial's derivative: they are
walked from zero to zero with :func:`flow.first_exit` (a root walk that cannot skip a
zero) without ending the step, and the quantity is read at each, and at both ends of
every step (the one-sided limits of a transition: each step starts with its phase's
rows).  A step whose majorant stays below the running peak is not walked.

The energies, relative to the ground, are integrated exactly on each step's series:
input ``-int a_g 1^T Mass v``, damping ``int v^T C v`` (products of the series'
polynomials, integrated term by term), friction ``F_k sigma (g_e . q)`` increments,
and the gross ``|input|`` per step (the scale of the balance's rounding).

:func:`rest_for_good` is the certificate that ends a run after the record: with every
contact stuck the motion is a damped free vibration about an equilibrium ``q_inf``,
its energy ``E`` about it cannot grow, and ``|r . Y - r . Y_inf| <= sqrt(2 E kappa_r)``
(``kappa_r`` the row's squared energy norm, precomputed) bounds every later force and
output value: once below the static bounds and the peaks found, nothing changes.
"""

import math

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

# numpy's error model: no ZeroDivisionError branch after every division (every divisor
# here is non-zero for valid input: masses, Cholesky pivots, term counts)

from . import flow as F  # noqa: E402
from .multi_contacts import state_layout  # noqa: E402

#: 1 / (m + 1): the integrals of t^m (no division per step)
INV = 1.0 / np.arange(1.0, 2.0 * F.N_TERMS + 1.0)
# observations (obs)
OBS_E_IN = 0
OBS_E_DAMP = 1
OBS_E_GROSS = 2
OBS_T_REST = 3
OBS_RESTED = 4
OBS_N_EVENTS = 5  # every transition, recorded or not
OBS_N_ZEROS = 6  # extrema walked
OBS_N_STEPS = 7  # steps of the flow
OBS_N_FORMS = 8  # whole sample intervals whose energies came from their phase's forms
N_OBS = 9


@njit(cache=True, error_model="numpy")
def output_rows(outm, M, agc, N, qrows):
    """qrows[j] = the row of Q_j in the phase of M (``outm = (Dq, Dv, Da, dg)``)."""
    Dq, Dv, Da, dg = outm[0], outm[1], outm[2], outm[3]
    V0, F0, _, _, d = state_layout(N)
    for j in range(dg.shape[0]):
        for c in range(d):
            acc = 0.0
            for k in range(N):
                acc += Da[j, k] * M[V0 + k, c]
            qrows[j, c] = acc
        for i in range(N):
            qrows[j, i] += Dq[j, i]
            qrows[j, V0 + i] += Dv[j, i]
        qrows[j, F0] += dg[j] * agc


@njit(cache=True, error_model="numpy")
def _peak(peaks, peak_t, j, value, t):
    if abs(value) > peaks[j]:
        peaks[j] = abs(value)
        peak_t[j] = t


@njit(cache=True, error_model="numpy")
def observe_point(qrows, y, t, peaks, peak_t):
    """The quantities at state y (one instant, the rows' phase)."""
    d = y.shape[0]
    for j in range(peaks.shape[0]):
        acc = 0.0
        for c in range(d):
            acc += qrows[j, c] * y[c]
        _peak(peaks, peak_t, j, acc, t)


@njit(cache=True, error_model="numpy")
def _leave_zero(dq, n, s, tol_g):
    """(sign, s1): dq keeps the sign of its first significant term on (0, s1].

    With ``m`` that term's order, ``|dq(t) - dq_m t^m| <= |dq_0| + sum_{j>m} |dq_j|
    t^j``; s1 (halved from s) keeps that below half of ``|dq_m| t^m``.  Any order,
    where :func:`flow.departure` stops at three.  (0, 0) where no term is significant.
    """
    m = -1
    sp = 1.0
    for j in range(1, n):
        sp *= s
        if abs(dq[j]) * sp > tol_g:
            m = j
            break
    if m < 0:
        return 0.0, 0.0
    sgn = 1.0 if dq[m] > 0.0 else -1.0
    s1 = s
    for _ in range(60):
        lead = abs(dq[m]) * s1 ** m
        rest = abs(dq[0])
        sp = s1 ** m
        for j in range(m + 1, n):
            sp *= s1
            rest += abs(dq[j]) * sp
        if rest <= 0.5 * lead:
            return sgn, s1
        s1 *= 0.5
    return sgn, s1


@njit(cache=True, error_model="numpy")
def _walk_extrema(T, U, row, gq, dq, nt, s, t, j, root_tol, peaks, peak_t):
    """Every zero of Q_j' in (0, s): Q_j read there; returns (ok, zeros walked).

    ``U[m] = |M|^(m+1) |Y0| / (m+1)!`` bounds the terms whose rounding each of the
    series' terms ``T[m+1]`` carries.
    """
    n = nt - 1
    d = T.shape[1]
    for m in range(n):
        dq[m] = (m + 1) * gq[m + 1]
    for m in range(min(3, n)):
        # a leading coefficient within its rounding (Q_j' and Q_j'' vanish at a
        # transition) is zero: how Q_j' leaves zero is decided by the next ones
        lev = 0.0
        for c in range(d):
            lev += abs(row[c]) * (U[m, c] + abs(T[m + 1, c]))
        if abs(dq[m]) <= 64.0 * F.EPS * (m + 1) * lev:
            dq[m] = 0.0
    scale, _, b2, b3 = F.majorant(dq, n, s)
    lev = 0.0  # the rounding of Q_j's terms over the step
    for c in range(d):
        lev += abs(row[c]) * (abs(T[0, c]) + s * (U[0, c] + s * (U[1, c] + s * U[2, c])))
    if scale * s <= 64.0 * F.EPS * lev:
        return True, 0  # Q_j is constant on the step to rounding: its ends hold the peak
    tol_g = 64.0 * F.EPS * scale
    s0 = 0.0
    if abs(dq[0]) <= tol_g:  # Q_j' starts at zero: its sign from how it leaves
        sgn, s0 = _leave_zero(dq, n, s, tol_g)
        if sgn == 0.0:
            return True, 0  # Q_j' vanishes on the step to rounding
    else:
        sgn = 1.0 if dq[0] > 0.0 else -1.0
    if sgn < 0.0:
        for m in range(n):
            dq[m] = -dq[m]
    zeros = 0
    for _ in range(n + 2):  # a polynomial of degree n - 1 has at most n - 1 zeros
        if s0 >= s:
            return True, zeros
        out, z = F.first_exit(dq, n, s0, s, b2, b3, False, root_tol, tol_g)
        if out == F.ROOT_BUDGET:
            return False, zeros
        if out == F.NO_EXIT:
            return True, zeros
        p, _, _ = F.poly_value(gq, nt, z)
        _peak(peaks, peak_t, j, p, t + z)
        zeros += 1
        for m in range(n):
            dq[m] = -dq[m]
        s0 = z
    return True, zeros


@njit(cache=True, error_model="numpy")
def _rounding_terms(M, T, U):
    """U[m] = |M|^(m+1) |T[0]| / (m+1)!, m < 3."""
    d = T.shape[1]
    for m in range(3):
        for i in range(d):
            acc = 0.0
            for k in range(d):
                acc += abs(M[i, k]) * (abs(T[0, k]) if m == 0 else U[m - 1, k])
            U[m, i] = acc / (m + 1)


@njit(cache=True, error_model="numpy")
def _acceleration_terms(M, T, nt, N, A):
    """A[k, i]: the coefficients of q_i'' on the step, ``(k + 1) T[k + 1, v_i]`` (the
    derivative of v's polynomial), the last one ``M[v_i] . T[nt - 1]``."""
    V0 = N
    d = T.shape[1]
    for k in range(nt - 1):
        for i in range(N):
            A[k, i] = (k + 1) * T[k + 1, V0 + i]
    for i in range(N):
        acc = 0.0
        for c in range(d):
            acc += M[V0 + i, c] * T[nt - 1, c]
        A[nt - 1, i] = acc


@njit(cache=True, error_model="numpy")
def _quantity_coefficients(terms, j, T, A, nt, N, agc, gq):
    """gq = the step polynomial of Q_j from its non-zero terms (``terms``: kinds 0 q,
    1 v, 2 q'', 3 a_g; their index, coefficient, and each quantity's first term)."""
    kinds, idx, coef, start = terms
    for k in range(nt):
        gq[k] = 0.0
    for p in range(start[j], start[j + 1]):
        kd = kinds[p]
        c = coef[p]
        if kd == 2:
            i = idx[p]
            for k in range(nt):
                gq[k] += c * A[k, i]
            continue
        col = idx[p] if kd == 0 else (N + idx[p] if kd == 1 else 2 * N)
        if kd == 3:
            c *= agc
        for k in range(nt):
            gq[k] += c * T[k, col]


@njit(cache=True, error_model="numpy")
def _column_majorants(T, A, nt, s, N, cm):
    """cm: sum_k |coefficient_k| s^k of q, v, F0 (columns 0..2N) and of q'' (after).

    Horner with the columns inner: independent chains (the same sums, bit for bit).
    """
    for c in range(3 * N + 1):
        cm[c] = 0.0
    for k in range(nt - 1, -1, -1):
        for c in range(2 * N + 1):
            cm[c] = cm[c] * s + abs(T[k, c])
        for i in range(N):
            cm[2 * N + 1 + i] = cm[2 * N + 1 + i] * s + abs(A[k, i])


@njit(cache=True, error_model="numpy")
def _quantity_bound(terms, j, cm, N, agc):
    """A bound of |Q_j| on the step from its terms' column majorants."""
    kinds, idx, coef, start = terms
    b = 0.0
    for p in range(start[j], start[j + 1]):
        kd = kinds[p]
        if kd == 0:
            b += abs(coef[p]) * cm[idx[p]]
        elif kd == 1:
            b += abs(coef[p]) * cm[N + idx[p]]
        elif kd == 2:
            b += abs(coef[p]) * cm[2 * N + 1 + idx[p]]
        else:
            b += abs(coef[p] * agc) * cm[2 * N]
    return b * (1.0 + 1e-12)


@njit(cache=True, error_model="numpy")
def _monotone(gq, nt, s):
    """Whether |Q'(0)| exceeds a bound of |Q'(t) - Q'(0)| on [0, s] (no zero of Q')."""
    var = 0.0
    sp = 1.0
    for k in range(2, nt):
        sp_k = sp * s
        var += k * abs(gq[k]) * sp_k
        sp = sp_k
    return var * (1.0 + 1e-12) < abs(gq[1])


@njit(cache=True, error_model="numpy")
def observe_step(M, T, nt, s, t, qrows, terms, agc, root_tol, peaks, peak_t, work, walk):
    """Peaks of every quantity over a step [t, t + s] of the series T (phase M).

    ``terms`` the quantities' non-zero terms (:func:`_quantity_coefficients`),
    ``qrows`` their rows (for the rounding levels), ``work = (gq, dq, U, A, cm)``.
    Without ``walk`` only the step's ends are read (monitor rows find the extrema).
    Returns ``(ok, zeros)``: ok False where a root walk ran out of iterations.
    """
    gq, dq, U, A, cm = work
    N = A.shape[1]
    zeros = 0
    have_u = False
    if peaks.shape[0] > 0:
        _acceleration_terms(M, T, nt, N, A)
        _column_majorants(T, A, nt, s, N, cm)
    for j in range(peaks.shape[0]):
        if _quantity_bound(terms, j, cm, N, agc) <= peaks[j]:
            continue  # bounded below the peak on the whole step by its terms' sizes
        _quantity_coefficients(terms, j, T, A, nt, N, agc, gq)
        _peak(peaks, peak_t, j, gq[0], t)
        p, _, _ = F.poly_value(gq, nt, s)
        _peak(peaks, peak_t, j, p, t + s)
        if nt < 3 or not walk:
            continue
        bound, _, _, _ = F.majorant(gq, nt, s)
        if bound <= peaks[j]:
            continue  # no value on the step can exceed the peak
        if _monotone(gq, nt, s):
            continue  # Q_j' keeps its sign: the ends hold the step's extremes
        if not have_u:
            _rounding_terms(M, T, U)
            have_u = True
        ok, z = _walk_extrema(T, U, qrows[j], gq, dq, nt, s, t, j, root_tol, peaks, peak_t)
        zeros += z
        if not ok:
            return False, zeros
    return True, zeros


@njit(cache=True, error_model="numpy")
def step_energies(sysm, agc, T, nt, s, ph, y0, y1, obs, e_fric, conv, ubuf):
    """Add one step's energies (exact on the series T over [0, s]) to obs and e_fric.

    Products of step polynomials integrate term by term: ``int_0^s t^m dt =
    w_m = s^(m+1) / (m+1)``.  ``conv`` is a buffer of 2 N_TERMS weights, ``ubuf`` one
    of N_TERMS x N.
    """
    mass, C, G, f_kin, active = sysm[0], sysm[2], sysm[3], sysm[4], sysm[6]
    N = mass.shape[0]
    V0, F0, _, _, _ = state_layout(N)
    sp = s
    for m in range(2 * nt - 1):  # the weights w_m
        conv[m] = sp * INV[m]
        sp *= s
    # input: -int a_g (Mass v . 1); a_g = agc Y[F0] has two terms under a record
    n_a = 0
    for j in range(nt):
        if T[j, F0] != 0.0:
            n_a = j + 1
    acc = 0.0
    for k in range(nt):
        pk = 0.0
        for i in range(N):
            pk += mass[i] * T[k, V0 + i]
        ak = 0.0
        for j in range(n_a):
            ak += T[j, F0] * conv[j + k]
        acc += pk * ak
    acc *= agc
    obs[OBS_E_IN] -= acc
    obs[OBS_E_GROSS] += abs(acc)
    if sysm[7][0] != 0.0:  # damping int v^T C v (C not zero)
        for k in range(nt):  # u_k = C v_k
            for i in range(N):
                ci = 0.0
                for r in range(N):
                    ci += C[i, r] * T[k, V0 + r]
                ubuf[k, i] = ci
        acc = 0.0
        for j in range(nt):  # v_j . C v_k is symmetric in (j, k)
            dj = 0.0
            for i in range(N):
                dj += T[j, V0 + i] * ubuf[j, i]
            off = 0.0
            for k in range(j + 1, nt):
                vk = 0.0
                for i in range(N):
                    vk += T[j, V0 + i] * ubuf[k, i]
                off += vk * conv[j + k]
            acc += dj * conv[2 * j] + 2.0 * off
        obs[OBS_E_DAMP] += acc
    for e in range(ph.shape[0]):  # friction F_k |w| = F_k sigma w while sliding
        if active[e] and ph[e] != 0:
            du = 0.0
            for i in range(N):
                du += G[e, i] * (y1[i] - y0[i])
            e_fric[e] += f_kin[e] * ph[e] * du


@njit(cache=True, error_model="numpy")
def sample_into(T, nt, t0, s_hi, times, buf, i, M, lam, ph, sysm, stuck, agc, y):
    """Samples at the times in [t0, t0 + s_hi] from the step's series; the next index.

    Columns: q, v, q'', q'' + a_g (N each), then per contact its phase (0 stuck, +-1
    the sliding sign, 0 for no element) and its force (the stuck force, the kinetic
    force -F_k sigma sliding).
    """
    mass, f_kin, active = sysm[0], sysm[4], sysm[6]
    N = mass.shape[0]
    V0, F0, _, _, d = state_layout(N)
    n_c = ph.shape[0]
    n = times.shape[0]
    while i < n and times[i] <= t0 + s_hi:
        F.state_at(T, d, nt, max(times[i] - t0, 0.0), y)
        ag = agc * y[F0]
        for r in range(N):
            acc = 0.0
            for c in range(d):
                acc += M[V0 + r, c] * y[c]
            buf[i, r] = y[r]
            buf[i, N + r] = y[V0 + r]
            buf[i, 2 * N + r] = acc
            buf[i, 3 * N + r] = acc + ag
        a_idx = 0
        for e in range(n_c):
            buf[i, 4 * N + e] = ph[e] if active[e] else 0.0
            force = 0.0
            if active[e] and ph[e] == 0:
                while stuck[a_idx] != e:
                    a_idx += 1
                for c in range(d):
                    force += lam[a_idx, c] * y[c]
            elif active[e]:
                force = -f_kin[e] * ph[e]
            buf[i, 4 * N + n_c + e] = force
        i += 1
    return i


@njit(cache=True, error_model="numpy")
def rest_for_good(sysm, cert, y, lam, stuck, n_s, qrows, peaks, group, q_inf):
    """Whether every later force stays within its static bound and every later output
    quantity below its peak (every contact stuck, the ground at rest).

    ``cert = (Zq, kap_lam, kap_out, on)``: ``q_inf = Zq (G_S q)`` the equilibrium of
    the all-stuck phase, ``kappa`` each stuck force's and each quantity's squared
    energy norm, ``on[0]`` whether the certificate applies (contact 0 active and the
    all-stuck stiffness positive definite).  A quantity may exceed its peak by
    1e-12 of the largest peak of its ``group`` (one held at 0 by a stuck contact
    is at its peak's rounding).
    """
    mass, K, G, f_static, active = sysm[0], sysm[1], sysm[3], sysm[5], sysm[6]
    Zq, kap_lam, kap_out, on = cert[0], cert[1], cert[2], cert[3]
    if on[0] == 0.0:
        return False
    n_act = 0
    for e in range(active.shape[0]):
        if active[e]:
            n_act += 1
    if n_s != n_act:
        return False
    N = mass.shape[0]
    V0, _, _, ONE, d = state_layout(N)
    for i in range(N):
        acc = 0.0
        for a in range(n_s):
            ga = 0.0
            for k in range(N):
                ga += G[stuck[a], k] * y[k]
            acc += Zq[i, a] * ga
        q_inf[i] = acc
    E = 0.0
    for i in range(N):
        E += 0.5 * mass[i] * y[V0 + i] * y[V0 + i]
        ki = 0.0
        for k in range(N):
            ki += K[i, k] * (y[k] - q_inf[k])
        E += 0.5 * (y[i] - q_inf[i]) * ki
    E = max(E, 0.0)
    for a in range(n_s):
        li = lam[a, ONE]
        for k in range(N):
            li += lam[a, k] * q_inf[k]
        if abs(li) + math.sqrt(2.0 * E * kap_lam[a]) > f_static[stuck[a]]:
            return False
    for j in range(peaks.shape[0]):
        qi = qrows[j, ONE]
        for k in range(N):
            qi += qrows[j, k] * q_inf[k]
        slack = 0.0
        for m in range(peaks.shape[0]):
            if group[m] == group[j]:
                slack = max(slack, 1e-12 * peaks[m])
        if abs(qi) + math.sqrt(2.0 * E * kap_out[j]) > peaks[j] * (1.0 + 1e-12) + slack:
            return False
    return True
