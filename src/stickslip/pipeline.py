"""What the Snakemake rules do, as plain functions (the workflow scripts only adapt).

A *scene* is a figure or a study; its config says what it needs and only that
is computed and stored:

========================  =====================================================
kind                      data
========================  =====================================================
``stick_map``             region codes over (alpha, lambda)       (analytic)
``reference_maps``        conditions (11), (12), (17), locus (22)  (analytic)
``bifurcation``           slide-end positions of the recorded periods (chunked)
``time_history``,         dense closed-form samples of one run, shared by the
``phase_portrait``        two figures of a case
``map_comparison``        classified a-Omega grids (chunked) + analytic maps
========================  =====================================================
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from . import io, maps, plotting, scenes
from ._extras import require

require("workflow", "dask", what="stickslip.pipeline")

__all__ = ["ConfigError", "check_config", "sweep_grid", "n_chunks", "compute_chunk",
           "reduce_chunks", "compute_analytic", "history_case", "compute_history",
           "plot_scene", "compare_maps", "SWEEP_KINDS"]

SWEEP_KINDS = ("bifurcation", "map_comparison")
HISTORY_KINDS = ("time_history", "phase_portrait")


class ConfigError(ValueError):
    """A config value is outside what the model or the pipeline allows."""


# ---------------------------------------------------------------------------
# configuration
# ---------------------------------------------------------------------------

def _need(cond, key, msg):
    if not cond:
        raise ConfigError(f"config key {key}: {msg}")


def _check_pair(key, pair, lo=None, lo_open=False, hi=None):
    _need(pair[0] < pair[1], key, f"range must be increasing [low, high], got {pair}")
    for v in pair:
        if lo is not None:
            ok = v > lo if lo_open else v >= lo
            _need(ok, key, f"values must be {'>' if lo_open else '>='} {lo}, got {pair}")
        if hi is not None:
            _need(v <= hi, key, f"values must be <= {hi}, got {pair}")


def check_config(config):
    """Semantic checks the JSON schema cannot express; raises ConfigError naming the key."""
    sc = config.get("scenes") or {}
    _need(len(sc) > 0, "scenes", "at least one scene is required")
    for name, s in sc.items():
        key = f"scenes.{name}"
        kind = s.get("kind")
        if kind == "stick_map":
            _check_pair(f"{key}.alpha", s.get("alpha", [-3, 3]))
            _check_pair(f"{key}.lam", s.get("lam", [-1.5, 1.5]))
        elif kind in ("reference_maps", "map_comparison"):
            _check_pair(f"{key}.a", s["a"], lo=0, lo_open=True)
            _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)
            for e in s["eta"]:
                _need(0 <= e <= 1, f"{key}.eta", f"eta must lie in [0, 1], got {e}")
            if kind == "map_comparison":
                _check_pair(f"{key}.locus_Omega", s.get("locus_Omega", [0.1, 1.0]), lo=0,
                            lo_open=True, hi=1.0)
        elif kind == "bifurcation":
            sw = s["swept"]
            other = "Omega" if sw == "a" else "a"
            _need(sw not in s, f"{key}.{sw}", "the swept parameter must not also be fixed")
            _need(other in s, f"{key}.{other}", f"required when swept is {sw!r}")
            if sw == "Omega":
                _check_pair(f"{key}.range", s["range"], lo=0, lo_open=True)
            else:
                _check_pair(f"{key}.range", s["range"], lo=0)
            _need(0 <= s["eta"] <= 1, f"{key}.eta", f"must lie in [0, 1], got {s['eta']}")
        elif kind in HISTORY_KINDS:
            t_end = s.get("t_end", 1000.0)
            _need(s.get("dt", 0.02) < t_end, f"{key}.dt", "must be smaller than t_end")
            _need(s.get("last", 60.0) <= t_end, f"{key}.last", "must not exceed t_end")
            n = t_end / s.get("dt", 0.02)
            _need(n <= 5e7, f"{key}.dt", f"asks for {n:.3g} samples; the limit is 5e7")
    return config


# ---------------------------------------------------------------------------
# sweeps: grids and chunks
# ---------------------------------------------------------------------------

def sweep_grid(scene_cfg, part="main"):
    """Flattened parameter arrays of a sweep scene, in a fixed order.

    ``part`` is ``"main"`` or (for ``map_comparison``) ``"locus"``.
    """
    kind = scene_cfg["kind"]
    if kind == "bifurcation":
        lo, hi = scene_cfg["range"]
        vals = np.linspace(lo, hi, int(scene_cfg["n"]))
        p = {"a": scene_cfg.get("a"), "Omega": scene_cfg.get("Omega"), "eta": scene_cfg["eta"]}
        p[scene_cfg["swept"]] = vals
        n = vals.size
        return {k: np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy() for k, v in
                p.items()}
    if kind == "map_comparison":
        if part == "main":
            a = np.geomspace(*scene_cfg["a"], int(scene_cfg.get("n_a", 160)))
            om = np.geomspace(*scene_cfg["Omega"], int(scene_cfg.get("n_Omega", 160)))
            etas = np.asarray(scene_cfg["eta"], dtype=float)
        else:
            a = np.geomspace(*scene_cfg["a"], int(scene_cfg.get("locus_n_a", 120)))
            om = np.geomspace(*scene_cfg.get("locus_Omega", [0.1, 1.0]),
                              int(scene_cfg.get("locus_n_Omega", 60)))
            etas = np.asarray(scene_cfg.get("locus_eta", []), dtype=float)
        E, AA, OM = np.meshgrid(etas, a, om, indexing="ij")
        return {"a": AA.ravel(), "Omega": OM.ravel(), "eta": E.ravel()}
    raise ConfigError(f"scene kind {kind!r} has no sweep grid")


def sweep_parts(scene_cfg):
    if scene_cfg["kind"] == "map_comparison" and scene_cfg.get("locus_eta"):
        return ["main", "locus"]
    return ["main"]


def n_chunks(config, scene, part="main"):
    n = sweep_grid(config["scenes"][scene], part)["a"].size
    return max(1, math.ceil(n / int(config.get("chunk_size", 250))))


def _progress(label, done, total, t0):
    if not sys.stderr.isatty():
        return
    frac = done / max(total, 1)
    bar = "#" * int(30 * frac)
    el = time.time() - t0
    eta_s = el / frac - el if frac > 0 else float("nan")
    sys.stderr.write(f"\r{label} [{bar:<30}] {done}/{total} points, {el:5.1f}s elapsed, "
                     f"~{eta_s:5.1f}s left")
    if done >= total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def compute_chunk(config, scene, index, *, part="main", threads=1, log=None):
    """Run chunk ``index`` of a sweep scene; returns its CF Dataset (not yet written)."""
    from .classification import classify_batch

    s = config["scenes"][scene]
    grid = sweep_grid(s, part)
    cs = int(config.get("chunk_size", 250))
    sl = slice(index * cs, min((index + 1) * cs, grid["a"].size))
    if sl.start >= grid["a"].size:
        raise ConfigError(f"chunk {index} of {scene}/{part} is beyond the grid")
    sub = {k: v[sl] for k, v in grid.items()}
    # progress in sub-batches (results do not depend on the sub-batch size); large
    # enough that one slow point does not leave the other threads idle for long
    step = max(128 * threads, 256)
    pieces = []
    t0 = time.time()
    label = f"{scene}/{part} chunk {index}"
    n = sub["a"].size
    for j in range(0, n, step):
        part_p = {k: v[j:j + step] for k, v in sub.items()}
        if s["kind"] == "bifurcation":
            sw = s["swept"]
            fixed = {k: float(part_p[k][0]) for k in ("a", "Omega", "eta") if k != sw}
            pieces.append(scenes.bifurcation_chunk(
                sw, part_p[sw], fixed, n_transient=int(s.get("n_transient", 500)),
                n_record=int(s.get("n_record", 100)), threads=threads))
        else:
            ds = classify_batch(part_p["a"], part_p["Omega"], part_p["eta"],
                                n_transient=int(s.get("n_transient", 500)),
                                n_record=int(s.get("n_record", 100)), threads=threads)
            ds = ds.assign_coords(point=("point", np.arange(sl.start + j, sl.start + j
                                                            + part_p["a"].size),
                                         ds["point"].attrs))
            pieces.append(ds)
        _progress(label, min(j + step, n), n, t0)
    import xarray as xr

    if s["kind"] == "bifurcation":
        ds = xr.concat(pieces, dim=s["swept"], join="outer", fill_value={"x_tilde": np.nan,
                                                                         "sticks": -1})
        ds["sticks"] = ds["sticks"].astype(np.int8)
        ds.attrs["truncated_points"] = int(sum(p.attrs["truncated_points"] for p in pieces))
        ds.attrs["swept"] = s["swept"]
    else:
        ds = xr.concat(pieces, dim="point")
    ds.attrs.update(io.cf_attrs(f"stickslip scene {scene}: {s['kind']} chunk {index} ({part})",
                                scene=scene, config=s,
                                history=f"compute_chunk {scene} {part} {index}"))
    ds.attrs["chunk_index"] = index
    ds.attrs["part"] = part
    if log:
        log(f"{label}: {n} points in {time.time() - t0:.2f}s with {threads} threads")
    return ds


def _dask_context(config):
    """Context manager selecting the dask scheduler from ``config['dask']``."""
    import contextlib

    import dask

    d = config.get("dask") or {}
    sched = d.get("scheduler", "threads")
    workers = int(d.get("workers", 2))
    if sched in ("threads", "synchronous", "processes"):
        return dask.config.set(scheduler=sched, num_workers=workers)
    if sched == "local_cluster":
        @contextlib.contextmanager
        def cm():
            from distributed import Client, LocalCluster

            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=False,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                yield client
        return cm()

    @contextlib.contextmanager
    def remote():
        from distributed import Client

        with Client(sched) as client:
            yield client
    return remote()


def reduce_chunks(config, scene, chunk_paths, *, part="main"):
    """Combine a sweep's chunk files with ``open_mfdataset`` and build the scene dataset.

    Every chunk is verified first (readable, CF attributes, the expected chunk
    index); a corrupt chunk raises CorruptDatasetError naming the file.
    """
    import xarray as xr

    s = config["scenes"][scene]
    paths = sorted(str(p) for p in chunk_paths)
    for p in paths:
        try:
            io.verify_file(p)
        except io.CorruptDatasetError:
            # never combine a corrupt chunk: set it aside so a rerun recomputes it
            io.quarantine_corrupt([p])
            raise
        with io.open_checked(p) as d:
            if d.attrs.get("scene") != scene:
                raise io.CorruptDatasetError(f"{p}: belongs to scene {d.attrs.get('scene')!r}")
    with _dask_context(config):
        if s["kind"] == "bifurcation":
            ds = xr.open_mfdataset(paths, combine="by_coords", engine="netcdf4",
                                   data_vars="minimal", coords="minimal", compat="override",
                                   join="outer", combine_attrs="drop_conflicts")
            ds = ds.load()
            ds["sticks"] = ds["sticks"].fillna(-1).astype(np.int8)
            ds.attrs["swept"] = s["swept"]
            expected = sweep_grid(s)[s["swept"]].size
            if ds.sizes[s["swept"]] != expected:
                raise io.CorruptDatasetError(
                    f"{scene}: combined {ds.sizes[s['swept']]} points, expected {expected}")
        else:
            ds = xr.open_mfdataset(paths, combine="by_coords", engine="netcdf4",
                                   combine_attrs="drop_conflicts",
                                   chunks={"point": int(config.get("chunk_size", 250))})
            expected = sweep_grid(s, part)["a"].size
            if ds.sizes["point"] != expected:
                raise io.CorruptDatasetError(
                    f"{scene}/{part}: combined {ds.sizes['point']} points, expected {expected}")
            ds = _grid_from_points(ds, s, part)
    ds.attrs.update(io.cf_attrs(f"stickslip scene {scene} ({part})", scene=scene, config=s,
                                history=f"reduce {len(paths)} chunks"))
    ds.attrs.pop("chunk_index", None)
    return ds


def _grid_from_points(ds, s, part):
    """Reshape the flat ``point`` dimension to (eta, a, Omega) and add the analytic maps.

    The analytic masks are evaluated lazily with dask over the same chunks, and
    the whole dataset is computed in one parallel pass.
    """
    import xarray as xr

    grid = sweep_grid(s, part)
    etas = np.unique(grid["eta"])
    a = np.unique(grid["a"])
    om = np.unique(grid["Omega"])
    shape = (etas.size, a.size, om.size)
    # derived analytic flags, lazily per chunk
    sp = xr.apply_ufunc(maps.sticking_possible, ds["a"], ds["Omega"], dask="parallelized",
                        output_dtypes=[bool])
    ss = xr.apply_ufunc(maps.sticking_stable, ds["a"], ds["Omega"], ds["eta"],
                        dask="parallelized", output_dtypes=[bool])
    sl = xr.apply_ufunc(maps.sliding_possible, ds["a"], ds["Omega"], ds["eta"],
                        dask="parallelized", output_dtypes=[bool])
    region = xr.apply_ufunc(maps.response_regions, ds["a"], ds["Omega"], ds["eta"],
                            dask="parallelized", output_dtypes=[np.int8])
    work = ds.drop_vars(["a", "Omega", "eta"]).assign(
        sticking_possible=sp.astype(np.int8), sticking_stable=ss.astype(np.int8),
        sliding_possible=sl.astype(np.int8), region=region)
    computed = work.compute()  # one dask pass over all chunks
    out = {}
    for name, var in computed.data_vars.items():
        out[name] = (("eta", "a", "Omega"), var.values.reshape(shape), dict(ds[name].attrs)
                     if name in ds else {})
    res = xr.Dataset(out, coords={"eta": ("eta", etas, scenes.PARAM_ATTRS["eta"]),
                                  "a": ("a", a, scenes.PARAM_ATTRS["a"]),
                                  "Omega": ("Omega", om, scenes.PARAM_ATTRS["Omega"])})
    res["sticking_possible"].attrs = scenes.flag_attrs(scenes.BOOL_FLAGS,
                                                       "endless sticking possible (11)")
    res["sticking_stable"].attrs = scenes.flag_attrs(scenes.BOOL_FLAGS,
                                                     "endless sticking stable (12)")
    res["sliding_possible"].attrs = scenes.flag_attrs(
        scenes.BOOL_FLAGS, "symmetric sliding cycle possible (17)")
    res["region"].attrs = scenes.flag_attrs(maps.ANALYTIC_REGIONS, "analytic region of Fig. 6")
    res["locus_a"] = (("eta", "Omega"), np.stack([maps.locus_a(om, e) for e in etas]),
                      {"long_name": "a on the locus (22) with the paper's c(eta)",
                       "units": "1"})
    res.attrs.update({k: v for k, v in ds.attrs.items() if k in ("n_transient", "n_record")})
    return res


# ---------------------------------------------------------------------------
# analytic scenes and time histories
# ---------------------------------------------------------------------------

def compute_analytic(config, scene):
    s = config["scenes"][scene]
    if s["kind"] == "stick_map":
        ds = scenes.stick_duration_map(tuple(s.get("alpha", (-3, 3))),
                                       tuple(s.get("lam", (-1.5, 1.5))),
                                       int(s.get("n_alpha", 601)), int(s.get("n_lam", 301)))
    elif s["kind"] == "reference_maps":
        ds = scenes.reference_maps(tuple(s["a"]), tuple(s["Omega"]), int(s.get("n_a", 300)),
                                   int(s.get("n_Omega", 400)), s["eta"])
    else:
        raise ConfigError(f"scene {scene} is not analytic")
    ds.attrs.update(io.cf_attrs(f"stickslip scene {scene}: {s['kind']}", scene=scene,
                                config=s, history="compute_analytic"))
    return ds


def history_case(s):
    """Name of the dataset shared by the time-history and phase-portrait figures of a case."""
    return (f"a{s['a']:g}_Omega{s['Omega']:g}_eta{s['eta']:.6g}_t{s.get('t_end', 1000.0):g}"
            f"_dt{s.get('dt', 0.02):g}")


def history_cases(config):
    out = {}
    for s in config["scenes"].values():
        if s["kind"] in HISTORY_KINDS:
            out.setdefault(history_case(s), s)
    return out


def compute_history(config, case):
    s = history_cases(config)[case]
    ds = scenes.time_history(s["a"], s["Omega"], s["eta"], t_end=s.get("t_end", 1000.0),
                             dt=s.get("dt", 0.02))
    cfg = {k: s[k] for k in ("a", "Omega", "eta", "t_end", "dt") if k in s}
    ds.attrs.update(io.cf_attrs(f"stickslip time history {case}", scene=case, config=cfg,
                                history="compute_history"))
    return ds


# ---------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------

def plot_scene(config, scene, data_paths, out_stem):
    """Draw a scene's figure from its NetCDF file(s) only; writes PNG and PDF."""
    s = config["scenes"][scene]
    kind = s["kind"]
    ds = io.open_checked(data_paths[0]).load()
    if kind == "stick_map":
        fig = plotting.fig05(ds)
    elif kind == "reference_maps":
        fig = plotting.fig06(ds)
    elif kind == "bifurcation":
        fig = plotting.bifurcation(ds)
    elif kind == "time_history":
        fig = plotting.time_history(ds, last=s.get("last", 60.0))
    elif kind == "phase_portrait":
        fig = plotting.phase_portrait(ds, last=s.get("last", 60.0))
    elif kind == "map_comparison":
        fig = plotting.map_comparison(ds)
    elif kind == "trade_study":
        fig = plotting.pareto(ds)
    else:
        raise ConfigError(f"scene {scene}: no figure for kind {kind!r}")
    plotting.save(fig, out_stem)


