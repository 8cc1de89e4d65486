"""Event-driven driver: chains the exact phases and writes only what is asked.

Time is carried as (whole forcing periods ``k``, reduced phase ``theta``) and
each phase works in its own local time, so a run of 10**6 forcing periods keeps
event times and states as accurate as the first period.

Every output goes into a caller-preallocated buffer, bundled in
:data:`Outputs`; a buffer of length 0 means "not requested" and costs nothing
but a comparison.  The event and slide-end buffers may grow inside the kernel
(doubling, up to ``max_store`` rows), so one pass serves any number of events.
"""

import math
from collections import namedtuple

import numpy as np
from .cache import configure as _configure_cache
from .cache import INNER, OUTER, plain_types, python_entry

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit, prange  # noqa: E402

from .phases import (  # noqa: E402
    SLIDE_BUDGET,
    SLIDE_DEGENERATE,
    SLIDE_HORIZON,
    SLIDE_TOUCH,
    TWO_PI,
    slide_end_time,
    slide_state,
    slide_state_trig,
    stick_end_phase,
    wrap_phase,
)

# Event codes (exported as stickslip.EVENT_KINDS).
EV_STICK_START = 0
EV_STICK_END = 1
EV_REVERSAL = 2
#: Event names indexed by code (a tuple of literals: numba indexes it at run time).
EVENT_NAMES = ("stick_start", "stick_end", "reversal")

# Run status codes (exported as stickslip.RUN_STATUS).
RUN_OK = 0  # reached the horizon
RUN_STUCK_FOREVER = 1  # reached the horizon in a sticking phase that never ends
RUN_EVENT_BUDGET = 2  # stopped: more events than max_events
RUN_ROOT_BUDGET = 3  # stopped: a sliding phase exhausted its safe-step budget
RUN_DEGENERATE = 4  # stopped: v_rel = 0 identically (a = 0 and the block at rest off the diamond)
RUN_BAD_INPUT = 5  # stopped before starting: parameters outside the model

PHASE_STICK = 0
PHASE_SLIDE = 1

# Fields of the final-state buffer.
(FINAL_T, FINAL_X, FINAL_V, FINAL_PHASE, FINAL_SIGN, FINAL_EVENTS, FINAL_EVALS,
 FINAL_LAST_SLIDE_END_X, FINAL_LAST_SLIDE_END_CODE, FINAL_MAX_ABS_SLIDE_END_X) = range(10)
N_FINAL = 10

#: The horizon and the recording window of a run.  ``k_*`` are whole forcing
#: periods, ``th_*`` phases in [0, 2 pi), both counted from forcing phase 0
#: (so ``k = 0, th = th_start`` is tau = 0); ``st_phase`` is the forcing phase
#: of the stroboscopic section.
Window = namedtuple("Window", ["k_end", "th_end", "k_rec", "th_rec", "st_phase"])

#: The output buffers of a run (float64 arrays; length 0 = not requested):
#:
#: * ``events (n, 4)``: (t, x, v, code) of the events in the window;
#: * ``slide_ends (m, 3)``: (t, x, code) of the slide ends in the window;
#: * ``strobe (p, 2)``: stroboscopic samples (x, v) from the window start;
#: * ``dense_t (q,)`` sorted absolute sample times and ``dense (q, 3)`` the
#:   (x, v, sticking) there;
#: * ``jacobian (p, 2, 2)``: tangent map (d(x, v) at sample i) / (d(x, v) at
#:   sample i - 1) of the stroboscopic map, through the phases' fundamental
#:   matrices and the events' saltation matrices; entry 0 maps from tau = 0 (or
#:   from the first event in the window) and is not a period map;
#: * ``counts (p, 3)``: per recorded period (ending at sample i) stick starts,
#:   reversals and time spent sticking;
#: * ``final (10,)``: final t, x, v, phase, sliding sign, number of events,
#:   v_rel evaluations, x and code of the last slide end (NaN, -1 if none), and
#:   the largest |x| at a slide end inside the window (NaN if none).
Outputs = namedtuple("Outputs", ["events", "slide_ends", "strobe", "dense_t", "dense",
                                 "jacobian", "counts", "final"])

