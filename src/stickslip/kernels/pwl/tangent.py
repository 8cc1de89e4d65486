"""Exact tangent maps of the one-mass engine's runs: the Jacobians of its section maps.

Every phase is linear, ``Y' = M Y``, and the forcing's states are not perturbed, so
a perturbation ``d`` of the mechanical state ``(x, v, z)`` obeys ``d' = A d`` with
``A`` the mechanical block of ``M``: over a phase of length ``s`` it is carried by
``exp(A s)``.  At an event with row ``c`` (``g = c . Y``) the saltation matrix is
``S = I + (f+ - f-) c^T / (c . f-)`` (``f-``, ``f+`` the vector fields on both
sides).  Every reset of the elements (``v = x_B'`` at a stick start, ``z = +-u_y``
at a yield start, ``v = x_A'`` at a free block's yield end) puts the state on the
event's own surface ``c . Y = 0``, and a projection onto that surface gives the same
``S``, so no reset needs a term of its own.  A phase that holds a state makes the
map rank-deficient, exactly: a stick start annihilates ``dv`` (the block then moves
with B), a yield start ``dz``.

The phases are rebuilt from a run's events (``loop.run_one_mass``'s ``ev_buf``: t,
x, v, z, code), with the loop's own ``_assemble``, so there is no second copy of
the elements' rules beyond the phase each event code leads to.  A section point
inside a stick (yield) phase can only be perturbed along it: each map's Jacobian
starts with that projection (``dv = 0``, ``dz = 0``).
"""

import numpy as np
from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from . import layout as L  # noqa: E402
from . import loop  # noqa: E402
from .elements import friction_contact, harmonic_forcing  # noqa: E402

N_MECH = 3  # x, v, z
TAYLOR_TERMS = 18  # |B| <= 1/2 after scaling: the 18th term is below 1e-22 |B|


@njit(cache=True)
def _expm3(A, s, out, work, term):
    """out = exp(A s) for the 3 x 3 block A (scaling and squaring of the Taylor series)."""
    norm = 0.0
    for i in range(N_MECH):
        row = 0.0
        for j in range(N_MECH):
            row += abs(A[i, j]) * s
        norm = max(norm, row)
    k = 0
    while norm > 0.5 and k < 64:  # bounded: 2^64 halvings cover any finite norm
        norm *= 0.5
        k += 1
    h = s / 2.0 ** k
    for i in range(N_MECH):
        for j in range(N_MECH):
            out[i, j] = 1.0 if i == j else 0.0
            term[i, j] = out[i, j]
    for n in range(1, TAYLOR_TERMS):
        for i in range(N_MECH):
            for j in range(N_MECH):
                acc = 0.0
                for m in range(N_MECH):
                    acc += A[i, m] * term[m, j]
                work[i, j] = acc * h / n
        for i in range(N_MECH):
            for j in range(N_MECH):
                term[i, j] = work[i, j]
                out[i, j] += work[i, j]
    for _ in range(k):
        _matmul3(out, out, work)
        for i in range(N_MECH):
            for j in range(N_MECH):
                out[i, j] = work[i, j]


@njit(cache=True)
def _matmul3(A, B, out):
    """out = A B (3 x 3; out must not alias A or B)."""
    for i in range(N_MECH):
        for j in range(N_MECH):
            acc = 0.0
            for m in range(N_MECH):
                acc += A[i, m] * B[m, j]
            out[i, j] = acc


@njit(cache=True)
def _left_multiply(A, J, work):
    """J = A J (3 x 3), in place."""
    _matmul3(A, J, work)
    for i in range(N_MECH):
        for j in range(N_MECH):
            J[i, j] = work[i, j]


