"""Slow, independent references for a shear building, fixed or on a friction base (tests only).

The building (SI units).  ``n`` storeys, ``masses[i]`` and ``stiffnesses[i]`` storey ``i``'s
(``i = 0`` the first storey above the base); floor ``i`` carries ``masses[i]`` and storey ``i``
is the spring between floor ``i`` and floor ``i - 1`` (floor ``-1`` the base).  The base slab
(mass ``m_b``; ``base_mass=None``: as heavy as the first floor) rides on a friction slider
carrying the whole weight ``M_tot g`` (``M_tot = m_b + sum(masses)``), beside an optional
restoring spring ``k_b = M_tot omega_b^2`` (``omega_b = 2 pi / base_period``) and a dashpot
``c_b = 2 base_zeta M_tot omega_b``.  Coordinates are relative to the ground:
``q = (u_b, x_0, ..., x_{n-1})``, the drift of storey ``i`` is ``d_i = x_i - x_{i-1}``
(``x_{-1} = u_b``), the displacements relative to the base are ``y = T q`` with
``T = [-1 | I]``.  With the ground acceleration ``a_g``::

    M q'' + C q' + K q = -M 1 a_g + sum_e g_e f_e,
    K = T^T K_s T + k_b e_0 e_0^T,   C = T^T C_s T + c_b e_0 e_0^T,

``K_s`` the fixed-base shear stiffness (tridiagonal), ``C_s = M_s Phi diag(2 zeta_r omega_r)
Phi^T M_s`` the fixed-base modal damping (``K_s phi = omega^2 M_s phi``, ``Phi^T M_s Phi =
I``; one ratio or one per mode), the same in every phase.  A friction element ``e`` acts
along ``g_e`` (the base: ``e_0``; a damper in storey ``j``: ``e_{j+1} - e_j``, the storey's
drift), its relative velocity is ``w_e = g_e . q'`` and ``f_e`` its force (on the upper side).

Modified Coulomb law, per element (kinetic force ``F_k``, static ``F_s >= F_k``; the base
``F = mu M_tot g``, a damper its ``slip_force`` and ``static_slip_force``): sliding,
``f_e = -F_k sgn w_e``; stuck, ``w_e = 0`` and ``f_e = lambda_e``, the force that keeps it so
(solved with every other stuck element held), while ``|lambda_e| <= F_s``; at the end of a
slide (``w_e = 0``) sticking starts iff ``|lambda_e| <= F_k``, else it slides on with
``sgn w_e = -sgn lambda_e``.  An element with ``F_k = F_s = 0`` is no element at all.

Several elements at one instant.  At every event, every element at rest (``|w_e|`` within
rounding of 0: one just arrived, one just broken loose, those stuck) is resolved together:
the relative accelerations of the at-rest set ``R`` are affine in their forces,
``a_R = W f_R + a_free`` with ``W = G_R M^-1 G_R^T`` positive definite, and the law asks for
``|f_e| <= b_e`` with ``a_e = 0`` inside the bound, ``a_e >= 0`` at ``f_e = -b_e`` and
``a_e <= 0`` at ``+b_e``: the optimality conditions of the strictly convex box QP
``min 1/2 f^T W f + a_free^T f``, whose solution is unique.  The bound ``b_e`` is ``F_s`` for
an element that was stuck and stays within it, ``F_k`` for one arriving from a slide or
just broken loose.  The solution is found exactly by enumerating the ``3^|R|`` active sets
(interior first).  An element inside its bound sticks; one at its bound departs with
``sgn w_e = sgn a_e``.  An element held to ``F_s`` that the solution moves has broken
loose: its force drops to ``F_k``, so the set is solved again with that bound (which may
break another), until nothing changes.  One just broken loose whose force sits exactly on
its bound (``F_k = F_s``) departs: the force it needs is still growing.  The slide-end
event of an element departing from rest is ``sgn(a_e) w_e / (t - t_0)`` (limit ``|a_e|``
at ``t_0``), so the zero it starts from is never taken for its end.

Integration.  ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-12, atol 1e-13 of the state's
scale) phase by phase, restarted at every sample of a record (the ground acceleration is
linear between samples, returns linearly to zero over one step after the last and is zero
afterwards), with terminal event functions for every transition: ``sigma_e w_e`` of each
sliding element, ``F_s -+ lambda_e`` of each stuck one.  solve_ivp reads their signs at
its step ends only, so two zeros within one step would be missed: each step's dense output
is also scanned (:func:`_hidden_exit`: Chebyshev-Lobatto values and a lower bound, the
extrema where the bound reaches below zero), and the first zero found ends the segment
there.  A stuck phase integrates the
whole state with the constrained accelerations (``P = M^-1 - M^-1 G_S^T W_S^-1 G_S M^-1``):
Runge-Kutta keeps the linear invariants ``G_S q' = 0`` to rounding.  After the record the
run stops once every element sticks for good: the motion is then a damped free vibration
about an equilibrium, its energy ``E`` about it cannot grow, and ``|lambda_e - lambda_e,inf|
<= sqrt(2 E) ||L_e||_E`` (the energy norm) bounds every later force; the same bound on each
peak quantity keeps every later value below the peaks already found.

Peaks over continuous time.  Each solver step's dense output (a polynomial of degree 7)
is interpolated exactly at 13 Chebyshev-Lobatto points per step (17 under a harmonic
ground, whose acceleration is not a polynomial), the derivative's roots in
the step found (``numpy.polynomial.chebyshev.chebroots``), and the quantity evaluated there
and at both ends of every phase (both one-sided limits at a transition, each with its
own phase's forces); steps whose Chebyshev bound ``sum |c_k|`` is below the running peak
are skipped.

Energy (J).  ``q'^T`` times the equation of motion::

    d/dt (1/2 q'^T M q' + 1/2 q^T K q) = -a_g 1^T M q' - q'^T C q' - sum_e (-f_e w_e),

input ``E_in = -int a_g 1^T M q' dt`` (relative), damping ``int q'^T C q' dt``, friction per
element ``int F_k |w_e| dt`` (zero while stuck): ``E_in = E_kin + E_strain + E_damp + sum
E_f``, integrated as part of the state.

The fixed-base building (``fixed_base_response``) is solved mode by mode in closed form,
the Nigam-Jennings recurrence of each damped modal oscillator under a load linear in time
over each sample interval (no integrator); ``two_mass_harmonic`` is Naeim and Kelly's
linear two-mass isolated building under harmonic ground motion, the steady state from its
complex frequency response (Cramer's rule on the 2 x 2 system).

Nothing here imports the package: a ground motion is any object with ``acceleration`` and
``dt`` (a :class:`stickslip.Record` read as input data), a pair ``(acc, dt)``, or a
:class:`HarmonicGround`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.polynomial import chebyshev as C
from scipy.integrate import solve_ivp
from scipy.linalg import eigh, null_space

G = 9.80665
RTOL = 1e-12
MAX_ACTIVE = 8  # at most this many elements resolved at one instant (3^8 active sets)


# --------------------------------------------------------------------------- the ground
class HarmonicGround:
    """Ground displacement ``amplitude sin(Omega t + phase)`` (m, rad/s), for ``t_end`` s."""

    def __init__(self, amplitude, Omega, phase=0.0, t_end=None):
        self.amplitude, self.Omega, self.phase = float(amplitude), float(Omega), float(phase)
        self.t_end = t_end

    def acc(self, t):
        """Ground acceleration (m/s^2) at ``t`` (scalar or array)."""
        return -self.amplitude * self.Omega ** 2 * np.sin(self.Omega * t + self.phase)

    def jerk(self, t):
        return -self.amplitude * self.Omega ** 3 * np.cos(self.Omega * t + self.phase)


class PiecewiseLinearGround:
    """Samples ``acc`` (m/s^2) at ``k dt``, linear between, a zero sample appended, 0 after."""

    def __init__(self, acc, dt):
        self.a = np.concatenate((np.asarray(acc, float), [0.0]))
        self.dt = float(dt)
        self.n_int = self.a.size - 1
        self.t_record = self.n_int * self.dt

    def piece(self, k):
        """``(t0, a0, slope)`` of interval ``k`` (zeros after the record)."""
        if k >= self.n_int:
            return k * self.dt, 0.0, 0.0
        return k * self.dt, self.a[k], (self.a[k + 1] - self.a[k]) / self.dt

    def acc(self, t):
        t = np.asarray(t, float)
        return np.interp(t, self.dt * np.arange(self.a.size), self.a, right=0.0)


def as_ground(ground):
    """A :class:`PiecewiseLinearGround` or :class:`HarmonicGround` from what was given."""
    if isinstance(ground, (HarmonicGround, PiecewiseLinearGround)):
        return ground
    if hasattr(ground, "acceleration") and hasattr(ground, "dt"):
        return PiecewiseLinearGround(ground.acceleration, ground.dt)
    acc, dt = ground
    return PiecewiseLinearGround(acc, dt)


# ------------------------------------------------------------------ the fixed-base frame
def shear_stiffness(stiffnesses):
    """The fixed-base shear-building stiffness matrix (n x n) of storey stiffnesses."""
    k = np.asarray(stiffnesses, float)
    n = k.size
    K = np.zeros((n, n))
    for i in range(n):
        K[i, i] += k[i]
        if i + 1 < n:
            K[i, i] += k[i + 1]
            K[i, i + 1] = K[i + 1, i] = -k[i + 1]
    return K


def fixed_base_modes(masses, stiffnesses, damping):
    """Fixed-base modes: ``(omega, Phi, zeta, gamma, C_s)``.

    ``Phi`` mass-normalised columns (first component of each positive), ``gamma = Phi^T M 1``
    the participation factors, ``C_s = M Phi diag(2 zeta omega) Phi^T M``.

    Raises
    ------
    ValueError
        A non-positive mass or stiffness, mismatched lengths, a damping ratio outside [0, 1).
    """
    m = np.asarray(masses, float)
    k = np.asarray(stiffnesses, float)
    if m.ndim != 1 or m.shape != k.shape or m.size < 1:
        raise ValueError("masses and stiffnesses must be lists of one length >= 1")
    if np.any(m <= 0) or np.any(k <= 0) or not np.all(np.isfinite(m * k)):
        raise ValueError("masses and stiffnesses must be positive")
    z = np.broadcast_to(np.asarray(damping, float), m.shape).copy()
    if np.any(z < 0) or np.any(z >= 1):
        raise ValueError("damping ratios must be in [0, 1)")
    M = np.diag(m)
    w2, Phi = eigh(shear_stiffness(k), M)
    Phi = Phi * np.sign(Phi[0])  # mass-normalised by eigh; sign fixed
    om = np.sqrt(w2)
    gamma = Phi.T @ m
    Cs = M @ Phi @ np.diag(2 * z * om) @ Phi.T @ M
    return om, Phi, z, gamma, Cs


def nigam_jennings_matrices(omega, zeta, h):
    """Nigam and Jennings' (1969) recurrence of ``q'' + 2 zeta omega q' + omega^2 q = p(t)``.

    With ``p`` linear over ``[t_k, t_k + h]``: ``(q, q')_{k+1} = A (q, q')_k + B (p_k, p_{k+1})``.
    Returns ``A`` (..., 2, 2) and ``B`` (..., 2, 2) for arrays ``omega``, ``zeta``.
    """
    w = np.asarray(omega, float)
    z = np.asarray(zeta, float)
    wd = w * np.sqrt(1 - z * z)
    e = np.exp(-z * w * h)
    s, c = np.sin(wd * h), np.cos(wd * h)
    r = z / np.sqrt(1 - z * z)
    A = np.empty(w.shape + (2, 2))
    A[..., 0, 0] = e * (r * s + c)
    A[..., 0, 1] = e * s / wd
    A[..., 1, 0] = -w / np.sqrt(1 - z * z) * e * s
    A[..., 1, 1] = e * (c - r * s)
    # the load terms (Chopra's Table 5.2.1 with k = omega^2, unit mass)
    k = w * w
    sq = np.sqrt(1 - z * z)
    B = np.empty_like(A)
    B[..., 0, 0] = (2 * z / (w * h) + e * (((1 - 2 * z * z) / (wd * h) - z / sq) * s
                                           - (1 + 2 * z / (w * h)) * c)) / k
    B[..., 0, 1] = (1 - 2 * z / (w * h) + e * ((2 * z * z - 1) / (wd * h) * s
                                               + 2 * z / (w * h) * c)) / k
    B[..., 1, 0] = (-1 / h + e * ((w / sq + z / (h * sq)) * s + c / h)) / k
    B[..., 1, 1] = (1 - e * (z / sq * s + c)) / (k * h)
    return A, B


def _modal_pieces(omega, zeta, q0, v0, p0, p1):
    """Closed form of each piece: ``q(s) = a0 + a1 s + e^{-zeta omega s}(c cos wd s + d sin wd s)``.

    ``p(s) = p0 + p1 s``; arrays broadcast (intervals x modes).  Returns (a0, a1, c, d, wd).
    """
    a1 = p1 / omega ** 2
    a0 = (p0 - 2 * zeta * omega * a1) / omega ** 2
    wd = omega * np.sqrt(1 - zeta ** 2)
    c = q0 - a0
    d = (v0 - a1 + zeta * omega * c) / wd
    return a0, a1, c, d, wd


def _modal_eval(pieces, omega, zeta, s):
    """``(q, q', q'')`` of the pieces at local times ``s`` (broadcast against the pieces)."""
    a0, a1, c, d, wd = pieces
    e = np.exp(-zeta * omega * s)
    co, si = np.cos(wd * s), np.sin(wd * s)
    h = e * (c * co + d * si)
    hp = e * ((d * wd - zeta * omega * c) * co - (c * wd + zeta * omega * d) * si)
    q = a0 + a1 * s + h
    v = a1 + hp
    # q'' = p - 2 zeta omega q' - omega^2 q  (the equation itself)
    return q, v, h, hp


# ------------------------------------------------- continuous-time maxima (Chebyshev)
def _lobatto(deg):
    """Chebyshev-Lobatto points on [-1, 1] and the matrix taking values to coefficients."""
    j = np.arange(deg + 1)
    x = np.cos(np.pi * j / deg)
    T = np.cos(np.pi * np.outer(j, j) / deg) * 2.0 / deg
    T[:, 0] *= 0.5
    T[:, -1] *= 0.5
    T[0] *= 0.5
    T[-1] *= 0.5
    return x, T


def cell_maxima(values_fn, ta, tb, deg, peak=None):
    """Max ``|g_i(t)|`` over the cells ``[ta_k, tb_k]`` of vector functions ``g`` (m rows).

    ``values_fn(tt, cells)`` takes times ``tt`` of shape (len(cells), p), row ``j`` in cell
    ``cells[j]``, and returns (m, len(cells), p).  Each row on each cell is interpolated at
    ``deg + 1`` Chebyshev-Lobatto points; where its bound ``sum |c_k|`` exceeds the running
    peak, the derivative's roots in the cell (``chebroots``, the real ones within
    ``[-1, 1]``) are taken and ``g`` evaluated there.  Returns ``(peak (m,), worst relative
    tail)``: the tail is the last two coefficients over the largest, a convergence check.
    """
    ta = np.asarray(ta, float)
    tb = np.asarray(tb, float)
    x, T = _lobatto(deg)
    mid, half = 0.5 * (ta + tb), 0.5 * (tb - ta)
    tt = mid[:, None] + half[:, None] * x[None, :]
    V = values_fn(tt, np.arange(ta.size))  # (m, cells, deg + 1)
    m = V.shape[0]
    coef = V @ T.T
    scale = np.max(np.abs(coef), axis=2)
    tails = (np.abs(coef[..., -1]) + np.abs(coef[..., -2]))
    big = scale > 1e-12 * (np.max(scale) + 1e-300)
    tail = float(np.max(np.where(big, tails / np.where(big, scale, 1.0), 0.0)))
    best = np.max(np.abs(V).reshape(m, -1), axis=1)
    if peak is not None:
        best = np.maximum(best, peak)
    bound = np.sum(np.abs(coef), axis=2)
    for i in range(m):
        for kcell in np.nonzero(bound[i] > best[i] * (1 + 1e-15))[0]:
            r = C.chebroots(C.chebder(coef[i, kcell]))
            r = r[(np.abs(r.imag) < 1e-7) & (np.abs(r.real) <= 1.0)].real
            if r.size == 0:
                continue
            ts = mid[kcell] + half[kcell] * r
            g = values_fn(ts[None, :], np.array([kcell]))[i, 0]
            best[i] = max(best[i], float(np.max(np.abs(g))))
    return best, tail


# ------------------------------------------------------------ the fixed-base response
def fixed_base_response(masses, stiffnesses, damping, ground, dt_out=None, *,
                        max_post_time=600.0):
    """Exact response of the fixed-base shear building to a piecewise-linear ground motion.

    Each mode ``q_r'' + 2 zeta_r omega_r q_r' + omega_r^2 q_r = -gamma_r a_g`` advances by the
    Nigam-Jennings recurrence from sample to sample (exact for a load linear in time); the
    response is ``y = Phi q``.  After the record (the ground at rest) it goes on until no
    later value can exceed a peak: each modal contribution is then
    ``e^{-zeta omega s}(c cos + d sin)``, whose amplitude ``sqrt(c^2 + d^2)`` never grows, so
    the sum of those amplitudes bounds every later value.

    Peaks are over continuous time: on each sample interval (split in ``m`` equal cells
    with ``omega_max h / m <= 2``) every quantity is the closed form of each mode, sampled
    at 17 Chebyshev-Lobatto points (the interpolant is exact to rounding at that length);
    the extrema are the roots of its derivative (:func:`cell_maxima`), evaluated on the
    closed form.

    Parameters
    ----------
    masses, stiffnesses : sequence of float
        Floor masses (kg) and storey stiffnesses (N/m), storey 0 the lowest.
    damping : float or sequence of float
        Modal damping ratio(s) in [0, 1) (> 0 for the post-record stop).
    ground : Record, (acc, dt) or PiecewiseLinearGround
        Ground acceleration samples (m/s^2).
    dt_out : float, optional
        Step of the returned time histories (s).

    Returns
    -------
    dict
        ``peak_drift`` (n,), ``peak_floor_acceleration`` (n + 1: index 0 the base, i.e. the
        ground, index ``i + 1`` floor ``i``; absolute), ``peak_base_shear`` (N, max
        ``|sum m_i a_i|``), ``t_end`` (s, where it stopped), ``tail`` (interpolation check),
        ``omega``, ``Phi``; with ``dt_out``: ``time``, ``drift`` (n, T), ``floor_acceleration``
        (n + 1, T), ``base_shear`` (T,).

    Raises
    ------
    ValueError
        Bad building parameters (:func:`fixed_base_modes`).
    RuntimeError
        Still above its peaks ``max_post_time`` s after the record.
    """
    gr = as_ground(ground)
    om, Phi, z, gamma, _ = fixed_base_modes(masses, stiffnesses, damping)
    m = np.asarray(masses, float)
    n = m.size
    h = gr.dt
    A, B = nigam_jennings_matrices(om, z, h)
    D = np.eye(n) - np.eye(n, k=-1)  # drifts d = D y
    # every output row as a modal combination of (q, q'): drifts use q; absolute floor
    # accelerations -Phi (2 zeta omega q' + omega^2 q) (sum_r phi_r gamma_r = 1 cancels a_g)
    Pd = D @ Phi  # (n, modes)
    Pa = -Phi  # times (2 zeta omega q' + omega^2 q)
    Pv = m @ Pa  # base shear row

    def blocks(pieces, s, a_loc):
        q, v, h_, hp = _modal_eval(pieces, om, z, s)
        acc_modal = 2 * z * om * v + om ** 2 * q
        drift = np.einsum("ir,...r->i...", Pd, q)
        fa = np.einsum("ir,...r->i...", Pa, acc_modal)
        shear = np.einsum("r,...r->...", Pv, acc_modal)[None]
        ground_row = a_loc[None]
        return np.concatenate((drift, ground_row, fa, shear), axis=0)

    x = np.zeros((gr.n_int + 1, n))
    v = np.zeros((gr.n_int + 1, n))
    a = gr.a
    for k in range(gr.n_int):  # the recurrence (2 x 2 per mode)
        pk, pk1 = -gamma * a[k], -gamma * a[k + 1]
        x[k + 1] = A[:, 0, 0] * x[k] + A[:, 0, 1] * v[k] + B[:, 0, 0] * pk + B[:, 0, 1] * pk1
        v[k + 1] = A[:, 1, 0] * x[k] + A[:, 1, 1] * v[k] + B[:, 1, 0] * pk + B[:, 1, 1] * pk1
    deg = 16
    nsub = max(1, int(math.ceil(om[-1] * h / 2.0)))

    def cells(k0, qk, vk, a0s, a1s, t0s):
        """Maxima over intervals starting at times t0s with modal states qk, vk."""
        p0 = -gamma[None] * a0s[:, None]
        p1 = -gamma[None] * a1s[:, None]
        pieces = np.broadcast_arrays(*_modal_pieces(om[None], z[None], qk, vk, p0, p1))
        best = None
        tail = 0.0
        for j in range(nsub):
            lo, hi = j * h / nsub, (j + 1) * h / nsub
            ta = t0s + lo
            tb = t0s + hi

            def fn(tt, cl, t0s=t0s):
                s = tt - t0s[cl][:, None]
                pc = tuple(pp[cl][:, None, :] for pp in pieces)
                a_loc = a0s[cl][:, None] + a1s[cl][:, None] * s
                return blocks(pc, s[..., None], a_loc)

            best, tl = cell_maxima(fn, ta, tb, deg, peak=best)
            tail = max(tail, tl)
        return best, tail, pieces

    ks = np.arange(gr.n_int)
    a0s = a[:-1]
    a1s = (a[1:] - a[:-1]) / h
    best, tail, _ = cells(ks, x[:-1], v[:-1], a0s, a1s, ks * h)
    # after the record: free vibration, one interval at a time until the bound holds
    qk, vk = x[-1], v[-1]
    t = gr.n_int * h
    t_stop = t
    zero = np.zeros(1)
    while True:
        p = _modal_pieces(om, z, qk, vk, 0.0, 0.0)
        c, d = p[2], p[3]
        amp_q = np.hypot(c, d)
        # q' and 2 zeta omega q' + omega^2 q of a free mode have the amplitude omega |(c, d)|
        amp_acc = om * om * amp_q * (1 + 2 * z)  # |2 zeta omega q'| + |omega^2 q|
        bound = np.concatenate((np.abs(Pd) @ amp_q, [0.0], np.abs(Pa) @ amp_acc,
                                [np.abs(Pv) @ amp_acc]))
        if np.all(bound <= best):
            t_stop = t
            break
        if t > gr.n_int * h + max_post_time:
            raise RuntimeError("fixed_base_response: still ringing after max_post_time")
        b2, tl, _ = cells(None, qk[None], vk[None], zero, zero, np.array([t]))
        best = np.maximum(best, b2)
        tail = max(tail, tl)
        qn = A[:, 0, 0] * qk + A[:, 0, 1] * vk
        vk = A[:, 1, 0] * qk + A[:, 1, 1] * vk
        qk = qn
        t += h
    out = {"peak_drift": best[:n], "peak_floor_acceleration": best[n:2 * n + 1],
           "peak_base_shear": float(best[-1]), "t_end": t_stop, "tail": tail,
           "omega": om, "Phi": Phi, "modal_end_state": (x[-1], v[-1])}
    if dt_out is not None:
        tt = dt_out * np.arange(int(math.floor(gr.n_int * h / dt_out + 1e-9)) + 1)
        k = np.minimum((tt / h).astype(int), gr.n_int - 1)
        s = tt - k * h
        pieces = _modal_pieces(om[None], z[None], x[k], v[k], -gamma[None] * a0s[k][:, None],
                               -gamma[None] * a1s[k][:, None])
        vals = blocks(pieces, s[:, None], a0s[k] + a1s[k] * s)
        out.update(time=tt, drift=vals[:n], floor_acceleration=vals[n:2 * n + 1],
                   base_shear=vals[-1])
    return out


# ------------------------------------------------------------- Naeim-Kelly two-mass
def two_mass_harmonic(m_s, k_s, zeta_s, m_b, k_b, zeta_b, Omega, amplitude):
    """Steady state of Naeim and Kelly's linear two-mass isolated building, harmonic ground.

    Structure ``m_s`` on ``k_s``, ``c_s = 2 zeta_s m_s omega_s`` (``omega_s^2 = k_s / m_s``)
    above a base slab ``m_b`` on an isolator ``k_b``, ``c_b = 2 zeta_b M omega_b``
    (``M = m_s + m_b``, ``omega_b^2 = k_b / M``); ground displacement
    ``amplitude sin(Omega t)``.  With ``u_b`` the base displacement relative to the ground
    and ``v_s`` the structure's drift::

        M u_b'' + m_s v_s'' + c_b u_b' + k_b u_b = -M a_g,
        m_s u_b'' + m_s v_s'' + c_s v_s' + k_s v_s = -m_s a_g,   a_g = -amplitude Omega^2 sin.

    For ``a_g = Re(A e^{i Omega t})`` (``A = i amplitude Omega^2``) the complex amplitudes
    solve ``H (U_b, V_s) = -(M, m_s) A``, by Cramer's rule.

    Returns
    -------
    dict
        ``U_b``, ``V_s`` (complex), ``base_amplitude``, ``drift_amplitude`` (m), and
        ``state(t)``: ``(u_b, u_b', v_s, v_s')`` of the steady state at ``t``.

    Raises
    ------
    ValueError
        A non-positive mass or stiffness, a negative damping ratio.
    """
    if min(m_s, k_s, m_b, k_b) <= 0 or min(zeta_s, zeta_b) < 0:
        raise ValueError("masses and stiffnesses must be > 0, damping ratios >= 0")
    M = m_s + m_b
    c_s = 2 * zeta_s * math.sqrt(k_s * m_s)
    c_b = 2 * zeta_b * math.sqrt(k_b * M)
    W = Omega
    h11 = -W * W * M + 1j * W * c_b + k_b
    h12 = -W * W * m_s
    h22 = -W * W * m_s + 1j * W * c_s + k_s
    A = 1j * amplitude * W * W
    r1, r2 = -M * A, -m_s * A
    det = h11 * h22 - h12 * h12
    Ub = (r1 * h22 - h12 * r2) / det
    Vs = (h11 * r2 - h12 * r1) / det

    def state(t):
        e = np.exp(1j * W * np.asarray(t, float))
        return (np.real(Ub * e), np.real(1j * W * Ub * e), np.real(Vs * e),
                np.real(1j * W * Vs * e))

    return {"U_b": Ub, "V_s": Vs, "base_amplitude": abs(Ub), "drift_amplitude": abs(Vs),
            "state": state}


# ------------------------------------------------------------- the sliding building
class _Building:
    """Matrices of the building on its friction base, in the coordinates ``q``."""

    def __init__(self, masses, stiffnesses, damping, base_mass, base_period, mu, mu_static,
                 base_zeta, dampers):
        om, Phi, z, _, Cs = fixed_base_modes(masses, stiffnesses, damping)
        m = np.asarray(masses, float)
        n = m.size
        self.n, self.N = n, n + 1
        mb = m[0] if base_mass is None else float(base_mass)
        if mb <= 0:
            raise ValueError("base_mass must be > 0")
        self.mass = np.concatenate(([mb], m))
        self.M_tot = float(self.mass.sum())
        if base_period is None:
            if base_zeta != 0:
                raise ValueError("base_zeta needs a base_period")
            kb = cb = 0.0
        else:
            wb = 2 * math.pi / base_period
            kb = self.M_tot * wb * wb
            cb = 2 * base_zeta * self.M_tot * wb
        T = np.hstack((-np.ones((n, 1)), np.eye(n)))
        Ks = shear_stiffness(stiffnesses)
        self.K = T.T @ Ks @ T
        self.K[0, 0] += kb
        self.C = T.T @ Cs @ T
        self.C[0, 0] += cb
        self.Minv = 1.0 / self.mass
        mu_s = mu if mu_static is None else mu_static
        if mu < 0 or mu_s < mu:
            raise ValueError("need 0 <= mu <= mu_static")
        # friction elements: (direction g, F_kinetic, F_static); the base first
        elems = [(np.eye(self.N)[0], mu * self.M_tot * G, mu_s * self.M_tot * G)]
        for storey, fk, fs in dampers:
            if not 0 <= storey < n or fk < 0 or fs < fk:
                raise ValueError("damper: storey in [0, n), 0 <= slip_force <= static")
            g = np.zeros(self.N)
            g[storey + 1], g[storey] = 1.0, -1.0
            elems.append((g, float(fk), float(fs)))
        self.elements = elems
        self.active = [i for i, e in enumerate(elems) if e[2] > 0]  # F = 0: no element
        self.Gall = np.array([e[0] for e in elems])
        self.omega_fixed = om
        # output rows: u_b, drifts, absolute accelerations (N), base shear
        D = np.zeros((n, self.N))
        for j in range(n):
            D[j, j + 1], D[j, j] = 1.0, -1.0
        self.D = D


class _Phase:
    """One phase: for each element ``'stick'``, ``'slide'`` (with sign) or ``'free'``."""

    def __init__(self, b, stuck, sig, t0, from_rest):
        self.stuck = list(stuck)  # element indices
        self.sig = dict(sig)  # sliding element -> sign of w
        self.from_rest = dict(from_rest)  # sliding element -> (t0, |a| at t0) if departed at t0
        self.t0 = t0
        N = b.N
        Mi = np.diag(b.Minv)
        f_sl = np.zeros(N)
        for e, s in self.sig.items():
            f_sl += b.elements[e][0] * (-b.elements[e][1] * s)
        if self.stuck:
            Gs = b.Gall[self.stuck]
            Ws = Gs @ Mi @ Gs.T
            X = np.linalg.solve(Ws, Gs @ Mi)  # lambda = -X F
            P = Mi - Mi @ Gs.T @ X
        else:
            Gs = np.zeros((0, N))
            X = np.zeros((0, N))
            P = Mi
        # F = -C v - K q - M 1 a_g + f_sl ;  acc = P F ;  lambda = -X F
        ones_m = b.mass
        self.Aq, self.Av = -P @ b.K, -P @ b.C
        self.Ag, self.Ac = -P @ ones_m, P @ f_sl
        self.Lq, self.Lv = X @ b.K, X @ b.C
        self.Lg, self.Lc = X @ ones_m, -X @ f_sl
        self.Gs = Gs


def _acc(ph, q, v, ag):
    return ph.Aq @ q + ph.Av @ v + ph.Ag * ag + ph.Ac


def _lam(ph, q, v, ag):
    return ph.Lq @ q + ph.Lv @ v + ph.Lg * ag + ph.Lc


def resolve_at_rest(W, a_free, bounds, leaving=()):
    """The unique solution of the friction law for elements at rest (the box QP).

    ``a = W f + a_free``; returns ``(f, a, mode)`` with ``mode[e]`` 0 (stuck, ``|f_e| <=
    b_e`` and ``a_e = 0``), or the sign of ``a_e`` (departing, ``f_e = -b_e sgn a_e``).
    Exact: the ``3^k`` active sets are tried, the interior ones first.  The elements listed
    in ``leaving`` (just broken loose) are tried departing first, and depart even with
    ``a_e = 0`` (``F_k = F_s``: the force needed is still growing past the bound); this
    only decides the degenerate case where the solution sits on the bound.

    Raises
    ------
    RuntimeError
        More than ``MAX_ACTIVE`` elements, or no consistent active set (W not definite).
    """
    k = len(bounds)
    if k == 0:
        return np.zeros(0), np.asarray(a_free, float), []
    if k > MAX_ACTIVE:
        raise RuntimeError("too many elements at rest at one instant")
    b = np.asarray(bounds, float)
    lv = np.zeros(k, bool)
    lv[list(leaving)] = True
    scale = max(float(np.max(np.abs(a_free))), float(np.max(np.abs(W) * b)), 1e-300)
    tol = 1e-11 * scale

    def order(modes):
        mo = np.abs(modes)
        return int(np.sum(mo[~lv])) - int(np.sum(mo[lv]))

    for modes in sorted(itertools.product((0, 1, -1), repeat=k), key=lambda s: order(np.array(s))):
        mo = np.array(modes)
        f = np.where(mo != 0, -b * mo, 0.0)
        inner = mo == 0
        if inner.any():
            rhs = -(a_free[inner] + W[np.ix_(inner, ~inner)] @ f[~inner])
            f[inner] = np.linalg.solve(W[np.ix_(inner, inner)], rhs)
            if np.any(np.abs(f[inner]) > b[inner] * (1 + 1e-12)):
                continue
        a = W @ f + a_free
        need = np.where(lv, -tol, tol)
        if np.all((a * mo)[~inner] > need[~inner]):
            a[inner] = 0.0
            return f, a, list(modes)
    raise RuntimeError("friction law: no consistent active set")


class _Run:
    """State and bookkeeping of one sliding-building run."""

    def __init__(self, b, gr):
        self.b, self.gr = b, gr
        self.events = []
        self.peaks = np.zeros(1 + b.n + b.N + 1)
        self.n_stick_starts = np.zeros(len(b.elements), int)
        self.tail = 0.0  # worst Chebyshev tail of the peak search
        self.n_hidden = 0  # events inside a solver step that its sign check missed

    # rows of the output quantities at state y (2N), a_g, in phase ph
    def quantities(self, ph, q, v, ag):
        b = self.b
        acc = _acc(ph, q, v, ag)
        absacc = acc + ag
        shear = b.mass[1:] @ absacc[1:]
        return np.concatenate(([q[0]], b.D @ q, absacc, [shear]))


def _resolve(b, t, q, v, ag, was_stuck, broken, vtol):
    """The phase after an event at ``t`` (every element at rest resolved together).

    An element held to its static bound that the solution moves (its required force is
    above ``F_s``) has broken loose: it is re-solved with its kinetic bound, and so on until
    nothing changes (at most one pass per element).  Returns the phase and the set of
    elements that broke loose here.
    """
    N = b.N
    Mi = np.diag(b.Minv)
    broken = set(broken)
    at_rest, moving = [], {}
    for e in b.active:
        w = b.elements[e][0] @ v
        if abs(w) <= vtol:
            at_rest.append(e)
        else:
            moving[e] = 1.0 if w > 0 else -1.0
    f_mv = np.zeros(N)
    for e, s in moving.items():
        f_mv += b.elements[e][0] * (-b.elements[e][1] * s)
    F = -b.C @ v - b.K @ q - b.mass * ag + f_mv
    a, modes = [], []
    for _ in range(len(at_rest) + 1):
        static = [e in was_stuck and e not in broken for e in at_rest]
        bounds = [b.elements[e][2] if st else b.elements[e][1] for e, st in zip(at_rest, static)]
        if not at_rest:
            break
        GR = b.Gall[at_rest]
        leaving = [i for i, e in enumerate(at_rest) if e in broken]
        _, a, modes = resolve_at_rest(GR @ Mi @ GR.T, GR @ Mi @ F, bounds, leaving)
        newly = {e for e, st, mo in zip(at_rest, static, modes) if st and mo != 0}
        if not newly:
            break
        broken |= newly
    stuck = [e for e, mo in zip(at_rest, modes) if mo == 0]
    sig = dict(moving)
    from_rest = {}
    for e, mo, ae in zip(at_rest, modes, a):
        if mo != 0:
            sig[e] = float(mo)
            from_rest[e] = abs(ae)
    return _Phase(b, stuck, sig, t, from_rest), broken


def _project(b, ph, v):
    """``v`` with ``G_S v = 0`` exactly (the M^-1-orthogonal projection)."""
    if not ph.stuck:
        return v
    Mi = np.diag(b.Minv)
    Gs = ph.Gs
    return v - Mi @ Gs.T @ np.linalg.solve(Gs @ Mi @ Gs.T, Gs @ v)


def _event_fns(b, ph, ag_fn):
    fns, tags = [], []
    N = b.N
    for e in ph.stuck:
        fs = b.elements[e][2]
        i = ph.stuck.index(e)
        for s in (1.0, -1.0):
            def fn(t, y, i=i, s=s, fs=fs):
                return fs - s * _lam(ph, y[:N], y[N:2 * N], ag_fn(t))[i]
            fns.append(fn)
            tags.append(("break", e))
    for e, s in ph.sig.items():
        g = b.elements[e][0]
        if e in ph.from_rest:
            t0, a0 = ph.t0, ph.from_rest[e]

            def fn(t, y, g=g, s=s, t0=t0, a0=a0):
                dt = t - t0
                return a0 if dt <= 0 else s * (g @ y[N:2 * N]) / dt
        else:
            def fn(t, y, g=g, s=s):
                return s * (g @ y[N:2 * N])
        fns.append(fn)
        tags.append(("slide_end", e))
    for fn in fns:
        fn.terminal = True
        fn.direction = -1
    return fns, tags


def _event_forms(b, ph, v_scale):
    """The event functions of :func:`_event_fns` as linear forms, in the same order.

    Row ``r``: ``cy[r] . (q, v) + cg[r] a_g + c0[r]``; ``t0[r]`` the phase's start for a
    slide end departing from rest (its function is this form over ``t - t0``: the same
    sign after ``t0``), else ``-inf``; ``tiny[r]`` the depth below zero that counts (1e-12
    of the row's scale: ``F_s`` for a force, ``v_scale |g_e|_1`` for a velocity).
    """
    N = b.N
    cy, cg, c0, t0, tiny = [], [], [], [], []
    for i, e in enumerate(ph.stuck):
        fs = b.elements[e][2]
        for s in (1.0, -1.0):
            cy.append(-s * np.concatenate((ph.Lq[i], ph.Lv[i])))
            cg.append(-s * ph.Lg[i])
            c0.append(fs - s * ph.Lc[i])
            t0.append(-math.inf)
            tiny.append(1e-12 * fs)
    for e, s in ph.sig.items():
        g = b.elements[e][0]
        cy.append(np.concatenate((np.zeros(N), s * g)))
        cg.append(0.0)
        c0.append(0.0)
        t0.append(ph.t0 if e in ph.from_rest else -math.inf)
        tiny.append(1e-12 * v_scale * float(np.sum(np.abs(g))))
    return (np.array(cy).reshape(-1, 2 * N), np.array(cg), np.array(c0), np.array(t0),
            np.array(tiny))


def _hidden_exit(sol, forms, ag_fn, t_stop, deg):
    """The first zero in ``[sol.t[0], t_stop)`` of an event function that solve_ivp's
    check of signs at its step ends missed: ``(t, row)`` or None.

    On each step of the dense output (a polynomial) every event form is interpolated at
    ``deg + 1`` Chebyshev-Lobatto points; a row whose values or Chebyshev lower bound
    ``c_0 - sum |c_k|`` reach below ``-tiny`` has its extrema located (the roots of the
    interpolant's derivative) and evaluated.  Between consecutive points of the step and
    its extrema the row is monotone, so the first point below ``-tiny`` and the one
    before bracket its first zero (``brentq`` on the dense output).
    """
    from scipy.optimize import brentq

    cy, cg, c0, t0, tiny = forms
    if cy.shape[0] == 0:
        return None
    N2 = cy.shape[1]
    x, Tm = _lobatto(deg)
    ts = sol.sol.ts
    interps = sol.sol.interpolants

    def value(i, r, tt):
        tt = np.atleast_1d(np.asarray(tt, float))
        yy = interps[i](tt)
        ag = np.asarray(ag_fn(tt), float) * np.ones(tt.size)
        return cy[r] @ yy[:N2] + cg[r] * ag + c0[r]

    for i in range(ts.size - 1):
        ta, tb = float(ts[i]), min(float(ts[i + 1]), t_stop)
        if not tb > ta:
            continue
        mid, half = 0.5 * (ta + tb), 0.5 * (tb - ta)
        tt = mid + half * x
        yy = interps[i](tt)
        ag = np.asarray(ag_fn(tt), float) * np.ones(tt.size)
        vals = cy @ yy[:N2] + np.outer(cg, ag) + c0[:, None]
        coef = vals @ Tm.T
        low = coef[:, 0] - np.sum(np.abs(coef[:, 1:]), axis=1)
        best = None
        for r in np.nonzero(low < -tiny)[0]:
            xs = x[::-1]  # increasing
            r_ext = C.chebroots(C.chebder(coef[r]))
            r_ext = r_ext[(np.abs(r_ext.imag) < 1e-7) & (np.abs(r_ext.real) < 1.0)].real
            pts = np.union1d(xs, r_ext)
            tp = mid + half * pts
            keep = tp > t0[r]  # a departure from rest: the form over t - t0 after t0
            tp = tp[keep]
            if tp.size == 0:
                continue
            gv = value(i, r, tp)
            below = np.nonzero(gv < -tiny[r])[0]
            if below.size == 0 or below[0] == 0:
                continue  # never below, or below from the segment's start (rounding)
            j = below[0]
            if gv[j - 1] > 0.0:
                tz = brentq(lambda tq: float(value(i, r, tq)[0]), tp[j - 1], tp[j],
                            xtol=1e-15 * max(1.0, abs(tp[j])), rtol=1e-15)
            else:
                tz = tp[j - 1]
            if best is None or tz < best[0]:
                best = (float(tz), int(r))
        if best is not None:
            return best
    return None


def _rhs(b, ph, ag_fn):
    N = b.N
    ne = len(b.elements)
    # sigma_e F_k w_e, not F_k |w_e|: the same while sliding, and smooth past the end of
    # the slide, where the step that finds it also evaluates the stages
    fr_rows = [(e, b.elements[e][0], b.elements[e][1] * s) for e, s in ph.sig.items()]

    def rhs(t, y):
        q, v = y[:N], y[N:2 * N]
        ag = ag_fn(t)
        acc = ph.Aq @ q + ph.Av @ v + ph.Ag * ag + ph.Ac
        out = np.empty_like(y)
        out[:N] = v
        out[N:2 * N] = acc
        out[2 * N] = -ag * (b.mass @ v)
        fr = np.zeros(ne)
        for e, g, fk in fr_rows:
            fr[e] = fk * (g @ v)
        out[2 * N + 1:2 * N + 1 + ne] = fr
        out[-1] = v @ b.C @ v
        return out

    return rhs


def _rest_for_good(b, ph, run, q, v):
    """All elements stuck after the record: no later force breaks one, no later peak."""
    if len(ph.stuck) != len(b.active) or 0 not in ph.stuck:
        return False  # something slides, or a frictionless base (never rests)
    N = b.N
    Gs = ph.Gs
    Nb = null_space(Gs)  # the free subspace
    Kr, Mr = Nb.T @ b.K @ Nb, Nb.T @ np.diag(b.mass) @ Nb
    # equilibrium: K q_inf = G_S^T lambda, G_S q_inf = G_S q
    kkt = np.block([[b.K, -Gs.T], [Gs, np.zeros((Gs.shape[0],) * 2)]])
    sol = np.linalg.solve(kkt, np.concatenate((np.zeros(N), Gs @ q)))
    q_inf = sol[:N]
    alpha = np.linalg.lstsq(Nb, q - q_inf, rcond=None)[0]
    beta = np.linalg.lstsq(Nb, v, rcond=None)[0]
    E = 0.5 * beta @ Mr @ beta + 0.5 * alpha @ Kr @ alpha
    Kri, Mri = np.linalg.inv(Kr), np.linalg.inv(Mr)

    def norm(rq, rv):  # max of |rq dq + rv dv| over energy <= E
        aq, av = rq @ Nb, rv @ Nb
        return math.sqrt(max(2 * E * (aq @ Kri @ aq + av @ Mri @ av), 0.0))

    zero = np.zeros(N)
    for i, e in enumerate(ph.stuck):
        lam_inf = ph.Lq[i] @ q_inf + ph.Lc[i]
        if abs(lam_inf) + norm(ph.Lq[i], ph.Lv[i]) > b.elements[e][2]:
            return False
    # peak quantities: u_b (fixed), drifts, absolute accelerations, base shear
    rows_q = [np.eye(N)[0]] + list(b.D) + list(ph.Aq) + [b.mass[1:] @ ph.Aq[1:]]
    rows_v = [zero] + [zero] * b.n + list(ph.Av) + [b.mass[1:] @ ph.Av[1:]]
    rows_c = [0.0] * (1 + b.n) + list(ph.Ac) + [b.mass[1:] @ ph.Ac[1:]]
    P = run.peaks
    nd = 1 + b.n  # displacements, then accelerations, then the shear
    slack = np.concatenate((np.full(nd, np.max(P[:nd])), np.full(N, np.max(P[nd:nd + N])),
                            [P[-1]])) * 1e-12  # a quantity held at 0 (a locked storey)
    for j, (rq, rv, rc) in enumerate(zip(rows_q, rows_v, rows_c)):
        inf = rq @ q_inf + rc
        if abs(inf) + norm(rq, rv) > P[j] * (1 + 1e-12) + slack[j]:
            return False
    return True


def sliding_building_reference(masses, stiffnesses, damping=0.02, base_mass=None,
                               base_period=None, mu=0.05, mu_static=None, base_zeta=0.0,
                               dampers=(), *, ground, dt_out=None, initial=None, t_end=None,
                               max_post_time=300.0, max_events=200_000):
    """Slow reference for the shear building on a friction base (see the module docstring).

    Parameters
    ----------
    masses, stiffnesses, damping, base_mass, base_period, mu, mu_static, base_zeta, dampers
        The building, in the conventions of the module docstring (SI); ``dampers`` a list
        of ``(storey, slip_force, static_slip_force)`` (N).
    ground : Record, (acc, dt), PiecewiseLinearGround or HarmonicGround
        The ground motion.  A harmonic ground needs ``t_end``.
    dt_out : float, optional
        Step of the returned time histories (s).
    initial : (q, v), optional
        Initial displacements and velocities relative to the ground (default rest).
    t_end : float, optional
        Stop there (s) instead of at rest for good after the record.

    Returns
    -------
    dict
        ``peak_base_displacement``, ``residual_base_displacement`` (signed), ``peak_drift``
        (n,), ``peak_floor_acceleration`` (n + 1, index 0 the base slab, absolute),
        ``peak_base_shear`` (N: max ``|sum_i m_i a_i|`` over the floors above the base),
        ``n_stick_starts`` (per element, the base first), ``events`` (list of ``(t,
        element, kind, relative displacement)``, kinds ``stick_start``, ``stick_end``,
        ``reversal``, ``touch`` (the end of a slide that goes on the same way)),
        ``input_energy``, ``friction_energy`` (per element), ``damping_energy``,
        ``kinetic_energy``, ``strain_energy`` (final), ``energy_residual`` (input minus
        the rest and the change of energy, relative to the input), ``t_end``, ``state``
        (final q, v), ``peak_search_tail`` (the worst relative size of the last two
        Chebyshev coefficients in the peak search: its convergence),
        ``n_hidden_zeros`` (events the scan found inside a solver step); with
        ``dt_out`` ``time``, ``base_displacement``, ``drift``, ``floor_acceleration``,
        ``base_shear``.

    Raises
    ------
    ValueError
        Bad parameters.
    RuntimeError
        No rest for good within ``max_post_time`` after the record, or too many events.
    """
    b = _Building(masses, stiffnesses, damping, base_mass, base_period, mu, mu_static,
                  base_zeta, dampers)
    gr = as_ground(ground)
    harmonic = isinstance(gr, HarmonicGround)
    if harmonic and t_end is None:
        raise ValueError("a harmonic ground needs t_end")
    N, ne = b.N, len(b.elements)
    q = np.zeros(N) if initial is None else np.asarray(initial[0], float).copy()
    v = np.zeros(N) if initial is None else np.asarray(initial[1], float).copy()
    amax = float(np.max(np.abs(gr.a))) if not harmonic else gr.amplitude * gr.Omega ** 2
    a_scale = max(amax, mu * G, 1e-12)
    w1 = float(b.omega_fixed[0])
    x_scale = a_scale / (w1 * w1) + float(np.max(np.abs(q)))
    v_scale = a_scale / w1 + float(np.max(np.abs(v)))
    vtol = 1e-10 * v_scale
    e_scale = b.M_tot * v_scale ** 2
    atol = np.concatenate((np.full(N, 1e-13 * x_scale), np.full(N, 1e-13 * v_scale),
                           np.full(ne + 2, 1e-13 * e_scale)))
    run = _Run(b, gr)
    E0 = 0.5 * b.mass @ (v * v) + 0.5 * q @ b.K @ q  # the initial energy (0 from rest)
    y = np.concatenate((q, v, np.zeros(ne + 2)))
    ph, _ = _resolve(b, 0.0, q, v, float(gr.acc(0.0)), set(b.active), set(), vtol)
    y[N:2 * N] = _project(b, ph, y[N:2 * N])
    for e in b.active:
        if e not in ph.stuck and initial is None:
            run.events.append((0.0, e, "stick_end", float(b.elements[e][0] @ q)))
    t = 0.0
    k = 0
    chunk = (2 * math.pi / gr.Omega / 8) if harmonic else gr.dt
    post_h = 0.25 * 2 * math.pi / w1
    samples = []
    n_ev = 0
    stop = t_end if t_end is not None else math.inf
    while t < stop:
        post = (not harmonic) and t >= gr.t_record - 1e-12 * gr.dt
        if post and t_end is None and _rest_for_good(b, ph, run, y[:N], y[N:2 * N]):
            break
        if post and t > gr.t_record + max_post_time:
            raise RuntimeError("sliding_building_reference: no rest within max_post_time")
        if harmonic:
            t_hi = min((math.floor(t / chunk + 1e-9) + 1) * chunk, stop)
            ag_fn = gr.acc
        elif not post:
            k = min(int(math.floor(t / gr.dt + 1e-9)), gr.n_int - 1)
            t0k, a0, s1 = gr.piece(k)
            t_hi = min((k + 1) * gr.dt, stop)
            ag_fn = (lambda tt, t0k=t0k, a0=a0, s1=s1: a0 + s1 * (tt - t0k))
        else:
            t_hi = min(t + post_h, stop)
            ag_fn = (lambda tt: 0.0)
        if t_hi - t <= 1e-14 * max(1.0, t):
            t = t_hi
            continue
        fns, tags = _event_fns(b, ph, ag_fn)
        sol = solve_ivp(_rhs(b, ph, ag_fn), (t, t_hi), y, method="DOP853", rtol=RTOL,
                        atol=atol, events=fns or None, dense_output=True)
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        t_new = float(sol.t[-1])
        y = sol.y[:, -1].copy()
        fired = [tags[i] for i, te in enumerate(sol.t_events or ()) if te.size]
        # solve_ivp reads the events' signs at its step ends: two zeros within one step
        # are found here, on the dense output
        hidden = _hidden_exit(sol, _event_forms(b, ph, v_scale), ag_fn, t_new,
                              16 if harmonic else 12)
        if hidden is not None:
            t_new = hidden[0]
            y = sol.sol(t_new)
            fired = [tags[hidden[1]]]
            run.n_hidden += 1
        _segment_peaks(run, ph, sol, ag_fn, harmonic, t_new, y)
        if dt_out is not None:
            samples.append((sol, ph, ag_fn, t, t_new))
        if sol.status == 1 or hidden is not None:
            n_ev += 1
            if n_ev > max_events:
                raise RuntimeError("sliding_building_reference: too many events")
            broken = {e for kind, e in fired if kind == "break"}
            was_stuck = set(ph.stuck)
            q, v = y[:N], y[N:2 * N]
            new, _ = _resolve(b, t_new, q, v, float(ag_fn(t_new)), was_stuck, broken, vtol)
            y[N:2 * N] = _project(b, new, y[N:2 * N])
            ends = {e for kind, e in fired if kind == "slide_end"}
            for e in b.active:
                old_stuck, new_stuck = e in was_stuck, e in new.stuck
                disp = float(b.elements[e][0] @ y[:N])
                if not old_stuck and new_stuck:
                    run.events.append((t_new, e, "stick_start", disp))
                    run.n_stick_starts[e] += 1
                elif old_stuck and not new_stuck:
                    run.events.append((t_new, e, "stick_end", disp))
                elif e in new.sig and e in ph.sig and new.sig[e] != ph.sig[e]:
                    run.events.append((t_new, e, "reversal", disp))
                elif e in ends and e in new.sig:
                    run.events.append((t_new, e, "touch", disp))  # w = 0, on the same way
            ph = new
        t = t_new
    q, v = y[:N], y[N:2 * N]
    E_in = y[2 * N]
    E_f = y[2 * N + 1:2 * N + 1 + ne].copy()
    E_d = y[-1]
    E_k = 0.5 * b.mass @ (v * v)
    E_s = 0.5 * q @ b.K @ q
    resid = (E_in + E0 - E_k - E_s - E_d - E_f.sum()) / max(abs(E_in), abs(E0), 1e-300)
    P = run.peaks
    out = {"peak_base_displacement": float(P[0]), "residual_base_displacement": float(q[0]),
           "peak_drift": P[1:1 + b.n].copy(),
           "peak_floor_acceleration": P[1 + b.n:1 + b.n + N].copy(),
           "peak_base_shear": float(P[-1]), "n_stick_starts": run.n_stick_starts.copy(),
           "events": run.events, "input_energy": float(E_in), "friction_energy": E_f,
           "damping_energy": float(E_d), "kinetic_energy": float(E_k),
           "strain_energy": float(E_s), "energy_residual": float(resid), "t_end": t,
           "peak_search_tail": float(run.tail), "n_hidden_zeros": run.n_hidden,
           "state": (q.copy(), v.copy())}
    if dt_out is not None:
        out.update(_histories(b, run, samples, dt_out, t))
    return out


def _segment_peaks(run, ph, sol, ag_fn, harmonic, t_stop, y_stop):
    """Running peaks over one solver segment up to ``t_stop`` (state ``y_stop`` there;
    continuous time, see the module docstring)."""
    b = run.b
    N = b.N
    ts = sol.sol.ts
    interps = sol.sol.interpolants
    Q = np.vstack([np.eye(N)[0][None], b.D, ph.Aq])  # rows of q, with Av, Ag, Ac below
    Qv = np.vstack([np.zeros((1 + b.n, N)), ph.Av])
    Qg = np.concatenate((np.zeros(1 + b.n), ph.Ag + 1.0))
    Qc = np.concatenate((np.zeros(1 + b.n), ph.Ac))
    ms = b.mass[1:]
    Q = np.vstack([Q, ms @ ph.Aq[1:]])
    Qv = np.vstack([Qv, ms @ ph.Av[1:]])
    Qg = np.concatenate((Qg, [ms @ (ph.Ag[1:] + 1.0)]))
    Qc = np.concatenate((Qc, [ms @ ph.Ac[1:]]))
    ta, tb = ts[:-1], np.minimum(ts[1:], t_stop)
    keep = tb > ta
    ta, tb = ta[keep], tb[keep]
    idx = np.nonzero(keep)[0]

    def fn(tt, cl):
        out = np.empty((Q.shape[0],) + tt.shape)
        for row, i in enumerate(idx[cl]):
            yy = interps[i](tt[row])  # (state, p)
            ag = np.asarray(ag_fn(tt[row]), float) * np.ones(tt.shape[1])
            out[:, row] = Q @ yy[:N] + Qv @ yy[N:2 * N] + np.outer(Qg, ag) + Qc[:, None]
        return out

    if ta.size:
        deg = 16 if harmonic else 12
        best, tail = cell_maxima(fn, ta, tb, deg, peak=run.peaks)
        run.tail = max(run.tail, tail)
        run.peaks = best
    # both ends exactly (the one-sided limits with this phase's forces)
    for tt, yy in ((sol.t[0], sol.y[:, 0]), (t_stop, y_stop)):
        val = run.quantities(ph, yy[:N], yy[N:2 * N], float(ag_fn(tt)))
        run.peaks = np.maximum(run.peaks, np.abs(val))


def _histories(b, run, samples, dt_out, t_last):
    N = b.N
    tt = dt_out * np.arange(int(math.floor(t_last / dt_out + 1e-9)) + 1)
    vals = np.full((1 + b.n + N + 1, tt.size), np.nan)
    for sol, ph, ag_fn, t0, t1 in samples:
        sel = (tt >= t0) & (tt <= t1)
        for j in np.nonzero(sel)[0]:
            yy = sol.sol(tt[j])
            vals[:, j] = run.quantities(ph, yy[:N], yy[N:2 * N], float(ag_fn(tt[j])))
    return {"time": tt, "base_displacement": vals[0], "drift": vals[1:1 + b.n],
            "floor_acceleration": vals[1 + b.n:1 + b.n + N], "base_shear": vals[-1]}
