"""Solver benchmark on the paper's workloads (not a test; run with `make benchmark`).

Measures, after JIT warm-up, on one thread:

* events per second for a = 10, eta = 1/3, Omega in {0.09, 0.6}, 2000 forcing periods;
* the cost of one evaluation of v_rel (and its slope) in the same process, so the
  cost per event can be quoted as a multiple of it;
* v_rel evaluations per event spent by the sliding-end search.

Medians over repeats; writes a Markdown report.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from pathlib import Path

import numba
import numpy as np
from numba import njit

from stickslip import _engine as eng
from stickslip._phases import SlidePhase, slide_point


@njit(cache=True)
def _vrel_loop(n, ph):
    acc = 0.0
    s = 0.0
    for _ in range(n):
        s += 1e-3  # a new argument each time: nothing can be hoisted
        p = slide_point(s, ph)
        acc += p.g + p.d1
    return acc


def time_vrel(repeats):
    n = 2_000_000
    args = (n, SlidePhase(1.0, 0.3, 0.0, 5.0, 5.0, 6.0, 3.6, 2.16, 0.2, 0.98, 0.6))
    _vrel_loop(1000, args[1])
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        _vrel_loop(*args)
        out.append((time.perf_counter() - t) / n)
    return statistics.median(out)


def time_run(a, om, eta, periods, repeats):
    buf = np.zeros(eng.N_FINAL)
    out = eng.Outputs(np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((0, 2)), np.zeros(0),
                      np.zeros((0, 3)), np.zeros((0, 2, 2)), np.zeros((0, 3)), buf)
    win = eng.Window(periods, 0.0, 0, 0.0, 0.0)

    def once():
        return eng.run_point(a, om, eta, 0.0, 0.0, 0.0, 0.0, win, 1e-13, 10**9, 0, out)

    once()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        once()
        times.append(time.perf_counter() - t)
    n_ev = int(buf[eng.FINAL_EVENTS])
    n_eval = int(buf[eng.FINAL_EVALS])
    return statistics.median(times), n_ev, n_eval


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--report", default="benchmarks/REPORT-solver.md")
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--periods", type=int, default=2000)
    args = p.parse_args(argv)
    numba.set_num_threads(1)
    t_vrel = time_vrel(args.repeats)
    rows = []
    for om in (0.09, 0.6):
        t, n_ev, n_eval = time_run(10.0, om, 1 / 3, args.periods, args.repeats)
        per_ev = t / n_ev
        rows.append((om, n_ev, t, n_ev / t, per_ev * 1e9, per_ev / t_vrel, n_eval / n_ev))
    lines = [
        "# Solver benchmark (paper's workloads)",
        "",
        f"Machine: {platform.machine()}, {platform.processor() or 'unknown CPU'}, "
        f"Python {platform.python_version()}, numba {numba.__version__}; one thread; "
        f"median of {args.repeats} repeats after JIT warm-up; {args.periods} forcing periods "
        "from x0 = v0 = 0; only the final state is stored (no per-event output).",
        "",
        f"One evaluation of v_rel and its slope (the search's unit of work): "
        f"**{t_vrel * 1e9:.1f} ns** (same run).",
        "",
        "| Omega | events | time (s) | events/s | ns/event | cost per event (v_rel evals) "
        "| v_rel evals per event (search) |",
        "|---|---|---|---|---|---|---|",
    ]
    for om, n_ev, t, rate, ns, mult, evals in rows:
        lines.append(f"| {om} | {n_ev} | {t:.4f} | {rate:.3g} | {ns:.0f} | {mult:.1f} | "
                     f"{evals:.1f} |")
    lines += [
        "",
        "Targets (issue 2): <= 500 ns per event (>= 2e6 events/s per core), <= 25 v_rel "
        "evaluations per event; aim <= 200 ns.",
        "",
        f"Command: `python benchmarks/bench_solver.py --repeats {args.repeats} "
        f"--periods {args.periods}`",
    ]
    text = "\n".join(lines) + "\n"
    Path(args.report).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