#: Model constants shared by every phase of a run.
Model = namedtuple("Model", ["a", "om", "eta", "alpha", "a_om", "a_om2"])


@plain_types
@njit(**INNER)
def _phase_flow_trig(phase, s, sin_s, cos_s, J):
    """Apply the fundamental matrix of a phase over local time ``s`` to J (in place).

    Sliding: x'' + x = const, so (dx, dv) rotates: [[cos s, sin s], [-sin s, cos s]]
    (``sin_s, cos_s`` given).  Sticking: dv = 0 (collapsed at the start) and dx
    is constant: [[1, s], [0, 1]].
    """
    if phase == PHASE_SLIDE:
        for j in range(2):
            p = J[0, j]
            q = J[1, j]
            J[0, j] = cos_s * p + sin_s * q
            J[1, j] = -sin_s * p + cos_s * q
    else:
        for j in range(2):
            J[0, j] = J[0, j] + s * J[1, j]


@plain_types
@njit(**INNER)
def _phase_flow(phase, s, J):
    """:func:`_phase_flow_trig` with fresh trig of ``s``."""
    _phase_flow_trig(phase, s, math.sin(s), math.cos(s), J)


@plain_types
@njit(**INNER)
def _grow(buf, n, max_store):
    """``buf`` with room for row ``n``: doubled (at most ``max_store`` rows) when full.

    A buffer of length 0 (not requested) never grows; past ``max_store`` rows
    the caller keeps counting without storing.
    """
    cap = buf.shape[0]
    if n < cap or cap == 0 or cap >= max_store:
        return buf
    # (conditional expressions for min and max in the kernels: each builtin min/max
    # on a new type compiles an overload of its own; Python's min(a, b) is
    # ``b if b < a else a``, max(a, b) ``b if b > a else a``, NaN included)
    new = np.empty((max_store if max_store < 2 * cap else 2 * cap, buf.shape[1]))
    # an explicit copy: the slice assignment ``new[:cap] = buf`` compiles numba's
    # shape-mismatch error message (string formatting), seconds of compile time
    for i in range(cap):
        for j in range(buf.shape[1]):
            new[i, j] = buf[i, j]
    return new


@plain_types
@njit(**INNER)
def grow_buffers(ev_buf, se_buf, n_ev, n_se, max_store):
    """Both event buffers with room for one more row, and the row counts to grow at.

    Called by the drivers' outer loops only: an array variable reassigned inside an
    event loop would be reference-counted (an atomic operation) on every event, so the
    inner loop leaves to grow a full buffer before the next event.  A count of -1:
    never grow (the buffer was not requested, or holds ``max_store`` rows).
    """
    ev_buf = _grow(ev_buf, n_ev, max_store)
    se_buf = _grow(se_buf, n_se, max_store)
    ev_cap = ev_buf.shape[0] if 0 < ev_buf.shape[0] < max_store else -1
    se_cap = se_buf.shape[0] if 0 < se_buf.shape[0] < max_store else -1
    return ev_buf, se_buf, ev_cap, se_cap


#: One phase as the sampler sees it: its kind, its start (forcing period
#: ``k0``, phase ``th0``, absolute time ``tau0``), its length ``s_len``, the
#: state at its start, the sliding sign and, while sticking, ``lam = x - x_B``.
Span = namedtuple("Span", ["phase", "k0", "th0", "tau0", "s_len", "x0", "v0", "sig", "lam"])

#: Progress of the sampler: stroboscopic and dense samples written, and the
#: absolute time of the next pending sample (``inf`` when none is left).
Cursor = namedtuple("Cursor", ["n_st", "i_dense", "t_next"])


@plain_types
@njit(**INNER)
def _state_in_phase(span, s, th, md):
    """(x, v) at local time ``s`` of a phase (``th``: the forcing phase there)."""
    if span.phase == PHASE_STICK:
        return md.a * math.sin(th) + span.lam, md.a_om * math.cos(th)
    return slide_state(s, span.sig, span.x0, span.v0, md.eta)


