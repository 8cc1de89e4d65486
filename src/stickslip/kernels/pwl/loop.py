"""The one event loop for piecewise-linear systems given as data.

A system is its parameters and its elements (``elements/``): each element owns
its phase, the rows it adds to the phase matrix, its event rows and its
transition rule.  The loop only does what is the same for every system:

1. assemble the phase matrix ``M`` of the current element phases (the forces of
   the spring-like elements, then the contact, which either adds the kinetic
   force or replaces the block's acceleration by its support's);
2. step the exact flow (``flow``): on each step every event row's
   polynomial is searched for its first exit, only up to the earliest found so far;
3. at the earliest exit, advance the state there, let the owning element's rule
   set its next phase (and any reset: ``v = x_B'``, ``z = +-u_y``), record the
   event, and reassemble.

Simultaneous events: the rule of the first element in element order fires; the
others' functions are then zero at the new phase's start and are decided by how
they leave zero in the *new* phase (:func:`flow.departure`), which is the
consistent outcome of both transitions.  Time is absolute (float64) and the
forcing's phases are carried reduced and reset at every step, so nothing drifts.

A recorded ground motion (``elements/record_forcing.py``) adds breakpoints: steps
end at the samples, where the forcing's state is reset; after the record the run
ends the first time the block sticks (the ground at rest, it sticks for ever).
Such a run also keeps its observations (:data:`N_OBS`): the energies, integrated
exactly on each step's series, and the peaks over continuous time -- displacement
and spring force at the instants the velocity vanishes (the events), the total
acceleration at the events (both one-sided limits), the samples, and the zeros of
its derivative while sliding (a monitor row that changes no phase).
"""

import numpy as np
from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from . import layout as L  # noqa: E402
from . import flow as F  # noqa: E402
from .elements import (dashpot, friction_contact, harmonic_forcing,  # noqa: E402
                       hysteretic_spring, record_forcing)

RUN_OK = 0
RUN_EVENT_BUDGET = 2
RUN_ROOT_BUDGET = 3
RUN_DEGENERATE = 4

MAX_EVENT_ROWS = 5  # the contact's (<= 2), the spring's (<= 2), the monitor
MONITOR = 2  # owner of the monitor row (zeros of the total acceleration's rate)
# fields of the final buffer
FIN_T, FIN_X, FIN_V, FIN_Z, FIN_CONTACT, FIN_SIGMA, FIN_SPRING, FIN_RHO, FIN_EVENTS = range(9)
N_FIN = 9
N_EV_COLS = 5  # t, x, v, z, code
N_DENSE_COLS = 6  # x, v, z, r, f, sticking
N_STROBE_COLS = 3  # x, v, z
# observations of a run driven by a record (obs): energies of the relative motion
# (input -int A x', friction, dashpot, plastic part, and the sum of |input| per step,
# the scale of the balance's rounding) and peaks over continuous time
(OBS_E_IN, OBS_E_FRIC, OBS_E_DAMP, OBS_E_HYST, OBS_E_GROSS, OBS_PEAK_X, OBS_T_PEAK_X,
 OBS_PEAK_A, OBS_T_PEAK_A, OBS_PEAK_R, OBS_T_REST, OBS_RESTED) = range(12)
N_OBS = 12


@njit(cache=True)
def _internal_force(par, f_int):
    """F_int: the forces of the spring-like elements on the block, as a row."""
    for i in range(L.DIM):
        f_int[i] = 0.0
    hysteretic_spring.spring_force_row(par, f_int)
    dashpot.dashpot_force_row(par, f_int)
    record_forcing.record_force_row(par, f_int)


@njit(cache=True)
def _assemble(par, ph, sg, f_int, M, rows, touch, ids, owner):
    """The phase matrix and the event rows of the current phases; the rows' count."""
    for i in range(L.DIM):
        M[L.X, i] = 0.0
    M[L.X, L.V] = 1.0
    friction_contact.contact_velocity_row(par, ph[0], sg[0], f_int, M)
    hysteretic_spring.plastic_row(par, ph[1], M)
    harmonic_forcing.forcing_rows(par, M)
    record_forcing.record_rows(M)
    n = friction_contact.contact_events(par, ph[0], sg[0], f_int, rows, touch, ids, 0)
    for k in range(n):
        owner[k] = 0
    m = hysteretic_spring.spring_events(par, ph[1], sg[1], rows, touch, ids, n)
    for k in range(n, m):
        owner[k] = 1
    return m


