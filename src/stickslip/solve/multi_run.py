"""One run of a linear N-DOF system with friction contacts (``kernels/pwl/multi_loop``).

The low-level runner beneath the building API: it takes the system as dimensionless
matrices, ``Mass q'' + C q' + K q = -Mass 1 a_g + sum_e g_e f_e`` with contact ``e``
along row ``g_e`` of ``G`` (kinetic bound ``f_kin[e]``, static ``f_static[e]``; an
element with ``f_static = 0`` is no element), driven by a recorded ground
acceleration or a harmonic ground displacement, validates it, precomputes the
constants of the rest certificate (the all-stuck phase's equilibrium and energy
norms), runs the kernel and returns its outcome as arrays (:class:`MultiContactRun`).

Conventions are those of ``tests/reference_building.py``: coordinates relative to
the ground, the modified Coulomb law per contact, every contact at rest at one
instant resolved together (the unique solution of a box QP), peaks over continuous
time with both one-sided limits at every transition, energies relative to the
ground (``E_in = E_kin + E_strain + E_damp + sum E_f``).  Contact 0 is the one that
carries the structure (the base): a run whose contact 0 is no element never comes
to rest for good and runs to ``t_end``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from stickslip.model.params import ParameterError

#: Events of a multi-contact run: time, contact, kind (``layout.EV_*``: 0 stick start,
#: 1 stick end, 2 reversal) and the contact's relative displacement ``g_e . q``.
MULTI_EVENT_DTYPE = np.dtype([("t", "f8"), ("element", "i8"), ("kind", "i1"),
                              ("displacement", "f8")])
#: Names of the kernel's statuses (``kernels.pwl.multi_loop.RUN_*``).
MULTI_STATUS_NAMES = {0: "ok", 2: "event_budget", 3: "root_budget", 4: "degenerate",
                      5: "too_many_at_rest", 6: "step_budget"}
MAX_DOF = 11


class MultiContactRun(NamedTuple):
    """The outcome of :func:`run_multi_contact` (dimensionless)."""

    status: int  #: the kernel's status (``multi_loop.RUN_*``), 0 when it ran through
    status_name: str
    t_end: float  #: the time reached (the rest time of a run that rested)
    rested: bool  #: every contact stuck for good after the record
    t_rest: float  #: the time the certificate held (nan if it never did)
    q: np.ndarray  #: final displacements (N)
    v: np.ndarray  #: final velocities (N)
    contact_phase: np.ndarray  #: (n_c) 0 stuck, +-1 sliding sign (0 for no element)
    events: np.ndarray  #: MULTI_EVENT_DTYPE
    n_stick_starts: np.ndarray  #: (n_c)
    peaks: np.ndarray  #: (n_q) max |Q_j| over continuous time
    peak_times: np.ndarray  #: (n_q)
    energy_input: float  #: -int a_g 1^T Mass v
    energy_damping: float  #: int v^T C v
    energy_friction: np.ndarray  #: (n_c) int F_k |g_e . v|
    energy_gross: float  #: sum over steps of |input|: the balance's rounding scale
    energy_kinetic_final: float
    energy_strain_final: float
    energy_initial: float  #: kinetic + strain energy at the start
    n_transitions: int  #: every transition the law resolved (touches included)
    n_extrema: int  #: zeros of the quantities' rates walked
    n_steps: int  #: steps of the flow
    dense: dict  #: q, v, a, a_abs (T x N), phase, force (T x n_c) at sample_times
    n_form_steps: int = 0  #: whole sample intervals whose energies were their phase's forms


def _matrix(name, value, shape):
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} must be an array of real numbers") from exc
    if arr.shape != shape:
        raise ParameterError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be finite")
    return np.ascontiguousarray(arr)


def _validate_system(mass, K, C, G, f_kin, f_static):
    m = np.array(mass, dtype=np.float64).ravel() if np.ndim(mass) else None
    if m is None or not 1 <= m.size <= MAX_DOF:
        raise ParameterError(f"mass must be a 1-D array of 1 to {MAX_DOF} entries")
    if not np.all(np.isfinite(m)) or np.any(m <= 0):
        raise ParameterError("mass must be positive and finite (every entry in (0, inf))")
    N = m.size
    K = _matrix("K", K, (N, N))
    C = _matrix("C", C, (N, N))
    for name, A in (("K", K), ("C", C)):
        size = float(np.abs(A).max())
        if float(np.abs(A - A.T).max()) > 1e-12 * size:
            raise ParameterError(f"{name} must be symmetric")
        if size > 0 and np.linalg.eigvalsh(A)[0] < -1e-12 * size:
            raise ParameterError(f"{name} must be positive semi-definite")
    G = np.array(G, dtype=np.float64)
    if G.ndim != 2 or G.shape[1] != N or G.shape[0] < 1:
        raise ParameterError(f"G must have shape (n_c, {N}) with n_c >= 1")
    G = _matrix("G", G, G.shape)
    n_c = G.shape[0]
    fk = _matrix("f_kin", np.ravel(f_kin), (n_c,))
    fs = _matrix("f_static", np.ravel(f_static), (n_c,))
    if np.any(fk < 0):
        raise ParameterError("f_kin must be >= 0 (every entry in [0, inf))")
    if np.any(fs < fk):
        raise ParameterError("f_static must be >= f_kin (every entry in [f_kin, inf))")
    active = fs > 0
    Ga = G[active]
    if Ga.shape[0] and np.linalg.matrix_rank(Ga) < Ga.shape[0]:
        raise ParameterError("G: the rows of the contacts (f_static > 0) must be linearly "
                             "independent")
    if np.any(np.all(Ga == 0, axis=1)):
        raise ParameterError("G: a contact's row must not be zero")
    return m, K, C, G, fk, fs, active


def _validate_outputs(outputs, N):
    if outputs is None:
        z = np.zeros((0, N))
        return (z, z.copy(), z.copy(), np.zeros(0), np.zeros(0, dtype=np.int64),
                *_terms(z, z, z, np.zeros(0)))
    if not isinstance(outputs, dict) or not {"Dq", "Dv", "Da", "dg"} <= set(outputs):
        raise ParameterError("outputs must be a dict with arrays Dq, Dv, Da (n_q x N), dg")
    dg = np.ravel(np.array(outputs["dg"], dtype=np.float64))
    n_q = dg.size
    Dq, Dv, Da = (_matrix(k, outputs[k], (n_q, N)) for k in ("Dq", "Dv", "Da"))
    dg = _matrix("dg", dg, (n_q,))
    if "group" in outputs:
        group = np.asarray(outputs["group"], dtype=np.int64).ravel()
        if group.shape != (n_q,):
            raise ParameterError(f"outputs['group'] must have {n_q} entries")
    else:  # by kind: displacements, velocities, accelerations
        group = np.where(np.any(Da != 0, axis=1) | (dg != 0), 2,
                         np.where(np.any(Dv != 0, axis=1), 1, 0)).astype(np.int64)
    return (Dq, Dv, Da, dg, group, *_terms(Dq, Dv, Da, dg))


def _terms(Dq, Dv, Da, dg):
    """The quantities' non-zero terms: (kinds 0 q, 1 v, 2 q'', 3 a_g; index; coefficient;
    each quantity's first term), so that the kernel sums only those."""
    n_q, N = Dq.shape
    # per quantity the columns of [Dq | Dv | Da | dg], in that order
    A = np.hstack((Dq, Dv, Da, dg[:, None]))
    rows, cols = np.nonzero(A)
    start = np.zeros(n_q + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=n_q), out=start[1:])
    kinds = np.minimum(cols // N, 3).astype(np.int64)
    idx = np.where(kinds == 3, 0, cols % N).astype(np.int64)
    return kinds, idx, np.ascontiguousarray(A[rows, cols], dtype=np.float64), start


def _certificate(m, K, C, G, active, outm):
    """The all-stuck phase's constants: (Zq, kappa of each stuck force, of each output, on).

    ``q_inf = Zq (G_S q)`` solves ``K q_inf = G_S^T lambda``, ``G_S q_inf = G_S q``; on
    the free subspace ``Nb`` (``G_S Nb = 0``), ``kappa_r = a_q Kr^-1 a_q + a_v Mr^-1 a_v``
    with ``a = Nb^T r``.  Off (``on = 0``) where contact 0 is no element or the free
    subspace has no positive stiffness (no equilibrium to rest at).
    """
    N = m.size
    n_q = outm[3].size
    Gs = G[active]
    s = Gs.shape[0]
    off = (np.zeros((N, max(s, 1))), np.zeros(max(s, 1)), np.zeros(max(n_q, 1)),
           np.zeros(1))
    if not active[0]:
        return off
    _, sv, vt = np.linalg.svd(Gs)
    Nb = vt[s:].T  # the free subspace (the rows of the contacts are independent)
    Kr = Nb.T @ K @ Nb
    Mr = (Nb.T * m) @ Nb
    if Nb.shape[1] and np.linalg.eigvalsh(Kr)[0] <= 1e-12 * max(np.abs(K).max(), 1e-300):
        return off
    kkt = np.zeros((N + s, N + s))
    kkt[:N, :N], kkt[:N, N:], kkt[N:, :N] = K, -Gs.T, Gs
    rhs = np.zeros((N + s, s))
    rhs[N:] = np.eye(s)
    Zq = np.linalg.solve(kkt, rhs)[:N]
    GMi = Gs / m
    X = np.linalg.solve(GMi @ Gs.T, GMi)  # lambda = -X F
    P = np.diag(1.0 / m) - GMi.T @ X
    Dq, Dv, Da = outm[0], outm[1], outm[2]
    # every row (q part, v part): the stuck forces, then the quantities
    RQ = np.vstack((X @ K, Dq - Da @ P @ K))
    RV = np.vstack((X @ C, Dv - Da @ P @ C))
    if Nb.shape[1]:
        AQ, AV = RQ @ Nb, RV @ Nb
        kap = (np.einsum("ij,ij->i", AQ, np.linalg.solve(Kr, AQ.T).T)
               + np.einsum("ij,ij->i", AV, np.linalg.solve(Mr, AV.T).T))
    else:
        kap = np.zeros(RQ.shape[0])
    kl = np.concatenate((kap[:s], np.zeros(max(s, 1) - s)))
    ko = np.concatenate((kap[s:], np.zeros(max(n_q, 1) - n_q)))
    return np.ascontiguousarray(Zq), kl, ko, np.ones(1)


def _forcing(record, h_rec, harmonic):
    from stickslip.kernels.pwl import multi_loop as ML

    if (record is None) == (harmonic is None):
        raise ParameterError("give exactly one of record (with h_rec) and harmonic")
    fpar = np.zeros(ML.N_FP)
    if record is not None:
        acc = np.ravel(np.array(record, dtype=np.float64))
        if acc.size < 1 or not np.all(np.isfinite(acc)):
            raise ParameterError("record must be a non-empty 1-D array of finite samples")
        if h_rec is None or not (math.isfinite(h_rec) and h_rec > 0):
            raise ParameterError(f"h_rec must be in (0, inf), got {h_rec!r}")
        fpar[ML.FP_KIND], fpar[ML.FP_H] = ML.RECORD, float(h_rec)
        return np.concatenate((acc, [0.0])), fpar, float(np.max(np.abs(acc)))
    try:
        amp, om, phase = (float(x) for x in harmonic)
    except (TypeError, ValueError) as exc:
        raise ParameterError("harmonic must be (amp, Omega, phase)") from exc
    if not (math.isfinite(amp) and amp >= 0):
        raise ParameterError(f"harmonic amp must be in [0, inf), got {amp!r}")
    if not (math.isfinite(om) and om > 0):
        raise ParameterError(f"harmonic Omega must be in (0, inf), got {om!r}")
    if not math.isfinite(phase):
        raise ParameterError(f"harmonic phase must be finite, got {phase!r}")
    fpar[ML.FP_KIND], fpar[ML.FP_AMP], fpar[ML.FP_OM] = ML.HARMONIC, amp, om
    fpar[ML.FP_PHASE] = math.fmod(phase, 2 * math.pi) % (2 * math.pi)
    return np.zeros(0), fpar, amp * om * om


def _velocity_scale(m, K, f_kin, a_max, v0):
    """A velocity scale of the run (the threshold of 'at rest' is 1e-10 of it)."""
    w2 = np.linalg.eigvalsh(np.diag(m ** -0.5) @ K @ np.diag(m ** -0.5))
    pos = w2[w2 > 1e-12 * max(w2.max(initial=0.0), 1e-300)]
    w1 = math.sqrt(pos.min()) if pos.size else 1.0
    a_scale = max(a_max, float(np.max(f_kin)) / float(m.sum()), 1e-12)
    return a_scale / w1 + float(np.max(np.abs(v0), initial=0.0))


def run_multi_contact(mass, K, C, G, f_kin, f_static, *, record=None, h_rec=None,
                      harmonic=None, t_end, q0=None, v0=None, outputs=None,
                      sample_times=None, root_tol=1e-13, max_events=None,
                      rest_certificate=True, vtol=None, max_steps=None,
                      peak_method="walk") -> MultiContactRun:
    """Run ``Mass q'' + C q' + K q = -Mass 1 a_g + sum_e g_e f_e`` exactly (dimensionless).

    Parameters
    ----------
    mass : array (N,)
        The diagonal of the mass matrix (> 0), 1 <= N <= 11.
    K, C : array (N, N)
        Stiffness and damping, symmetric positive semi-definite.
    G : array (n_c, N)
        Row ``e`` the direction of contact ``e`` (its relative velocity ``g_e . v``);
        the rows of the contacts must be independent.  Contact 0 is the base.
    f_kin, f_static : array (n_c,)
        Kinetic and static bounds, ``0 <= f_kin <= f_static``; ``f_static = 0``: no
        element.
    record, h_rec : array, float
        Ground acceleration samples every ``h_rec`` (a zero sample is appended, the
        ground rests afterwards); or
    harmonic : (amp, Omega, phase)
        Ground displacement ``amp sin(Omega tau + phase)``.  Exactly one of the two.
    t_end : float
        The last time: a record run that has not come to rest by then stops there.
    q0, v0 : array (N,), optional
        The start (default rest).  Contacts at rest at the start are resolved together.
    outputs : dict, optional
        ``Dq, Dv, Da`` (n_q x N) and ``dg`` (n_q,): the quantities
        ``Q_j = Dq_j . q + Dv_j . v + Da_j . q'' + dg_j a_g`` whose peaks are found
        over continuous time; optional ``group`` (n_q ints, default by kind) for the
        rest certificate's slack (1e-12 of the group's largest peak).
    sample_times : array, optional
        Sorted times in [0, t_end] of a dense history.
    root_tol : float
        Tolerance of the event roots.
    max_events : int, optional
        Transitions before the run stops on ``event_budget``.
    rest_certificate : bool
        End a record run once every contact sticks for good (else run to ``t_end``).
    vtol : float, optional
        A contact with ``|g_e . v| <= vtol`` at an event is at rest (default 1e-10 of
        the run's velocity scale).
    max_steps : int, optional
        Steps of the flow before the run stops on ``step_budget``.
    peak_method : {"walk", "monitor"}
        How the quantities' extrema inside a step are found: a root walk on each step's
        polynomial of their rates (default), or monitor rows whose zeros end the step
        (the same peaks; for comparison).

    Returns
    -------
    MultiContactRun
        A contact at rest at the start that the law sets sliding has a stick end at
        ``t = 0`` among the events (as the tests' reference records it); the end of a
        slide that goes on the same way (a touch) is no event.

    Raises
    ------
    ParameterError
        A shape or value out of range (named, with its range).
    """
    from stickslip.kernels.pwl import multi_loop as ML
    from stickslip.kernels.pwl import multi_observe as MO

    m, K, C, G, fk, fs, active = _validate_system(mass, K, C, G, f_kin, f_static)
    N, n_c = m.size, G.shape[0]
    acc, fpar, a_max = _forcing(record, h_rec, harmonic)
    try:
        t_end = float(t_end)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"t_end must be a number in (0, inf), got {t_end!r}") from exc
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ParameterError(f"t_end must be in (0, inf), got {t_end!r}")
    q0 = np.zeros(N) if q0 is None else _matrix("q0", np.ravel(q0), (N,))
    v0 = np.zeros(N) if v0 is None else _matrix("v0", np.ravel(v0), (N,))
    if not (root_tol > 0 and math.isfinite(root_tol)):
        raise ParameterError(f"root_tol must be in (0, inf), got {root_tol!r}")
    outm = _validate_outputs(outputs, N)
    n_q = outm[3].size
    if sample_times is None:
        st = np.zeros(0)
    else:
        st = np.ascontiguousarray(np.ravel(np.array(sample_times, dtype=np.float64)))
        if not np.all(np.isfinite(st)) or np.any(np.diff(st) < 0) or (
                st.size and (st[0] < 0 or st[-1] > t_end)):
            raise ParameterError("sample_times must be sorted, finite, in [0, t_end]")
    n_rec = acc.size if record is not None else 0
    if max_events is None:
        max_events = 64 * n_rec + 100_000
    if not (int(max_events) == max_events and max_events >= 1):
        raise ParameterError(f"max_events must be an integer in [1, inf), got {max_events!r}")
    norm = float(np.max(np.sum(np.abs(K) + np.abs(C), axis=1) / m)) + 1.0
    if max_steps is None:
        max_steps = 10 * (n_rec + st.size + int(max_events)) + int(4 * t_end * norm) + 10_000
    if vtol is None:
        vtol = 1e-10 * _velocity_scale(m, K, fk, a_max, v0)
    if rest_certificate and record is not None:
        cert = _certificate(m, K, C, G, active, outm)
    else:
        cert = _certificate(m, K, C, G, np.zeros(n_c, bool), outm)
    flags = np.array([1.0 if np.any(C != 0) else 0.0])
    sysm = (m, K, C, G, fk, fs, active, flags)
    ctl = np.zeros(ML.N_CT)
    ctl[ML.CT_T_END], ctl[ML.CT_ROOT_TOL], ctl[ML.CT_VTOL] = t_end, root_tol, vtol
    ctl[ML.CT_MAX_EVENTS], ctl[ML.CT_MAX_STEPS] = max_events, max_steps
    if peak_method not in ("walk", "monitor"):
        raise ParameterError(f"peak_method must be 'walk' or 'monitor', got {peak_method!r}")
    ctl[ML.CT_MONITOR] = 1.0 if peak_method == "monitor" else 0.0
    y = np.zeros(2 * N + 3)
    y[:N], y[N:2 * N] = q0, v0
    obs = np.zeros(MO.N_OBS)
    e_fric = np.zeros(n_c)
    peaks = np.zeros(n_q)
    peak_t = np.zeros(n_q)
    n_stick = np.zeros(n_c, dtype=np.int64)
    ph_out = np.zeros(n_c, dtype=np.int64)
    dense_buf = np.full((st.size, 4 * N + 2 * n_c), np.nan)
    ev_buf = np.zeros((256, ML.N_EV_COLS))
    status, n_ev, ev_buf, n_d = ML.run_multi_contact_kernel(
        sysm, (acc, fpar), outm, cert, y, ctl, ev_buf, st, dense_buf,
        (obs, e_fric, peaks, peak_t, n_stick, ph_out))
    events = np.empty(n_ev, dtype=MULTI_EVENT_DTYPE)
    events["t"] = ev_buf[:n_ev, 0]
    events["element"] = ev_buf[:n_ev, 1].astype(np.int64)
    events["kind"] = ev_buf[:n_ev, 2].astype(np.int8)
    events["displacement"] = ev_buf[:n_ev, 3]
    q, v = y[:N].copy(), y[N:2 * N].copy()
    rested = bool(obs[MO.OBS_RESTED])
    dense = {}
    if st.size:
        dense = {"t": st, "q": dense_buf[:, :N], "v": dense_buf[:, N:2 * N],
                 "a": dense_buf[:, 2 * N:3 * N], "a_abs": dense_buf[:, 3 * N:4 * N],
                 "phase": dense_buf[:, 4 * N:4 * N + n_c],
                 "force": dense_buf[:, 4 * N + n_c:], "n_filled": int(n_d)}
    ph_out[~active] = 0
    return MultiContactRun(
        status=int(status), status_name=MULTI_STATUS_NAMES.get(int(status), str(status)),
        t_end=float(obs[MO.OBS_T_REST]), rested=rested,
        t_rest=float(obs[MO.OBS_T_REST]) if rested else math.nan, q=q, v=v,
        contact_phase=ph_out, events=events, n_stick_starts=n_stick, peaks=peaks,
        peak_times=peak_t, energy_input=float(obs[MO.OBS_E_IN]),
        energy_damping=float(obs[MO.OBS_E_DAMP]), energy_friction=e_fric,
        energy_gross=float(obs[MO.OBS_E_GROSS]),
        energy_kinetic_final=float(0.5 * m @ (v * v)),
        energy_strain_final=float(0.5 * q @ K @ q),
        energy_initial=float(0.5 * m @ (v0 * v0) + 0.5 * q0 @ K @ q0),
        n_transitions=int(obs[MO.OBS_N_EVENTS]), n_extrema=int(obs[MO.OBS_N_ZEROS]),
        n_steps=int(obs[MO.OBS_N_STEPS]), dense=dense,
        n_form_steps=int(obs[MO.OBS_N_FORMS]))
