"""OpenSees on a 3-storey shear building on a regularised flat slider, against the exact answer.

    .venv/bin/python benchmarks/bench_building_opensees.py [--steps 1 2 4 8 16 32]
        [--slips 1e-3 1e-4 1e-5 1e-6 1e-7] [--target 1e-4] [--repeats 5] [--no-reference]

The building: three storeys (floor masses 2e5 kg each, storey stiffnesses 2.6e8, 2.2e8,
1.6e8 N/m: fixed-base periods 0.417, 0.163, 0.108 s) on a base slab as heavy as the first
floor, the slab on a flat slider (Coulomb friction mu = 0.06 on the whole weight, static =
kinetic: OpenSees' regularised slider has one coefficient; no restoring spring, no base
dashpot), on El Centro (``stickslip.read_record("el_centro")``, as input data) and 10 s of
zero ground motion after it.  Superstructure damping: storey dashpots ``c_i = beta k_i``
(stiffness-proportional, ``beta = 2 zeta_1 / omega_1``, ``zeta_1 = 0.02``), which is the
fixed-base modal damping with ratios ``zeta_r = beta omega_r / 2``: the same matrix in both
models.

* Exact: the package's ``stickslip.building_response`` (the exact multi-contact engine,
  peaks over continuous time), timed over ``--repeats`` calls (CPU time, compiled kernels),
  and the slow independent reference ``tests/reference_building.py``
  (``sliding_building_reference``: solve_ivp DOP853 at 1e-12 phase by phase, every stick
  and slip an event, peaks over continuous time), checked in
  ``tests/test_reference_building.py`` against the fixed-base building (Nigam-Jennings),
  the single-block isolator and the linear isolated building.  The two exact answers are
  compared first (``--no-reference`` skips the reference's 7-9 s); the table's errors are
  against the engine.
* OpenSees (openseespy; the model is the package's
  ``stickslip.peers.building_trade_study.opensees_building_peaks``, the one the
  ``building_trade_study`` scene runs): ``-ndm 1 -ndf 1``, the ground node fixed, one
  ``zeroLength`` per storey (``Elastic`` k_i beside ``Viscous`` c_i), the slider a
  ``zeroLength`` with ``ElasticPP`` (yield force mu M_tot g, initial stiffness
  ``k_i = F / delta``: an elastic pre-slide of ``delta`` m, the ``--slips``);
  ``UniformExcitation`` with a ``Path`` series
  (linear between samples, the exact run's convention); Newmark average acceleration with
  ``--steps`` sub-steps per record sample, ``NormDispIncr`` 1e-12 m, Newton (a failed step
  retried with ModifiedNewton, KrylovNewton, then halved; counted).  Peaks from a ``Node``
  recorder of every step (the largest over the steps, as a user reads them).

Prints the engine against the reference, the convergence table (relative errors of the
peak base displacement and of the peak drift, worst storey; the residual base
displacement's error; OpenSees wall and CPU time), the cheapest run within ``--target`` on
both peaks, and its CPU time against the engine's.  Writes nothing but OpenSees' log and
recorder files (temporary, removed).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from convergence_table import convergence_table  # benchmarks/, this script's folder
from run_timing import cpu_name  # benchmarks/, this script's folder

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from reference_building import fixed_base_modes, sliding_building_reference  # noqa: E402

from stickslip.peers.building_trade_study import (REPORT_MASSES, REPORT_MU,  # noqa: E402
                                                  REPORT_STIFFNESSES, REPORT_ZETA_1,
                                                  opensees_building_peaks,
                                                  storey_dashpot_damping)

EXTRA_TIME = 10.0  # s of zero ground motion after the record
MASSES = list(REPORT_MASSES)
STIFF = list(REPORT_STIFFNESSES)
ZETA1 = REPORT_ZETA_1
MU = REPORT_MU


def damping():
    """``(beta, per-mode ratios)``: storey dashpots beta k_i are the modal damping zeta_r."""
    return storey_dashpot_damping(MASSES, STIFF, ZETA1)


def exact_run(rec):
    """``(result dict, wall s)`` of the exact reference."""
    _, zeta = damping()
    t0 = time.perf_counter()
    res = sliding_building_reference(MASSES, STIFF, list(zeta), mu=MU, ground=rec)
    return res, time.perf_counter() - t0


def engine_run(rec, repeats):
    """``(result dict, CPU s per call (list), wall s per call (list))`` of the package's
    exact engine, ``stickslip.building_response`` (the first call, compiling or loading
    the kernels, untimed)."""
    from run_timing import interleaved_times

    from stickslip import Building, building_response

    _, zeta = damping()
    b = Building(MASSES, STIFF, damping=list(zeta), mu=MU)
    ds = building_response(rec, b)
    cpu = interleaved_times({"engine": lambda: building_response(rec, b)}, repeats)["engine"]
    wall = interleaved_times({"engine": lambda: building_response(rec, b)}, repeats,
                             clock=time.perf_counter, warm_up=False)["engine"]
    res = {"peak_base_displacement": float(ds.peak_base_displacement),
           "peak_drift": ds.peak_drift.values.astype(float),
           "residual_base_displacement": float(ds.residual_base_displacement),
           "n_stick_starts": [int(ds.n_stick_starts)], "t_end": float(ds.rest_time),
           "energy_residual": float(ds.energy_balance_residual)}
    return res, cpu, wall


def _agreement(a, b):
    """Largest relative difference of the peaks, and the residuals' difference (m)."""
    rel = [abs(a["peak_base_displacement"] - b["peak_base_displacement"])
           / b["peak_base_displacement"],
           *np.abs(np.asarray(a["peak_drift"]) - b["peak_drift"]) / b["peak_drift"]]
    return max(rel), abs(a["residual_base_displacement"] - b["residual_base_displacement"])