@njit(cache=True)
def _active_states(par):
    """The states that can be non-zero: z only with a yielding part, A only moving."""
    act = np.empty(L.DIM, dtype=np.int64)
    n = 0
    for i in range(L.DIM):
        if i == L.Z and par[L.P_ALPHA] == 1.0:
            continue
        if (i == L.PB or i == L.QB) and par[L.P_A] == 0.0:
            continue
        if (i == L.PA or i == L.QA) and par[L.P_AA] == 0.0:
            continue
        if (i == L.G0 or i == L.G1) and par[L.P_REC] == 0.0:
            continue
        act[n] = i
        n += 1
    return act[:n]


@njit(cache=True)
def _dot(row, y):
    acc = 0.0
    for i in range(L.DIM):
        acc += row[i] * y[i]
    return acc


@njit(cache=True)
def _spring_force(par, y):
    """r = alpha (x - x_A) + (1 - alpha) z."""
    al = par[L.P_ALPHA]
    return al * (y[L.X] - y[L.PA]) + (1.0 - al) * y[L.Z]


@njit(cache=True)
def _grow(buf, n):
    if n < buf.shape[0]:
        return buf
    new = np.empty((max(16, 2 * buf.shape[0]), buf.shape[1]))
    new[:n] = buf[:n]
    return new


@njit(cache=True)
def _add_monitor(M, ph, rows, touch, ids, owner, n):
    """While sliding under a record, the rate of the total acceleration as a row.

    The total acceleration is ``(M[V] + e_G0) . Y`` (the relative acceleration plus
    the ground's), its rate that row times M; its zeros are the candidates of the
    peak.  Oriented positive at the start (the loop flips it at each zero); a touch
    is an inflection, not an extremum.
    """
    if ph[0] != L.SLIDE:
        return n
    for j in range(L.DIM):
        acc = 0.0
        for i in range(L.DIM):
            acc += (M[L.V, i] + (1.0 if i == L.G0 else 0.0)) * M[i, j]
        rows[n, j] = acc
    touch[n] = False
    ids[n] = 0
    owner[n] = MONITOR
    return n + 1


@njit(cache=True)
def _total_acceleration(M, y):
    """x'' + a_g of the block in the phase of M (relative acceleration plus the ground's)."""
    return _dot(M[L.V], y) + y[L.G0]


@njit(cache=True)
def _peak(obs, k_val, k_t, value, t):
    if abs(value) > obs[k_val]:
        obs[k_val] = abs(value)
        obs[k_t] = t


@njit(cache=True)
def _observe_point(par, M, y, t, obs):
    """Peaks at an instant the velocity vanishes or the phase changes (one side)."""
    _peak(obs, OBS_PEAK_X, OBS_T_PEAK_X, y[L.X], t)
    _peak(obs, OBS_PEAK_A, OBS_T_PEAK_A, _total_acceleration(M, y), t)
    r = abs(_spring_force(par, y))
    if r > obs[OBS_PEAK_R]:
        obs[OBS_PEAK_R] = r


