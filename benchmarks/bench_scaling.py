"""How a job's cost scales (not a test; run on demand, writes benchmarks/REPORT-scaling.md).

* Time against points x periods: ``run_sweep`` over seeded random points of the
  paper's plane (a in [2, 10], Omega in [0.1, 1.5], eta = 1/3), one thread,
  final state only; the cost per point-period should not depend on either.
* Peak memory of a job, in a fresh process each (``ru_maxrss``): a ``simulate``
  run of 10**3 and 10**5 forcing periods (final state only), and a sweep chunk
  with 100 and 10**4 transient periods (strobe + tangent output of 20 recorded
  periods): what is stored is sized by what is asked, never by the horizon or
  the number of events.
* Parallel efficiency of the batch kernel on 2 threads: T1 / (2 T2), wall time,
  with numba's default static schedule and with ``parallel_chunksize(1)``
  (the one ``run_sweep`` uses).
* Parallel efficiency of whole chunk jobs (``compute_chunk``) on 2 threads,
  against the ceiling of the machine: two one-thread processes at once.

Medians over repeats; the machine is shared, so the load average is recorded.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

from report_output import add_report_option, emit_report  # benchmarks/, this script's folder
from run_timing import repeat_times  # benchmarks/, this script's folder

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

_MEMORY_JOB = r"""
import json, math, resource, sys
import numpy as np
from stickslip import simulate
from stickslip.solve.sweep import run_sweep
kind, size = sys.argv[1], int(sys.argv[2])
# warm: load the kernels first, so the import is not what is measured
simulate(10.0, 0.6, 1/3, 10.0, outputs=())
run_sweep([10.0], [0.6], [1/3], n_transient=1, n_record=1, outputs=("strobe",))
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
if kind == "simulate":
    tr = simulate(10.0, 0.6, 1/3, size * 2 * math.pi / 0.6, outputs=())
    n_ev = tr.n_events