def opensees_run(ops, acc, dt_rec, nsub, delta, log):
    """``(peak u_b, peak drifts (3,), residual u_b, wall s, cpu s, failed steps)``: the
    package's OpenSees model (:func:`stickslip.peers.building_trade_study.opensees_building_peaks`,
    the trade-study scene's)."""
    beta, _ = damping()
    r = opensees_building_peaks(ops, MASSES, STIFF, beta, MU, acc, dt_rec, nsub, delta, log)
    return (r["peak_base_displacement"], r["peak_drift"], r["residual_base_displacement"],
            r["wall_seconds"], r["cpu_seconds"], r["failed_steps"])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32])
    p.add_argument("--slips", type=float, nargs="+", default=[1e-3, 1e-4, 1e-5, 1e-6, 1e-7],
                   help="elastic pre-slide of the regularised slider (m)")
    p.add_argument("--target", type=float, default=1e-4)
    p.add_argument("--repeats", type=int, default=5, help="timed calls of the exact engine")
    p.add_argument("--no-reference", action="store_true",
                   help="skip the slow pure-Python reference (7-9 s)")
    args = p.parse_args(argv)

    from importlib.metadata import version

    from stickslip import read_record
    from stickslip.records.opensees import import_opensees

    ops = import_opensees()
    rec = read_record("el_centro")
    n_extra = int(math.ceil(EXTRA_TIME / rec.dt - 1e-9))
    acc = np.concatenate((rec.acceleration, np.zeros(n_extra + 1)))
    beta, zeta = damping()
    print(f"# 3-storey building on a flat slider, El Centro: masses {MASSES} kg (+ slab "
          f"{MASSES[0]:g}), storeys {STIFF} N/m, fixed-base periods "
          f"{np.round(2 * np.pi / fixed_base_modes(MASSES, STIFF, 0.0)[0], 4).tolist()} s, "
          f"storey dashpots beta k (beta = {beta:.6g} s: zeta = {np.round(zeta, 4).tolist()}), "
          f"mu = {MU}; record dt = {rec.dt} s, {rec.acceleration.size} samples + "
          f"{EXTRA_TIME} s of zeros")
    print(f"# machine: {cpu_name()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; "
          f"openseespy {version('openseespy')}")
    ref, cpu_eng, wall_eng = engine_run(rec, args.repeats)
    pb, pd, rb = ref["peak_base_displacement"], ref["peak_drift"], ref["residual_base_displacement"]
    t_eng = float(np.median(cpu_eng))
    print(f"# exact engine (stickslip.building_response): peak base displacement {pb:.12g} m, "
          f"peak drifts {[float(f'{x:.12g}') for x in pd]} m, residual {rb:.9g} m, "
          f"{ref['n_stick_starts'][0]} stick starts, rest at {ref['t_end']:.4g} s, energy "
          f"residual {ref['energy_residual']:.1e}; CPU {min(cpu_eng):.4f}-{max(cpu_eng):.4f} s "
          f"(median {t_eng:.4f} s, {args.repeats} calls), wall median "
          f"{float(np.median(wall_eng)):.4f} s")
    wall_ref = None
    if not args.no_reference:
        slow, wall_ref = exact_run(rec)
        worst, dres = _agreement(ref, slow)
        print(f"# reference (tests/reference_building.py): peak base displacement "
              f"{slow['peak_base_displacement']:.12g} m, peak drifts "
              f"{[float(f'{x:.12g}') for x in slow['peak_drift']]} m, residual "
              f"{slow['residual_base_displacement']:.9g} m, "
              f"{int(slow['n_stick_starts'][0])} stick starts, rest at {slow['t_end']:.4g} s, "
              f"energy residual {slow['energy_residual']:.1e}, wall {wall_ref:.2f} s (pure "
              f"Python); engine - reference: peaks {worst:.1e} relative (worst), residual "
              f"{dres:.1e} m")
    log = tempfile.mkstemp(prefix="stickslip-bench-opensees-", suffix=".log")[1]

    def run(delta, n):
        ub, dr, rs, w, c, nf = opensees_run(ops, acc, rec.dt, n, delta, log)
        eb = (ub - pb) / pb
        ed = (dr - pd) / pd
        worst = float(ed[np.argmax(np.abs(ed))])
        return ((delta, n, abs(eb), abs(worst), abs(rs - rb), w, c, nf),
                [f"{eb:+.2e}", f"{worst:+.2e}", f"{abs(rs - rb):.1e}", f"{nf}", f"{w:.3f}",
                 f"{c:.3f}"])

    rows = convergence_table(
        ["pre-slide (m)", "steps per sample", "dt (s)", "base peak rel. error",
         "drift peak rel. error (worst)", "residual error (m)", "failed steps",
         "OpenSees wall s", "CPU s"], args.slips, args.steps, rec.dt, run)
    ok = [r for r in rows if r[2] <= args.target and r[3] <= args.target]
    print()
    if ok:
        best = min(ok, key=lambda r: r[6])
        print(f"cheapest run within {args.target:g} on both peaks: pre-slide {best[0]:.0e} m, "
              f"{best[1]} steps per sample: errors {best[2]:.2e} (base), {best[3]:.2e} "
              f"(drift), CPU {best[6]:.3f} s (wall {best[5]:.3f} s); exact engine CPU "
              f"{t_eng:.4f} s: OpenSees / engine = {best[6] / t_eng:.0f}"
              + ("" if wall_ref is None else f"; pure-Python reference {wall_ref:.2f} s wall"))
    else:
        print(f"no run within {args.target:g} on both peaks")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