@njit(cache=True)
def _observe_step(par, T, n, pos, s, ph, sg, y0, y1, obs):
    """The energies of one step of length s (exact on the step's series).

    ``pos`` maps a state to its column of ``T`` (-1: inactive); ``y0, y1`` the full
    states at the step's ends.
    """
    iv = pos[L.V]
    ig = pos[L.G0]
    if ig >= 0:  # input -int A v: A is linear on the step
        g0 = T[0, ig]
        g1 = T[1, ig]
        acc = 0.0
        sp = s
        for j in range(n):
            acc += T[j, iv] * (g0 * sp / (j + 1) + g1 * sp * s / (j + 2))
            sp *= s
        obs[OBS_E_IN] -= acc
        obs[OBS_E_GROSS] += abs(acc)
    zeta = par[L.P_ZETA]
    if zeta > 0.0:  # dashpot 2 zeta int v^2 (a fixed anchor: records)
        # int_0^s (sum_j v_j t^j)^2 dt = sum_m s^(m+1)/(m+1) sum_{j+k=m} v_j v_k
        acc = 0.0
        sp = s
        for m in range(2 * n - 1):
            c = 0.0
            for j in range(max(0, m - n + 1), min(m, n - 1) + 1):
                c += T[j, iv] * T[m - j, iv]
            acc += c * sp / (m + 1)
            sp *= s
        obs[OBS_E_DAMP] += 2.0 * zeta * acc
    if ph[0] == L.SLIDE:  # eta |v_rel| = eta sigma v_rel
        obs[OBS_E_FRIC] += par[L.P_ETA] * sg[0] * ((y1[L.X] - y0[L.X]) - (y1[L.PB] - y0[L.PB]))
    if ph[1] == L.YIELDING:  # the plastic part carries (1 - alpha) rho u_y through du
        du = (y1[L.X] - y0[L.X]) - (y1[L.PA] - y0[L.PA])
        obs[OBS_E_HYST] += (1.0 - par[L.P_ALPHA]) * par[L.P_UY] * sg[1] * du


@njit(cache=True)
def _orient(rows, n_rows, owner, y):
    """Turn the monitor row (if any) so that it starts >= 0 at state y."""
    for k in range(n_rows):
        if owner[k] == MONITOR and _dot(rows[k], y) < 0.0:
            for i in range(L.DIM):
                rows[k, i] = -rows[k, i]


