"""Speed against accuracy: the exact solver and the methods users would otherwise pick.

For each case, every method runs at each of its accuracy settings over the same
horizon; errors are measured against the exact solver at its tightest tolerance:

* ``strobe_error``  -- max |x| error at the stroboscopic points t = nT;
* ``event_time_error`` / ``slide_end_error`` -- max error of event times and of x
  at slide ends, over the events whose kinds match the reference in order
  (``events_match`` says whether the whole sequence matched);
* ``label_correct`` -- the long-term label read from the last two forcing periods
  (stick / slide / stick-slip) equals the reference's.

Cost: CPU seconds (median of ``repeats`` with ``time.process_time``) and the
method's own count (v_rel evaluations for the exact solver, RHS evaluations for
``solve_ivp``, steps for Moreau-Jean, PathSim and diffrax, LSODA calls for numbalsoda).

The peers of :mod:`stickslip.peers.simulators` (PathSim, diffrax, numbalsoda) run when their
packages are installed (``pip install 'stickslip[peers]'``) and are skipped, with a
log line, when not.  For the compiled ones (diffrax, numbalsoda) the first call of
each setting is timed separately (``compile_seconds``, wall clock) and not counted.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from .baselines import moreau_jean, smoothed_radau, switch_ivp
from stickslip.solve.trajectory import simulate

__all__ = ["CASES", "run_trade_study", "speedups", "map_knobs", "pareto_check",
           "peer_summary"]

#: (name, a, Omega, eta, horizon in forcing periods or None for ~300 time units)
CASES = [
    ("paper_Omega0.09", 10.0, 0.09, 1 / 3, None),
    ("paper_Omega0.6", 10.0, 0.6, 1 / 3, None),
    ("paper_Omega0.99", 10.0, 0.99, 1 / 3, None),
    ("eta1_Omega0.3", 10.0, 0.3, 1.0, None),
    # chaotic (lambda ~ 0.22 per period): 5 periods amplify a perturbation by
    # e^(1.1) ~ 3 only, so errors down to 1e-12 remain meaningful
    ("chaotic_Omega0.118", 10.0, 0.118, 1 / 3, 5),
]

DEFAULT_SETTINGS = {
    "exact": [1e-6, 1e-9, 1e-13],
    "solve_ivp-RK45": [1e-3, 1e-6, 1e-9, 1e-12],
    "solve_ivp-DOP853": [1e-3, 1e-6, 1e-9, 1e-12],
    "solve_ivp-LSODA": [1e-3, 1e-6, 1e-9, 1e-12],
    "moreau-jean": [1e2, 1e3, 1e4, 1e5],  # steps per forcing period
    "smoothed-radau": [1e-1, 1e-2, 1e-3, 1e-4],  # eps (1e-6 is reported as too stiff)
    # peers (stickslip.peers.simulators; skipped when the package is absent): rtol
    "pathsim-RKDP54": [1e-3, 1e-6, 1e-9],  # pure-Python block diagram: ~2-15 s per run
    "diffrax-Tsit5": [1e-3, 1e-6, 1e-9, 1e-12],
    "numbalsoda-LSODA": [1e-3, 1e-6, 1e-9, 1e-12],
}

#: the peer methods of the settings tables: method -> (stickslip.peers.simulators function name,
#: peer name in stickslip.peers.simulators.PEERS, compiled on first call)
PEER_METHODS = {
    "pathsim-RKDP54": ("pathsim_switch", "pathsim", False),
    "diffrax-Tsit5": ("diffrax_switch", "diffrax", True),
    "numbalsoda-LSODA": ("numbalsoda_switch", "numbalsoda", True),
}
QUICK_SETTINGS = {
    "exact": [1e-6, 1e-13],
    "solve_ivp-DOP853": [1e-4, 1e-8],
    "moreau-jean": [1e2, 1e3],
    "smoothed-radau": [1e-2],
}


def _label(kinds, times, t_end, T, final_sticking):
    m = times >= t_end - 2 * T
    k = kinds[m]
    if final_sticking and k.size == 0:
        return "stick"
    if final_sticking and k.size and k[-1] == 0 and 1 not in set(k[k != 0]):
        return "stick"
    if (k == 0).any():
        return "stick-slip"
    return "slide"


def _timed(fun, repeats):
    times = []
    out = None
    for _ in range(repeats):
        t0 = time.process_time()
        out = fun()
        times.append(time.process_time() - t0)
    return out, statistics.median(times)


def _compare(ref, kinds, t, x, samp_x, ref_samp_x):
    n = min(len(kinds), len(ref["code"]))
    same = kinds[:n] == ref["code"][:n]
    k = int(np.argmin(same)) if not same.all() else n
    match = bool(k == n and len(kinds) == len(ref["code"]))
    et = float(np.max(np.abs(t[:k] - ref["t"][:k]))) if k else math.nan
    se = ref["code"][:k] != 1
    sx = float(np.max(np.abs(x[:k][se] - ref["x"][:k][se]))) if se.any() else math.nan
    st = float(np.max(np.abs(samp_x - ref_samp_x)))
    return match, et, sx, st, n - k + abs(len(kinds) - len(ref["code"]))


def run_trade_study(*, cases=None, settings=None, repeats=3, log=None):
    """Run every method at every setting on every case; returns an ``xarray.Dataset``."""
    cases = CASES if cases is None else cases
    settings = DEFAULT_SETTINGS if settings is None else settings
    from . import simulators as peers

    rows = []
    absent = {m for m in settings if m in PEER_METHODS
              and not peers.peer_available(PEER_METHODS[m][1])}
    for m in sorted(absent):
        if log:
            log(f"{m}: package {PEER_METHODS[m][1]!r} not installed, skipped "
                "(pip install 'stickslip[peers]')")
    for name, a, Om, eta, periods in cases:
        T = 2 * math.pi / Om
        n_per = periods if periods else max(2, int(math.ceil(300.0 / T)))
        t_end = n_per * T
        samp = np.arange(1, n_per + 1) * T
        ref_tr = simulate(a, Om, eta, t_end, sample_times=samp, root_tol=1e-15)
        ref = ref_tr.events
        ref_x = ref_tr.dense.x.values
        ref_label = _label(ref["code"], ref["t"], t_end, T, ref_tr.stuck_forever) \
            if periods is None else ""
        for method, values in settings.items():
            if method in absent:
                continue
            for val in values:
                res, cpu, compile_s = _run_method(method, val, (a, Om, eta, t_end), samp,
                                                  T, repeats, peers)
                kinds, t, x, sx, cost, fstick, ok, msg = res
                kinds = np.asarray(kinds).astype(int)
                if ok:
                    match, et, xe, st, mism = _compare(ref, kinds, np.asarray(t),
                                                       np.asarray(x), np.asarray(sx), ref_x)
                    lab = _label(kinds, np.asarray(t), t_end, T, fstick) \
                        if periods is None else ""
                else:
                    match, et, xe, st, mism, lab = False, math.nan, math.nan, math.nan, -1, ""
                rows.append(dict(case=name, method=method, setting=float(val), cpu=cpu,
                                 cost=int(cost), events_match=match, event_time_error=et,
                                 slide_end_error=xe, strobe_error=st, event_mismatches=mism,
                                 label_correct=(lab == ref_label) if ref_label else None,
                                 ok=ok, message=msg, n_events=len(kinds),
                                 ref_events=len(ref), horizon=t_end,
                                 compile_seconds=compile_s))
                if log:
                    log(f"{name:20s} {method:18s} {val:8.0e} cpu={cpu:.2e}s "
                        f"strobe_err={st:.2e} match={match} {msg}")
    return _trade_dataset(rows)


def _run_method(method, val, point, samp, T, repeats, peers):
    """One method at one setting on one case: ``(results, cpu seconds, compile seconds)``.

    ``results`` is ``(kinds, t, x, strobe x, cost, final sticking, ok, message)``.
    """
    a, Om, eta, t_end = point
    compile_s = math.nan
    if method in PEER_METHODS:
        fun_name, _, compiled = PEER_METHODS[method]
        peer_fun = getattr(peers, fun_name)

        def run(val=val, f=peer_fun):
            return f(a, Om, eta, t_end, rtol=val, sample_t=samp)
        if compiled:
            w0 = time.perf_counter()
            run()  # JIT compile (diffrax: per rtol and sample count)
            compile_s = time.perf_counter() - w0
        r, cpu = _timed(run, repeats if compiled else 1)
        res = (r.events_kind, r.events_t, r.events_x, r.sample_x, r.cost,
               r.final_sticking, r.ok, r.message)
    elif method == "exact":
        def run(val=val):
            return simulate(a, Om, eta, t_end, sample_times=samp, root_tol=val,
                            as_xarray=False)
        tr, cpu = _timed(run, max(repeats, 7))
        ev = tr.events
        res = (ev["code"], ev["t"], ev["x"], tr.dense["x"], tr.n_vrel_evals,
               tr.stuck_forever, True, "")
    elif method.startswith("solve_ivp"):
        integrator = method.split("-")[1]

        def run(val=val, m=integrator):
            return switch_ivp(a, Om, eta, t_end, method=m, rtol=val, sample_t=samp)
        r, cpu = _timed(run, repeats)
        res = (r.events_kind, r.events_t, r.events_x, r.sample_x, r.cost,
               r.final_sticking, r.ok, r.message)
    elif method == "moreau-jean":
        def run(val=val):
            return moreau_jean(a, Om, eta, t_end, h=T / val, sample_t=samp)
        run()  # JIT warm-up
        r, cpu = _timed(run, repeats)
        res = (r.events_kind, r.events_t, r.events_x, r.sample_x, r.cost,
               r.final_sticking, r.ok, r.message)
    else:
        def run(val=val):
            return smoothed_radau(a, Om, eta, t_end, eps=val, sample_t=samp)
        r, cpu = _timed(run, 1)  # seconds per run: one repeat
        res = (r.events_kind, r.events_t, r.events_x, r.sample_x, r.cost,
               r.final_sticking, r.ok, r.message)
    return res, cpu, compile_s


def _trade_dataset(rows):
    """The trade study's rows as a CF Dataset along ``run``."""
    import xarray as xr

    n = len(rows)

    def col(k, dtype=float):
        return np.array([np.nan if (r[k] is None and dtype is float) else r[k] for r in rows],
                        dtype=dtype)

    lab = np.array([-1 if r["label_correct"] is None else int(r["label_correct"])
                    for r in rows], dtype=np.int8)
    ds = xr.Dataset(
        {
            "cpu_seconds": ("run", col("cpu"), {"long_name": "CPU time (median of repeats)",
                                                "units": "s"}),
            "cost": ("run", col("cost", np.int64), {"long_name": "v_rel evaluations (exact), "
                                                    "RHS evaluations (solve_ivp, Radau) or "
                                                    "steps (Moreau-Jean)", "units": "1"}),
            "strobe_error": ("run", col("strobe_error"),
                             {"long_name": "max |x - x_ref| at t = nT", "units": "1"}),
            "event_time_error": ("run", col("event_time_error"),
                                 {"long_name": "max event time error over matching events",
                                  "units": "1"}),
            "slide_end_error": ("run", col("slide_end_error"),
                                {"long_name": "max |x~ - x~_ref| at matching slide ends",
                                 "units": "1"}),
            "events_match": ("run", col("events_match", np.int8),
                             {"long_name": "event kinds identical to the reference",
                              "flag_values": np.array([0, 1], np.int8),
                              "flag_meanings": "differ match"}),
            "event_mismatches": ("run", col("event_mismatches", np.int64),
                                 {"long_name": "events after the first mismatch (-1: failed)",
                                  "units": "1"}),
            "label_correct": ("run", lab, {"long_name": "long-term label right",
                                           "flag_values": np.array([-1, 0, 1], np.int8),
                                           "flag_meanings": "not_applicable wrong right"}),
            "ok": ("run", col("ok", np.int8), {"long_name": "method finished",
                                               "flag_values": np.array([0, 1], np.int8),
                                               "flag_meanings": "failed finished"}),
            "n_events": ("run", col("n_events", np.int64), {"long_name": "events found",
                                                            "units": "1"}),
            "horizon": ("run", col("horizon"), {"long_name": "horizon tau", "units": "1"}),
            "compile_seconds": ("run", col("compile_seconds"),
                                {"long_name": "wall time of the first (compiling) call, not "
                                 "in cpu_seconds (NaN: not a compiled peer)", "units": "s"}),
        },
        coords={
            "run": ("run", np.arange(n), {"long_name": "run index", "units": "1"}),
            "case": ("run", np.array([r["case"] for r in rows]), {"long_name": "test case"}),
            "method": ("run", np.array([r["method"] for r in rows]), {"long_name": "method"}),
            "setting": ("run", col("setting"), {"long_name": "root_tol (exact), rtol "
                                                "(solve_ivp, peers), steps per period "
                                                "(Moreau-Jean) or eps (smoothed)",
                                                "units": "1"}),
        })
    ds["message"] = ("run", np.array([r["message"] for r in rows]),
                     {"long_name": "failure message (empty when fine)"})
    return ds


