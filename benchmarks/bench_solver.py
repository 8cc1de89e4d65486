"""Solver benchmark on the paper's workloads (not a test; run with `make benchmark`).

Measures, after JIT warm-up, on one thread, before and after in the same run:

* the kernel's time per event for a = 10, eta = 1/3, Omega in {0.09, 0.6},
  2000 forcing periods from rest, final state only; and with tangent
  propagation (one-period Jacobians and stroboscopic samples every period);
* v_rel evaluations per event spent by the sliding-end search;
* ``simulate()`` (events stored) per event, against the kernel's own time;
* the cost of one evaluation of v_rel and its derivatives;
* with ``--api ROUNDS``: what a user gets from ``simulate`` (events stored, as
  returned): a call with no event, an 80-event call and the cost per event of a
  40000-period run at Omega = 0.6, today against ``--api-baseline`` (6dbed95) loaded
  beside today's tree; and per event, the extended model (zeta = 0.05, and zeta = 0.05
  with a_A = 1 at Omega_A = Omega) against the paper's at Omega = 0.09 and 0.6.  The
  trees alternate round by round; medians over the rounds, ratios from the same run.

"Before" is the package at git revision ``--baseline`` (extracted from git
into a temporary directory and imported as ``stickslip_before``), so both
are timed interleaved, in one process, under the same machine load.  Times
are thread CPU time (``time.thread_time``): on a shared machine it is less
disturbed by other processes than wall time.  Medians over repeats; writes a
Markdown report.

Two copies of the kernels in one process do not run alike: measured on the
development VM, the copy compiled first ran up to 20 % faster than the same
source compiled second (the kernels of one tree loaded twice), whichever tree it
was.  ``--alternate N`` therefore adds a table from separate processes: N
rounds, each tree (baseline and this one) in a fresh process of its own in
alternating order, the kernel's time per event the median over the rounds of
each process's fastest of ``--repeats`` runs.  That table is the gate for a
kernel change (``no slower in steady state``).
"""

from __future__ import annotations

import argparse
import importlib
import io
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder
from run_timing import interleaved_times  # benchmarks/, this script's folder

import numba
import numpy as np
from numba import njit

import stickslip
from stickslip.kernels import engine as eng
from stickslip import simulate
from stickslip.kernels.phases import SlidePhase, slide_point

ROOT = Path(__file__).resolve().parents[1]
A, ETA = 10.0, 1 / 3
NOTES = Path(__file__).with_name("REPORT-solver-notes.md")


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
    ph = SlidePhase(1.0, 0.3, 0.0, 5.0, 5.0, 6.0, 3.6, 2.16, math.sin(0.2), math.cos(0.2), 0.6)
    _vrel_loop(1000, ph)
    out = []
    for _ in range(repeats):
        t = time.thread_time()
        _vrel_loop(n, ph)
        out.append((time.thread_time() - t) / n)
    return statistics.median(out)


