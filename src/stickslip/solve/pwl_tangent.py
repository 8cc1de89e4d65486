"""Section runs of the hysteretic model with the exact Jacobians of its section maps.

The analyses on the Poincare section of ``(x, v, z)`` (classification, Newton's
method, attractors) need runs of the engine (``kernels/pwl``) from a state at a
forcing phase, its samples at the section, the tangent maps between them and the
element phases at the end, to continue exactly.  :func:`run_sections` is one such
run: the engine's loop, then ``kernels/pwl/tangent.py`` on its events (each
phase's ``exp(A s)`` and each event's saltation matrix).

A run starts at base forcing phase ``phase0`` (0 for every continuation) with
support A at its own phase.  :func:`restart_state` turns a run's end into the start
of its continuation: the start rules of the elements then give back the phases
the run ended in (a stuck block gets ``v = x_B'`` exactly; a block sliding at
``v_rel = 0`` exactly keeps its direction).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .trajectory import DEFAULT_ROOT_TOL

__all__ = ["SectionRun", "system_parameters", "run_sections", "restart_state",
           "section_times", "start_phases"]


class SectionRun(NamedTuple):
    """One engine run with its section samples and their exact tangent maps."""

    status: int  #: the loop's status (``kernels.pwl.loop.RUN_*``)
    strobe: np.ndarray  #: (N, 3): x, v, z at the section times
    jac: np.ndarray  #: (N, 3, 3): from the previous section (the start for 0) to this one
    counts: np.ndarray  #: (N, 4): stick starts, reversals, stick ends, yield starts in each
    slide_end_x: np.ndarray  #: x of every slide end (stick start or reversal)
    final: np.ndarray  #: x, v, z, contact phase, sigma, spring phase, rho at t_end
    n_events: int  #: all events of the run


def system_parameters(system):
    """The engine's parameter vector of a hysteretic :class:`stickslip.System`."""
    from stickslip.kernels.pwl import layout as L

    par = np.zeros(L.N_PAR)
    par[L.P_A], par[L.P_OM], par[L.P_ETA] = system.a, system.Omega, system.eta
    par[L.P_ZETA], par[L.P_ALPHA], par[L.P_UY] = system.zeta, system.alpha, system.u_y
    par[L.P_AA], par[L.P_OMA] = system.a_A, system.omega_a
    return par


def section_times(Omega, first, count, strobe_phase):
    """Times of the sections at ``strobe_phase`` of periods ``first ... first + count - 1``
    of a run that starts at forcing phase 0."""
    return (2 * math.pi * (first + np.arange(count)) + strobe_phase) / Omega


def run_sections(par, y0, phase0, phase_a, t_end, strobe_t, *, start_sliding=0.0,
                 root_tol=DEFAULT_ROOT_TOL, max_events=50_000_000, tangent=True):
    """Run from ``y0 = (x, v, z)`` at forcing phases ``phase0`` (B), ``phase_a`` (A).

    Samples ``(x, v, z)`` at the sorted times ``strobe_t`` (``<= t_end``) and, with
    ``tangent``, the exact Jacobians between them (else zeros).  Returns a
    :class:`SectionRun`.
    """
    from stickslip.kernels.pwl import layout as L
    from stickslip.kernels.pwl import loop

    # the engine's kernels compiled with the GIL released (threads settle points at once)
    from .pwl_released import run_one_mass_released, section_jacobians_released

    strobe_t = np.ascontiguousarray(strobe_t, dtype=np.float64)
    n = strobe_t.size
    ev_buf = np.empty((64, loop.N_EV_COLS))
    st_buf = np.zeros((n, loop.N_STROBE_COLS))
    final = np.zeros(loop.N_FIN)
    phases = np.array([float(phase0), float(phase_a)])
    status, n_ev, ev_buf, _, n_s = run_one_mass_released(
        par, np.array([float(y0[0]), float(y0[1]), float(y0[2])]), phases,
        float(start_sliding), float(t_end), float(root_tol), int(max_events), ev_buf,
        strobe_t, st_buf, final)
    ev = ev_buf[:n_ev]
    if n_s == n - 1 and status == loop.RUN_OK and strobe_t[-1] >= final[loop.FIN_T]:
        # a section at the horizon itself: the last step's end t + s may round below it
        st_buf[n_s] = final[loop.FIN_X], final[loop.FIN_V], final[loop.FIN_Z]
        n_s = n
    jac = np.zeros((n, 3, 3))
    if tangent and status == loop.RUN_OK and n_s == n:
        ph, sg = start_phases(par, y0, phase0, phase_a, start_sliding)
        section_jacobians_released(par, phases, ph, sg, ev, n_ev, strobe_t, jac)
    elif status != loop.RUN_OK or n_s < n:
        st_buf[n_s:] = np.nan
        jac[:] = np.nan
    codes = ev[:, 4]
    bins = np.searchsorted(strobe_t, ev[:, 0], side="left")
    counts = np.zeros((n, 4))
    for col, code in enumerate((L.EV_STICK_START, L.EV_REVERSAL, L.EV_STICK_END,
                                L.EV_YIELD_START)):
        sel = (codes == code) & (bins < n)
        counts[:, col] = np.bincount(bins[sel], minlength=n)[:n]
    ends = (codes == L.EV_STICK_START) | (codes == L.EV_REVERSAL)
    fin = np.array([final[loop.FIN_X], final[loop.FIN_V], final[loop.FIN_Z],
                    final[loop.FIN_CONTACT], final[loop.FIN_SIGMA], final[loop.FIN_SPRING],
                    final[loop.FIN_RHO]])
    return SectionRun(int(status), st_buf, jac, counts, ev[ends, 1].copy(), fin,
                      int(final[loop.FIN_EVENTS]))


def start_phases(par, y0, phase0, phase_a, start_sliding=0.0):
    """The element phases (contact, spring) and signs the engine starts ``y0`` in."""
    from stickslip.kernels.pwl import layout as L
    from stickslip.kernels.pwl import loop
    from stickslip.kernels.pwl.elements import (friction_contact, harmonic_forcing,
                                                hysteretic_spring)

    y = np.zeros(L.DIM)
    y[L.X], y[L.V], y[L.Z] = y0[0], y0[1], y0[2]
    harmonic_forcing.set_forcing_state(par, float(phase0), float(phase_a), y)
    f_int = np.zeros(L.DIM)
    loop._internal_force(par, f_int)
    ph = np.zeros(2, dtype=np.int64)
    sg = np.zeros(2)
    ph[0], sg[0] = friction_contact.contact_start(par, y, f_int, np.zeros(L.DIM),
                                                  float(start_sliding))
    ph[1], sg[1] = hysteretic_spring.spring_start(par, y)
    return ph, sg


def restart_state(par, final):
    """``(y, start_sliding)`` that continues a run ending at a forcing phase-0 instant.

    A run that ends sticking gets ``v = Omega a`` exactly (``x_B'`` at phase 0, as the
    engine computes it), so the start rule sticks again; one that ends sliding at
    ``v_rel = 0`` exactly starts sliding in its direction.  A yielding spring's ``z``
    is exactly ``+-u_y`` already (its phase holds it).
    """
    from stickslip.kernels.pwl import layout as L

    y = final[:3].copy()
    slide = 0.0
    x_b_dot = par[L.P_OM] * (par[L.P_A] * math.cos(0.0))
    if final[3] == L.STICK:
        y[1] = x_b_dot
    elif y[1] == x_b_dot:
        slide = float(final[4])
    return y, slide