@plain_types
@njit(**INNER)
def _strobe_samples(span, is_last, slack, md, win, st_k_first, n_st, st_buf, jac_buf, cnt_buf,
                    J, cnt):
    """Stroboscopic samples (with their tangent maps and counts) inside one phase.

    Returns the new sample count, the local time ``s_anchor`` up to which J
    has been advanced, and the absolute time of the next pending sample.
    """
    om = md.om
    st_phase = win.st_phase
    s_anchor = 0.0
    n = span.k0 if st_phase >= span.th0 else span.k0 + 1
    if n < st_k_first:
        n = st_k_first
    while n_st < st_buf.shape[0]:
        s = ((n - span.k0) * TWO_PI + st_phase - span.th0) / om
        if s > span.s_len + slack or (s == span.s_len and not is_last):
            return n_st, s_anchor, span.tau0 + s
        if s > span.s_len:
            s = span.s_len
        st_buf[n_st, 0], st_buf[n_st, 1] = _state_in_phase(span, s, st_phase, md)
        if jac_buf.shape[0] > 0:
            _phase_flow(span.phase, s - s_anchor, J)
            s_anchor = s
            for i in range(2):
                for j in range(2):
                    jac_buf[n_st, i, j] = J[i, j]
            # restart from the identity on the phase's state space: while
            # sticking, v is slaved to the support, so only dx survives.
            J[0, 0] = 1.0
            J[0, 1] = 0.0
            J[1, 0] = 0.0
            J[1, 1] = 1.0 if span.phase == PHASE_SLIDE else 0.0
        if cnt_buf.shape[0] > 0:
            for i in range(3):
                cnt_buf[n_st, i] = cnt[i]
                cnt[i] = 0.0
        n_st += 1
        n += 1
    return n_st, s_anchor, math.inf


@plain_types
@njit(**INNER)
def _dense_samples(span, is_last, slack, md, i_dense, dense_t, dense_buf):
    """Dense samples inside one phase; returns the new index and the next pending time."""
    while i_dense < dense_t.shape[0]:
        s = dense_t[i_dense] - span.tau0
        if s > span.s_len + slack or (s == span.s_len and not is_last):
            return i_dense, dense_t[i_dense]
        if s > span.s_len:
            s = span.s_len
        if s < 0.0:
            s = 0.0  # rounding of tau0 for a sample on a phase boundary
        th = span.th0 + md.om * s
        dense_buf[i_dense, 0], dense_buf[i_dense, 1] = _state_in_phase(span, s, th, md)
        dense_buf[i_dense, 2] = 1.0 if span.phase == PHASE_STICK else 0.0
        i_dense += 1
    return i_dense, math.inf


@plain_types
@njit(**INNER)
def _sample_phase(span, is_last, md, win, st_k_first, cur, st_buf, dense_t, dense_buf, jac_buf,
                  cnt_buf, J, cnt):
    """Write the stroboscopic and dense samples that fall inside one phase.

    Samples at the phase's start belong to it; samples at its end belong to
    the next phase, except for the last phase, which also owns its end point.
    With tangent output requested, ``J`` (the tangent map since the previous
    sample) is stored at each sample and restarted from the identity.
    Returns the new :data:`Cursor` and the local time ``s_anchor`` up to which
    J has been advanced, so the driver calls this only for phases that hold a
    sample (:func:`_sample_due`).

    The buffers come as arguments, not in the :data:`Outputs` bundle: numba
    lends arguments to a callee, while every array taken out of a bundle is
    reference-counted (an atomic operation) on each call.
    """
    # The last phase owns the horizon; a sample requested exactly at t_end can
    # land a rounding error past it (tau0 + s_len and t_end come by different
    # roundings), so it gets a few ulps of slack.
    slack = 8.0 * 2.220446049250313e-16 * (abs(span.tau0) + span.s_len) if is_last else 0.0
    n_st = cur.n_st
    s_anchor = 0.0
    t_next = math.inf
    if st_buf.shape[0] > n_st:
        n_st, s_anchor, t_next = _strobe_samples(span, is_last, slack, md, win, st_k_first,
                                                 n_st, st_buf, jac_buf, cnt_buf, J, cnt)
    i_dense = cur.i_dense
    if dense_t.shape[0] > i_dense:
        i_dense, t_dense = _dense_samples(span, is_last, slack, md, i_dense, dense_t, dense_buf)
        t_next = t_dense if t_dense < t_next else t_next  # min(t_next, t_dense)
    return Cursor(n_st, i_dense, t_next), s_anchor


