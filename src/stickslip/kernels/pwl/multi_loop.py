"""The event loop of a linear N-DOF system with friction contacts, given as data.

The system is ``Mass q'' + C q' + K q = -Mass 1 a_g + sum_e g_e f_e``
(:mod:`multi_contacts`), driven by a recorded ground acceleration (linear between
samples, a zero sample appended, the ground at rest afterwards) or a harmonic ground
displacement ``amp sin(Omega tau + phase)``.  The augmented state is
``(q, v, F0, F1, 1)``: ``(G0, G1)`` the record's value and slope on the current
sample interval (reset from the samples at each, so nothing drifts), or
``(amp sin theta, amp cos theta)`` of the harmonic (reset from the phase at every
step), and the constant 1 that carries the kinetic forces.

Each phase (each contact stuck or sliding with a sign) is one linear autonomous
flow, stepped exactly by :mod:`flow`; its event rows are, for a stuck contact,
``F_s -+ lambda_e`` (it breaks loose) and, for a sliding one, ``sigma_e g_e . v``
(its slide ends; a touch counts: the law decides).  At the earliest exit (the
search of :func:`flow.earliest_exit`) every contact at rest is resolved together
(:func:`multi_contacts.resolve_event`); a contact departing from rest gets the
sign of its relative acceleration, and its slide-end row, which starts at zero,
is decided by how it leaves zero (:func:`flow.departure`).

After the record a run ends once every contact sticks for good
(:func:`multi_observe.rest_for_good`), else at ``t_end``.  Every loop is bounded:
``max_events`` transitions, ``max_steps`` steps, ``flow.ROOT_ITERATIONS`` per root,
the law's candidates (:data:`multi_contacts.MAX_CANDIDATES`).
"""

import math

import numpy as np
from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

# numpy's error model: no ZeroDivisionError branch after every division (every divisor
# here is non-zero for valid input: masses, Cholesky pivots, term counts)

from . import flow as F  # noqa: E402
from . import layout as L  # noqa: E402
from . import multi_contacts as MC  # noqa: E402
from . import multi_forms as MF  # noqa: E402
from . import multi_observe as MO  # noqa: E402
from .elements.harmonic_forcing import advance_phase  # noqa: E402
from .loop import _grow  # noqa: E402

RUN_OK = 0
RUN_EVENT_BUDGET = 2
RUN_ROOT_BUDGET = 3
RUN_DEGENERATE = 4  # dependent stuck rows, or no consistent set of the law at rest
RUN_TOO_MANY_AT_REST = 5  # more contacts at rest at one instant than the law takes
RUN_STEP_BUDGET = 6

# forcing kinds (fpar[FP_KIND])
RECORD = 0
HARMONIC = 1
FP_KIND, FP_H, FP_AMP, FP_OM, FP_PHASE = range(5)
N_FP = 5
# controls (ctl)
CT_T_END, CT_ROOT_TOL, CT_VTOL, CT_MAX_EVENTS, CT_MAX_STEPS, CT_MONITOR = range(6)
N_CT = 6
# event rows' kinds
ROW_SLIDE_END = 0
ROW_BREAK = 1
ROW_MONITOR = 2  # a quantity's rate (ctl[CT_MONITOR] = 1): its zeros end the step
N_EV_COLS = 4  # t, element, code (layout.EV_*), g_e . q


@njit(cache=True, error_model="numpy")
def _forcing_block(fpar):
    """(agc, 2 x 2 block): a_g = agc F0, and the flow of (F0, F1)."""
    fb = np.zeros((2, 2))
    if fpar[FP_KIND] == RECORD:
        fb[0, 1] = 1.0  # G0' = G1, G1' = 0
        return 1.0, fb
    om = fpar[FP_OM]
    fb[0, 1] = om  # (amp sin, amp cos)' = om (amp cos, -amp sin)
    fb[1, 0] = -om
    return -om * om, fb


