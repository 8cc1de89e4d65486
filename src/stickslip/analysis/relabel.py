"""Relabel a stored sweep from its Poincare samples, on dask, without running the solver.

A sweep that stores the ``poincare`` output keeps, per grid point, the
stroboscopic samples (x, v) of every recorded forcing period and the stick
starts and reversals of each period.  :func:`classify_dataset` applies the
classifier's own analysis (:func:`stickslip.analysis.classification.analyse_records`)
to them with :func:`xarray.apply_ufunc` (``dask="parallelized"``), so an
archived dataset can be re-examined with another tolerance.

What needs the exponent cannot come from the samples: without the tangent
maps the largest Lyapunov exponent is unknown, and a record without a period
may belong to an orbit the classifier settled after the record (Newton's
method).  Such points never get a label from a rule the classifier does not
use: they keep the dataset's stored ``response`` when it has one; otherwise the
stored ``lyapunov`` decides (chaotic above ``lyap_tol``, quasi-periodic for a
non-negative exponent within it, ``undetermined`` for a negative one), and
without either they are ``undetermined``.  ``label_source`` says which.
Everywhere else -- endless sticking, periodic sliding and stick-slip orbits,
their period, the distinct Poincare points, the spread and the correlation
dimension -- the labels are the classifier's (tested) when
the classifier saw the same record (``max_periods = n_transient + n_record``);
points that its adaptive settling labelled only after simulating beyond the
stored record can differ.
"""

from __future__ import annotations

import numpy as np

__all__ = ["classify_dataset"]

_RECORD_VARS = ("poincare_x", "poincare_v", "poincare_stick_starts", "poincare_reversals")


