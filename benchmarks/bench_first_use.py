"""First use of the README's quick start with an empty numba cache (issue 27, item 1).

Not a test.  For the current tree and for a baseline revision, alternating, each
in a fresh subprocess:

* **cold**: ``NUMBA_CACHE_DIR`` set to a new, empty temporary directory
  (``STICKSLIP_NUMBA_CACHE_BASE`` unset, so :mod:`stickslip.kernels.cache` keys its
  ``kernels-<hash>`` directory under it and nothing is shared with any other run);
* **warm**: the same script again on the cache the cold run just filled.

The script is the quick start's first two calls,
``simulate(10.0, 0.6, 1/3, t_end=1000.0)`` and ``classify(10.0, 0.118, 1/3)``;
each child reports its import time, the wall time of each call, numba's compile
time (``numba:compile`` events of the package's kernels, outermost only) and the
compile notice it printed.  Medians over ``--repeats`` rounds.

``--profile`` adds one cold run per tree with a listener on numba's
``numba:compile`` events: for every compiled specialisation its inclusive time and
its own time (minus the callees compiled inside it), so the table says where the
compile time goes.

The baseline is extracted with ``git archive <rev> src/stickslip`` into a
temporary directory and put first on the child's ``PYTHONPATH`` (the flat layout
of 707b9b1 and the layered one import the same way: ``from stickslip import
classify, simulate``); this tree is copied there at the start (an edit of any
kernel module during the run would change the cache key under a warm run).
Seconds are wall time, with the CPU time of the process beside them: on a
shared 2-core VM the wall times of alternating runs differ by 2x with the
load, the CPU times by ~10 %.

Usage::

    python benchmarks/bench_first_use.py --repeats 3 --profile \
        --report benchmarks/REPORT-first-use.md
"""

from __future__ import annotations

import argparse
import io
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder

ROOT = Path(__file__).resolve().parents[1]

#: The child: the quick start's first simulate and classify, timed.
CHILD = r"""
import json, os, sys, time
t_start = time.perf_counter()
PROFILE = os.environ.get("BENCH_FIRST_USE_PROFILE") == "1"
compile_s = [0.0, 0.0]  # CPU and wall seconds in numba's compiler (the package's kernels)
records = []
if True:  # (a block: the listener's names stay out of the timed script's way)
    # a listener on numba's compile events (cache misses only), registered before
    # any kernel module loads: explicit signatures would compile at import
    from numba.core import event

    stack = []  # indices into records of the compiles in progress

    class L(event.Listener):
        def on_start(self, ev):
            f = getattr(ev.data.get("dispatcher"), "py_func", None)
            mod = getattr(f, "__module__", None) or ""
            ours = mod.startswith("stickslip")
            records.append({"module": mod.rsplit(".", 1)[-1] if ours else mod,
                            "name": getattr(f, "__qualname__", "?"),
                            "args": str(ev.data.get("args")), "ours": ours,
                            "parent": stack[-1] if stack else -1, "depth": len(stack),
                            "t0": time.process_time(), "w0": time.perf_counter(),
                            "inner": 0.0, "llvm": 0.0})
            stack.append(len(records) - 1)

        def on_end(self, ev):
            rec = records[stack.pop()]
            dt = time.process_time() - rec.pop("t0")
            wall = time.perf_counter() - rec.pop("w0")
            rec["incl"] = dt
            rec["own"] = dt - rec.pop("inner")
            if stack:
                records[stack[-1]]["inner"] += dt
            if rec["ours"] and not any(records[k]["ours"] for k in stack):
                compile_s[0] += dt
                compile_s[1] += wall

    class LLVM(event.Listener):
        # LLVM's lock is taken around every call into LLVM: its time, per compile
        depth = 0

        def on_start(self, ev):
            if self.depth == 0:
                self.t0 = time.process_time()
            self.depth += 1

        def on_end(self, ev):
            self.depth -= 1
            if self.depth == 0 and stack:
                records[stack[-1]]["llvm"] += time.process_time() - self.t0

    event.register("numba:compile", L())
    if PROFILE:
        event.register("numba:llvm_lock", LLVM())
t_numba = time.perf_counter()
from stickslip import classify, simulate
t_import, c_import = time.perf_counter(), time.process_time()
tr = simulate(10.0, 0.6, 1/3, t_end=1000.0)
t_sim, c_sim = time.perf_counter(), time.process_time()
c = classify(10.0, 0.118, 1/3)
t_cls, c_cls = time.perf_counter(), time.process_time()
if not PROFILE:
    records = []
print("BENCH-RESULT " + json.dumps({
    "numba_import": t_numba - t_start, "import": t_import - t_numba,
    "simulate": t_sim - t_import, "classify": t_cls - t_sim,
    "calls": t_cls - t_import, "compile_cpu": compile_s[0], "compile": compile_s[1],
    "simulate_cpu": c_sim - c_import, "classify_cpu": c_cls - c_sim,
    "calls_cpu": c_cls - c_import,
    "check": [len(tr.events), float(tr.events["x"][-1]), c.response, c.period,
              float(c.lyapunov), c.settled_by, c.periods_simulated],
    "records": records}))
"""