@njit(cache=True, error_model="numpy")
def _set_piece(acc, k, h, y, F0):
    """(G0, G1) of sample interval k; zero once past the record."""
    if k + 1 < acc.shape[0]:
        y[F0] = acc[k]
        y[F0 + 1] = (acc[k + 1] - acc[k]) / h
    else:
        y[F0] = 0.0
        y[F0 + 1] = 0.0


@njit(cache=True, error_model="numpy")
def _event_rows(sysm, ph, stuck, n_s, lam, rows, touch, ev_el, ev_kind, mirror):
    """The event rows of the phase (``g > 0`` allowed); returns their count."""
    G, f_static, active = sysm[3], sysm[5], sysm[6]
    N = sysm[0].shape[0]
    V0, _, _, ONE, d = MC.state_layout(N)
    n = 0
    for a in range(n_s):  # F_s - lambda and F_s + lambda
        for sgn in (1.0, -1.0):
            for c in range(d):
                rows[n, c] = -sgn * lam[a, c]
            rows[n, ONE] += f_static[stuck[a]]
            touch[n] = False  # a tangential touch of the bound does not break it
            ev_el[n] = stuck[a]
            ev_kind[n] = ROW_BREAK
            mirror[n] = 2.0 * f_static[stuck[a]] if sgn < 0.0 else 0.0
            n += 1
    for e in range(ph.shape[0]):
        if active[e] and ph[e] != 0:
            for c in range(d):
                rows[n, c] = 0.0
            for i in range(N):
                rows[n, V0 + i] = ph[e] * G[e, i]
            touch[n] = True  # w touching 0 ends the slide: the law decides
            ev_el[n] = e
            ev_kind[n] = ROW_SLIDE_END
            mirror[n] = 0.0
            n += 1
    return n


@njit(cache=True, error_model="numpy")
def _rate_levels(rows, n_rows, M, y, lev):
    """lev[k]: the rounding level of row k's rate c . (M y) at y (64 eps sum |c| |M| |y|).

    A contact that departs from rest with its force on the bound (``F_k = F_s``) has
    a relative acceleration that vanishes but for this rounding: below it the rate is
    taken as zero, and the slide-end row is decided by its next derivatives.
    """
    d = y.shape[0]
    for k in range(n_rows):
        acc = 0.0
        for c in range(d):
            if rows[k, c] != 0.0:
                inner = 0.0
                for i in range(d):
                    inner += abs(M[c, i] * y[i])
                acc += abs(rows[k, c]) * inner
        lev[k] = 64.0 * F.EPS * acc


@njit(cache=True, error_model="numpy")
def _rows_clear(T, nt, rows, n_rows, mirror, h, root_tol):
    """Whether no event row can exit on [0, h]: each ``g(0) > sum_{k>=1} |g_k| h^k``
    (so ``g > 0`` on the whole step) by more than its rounding level and ``4 root_tol``
    times its rate and curvature bounds (no exit within a root tolerance either) --
    the outcome :func:`flow.earliest_exit` then has, without its root walks.  A mirrored
    row (``mirror[k] = c``: ``c - g`` of the row before) shares the sums."""
    d = T.shape[1]
    g0 = 0.0
    var = 0.0
    b1 = 0.0
    b2 = 0.0
    for r in range(n_rows):
        if mirror[r] != 0.0:
            g0 = mirror[r] - g0
        else:
            g0 = 0.0
            for c in range(d):
                g0 += rows[r, c] * T[0, c]
            var = 0.0
            b1 = 0.0
            b2 = 0.0
            hp = 1.0  # h^(k-2)
            for k in range(1, nt):
                acc = 0.0
                for c in range(d):
                    acc += rows[r, c] * T[k, c]
                a = abs(acc)
                if k >= 2:
                    b2 += k * (k - 1) * a * hp
                    hp *= h
                b1 += k * a * (hp if k >= 2 else 1.0)
                var += a * (hp * h if k >= 2 else h)
        scale = abs(g0) + var
        margin = 64.0 * F.EPS * scale + 4.0 * root_tol * (b1 + math.sqrt(b2 * scale))
        if not g0 - var * (1.0 + 1e-12) > margin:
            return False
    return True


