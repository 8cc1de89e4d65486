"""The stroboscopic map of a batch of points over their common forcing period.

The analyses (settling, Newton's method on the map, minimal periods, attractors)
work on one map ``F``: the state at forcing phase 0 carried over one period of
the forcing.  For the paper's model and for a fixed spring support that period
is the base period ``T = 2 pi / Omega``.  A spring support moving at
``Omega_A / Omega = p / q`` (lowest terms) makes the forcing periodic over ``q``
base periods, and ``F`` is then the map over those ``q`` periods: one *map step*
is ``q`` base periods, and records, one-step Jacobians (products of the ``q``
one-period Jacobians) and event counts (sums over the ``q`` periods) are given
per map step.  With ``q = 1`` :meth:`StrobeMap.sweep` is exactly
:func:`stickslip.solve.sweep.run_sweep` on the points asked for.

Runs after the first start at forcing phase 0 after a whole number of map steps,
where the spring support's phase is the same for every continuation:
``phi_A - (Omega_A / Omega) phase0`` (mod 2 pi), since the first run starts at
base phase ``phase0`` and every run is a whole number of map steps long.
"""

from __future__ import annotations

import math

import numpy as np

from .sweep import run_sweep

__all__ = ["StrobeMap"]

_MODEL_KEYS = ("zeta", "a_A", "Omega_A", "phi_A")


class StrobeMap:
    """The map ``F`` of points that share one common forcing period ``q`` (base periods).

    Parameters
    ----------
    a, Omega, eta : (n,) float arrays
        The points.
    model : dict of (n,) arrays, optional
        ``zeta``, ``a_A``, ``Omega_A``, ``phi_A`` of the extended model (None: the
        paper's model).
    q : int
        Base periods per map step (>= 1).
    phase0 : (n,) float array
        Base phase at tau = 0 of the first run.
    """

    def __init__(self, a, Omega, eta, model=None, q=1, phase0=0.0):
        self.a, self.Omega, self.eta = a, Omega, eta
        self.q = int(q)
        if self.q < 1:
            raise ValueError(f"q must be >= 1, got {q}")
        self.model = model
        if model is not None:
            ratio = model["Omega_A"] / Omega
            self.phi_next = np.mod(model["phi_A"] - ratio * np.asarray(phase0, float),
                                   2 * math.pi)

    def sweep(self, idx, x0, v0, n_transient, n_record, outputs, *, first=False,
              phase0=0.0, strobe_phase=0.0, threads=None, **kw):
        """Run points ``idx`` for ``n_transient + n_record`` map steps from (x0, v0).

        ``first``: the run starts at tau = 0 (base phase ``phase0``, the spring
        support's own ``phi_A``); otherwise at forcing phase 0 of a continuation.
        Returns :func:`run_sweep`'s dict with the records in map steps.
        """
        q = self.q
        model = {}
        if self.model is not None:
            model = {k: self.model[k][idx] for k in _MODEL_KEYS}
            if not first:
                model["phi_A"] = self.phi_next[idx]
        r = run_sweep(self.a[idx], self.Omega[idx], self.eta[idx], x0=x0, v0=v0,
                      n_transient=n_transient * q, n_record=n_record * q, outputs=outputs,
                      strobe_phase=strobe_phase, phase0=phase0, threads=threads, **kw, **model)
        return r if q == 1 else _to_map_steps(r, q)


def _to_map_steps(r, q):
    """Records over base periods -> records over map steps of ``q`` base periods.

    Sample ``m`` is base sample ``m q``; the one-step Jacobian ``m >= 1`` is the
    product of the one-period Jacobians ``(m - 1) q + 1 ... m q`` (entry 0 is not
    a period map, as in the base records); counts ``m >= 1`` sum those periods.
    """
    out = dict(r)
    if "strobe_x" in r:
        out["strobe_x"] = r["strobe_x"][:, ::q]
        out["strobe_v"] = r["strobe_v"][:, ::q]
    if "jacobian" in r:
        J = r["jacobian"]
        n, N = J.shape[:2]
        steps = N // q
        Jq = np.empty((n, steps, 2, 2))
        Jq[:, 0] = J[:, 0]
        for m in range(1, steps):
            M = J[:, (m - 1) * q + 1]
            for j in range((m - 1) * q + 2, m * q + 1):
                M = np.matmul(J[:, j], M)
            Jq[:, m] = M
        out["jacobian"] = Jq
    for key in ("stick_starts", "reversals", "stick_time"):
        if key in r:
            c = r[key]
            steps = c.shape[1] // q
            cq = np.empty((c.shape[0], steps))
            cq[:, 0] = c[:, 0]
            for m in range(1, steps):
                cq[:, m] = c[:, (m - 1) * q + 1:m * q + 1].sum(axis=1)
            out[key] = cq
    return out
