"""Cost per event of the extended kernel (dashpot + moving spring support) next to today's.

Not a test; run on demand (``python benchmarks/bench_damped.py``).  One thread, after
JIT warm-up, a = 10, eta = 1/3, Omega in {0.09, 0.6}; in the same process, interleaved
repeats of:

* ``stickslip.simulate`` with zeta = 0, a_A = 0 (the dispatch runs today's kernel),
  optionally next to ``simulate`` as it was at ``--before-rev`` (loaded from git into
  the same process; its kernel call must match today's kernel);
* the extended kernel (``stickslip.damped.simulate_extended``) at zeta = 0, a_A = 0 (the
  price of its generality), zeta = 0.05, zeta = 0.05 with a_A = 1 at Omega_A = Omega
  (one frequency: arcsin), zeta = 0.2 with a_A = 1 at Omega_A = 0.6 (one frequency at
  Omega = 0.6, two at 0.09), and a_A = 1 at Omega_A = sqrt(2) Omega (two frequencies:
  safe-step search of the sticking end);
* optionally (``--ext-before REV``) the extended kernel as it was at git revision REV
  (``kernels/damped_*.py`` loaded from git into the same process, run through the same
  wrapper), for the same extended cases: its time next to today's and the largest
  difference of the final (x, v).

By default every run stores its events and returns them, as a user's ``simulate``
call does (``--store none``: the final state only, the kernels' own cost).

Times are thread CPU time by default (``--clock wall`` for wall time): on a shared
machine it is less disturbed by other processes.  Medians over repeats; writes a
Markdown report.
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import sys
import time
from pathlib import Path

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder

import numba
import numpy as np

from stickslip.kernels import engine as eng
from stickslip import simulate

def _ext(a, om, eta, zeta, a_A, om_A, k_end, buf, kern=None, final=None):
    """A run of the extended kernel (today's, or the module ``kern``) through the wrapper."""
    from stickslip.damped import simulate_extended
    from stickslip.model.system import System
    from stickslip.solve import trajectory as tj

    if kern is None:
        fun = (lambda *args, **kw: simulate_extended(*args, zeta=zeta, a_A=a_A, Omega_A=om_A,
                                                     **kw))
    else:
        def fun(a, om, eta, t_end, outputs):
            system = System(a, om, eta, zeta=zeta, a_A=a_A, Omega_A=om_A)
            req = tj._run_request(om, t_end, transient=0.0, phase0=0.0, start_sliding=None,
                                  x0=0.0, v0=0.0, root_tol=tj.DEFAULT_ROOT_TOL,
                                  max_events=10**9, max_stored_events=10**7, dt=None,
                                  sample_times=None, strobe_phase=0.0, outputs=outputs)
            return tj._simulate(system, req, _runner(kern), False)
    return _simulate_with(fun, a, om, eta, k_end, buf, final)


def _runner(kern):
    """``trajectory._run_extended`` with the kernel module ``kern`` (events as asked)."""
    import inspect

    from stickslip.solve import trajectory as tj

    # kernels since the one-pass change take max_store (after max_events), grow their
    # event buffers from a guess and return them; an older one gets room for
    # max_stored_events rows (np.empty only reserves them)
    grows = "max_store" in inspect.signature(kern.run_point_ext.py_func).parameters

    def run(system, req):
        w = req.window
        final = np.zeros(eng.N_FINAL)
        rows = (tj._store_guess(system, req) if grows else req.max_store) \
            if "events" in req.outs else 0
        ev_buf = np.empty((rows, 4))
        head = (system.a, system.Omega, system.eta, system.zeta, system.a_A, system.omega_a,
                system.phi_A, req.x0, req.v0, req.phase0, req.sig_start, w.k_end, w.th_end,
                w.k_rec, w.th_rec, req.root_tol, req.max_events) + (
                    (req.max_store,) if grows else ())
        res = kern.run_point_ext(*head, ev_buf, np.zeros((0, 3)), w.st_phase, req.st_buf,
                                 req.dense_t, req.dense_buf, final, np.zeros((0, 2, 2)),
                                 np.zeros((0, 3)))
        status, n_ev, n_se, n_st, n_d = res[:5]
        return (status, n_ev, n_se, n_st, n_d, res[5] if grows else ev_buf,
                np.zeros((0, 3)), final)
    return run


def _kernel_before(rev):
    """``kernels/damped_phases.py`` and ``damped_engine.py`` at ``rev``, as a package.

    Written into a temporary folder (numba caches by file); their relative imports of
    the paper's kernels point at today's package, so only the extended kernel is old
    (a sibling module that today's package no longer has is taken from ``rev`` too).
    """
    import importlib
    import re
    import subprocess
    import tempfile

    today = Path(__file__).resolve().parents[1] / "src" / "stickslip" / "kernels"
    root = Path(tempfile.mkdtemp(prefix="bench_damped_"))
    pkg = root / "damped_before"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    todo = ["damped_phases", "damped_engine"]
    while todo:
        name = todo.pop()
        src = subprocess.run(["git", "show", f"{rev}:src/stickslip/kernels/{name}.py"],
                             check=True, capture_output=True, text=True).stdout

        def rewrite(m):
            mod = m.group(1)
            if mod.startswith("damped_") or not (today / f"{mod}.py").exists():
                if not (pkg / f"{mod}.py").exists() and mod not in todo:
                    todo.append(mod)
                return m.group(0)
            return f"from stickslip.kernels.{mod} import"

        src = re.sub(r"^from \.(\w+) import", rewrite, src, flags=re.MULTILINE)
        (pkg / f"{name}.py").write_text(src)
    sys.path.insert(0, str(root))
    return importlib.import_module("damped_before.damped_engine")


def _simulate(a, om, eta, k_end, buf, **kw):
    t_end = 2 * math.pi * k_end / om

    def run():
        tr = simulate(a, om, eta, t_end, outputs=STORE[0], **kw)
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


def _simulate_with(fun, a, om, eta, k_end, buf, final=None):
    t_end = 2 * math.pi * k_end / om

    def run():
        tr = fun(a, om, eta, t_end, outputs=STORE[0])
        buf[eng.FINAL_EVENTS] = tr.n_events
        buf[eng.FINAL_EVALS] = tr.n_vrel_evals
        if final is not None:
            final[:] = tr.final_state["x"], tr.final_state["v"]

    return run


#: What every run stores (set from ``--store``): the events, or nothing.
STORE = [("events",)]

EXT_CASES = (  # (name, zeta, a_A, Omega_A as a function of Omega)
    ("extended kernel, zeta=0, a_A=0", 0.0, 0.0, lambda om: om),
    ("extended, zeta=0.05", 0.05, 0.0, lambda om: om),
    ("extended, zeta=0.05, a_A=1, Omega_A=Omega", 0.05, 1.0, lambda om: om),
    ("extended, zeta=0.2, a_A=1, Omega_A=0.6", 0.2, 1.0, lambda om: 0.6),
    ("extended, zeta=0.05, a_A=1, Omega_A=sqrt(2) Omega", 0.05, 1.0,
     lambda om: math.sqrt(2) * om),
)


def _time_cases(cases, repeats, clock=time.thread_time):
    """Seconds per run of each case: warm-up, then ``repeats`` interleaved rounds."""
    times = {k: [] for k in cases}
    for f in cases.values():
        f()  # warm-up (JIT)
    for _ in range(repeats):  # interleaved: drifts of a shared machine hit all alike
        for k, f in cases.items():
            t = clock()
            f()
            times[k].append(clock() - t)
    return times


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    add_report_option(p)
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--periods", type=int, default=10000)
    p.add_argument("--note", default="", help="a sentence about the machine's load")
    p.add_argument("--before-rev", default="",
                   help="git revision whose simulate (no dispatch) is timed alongside; its "
                        "kernel call must match today's kernel (f7f7e63 did until the "
                        "kernel rewrite that followed)")
    p.add_argument("--ext-before", default="",
                   help="git revision whose extended kernel (kernels/damped_*.py) is timed "
                        "alongside today's, same wrapper")
    p.add_argument("--only", default="", help="comma-separated Omega values (default: all)")
    p.add_argument("--store", choices=("events", "none"), default="events",
                   help="what each run stores and returns: its events (default, as a "
                        "user's simulate call) or nothing but the final state")
    p.add_argument("--clock", choices=("thread", "wall"), default="thread",
                   help="thread CPU time (default: least disturbed by other processes on a "
                        "shared machine) or wall time")
    args = p.parse_args(argv)
    STORE[0] = ("events",) if args.store == "events" else ()
    before = _simulate_before(args.before_rev) if args.before_rev else None
    kern_before = _kernel_before(args.ext_before) if args.ext_before else None
    numba.set_num_threads(1)
    a, eta = 10.0, 1 / 3
    oms = [float(v) for v in args.only.split(",")] if args.only else [0.09, 0.6]
    rows = []
    for om in oms:
        cases = {}
        bufs = {}
        finals = {}

        def add(name, make):
            bufs[name] = np.zeros(eng.N_FINAL)
            finals[name] = np.zeros(2)
            cases[name] = make(bufs[name], finals[name])

        add("today: simulate(zeta=0, a_A=0)", lambda b, f: _simulate(a, om, eta, args.periods, b))
        if before is not None:
            add(f"simulate before the extension ({args.before_rev})",
                lambda b, f: _simulate_with(before, a, om, eta, args.periods, b))
        for name, z, aa, oa in EXT_CASES:
            add(name, lambda b, f: _ext(a, om, eta, z, aa, oa(om), args.periods, b, final=f))
            if kern_before is not None:
                add(f"{name} [{args.ext_before}]",
                    lambda b, f: _ext(a, om, eta, z, aa, oa(om), args.periods, b,
                                      kern=kern_before, final=f))
        times = _time_cases(cases, args.repeats,
                            time.thread_time if args.clock == "thread" else time.perf_counter)
        base = None
        for k in cases:
            med = statistics.median(times[k])
            n_ev = int(bufs[k][eng.FINAL_EVENTS])
            ns = med / n_ev * 1e9
            ns_min = min(times[k]) / n_ev * 1e9
            if base is None:
                base = (ns, ns_min)
            diff = ""
            if k.endswith(f"[{args.ext_before}]"):
                now = k[:-len(f" [{args.ext_before}]")]
                t_now = statistics.median(times[now])
                diff = (f"today/before {t_now / med:.2f}; final (x, v) diff "
                        f"{np.abs(finals[now] - finals[k]).max():.1e}")
            rows.append((om, k, n_ev, ns, ns / base[0], ns_min / base[1],
                         bufs[k][eng.FINAL_EVALS] / n_ev, diff))
    lines = [
        "# Extended kernel (dashpot + moving spring support): cost per event",
        "",
        f"Machine: {platform.machine()}, {platform.processor() or 'unknown CPU'}, "
        f"Python {platform.python_version()}, numba {numba.__version__}; one thread; "
        f"{'thread CPU' if args.clock == 'thread' else 'wall'} time, "
        f"median of {args.repeats} interleaved repeats after JIT warm-up; a = 10, eta = 1/3, "
        f"{args.periods} forcing periods from x0 = v0 = 0; "
        + ("the events are stored and returned (as simulate returns them)."
           if args.store == "events" else "only the final state is stored."),
        "",
        *([args.note, ""] if args.note else []),
        "| Omega | run | events | ns/event (median) | ratio to today's kernel (median) "
        "| ratio (fastest repeat) | evaluations per event | against the revision before |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for om, k, n_ev, ns, ratio, ratio_min, ev, diff in rows:
        lines.append(f"| {om} | {k} | {n_ev} | {ns:.0f} | {ratio:.2f} | {ratio_min:.2f} | "
                     f"{ev:.1f} | {diff} |")
    lines += [
        "",
        "Every row goes through the Python wrapper (validation, buffers: the same for "
        "all, negligible over these runs). `simulate(zeta=0, a_A=0)` dispatches to "
        "today's kernel. Evaluations: v_rel (sliding) and 1 - b f_req (two-frequency "
        "sticking) evaluations of the searches. Rows marked [REV]: the extended kernel "
        "of that revision, same process and wrapper.",
        "",
        f"Command: `python benchmarks/bench_damped.py --repeats {args.repeats} "
        f"--periods {args.periods}"
        + (" --store none" if args.store == "none" else "")
        + (f" --ext-before {args.ext_before}" if args.ext_before else "")
        + (" --clock wall" if args.clock == "wall" else "") + "`",
    ]
    emit_report(lines, args.report)


if __name__ == "__main__":
    main()