@njit(cache=True, error_model="numpy")
def _record_events(sysm, t, y, ph, new_ph, ev_buf, n_ev, n_stick):
    """Append the events of a transition ph -> new_ph; returns (ev_buf, n_ev)."""
    G, active = sysm[3], sysm[6]
    N = sysm[0].shape[0]
    for e in range(ph.shape[0]):
        if not active[e]:
            continue
        if ph[e] != 0 and new_ph[e] == 0:
            code = L.EV_STICK_START
            n_stick[e] += 1
        elif ph[e] == 0 and new_ph[e] != 0:
            code = L.EV_STICK_END
        elif ph[e] != 0 and new_ph[e] == -ph[e]:
            code = L.EV_REVERSAL
        else:
            continue
        disp = 0.0
        for i in range(N):
            disp += G[e, i] * y[i]
        ev_buf = _grow(ev_buf, n_ev)
        ev_buf[n_ev, 0] = t
        ev_buf[n_ev, 1] = e
        ev_buf[n_ev, 2] = code
        ev_buf[n_ev, 3] = disp
        n_ev += 1
    return ev_buf, n_ev


@njit(cache=True, error_model="numpy")
def _add_monitors(M, qrows, n_q, y, rows, touch, ev_el, ev_kind, mirror, n):
    """The quantities' rates ``qrows[j] M`` as rows that change no phase, each turned
    to start >= 0 at y (the walk's alternative: each zero ends the step)."""
    d = y.shape[0]
    for j in range(n_q):
        val = 0.0
        for c in range(d):
            acc = 0.0
            for a in range(d):
                acc += qrows[j, a] * M[a, c]
            rows[n, c] = acc
            val += acc * y[c]
        if val < 0.0:
            for c in range(d):
                rows[n, c] = -rows[n, c]
        touch[n] = False  # a touch of the rate is an inflection
        ev_el[n] = j
        ev_kind[n] = ROW_MONITOR
        mirror[n] = 0.0
        n += 1
    return n


@njit(cache=True, error_model="numpy")
def _phase_setup(sysm, agc, fb, outm, ph, ph_buf, M, lam, work, rows, touch, ev_el,
                 ev_kind, mirror, qrows, monitor, y):
    """Assemble the phase ph: (ok, n_s, n_rows); ph_buf[0] holds the stuck list."""
    stuck = ph_buf[0]
    n_s = MC.stuck_list(ph, sysm[6], stuck)
    if not MC.assemble_phase(sysm, agc, fb, ph, stuck, n_s, M, lam, work):
        return False, n_s, 0
    n_rows = _event_rows(sysm, ph, stuck, n_s, lam, rows, touch, ev_el, ev_kind, mirror)
    MO.output_rows(outm, M, agc, sysm[0].shape[0], qrows)
    if monitor:
        n_rows = _add_monitors(M, qrows, outm[3].shape[0], y, rows, touch, ev_el, ev_kind,
                               mirror, n_rows)
    return True, n_s, n_rows


