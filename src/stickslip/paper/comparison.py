"""Simulated long-term responses against the paper's analytic maps (Fig. 6, eqs. 11, 17, 22).

Pure post-processing of classified grids (no solver, no numba): confusion
counts per analytic region, the hard checks, and the simulated lower boundary
of sliding fitted to ``a Omega^2 = c(eta)``.  Shared by the ``map_comparison``
scene and :func:`stickslip.peers.trade_study.map_knobs`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis import maps
from stickslip.model.io import write_text_atomic

__all__ = ["compare_maps", "sliding_boundary", "fit_locus", "tables_to_csv"]

_ETA_ATTRS = {"long_name": "kinetic/static friction ratio F_k/F_s", "units": "1"}
_OMEGA_ATTRS = {"long_name": "frequency ratio omega_b/omega", "units": "1"}


def _flags(var):
    """``{code: meaning}`` of a CF categorical variable."""
    return dict(zip((int(v) for v in var.attrs["flag_values"]),
                    var.attrs["flag_meanings"].split()))


def _flag_attrs(mapping, long_name):
    """CF attributes of a categorical variable from ``{code: meaning}``."""
    codes = sorted(mapping)
    return {"long_name": long_name, "flag_values": np.array(codes, dtype=np.int8),
            "flag_meanings": " ".join(mapping[c] for c in codes)}


def sliding_boundary(slides, a):
    """Lower boundary of sliding per column: the smallest ``a`` from which every larger grid
    ``a`` slides.

    Parameters
    ----------
    slides : (n_a, m) bool array
        Whether the point slides (response ``slide``), ``a`` along the first axis.
    a : (n_a,) array
        The grid's ``a`` values, increasing.

    Returns
    -------
    (m,) array
        The boundary per column; NaN where the largest ``a`` does not slide.

    Raises
    ------
    ValueError
        If the shapes do not match.
    """
    slides = np.asarray(slides, dtype=bool)
    a = np.asarray(a, dtype=float)
    if slides.ndim != 2 or slides.shape[0] != a.size:
        raise ValueError(f"slides must have shape (n_a, m) with n_a = {a.size}, got "
                         f"{slides.shape}")
    out = np.full(slides.shape[1], np.nan)
    for j in range(slides.shape[1]):
        col = slides[:, j]
        if not col[-1]:
            continue
        non = np.flatnonzero(~col)  # the last a that does not slide; the boundary is next
        out[j] = a[non[-1] + 1 if non.size else 0]
    return out


def compare_maps(ds, locus=None):
    """Confusion tables, hard checks and the locus fit of a classified (eta, a, Omega) grid.

    Parameters
    ----------
    ds : xarray.Dataset
        ``response``, ``period``, ``n_reversals_per_period``, ``converged``,
        ``region``, ``sticking_possible``, ``sliding_possible`` over (eta, a, Omega).
    locus : xarray.Dataset, optional
        A second classified grid for :func:`fit_locus`.

    Returns
    -------
    tables, checks, fit : xarray.Dataset (``fit`` is None without ``locus``)

    Raises
    ------
    KeyError
        If a variable is missing.
    """
    import xarray as xr

    responses = _flags(ds["response"])
    stick_code = {v: k for k, v in responses.items()}["stick"]
    slide_code = {v: k for k, v in responses.items()}["slide"]
    resp = ds["response"].transpose("eta", "a", "Omega").values
    region = ds["region"].transpose("eta", "a", "Omega").values
    etas = ds["eta"].values
    R = maps.ANALYTIC_REGIONS
    conf = np.zeros((etas.size, len(R), len(responses)), dtype=np.int64)
    codes = sorted(responses)
    for i in range(etas.size):
        for r in R:
            for j, k in enumerate(codes):
                conf[i, r, j] = int(np.sum((region[i] == r) & (resp[i] == k)))
    tables = xr.Dataset(
        {"count": (("eta", "analytic_region", "simulated_response"), conf,
                   {"long_name": "grid points per analytic region and simulated response",
                    "units": "1"})},
        # the category codes are the (integer, flagged) coordinate variables; their
        # names are string auxiliary coordinates (CF labels, sec. 6.1)
        coords={"eta": ("eta", etas, _ETA_ATTRS),
                "analytic_region": ("analytic_region", np.array(sorted(R), dtype=np.int8),
                                    _flag_attrs(R, "analytic region (11)/(12)/(17)")),
                "simulated_response": ("simulated_response", np.array(codes, dtype=np.int8),
                                       _flag_attrs(responses, "simulated long-term response")),
                "analytic_region_name": ("analytic_region", [R[r] for r in sorted(R)],
                                         {"long_name": "name of the analytic region"}),
                "simulated_response_name": ("simulated_response",
                                            [responses[k] for k in codes],
                                            {"long_name": "name of the simulated response"})})

    def grid(name):
        return ds[name].transpose("eta", "a", "Omega").values

    stick = resp == stick_code
    outside11 = stick & (grid("sticking_possible") == 0)
    sym = (resp == slide_code) & (grid("period") == 1) & (grid("n_reversals_per_period") == 2)
    if "max_abs_slide_end_x" in ds:
        sym &= grid("max_abs_slide_end_x") <= 1e-6
    outside17 = sym & (grid("sliding_possible") == 0)
    unsettled = grid("converged") == 0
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
                              {"long_name": "points not settled within the periods/events "
                                            "budget",
                               "units": "1"})},
        coords={"eta": ("eta", etas, _ETA_ATTRS)})
    fit = fit_locus(locus) if locus is not None else None
    return tables, checks, fit


def fit_locus(ds):
    """Lower boundary of simulated sliding for Omega <= 1, fitted to a Omega^2 = c(eta).

    For each eta and Omega column the boundary is :func:`sliding_boundary`; the
    fit is the geometric mean of ``a_min Omega^2`` over the columns that have
    one, the envelope its minimum.

    Parameters
    ----------
    ds : xarray.Dataset
        ``response`` over (eta, a, Omega) with CF flags.

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    KeyError
        If ``response`` is missing.
    """
    import xarray as xr

    slide_code = {v: k for k, v in _flags(ds["response"]).items()}["slide"]
    resp = ds["response"].transpose("eta", "a", "Omega").values
    a = ds["a"].values
    om = ds["Omega"].values
    etas = ds["eta"].values
    amin = np.stack([sliding_boundary(resp[i] == slide_code, a) for i in range(etas.size)]) \
        if etas.size else np.full((0, om.size), np.nan)
    prod = amin * om[None, :] ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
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
        coords={"eta": ("eta", etas, _ETA_ATTRS), "Omega": ("Omega", om, _OMEGA_ATTRS)})


def tables_to_csv(tables, checks, fit, out_dir):
    """Write the comparison tables as CSV (one file per table, each written atomically).

    Raises
    ------
    OSError
        If ``out_dir`` cannot be written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = ["eta,analytic_region,simulated_response,count"]
    for i, e in enumerate(tables["eta"].values):
        for r, rn in enumerate(tables["analytic_region_name"].values):
            for k, kn in enumerate(tables["simulated_response_name"].values):
                rows.append(f"{e:.6g},{rn},{kn},{int(tables['count'].values[i, r, k])}")
    write_text_atomic(out / "map_comparison_confusion.csv", "\n".join(rows) + "\n")
    rows = ["eta," + ",".join(checks.data_vars)]
    for i, e in enumerate(checks["eta"].values):
        rows.append(f"{e:.6g}," + ",".join(str(int(checks[v].values[i]))
                                            for v in checks.data_vars))
    write_text_atomic(out / "map_comparison_checks.csv", "\n".join(rows) + "\n")
    if fit is not None:
        names = ("c_fit", "c_fit_log_spread", "c_envelope", "n_columns", "c_paper",
                 "relative_error")
        rows = ["eta," + ",".join(names)]
        for i, e in enumerate(fit["eta"].values):
            rows.append(f"{e:.6g}," + ",".join(f"{float(fit[v].values[i]):.6g}"
                                                 for v in names))
        write_text_atomic(out / "locus_fit.csv", "\n".join(rows) + "\n")

