"""The hybrid isolator: a bilinear hysteretic bearing beside a flat slider, on a record.

A lead-rubber bearing (a bilinear hysteretic spring: elastic stiffness ``k``, post-yield
ratio ``alpha``, yield displacement ``u_y``) beside a flat friction slider (kinetic ``mu``,
static ``mu_static``) and a dashpot, all on the ground; the ground acceleration linear
between samples and at rest after the record.  Relative to the ground, ``u = x - x_g``:

    u'' + 2 zeta omega u' + omega^2 (alpha u + (1 - alpha) z) = -a_g + F/m,

with ``omega = 2 pi / T`` the *elastic* isolation frequency and the plastic part ``z``
(``docs/physics.md``).  Two exact runs: the records kernel with the bearing
(:func:`hybrid_kernel_run`, ``records/_kernel.py``: closed-form phases, the fast path
for ``alpha >= ALPHA_MIN_KERNEL``, summary and time history), and the engine that takes
the system as data (:func:`hybrid_isolator_run`, ``docs/engine.md``: the record is one
more forcing element, its samples breakpoints), which runs every ``alpha``.
Dimensionless as the rest of the records layer: ``tau = omega t``, lengths in
``x_s = mu_s g / omega^2``, accelerations in ``mu_s g``.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError

__all__ = ["hybrid_isolator_run", "hybrid_kernel_run", "HybridRun", "ALPHA_MIN_KERNEL"]

#: The smallest post-yield ratio the records kernel runs: its yielding phase's
#: particular solution divides by alpha (rounding grows like eps / alpha; alpha = 0,
#: no oscillator, has no cubic particular solution): below it the engine runs.
ALPHA_MIN_KERNEL = 0.01
#: The records kernel's interval after the record (tau): a few per free half-cycle.
H_POST_TAU = 1.0


class HybridRun:
    """The raw dimensionless outcome of one run on a record (:func:`hybrid_isolator_run`,
    :func:`hybrid_kernel_run`); ``source`` says which."""

    source = "the engine that takes the system as data: exact phase flows, event-driven"

    def __init__(self, status, omega, x_s, eta, alpha, u_y, tau_end, events, final, obs,
                 dense):
        self.status, self.omega, self.x_s, self.eta = status, omega, x_s, eta
        self.alpha, self.u_y, self.tau_end = alpha, u_y, tau_end
        self.events, self.final, self.obs, self.dense = events, final, obs, dense

    @property
    def obs_rest_time(self):
        """The time (s) from which the mass is at rest for ever."""
        from stickslip.kernels.pwl import loop

        return float(self.obs[loop.OBS_T_REST]) / self.omega

    @property
    def rested(self):
        """True when the mass came to rest for ever after the record."""
        from stickslip.kernels.pwl import loop

        return bool(self.obs[loop.OBS_RESTED])


def _check_spring(alpha, u_y):
    try:
        alpha, u_y = float(alpha), float(u_y)
    except (TypeError, ValueError):
        raise ParameterError(f"alpha and u_y must be real numbers, got {alpha!r}, "
                             f"{u_y!r}") from None
    if not 0.0 <= alpha <= 1.0:
        raise ParameterError(f"alpha (post-yield stiffness ratio) must lie in [0, 1], got "
                             f"{alpha!r}")
    if not (u_y > 0.0 and math.isfinite(u_y)):
        raise ParameterError(f"u_y (yield displacement, m) must be a finite number > 0, got "
                             f"{u_y!r}")
    return alpha, u_y


def hybrid_kernel_run(record, period, mu, mu_static, zeta, alpha, u_y, *,
                      sample_times=None, max_events=None, max_post_time=None,
                      root_tol=1e-13):
    """:func:`hybrid_isolator_run` by the records kernel with the bearing.

    The same physics and end rule (after the record the run ends the first time the
    block sticks); the outcome in the engine's layout (:class:`HybridRun`: ``events``
    rows ``t, x, nan, nan, code`` -- the kernel keeps no velocity or z per event --,
    ``final``, ``obs``, and ``dense`` at ``sample_times`` (s): rows ``x, v, z, r, f,
    sticking``, the friction force ``f = A + r + 2 zeta v`` from the kernel's total
    acceleration ``A``; after the rest the mass sits still), so that one dataset
    builder serves both.  ``max_post_time`` (s,
    default ``10^5`` elastic periods, as the engine's) bounds the time after the record
    (intervals of ``H_POST_TAU``), ``max_events`` the event buffer (default 4 per sample
    plus 10000, grown as needed).  ``alpha = 1`` is the linear spring (the
    engine then keeps z = 0 and reports no yield events; so does this run).

    Raises
    ------
    ParameterError
        ``alpha`` outside [ALPHA_MIN_KERNEL, 1] or ``u_y`` not a finite number > 0.
    """
    from stickslip.kernels.pwl import loop

    from . import _kernel as K
    from .event_buffers import run_with_event_buffers
    from .io import G_STANDARD

    alpha, u_y = _check_spring(alpha, u_y)
    if alpha < ALPHA_MIN_KERNEL:
        raise ParameterError(f"alpha (post-yield stiffness ratio) must lie in "
                             f"[{ALPHA_MIN_KERNEL}, 1] for the records kernel, got {alpha!r}")
    omega = 2.0 * math.pi / period
    scale_a = mu_static * G_STANDARD
    x_s = scale_a / (omega * omega)
    h = omega * record.dt
    acc = np.concatenate((np.asarray(record.acceleration, dtype=np.float64) / scale_a, [0.0]))
    coef = np.zeros((acc.size - 1, 4))
    coef[:, 0] = -acc[:-1]  # F = -A, linear between samples (the isolator's forcing)
    coef[:, 1] = -(acc[1:] - acc[:-1]) / h
    eta = mu / mu_static
    uy = math.inf if alpha == 1.0 else u_y / x_s
    post = 1e5 * 2 * math.pi if max_post_time is None else float(max_post_time) * omega
    n_post = int(math.ceil(post / H_POST_TAU - 1e-9))
    st = np.zeros(0) if sample_times is None else \
        np.ascontiguousarray(np.asarray(sample_times, dtype=np.float64) * omega)
    smp = np.zeros((st.size, 6))
    res = np.zeros(K.N_RES)
    prm = np.zeros(K.N_P)
    status, n_ev, ev_t, ev_y, ev_k = run_with_event_buffers(
        lambda ev_t, ev_y, ev_k: K.run_record_spring(
            coef, h, H_POST_TAU, n_post, eta, zeta, alpha, uy, root_tol, True, st, smp, ev_t,
            ev_y, ev_k, res, prm),
        max_events, record.npts, K.ST_EVENT_BUDGET)
    events = np.full((n_ev, loop.N_EV_COLS), np.nan)
    events[:, 0], events[:, 1], events[:, 4] = ev_t[:n_ev], ev_y[:n_ev], ev_k[:n_ev]
    final = np.zeros(loop.N_FIN)
    final[loop.FIN_T], final[loop.FIN_X] = res[K.R_TAU_REST], res[K.R_Y_FINAL]
    final[loop.FIN_Z] = 0.0 if alpha == 1.0 else prm[K.W_Z_FINAL]
    obs = np.zeros(loop.N_OBS)
    for o_key, r_key in ((loop.OBS_E_IN, K.R_E_IN), (loop.OBS_E_FRIC, K.R_E_FRIC),
                         (loop.OBS_E_DAMP, K.R_E_DAMP), (loop.OBS_E_GROSS, K.R_E_GROSS),
                         (loop.OBS_PEAK_X, K.R_PEAK_Y), (loop.OBS_T_PEAK_X, K.R_TAU_PEAK_Y),
                         (loop.OBS_PEAK_A, K.R_PEAK_A), (loop.OBS_T_PEAK_A, K.R_TAU_PEAK_A),
                         (loop.OBS_T_REST, K.R_TAU_REST)):
        obs[o_key] = res[r_key]
    obs[loop.OBS_E_HYST], obs[loop.OBS_PEAK_R] = prm[K.W_E_HYST], prm[K.W_PEAK_R]
    if alpha == 1.0:  # the linear spring's run: r = u, no plastic part
        obs[loop.OBS_E_HYST], obs[loop.OBS_PEAK_R] = 0.0, res[K.R_PEAK_Y]
    obs[loop.OBS_RESTED] = 1.0 if status == K.ST_REST else 0.0
    # a kernel status the engine's codes share (0 ok, 2 event budget, 3 a search's)
    code = {K.ST_REST: 0, K.ST_EVENT_BUDGET: 2, K.ST_SEARCH_BUDGET: 3}.get(int(status), 4)
    if status == K.ST_POST_BUDGET:
        code = 0  # ran out of post-record time: not rested (obs), as the engine's t_end
    run = HybridRun(code, omega, x_s, eta, alpha, u_y / x_s, (acc.size - 1) * h, events,
                    final, obs, _dense_rows(smp, zeta, alpha))
    run.source = "the records kernel with the bearing: exact piecewise closed forms, " \
        "event-driven"
    return run


def _dense_rows(smp, zeta, alpha):
    """The kernel's samples ``y, y', A, stick, r, z`` in the engine's dense layout."""
    from stickslip.kernels.pwl import loop

    dense = np.zeros((smp.shape[0], loop.N_DENSE_COLS))
    r = smp[:, 0] if alpha == 1.0 else smp[:, 4]  # the linear spring: r = y, z = 0
    dense[:, 0], dense[:, 1], dense[:, 3], dense[:, 5] = smp[:, 0], smp[:, 1], r, smp[:, 3]
    dense[:, 2] = 0.0 if alpha == 1.0 else smp[:, 5]
    dense[:, 4] = smp[:, 2] + r + 2.0 * zeta * smp[:, 1]  # A = f - r - 2 zeta v
    return dense


def hybrid_isolator_run(record, period, mu, mu_static, zeta, alpha, u_y, *,
                        sample_times=None, max_events=None, max_post_time=None,
                        root_tol=1e-13):
    """One exact run of the hybrid isolator on ``record`` (validated inputs, SI).

    ``period`` is the elastic isolation period (s), ``u_y`` the yield displacement (m),
    ``sample_times`` (s) the times of a dense history; ``max_post_time`` (s, default
    ``10^5`` elastic periods) bounds the time after the record to come to rest, and
    ``max_events`` (default 64 per sample, plus 64000) the events and acceleration
    extrema.

    Raises
    ------
    ParameterError
        ``alpha`` outside [0, 1] or ``u_y`` not a finite number > 0.
    """
    from stickslip.kernels.pwl import layout as L
    from stickslip.kernels.pwl import loop

    from .io import G_STANDARD

    alpha, u_y = _check_spring(alpha, u_y)
    omega = 2.0 * math.pi / period
    scale_a = mu_static * G_STANDARD
    x_s = scale_a / (omega * omega)
    par = np.zeros(L.N_PAR)
    par[L.P_OM], par[L.P_OMA] = 1.0, 1.0  # the supports do not move: unused
    par[L.P_ETA], par[L.P_ZETA] = mu / mu_static, zeta
    par[L.P_ALPHA], par[L.P_UY], par[L.P_REC] = alpha, u_y / x_s, 1.0
    acc = np.concatenate((np.asarray(record.acceleration, dtype=np.float64) / scale_a, [0.0]))
    h = omega * record.dt
    tau_end = (acc.size - 1) * h
    post = 1e5 * 2 * math.pi if max_post_time is None else float(max_post_time) * omega
    st = np.zeros(0) if sample_times is None else \
        np.ascontiguousarray(np.asarray(sample_times, dtype=np.float64) * omega)
    dense = np.zeros((st.size, loop.N_DENSE_COLS))
    final = np.zeros(loop.N_FIN)
    obs = np.zeros(loop.N_OBS)
    # a bound that no physical run approaches (a few events per sample interval): a
    # run that reaches it fails with its status instead of filling the memory
    budget = 64 * (record.npts + 1000) if max_events is None else int(max_events)
    status, n_ev, ev_buf, _, _ = loop.run_one_mass(
        par, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, tau_end + post, 0.0, root_tol, budget,
        np.empty((4096, loop.N_EV_COLS)), st, dense, np.zeros(0),
        np.zeros((0, loop.N_STROBE_COLS)), final, acc, h, obs)
    return HybridRun(int(status), omega, x_s, mu / mu_static, alpha, u_y / x_s, tau_end,
                     ev_buf[:n_ev].copy(), final, obs, dense)