@plain_types
@njit(**INNER)
def _sample_due(tau0, s_len, t_next):
    """Whether the phase [tau0, tau0 + s_len] may hold the next sample at ``t_next``.

    Generous (1e-9 relative) against the different roundings of the two
    times: :func:`_sample_phase` makes the exact decision.
    """
    return t_next <= tau0 + s_len + 1e-9 * (1.0 + abs(tau0) + s_len)


@plain_types
@njit(**INNER)
def _start_phase(md, x0, v0, th_start, sin_t, cos_t, sig_start):
    """Phase and sliding sign at tau = 0 from v_rel(0) and f_req(0).

    Default rule: stick iff v_rel = 0 and |f_req| <= 1 (and the sticking phase
    lasts); ``sig_start = +-1`` starts sliding in that direction when v_rel = 0.
    """
    w = v0 - md.a_om * cos_t
    f0 = x0 - md.a_om2 * sin_t
    if w == 0.0 and sig_start != 0.0:
        return PHASE_SLIDE, sig_start
    if w == 0.0 and abs(f0) <= 1.0:
        dth, b, _, _ = stick_end_phase(th_start, sin_t, cos_t, x0 - md.a * sin_t, md.alpha)
        if dth == 0.0:
            return PHASE_SLIDE, -b  # on |f_req| = 1 moving outward: sliding starts at once
        return PHASE_STICK, 0.0
    if w == 0.0:
        return PHASE_SLIDE, -1.0 if f0 > 0.0 else 1.0
    return PHASE_SLIDE, 1.0 if w > 0.0 else -1.0


@python_entry  # (called from Python by tests only)
@plain_types
@njit(**INNER)
def _slide_end_event(md, th, sin_th, cos_th, x, sig, touch):
    """Classify the end of a sliding phase at phase ``th`` (v_rel = 0 there).

    Returns the event code, the new sliding sign (0 while sticking) and the
    closed-form end of the sticking phase it starts (advance, boundary, sin
    and cos of the end phase; unused otherwise).
    """
    f_req = x - md.a_om2 * sin_th
    if touch or abs(f_req) <= md.eta:
        lam = x - md.a * sin_th
        dth, b, s_e, c_e = stick_end_phase(th, sin_th, cos_th, lam, md.alpha)
        if dth == 0.0:
            # eta = 1 with f_req on +-1 moving outward: no sticking.
            return EV_REVERSAL, -b, dth, b, s_e, c_e
        return EV_STICK_START, 0.0, dth, b, s_e, c_e
    return EV_REVERSAL, -1.0 if f_req > 0.0 else 1.0, 0.0, 0.0, 0.0, 0.0


@plain_types
@njit(**INNER, inline='always')
def _break_loose(md, k, th, lam, dth, b, sin_e, cos_e, s_rest, J, want_jac):
    """End of a sticking phase (closed form): |f_req| reaches ``b = +-1`` after ``dth``.

    Returns the new period, phase, state and sliding sign; with ``want_jac``
    advances J over the rest ``s_rest`` of the phase and applies the
    saltation at ``|f_req| = 1``: ``dv += -b (1 - eta) / (alpha Om cos th) dx``.
    """
    dk, th = wrap_phase(th + dth)
    if want_jac:
        _phase_flow(PHASE_STICK, s_rest, J)
        rate = md.alpha * md.om * cos_e
        if rate != 0.0:
            kfac = -b * (1.0 - md.eta) / rate
            J[1, 0] += kfac * J[0, 0]
            J[1, 1] += kfac * J[0, 1]
    return k + dk, th, md.a * sin_e + lam, md.a_om * cos_e, -b


