"""A :class:`~stickslip.System` run through the piecewise-linear engine (``kernels/pwl``).

The engine runs any system its elements describe; this module lays out one run of
the block (friction contact with B, bilinear hysteretic spring and dashpot to A,
harmonic supports) and turns the kernel's buffers into the arrays that
:func:`stickslip.simulate` returns: events with the plastic state ``z``, sections
``(x, v, z)`` and dense samples ``(x, v, z, r, f, sticking)``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

#: Events of the hysteretic model: the linear model's fields and the plastic part z.
HYSTERETIC_EVENT_DTYPE = np.dtype([("t", "f8"), ("x", "f8"), ("v", "f8"), ("z", "f8"),
                                   ("kind", "U11"), ("code", "i1")])
#: Event names of the engine, indexed by code (the linear model's three first).
PWL_EVENT_NAMES = ("stick_start", "stick_end", "reversal", "yield_start", "yield_end")


class PwlRun(NamedTuple):
    """The raw outcome of one engine run (dimensionless)."""

    status: int  #: the kernel's status (``kernels.pwl.loop.RUN_*``)
    events: np.ndarray  #: HYSTERETIC_EVENT_DTYPE, events at t >= transient
    final: dict  #: t, x, v, z, phase, sign, spring ("elastic"/"yielding"), rho
    n_events: int  #: all events, the transient's included
    strobe: np.ndarray  #: (n, 3): x, v, z at the section times
    n_strobe: int
    dense: np.ndarray  #: (n, 6): x, v, z, r, f, sticking at the dense times
    n_dense: int


_NO_RECORD = np.zeros(0)


def strobe_times(first, count, strobe_phase, phase0, Omega):
    """Times of the sections ``Omega t + phase0 = 2 pi n + strobe_phase``, n from ``first``."""
    n = first + np.arange(count)
    return (2 * math.pi * n + strobe_phase - phase0) / Omega


def run_pwl(system, req):
    """One run of ``system`` (a hysteretic :class:`System`) for the request ``req``.

    ``req`` is :func:`stickslip.simulate`'s validated request (horizon, window,
    start, budgets, sample times); the caller checks the stored events against
    ``max_stored_events``, as for the closed-form kernels.
    """
    from stickslip.kernels.pwl import layout as L
    from stickslip.kernels.pwl import loop

    par = np.zeros(L.N_PAR)
    par[L.P_A], par[L.P_OM], par[L.P_ETA] = system.a, system.Omega, system.eta
    par[L.P_ZETA], par[L.P_ALPHA], par[L.P_UY] = system.zeta, system.alpha, system.u_y
    par[L.P_AA], par[L.P_OMA] = system.a_A, system.omega_a
    store = "events" in req.outs or "slide_ends" in req.outs
    ev_buf = np.empty((1024 if store else 0, loop.N_EV_COLS))
    n_st = req.st_buf.shape[0] if "strobe" in req.outs else 0
    st_t = strobe_times(req.st_first, n_st, req.window.st_phase, req.phase0, system.Omega)
    st_buf = np.zeros((n_st, loop.N_STROBE_COLS))
    dense_buf = np.zeros((req.dense_t.size, loop.N_DENSE_COLS))
    final = np.zeros(loop.N_FIN)
    # events are stored only where asked: a zero-row buffer records nothing
    t_rec = req.transient if store else math.inf
    status, n_ev, ev_buf, n_d, n_s = loop.run_one_mass(
        par, req.x0, req.v0, system.z0, req.phase0, system.phi_A, req.sig_start, req.t_end,
        t_rec, req.root_tol, req.max_events, ev_buf, req.dense_t, dense_buf, st_t, st_buf,
        final, _NO_RECORD, 1.0, np.zeros(loop.N_OBS))
    events = np.empty(n_ev, dtype=HYSTERETIC_EVENT_DTYPE)
    for j, name in enumerate(("t", "x", "v", "z")):
        events[name] = ev_buf[:n_ev, j]
    codes = ev_buf[:n_ev, 4].astype(np.int8)
    events["code"] = codes
    events["kind"] = np.asarray(PWL_EVENT_NAMES)[codes] if n_ev else []
    fin = {"t": float(final[loop.FIN_T]), "x": float(final[loop.FIN_X]),
           "v": float(final[loop.FIN_V]), "z": float(final[loop.FIN_Z]),
           "phase": "stick" if final[loop.FIN_CONTACT] == L.STICK else "slide",
           "sign": float(final[loop.FIN_SIGMA]),
           "spring": "yielding" if final[loop.FIN_SPRING] == L.YIELDING else "elastic",
           "rho": float(final[loop.FIN_RHO])}
    return PwlRun(int(status), events, fin, int(final[loop.FIN_EVENTS]), st_buf, int(n_s),
                  dense_buf, int(n_d))