else:
    rng = np.random.default_rng(0)
    a = rng.uniform(2, 10, 16); om = rng.uniform(0.1, 1.5, 16)
    r = run_sweep(a, om, 1/3, n_transient=size, n_record=20, outputs=("strobe", "tangent"),
                  threads=1)
    n_ev = int(r["final"][:, 5].sum())
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"base_kb": base, "peak_kb": peak, "events": n_ev}))
"""


_CHUNK_JOB = r"""
import json, sys, time
import yaml
from stickslip.workflow import pipeline
cfg_path, scene, index, threads = sys.argv[1:5]
cfg = yaml.safe_load(open(cfg_path))
quiet = lambda *a: None
pipeline.compute_chunk(cfg, scene, int(index), threads=int(threads), progress=quiet)  # warm
print("ready", flush=True)
sys.stdin.readline()  # start together with the other job
t, c = time.perf_counter(), time.process_time()
pipeline.compute_chunk(cfg, scene, int(index), threads=int(threads), progress=quiet)
print(json.dumps({"wall": time.perf_counter() - t, "cpu": time.process_time() - c}))
"""

# Chunks of whole workflow jobs: (config, scene, chunk index, what it computes).
# (the paper's config has 20000 points per chunk: chunk 2 holds what were chunks 4 and 5
# of 10000, the one at 60 % in the report before)
CHUNKS = (("config/config.yaml", "map_comparison", 1, "classifier (settled), 20000 points"),
          ("config/config.yaml", "map_comparison", 2, "classifier (settled), 20000 points"),
          ("config/config.yaml", "fig07", 0, "bifurcation + classifier, 1000 points"),
          (None, "poincare", 0, "sweep kind, Poincare samples only (kernel), 10000 points"))

_POINCARE_SCENE = {"kind": "sweep", "grid": {"a": {"log": [0.5, 50.0], "n": 100},
                                             "Omega": {"log": [0.08, 2.0], "n": 100},
                                             "eta": 0.3333333333333333},
                   "outputs": ["poincare"], "n_transient": 100, "n_record": 20}


def chunk_jobs(cfg_path, scene, index, threads, n_jobs, env):
    """Wall and CPU seconds of ``n_jobs`` processes running one chunk at the same time."""
    procs = [subprocess.Popen([sys.executable, "-c", _CHUNK_JOB, cfg_path, scene, str(index),
                               str(threads)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              text=True, env=env) for _ in range(n_jobs)]
    for p in procs:  # every process loaded and warmed up ...
        assert p.stdout.readline().strip() == "ready"
    for p in procs:  # ... then all start
        p.stdin.write("go\n")
        p.stdin.flush()
    outs = [json.loads(p.communicate()[0].strip().splitlines()[-1]) for p in procs]
    return max(o["wall"] for o in outs), sum(o["cpu"] for o in outs) / n_jobs


def points(n, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(2.0, 10.0, n), rng.uniform(0.1, 1.5, n), np.full(n, 1 / 3)


def wall(f, repeats):
    f()
    return statistics.median(repeat_times(f, repeats))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    add_report_option(p)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args(argv)
    import numba

    from stickslip.solve.sweep import run_sweep

    load0 = os.getloadavg()[0]
    lines = ["# Scaling of a job: time, memory, threads", ""]
    lines += [f"Machine: {platform.machine()}, {os.cpu_count()} cores shared with other "
              f"jobs (load average {load0:.1f} at the start); numba {numba.__version__}, "
              f"threading layer default; medians of {args.repeats} repeats.", ""]

    # -- time against points x periods (one thread) -------------------------------
    lines += ["## Time against points x periods (one thread, final state only)", "",
              "| points | periods | time (s) | events | us per point-period | "
              "ns per event |", "|---|---|---|---|---|---|"]
    for n in (16, 64):
        a, om, eta = points(n)
        for periods in (100, 400):
            res = {}

            def job(a=a, om=om, eta=eta, periods=periods, res=res):
                res["r"] = run_sweep(a, om, eta, n_transient=periods - 1, n_record=1,
                                     outputs=(), threads=1)
            t = wall(job, args.repeats)
            n_ev = int(res["r"]["final"][:, 5].sum())
            lines.append(f"| {n} | {periods} | {t:.3f} | {n_ev} | "
                         f"{t / (n * periods) * 1e6:.2f} | {t / n_ev * 1e9:.0f} |")
    lines += ["", "Linear cost means a constant cost per event (last column); the cost "
              "per point-period follows the events per period of the points drawn.", ""]

    # -- peak memory per job ------------------------------------------------------
    lines += ["## Peak memory of a job (fresh process each, ru_maxrss)", "",
              "| job | horizon | events | peak RSS (MB) | growth over the warm process (MB) |",
              "|---|---|---|---|---|"]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    for kind, sizes, label in (("simulate", (1000, 100000), "forcing periods"),
                               ("sweep", (100, 10000), "transient periods, 16 points")):
        for size in sizes:
            out = subprocess.run([sys.executable, "-c", _MEMORY_JOB, kind, str(size)],
                                 capture_output=True, text=True, env=env, check=True)
            m = json.loads(out.stdout.strip().splitlines()[-1])
            lines.append(f"| {kind} | {size} {label} | {m['events']} | "
                         f"{m['peak_kb'] / 1024:.1f} | "
                         f"{(m['peak_kb'] - m['base_kb']) / 1024:.1f} |")
    lines += ["", "The growth does not follow the horizon or the number of events: only the "
              "recorded outputs (here 16 x 20 strobe samples and tangent maps) are stored.",
              ""]

    # -- parallel efficiency ------------------------------------------------------
    lines += ["## Parallel efficiency of the batch kernel on 2 threads (wall time)", "",
              "| schedule | T1 (s) | T2 (s) | efficiency T1 / (2 T2) |", "|---|---|---|---|"]
    a, om, eta = points(64, seed=2)
    for label, chunk in (("static (numba default)", 0), ("parallel_chunksize(1)", 1)):
        times = {}
        for th in (1, 2):
            def job(th=th, chunk=chunk):
                with numba.parallel_chunksize(chunk):
                    numba.set_num_threads(th)
                    from stickslip.kernels import engine as eng
                    n = a.size
                    buf = eng.BatchBuffers(
                        np.zeros((n, 0, 3)), np.zeros(n, np.int64), np.zeros((n, 0, 2)),
                        np.zeros((n, eng.N_FINAL)), np.zeros(n, np.int64),
                        np.zeros((n, 0, 2, 2)), np.zeros((n, 0, 3)))
                    eng.run_batch(a, om, eta, np.zeros(n), np.zeros(n), np.zeros(n),
                                  eng.Window(300, 0.0, 299, 0.0, 0.0), 1e-13, 10**8, buf)
            times[th] = wall(job, args.repeats)
        lines.append(f"| {label} | {times[1]:.3f} | {times[2]:.3f} | "
                     f"{times[1] / (2 * times[2]):.0%} |")
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)

    # -- whole chunk jobs ---------------------------------------------------------
    import tempfile

    import yaml

    tmp_cfg = Path(tempfile.mkdtemp(prefix="bench_scaling_")) / "poincare.yaml"
    tmp_cfg.write_text(yaml.safe_dump({"chunk_size": 10000,
                                       "scenes": {"poincare": _POINCARE_SCENE}}))
    lines += ["", "## Parallel efficiency of whole chunk jobs on 2 threads (wall time)", "",
              "`compute_chunk` as a workflow job runs it, in a fresh process each; "
              "one measured run after a warm-up. T2 = `threads: 2` (Python threads take "
              "sub-batches of points, each on the GIL-free serial kernel); *pair* = two "
              "one-thread processes running the same chunk at the same time, the "
              "ceiling that the machine itself allows (both cores busy with independent "
              "work).", "",
              "| chunk | computes | T1 (s) | T2 (s) | efficiency T1 / (2 T2) | pair (s) | "
              "ceiling T1 / pair | CPU s at 1 / 2 threads |", "|---|---|---|---|---|---|---|---|"]
    for cfg_path, scene, index, what in CHUNKS:
        path = str(ROOT / cfg_path) if cfg_path else str(tmp_cfg)
        t1, c1 = chunk_jobs(path, scene, index, 1, 1, env)
        t2, c2 = chunk_jobs(path, scene, index, 2, 1, env)
        tp, _ = chunk_jobs(path, scene, index, 1, 2, env)
        lines.append(f"| {scene} {index} | {what} | {t1:.2f} | {t2:.2f} | {t1 / (2 * t2):.0%} "
                     f"| {tp:.2f} | {t1 / tp:.0%} | {c1:.2f} / {c2:.2f} |")
    lines += ["", f"Load average at the end: {os.getloadavg()[0]:.1f}. With other jobs on "
              "both cores, the second thread competes for a core and the efficiency "
              "measured here is a lower bound of the quiet-machine figure.", "",
              "Command: `python benchmarks/bench_scaling.py`"]
    emit_report(lines, args.report)


if __name__ == "__main__":
    main()