@plain_types
@njit(**INNER)
def _slide_end_saltation(md, code, x, sin_th, sig_old, sig, J):
    """Tangent map across the event that ends a sliding phase (in place on J).

    Sliding -> sticking collapses the velocity perturbation; a reversal scales
    it by ``z''+ / z''-`` with ``z'' = -eta sig - f_req``.
    """
    if code == EV_STICK_START:
        J[1, 0] = 0.0
        J[1, 1] = 0.0
        return
    f_req = x - md.a_om2 * sin_th
    zm = -md.eta * sig_old - f_req
    zp = -md.eta * sig - f_req
    if zm != 0.0:
        J[1, 0] *= zp / zm
        J[1, 1] *= zp / zm


@plain_types
@njit(**INNER, inline='always')
def _slide_to_event(md, k, th, x, v, sig, s_end, touch, sin_s, cos_s, sin_e, cos_e, s_anchor,
                    J, want_jac):
    """End of a sliding phase of length ``s_end`` (found by the root search).

    ``sin_s, cos_s`` are the trig of ``s_end``, ``sin_e, cos_e`` that of the
    forcing phase there.  Returns the new period, phase, state, the event
    code, the new sliding sign and the closed-form end of the sticking phase
    it may start (:func:`_slide_end_event`); with ``want_jac`` advances J from
    ``s_anchor`` and applies the event's saltation.
    """
    x, v = slide_state_trig(sin_s, cos_s, sig, x, v, md.eta)
    if want_jac:
        if s_anchor == 0.0:
            _phase_flow_trig(PHASE_SLIDE, s_end, sin_s, cos_s, J)
        else:
            _phase_flow(PHASE_SLIDE, s_end - s_anchor, J)
    dk, th = wrap_phase(th + md.om * s_end)
    # The event *is* v_rel = 0: put v on the support's velocity (the
    # difference is below root_tol * |v_rel'|).
    v = md.a_om * cos_e
    code, sig_new, dth, b, s_e, c_e = _slide_end_event(md, th, sin_e, cos_e, x, sig, touch)
    if want_jac:
        _slide_end_saltation(md, code, x, sin_e, sig, sig_new, J)
    return k + dk, th, x, v, code, sig_new, dth, b, s_e, c_e


@plain_types
@njit(**INNER)
def _abs_time(k, th, th_start, om):
    """Absolute time tau of forcing period ``k``, phase ``th`` (runs start at ``th_start``)."""
    return ((k * TWO_PI - th_start) + th) / om