def load_revision(rev, name):
    """The package at git revision ``rev`` importable as ``name``, beside today's (or None).

    Extracted once into ``<tmp>/stickslip-<rev>/<name>`` and kept: numba's cache knows a
    kernel by its source file's path and stamp (git archive stamps the commit time), so
    the revision's kernels compile in the first run only, into a cache of their own in
    that folder.  Its kernel modules are imported here, with numba's cache directory
    pointed there; today's kernel modules that the API imports lazily are imported
    first (a kernel module decorated while the other tree's cache is numba's would be
    cached there), and numba's cache directory is today's again on return.

    Its absolute imports of ``stickslip`` are pointed at the copy.  The revision's
    namedtuple classes are renamed (``Window`` -> ``Window_<rev>``): numba
    dispatches a call whose namedtuple argument has the name and fields of another
    class seen before through its slow path (measured: 2 us -> 85 us a call), so the
    tree loaded second would pay ~150 us per ``simulate`` for sharing today's names.
    """
    import numba.core.config as numba_config

    from stickslip.kernels import damped_engine  # noqa: F401 (today's, see above)
    from stickslip.kernels import cache as today_cache

    folder = Path(tempfile.gettempdir()) / f"stickslip-{rev}"
    if not (folder / name).is_dir():
        try:
            blob = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src/stickslip"],
                                  capture_output=True, check=True).stdout
        except (OSError, subprocess.CalledProcessError):
            return None
        folder.mkdir(exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix="extract-", dir=folder))
        with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
            tar.extractall(tmp, filter="data")
        for src in (tmp / "src" / "stickslip").rglob("*.py"):
            text = src.read_text(encoding="utf-8")
            renamed = re.sub(r'namedtuple\(\s*"(\w+)"', rf'namedtuple("\1_{rev}"', text)
            # absolute imports of the package (the layered layout) import this copy
            renamed = re.sub(r"^(\s*)(from|import) stickslip\b", rf"\1\2 {name}", renamed,
                             flags=re.MULTILINE)
            if renamed != text:
                src.write_text(renamed, encoding="utf-8")
                os.utime(src, (0, 0))  # a fixed stamp: numba's cache knows the file again
        (tmp / "src" / "stickslip").rename(folder / name)
    saved = {k: os.environ.get(k) for k in (today_cache.BASE_VAR, "NUMBA_CACHE_DIR")}
    os.environ[today_cache.BASE_VAR] = str(folder / "numba")
    sys.path.insert(0, str(folder))
    try:
        pkg = importlib.import_module(name)
        for mod in ("_engine", "_damped_engine", "kernels.engine", "kernels.damped_engine"):
            try:
                importlib.import_module(f"{name}.{mod}")
            except ImportError:
                pass  # the other layout
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        numba_config.CACHE_DIR = today_cache.configure()
    return pkg


def load_baseline(rev):
    """The package at git revision ``rev`` as module ``stickslip_before`` (or None)."""
    return load_revision(rev, "stickslip_before")


#: ``simulate`` calls of the per-call table: (name, Omega, forcing periods (or minus a
#: horizon in tau), calls per timed batch).
API_CALLS = (
    ("no event (t_end = 1)", 0.6, -1.0, 400),
    ("80 events (40 T)", 0.6, 40, 100),
    ("40000 T, per event", 0.6, 40000, 1),
)
#: The extended model against the paper's, per event with the events stored.
API_EXT = (("paper", {}), ("zeta = 0.05", {"zeta": 0.05}),
           ("zeta = 0.05, a_A = 1, Omega_A = Omega", {"zeta": 0.05, "a_A": 1.0}))


def api_cases(periods):
    """{case: (Omega, t_end, model keywords, calls per batch)} of :func:`api_table`."""
    cases = {}
    for name, om, k, n in API_CALLS:
        cases[name] = (om, 2 * math.pi * k / om if k > 0 else -k, {}, n)
    for om in (0.09, 0.6):
        for label, kw in API_EXT:
            kw = dict(kw, **({"Omega_A": om} if "a_A" in kw else {}))
            cases[f"Omega = {om}: {label}"] = (om, 2 * math.pi * periods / om, kw, 1)
    return cases


def api_table(trees, rounds, periods=40000, clock=time.thread_time):
    """Seconds per ``simulate`` call (per event for the long runs) of each tree.

    ``trees`` maps a name to a package (its ``simulate``); the trees alternate round
    by round.  Returns {(tree, case): list over rounds} and the events of each case
    (the same in every tree, checked).
    """
    cases = api_cases(periods)
    events = {}
    for tree, pkg in trees.items():  # warm-up (kernels compiled or loaded), event counts
        for case, (om, t_end, kw, _n) in cases.items():
            ev = pkg.simulate(A, om, ETA, t_end, **kw).n_events
            if events.setdefault(case, ev) != ev:
                raise RuntimeError(f"{case}: {ev} events in {tree}, {events[case]} before")
    times = {(tree, case): [] for tree in trees for case in cases}
    names = list(trees)
    for r in range(rounds):
        for tree in (names if r % 2 == 0 else names[::-1]):
            sim = trees[tree].simulate
            for case, (om, t_end, kw, n) in cases.items():
                t = clock()
                for _ in range(n):
                    sim(A, om, ETA, t_end, **kw)
                dt = (clock() - t) / n
                times[tree, case].append(dt / events[case] if n == 1 else dt)
    return times, events