# ---------------------------------------------------------------------------
# comparison with the analytic maps
# ---------------------------------------------------------------------------

def compare_maps(ds, locus=None):
    """Confusion tables, hard checks and the locus fit.

    Returns ``(tables, checks, fit)`` as xarray Datasets (also written as CSV
    by the pipeline).
    """
    import xarray as xr

    from .classification import RESPONSES

    resp = ds["response"].values
    region = ds["region"].values
    etas = ds["eta"].values
    R = maps.ANALYTIC_REGIONS
    conf = np.zeros((etas.size, len(R), len(RESPONSES)), dtype=np.int64)
    for i in range(etas.size):
        for r in R:
            for k in RESPONSES:
                conf[i, r, k] = int(np.sum((region[i] == r) & (resp[i] == k)))
    tables = xr.Dataset(
        {"count": (("eta", "analytic_region", "simulated_response"), conf,
                   {"long_name": "grid points per analytic region and simulated response",
                    "units": "1"})},
        # the category codes are the (integer, flagged) coordinate variables; their
        # names are string auxiliary coordinates (CF labels, sec. 6.1)
        coords={"eta": ("eta", etas, scenes.PARAM_ATTRS["eta"]),
                "analytic_region": ("analytic_region", np.array(sorted(R), dtype=np.int8),
                                    scenes.flag_attrs(R, "analytic region (11)/(12)/(17)")),
                "simulated_response": ("simulated_response",
                                       np.array(sorted(RESPONSES), dtype=np.int8),
                                       scenes.flag_attrs(RESPONSES,
                                                         "simulated long-term response")),
                "analytic_region_name": ("analytic_region", [R[r] for r in sorted(R)],
                                         {"long_name": "name of the analytic region"}),
                "simulated_response_name": ("simulated_response",
                                            [RESPONSES[k] for k in sorted(RESPONSES)],
                                            {"long_name": "name of the simulated response"})})
    stick = resp == 0  # RESPONSES[0] == "stick"
    outside11 = stick & (ds["sticking_possible"].values == 0)
    sym = ((resp == 1) & (ds["period"].values == 1)
           & (ds["n_reversals_per_period"].values == 2))
    if "max_abs_slide_end_x" in ds:
        sym &= ds["max_abs_slide_end_x"].values <= 1e-6
    outside17 = sym & (ds["sliding_possible"].values == 0)
    unsettled = ds["converged"].values == 0
    checks = xr.Dataset(
        {"endless_stick_outside_11": ("eta", outside11.sum(axis=(1, 2)),
                                      {"long_name": "simulated endless stick where (11) fails "
                                                    "(must be 0)", "units": "1"}),
         "symmetric_cycle_outside_17": ("eta", outside17.sum(axis=(1, 2)),
                                        {"long_name": "simulated symmetric two-reversal cycles "
                                                      "where (17) fails (must be 0)",
                                         "units": "1"}),
         "symmetric_cycles": ("eta", sym.sum(axis=(1, 2)),
                              {"long_name": "simulated symmetric two-reversal cycles",
                               "units": "1"}),
         "unsettled_points": ("eta", unsettled.sum(axis=(1, 2)),
                              {"long_name": "points whose label changed within the record",
                               "units": "1"})},
        coords={"eta": ("eta", etas, scenes.PARAM_ATTRS["eta"])})
    fit = None
    if locus is not None:
        fit = locus_fit(locus)
    return tables, checks, fit


