"""Cost of the hybrid isolator on El Centro: the records kernel with the bearing, the engine.

Not a test; run on demand (``python benchmarks/bench_hybrid.py --report
benchmarks/REPORT-hybrid.md``; needs the ``[records]`` extra for El Centro).  Whole
``isolator_response`` calls (summary, no history), as a user makes them, on El Centro
(RSN6 180), T = 2.5 s, mu = 0.05:

* ``isolator (linear kernel)``: the linear isolator's records kernel (the baseline);
* ``hybrid, records kernel``: ``spring="bilinear"``, alpha = 0.1, u_y = 0.02 m, routed
  to the records kernel with the bearing (:func:`stickslip.records.hybrid.hybrid_kernel_run`);
* ``hybrid, engine``: the same bearing through the engine that takes the system as
  data (:func:`stickslip.records.hybrid.hybrid_isolator_run` and the same dataset
  builder: the path every hybrid call took before the kernel);

and a second bearing (``--alpha``, ``--u-y``) the same way.  Then the same calls with a
history (``dt``, default 0.01 s, to the rest), against the linear isolator's with one:

* ``hybrid, records kernel``: the summary and the samples from one kernel run (two when
  the run rests later than one period after the record);
* ``hybrid, kernel summary + engine samples``: the path history calls took before the
  kernel gave samples (the kernel's summary, the engine's run for the samples);
* ``hybrid, engine``: the engine alone (the path below ``ALPHA_MIN_KERNEL``).

Interleaved rounds (every case once per round), thread CPU time, medians and ratios of
medians from this one run (as ``bench_pwl.py``'s El Centro rows).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder
from run_timing import interleaved_times  # benchmarks/, this script's folder


def _engine_response(rec, period, mu, alpha, u_y):
    """The hybrid summary the way isolator_response built it before the kernel."""
    from stickslip.records.hybrid import hybrid_isolator_run
    from stickslip.records.response import _hybrid_dataset, _raise_hybrid

    run = hybrid_isolator_run(rec, period, mu, mu, 0.0, alpha, u_y)
    _raise_hybrid(run, rec)
    return _hybrid_dataset(run, rec, period, mu, mu, 0.0, None)


def _engine_history(rec, period, mu, alpha, u_y, dt, summary_from_kernel):
    """A hybrid history the way isolator_response built it before the kernel's samples:
    the kernel's summary and the engine's samples, or the engine alone."""
    import math

    import numpy as np

    from stickslip.records.hybrid import hybrid_isolator_run, hybrid_kernel_run
    from stickslip.records.response import _hybrid_dataset, _raise_hybrid

    if summary_from_kernel:
        run = hybrid_kernel_run(rec, period, mu, mu, 0.0, alpha, u_y)
    else:
        run = hybrid_isolator_run(rec, period, mu, mu, 0.0, alpha, u_y)
        _raise_hybrid(run, rec)
    t_last = max(run.obs_rest_time, rec.npts * rec.dt)
    times = dt * np.arange(int(math.floor(t_last / dt + 1e-9)) + 1)
    run.dense = hybrid_isolator_run(rec, period, mu, mu, 0.0, alpha, u_y,
                                    sample_times=times).dense
    return _hybrid_dataset(run, rec, period, mu, mu, 0.0, times)


def _history_rows(repeats, bearings, dt):
    from stickslip.records import isolator_response, read_record

    rec = read_record("el_centro")
    base_name = "isolator (linear kernel), history"
    runs = {base_name: lambda: isolator_response(rec, 2.5, 0.05, dt=dt)}
    for alpha, u_y in bearings:
        tag = f"alpha={alpha} u_y={u_y} m"
        runs[f"hybrid {tag}, records kernel"] = (
            lambda a=alpha, u=u_y: isolator_response(rec, 2.5, 0.05, spring="bilinear",
                                                     alpha=a, u_y=u, dt=dt))
        runs[f"hybrid {tag}, kernel summary + engine samples (before)"] = (
            lambda a=alpha, u=u_y: _engine_history(rec, 2.5, 0.05, a, u, dt, True))
        runs[f"hybrid {tag}, engine"] = (
            lambda a=alpha, u=u_y: _engine_history(rec, 2.5, 0.05, a, u, dt, False))
    times = interleaved_times(runs, repeats)  # after a JIT warm-up of each
    base = statistics.median(times[base_name])
    return [(name, statistics.median(ts) * 1e3, statistics.median(ts) / base)
            for name, ts in times.items()]


def _record_rows(repeats, bearings):
    from stickslip.records import isolator_response, read_record

    rec = read_record("el_centro")
    runs = {"isolator (linear kernel)": lambda: isolator_response(rec, 2.5, 0.05)}
    for alpha, u_y in bearings:
        tag = f"alpha={alpha} u_y={u_y} m"
        runs[f"hybrid {tag}, records kernel"] = (
            lambda a=alpha, u=u_y: isolator_response(rec, 2.5, 0.05, spring="bilinear",
                                                     alpha=a, u_y=u))
        runs[f"hybrid {tag}, engine"] = (
            lambda a=alpha, u=u_y: _engine_response(rec, 2.5, 0.05, a, u))
    times = interleaved_times(runs, repeats)  # after a JIT warm-up of each
    base = statistics.median(times["isolator (linear kernel)"])
    return [(name, statistics.median(ts) * 1e3, statistics.median(ts) / base)
            for name, ts in times.items()]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--alpha", type=float, default=0.3, help="the second bearing's alpha")
    p.add_argument("--u-y", type=float, default=0.005, help="the second bearing's u_y (m)")
    p.add_argument("--dt", type=float, default=0.01, help="the history's sample step (s)")
    add_report_option(p)
    args = p.parse_args(argv)
    bearings = [(0.1, 0.02), (args.alpha, args.u_y)]
    load0 = os.getloadavg()[0]
    rows = _record_rows(args.repeats, bearings)
    load1 = os.getloadavg()[0]
    hist = _history_rows(args.repeats, bearings, args.dt)
    load2 = os.getloadavg()[0]
    lines = ["# The hybrid isolator on the records kernel: cost per call", "",
             f"`python benchmarks/bench_hybrid.py --repeats {args.repeats}`, {platform.node()} "
             f"({platform.processor() or 'cpu'}, {os.cpu_count()} logical CPUs), "
             f"{time.strftime('%Y-%m-%d')}; load average {load0:.2f} before, {load1:.2f} "
             f"after.  El Centro (RSN6 180), T = 2.5 s, mu = 0.05, whole "
             f"`isolator_response` calls (summary, no history); thread CPU time, median of "
             f"{args.repeats} interleaved rounds.", "",
             "| run | ms / call | / linear isolator |", "|---|---|---|"]
    for name, ms, ratio in rows:
        lines.append(f"| {name} | {ms:.2f} | {ratio:.2f} |")
    lines += ["", f"With a history (`dt = {args.dt}` s, to the rest), the same way; load "
              f"average {load2:.2f} after.", "",
              "| run, with history | ms / call | / linear isolator with history |",
              "|---|---|---|"]
    for name, ms, ratio in hist:
        lines.append(f"| {name} | {ms:.2f} | {ratio:.2f} |")
    emit_report(lines, args.report)


if __name__ == "__main__":
    main()