def extract(rev: str) -> Path:
    """``src/stickslip`` of git revision ``rev`` in a temporary directory; its ``src``."""
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src/stickslip"],
                          capture_output=True, check=True).stdout
    tmp = Path(tempfile.mkdtemp(prefix="first_use_base_"))
    with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
        tar.extractall(tmp, filter="data")
    return tmp / "src"


def run_child(src: Path, cache: str, profile: bool = False) -> dict:
    """One fresh process of the quick start with ``src`` first on the path."""
    env = dict(os.environ)
    env.pop("STICKSLIP_NUMBA_CACHE_BASE", None)
    env["NUMBA_CACHE_DIR"] = cache
    env["PYTHONPATH"] = str(src)
    env["BENCH_FIRST_USE_PROFILE"] = "1" if profile else "0"
    t0 = time.perf_counter()
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True,
                       text=True, cwd=tempfile.gettempdir())
    wall = time.perf_counter() - t0
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode:
        raise RuntimeError(f"child failed ({src}):\n{p.stderr[-3000:]}")
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("BENCH-RESULT ")][-1]
    res = json.loads(line.split(" ", 1)[1])
    res["wall"] = wall
    res["cpu"] = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    res["notice"] = [ln for ln in p.stderr.splitlines() if "compiling kernels" in ln]
    return res