def locus_fit(ds):
    """Lower boundary of simulated sliding for Omega <= 1, fitted to a Omega^2 = c(eta).

    For each eta and Omega column, the boundary is the smallest a from which
    every larger grid a slides (response ``slide``); the fit is the geometric
    mean of ``a_min Omega^2`` over the columns that have one.
    """
    import xarray as xr

    resp = ds["response"].values
    a = ds["a"].values
    om = ds["Omega"].values
    etas = ds["eta"].values
    amin = np.full((etas.size, om.size), np.nan)
    for i in range(etas.size):
        for j in range(om.size):
            col = resp[i, :, j] == 1
            if not col[-1]:
                continue
            # last a index that is not sliding; boundary is the next one
            non = np.flatnonzero(~col)
            k = non[-1] + 1 if non.size else 0
            amin[i, j] = a[k]
    prod = amin * om[None, :] ** 2
    with np.errstate(invalid="ignore"):
        c_fit = np.exp(np.nanmean(np.log(prod), axis=1))
        spread = np.nanstd(np.log(prod), axis=1)
    n_cols = np.sum(np.isfinite(prod), axis=1)
    # the tightest bound of the form a Omega^2 = c below the simulated sliding region
    with np.errstate(invalid="ignore"):
        c_env = np.nanmin(np.where(np.isfinite(prod), prod, np.nan), axis=1) \
            if prod.size else np.full(etas.size, np.nan)
    c_paper = maps.c_eta(etas)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(c_paper > 0, (c_paper - c_fit) / c_fit, np.nan)
    return xr.Dataset(
        {"a_min": (("eta", "Omega"), amin, {"long_name": "lower boundary of simulated sliding",
                                            "units": "1"}),
         "c_fit": ("eta", c_fit, {"long_name": "fitted c in a Omega^2 = c", "units": "1"}),
         "c_fit_log_spread": ("eta", spread, {"long_name": "std of log(a_min Omega^2)",
                                              "units": "1"}),
         "c_envelope": ("eta", c_env, {"long_name": "largest c with a Omega^2 = c below the "
                                                    "simulated sliding region (tight lower "
                                                    "bound)", "units": "1"}),
         "n_columns": ("eta", n_cols.astype(np.int32),
                       {"long_name": "Omega columns with a sliding boundary", "units": "1"}),
         "c_paper": ("eta", c_paper, {"long_name": "paper's c(eta) = 9 eta/8 - 1/8",
                                      "units": "1"}),
         "relative_error": ("eta", rel, {"long_name": "(c_paper - c_fit) / c_fit",
                                         "units": "1"})},
        coords={"eta": ("eta", etas, scenes.PARAM_ATTRS["eta"]),
                "Omega": ("Omega", om, scenes.PARAM_ATTRS["Omega"])})


