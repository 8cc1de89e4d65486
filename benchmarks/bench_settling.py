"""Adaptive settling against the fixed 500 + 100 periods, on the default map_comparison grid.

Runs main's classification (loaded from ``git show main:...`` into this process,
so both use the same compiled kernels) and the adaptive one on the same
points, interleaved, and prints unsettled counts per eta and the medians of
the wall times.  ``--stride 4`` (default) takes every 4th a and Omega of the
160 x 160 grid; ``--stride 1`` is the full grid.

    PYTHONPATH=src python benchmarks/bench_settling.py [--stride 4] [--repeats 3]
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import time

import numpy as np



def _compare(name, other_name, other, ds):
    """Print where two runs, both settled, disagree; return the both-settled mask."""
    both = (other["converged"].values == 1) & (ds["converged"].values == 1)
    labels = int((other["response"].values[both] != ds["response"].values[both]).sum())
    periods = int((other["period"].values[both] != ds["period"].values[both]).sum())
    print(f"{name} vs {other_name}, where both settled: labels differ at {labels} of "
          f"{int(both.sum())} points, periods at {periods}")
    return both

def load_main_classification():
    src = subprocess.run(["git", "show", "main:src/stickslip/analysis/classification.py"],
                         check=True, capture_output=True, text=True).stdout
    spec = importlib.util.spec_from_loader("stickslip._classification_main", loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "stickslip"
    sys.modules[spec.name] = mod
    exec(compile(src, "main:classification.py", "exec"), mod.__dict__)
    return mod


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stride", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--show", type=int, default=0, help="list up to this many label changes")
    ap.add_argument("--skip-new", action="store_true",
                    help="run only old and the new minimum-transient variant")
    ap.add_argument("--n-transient", type=int, default=500)
    ap.add_argument("--n-record", type=int, default=100)
    ap.add_argument("--new-min-transient", type=int, default=100,
                    help="also run the adaptive settling with this minimum transient "
                         "(0: skip)")
    args = ap.parse_args()
    from stickslip.analysis import classification as new

    old = load_main_classification()
    a = np.geomspace(0.1, 100.0, 160)[::args.stride]
    om = np.geomspace(0.05, 10.0, 160)[::args.stride]
    etas = np.array([1 / 3, 2 / 3, 1.0])
    E, AA, OM = np.meshgrid(etas, a, om, indexing="ij")
    kw = dict(n_transient=args.n_transient, n_record=args.n_record, threads=args.threads)
    # warm both (compiles or loads the cache)
    old.classify_batch([10.0], [0.6], 1 / 3, n_transient=2, n_record=16, threads=1)
    new.classify_batch([10.0], [0.6], 1 / 3, n_transient=2, n_record=16, threads=1)
    runs = [("old", old, kw)] + ([] if args.skip_new else [("new", new, kw)])
    if args.new_min_transient:
        runs.append((f"new_min{args.new_min_transient}", new,
                     {**kw, "n_transient": args.new_min_transient}))
    times = {name: [] for name, _, _ in runs}
    cpu = {name: [] for name, _, _ in runs}
    res = {}
    for _ in range(args.repeats):
        for name, mod, k in runs:
            t, c = time.perf_counter(), time.process_time()
            res[name] = mod.classify_batch(AA.ravel(), OM.ravel(), E.ravel(), **k)
            times[name].append(time.perf_counter() - t)
            cpu[name].append(time.process_time() - c)
    n_eta = a.size * om.size
    print(f"grid: {a.size} x {om.size} per eta (stride {args.stride}), "
          f"n_transient={args.n_transient}, n_record={args.n_record}, threads={args.threads}, "
          f"{args.repeats} repeats interleaved")
    for name in times:
        ds = res[name]
        uns = (ds["converged"].values.reshape(3, -1) == 0).sum(axis=1)
        print(f"{name}: median wall {np.median(times[name]):.2f} s (all: "
              f"{', '.join(f'{t:.2f}' for t in times[name])}), median CPU "
              f"{np.median(cpu[name]):.2f} s (all: "
              f"{', '.join(f'{t:.2f}' for t in cpu[name])}); unsettled per eta "
              f"{list(map(int, uns))} of {n_eta} = "
              f"{', '.join(f'{100 * u / n_eta:.2f} %' for u in uns)}")
    for name in [n for n in times if n != "old"]:
        ds = res[name]
        sb = ds["settled_by"].values.reshape(3, -1)
        for i, e in enumerate(etas):
            counts = {new.SETTLED_BY[k]: int(v)
                      for k, v in enumerate(np.bincount(sb[i], minlength=6))}
            print(f"{name}, eta={e:.4g}: {counts}; mean periods simulated "
                  f"{ds['periods_simulated'].values.reshape(3, -1)[i].mean():.1f}")
        o = res["old"]
        both = _compare(name, "old", o, ds)
        differ = np.flatnonzero(both & (o["response"].values != ds["response"].values))
        for j in differ[:args.show]:
            print(f"  a={float(ds['a'][j]):.6g} Omega={float(ds['Omega'][j]):.6g} "
                  f"eta={float(ds['eta'][j]):.4g}: old {new.RESPONSES[int(o['response'][j])]} "
                  f"p{int(o['period'][j])}, {name} {new.RESPONSES[int(ds['response'][j])]} "
                  f"p{int(ds['period'][j])} ({new.SETTLED_BY[int(ds['settled_by'][j])]}, "
                  f"{int(ds['periods_simulated'][j])} periods)")
        if name != "new" and "new" in res:
            _compare(name, "new", res["new"], ds)
        wall = np.median(times[name]) / np.median(times["old"])
        c = np.median(cpu[name]) / np.median(cpu["old"])
        per = ds["periods_simulated"].values.mean() / (args.n_transient + args.n_record)
        print(f"ratio {name}/old: median wall {wall:.2f}, median CPU {c:.2f}, periods "
              f"simulated {per:.3f}")


if __name__ == "__main__":
    main()