def api_lines(times, events, trees, rounds, rev):
    """The report's per-call tables (medians over the rounds; ratios of medians).

    ``trees`` lists the trees' names, ``rev`` (the baseline) first and today last.
    """
    med = {k: statistics.median(v) for k, v in times.items()}

    def cell(tree, case, scale):
        v = times[tree, case]
        return f"{med[tree, case] * scale:.0f} ({min(v) * scale:.0f}-{max(v) * scale:.0f})"

    others = trees[1:]
    lines = [
        f"## What a user gets: `simulate` per call, today against `{rev}` in one process",
        "",
        f"a = 10, eta = 1/3; events stored and returned as `simulate` returns them; thread "
        f"CPU time; the trees alternate round by round ({rounds} rounds); median over the "
        f"rounds (in brackets: the rounds' range). Short calls are timed in batches (per "
        f"call: the batch's time / its calls).",
        "",
        f"| `simulate` at Omega = 0.6 | {rev} | "
        + " | ".join(f"{t} | {t}/{rev}" for t in others) + " |",
        "|---|---|" + "---|---|" * len(others),
    ]
    for name, _, _, n in API_CALLS:
        unit, scale = ("us per call", 1e6) if n > 1 else ("ns per event", 1e9)
        lines.append(f"| {name}, {unit} | {cell(rev, name, scale)} | " + " | ".join(
            f"{cell(t, name, scale)} | **{med[t, name] / med[rev, name]:.2f}**"
            for t in others) + " |")
    lines += [
        "",
        "The extended model per event, 40000 forcing periods with the events stored; "
        "ratio = its ns per event / the paper model's, same tree, same run:",
        "",
        "| Omega | model | events | " + " | ".join(f"{t} ns/event | ratio" for t in trees)
        + " |",
        "|---|---|---|" + "---|---|" * len(trees),
    ]
    for om in (0.09, 0.6):
        base = f"Omega = {om}: paper"
        for label, _ in API_EXT:
            case = f"Omega = {om}: {label}"
            lines.append(f"| {om} | {label} | {events[case]} | " + " | ".join(
                f"{med[t, case] * 1e9:.0f} | {med[t, case] / med[t, base]:.2f}"
                for t in trees) + " |")
    return lines


def kernel_call_new(om, periods, tangent, eng=eng):
    p = periods if tangent else 0
    final = np.zeros(eng.N_FINAL)
    out = eng.Outputs(np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((p, 2)), np.zeros(0),
                      np.zeros((0, 3)), np.zeros((p, 2, 2)), np.zeros((0, 3)), final)
    win = eng.Window(periods, 0.0, 0, 0.0, 0.0)

    def once():
        eng.run_point(A, om, ETA, 0.0, 0.0, 0.0, 0.0, win, 1e-13, 10**9, 0, out)
    return once, final


def kernel_call_old(old, om, periods, tangent):
    if hasattr(old, "Window"):  # a revision with the current kernel signature
        return kernel_call_new(om, periods, tangent, old)
    p = periods if tangent else 0
    final = np.zeros(old.N_FINAL)
    e0, e1, t0 = np.zeros((0, 4)), np.zeros((0, 3)), np.zeros(0)
    st, jac, cnt = np.zeros((p, 2)), np.zeros((p, 2, 2)), np.zeros((0, 3))

    def once():
        old.run_point(A, om, ETA, 0.0, 0.0, 0.0, 0.0, periods, 0.0, 0, 0.0, 1e-13, 10**9, e0,
                      e1, 0.0, st, t0, e1, final, jac, cnt)
    return once, final


def median_times(calls, repeats):
    """Interleaved repeats of every call; (median, minimum) thread CPU time of each.

    The minimum is the least disturbed repeat (this machine is a VM whose host
    adds noise of 10-20 % to whole runs): ratios of minima are quoted beside
    the ratios of medians.
    """
    times = interleaved_times(calls, repeats)  # after a JIT warm-up / cache load of each
    return ({k: statistics.median(v) for k, v in times.items()},
            {k: min(v) for k, v in times.items()})


