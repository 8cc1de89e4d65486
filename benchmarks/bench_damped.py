"""Cost per event of the extended kernel (dashpot + moving spring support) next to today's.

Not a test; run on demand (``python benchmarks/bench_damped.py``).  One thread, after
JIT warm-up, a = 10, eta = 1/3, Omega in {0.09, 0.6}; in the same process, interleaved
repeats of:

* ``stickslip.simulate`` with zeta = 0, a_A = 0 (the dispatch runs today's kernel),
  optionally next to ``simulate`` as it was at ``--before-rev`` (loaded from git into
  the same process; its kernel call must match today's kernel);
* the extended kernel (``stickslip.damped.simulate_extended``) at zeta = 0, a_A = 0 (the
  price of its generality), zeta = 0.05, zeta = 0.05 with a_A = 1 at Omega_A = Omega
  (one frequency: arcsin), and a_A = 1 at Omega_A = sqrt(2) Omega (two frequencies:
  safe-step search of the sticking end).

Medians over repeats; writes a Markdown report.
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

from stickslip.kernels import engine as eng
from stickslip import simulate

def _ext(a, om, eta, zeta, a_A, om_A, k_end, buf):
    from stickslip.damped import simulate_extended

    return _simulate_with(lambda *args, **kw: simulate_extended(
        *args, zeta=zeta, a_A=a_A, Omega_A=om_A, **kw), a, om, eta, k_end, buf)


def _simulate(a, om, eta, k_end, buf, **kw):
    t_end = 2 * math.pi * k_end / om

    def run():
        tr = simulate(a, om, eta, t_end, outputs=(), **kw)
        buf[eng.FINAL_EVENTS] = tr.n_events
        buf[eng.FINAL_EVALS] = tr.n_vrel_evals

    return run


def _simulate_before(rev):
    """``simulate`` as it was at git revision ``rev`` (before the dispatch), same package."""
    import importlib.util
    import subprocess

    src = subprocess.run(["git", "show", f"{rev}:src/stickslip/solve/trajectory.py"], check=True,
                         capture_output=True, text=True).stdout
    spec = importlib.util.spec_from_loader("stickslip._trajectory_before", loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "stickslip"
    sys.modules[spec.name] = mod  # dataclasses look their module up there
    exec(compile(src, f"{rev}:trajectory.py", "exec"), mod.__dict__)
    return mod.simulate


def _simulate_with(fun, a, om, eta, k_end, buf):
    t_end = 2 * math.pi * k_end / om

    def run():
        tr = fun(a, om, eta, t_end, outputs=())
        buf[eng.FINAL_EVENTS] = tr.n_events
        buf[eng.FINAL_EVALS] = tr.n_vrel_evals

    return run


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--report", default="benchmarks/REPORT-damped.md")
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--periods", type=int, default=10000)
    p.add_argument("--note", default="", help="a sentence about the machine's load")
    p.add_argument("--before-rev", default="",
                   help="git revision whose simulate (no dispatch) is timed alongside; its "
                        "kernel call must match today's kernel (f7f7e63 did until the "
                        "kernel rewrite that followed)")
    args = p.parse_args(argv)
    before = _simulate_before(args.before_rev) if args.before_rev else None
    numba.set_num_threads(1)
    a, eta = 10.0, 1 / 3
    rows = []
    for om in (0.09, 0.6):
        cases = {}
        bufs = {}

        def add(name, make, **kw):
            bufs[name] = np.zeros(eng.N_FINAL)
            cases[name] = make(bufs[name], **kw)

        add("today: simulate(zeta=0, a_A=0)", lambda b: _simulate(a, om, eta, args.periods, b))
        if before is not None:
            add(f"simulate before the extension ({args.before_rev})",
                lambda b: _simulate_with(before, a, om, eta, args.periods, b))
        add("extended kernel, zeta=0, a_A=0",
            lambda b: _ext(a, om, eta, 0.0, 0.0, om, args.periods, b))
        add("extended, zeta=0.05", lambda b: _ext(a, om, eta, 0.05, 0.0, om, args.periods, b))
        add("extended, zeta=0.05, a_A=1, Omega_A=Omega",
            lambda b: _ext(a, om, eta, 0.05, 1.0, om, args.periods, b))
        add("extended, zeta=0.05, a_A=1, Omega_A=sqrt(2) Omega",
            lambda b: _ext(a, om, eta, 0.05, 1.0, math.sqrt(2) * om, args.periods, b))
        times = {k: [] for k in cases}
        for f in cases.values():
            f()  # warm-up (JIT)
        for _ in range(args.repeats):  # interleaved: drifts of a shared machine hit all alike
            for k, f in cases.items():
                t = time.perf_counter()
                f()
                times[k].append(time.perf_counter() - t)
        base = None
        for k in cases:
            med = statistics.median(times[k])
            n_ev = int(bufs[k][eng.FINAL_EVENTS])
            ns = med / n_ev * 1e9
            ns_min = min(times[k]) / n_ev * 1e9
            if base is None:
                base = (ns, ns_min)
            rows.append((om, k, n_ev, ns, ns / base[0], ns_min / base[1],
                         bufs[k][eng.FINAL_EVALS] / n_ev))
    lines = [
        "# Extended kernel (dashpot + moving spring support): cost per event",
        "",
        f"Machine: {platform.machine()}, {platform.processor() or 'unknown CPU'}, "
        f"Python {platform.python_version()}, numba {numba.__version__}; one thread; "
        f"median of {args.repeats} interleaved repeats after JIT warm-up; a = 10, eta = 1/3, "
        f"{args.periods} forcing periods from x0 = v0 = 0; only the final state is stored.",
        "",
        *([args.note, ""] if args.note else []),
        "| Omega | run | events | ns/event (median) | ratio to today's kernel (median) "
        "| ratio (fastest repeat) | evaluations per event |",
        "|---|---|---|---|---|---|---|",
    ]
    for om, k, n_ev, ns, ratio, ratio_min, ev in rows:
        lines.append(f"| {om} | {k} | {n_ev} | {ns:.0f} | {ratio:.2f} | {ratio_min:.2f} | "
                     f"{ev:.1f} |")
    lines += [
        "",
        "Every row goes through the Python wrapper (validation, buffers: the same for "
        "all, negligible over these runs). `simulate(zeta=0, a_A=0)` dispatches to "
        "today's kernel. Evaluations: v_rel (sliding) and 1 - b f_req (two-frequency "
        "sticking) evaluations of the searches.",
        "",
        f"Command: `python benchmarks/bench_damped.py --repeats {args.repeats} "
        f"--periods {args.periods}`",
    ]
    text = "\n".join(lines) + "\n"
    Path(args.report).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