@njit(cache=True)
def run_one_mass(par, x0, v0, z0, th_b0, th_a0, start_sliding, t_end, t_rec, root_tol,
                 max_events, ev_buf, dense_t, dense_buf, strobe_t, strobe_buf, final, acc,
                 h_rec, obs):
    """Run the one-mass system from tau = 0 to t_end.

    ``par`` holds the parameters (``layout.P_*``); the start is ``(x0, v0, z0)`` at
    forcing phases ``th_b0`` (B) and ``th_a0`` (A); ``start_sliding`` (+-1, 0: the
    start rule) as :func:`stickslip.simulate`.  Events at ``t >= t_rec`` go into
    ``ev_buf`` (t, x, v, z, code; doubled as needed, the returned array holds them);
    samples at the sorted times ``dense_t`` and ``strobe_t`` into ``dense_buf``
    (``N_DENSE_COLS``) and ``strobe_buf`` (``N_STROBE_COLS``); ``final`` gets the end
    state (``FIN_*``).  With ``par[P_REC] = 1`` the block is driven by the record
    ``acc`` (dimensionless samples every ``h_rec``, a zero appended) in coordinates
    relative to the ground (supports B and A at rest), the run ends when it comes to
    rest after the record (``obs[OBS_RESTED] = 1``) or at ``t_end``, and ``obs``
    gets the energies and peaks (``OBS_*``).  Every loop is bounded: ``max_events``
    transitions and monitor zeros, and each root search ``flow.ROOT_ITERATIONS``.

    Returns ``(status, n_stored_events, ev_buf, n_dense, n_strobe)``.
    """
    M = np.zeros((L.DIM, L.DIM))
    y = np.zeros(L.DIM)
    ys = np.zeros(L.DIM)
    g = np.zeros(F.N_TERMS)
    f_int = np.zeros(L.DIM)
    frow = np.zeros(L.DIM)
    rows = np.zeros((MAX_EVENT_ROWS, L.DIM))
    touch = np.zeros(MAX_EVENT_ROWS, dtype=np.bool_)
    ids = np.zeros(MAX_EVENT_ROWS, dtype=np.int64)
    owner = np.zeros(MAX_EVENT_ROWS, dtype=np.int64)
    no_level = np.full(MAX_EVENT_ROWS, -1.0)  # no row's rate is zeroed at a start
    no_mirror = np.zeros(MAX_EVENT_ROWS)  # every row's polynomial is formed
    ph = np.zeros(2, dtype=np.int64)
    sg = np.zeros(2)
    edge = 4.0 * F.EPS * (1.0 + par[L.P_A] + par[L.P_AA] + abs(z0))
    act = _active_states(par)
    y[L.X] = x0
    y[L.V] = v0
    y[L.Z] = z0
    th_b = th_b0
    th_a = th_a0
    cb = 0.0  # compensations of the phases' and the time's sums
    ca = 0.0
    ct = 0.0
    harmonic_forcing.set_forcing_state(par, th_b, th_a, y)
    _internal_force(par, f_int)
    ph[0], sg[0] = friction_contact.contact_start(par, y, f_int, frow, start_sliding)
    ph[1], sg[1] = hysteretic_spring.spring_start(par, y)
    t = 0.0
    n_ev = 0
    n_all = 0
    i_d = 0
    i_s = 0
    status = RUN_OK
    starting = True
    decided = -1  # the contact's slide-end row, while the law's new slide starts at zero
    n_rows = _assemble(par, ph, sg, f_int, M, rows, touch, ids, owner)
    na = act.shape[0]
    Mc = np.zeros((na, na))
    rows_c = np.zeros((MAX_EVENT_ROWS, na))
    yc = np.zeros(na)
    ycs = np.zeros(na)
    T = np.zeros((F.N_TERMS, na))
    pos = np.full(L.DIM, -1, dtype=np.int64)
    for i in range(na):
        pos[act[i]] = i
    rec = par[L.P_REC] != 0.0
    kp = 0  # the record's sample interval
    t_brk = np.inf
    y_old = np.zeros(L.DIM)
    if rec:
        record_forcing.set_record_piece(acc, 0, h_rec, y)
        t_brk = h_rec
        n_rows = _add_monitor(M, ph, rows, touch, ids, owner, n_rows)
        _orient(rows, n_rows, owner, y)
        _observe_point(par, M, y, 0.0, obs)
    n_mon = 0
    F.compress(M, rows, n_rows, act, Mc, rows_c)
    norm_m = F.matrix_norm(Mc, na)
    while t < t_end:
        for i in range(na):
            yc[i] = y[act[i]]
            y_old[act[i]] = y[act[i]]
        h_cap = min(F.STEP_NORM / max(norm_m, 1e-300), t_end - t, t_brk - t)
        nt = F.taylor_terms(Mc, na, yc, T, norm_m, h_cap)
        h = min(F.step_length(T, na, nt, norm_m), h_cap)
        out, s, k = F.earliest_exit(T, nt, rows_c, touch, n_rows, starting, h, root_tol, g,
                                    no_level, no_mirror, decided if starting else -1)
        if out == F.ROOT_BUDGET:
            status = RUN_ROOT_BUDGET
            break
        i_d = _sample_into(par, T, nt, act, t, s, dense_t, dense_buf, i_d, ph, sg, f_int, frow,
                           ys, ycs)
        i_s = _sample_into(par, T, nt, act, t, s, strobe_t, strobe_buf, i_s, ph, sg, f_int,
                           frow, ys, ycs)
        F.state_at(T, na, nt, s, yc)
        for i in range(na):
            y[act[i]] = yc[i]
        if rec:
            _observe_step(par, T, nt, pos, s, ph, sg, y_old, y, obs)
        if k < 0 and h == t_end - t:
            t = t_end
        elif k < 0 and h == t_brk - t:
            # a sample of the record: the forcing's state restarts from the samples
            kp += 1
            t = kp * h_rec
            ct = 0.0
            record_forcing.set_record_piece(acc, kp, h_rec, y)
            t_brk = (kp + 1) * h_rec if kp + 1 < acc.shape[0] else np.inf
            _observe_point(par, M, y, t, obs)
            if t_brk == np.inf and ph[0] == L.STICK:
                obs[OBS_RESTED] = 1.0  # at rest when the ground stops: for ever
                break
            starting = False
            continue
        else:
            inc = s - ct
            t_new = t + inc
            ct = (t_new - t) - inc
            t = t_new
        th_b, cb = harmonic_forcing.advance_phase(th_b, cb, par[L.P_OM], s)
        th_a, ca = harmonic_forcing.advance_phase(th_a, ca, par[L.P_OMA], s)
        harmonic_forcing.set_forcing_state(par, th_b, th_a, y)
        if k < 0:
            starting = False
            continue
        if owner[k] == MONITOR:  # an extremum of the total acceleration: no new phase
            _observe_point(par, M, y, t, obs)
            for i in range(L.DIM):
                rows[k, i] = -rows[k, i]
            for i in range(na):
                rows_c[k, i] = -rows_c[k, i]
            n_mon += 1
            decided = -1  # no new phase: the slide-end row is not at its start
            if n_mon >= max_events:
                status = RUN_EVENT_BUDGET
                break
            starting = True
            continue
        if rec:
            _observe_point(par, M, y, t, obs)  # the limit before the transition
        # an event: the owner's rule sets its next phase
        decided = -1
        if owner[k] == 0:
            ph[0], sg[0], code = friction_contact.contact_transition(par, ids[k], y, f_int,
                                                                     frow, edge)
            if ph[0] == L.SLIDE:
                decided = 0  # the contact's rows come first: its slide-end row is row 0
        else:
            ph[1], sg[1], code = hysteretic_spring.spring_transition(par, ids[k], y,
                                                                     ph[0] == L.SLIDE)
        n_all += 1
        if t >= t_rec:
            ev_buf = _grow(ev_buf, n_ev)
            ev_buf[n_ev, 0] = t
            ev_buf[n_ev, 1] = y[L.X]
            ev_buf[n_ev, 2] = y[L.V]
            ev_buf[n_ev, 3] = y[L.Z]
            ev_buf[n_ev, 4] = code
            n_ev += 1
        if n_all >= max_events:
            status = RUN_EVENT_BUDGET
            break
        n_rows = _assemble(par, ph, sg, f_int, M, rows, touch, ids, owner)
        if rec:
            _observe_point(par, M, y, t, obs)  # and the limit after it
            if t_brk == np.inf and ph[0] == L.STICK:
                obs[OBS_RESTED] = 1.0  # after the record the block sticks for ever
                break
            n_rows = _add_monitor(M, ph, rows, touch, ids, owner, n_rows)
            _orient(rows, n_rows, owner, y)
        F.compress(M, rows, n_rows, act, Mc, rows_c)
        norm_m = F.matrix_norm(Mc, na)
        starting = True
    if rec:
        obs[OBS_T_REST] = t
        _observe_point(par, M, y, t, obs)
    final[FIN_T] = t
    final[FIN_X] = y[L.X]
    final[FIN_V] = y[L.V]
    final[FIN_Z] = y[L.Z]
    final[FIN_CONTACT] = ph[0]
    final[FIN_SIGMA] = sg[0]
    final[FIN_SPRING] = ph[1]
    final[FIN_RHO] = sg[1]
    final[FIN_EVENTS] = n_all
    return status, n_ev, ev_buf, i_d, i_s


@njit(cache=True)
def _sample_into(par, T, nt, act, t0, s_hi, times, buf, i, ph, sg, f_int, frow, y, yc):
    """Samples at times in [t0, t0 + s_hi] from the step's series; the next index.

    Columns (x, v, z) for a section, and (x, v, z, r, f, sticking) for dense output,
    with the spring force r and the friction force f (the force that keeps the block
    on B while sticking, -eta sigma while sliding).
    """
    n = times.shape[0]
    while i < n and times[i] <= t0 + s_hi:
        F.state_at(T, act.shape[0], nt, max(times[i] - t0, 0.0), yc)
        for k in range(act.shape[0]):
            y[act[k]] = yc[k]
        buf[i, 0] = y[L.X]
        buf[i, 1] = y[L.V]
        buf[i, 2] = y[L.Z]
        if buf.shape[1] > 3:
            buf[i, 3] = _spring_force(par, y)
            if ph[0] == L.STICK:
                friction_contact.required_force_row(par, f_int, frow)
                buf[i, 4] = _dot(frow, y)
                buf[i, 5] = 1.0
            else:
                buf[i, 4] = -par[L.P_ETA] * sg[0]
                buf[i, 5] = 0.0
        i += 1
    return i