#: One tree's kernels timed in a process of their own (``--alternate``): the tree's
#: ``src`` is first on ``PYTHONPATH``; prints ``RESULT <json>`` (ns per event).
CHILD = r"""
import json, math, sys, time
import numba
import numpy as np
numba.set_num_threads(1)
try:
    from stickslip.kernels import engine as eng
except ImportError:  # the flat layout of older revisions
    from stickslip import _engine as eng
A, ETA = 10.0, 1 / 3
periods, repeats = int(sys.argv[1]), int(sys.argv[2])
res = {}
for om in (0.09, 0.6):
    for tangent in (False, True):
        p = periods if tangent else 0
        final = np.zeros(eng.N_FINAL)
        if hasattr(eng, "Window"):
            out = eng.Outputs(np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((p, 2)), np.zeros(0),
                              np.zeros((0, 3)), np.zeros((p, 2, 2)), np.zeros((0, 3)), final)
            win = eng.Window(periods, 0.0, 0, 0.0, 0.0)
            def once():
                eng.run_point(A, om, ETA, 0.0, 0.0, 0.0, 0.0, win, 1e-13, 10**9, 0, out)
        else:  # version 0.1's signature
            e0, e1, t0 = np.zeros((0, 4)), np.zeros((0, 3)), np.zeros(0)
            st, jac, cnt = np.zeros((p, 2)), np.zeros((p, 2, 2)), np.zeros((0, 3))
            def once():
                eng.run_point(A, om, ETA, 0.0, 0.0, 0.0, 0.0, periods, 0.0, 0, 0.0, 1e-13,
                              10**9, e0, e1, 0.0, st, t0, e1, final, jac, cnt)
        once()
        ts = []
        for _ in range(repeats):
            t = time.thread_time()
            once()
            ts.append(time.thread_time() - t)
        n = int(final[eng.FINAL_EVENTS])
        res[f"{om} {tangent}"] = [min(ts) / n * 1e9, [float(final[eng.FINAL_X]),
                                                      float(final[eng.FINAL_V])]]
print("RESULT " + json.dumps(res))
"""