@plain_types
@njit(**OUTER, nogil=True)  # (run_batch_serial runs one point through it, GIL released)
def run_point(a, om, eta, x0, v0, th_start, sig_start, win, root_tol, max_events, max_store,
              out):
    """Simulate one parameter point from tau = 0 to the horizon.

    Parameters
    ----------
    a, om, eta : float
        Dimensionless amplitude, frequency ratio, kinetic/static ratio.
    x0, v0 : float
        Initial state at tau = 0.
    th_start : float
        Forcing phase at tau = 0, in [0, 2 pi) (the base is ``a sin(Omega tau + th_start)``).
    sig_start : float
        0 for the default start rule (stick iff v_rel = 0 and |f_req| <= 1);
        +1/-1 to start sliding in that direction when v_rel(0) = 0, as a
        state reached at the end of a sliding phase would.
    win : Window
        Horizon and recording window; events, slide ends and stroboscopic
        samples before ``(k_rec, th_rec)`` are not stored.
    root_tol : float
        Tolerance of sliding end times (phase-local time).
    max_events : int
        Event budget; the run stops with RUN_EVENT_BUDGET past it.
    max_store : int
        Largest number of rows the event and slide-end buffers may grow to
        (their initial length when it is not larger: no growth).
    out : Outputs
        The output buffers.

    Returns
    -------
    status : int
        One of the RUN_* codes.
    n_ev, n_se, n_st, n_dense : int
        Entries written into each buffer (``n_ev`` and ``n_se`` count all
        events in the window even past the buffer's length, so a caller can
        tell truncation from completion).
    events, slide_ends : ndarray
        The event and slide-end buffers (``out``'s, or grown copies).
    """
    md = Model(a, om, eta, a * (1.0 - om * om), a * om, a * om * om)
    ev_buf = out.events
    se_buf = out.slide_ends
    # bound once, never reassigned inside the event loop (a loop-carried array
    # variable costs atomic reference counting on every iteration)
    st_buf = out.strobe
    dense_t = out.dense_t
    dense_buf = out.dense
    jac_buf = out.jacobian
    cnt_buf = out.counts
    want_jac = jac_buf.shape[0] > 0
    want_times = ev_buf.shape[0] > 0 or se_buf.shape[0] > 0  # event times stored
    want_samples = st_buf.shape[0] > 0 or dense_t.shape[0] > 0
    # np.empty and explicit stores: np.eye and np.zeros compile constructors of their own
    J = np.empty((2, 2))  # tangent map since the last stroboscopic sample
    J[0, 0] = 1.0
    J[0, 1] = 0.0
    J[1, 0] = 0.0
    J[1, 1] = 1.0
    cnt = np.empty(3)  # stick starts, reversals, time sticking since the last sample
    cnt[0] = 0.0
    cnt[1] = 0.0
    cnt[2] = 0.0
    # first stroboscopic period at or after the window start
    st_k_first = win.k_rec if win.st_phase >= win.th_rec else win.k_rec + 1

    k = 0
    th = th_start
    # sin and cos of th travel with it: every phase end delivers them from
    # its closed form or root search, so the driver calls no fresh trig.
    sin_th = math.sin(th_start)
    cos_th = math.cos(th_start)
    x = x0
    v = v0
    phase, sig = _start_phase(md, x0, v0, th_start, sin_th, cos_th, sig_start)
    # a sticking phase entered from a slide end reuses the closed-form end
    # (advance, boundary, its sin and cos) found while classifying that event
    stick_known = False
    dth = 0.0
    b = 0.0
    s_e = 0.0
    c_e = 0.0
    # the root search's outcome and the trig at the slide end it found
    st = SLIDE_HORIZON
    sin_s = cos_s = sin_e = cos_e = 0.0

    status = RUN_OK
    cur = Cursor(0, 0, -math.inf)
    n_ev = 0
    n_se = 0
    n_events = 0
    n_evals = 0
    last_se_x = math.nan
    last_se_code = -1.0
    max_abs_se = math.nan
    tau0 = 0.0
    t_final = 0.0
    done = False
    while not done:
        # the buffers are reassigned out here only (grow_buffers), also at the end
        ev_buf, se_buf, ev_cap, se_cap = grow_buffers(ev_buf, se_buf, n_ev, n_se, max_store)
        while True:
            if n_ev == ev_cap or n_se == se_cap:
                break  # room for one more event first
            s_max = ((win.k_end - k) * TWO_PI + (win.th_end - th)) / om
            s_max = s_max if s_max > 0.0 else 0.0  # max(0.0, s_max)
            if want_samples:
                tau0 = _abs_time(k, th, th_start, om)
            # -- where does this phase end? (closed form / root search) --
            lam = 0.0
            if phase == PHASE_STICK:
                lam = x - a * sin_th
                if not stick_known:
                    dth, b, s_e, c_e = stick_end_phase(th, sin_th, cos_th, lam, md.alpha)
                stick_known = False
                s_len = dth / om
                at_horizon = not (s_len < s_max)
                if dth == math.inf:
                    status = RUN_STUCK_FOREVER
            else:
                s_len, st, ne, sin_s, cos_s, sin_e, cos_e = slide_end_time(
                    sin_th, cos_th, x, v, sig, a, om, eta, s_max, root_tol)
                n_evals += ne
                at_horizon = st == SLIDE_HORIZON
                if st == SLIDE_BUDGET or st == SLIDE_DEGENERATE:
                    status = RUN_ROOT_BUDGET if st == SLIDE_BUDGET else RUN_DEGENERATE
                    t_final = _abs_time(k, th, th_start, om)
                    done = True
                    break
            if at_horizon:
                span = Span(phase, k, th, tau0, s_max, x, v, sig, lam)
                if want_samples:
                    cur, _ = _sample_phase(span, True, md, win, st_k_first, cur, st_buf,
                                           dense_t, dense_buf, jac_buf, cnt_buf, J, cnt)
                x, v = _state_in_phase(span, s_max, th + om * s_max, md)
                t_final = _abs_time(k, th, th_start, om) + s_max
                done = True
                break
            # -- samples inside the phase, then the event at its end --
            s_anchor = 0.0
            if want_samples and _sample_due(tau0, s_len, cur.t_next):
                cur, s_anchor = _sample_phase(
                    Span(phase, k, th, tau0, s_len, x, v, sig, lam), False, md, win,
                    st_k_first, cur, st_buf, dense_t, dense_buf, jac_buf, cnt_buf, J, cnt)
            if phase == PHASE_STICK:
                cnt[2] += s_len
                k, th, x, v, sig = _break_loose(md, k, th, lam, dth, b, s_e, c_e,
                                                s_len - s_anchor, J, want_jac)
                sin_th = s_e
                cos_th = c_e
                phase = PHASE_SLIDE
                code = EV_STICK_END
            else:
                k, th, x, v, code, sig, dth, b, s_e, c_e = _slide_to_event(
                    md, k, th, x, v, sig, s_len, st == SLIDE_TOUCH, sin_s, cos_s, sin_e, cos_e,
                    s_anchor, J, want_jac)
                sin_th = sin_e
                cos_th = cos_e
                if code == EV_STICK_START:
                    phase = PHASE_STICK
                    stick_known = True
                    cnt[0] += 1.0
                else:
                    cnt[1] += 1.0
            # ---- an event happened at (k, th) with state (x, v) ----
            n_events += 1
            if code != EV_STICK_END:
                last_se_x = x
                last_se_code = code
            if k > win.k_rec or (k == win.k_rec and th >= win.th_rec):
                if code != EV_STICK_END and not (abs(x) <= max_abs_se):
                    max_abs_se = abs(x)
                t_ev = _abs_time(k, th, th_start, om) if want_times else 0.0
                # stored here, not in a helper: passing ev_buf/se_buf (reassigned
                # when they grow) to a call would reference-count them on every
                # event (measured: +120 ns per event).  Rows past a buffer's
                # length are counted, not stored.
                if ev_buf.shape[0] > 0:
                    if n_ev < ev_buf.shape[0]:
                        ev_buf[n_ev, 0] = t_ev
                        ev_buf[n_ev, 1] = x
                        ev_buf[n_ev, 2] = v
                        ev_buf[n_ev, 3] = code
                    n_ev += 1
                if code != EV_STICK_END and se_buf.shape[0] > 0:
                    if n_se < se_buf.shape[0]:
                        se_buf[n_se, 0] = t_ev
                        se_buf[n_se, 1] = x
                        se_buf[n_se, 2] = code
                    n_se += 1
            if n_events >= max_events:
                status = RUN_EVENT_BUDGET
                t_final = _abs_time(k, th, th_start, om)
                done = True
                break
    fin = out.final
    fin[FINAL_T] = t_final
    fin[FINAL_X] = x
    fin[FINAL_V] = v
    fin[FINAL_PHASE] = phase
    fin[FINAL_SIGN] = sig
    fin[FINAL_EVENTS] = n_events
    fin[FINAL_EVALS] = n_evals
    fin[FINAL_LAST_SLIDE_END_X] = last_se_x
    fin[FINAL_LAST_SLIDE_END_CODE] = last_se_code
    fin[FINAL_MAX_ABS_SLIDE_END_X] = max_abs_se
    return status, n_ev, n_se, cur.n_st, cur.i_dense, ev_buf, se_buf