def _labels(px, pv, starts, revs, status, omega, *, tol, p_max, lyap_tol):
    """``analyse_records`` over the leading dims of the core-dim arrays; a tuple of arrays."""
    from .classification import RESPONSE_CODES, analyse_records

    shape = status.shape
    N = px.shape[-1]
    n = int(np.prod(shape))
    P = np.stack([px.reshape(n, N), pv.reshape(n, N)], axis=-1)
    counts = np.stack([starts.reshape(n, N), revs.reshape(n, N), np.zeros((n, N))], axis=-1)
    # identity tangent maps: exponent 0, so nothing is extrapolated and nothing is
    # called chaotic here (the exponent-dependent labels are set by the caller)
    jac = np.broadcast_to(np.eye(2), (n, N, 2, 2))
    st = status.reshape(n).astype(np.int64)
    om = np.broadcast_to(omega, shape).reshape(n).astype(float)
    pm = min(int(p_max), N // 2)
    full = analyse_records(P, jac, counts, st, Omega=om, tol=tol, p_max=pm, lyap_tol=lyap_tol)
    h = N // 2
    half = analyse_records(P[:, h:], jac[:, h:], counts[:, h:], st, Omega=om, tol=tol,
                           p_max=min(pm, h - 1), lyap_tol=lyap_tol)
    aperiodic = full["response"] == RESPONSE_CODES["quasi-periodic"]
    converged = (full["response"] == half["response"]) & ~aperiodic
    return (full["response"].reshape(shape).astype(np.int8),
            full["period"].reshape(shape).astype(np.int32),
            full["n_stick_per_period"].reshape(shape).astype(np.int32),
            full["n_reversals_per_period"].reshape(shape).astype(np.int32),
            full["n_distinct"].reshape(shape).astype(np.int32),
            full["spread"].reshape(shape).astype(float),
            full["correlation_dimension"].reshape(shape).astype(float),
            aperiodic.reshape(shape).astype(np.int8),
            converged.reshape(shape).astype(np.int8))


def classify_dataset(ds, *, tol=None, p_max=None, lyap_tol=None):
    """Labels of every grid point of a sweep dataset, from its stored Poincare samples.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep dataset with the ``poincare`` output (``poincare_x``, ``poincare_v``,
        ``poincare_stick_starts``, ``poincare_reversals`` along ``record``),
        ``status`` and an ``Omega`` coordinate; may be lazy (dask), e.g. from
        ``xarray.open_dataset(path, chunks={})``.
    tol, p_max, lyap_tol : optional
        The classifier's tolerances (its defaults when None); ``lyap_tol``
        only matters when ``ds`` stores ``lyapunov``.

    Returns
    -------
    xarray.Dataset
        ``response``, ``period``, ``n_stick_per_period``, ``n_reversals_per_period``,
        ``n_distinct``, ``spread``, ``correlation_dimension``, ``aperiodic``,
        ``converged`` and ``label_source`` (:data:`LABEL_SOURCES`) over the grid
        (lazy when ``ds`` is).

    Raises
    ------
    KeyError
        If ``ds`` lacks the Poincare samples (the sweep did not ask for ``poincare``).
    stickslip.ParameterError
        If a tolerance is not positive.
    """
    import xarray as xr

    from .classification import DEFAULTS, RESPONSES
    from stickslip.model.params import ParameterError
    from stickslip.model.metadata import flag_attrs

    missing = [v for v in (*_RECORD_VARS, "status") if v not in ds]
    if missing:
        raise KeyError(f"dataset lacks {missing}: sweep it with the 'poincare' output")
    tol = DEFAULTS["tol"] if tol is None else float(tol)
    p_max = DEFAULTS["p_max"] if p_max is None else int(p_max)
    lyap_tol = DEFAULTS["lyap_tol"] if lyap_tol is None else float(lyap_tol)
    if not (tol > 0 and p_max >= 1 and lyap_tol > 0):
        raise ParameterError(f"tol and lyap_tol must be > 0 and p_max >= 1, got {tol}, "
                             f"{p_max}, {lyap_tol}")
    rec = [ds[v].chunk({"record": -1}) if ds[v].chunks else ds[v] for v in _RECORD_VARS]
    names = ("response", "period", "n_stick_per_period", "n_reversals_per_period",
             "n_distinct", "spread", "correlation_dimension", "aperiodic", "converged")
    dtypes = (np.int8, np.int32, np.int32, np.int32, np.int32, float, float, np.int8, np.int8)
    outs = xr.apply_ufunc(
        _labels, *rec, ds["status"], ds["Omega"],
        input_core_dims=[["record"]] * 4 + [[], []], output_core_dims=[[]] * len(names),
        dask="parallelized", output_dtypes=list(dtypes),
        kwargs={"tol": tol, "p_max": p_max, "lyap_tol": lyap_tol})
    res = xr.Dataset(dict(zip(names, outs)))
    res = _where_the_record_cannot_decide(res, ds, lyap_tol)
    res["response"].attrs = flag_attrs(RESPONSES, "long-term response from the stored "
                                                  "Poincare samples")
    res["period"].attrs = {"long_name": "period in forcing periods (0: not periodic)",
                           "units": "1"}
    res["n_stick_per_period"].attrs = {"long_name": "stick phases per orbit period",
                                       "units": "1"}
    res["n_reversals_per_period"].attrs = {"long_name": "reversals per orbit period",
                                           "units": "1"}
    res["n_distinct"].attrs = {"long_name": "distinct Poincare points at resolution tol",
                               "units": "1"}
    res["spread"].attrs = {"long_name": "extent of the Poincare points", "units": "1"}
    res["correlation_dimension"].attrs = {"long_name": "correlation dimension of the "
                                                       "Poincare points", "units": "1"}
    res["aperiodic"].attrs = flag_attrs({0: "periodic_or_stuck", 1: "aperiodic"},
                                        "no period found in the record")
    res["converged"].attrs = flag_attrs({0: "unsettled", 1: "settled"},
                                        "label unchanged from the second half of the record")
    res["label_source"].attrs = flag_attrs(LABEL_SOURCES, "what decided the label")
    res.attrs.update({"tol": tol, "p_max": p_max, "lyap_tol": lyap_tol})
    return res


#: What decided a relabelled point's label (the ``label_source`` flags).
LABEL_SOURCES = {0: "record", 1: "stored_label", 2: "stored_exponent", 3: "none"}


def _where_the_record_cannot_decide(res, ds, lyap_tol):
    """Labels where the stored record shows no period, never from a rule the classifier
    does not use.

    A record without a period within the tolerance may still belong to an orbit the
    classifier settled later (Newton's method, or more periods than were stored):
    where the dataset stores its ``response`` that label stands (with its period
    and counts).  Without it the stored exponent decides as the classifier's
    exponent rule does -- chaotic above ``lyap_tol``, quasi-periodic for a
    non-negative exponent within it -- and a negative exponent (a contracting
    record: the approach to an orbit it cannot show) leaves the point
    ``undetermined``.  Where the record does recur at a multiple of a stored
    period, the stored (minimal) period is kept, with the record's stick phases and
    reversals counted per stored period where the dataset does not store them.
    """
    import xarray as xr

    from .classification import RESPONSE_CODES

    aperiodic = res["aperiodic"] == 1
    source = xr.zeros_like(res["response"], dtype=np.int8)
    if "response" in ds:
        keep = aperiodic
        if "period" in ds:
            stored_p = ds["period"]
            keep = keep | (~aperiodic & (stored_p > 0) & (res["period"] != stored_p)
                           & (res["period"] % stored_p.where(stored_p > 0, 1) == 0))
        res["response"] = xr.where(keep, ds["response"], res["response"]).astype(np.int8)
        rec_p = res["period"]
        for v in ("period", "n_stick_per_period", "n_reversals_per_period"):
            if v in ds:
                res[v] = xr.where(keep, ds[v], res[v]).astype(np.int32)
            elif "period" in ds:
                # counts over the record's period (a multiple of the kept stored one)
                # become counts over the stored period; none where no period is known
                per_stored = np.rint(res[v] * ds["period"] / rec_p.where(rec_p > 0, 1))
                res[v] = xr.where(keep & aperiodic, 0,
                                  xr.where(keep, per_stored, res[v])).astype(np.int32)
            else:
                res[v] = xr.where(keep & aperiodic, 0, res[v]).astype(np.int32)
        res["label_source"] = xr.where(keep, 1, source).astype(np.int8)
        return res
    if "lyapunov" in ds:
        lam = ds["lyapunov"]
        label = xr.where(lam > lyap_tol, RESPONSE_CODES["chaotic"],
                         xr.where(lam >= 0, RESPONSE_CODES["quasi-periodic"],
                                  RESPONSE_CODES["undetermined"]))
        res["response"] = xr.where(aperiodic, label, res["response"]).astype(np.int8)
        res["label_source"] = xr.where(aperiodic, xr.where(lam >= 0, 2, 3),
                                       source).astype(np.int8)
        return res
    res["response"] = xr.where(aperiodic, RESPONSE_CODES["undetermined"],
                               res["response"]).astype(np.int8)
    res["label_source"] = xr.where(aperiodic, 3, source).astype(np.int8)
    return res
