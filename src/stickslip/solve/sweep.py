"""Batched parameter sweeps: many (a, Omega, eta) points in parallel, only the requested outputs.

Each point runs ``n_transient + n_record`` forcing periods from the given
initial state; what is stored is what a scene asks for:

* ``slide_ends`` -- the x at the ends of sliding phases in the recorded
  periods and whether sticking began there (bifurcation diagrams);
* ``strobe`` -- stroboscopic samples (x, v) at a forcing phase, one per
  recorded period (classification);
* always the final state and the run status.
"""

from __future__ import annotations

import math
from contextlib import contextmanager

import numba
import numpy as np

from stickslip.kernels import engine as eng
from stickslip.model.params import ParameterError, validate_extended, validate_model, validate_phase
from .trajectory import DEFAULT_ROOT_TOL, RUN_STATUS

__all__ = ["run_sweep", "set_threads"]

# Slide ends per recorded period kept per point.  The paper's workloads have
# at most a few dozen; the default is generous and truncation is flagged.
DEFAULT_MAX_SLIDE_ENDS_PER_PERIOD = 64


def _clip_threads(n: int) -> int:
    """``n`` clipped to the thread counts numba can run (1 .. NUMBA_NUM_THREADS)."""
    return max(1, min(int(n), numba.config.NUMBA_NUM_THREADS))


def set_threads(n: int | None):
    """Set numba's thread count (clipped to what numba was started with)."""
    if n is None:
        return numba.get_num_threads()
    n = _clip_threads(n)
    numba.set_num_threads(n)
    return n


def run_sweep(a, Omega, eta, *, n_transient, n_record, x0=0.0, v0=0.0,
              outputs=("slide_ends",), strobe_phase=0.0, root_tol=DEFAULT_ROOT_TOL,
              max_events_per_period=100_000,
              max_slide_ends_per_period=DEFAULT_MAX_SLIDE_ENDS_PER_PERIOD, threads=None,
              phase0=0.0, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0):
    """Run the compiled batch kernel over 1-D arrays of parameters.

    Parameters
    ----------
    a, Omega, eta, x0, v0 : array_like
        Broadcast to one 1-D array of points.
    n_transient, n_record : int
        Forcing periods before and during recording, counted in whole forcing
        periods from forcing phase 0: the record starts at forcing phase 0 of
        period ``n_transient`` and the run ends at forcing phase 0 of period
        ``n_transient + n_record``.
    phase0 : array_like
        Forcing phase at tau = 0, in [0, 2 pi) (broadcast with the others; the
        base is ``a sin(Omega tau + phase0)``).  A start at ``phase0 > 0`` is
        part-way through its first forcing period, so its transient is
        ``n_transient - phase0 / (2 pi)`` periods long and every point's record
        covers the same forcing phases.
    outputs : iterable of {"slide_ends", "strobe", "tangent", "counts"}
        What to store; the final state and status are always returned.
        ``tangent`` adds the exact one-period Jacobians of the stroboscopic
        map, ``counts`` the stick starts, reversals and sticking time per
        recorded period (both imply the stroboscopic samples).
    threads : int, optional
        numba threads for this call.

    zeta, a_A, Omega_A, phi_A : array_like
        The extended model (dashpot, moving spring support; broadcast with the
        others): any non-zero ``zeta`` or ``a_A`` runs
        :func:`run_sweep_extended` (same outputs).

    Raises
    ------
    ParameterError
        A parameter outside its range, or an unknown output (named in the message).

    Returns
    -------
    dict of numpy arrays
        ``slide_x (n, m)``, ``slide_sticks (n, m)``, ``n_slide_ends (n,)``
        (when requested), ``strobe_x, strobe_v (n, n_record)`` (when
        requested), ``final (n, 7)``, ``status (n,)``.
    """
    if np.any(np.asarray(zeta) != 0) or np.any(np.asarray(a_A) != 0):
        return run_sweep_extended(
            a, Omega, eta, n_transient=n_transient, n_record=n_record, zeta=zeta, a_A=a_A,
            Omega_A=Omega_A, phi_A=phi_A, x0=x0, v0=v0, outputs=outputs,
            strobe_phase=strobe_phase, root_tol=root_tol,
            max_events_per_period=max_events_per_period,
            max_slide_ends_per_period=max_slide_ends_per_period, threads=threads, phase0=phase0)
    validate_phase("phase0", phase0)
    arrs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float))
                                 for v in (a, Omega, eta, x0, v0, phase0)))
    a, Omega, eta, x0, v0, phase0 = (np.ascontiguousarray(v.ravel()) for v in arrs)
    validate_model(a, Omega, eta)
    n_transient, n_record, outs = _check_run(x0, v0, n_transient, n_record, outputs,
                                            strobe_phase)
    buf = _allocate(a.size, n_record, outs, max_slide_ends_per_period)
    k_end = n_transient + n_record
    win = eng.Window(k_end, 0.0, n_transient, 0.0, float(strobe_phase))
    _launch(eng.run_batch, eng.run_batch_serial, threads,
            a, Omega, eta, x0, v0, phase0, win, root_tol, max_events_per_period * k_end, buf)
    return _batch_records(buf, outs)


def _launch(parallel_kernel, serial_kernel, threads, *args):
    """Run a batch kernel with ``threads`` numba threads (None: numba's current count).

    One thread runs the serial kernel: no thread pool to wake, and the GIL is
    released, so Python threads may run batches side by side.
    """
    n = numba.get_num_threads() if threads is None else _clip_threads(threads)
    if n <= 1:
        serial_kernel(*args)
        return
    with _thread_count(threads):
        # chunks of one point taken by whichever thread is free: points differ
        # in cost (events per period), a static split would leave a thread idle
        with numba.parallel_chunksize(1):
            parallel_kernel(*args)