@njit(cache=True, error_model="numpy")
def run_multi_contact_kernel(sysm, frc, outm, cert, y, ctl, ev_buf, dense_t, dense_buf, res):
    """Run the N-DOF friction system from tau = 0 (state y) to rest or ``ctl[CT_T_END]``.

    ``sysm = (mass, K, C, G, f_kin, f_static, active, flags)`` (``flags[0]``: C is not
    zero); ``frc = (acc, fpar)``: the record's dimensionless samples with a zero
    appended (``fpar[FP_H]`` apart) or the harmonic's ``FP_AMP, FP_OM, FP_PHASE``;
    ``outm = (Dq, Dv, Da, dg, group, kinds, idx, coef, start)`` the output quantities
    (their matrices, groups, and non-zero terms: :func:`multi_observe.observe_step`);
    ``cert`` the rest certificate's constants (:func:`multi_observe.rest_for_good`);
    ``y`` the augmented start (q, v set; overwritten by the end state); ``ctl`` the
    controls (``CT_*``).  Events go into ``ev_buf`` (``N_EV_COLS``, doubled as needed), samples
    at the sorted ``dense_t`` into ``dense_buf``; ``res = (obs, e_fric, peaks, peak_t,
    n_stick, ph_out)`` gets the observations.

    Returns ``(status, n_events_stored, ev_buf, n_dense)``.
    """
    mass, G = sysm[0], sysm[3]
    acc, fpar = frc
    obs, e_fric, peaks, peak_t, n_stick, ph_out = res
    N = mass.shape[0]
    n_c = G.shape[0]
    V0, F0, F1, ONE, d = MC.state_layout(N)
    agc, fb = _forcing_block(fpar)
    t_end, root_tol, vtol = ctl[CT_T_END], ctl[CT_ROOT_TOL], ctl[CT_VTOL]
    max_events, max_steps = ctl[CT_MAX_EVENTS], ctl[CT_MAX_STEPS]
    rec = fpar[FP_KIND] == RECORD
    h_rec = fpar[FP_H]
    monitor = ctl[CT_MONITOR] != 0.0
    n_max_rows = 2 * n_c + 1 + (outm[3].shape[0] if monitor else 0)
    M = np.zeros((d, d))
    lam = np.zeros((max(n_c, 1), d))
    work = (np.zeros((max(n_c, 1), max(n_c, 1))), np.zeros((max(n_c, 1), N)),
            np.zeros((N, N)), np.zeros(N))
    rows = np.zeros((n_max_rows, d))
    touch = np.zeros(n_max_rows, dtype=np.bool_)
    ev_el = np.zeros(n_max_rows, dtype=np.int64)
    ev_kind = np.zeros(n_max_rows, dtype=np.int64)
    lev = np.zeros(n_max_rows)
    mirror = np.zeros(n_max_rows)
    n_q = peaks.shape[0]
    qrows = np.zeros((max(n_q, 1), d))
    ph_buf = np.zeros((1, max(n_c, 1)), dtype=np.int64)
    stuck = ph_buf[0]
    T = np.zeros((F.N_TERMS, d))
    g = np.zeros(F.N_TERMS)
    gq = np.zeros(F.N_TERMS)
    dq = np.zeros(F.N_TERMS)
    U = np.zeros((3, d))
    owork = (gq, dq, U, np.zeros((F.N_TERMS, N)), np.zeros(3 * N + 1))
    terms = (outm[5], outm[6], outm[7], outm[8])
    conv = np.zeros(2 * F.N_TERMS)
    ubuf = np.zeros((F.N_TERMS, N))
    y_old = np.zeros(d)
    ys = np.zeros(d)
    q_inf = np.zeros(N)
    ph = np.zeros(n_c, dtype=np.int64)
    new_ph = np.zeros(n_c, dtype=np.int64)
    broken = np.zeros(n_c, dtype=np.bool_)
    # a whole sample interval's energies by its phase's forms (multi_forms)
    fcache = MF.new_cache(N)
    fmeta, fJ, fQ = fcache[0], fcache[1], fcache[2]
    f_kin, active = sysm[4], sysm[6]
    damped = sysm[7][0] != 0.0
    n_act = 0
    for e in range(n_c):
        if active[e]:
            n_act += 1
    at_sample = False
    y[ONE] = 1.0
    th = fpar[FP_PHASE]
    cth = 0.0
    t_brk = np.inf
    kp = 0
    if rec:
        _set_piece(acc, 0, h_rec, y, F0)
        t_brk = h_rec if acc.shape[0] > 1 else np.inf
    else:
        y[F0] = fpar[FP_AMP] * math.sin(th)
        y[F1] = fpar[FP_AMP] * math.cos(th)
    # the start: contacts moving keep their sign, those at rest are resolved together
    for e in range(n_c):
        w = 0.0
        for i in range(N):
            w += G[e, i] * y[V0 + i]
        ph[e] = 0 if abs(w) <= vtol else (1 if w > 0.0 else -1)
    status = RUN_OK
    law = MC.resolve_event(sysm, y, agc * y[F0], vtol, ph, broken, new_ph)
    n_ev = 0
    t = 0.0
    i_d = 0
    if law != MC.LAW_OK:
        status = RUN_TOO_MANY_AT_REST if law == MC.LAW_TOO_MANY else RUN_DEGENERATE
        return status, n_ev, ev_buf, i_d
    ev_buf, n_ev = _record_events(sysm, 0.0, y, ph, new_ph, ev_buf, n_ev, n_stick)
    for e in range(n_c):
        ph[e] = new_ph[e]
    ok, n_s, n_rows = _phase_setup(sysm, agc, fb, outm, ph, ph_buf, M, lam, work, rows,
                                   touch, ev_el, ev_kind, mirror, qrows, monitor, y)
    if not ok:
        return RUN_DEGENERATE, n_ev, ev_buf, i_d
    slot = MF.phase_slot(fcache, ph)
    _rate_levels(rows, n_rows, M, y, lev)
    MO.observe_point(qrows, y, 0.0, peaks, peak_t)
    norm_m = F.matrix_norm(M, d)
    starting = True
    ct = 0.0
    n_all = 0
    n_steps = 0
    rested = False
    group = outm[4]
    while t < t_end:
        n_steps += 1
        if n_steps > max_steps:
            status = RUN_STEP_BUDGET
            break
        for i in range(d):
            y_old[i] = y[i]
        h_cap = min(F.STEP_NORM / max(norm_m, 1e-300), t_end - t, t_brk - t)
        nt = MC.series_terms(M, N, y, T, norm_m, h_cap)
        h = min(F.step_length(T, d, nt, norm_m), h_cap)
        if not starting and _rows_clear(T, nt, rows, n_rows, mirror, h, root_tol):
            out, s, k = F.NO_EXIT, h, -1  # every row proven above zero on the step
        else:
            out, s, k = F.earliest_exit(T, nt, rows, touch, n_rows, starting, h, root_tol,
                                        g, lev, mirror)
        if out == F.ROOT_BUDGET:
            status = RUN_ROOT_BUDGET
            break
        if i_d < dense_t.shape[0] and dense_t[i_d] <= t + s:  # (a call costs: only if due)
            i_d = MO.sample_into(T, nt, t, s, dense_t, dense_buf, i_d, M, lam, ph, sysm,
                                 stuck, agc, ys)
        okw, zeros = MO.observe_step(M, T, nt, s, t, qrows, terms, agc, root_tol, peaks,
                                     peak_t, owork, not monitor)
        obs[MO.OBS_N_ZEROS] += zeros
        if not okw:
            status = RUN_ROOT_BUDGET
            break
        MC.series_state(T, d, nt, s, y)
        whole = at_sample and k < 0 and h == t_brk - t  # from sample to sample
        at_sample = False
        if whole and fmeta[slot, 1] == MF.SLOT_COUNTING:
            MF.count_interval(fcache, slot, M, h_rec, sysm)
        if whole and fmeta[slot, 1] == MF.SLOT_BUILT:
            MF.interval_energies(fJ, fQ, slot, damped, agc, y_old, obs)
            if n_s < n_act:
                MF.friction_energies(G, f_kin, active, ph, y_old, y, e_fric)
            obs[MO.OBS_N_FORMS] += 1
        else:
            MO.step_energies(sysm, agc, T, nt, s, ph, y_old, y, obs, e_fric, conv, ubuf)
        if k < 0 and h == t_end - t:
            t = t_end
            break
        if k < 0 and h == t_brk - t:
            # a sample of the record: the forcing restarts from the samples
            kp += 1
            t = kp * h_rec
            ct = 0.0
            _set_piece(acc, kp, h_rec, y, F0)
            t_brk = (kp + 1) * h_rec if kp + 1 < acc.shape[0] else np.inf
            MO.observe_point(qrows, y, t, peaks, peak_t)
            starting = False
            at_sample = True
            if t_brk == np.inf and MO.rest_for_good(sysm, cert, y, lam, stuck, n_s, qrows,
                                                    peaks, group, q_inf):
                rested = True
                break
            continue
        inc = s - ct
        t_new = t + inc
        ct = (t_new - t) - inc
        t = t_new
        if not rec:
            th, cth = advance_phase(th, cth, fpar[FP_OM], s)
            y[F0] = fpar[FP_AMP] * math.sin(th)
            y[F1] = fpar[FP_AMP] * math.cos(th)
        if k < 0:
            starting = False
            if rec and t_brk == np.inf and MO.rest_for_good(sysm, cert, y, lam, stuck, n_s,
                                                            qrows, peaks, group, q_inf):
                rested = True
                break
            continue
        if ev_kind[k] == ROW_MONITOR:  # an extremum of a quantity: no new phase
            MO.observe_point(qrows, y, t, peaks, peak_t)
            for c in range(d):
                rows[k, c] = -rows[k, c]
            obs[MO.OBS_N_ZEROS] += 1
            if obs[MO.OBS_N_ZEROS] >= max_events:
                status = RUN_EVENT_BUDGET
                break
            starting = True
            continue
        # an event: every contact at rest is resolved together
        for e in range(n_c):
            broken[e] = False
        if ev_kind[k] == ROW_BREAK:
            broken[ev_el[k]] = True
        law = MC.resolve_event(sysm, y, agc * y[F0], vtol, ph, broken, new_ph)
        if law != MC.LAW_OK:
            status = RUN_TOO_MANY_AT_REST if law == MC.LAW_TOO_MANY else RUN_DEGENERATE
            break
        ev_buf, n_ev = _record_events(sysm, t, y, ph, new_ph, ev_buf, n_ev, n_stick)
        for e in range(n_c):
            ph[e] = new_ph[e]
        n_all += 1
        ok, n_s, n_rows = _phase_setup(sysm, agc, fb, outm, ph, ph_buf, M, lam, work, rows,
                                       touch, ev_el, ev_kind, mirror, qrows, monitor, y)
        if not ok:
            status = RUN_DEGENERATE
            break
        slot = MF.phase_slot(fcache, ph)
        _rate_levels(rows, n_rows, M, y, lev)
        MO.observe_point(qrows, y, t, peaks, peak_t)  # the limit after the transition
        if n_all >= max_events:
            status = RUN_EVENT_BUDGET
            break
        norm_m = F.matrix_norm(M, d)
        starting = True
        if rec and t_brk == np.inf and MO.rest_for_good(sysm, cert, y, lam, stuck, n_s,
                                                        qrows, peaks, group, q_inf):
            rested = True
            break
    MO.observe_point(qrows, y, t, peaks, peak_t)
    obs[MO.OBS_T_REST] = t
    obs[MO.OBS_RESTED] = 1.0 if rested else 0.0
    obs[MO.OBS_N_EVENTS] = n_all
    obs[MO.OBS_N_STEPS] = n_steps
    for e in range(n_c):
        ph_out[e] = ph[e]
    if rested and i_d < dense_t.shape[0]:
        i_d = _free_tail(sysm, agc, M, lam, ph, stuck, norm_m, y, t, dense_t, dense_buf, i_d,
                         max_steps, T, ys)
    return status, n_ev, ev_buf, i_d


@njit(cache=True, error_model="numpy")
def _free_tail(sysm, agc, M, lam, ph, stuck, norm_m, y0, t0, dense_t, dense_buf, i_d,
               max_steps, T, ys):
    """Samples after the rest for good: the all-stuck flow, no event can occur."""
    d = y0.shape[0]
    N = sysm[0].shape[0]
    y = y0.copy()
    t = t0
    t_last = dense_t[dense_t.shape[0] - 1]
    for _ in range(int(max_steps)):
        if i_d >= dense_t.shape[0]:
            break
        h_cap = min(F.STEP_NORM / max(norm_m, 1e-300), t_last - t)
        nt = MC.series_terms(M, N, y, T, norm_m, h_cap)
        h = min(F.step_length(T, d, nt, norm_m), h_cap)
        i_d = MO.sample_into(T, nt, t, h, dense_t, dense_buf, i_d, M, lam, ph, sysm, stuck,
                             agc, ys)
        F.state_at(T, d, nt, h, y)
        t = t + h if h < t_last - t else t_last
    return i_d