@njit(cache=True)
def _full_state(par, th_b0, th_a0, t, x, v, z, y):
    """The augmented state at time t: (x, v, z) and the forcing at its phases then."""
    for i in range(L.DIM):
        y[i] = 0.0
    # sin/cos reduce the phases themselves; the argument's rounding (~1e-16 Omega t)
    # moves the forcing far less than the event times' own tolerance
    harmonic_forcing.set_forcing_state(par, th_b0 + par[L.P_OM] * t, th_a0 + par[L.P_OMA] * t,
                                       y)
    y[L.X] = x
    y[L.V] = v
    y[L.Z] = z


@njit(cache=True)
def _field(M, y, f):
    """f = M y (the vector field of the phase of M at the augmented state y)."""
    for i in range(L.DIM):
        acc = 0.0
        for k in range(L.DIM):
            acc += M[i, k] * y[k]
        f[i] = acc


@njit(cache=True)
def _event_row(par, code, ph, f_int, c):
    """The row c of the event of ``code`` from phases ``ph`` (its scale is irrelevant)."""
    for i in range(L.DIM):
        c[i] = 0.0
    if code == L.EV_STICK_START or code == L.EV_REVERSAL:
        c[L.V] = 1.0  # v - x_B'
        c[L.QB] = -par[L.P_OM]
    elif code == L.EV_STICK_END:
        friction_contact.required_force_row(par, f_int, c)  # f_req = +-1
    elif code == L.EV_YIELD_START:
        c[L.Z] = 1.0  # z = +-u_y
    else:
        c[L.V] = 1.0  # u' = v - x_A'
        c[L.QA] = -par[L.P_OMA]


@njit(cache=True)
def _next_phases(par, code, y, f_int, frow, ph, sg):
    """The phases after the event ``code`` at state y (the elements' transition rules)."""
    if code == L.EV_STICK_START:
        ph[0] = L.STICK
        sg[0] = 0.0
    elif code == L.EV_REVERSAL:
        sg[0] = -sg[0]
    elif code == L.EV_STICK_END:
        friction_contact.required_force_row(par, f_int, frow)
        f = 0.0
        for i in range(L.DIM):
            f += frow[i] * y[i]
        ph[0] = L.SLIDE
        sg[0] = -1.0 if f > 0.0 else 1.0  # f_req = b ends sticking into sigma = -b
    elif code == L.EV_YIELD_START:
        ph[1] = L.YIELDING
        sg[1] = 1.0 if y[L.Z] > 0.0 else -1.0
    else:
        ph[1] = L.ELASTIC
        sg[1] = 0.0


@njit(cache=True)
def _start_projection(ph, J):
    """J = the projection of a section point in phases ``ph`` onto its feasible set."""
    for i in range(N_MECH):
        for j in range(N_MECH):
            J[i, j] = 1.0 if i == j else 0.0
    if ph[0] == L.STICK:
        J[L.V, L.V] = 0.0  # a stuck block's v is its support's
    if ph[1] == L.YIELDING:
        J[L.Z, L.Z] = 0.0  # a yielding spring's z is +-u_y


@njit(cache=True)
def _saltation(M0, M1, c, y, f0, f1, S):
    """S = I + (f+ - f-) c^T / (c . f-) on the mechanical states (inf/NaN at a graze)."""
    _field(M0, y, f0)
    _field(M1, y, f1)
    den = 0.0
    for i in range(L.DIM):
        den += c[i] * f0[i]
    for i in range(N_MECH):
        for j in range(N_MECH):
            S[i, j] = (1.0 if i == j else 0.0) + (f1[i] - f0[i]) * c[j] / den


@njit(cache=True)
def _advance(M, s, J, work3):
    """J = exp(A s) J with A the mechanical block of M (``work3``: 4 scratch 3 x 3)."""
    A, E, work, term = work3[0], work3[1], work3[2], work3[3]
    for i in range(N_MECH):
        for j in range(N_MECH):
            A[i, j] = M[i, j]
    _expm3(A, s, E, work, term)
    _left_multiply(E, J, work)