def profile_table(records: list, top: int = 30) -> list[str]:
    """Markdown rows: per function, its specialisations, own and inclusive compile time.

    CPU seconds of the compiling process.  *Own* is a compile's time minus that of
    the compiles nested in it (the callees it typed); *LLVM* is the part of it spent
    in LLVM (numba's ``numba:llvm_lock`` events: optimising and emitting the
    function's module, its callees' code linked in).
    numba's own jitted helpers (``np.sort``'s quicksort, ...) are listed by name.
    """
    by = {}
    for r in records:
        k = (r["module"], r["name"]) if r["ours"] else ("numba", r["name"])
        e = by.setdefault(k, {"n": 0, "own": 0.0, "incl": 0.0, "top": 0.0, "llvm": 0.0})
        e["n"] += 1
        e["own"] += r["own"]
        e["incl"] += r["incl"]
        e["llvm"] += r["llvm"]
        if r["depth"] == 0:
            e["top"] += r["incl"]
    total = sum(e["own"] for e in by.values())
    rows = sorted(by.items(), key=lambda kv: -kv[1]["own"])
    lines = ["| kernel | specialisations | own s | of which LLVM s | share | "
             "inclusive s (as outermost) |", "|---|---|---|---|---|---|"]
    for (mod, name), e in rows[:top]:
        outer = f" ({e['top']:.2f})" if e["top"] else ""
        lines.append(f"| `{mod}.{name}` | {e['n']} | {e['own']:.2f} | {e['llvm']:.2f} | "
                     f"{100 * e['own'] / total:.0f} % | {e['incl']:.2f}{outer} |")
    rest = rows[top:]
    if rest:
        lines.append(f"| {len(rest)} others | {sum(e['n'] for _, e in rest)} | "
                     f"{sum(e['own'] for _, e in rest):.2f} | "
                     f"{sum(e['llvm'] for _, e in rest):.2f} | "
                     f"{100 * sum(e['own'] for _, e in rest) / total:.0f} % | |")
    lines.append(f"| **all** | {sum(e['n'] for e in by.values())} | **{total:.2f}** | "
                 f"{sum(e['llvm'] for e in by.values()):.2f} | 100 % | |")
    return lines


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--baseline", default="707b9b1", help="git revision timed as 'before'")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--profile", action="store_true",
                   help="also one profiled cold run per tree (compile time per kernel)")
    add_report_option(p)
    p.add_argument("--json", default=None, help="write the raw results to this file")
    args = p.parse_args(argv)
    # this tree as it is now, copied: others editing a kernel module meanwhile would
    # change its cache key between a cold run and its warm run
    after = Path(tempfile.mkdtemp(prefix="first_use_after_")) / "src"
    shutil.copytree(ROOT / "src" / "stickslip", after / "stickslip",
                    ignore=shutil.ignore_patterns("__pycache__"))
    trees = {"before": extract(args.baseline), "after": after}
    runs = {(t, m): [] for t in trees for m in ("cold", "warm")}
    load0 = os.getloadavg()[0]
    for i in range(args.repeats):
        order = list(trees) if i % 2 == 0 else list(trees)[::-1]
        for name in order:
            cache = tempfile.mkdtemp(prefix="first_use_cache_")
            try:
                for mode in ("cold", "warm"):
                    r = run_child(trees[name], cache)
                    runs[name, mode].append(r)
                    print(f"round {i + 1} {name:6s} {mode}: calls {r['calls']:.1f} s "
                          f"(simulate {r['simulate']:.1f}, classify {r['classify']:.1f}), "
                          f"compile {r['compile']:.1f} s ({r['compile_cpu']:.1f} CPU), "
                          f"process {r['wall']:.1f} s ({r['cpu']:.1f} CPU); "
                          f"{r['notice']}", flush=True)
            finally:
                shutil.rmtree(cache, ignore_errors=True)
    profiles = {}
    if args.profile:
        for name in trees:
            cache = tempfile.mkdtemp(prefix="first_use_cache_")
            try:
                profiles[name] = run_child(trees[name], cache, profile=True)
            finally:
                shutil.rmtree(cache, ignore_errors=True)
    load1 = os.getloadavg()[0]

    def med(name, mode, key):
        return statistics.median(r[key] for r in runs[name, mode])

    lines = [
        "| tree | cache | first simulate s | first classify s | **both calls s** | "
        "both calls, CPU s | numba compile s (CPU) | whole process s (CPU) |",
        "|---|---|---|---|---|---|---|---|"]
    for name in trees:
        for mode in ("cold", "warm"):
            lines.append(
                f"| {name} | {mode} | {med(name, mode, 'simulate'):.2f} | "
                f"{med(name, mode, 'classify'):.2f} | **{med(name, mode, 'calls'):.2f}** | "
                f"{med(name, mode, 'calls_cpu'):.2f} | {med(name, mode, 'compile'):.2f} "
                f"({med(name, mode, 'compile_cpu'):.2f}) | {med(name, mode, 'wall'):.2f} "
                f"({med(name, mode, 'cpu'):.2f}) |")

    def ratio(key, mode="cold"):
        return med("after", mode, key) / med("before", mode, key)

    checks = {name: runs[name, "cold"][0]["check"] for name in trees}
    head = [
        f"Machine: {platform.machine()}, {os.cpu_count()} cores shared with other work "
        f"(load average {load0:.1f} at the start, {load1:.1f} at the end); Python "
        f"{platform.python_version()}. Medians of {args.repeats} alternating rounds, each a "
        f"fresh process; *before* = git revision `{args.baseline}`, *after* = this tree. "
        "Wall seconds, CPU seconds of the process beside them.",
        "",
        *lines,
        "",
        f"Empty cache, after/before: **{ratio('calls'):.2f}** for the two calls "
        f"({ratio('calls_cpu'):.2f} in CPU time), {ratio('wall'):.2f} for the whole process "
        f"({ratio('cpu'):.2f}). Warm cache: {ratio('calls', 'warm'):.2f} for the two calls, "
        f"{ratio('wall', 'warm'):.2f} for the process.",
        "",
        f"Results (events, last x, response, period, lyapunov, settled by, periods): "
        f"before `{checks['before']}`, after `{checks['after']}`.",
        "",
        "Compile notices printed (cold, after): "
        f"`{runs['after', 'cold'][-1]['notice']}`; warm: "
        f"`{runs['after', 'warm'][-1]['notice']}`.",
    ]
    for name, prof in profiles.items():
        head += ["", f"### Where the compile time goes: {name} (one cold run, "
                 f"{prof['compile_cpu']:.1f} CPU s in numba's compiler, "
                 f"{prof['compile']:.1f} s wall)", "",
                 *profile_table(prof["records"])]
    emit_report(head, args.report)
    if args.json:
        Path(args.json).write_text(json.dumps(
            {"runs": {f"{k[0]}-{k[1]}": v for k, v in runs.items()},
             "profiles": profiles}, indent=1))


if __name__ == "__main__":
    main()
