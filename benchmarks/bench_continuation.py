"""Cost of one continued branch and of one boundary curve (issue 26).

Each case runs once per repeat in this process, kernels compiled beforehand (a short
warm-up branch), one numba thread; wall and CPU (process) time, the batch-kernel runs
and the points.  The load average is printed before and after: on a shared machine the
wall time is an upper bound, the CPU time and the kernel runs are the better measures.

    .venv/bin/python benchmarks/bench_continuation.py [--repeat 3] [--long]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

SESER_125 = (0.05193308254918988, 0.1010879826911531)


def _cases(long):
    from stickslip.continuation import continue_boundary, continue_doubled, continue_orbit

    eta = 1.0 / 3.0
    state = {}

    def seser():
        state["seser"] = continue_orbit(10.0, 0.125, eta, parameter="Omega", stop=0.118,
                                        step=0.002, max_step=0.01, x0=SESER_125[0],
                                        v0=SESER_125[1])
        return state["seser"]

    cases = [
        ("branch: sliding cycle, Omega 0.6 -> its grazing end (a = 10)",
         lambda: continue_orbit(10.0, 0.6, eta, parameter="Omega", stop=0.3), "step"),
        ("branch: SESER, Omega 0.125 -> 0.118 through its period doubling", seser, "step"),
        ("branch: the doubled (period-2) orbit from that period doubling",
         lambda: continue_doubled(state["seser"], stop=0.125, step=0.002, max_step=0.01),
         "step"),
        ("curve: (17) a = eta g(Omega), Omega 0.6 -> 0.36",
         lambda: continue_boundary(10.0, 0.6, eta, parameter="a", toward=0.1,
                                   parameter2="Omega", stop=0.36), "point"),
        ("curve: fold of SESER, a 10 -> 9.5",
         lambda: continue_boundary(10.0, 0.116, eta, parameter="Omega", toward=0.125,
                                   parameter2="a", stop=9.5, kind="fold",
                                   x0=0.4706917131315765, v0=-0.2203026836851769,
                                   step2=0.05, max_step2=0.1), "point"),
    ]
    if long:
        cases.append(("curve: period doubling of SESER, a 10 -> 14.37 (turn) -> 10.47",
                      lambda: continue_boundary(10.0, 0.125, eta, parameter="Omega",
                                                toward=0.118, parameter2="a", stop=14.5,
                                                kind="period_doubling", x0=SESER_125[0],
                                                v0=SESER_125[1], step2=0.25, max_step2=0.5),
                      "point"))
    return cases


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--long", action="store_true", help="also the period-doubling curve")
    args = ap.parse_args(argv)
    from stickslip.continuation import continue_orbit

    continue_orbit(10.0, 0.6, 1 / 3, parameter="Omega", stop=0.59)  # compile / load kernels
    print(f"# {platform.machine()}, {os.cpu_count()} cores, {platform.processor() or ''}")
    print(f"# load average before: {os.getloadavg()}")
    print("| run | points | kernel runs | wall (s), median | CPU (s), median |")
    print("|---|---|---|---|---|")
    for name, run, dim in _cases(args.long):
        walls, cpus = [], []
        for _ in range(args.repeat):
            w, c = time.perf_counter(), time.process_time()
            ds = run()
            walls.append(time.perf_counter() - w)
            cpus.append(time.process_time() - c)
        print(f"| {name} | {ds.sizes[dim]} | {int(ds.attrs['kernel_runs'])} | "
              f"{statistics.median(walls):.2f} ({min(walls):.2f}-{max(walls):.2f}) | "
              f"{statistics.median(cpus):.2f} |", flush=True)
    print(f"# load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