@plain_types
@njit(**OUTER)
def fill_event_records(ev_buf, n, records):
    """Copy ``n`` rows (t, x, v, code) of ``ev_buf`` into the structured ``records``.

    ``records`` has the public event dtype (t, x, v, kind, code), ``kind`` the
    :data:`EVENT_NAMES` entry of the code: one pass over the rows, instead of
    one strided numpy pass per field and a temporary array of names.
    """
    for i in range(n):
        code = np.int8(ev_buf[i, 3])
        rec = records[i]
        rec.t = ev_buf[i, 0]
        rec.x = ev_buf[i, 1]
        rec.v = ev_buf[i, 2]
        rec.code = code
        rec.kind = EVENT_NAMES[code]


#: The batch kernels' output buffers, one row per point (length 0 along a
#: record axis = not requested): ``se (n, m, 3)`` slide ends, ``n_se (n,)``
#: slide ends in the window (past ``m``: truncated), ``st (n, p, 2)``
#: stroboscopic samples, ``final (n, 10)``, ``status (n,)``, ``jac (n, p, 2, 2)``
#: and ``cnt (n, p, 3)`` as in :data:`Outputs`.
BatchBuffers = namedtuple("BatchBuffers", ["se", "n_se", "st", "final", "status", "jac",
                                           "cnt"])