def alternate(rev, rounds, periods, repeats):
    """Kernel ns/event of ``rev`` and of this tree, each in fresh processes, alternating.

    Returns {(tree, omega, tangent): median over the rounds of each process's
    fastest run} and whether the final states agree bit for bit.
    """
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src/stickslip"],
                          capture_output=True, check=True).stdout
    tmp = Path(tempfile.mkdtemp(prefix="stickslip_alt_"))
    with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
        tar.extractall(tmp, filter="data")
    trees = {"before": tmp / "src", "after": ROOT / "src"}
    caches = {name: tempfile.mkdtemp(prefix=f"bench_solver_{name}_") for name in trees}
    got = {name: [] for name in trees}
    for r in range(rounds + 1):  # round 0 compiles into each tree's own cache, untimed
        for name in (list(trees) if r % 2 == 0 else list(trees)[::-1]):
            env = {k: v for k, v in os.environ.items() if k != "STICKSLIP_NUMBA_CACHE_BASE"}
            env.update(PYTHONPATH=str(trees[name]), NUMBA_CACHE_DIR=caches[name])
            out = subprocess.run([sys.executable, "-c", CHILD, str(periods), str(repeats)],
                                 env=env, capture_output=True, text=True, check=True,
                                 cwd=tempfile.gettempdir()).stdout
            res = json.loads([ln for ln in out.splitlines()
                              if ln.startswith("RESULT ")][-1].split(" ", 1)[1])
            if r:
                got[name].append(res)
    med = {(name, *key.split()): statistics.median(x[key][0] for x in got[name])
           for name in trees for key in got[name][0]}
    same = all(got["before"][0][k][1] == got["after"][0][k][1] for k in got["after"][0])
    return med, same


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    add_report_option(p)
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--periods", type=int, default=2000)
    p.add_argument("--baseline", default="f7f7e63",
                   help="git revision timed as 'before' (default: version 0.1's kernels)")
    p.add_argument("--alternate", type=int, default=0, metavar="ROUNDS",
                   help="also time both trees in separate processes, alternating, ROUNDS "
                        "rounds (the unbiased comparison; see the module docs)")
    p.add_argument("--api", type=int, default=0, metavar="ROUNDS",
                   help="also time simulate per call against --api-baseline, ROUNDS "
                        "alternating rounds in this process (see the module docs)")
    p.add_argument("--api-baseline", default="6dbed95",
                   help="git revision of the per-call comparison (default: 6dbed95)")
    p.add_argument("--api-also", nargs="*", default=[], metavar="REV",
                   help="more revisions timed beside them (e.g. the one before a change)")
    p.add_argument("--api-only", action="store_true",
                   help="only the per-call tables (with --api)")
    args = p.parse_args(argv)
    numba.set_num_threads(1)
    if args.api_only:
        emit_report(["# Solver benchmark: simulate per call"] + _api_report(args),
                    args.report)
        return
    old_pkg = load_baseline(args.baseline)
    old_eng = None
    for name in ("stickslip_before.kernels.engine", "stickslip_before._engine"):
        try:  # the layered layout, else the flat one of older revisions
            old_eng = importlib.import_module(name) if old_pkg else None
            break
        except ImportError:
            pass
    T = 2 * math.pi
    calls, finals = {}, {}
    for om in (0.09, 0.6):
        for tangent in (False, True):
            calls["new", om, tangent], finals["new", om, tangent] = kernel_call_new(
                om, args.periods, tangent)
            if old_eng is not None:
                calls["old", om, tangent], finals["old", om, tangent] = kernel_call_old(
                    old_eng, om, args.periods, tangent)
        t_end = args.periods * T / om
        calls["api", om, False] = lambda t_end=t_end, om=om: simulate(A, om, ETA, t_end)
        if old_pkg is not None:
            calls["api_old", om, False] = (
                lambda t_end=t_end, om=om: old_pkg.simulate(A, om, ETA, t_end))
    load = os.getloadavg()[0]
    med, fastest = median_times(calls, args.repeats)
    t_vrel = time_vrel(args.repeats)
    rows = []
    for om in (0.09, 0.6):
        f = finals["new", om, False]
        n_ev = int(f[eng.FINAL_EVENTS])
        evals = f[eng.FINAL_EVALS] / n_ev
        row = {"om": om, "events": n_ev, "evals": evals}
        for who in ("old", "new"):
            for tangent in (False, True):
                if (who, om, tangent) in med:
                    row[who, tangent] = med[who, om, tangent] / n_ev * 1e9
        row["api"] = med["api", om, False] / n_ev * 1e9
        row["api_min_ratio"] = fastest["api", om, False] / fastest["new", om, False]
        row["tangent_min_ratio"] = fastest["new", om, True] / fastest["new", om, False]
        if ("api_old", om, False) in med:
            row["api_old"] = med["api_old", om, False] / n_ev * 1e9
            fo = finals["old", om, False]
            row["evals_old"] = fo[old_eng.FINAL_EVALS] / int(fo[old_eng.FINAL_EVENTS])
            row["dx"] = max(abs(fo[old_eng.FINAL_X] - f[eng.FINAL_X]),
                            abs(fo[old_eng.FINAL_V] - f[eng.FINAL_V]))
        rows.append(row)

    def cell(r, key, fmt="{:.0f}"):
        return fmt.format(r[key]) if key in r else "-"

    lines = [
        "# Solver benchmark (paper's workloads)",
        "",
        f"Machine: {platform.machine()}, {platform.processor() or 'unknown CPU'}, "
        f"{os.cpu_count()} cores shared with other jobs (load average {load:.1f} at the "
        f"start); Python {platform.python_version()}, numba {numba.__version__}, stickslip "
        f"{stickslip.__version__}. One thread; thread CPU time, median of {args.repeats} "
        f"interleaved repeats after JIT warm-up; {args.periods} forcing periods from "
        f"x0 = v0 = 0 at a = 10, eta = 1/3. *Before* = git revision `{args.baseline}` "
        "(version 0.1's kernels), timed in the same process.",
        "",
        "| Omega | events | kernel ns/event before | after | after/before "
        "| v_rel evals/event before | after | with tangent ns/event before | after "
        "| tangent/final (after) | simulate() ns/event before | after "
        "| simulate()/kernel (after) | final state max diff |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        ratio = (f"{r['new', False] / r['old', False]:.2f}" if ("old", False) in r else "-")
        lines.append(
            f"| {r['om']} | {r['events']} | {cell(r, ('old', False))} | "
            f"**{cell(r, ('new', False))}** | {ratio} | {cell(r, 'evals_old', '{:.1f}')} | "
            f"{r['evals']:.1f} | {cell(r, ('old', True))} | {cell(r, ('new', True))} | "
            f"{r['new', True] / r['new', False]:.2f} ({r['tangent_min_ratio']:.2f}) | "
            f"{cell(r, 'api_old')} | "
            f"{r['api']:.0f} | {r['api'] / r['new', False]:.2f} ({r['api_min_ratio']:.2f}) | "
            f"{cell(r, 'dx', '{:.1e}')} |")
    lines += [
        "",
        f"One evaluation of v_rel with its first three derivatives (the search's unit of "
        f"work, after): **{t_vrel * 1e9:.1f} ns** (same run).",
        "",
        "Targets (issue 12): kernel <= 250 ns per event (aim 200) on a quiet core; with "
        "tangent <= 1.3x that; simulate() <= 1.15x the kernel's time per event. Other "
        "jobs on the cores (load average above) inflate the absolute times; the ratios "
        "in one run are the robust figures.  Ratios in parentheses: of the minima over "
        "the repeats (the least disturbed runs).",
        "",
        f"Command: `python benchmarks/bench_solver.py --repeats {args.repeats} "
        f"--periods {args.periods} --baseline {args.baseline}"
        + (f" --alternate {args.alternate}`" if args.alternate else "`"),
    ]
    if args.alternate:
        alt, same = alternate(args.baseline, args.alternate, args.periods, args.repeats)
        lines += [
            "",
            f"Separate processes (`--alternate {args.alternate}`): each tree in a fresh "
            f"process of its own, alternating, {args.alternate} rounds; kernel ns/event, the "
            f"median over the rounds of each process's fastest of {args.repeats} runs. Final "
            f"states {'identical' if same else 'DIFFERENT'} bit for bit.",
            "",
            "| Omega | tangent | before | after | after/before |",
            "|---|---|---|---|---|",
        ]
        for om in ("0.09", "0.6"):
            for tangent in ("False", "True"):
                b, a = alt["before", om, tangent], alt["after", om, tangent]
                lines.append(f"| {om} | {'yes' if tangent == 'True' else 'no'} | {b:.0f} | "
                             f"{a:.0f} | **{a / b:.3f}** |")
        lines.append("")
    if args.api:
        lines += _api_report(args)
    if NOTES.exists():
        lines.append(NOTES.read_text().rstrip())
    emit_report(lines, args.report)


def _api_report(args):
    """The per-call tables (``--api``) and the command that made them."""
    old = load_revision(args.api_baseline, "stickslip_api_before")
    if old is None:
        return [f"(revision {args.api_baseline} not found: no per-call table)"]
    trees = {args.api_baseline: old}
    for rev in args.api_also:
        trees[rev] = load_revision(rev, f"stickslip_api_{rev}")
    trees["today"] = stickslip
    load = os.getloadavg()[0]
    times, events = api_table(trees, args.api)
    command = (f"python benchmarks/bench_solver.py --api {args.api} --api-baseline "
               f"{args.api_baseline}"
               + (f" --api-also {' '.join(args.api_also)}" if args.api_also else "")
               + (" --api-only" if args.api_only else ""))
    return ["", *api_lines(times, events, list(trees), args.api, args.api_baseline), "",
            f"Load average {load:.1f} at the start of the per-call rounds ({os.cpu_count()} "
            f"shared cores). Command: `{command}`"]


if __name__ == "__main__":
    main()