def _check_run(x0, v0, n_transient, n_record, outputs, strobe_phase):
    """Checks shared by the batch entry points; returns (n_transient, n_record, outputs).

    Raises
    ------
    ParameterError
        Naming the offending setting.
    """
    if not (np.all(np.isfinite(x0)) and np.all(np.isfinite(v0))):
        raise ParameterError("x0 and v0 must be finite")
    n_transient = int(n_transient)
    n_record = int(n_record)
    if n_transient < 0 or n_record < 1:
        raise ParameterError(f"n_transient must be >= 0 and n_record >= 1, got "
                             f"{n_transient}, {n_record}")
    outs = set(outputs)
    bad = outs - {"slide_ends", "strobe", "tangent", "counts"}
    if bad:
        raise ParameterError(f"outputs: unknown {sorted(bad)}; allowed: slide_ends, strobe, "
                             f"tangent, counts")
    if not (0.0 <= strobe_phase < 2 * math.pi):
        raise ParameterError(f"strobe_phase must lie in [0, 2 pi), got {strobe_phase}")
    return n_transient, n_record, outs


def _allocate(n, n_record, outs, max_slide_ends_per_period):
    """Buffers for ``n`` points; length 0 along a record axis = not requested."""
    m = n_record * max_slide_ends_per_period if "slide_ends" in outs else 0
    p = n_record if outs & {"strobe", "tangent", "counts"} else 0
    return eng.BatchBuffers(se=np.full((n, m, 3), np.nan), n_se=np.zeros(n, dtype=np.int64),
                   st=np.full((n, p, 2), np.nan), final=np.zeros((n, eng.N_FINAL)),
                   status=np.zeros(n, dtype=np.int64),
                   jac=np.zeros((n, p if "tangent" in outs else 0, 2, 2)),
                   cnt=np.zeros((n, p if "counts" in outs else 0, 3)))


@contextmanager
def _thread_count(threads):
    """numba runs with ``threads`` threads inside the block (None: unchanged)."""
    old = None
    if threads is not None:
        old = numba.get_num_threads()
        set_threads(threads)
    try:
        yield
    finally:
        if old is not None:
            set_threads(old)


def _batch_records(buf, outs):
    """The result dict of :func:`run_sweep` from filled buffers."""
    out = {"final": buf.final, "status": buf.status, "status_names": RUN_STATUS}
    if "slide_ends" in outs:
        se = buf.se
        out["n_slide_ends"] = buf.n_se
        out["slide_x"] = se[:, :, 1]
        out["slide_sticks"] = np.where(np.isnan(se[:, :, 2]), -1,
                                       se[:, :, 2] == eng.EV_STICK_START).astype(np.int8)
        out["slide_truncated"] = buf.n_se > se.shape[1]
    if outs & {"strobe", "tangent", "counts"}:
        out["strobe_x"] = buf.st[:, :, 0]
        out["strobe_v"] = buf.st[:, :, 1]
    if "tangent" in outs:
        out["jacobian"] = buf.jac
    if "counts" in outs:
        out["stick_starts"] = buf.cnt[:, :, 0]
        out["reversals"] = buf.cnt[:, :, 1]
        out["stick_time"] = buf.cnt[:, :, 2]

    return out


def run_sweep_extended(a, Omega, eta, *, n_transient, n_record, zeta=0.0, a_A=0.0,
                       Omega_A=None, phi_A=0.0, x0=0.0, v0=0.0, outputs=("slide_ends",),
                       strobe_phase=0.0, root_tol=None, max_events_per_period=100_000,
                       max_slide_ends_per_period=None, threads=None, phase0=0.0):
    """:func:`run_sweep` for the extended model (same outputs); ``run_sweep`` calls it
    for any point batch with ``zeta`` or ``a_A`` non-zero.

    ``zeta``, ``a_A``, ``Omega_A`` (default: ``Omega`` of each point), ``phi_A``
    and ``phase0`` (the base's phase at tau = 0; the window counts whole forcing
    periods from forcing phase 0, as in ``run_sweep``) broadcast with the other
    parameters.

    Raises
    ------
    ParameterError
        A parameter outside its range (named in the message).
    """
    from stickslip.kernels import damped_engine as kern

    root_tol = DEFAULT_ROOT_TOL if root_tol is None else root_tol
    if max_slide_ends_per_period is None:
        max_slide_ends_per_period = DEFAULT_MAX_SLIDE_ENDS_PER_PERIOD
    if Omega_A is None:
        Omega_A = Omega
    arrs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in
                                 (a, Omega, eta, zeta, a_A, Omega_A, phi_A, x0, v0, phase0)))
    a, Omega, eta, zeta, a_A, Omega_A, phi_A, x0, v0, phase0 = (
        np.ascontiguousarray(v.ravel()) for v in arrs)
    validate_model(a, Omega, eta)
    validate_phase("phase0", phase0)
    validate_extended(zeta, a_A, Omega_A, phi_A)
    n_transient, n_record, outs = _check_run(x0, v0, n_transient, n_record, outputs,
                                                strobe_phase)
    buf = _allocate(a.size, n_record, outs, max_slide_ends_per_period)
    k_end = n_transient + n_record
    win = eng.Window(k_end, 0.0, n_transient, 0.0, float(strobe_phase))
    _launch(kern.run_batch_ext, kern.run_batch_ext_serial, threads, a, Omega, eta, zeta,
               a_A, Omega_A, phi_A, x0, v0, phase0, win, root_tol,
               max_events_per_period * k_end, buf)
    return _batch_records(buf, outs)