@plain_types
@njit(**INNER)
def _batch_point(i, a, om, eta, x0, v0, th0, win, root_tol, max_events, buf):
    """Run point ``i`` of a batch into its own rows of ``buf`` (the batch kernels' body).

    The buffers never grow here: truncation is flagged by ``buf.n_se``.
    """
    out = Outputs(np.empty((0, 4)), buf.se[i], buf.st[i], np.empty(0), np.empty((0, 3)),
                  buf.jac[i], buf.cnt[i], buf.final[i])
    st, _, n_se, _, _, _, _ = run_point(a[i], om[i], eta[i], x0[i], v0[i], th0[i], 0.0, win,
                                        root_tol, max_events, 0, out)
    buf.n_se[i] = n_se
    buf.status[i] = st


@plain_types
@njit(**OUTER, parallel=True)
def run_batch(a, om, eta, x0, v0, th0, win, root_tol, max_events, buf):
    """Run many parameter points in parallel (one point per ``prange`` item).

    ``th0[i]`` is point i's forcing phase at tau = 0; the :data:`Window` is
    counted from forcing phase 0, so every point's horizon is the same forcing
    phase whatever its start.  Each point writes only its own rows of the
    :data:`BatchBuffers`, so the result does not depend on the number of threads.
    """
    for i in prange(a.shape[0]):
        _batch_point(i, a, om, eta, x0, v0, th0, win, root_tol, max_events, buf)


def run_batch_serial(a, om, eta, x0, v0, th0, win, root_tol, max_events, buf):
    """:func:`run_batch` on the calling thread, with the GIL released.

    For one thread (no thread pool to wake), and for batches that Python
    threads run side by side: numba's default threading layer must not be
    entered from two threads at once, this never enters it.

    A batch of one point (every run of :func:`stickslip.classify`) calls
    :func:`run_point` itself, the kernel :func:`stickslip.simulate` compiles, instead
    of the batch loop: a first ``classify`` after a first ``simulate`` compiles no
    driver of its own (the loop is one more compiled module holding all of
    run_point's code, optimised and emitted once more).  Same arithmetic, same results.
    """
    if a.shape[0] == 1:
        # the point's body, run by Python: its run_point call is the compiled kernel
        _batch_point.py_func(0, a, om, eta, x0, v0, th0, win, root_tol, max_events, buf)
        return
    _run_batch_serial(a, om, eta, x0, v0, th0, win, root_tol, max_events, buf)


@plain_types
@njit(**OUTER, nogil=True)
def _run_batch_serial(a, om, eta, x0, v0, th0, win, root_tol, max_events, buf):
    """:func:`run_batch_serial`'s compiled loop, the GIL released."""
    # _batch_point's body, written out: a call would make one more compiled module
    # holding all of run_point's code, optimised and emitted once more (a second of
    # compilation).  (Inlining it, inline='always', loses the buffer writes inside
    # run_batch's prange in numba 0.68.)
    for i in range(a.shape[0]):
        out = Outputs(np.empty((0, 4)), buf.se[i], buf.st[i], np.empty(0), np.empty((0, 3)),
                      buf.jac[i], buf.cnt[i], buf.final[i])
        st, _, n_se, _, _, _, _ = run_point(a[i], om[i], eta[i], x0[i], v0[i], th0[i], 0.0,
                                            win, root_tol, max_events, 0, out)
        buf.n_se[i] = n_se
        buf.status[i] = st
