"""Cost per event of the engine that takes the system as data, beside the closed forms.

Not a test; run on demand (``python benchmarks/bench_pwl.py --report
benchmarks/REPORT-pwl.md``).  One process, one thread, after JIT warm-up; a = 10,
eta = 1/3, Omega in {0.09, 0.6}; every case through :func:`stickslip.simulate` with
its events stored, as a user gets them (the engine in the linear limit through
``solve.pwl_run.run_pwl``, which ``simulate`` sends only hysteretic systems to):

* ``paper``: the paper's closed-form kernel (zeta = 0, linear spring);
* ``extended``: the extended kernel at zeta = 0 (``simulate_extended``) and zeta = 0.05;
* ``engine, linear``: the engine on the paper's model (alpha = 1): the price of one
  code for any matrix;
* ``hysteretic``: alpha = 0.1, u_y = 1 at zeta = 0 and 0.05, through ``simulate``: the
  extended model's closed-form driver with the yielding spring (its fast path);
* ``engine, hysteretic``: the same two through the engine (``run_pwl``), as ``simulate``
  ran them before the fast path.

The last columns divide by the extended kernel at the same zeta (the fast path's target:
<= 1.5 per event) and by the paper's kernel.

and on El Centro (``--records``, needs the ``[records]`` extra): the linear isolator
(its own closed-form kernel) against the hybrid isolator (``spring="bilinear"``,
alpha = 0.1, u_y = 0.02 m) and the engine at alpha = 1, T = 2.5 s, mu = 0.05.

Interleaved repeats (every case once per round), thread CPU time (less disturbed by
the other processes of a shared machine than wall time); medians and the ratios of
medians from this one run.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import time

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder
from run_timing import interleaved_times  # benchmarks/, this script's folder

from stickslip import System, simulate
from stickslip.solve.pwl_run import run_pwl
from stickslip.solve.trajectory import _run_request, simulate_extended

A, ETA = 10.0, 1 / 3
HYST = {"alpha": 0.1, "u_y": 1.0}
# (name, System keywords, how: "simulate", "extended" (the extended kernel whatever the
# parameters) or "engine" (run_pwl), the extended row at the same zeta)
CASES = [
    ("paper", {}, "simulate", "extended zeta=0"),
    ("extended zeta=0", {}, "extended", "extended zeta=0"),
    ("extended zeta=0.05", {"zeta": 0.05}, "simulate", "extended zeta=0.05"),
    ("engine, linear", {}, "engine", "extended zeta=0"),
    ("hysteretic alpha=0.1 u_y=1", HYST, "simulate", "extended zeta=0"),
    ("hysteretic + zeta=0.05", {**HYST, "zeta": 0.05}, "simulate", "extended zeta=0.05"),
    ("engine, hysteretic", HYST, "engine", "extended zeta=0"),
    ("engine, hysteretic + zeta=0.05", {**HYST, "zeta": 0.05}, "engine",
     "extended zeta=0.05"),
]


def _runner(Om, kw, how, periods):
    system = System(A, Om, ETA, **kw)
    t_end = periods * 2 * math.pi / Om
    if how == "simulate":
        return lambda: simulate(system, t_end).n_events
    if how == "extended":
        return lambda: simulate_extended(A, Om, ETA, t_end, **kw).n_events
    req = _run_request(Om, t_end, transient=0.0, phase0=0.0, start_sliding=None, x0=0.0,
                       v0=0.0, root_tol=1e-13, max_events=10**8, max_stored_events=10**8,
                       dt=None, sample_times=None, strobe_phase=None, outputs=None)
    return lambda: run_pwl(system, req).n_events


def _record_rows(repeats):
    from stickslip.records import isolator_response, read_record

    rec = read_record("el_centro")
    cases = [("isolator (linear kernel)", {}),
             ("hybrid alpha=0.1 u_y=0.02 m", {"spring": "bilinear", "alpha": 0.1, "u_y": 0.02}),
             ("engine, alpha=1", {"spring": "bilinear", "alpha": 1.0, "u_y": 1.0})]
    runs = {name: (lambda kw=kw: isolator_response(rec, 2.5, 0.05, **kw)) for name, kw in cases}
    times = interleaved_times(runs, repeats)  # after a JIT warm-up of each
    base = statistics.median(times[cases[0][0]])
    return [(name, statistics.median(ts) * 1e3, statistics.median(ts) / base)
            for name, ts in times.items()]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--periods", type=int, default=200, help="forcing periods a run")
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--records", action="store_true", help="also time El Centro")
    add_report_option(p)
    args = p.parse_args(argv)
    rows = []
    load0 = os.getloadavg()[0]
    for Om in (0.09, 0.6):
        runs = {name: _runner(Om, kw, how, args.periods) for name, kw, how, _ in CASES}
        n_ev = {name: run() for name, run in runs.items()}  # warm-up (JIT) and counts
        times = interleaved_times(runs, args.repeats, warm_up=False)
        per = {name: statistics.median(ts) / n_ev[name] * 1e9 for name, ts in times.items()}
        for name, _, _, ext in CASES:
            rows.append((Om, name, n_ev[name], per[name], per[name] / per["paper"],
                         per[name] / per[ext]))
    lines = ["# The engine that takes the system as data: cost per event", "",
             f"`python benchmarks/bench_pwl.py --periods {args.periods} --repeats "
             f"{args.repeats}`, {platform.node()} ({platform.processor() or 'cpu'}), "
             f"{time.strftime('%Y-%m-%d')}; a = {A}, eta = 1/3, {args.periods} forcing periods "
             f"a run, events stored (through `simulate`); thread CPU time, median of "
             f"{args.repeats} interleaved rounds; load average {load0:.1f} before, "
             f"{os.getloadavg()[0]:.1f} after.", "",
             "| Omega | case | events | ns / event | / paper | / extended, same zeta |",
             "|---|---|---|---|---|---|"]
    for Om, name, n, ns, rp, re in rows:
        lines.append(f"| {Om} | {name} | {n} | {ns:.0f} | {rp:.1f} | {re:.2f} |")
    if args.records:
        lines += ["", "El Centro (RSN6 180), T = 2.5 s, mu = 0.05, whole `isolator_response` "
                  "calls (summary, no history):", "",
                  "| run | ms / call | / linear isolator |", "|---|---|---|"]
        for name, ms, ratio in _record_rows(args.repeats):
            lines.append(f"| {name} | {ms:.2f} | {ratio:.2f} |")
    emit_report(lines, args.report)


if __name__ == "__main__":
    main()