def speedups(ds):
    """Per case and baseline run: CPU ratio to the cheapest exact run at least as accurate.

    Returns a list of dicts (case, method, setting, baseline error, speedup).
    """
    out = []
    for case in np.unique(ds["case"].values):
        sub = ds.where(ds["case"] == case, drop=True)
        ex = sub.where(sub["method"] == "exact", drop=True)
        for i in range(sub.sizes["run"]):
            m = str(sub["method"].values[i])
            if m == "exact" or not sub["ok"].values[i]:
                continue
            err = float(sub["strobe_error"].values[i])
            good = ex["strobe_error"].values <= max(err, 1e-14)
            if not good.any():
                ratio = math.nan
            else:
                ratio = float(sub["cpu_seconds"].values[i]) / float(
                    np.min(ex["cpu_seconds"].values[good]))
            out.append({"case": str(case), "method": m, "setting": float(sub["setting"].values[i]),
                        "strobe_error": err, "speedup": ratio})
    return out


def pareto_check(ds):
    """Per case: is the exact solver on the Pareto front of (CPU seconds, strobe error)?

    An exact run is dominated when another finished run is at most as slow and at most
    as inaccurate, and strictly better in one (errors floored at 1e-16, the plot's floor).

    Returns
    -------
    dict
        case -> ``{"on_front": bool, "dominated_by": [(method, setting), ...]}`` where
        ``dominated_by`` lists the runs dominating *every* exact run (empty when on
        the front).
    """
    out = {}
    for case in dict.fromkeys(ds["case"].values.tolist()):
        m = (ds["case"].values == case) & (ds["ok"].values == 1)
        cpu = ds["cpu_seconds"].values[m]
        err = np.maximum(np.nan_to_num(ds["strobe_error"].values[m], nan=np.inf), 1e-16)
        meth = ds["method"].values[m]
        sett = ds["setting"].values[m]
        ex = np.flatnonzero(meth == "exact")
        dominators = None
        for i in ex:
            dom = {(str(meth[j]), float(sett[j])) for j in range(cpu.size)
                   if meth[j] != "exact" and cpu[j] <= cpu[i] and err[j] <= err[i]
                   and (cpu[j] < cpu[i] or err[j] < err[i])}
            dominators = dom if dominators is None else dominators & dom
        on = ex.size > 0 and not dominators
        out[str(case)] = {"on_front": bool(on), "dominated_by": sorted(dominators or [])}
    return out


