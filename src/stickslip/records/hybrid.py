"""The hybrid isolator: a bilinear hysteretic bearing beside a flat slider, on a record.

A lead-rubber bearing (a bilinear hysteretic spring: elastic stiffness ``k``, post-yield
ratio ``alpha``, yield displacement ``u_y``) beside a flat friction slider (kinetic ``mu``,
static ``mu_static``) and a dashpot, all on the ground; the ground acceleration linear
between samples and at rest after the record.  Relative to the ground, ``u = x - x_g``:

    u'' + 2 zeta omega u' + omega^2 (alpha u + (1 - alpha) z) = -a_g + F/m,

with ``omega = 2 pi / T`` the *elastic* isolation frequency and the plastic part ``z``
(``docs/physics.md``).  The engine that takes the system as data (``docs/engine.md``)
runs it exactly: the record is one more forcing element, its samples breakpoints.
Dimensionless as the rest of the records layer: ``tau = omega t``, lengths in
``x_s = mu_s g / omega^2``, accelerations in ``mu_s g``.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError

__all__ = ["hybrid_isolator_run", "HybridRun"]


class HybridRun:
    """The raw dimensionless outcome of one engine run on a record (:func:`hybrid_isolator_run`)."""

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