def tables_to_csv(tables, checks, fit, out_dir):
    """Write the comparison tables as CSV (one file per table)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = ["eta,analytic_region,simulated_response,count"]
    for i, e in enumerate(tables["eta"].values):
        for r, rn in enumerate(tables["analytic_region_name"].values):
            for k, kn in enumerate(tables["simulated_response_name"].values):
                rows.append(f"{e:.6g},{rn},{kn},{int(tables['count'].values[i, r, k])}")
    io.write_text_atomic(out / "map_comparison_confusion.csv", "\n".join(rows) + "\n")
    rows = ["eta," + ",".join(checks.data_vars)]
    for i, e in enumerate(checks["eta"].values):
        rows.append(f"{e:.6g}," + ",".join(str(int(checks[v].values[i]))
                                            for v in checks.data_vars))
    io.write_text_atomic(out / "map_comparison_checks.csv", "\n".join(rows) + "\n")
    if fit is not None:
        names = ("c_fit", "c_fit_log_spread", "c_envelope", "n_columns", "c_paper",
                 "relative_error")
        rows = ["eta," + ",".join(names)]
        for i, e in enumerate(fit["eta"].values):
            rows.append(f"{e:.6g}," + ",".join(f"{float(fit[v].values[i]):.6g}"
                                                 for v in names))
        io.write_text_atomic(out / "locus_fit.csv", "\n".join(rows) + "\n")