def peer_summary(ds, methods=None):
    """Per case and method: the smallest speed ratio at equal or better accuracy.

    For each run of ``methods`` (default: every non-exact method present) the ratio is
    its CPU time over that of the cheapest exact run at least as accurate (as in
    :func:`speedups`); the summary keeps the smallest ratio per (case, method), i.e.
    the method's best showing, with its setting and error.

    Returns
    -------
    list of dict
        ``case, method, setting, strobe_error, speedup`` (``speedup`` NaN when no
        run of the method finished).
    """
    rows = speedups(ds)
    methods = sorted({r["method"] for r in rows}) if methods is None else list(methods)
    out = []
    for case in dict.fromkeys(ds["case"].values.tolist()):
        for m in methods:
            cand = [r for r in rows if r["case"] == case and r["method"] == m
                    and np.isfinite(r["speedup"])]
            if not cand:
                out.append({"case": str(case), "method": m, "setting": math.nan,
                            "strobe_error": math.nan, "speedup": math.nan})
                continue
            out.append(min(cand, key=lambda r: r["speedup"]))
    return out


def map_knobs(*, eta=1 / 3, n_coarse=20, n_fine=40, n_transient=250, n_record=100,
              a_range=(0.1, 100.0), Omega_range=(0.05, 10.0)):
    """The exact solver's map knobs: labels changed when the transient doubles, and how
    far the simulated sliding boundary (fitted c of a Omega^2 = c) moves on refinement."""
    from stickslip.analysis.classification import classify_batch

    def grid(n):
        a = np.geomspace(*a_range, n)
        om = np.geomspace(*Omega_range, n)
        AA, OM = np.meshgrid(a, om, indexing="ij")
        return a, om, AA.ravel(), OM.ravel()

    out = {}
    a, om, AA, OM = grid(n_coarse)
    r1 = classify_batch(AA, OM, eta, n_transient=n_transient, n_record=n_record)
    r2 = classify_batch(AA, OM, eta, n_transient=2 * n_transient, n_record=n_record)
    out["labels_changed_when_transient_doubles"] = float(
        np.mean(r1["response"].values != r2["response"].values))

    def c_fit(n):
        a, om, AA, OM = grid(n)
        r = classify_batch(AA, OM, eta, n_transient=2 * n_transient, n_record=n_record)
        from stickslip.paper.comparison import sliding_boundary

        resp = r["response"].values.reshape(n, n)
        keep = om <= 1
        vals = sliding_boundary(resp[:, keep] == 1, a) * om[keep] ** 2
        vals = vals[np.isfinite(vals)]
        return float(np.exp(np.mean(np.log(vals)))) if vals.size else math.nan

    c1, c2 = c_fit(n_coarse), c_fit(n_fine)
    out["c_fit_coarse"] = c1
    out["c_fit_fine"] = c2
    out["boundary_shift_on_refinement"] = abs(c2 - c1) / c2 if c2 else math.nan
    return out


def to_csv(ds, path):
    """One row per run, plus the speedup against the cheapest equally accurate exact run."""
    from stickslip.model.io import write_text_atomic

    sp = {(r["case"], r["method"], r["setting"]): r["speedup"] for r in speedups(ds)}
    cols = ["case", "method", "setting", "cpu_seconds", "cost", "strobe_error",
            "event_time_error", "slide_end_error", "events_match", "label_correct", "ok",
            "compile_seconds", "speedup_of_exact"]
    lines = [",".join(cols)]
    for i in range(ds.sizes["run"]):
        key = (str(ds["case"].values[i]), str(ds["method"].values[i]),
               float(ds["setting"].values[i]))
        vals = [key[0], key[1], f"{key[2]:.0e}"]
        for c in cols[3:-1]:
            v = ds[c].values[i]
            vals.append(f"{v:.4g}" if isinstance(v, float | np.floating) else str(v))
        s = sp.get(key)
        vals.append("" if s is None or not np.isfinite(s) else f"{s:.4g}")
        lines.append(",".join(vals))
    write_text_atomic(path, "\n".join(lines) + "\n")