@njit(cache=True)
def _cross_event(par, th0, ev_row, ph, sg, M0, M1, J, work3, scratch):
    """J = S J at the event ``ev_row`` (t, x, v, z, code); ph, sg and M0 move past it.

    ``th0`` holds the forcing phases at tau = 0 (B, A); ``scratch`` six rows
    of the augmented state (F_int, f_req, c, y, and the two fields f-, f+).
    """
    f_int, frow, c, y, f01 = scratch[0], scratch[1], scratch[2], scratch[3], scratch[4:6]
    code = int(ev_row[4])
    _full_state(par, th0[0], th0[1], ev_row[0], ev_row[1], ev_row[2], ev_row[3], y)
    _event_row(par, code, ph, f_int, c)
    _next_phases(par, code, y, f_int, frow, ph, sg)
    _phase_matrix(par, ph, sg, f_int, M1)
    S = work3[1]
    _saltation(M0, M1, c, y, f01[0], f01[1], S)
    _left_multiply(S, J, work3[2])
    for i in range(L.DIM):
        for j in range(L.DIM):
            M0[i, j] = M1[i, j]


@njit(cache=True)
def _phase_matrix(par, ph, sg, f_int, M):
    """M of the phases ph (the loop's own assembly; its event rows are not needed)."""
    rows = np.zeros((loop.MAX_EVENT_ROWS, L.DIM))
    touch = np.zeros(loop.MAX_EVENT_ROWS, dtype=np.bool_)
    ids = np.zeros(loop.MAX_EVENT_ROWS, dtype=np.int64)
    owner = np.zeros(loop.MAX_EVENT_ROWS, dtype=np.int64)
    loop._assemble(par, ph, sg, f_int, M, rows, touch, ids, owner)


@njit(cache=True)
def section_jacobians(par, th_b0, th_a0, ph0, sg0, ev, n_ev, strobe_t, jac):
    """Jacobians of the section maps of one run, from its events.

    ``par`` as ``loop.run_one_mass``; the run started at tau = 0 at forcing phases
    ``th_b0``, ``th_a0`` in element phases ``ph0`` (contact, spring) with signs
    ``sg0``; ``ev[:n_ev]`` are all its events (t, x, v, z, code, from tau = 0).
    ``jac[k]`` (k < len(strobe_t)) becomes the Jacobian of ``(x, v, z)`` from
    section ``k - 1`` (the start for k = 0) to section ``k`` at ``strobe_t[k]``
    (sorted), each starting with the projection of its start point
    (:func:`_start_projection`).  Returns the phases (contact, sign, spring, rho) at
    the last section as a 4-vector.
    """
    M0 = np.zeros((L.DIM, L.DIM))
    M1 = np.zeros((L.DIM, L.DIM))
    scratch = np.zeros((6, L.DIM))
    work3 = np.zeros((4, N_MECH, N_MECH))
    J = np.zeros((N_MECH, N_MECH))
    th0 = np.array([th_b0, th_a0])
    ph = np.zeros(2, dtype=np.int64)
    sg = np.zeros(2)
    ph[0], ph[1] = ph0[0], ph0[1]
    sg[0], sg[1] = sg0[0], sg0[1]
    loop._internal_force(par, scratch[0])
    _phase_matrix(par, ph, sg, scratch[0], M0)
    _start_projection(ph, J)
    t = 0.0
    i_ev = 0
    for k in range(strobe_t.shape[0]):
        # every event before this section, then the flow up to it
        while i_ev < n_ev and ev[i_ev, 0] <= strobe_t[k]:
            _advance(M0, ev[i_ev, 0] - t, J, work3)
            _cross_event(par, th0, ev[i_ev], ph, sg, M0, M1, J, work3, scratch)
            t = ev[i_ev, 0]
            i_ev += 1
        _advance(M0, strobe_t[k] - t, J, work3)
        t = strobe_t[k]
        for i in range(N_MECH):
            for j in range(N_MECH):
                jac[k, i, j] = J[i, j]
        _start_projection(ph, J)
    out = np.empty(4)
    out[0], out[1], out[2], out[3] = ph[0], sg[0], ph[1], sg[1]
    return out
