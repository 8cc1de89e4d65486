"""CPU-time orderings that used to be asserted in the tests (timing is not a test).

The quick trade study (the test config's scene: paper case Omega = 0.6, the quick
settings) is run ``--repeats`` times; each run measures every method's median CPU time
(``time.process_time``).  Reported: whether the exact solver is the cheapest of the
methods that succeeded, with the ratio of the cheapest other method to the slowest exact
setting, per run and as the median over runs.  Exit status 1 when the median ordering
fails.

Usage: python benchmarks/bench_cpu_orderings.py --repeats 5 [--report FILE]
"""

from __future__ import annotations

import argparse
import platform
import statistics

import numpy as np

from stickslip.peers import trade_study


def one_run(repeats_inner):
    ds = trade_study.run_trade_study(cases=trade_study.CASES[1:2],
                                     settings=trade_study.QUICK_SETTINGS,
                                     repeats=repeats_inner)
    exact = ds["method"].values == "exact"
    ok = ds["ok"].values == 1
    cpu = ds["cpu_seconds"].values
    return float(np.min(cpu[~exact & ok]) / np.max(cpu[exact]))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--inner", type=int, default=3, help="repeats inside the trade study")
    p.add_argument("--report", default=None)
    a = p.parse_args(argv)
    ratios = [one_run(a.inner) for _ in range(a.repeats)]
    med = statistics.median(ratios)
    lines = ["# CPU-time orderings (benchmark, not a test)", "",
             f"Machine: {platform.machine()}, Python {platform.python_version()}; "
             f"{a.repeats} runs of the quick trade study, {a.inner} repeats each.", "",
             "cheapest other method / slowest exact setting (> 1: the exact solver is the "
             "cheapest):", "",
             "runs: " + ", ".join(f"{r:.3g}" for r in ratios),
             f"median: **{med:.3g}** ({'holds' if med > 1 else 'FAILS'})", "",
             f"Command: `python benchmarks/bench_cpu_orderings.py --repeats {a.repeats} "
             f"--inner {a.inner}`"]
    text = "\n".join(lines) + "\n"
    print(text)
    if a.report:
        with open(a.report, "w") as fh:
            fh.write(text)
    return 0 if med > 1 else 1


if __name__ == "__main__":
    raise SystemExit(main())
