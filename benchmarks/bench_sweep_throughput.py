"""Sweep throughput: parameter points x forcing periods per second, exact solver vs peers.

A 2-D (a, Omega) sweep at the paper's settings (eta = 1/3, a in [0.1, 100], Omega in
[0.05, 10], log-spaced, from rest) -- not a test; run on demand:

* ``paper``: the exact solver's batch kernel (``stickslip.solve.sweep.run_sweep``, 2 threads)
  on an n x n grid over 700 forcing periods (500 transient + 200 recorded, the
  classification defaults), stroboscopic output;
* ``common``: a smaller grid and horizon run by the exact kernel (2 threads), diffrax
  ``jax.vmap`` over all points (one jitted call, CPU) and numbalsoda in a loop;
* ``small``: a smaller one still, adding PathSim in a loop (pure Python, seconds per
  point) next to the exact kernel.

Every tier runs from rest; the compile time (first call) is reported apart; timings
are wall-clock medians of ``--repeats`` after the first call, all methods in the same
process one after another.  The peers' final positions are compared with the exact
solver's (chaotic points may differ by O(1): a count is reported).
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import time

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder

import numpy as np

ETA = 1.0 / 3.0


def grid(n):
    a = np.geomspace(0.1, 100.0, n)
    om = np.geomspace(0.05, 10.0, n)
    AA, OM = np.meshgrid(a, om, indexing="ij")
    return AA.ravel(), OM.ravel()


def timed(fun, repeats):
    t0 = time.perf_counter()
    out = fun()
    first = time.perf_counter() - t0
    ts = []
    # at least `repeats`; calls under a second are repeated until 2 s are spent (at most
    # 101): on a shared machine a millisecond call's median needs many samples
    while len(ts) < repeats or (sum(ts) < 2.0 and len(ts) < 101):
        t0 = time.perf_counter()
        out = fun()
        ts.append(time.perf_counter() - t0)
    return out, first, statistics.median(ts)


def exact(a, om, periods, repeats, threads=2):
    from stickslip.solve.sweep import run_sweep

    def run():
        return run_sweep(a, om, ETA, n_transient=periods - 1, n_record=1, outputs=("strobe",),
                         threads=threads)["final"][:, 1]
    return timed(run, repeats)


def diffrax_vmap(a, om, periods, repeats, rtol):
    from stickslip.peers.simulators import diffrax_sweep

    def run():
        out = diffrax_sweep(a, om, ETA, n_periods=periods, rtol=rtol)
        x = np.where(out["ok"], out["x"], np.nan)
        return x
    return timed(run, repeats)


def loop(fun, a, om, periods, repeats, rtol):
    def run():
        xs = np.empty(a.size)
        for i in range(a.size):
            T = 2 * math.pi / om[i]
            r = fun(a[i], om[i], ETA, periods * T, rtol=rtol, sample_t=[periods * T])
            xs[i] = r.sample_x[-1] if r.ok else np.nan
        return xs
    return timed(run, repeats)


def row(name, n_pts, periods, first, med, x=None, x_ref=None, note=""):
    rate = n_pts * periods / med
    agree = ""
    if x is not None:
        d = np.abs(x - x_ref)
        agree = (f"{int(np.sum(d < 1e-4))}/{n_pts} within 1e-4 (median |dx| "
                 f"{np.nanmedian(d):.1e}; {int(np.sum(~np.isfinite(x)))} failed)")
    return (name, n_pts, periods, first, med, rate, agree, note)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    add_report_option(p)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--n-paper", type=int, default=24)
    p.add_argument("--n-common", type=int, default=12)
    p.add_argument("--periods-common", type=int, default=10)
    p.add_argument("--n-small", type=int, default=3)
    p.add_argument("--periods-small", type=int, default=2)
    p.add_argument("--rtol", type=float, default=1e-8, help="peers' rtol (PathSim: 1e-6)")
    p.add_argument("--skip-pathsim", action="store_true")
    args = p.parse_args(argv)
    import numba

    from stickslip.peers import simulators as peers

    tiers = []
    a, om = grid(args.n_paper)
    P = 700
    _, first, med = exact(a, om, P, args.repeats)
    tiers.append(("paper", [row("exact run_sweep (2 threads)", a.size, P, first, med)]))

    a, om = grid(args.n_common)
    P = args.periods_common
    x_ref, first, med = exact(a, om, P, args.repeats)
    rows = [row("exact run_sweep (2 threads)", a.size, P, first, med)]
    if peers.peer_available("diffrax"):
        x, first, med = diffrax_vmap(a, om, P, args.repeats, args.rtol)
        rows.append(row(f"diffrax vmap (jit, CPU; Tsit5, rtol {args.rtol:g})", a.size, P,
                        first, med, x, x_ref))
    if peers.peer_available("numbalsoda"):
        x, first, med = loop(peers.numbalsoda_switch, a, om, P, args.repeats, args.rtol)
        rows.append(row(f"numbalsoda LSODA loop (rtol {args.rtol:g})", a.size, P, first, med,
                        x, x_ref))
    tiers.append(("common", rows))

    if not args.skip_pathsim and peers.peer_available("pathsim"):
        a, om = grid(args.n_small)
        P = args.periods_small
        x_ref, first, med = exact(a, om, P, args.repeats)
        rows = [row("exact run_sweep (2 threads)", a.size, P, first, med)]
        x, first, med = loop(peers.pathsim_switch, a, om, P, 1, 1e-6)
        rows.append(row("PathSim loop (RKDP54, rtol 1e-6)", a.size, P, first, med, x, x_ref,
                        "1 repeat"))
        tiers.append(("small", rows))

    import importlib.metadata as md

    vers = []
    for pkg in ("numba", "jax", "diffrax", "numbalsoda", "pathsim"):
        try:
            vers.append(f"{pkg} {md.version(pkg)}")
        except md.PackageNotFoundError:
            vers.append(f"{pkg} absent")
    lines = [
        "# Sweep throughput: parameter points x forcing periods per second",
        "",
        f"Machine: {platform.machine()}, 2 cores shared with other jobs (numbers are noisy; "
        f"ratios are within one run), Python {platform.python_version()}, "
        + ", ".join(vers) + f"; numba threads available {numba.config.NUMBA_NUM_THREADS}. "
        "No accelerator was available to this task: diffrax ran on the CPU only.",
        "",
        "Grid: a in [0.1, 100] x Omega in [0.05, 10], log-spaced, eta = 1/3, from rest. "
        f"Wall-clock median of >= {args.repeats} repeats (calls under a second: as many as "
        "fit in 2 s, up to 101) after a first (compiling) call, "
        "whose time is the 'first call' column.",
        "",
    ]
    for tier, rows in tiers:
        lines += [f"## {tier}", "",
                  "| method | points | periods | first call (s) | time (s) | "
                  "points x periods / s | ratio exact / method | final x vs exact | note |",
                  "|---|---|---|---|---|---|---|---|---|"]
        ex_rate = rows[0][5]
        for name, n_pts, per, first, med, rate, agree, note in rows:
            lines.append(f"| {name} | {n_pts} | {per} | {first:.3g} | {med:.3g} | {rate:.3g} | "
                         f"{ex_rate / rate:.3g} | {agree} | {note} |")
        lines.append("")
    lines += [f"Command: `python benchmarks/bench_sweep_throughput.py --repeats {args.repeats} "
              f"--n-paper {args.n_paper} --n-common {args.n_common} --periods-common "
              f"{args.periods_common} --n-small {args.n_small} --periods-small "
              f"{args.periods_small} --rtol {args.rtol:g}`"]
    emit_report(lines, args.report)


if __name__ == "__main__":
    main()
