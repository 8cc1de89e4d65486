"""Long-term response classification from Poincare statistics and exact Lyapunov exponents.

The stroboscopic (Poincare) map samples (x, v) once per forcing period at a
fixed forcing phase.  Its Jacobian over one period is computed exactly by the
kernel: closed-form fundamental matrices in each phase (a rotation while
sliding, ``[[1, s], [0, 1]]`` while sticking) and saltation matrices at each
event (``diag(1, z''+/z''-)`` at a reversal, ``diag(1, 0)`` when sticking
starts -- the velocity perturbation collapses -- and
``[[1, 0], [-b (1 - eta) / (alpha Omega cos theta), 1]]`` when sticking ends at
``f_req = b``).  The largest Lyapunov exponent is the mean log-stretch of a
tangent vector carried through those matrices.

Labels
------
``stick``          the run ends sticking forever;
``slide``          periodic, no sticking phase;
``stick-slip``     periodic, with sticking phases;
``quasi-periodic`` not periodic, largest exponent ~ 0 (``|lambda| <= lyap_tol``);
``chaotic``        not periodic, largest exponent ``> lyap_tol``;
``undetermined``   the run could not finish (event or step budget) -- never
                   silently given one of the labels above.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _engine as eng
from .params import ParameterError
from .sweep import run_sweep

__all__ = ["RESPONSES", "RESPONSE_CODES", "Classification", "classify", "classify_batch",
           "analyse_records"]

RESPONSES = {0: "stick", 1: "slide", 2: "stick-slip", 3: "quasi-periodic", 4: "chaotic",
             5: "undetermined"}
RESPONSE_CODES = {v: k for k, v in RESPONSES.items()}

DEFAULTS = {
    "n_transient": 500,
    "n_record": 200,
    "p_max": 50,
    "tol": 1e-7,  # period detection, relative to 1 + max|P|
    "lyap_tol": 0.02,  # per forcing period; the estimate's spread over 100 periods is ~1e-3
}


@dataclass
class Classification:
    """What the motion becomes after the transient, and why (see the module docs)."""

    a: float
    Omega: float
    eta: float
    response: str
    period: int  #: forcing periods (0 when not periodic)
    lyapunov: float  #: largest exponent of the stroboscopic map, per forcing period
    lyapunov_per_time: float  #: the same per unit dimensionless time tau
    n_stick_per_period: int  #: stick phases in one period of the orbit (periodic only)
    n_reversals_per_period: int  #: reversals in one period of the orbit (periodic only)
    multipliers: np.ndarray  #: Floquet multipliers of the monodromy matrix (periodic only)
    n_distinct: int  #: distinct Poincare points at resolution ``tol`` * scale
    spread: float  #: largest extent of the Poincare points along x or v
    correlation_dimension: float  #: Grassberger-Procaccia estimate (NaN when periodic)
    converged: bool  #: the label is the same from the second half of the record
    strobe: object = field(repr=False, default=None)


def _lyapunov(jac, start=(0.8, 0.6)):
    """Mean log growth per map iteration of a tangent vector, vectorised over points.

    ``jac`` has shape (n, N, 2, 2); returns (n,) exponents (``-inf`` when the
    vector is annihilated, which only a rank-0 map can do).
    """
    n, N = jac.shape[:2]
    vec = np.tile(np.asarray(start, dtype=float), (n, 1))
    # one uncounted warm-up step puts the vector on the map's range (a period
    # that ends sticking projects out dv; that projection is not a stretch)
    if N > 1:
        vec = np.einsum("nij,nj->ni", jac[:, 0], vec)
        norm = np.hypot(vec[:, 0], vec[:, 1])
        vec = np.where(norm[:, None] > 0, vec / np.where(norm > 0, norm, 1.0)[:, None],
                       np.asarray(start, dtype=float))
        jac = jac[:, 1:]
        N -= 1
    total = np.zeros(n)
    for i in range(N):
        vec = np.einsum("nij,nj->ni", jac[:, i], vec)
        norm = np.hypot(vec[:, 0], vec[:, 1])
        with np.errstate(divide="ignore"):
            total += np.log(norm)
        safe = np.where(norm > 0, norm, 1.0)
        vec = vec / safe[:, None]
    return total / max(N, 1)


def _period(P, scale, tol, p_max):
    """Smallest p <= p_max with |P[n+p] - P[n]| <= tol*scale for all n; 0 if none."""
    n, N = P.shape[:2]
    period = np.zeros(n, dtype=np.int64)
    for p in range(1, min(p_max, N - 1) + 1):
        d = np.max(np.abs(P[:, p:] - P[:, :-p]), axis=(1, 2))
        hit = (period == 0) & (d <= tol * scale)
        period[hit] = p
    return period


def _count_distinct(P, res):
    """Distinct (x, v) cells of size ``res`` per point, vectorised (lexsort per row)."""
    with np.errstate(invalid="ignore"):
        cx = np.floor(P[:, :, 0] / res[:, None])
        cv = np.floor(P[:, :, 1] / res[:, None])
    cx = np.nan_to_num(cx, nan=-1e300)
    cv = np.nan_to_num(cv, nan=-1e300)
    order = np.lexsort((cv, cx), axis=-1)
    sx = np.take_along_axis(cx, order, axis=1)
    sv = np.take_along_axis(cv, order, axis=1)
    new = (sx[:, 1:] != sx[:, :-1]) | (sv[:, 1:] != sv[:, :-1])
    return 1 + new.sum(axis=1)


def _correlation_dimension(pts):
    """Grassberger-Procaccia slope of log C(r) against log r over the middle decades."""
    if len(pts) < 10:
        return math.nan
    d = np.sqrt(((pts[:, None, :] - pts[None, :, :]) ** 2).sum(-1))
    d = d[np.triu_indices(len(pts), 1)]
    d = d[d > 0]
    if d.size < 20:
        return 0.0
    lo, hi = np.quantile(d, [0.05, 0.5])
    if not (hi > lo > 0):
        return 0.0
    r = np.geomspace(lo, hi, 12)
    C = np.array([(d < rr).mean() for rr in r])
    ok = C > 0
    if ok.sum() < 3:
        return math.nan
    return float(np.polyfit(np.log(r[ok]), np.log(C[ok]), 1)[0])


def analyse_records(P, jac, counts, status, *, Omega, tol, p_max, lyap_tol):
    """Label each point from its stroboscopic record (vectorised over points).

    Parameters
    ----------
    P : (n, N, 2) stroboscopic samples; jac : (n, N, 2, 2) one-period Jacobians
        (entry 0 is not a period map and is skipped); counts : (n, N, 3);
    status : (n,) run status codes.

    Returns
    -------
    dict of (n,) arrays.
    """
    n, N = P.shape[:2]
    scale = 1.0 + np.nanmax(np.abs(P.reshape(n, -1)), axis=1, initial=0.0)
    period = _period(P, scale, tol, p_max)
    lyap = _lyapunov(jac[:, 1:])
    # Still converging: a contracting map (lambda < 0) whose exponent is the
    # same on both halves of the record -- the signature of an orbit already
    # near a periodic attractor (for a quasi-periodic or chaotic record the two
    # halves fluctuate about their mean).  Take the first period whose recurrence
    # distance shrinks at the rate the exponent predicts (within half of it):
    # the smallest such p is the period of the limit.  The label is then an
    # extrapolation to the limit: such points keep converged = False.
    h = N // 2
    lam1 = _lyapunov(jac[:, 1:h])
    lam2 = _lyapunov(jac[:, h:])
    steady = np.abs(lam1 - lam2) <= 0.05 * np.abs(lyap)
    slow = (period == 0) & (lyap < 0) & (steady | (lyap < -2.0 / N))
    q = max(N // 4, 2)
    for i in np.flatnonzero(slow):
        predicted = lyap[i] * (N - q)
        for p in range(1, min(p_max, q - 1) + 1):
            d = np.max(np.abs(P[i, p:] - P[i, :-p]), axis=1)
            early, late = d[:q].max(), d[-q:].max()
            if late <= tol * scale[i]:
                period[i] = p  # settled after all at this period
                break
            if late < early and abs(math.log(late / early) - predicted) <= \
                    0.5 * abs(predicted):
                period[i] = p
                break
    settling = slow & (period > 0)
    stuck = status == eng.RUN_STUCK_FOREVER
    failed = ~np.isin(status, [eng.RUN_OK, eng.RUN_STUCK_FOREVER])
    n_stick = np.zeros(n, dtype=np.int64)
    n_rev = np.zeros(n, dtype=np.int64)
    mult = np.full((n, 2), np.nan, dtype=complex)
    for i in np.flatnonzero(period > 0):
        p = period[i]
        n_stick[i] = int(round(counts[i, N - p:, 0].sum()))
        n_rev[i] = int(round(counts[i, N - p:, 1].sum()))
        M = np.eye(2)
        for j in range(N - p, N):
            M = jac[i, j] @ M
        mult[i] = np.linalg.eigvals(M)
    resp = np.full(n, RESPONSE_CODES["quasi-periodic"], dtype=np.int8)
    resp[lyap > lyap_tol] = RESPONSE_CODES["chaotic"]
    periodic = period > 0
    resp[periodic & (n_stick > 0)] = RESPONSE_CODES["stick-slip"]
    resp[periodic & (n_stick == 0)] = RESPONSE_CODES["slide"]
    resp[stuck] = RESPONSE_CODES["stick"]
    resp[failed] = RESPONSE_CODES["undetermined"]
    period[stuck] = 1
    period[~periodic & ~stuck] = 0
    # Poincare statistics
    res = tol * scale
    n_distinct = _count_distinct(P, res)
    spread = np.nanmax(P, axis=1) - np.nanmin(P, axis=1)
    spread = np.nanmax(spread, axis=1)
    corr = np.full(n, np.nan)
    for i in np.flatnonzero(~periodic & ~stuck & ~failed):
        corr[i] = _correlation_dimension(P[i])
    T = 2 * np.pi / np.asarray(Omega, dtype=float)
    return {"response": resp, "period": period, "lyapunov": lyap,
            "lyapunov_per_time": lyap / T, "n_stick_per_period": n_stick,
            "n_reversals_per_period": n_rev, "multipliers": mult, "n_distinct": n_distinct,
            "spread": spread, "correlation_dimension": corr, "settling": settling}


def _run_and_analyse(a, Omega, eta, x0, v0, n_transient, n_record, strobe_phase, tol, p_max,
                     lyap_tol, threads, root_tol):
    if n_record < 8:
        raise ParameterError(f"n_record must be >= 8 for a meaningful record, got {n_record}")
    if p_max < 1:
        raise ParameterError(f"p_max must be >= 1, got {p_max}")
    # a period must repeat at least twice inside the record to be seen
    p_max = min(int(p_max), n_record // 2)
    kw = {} if root_tol is None else {"root_tol": root_tol}
    r = run_sweep(a, Omega, eta, x0=x0, v0=v0, n_transient=n_transient, n_record=n_record,
                  outputs=("tangent", "counts"), strobe_phase=strobe_phase, threads=threads,
                  **kw)
    P = np.stack([r["strobe_x"], r["strobe_v"]], axis=-1)
    counts = np.stack([r["stick_starts"], r["reversals"], r["stick_time"]], axis=-1)
    om = np.broadcast_to(np.asarray(Omega, dtype=float), r["status"].shape)
    full = analyse_records(P, r["jacobian"], counts, r["status"], Omega=om, tol=tol,
                           p_max=p_max, lyap_tol=lyap_tol)
    h = n_record // 2
    half = analyse_records(P[:, h:], r["jacobian"][:, h:], counts[:, h:], r["status"],
                           Omega=om, tol=tol, p_max=min(p_max, h - 1), lyap_tol=lyap_tol)
    full["converged"] = (full["response"] == half["response"]) & ~full["settling"]
    return full, P, r


def classify(a, Omega, eta, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0, x0=0.0, v0=0.0,
             n_transient=DEFAULTS["n_transient"],
             n_record=DEFAULTS["n_record"], strobe_phase=0.0, tol=DEFAULTS["tol"],
             p_max=DEFAULTS["p_max"], lyap_tol=DEFAULTS["lyap_tol"], root_tol=None):
    """Classify the long-term response of one parameter point.

    Parameters
    ----------
    a, Omega, eta : float
        Model parameters.
    x0, v0 : float
        Initial state (the paper: 0, 0).
    n_transient, n_record : int
        Forcing periods discarded, then recorded at the section.
    strobe_phase : float
        Forcing phase of the Poincare section, in [0, 2 pi).
    tol : float
        Period detection tolerance relative to ``1 + max|P|``.
    p_max : int
        Longest period looked for (capped at ``n_record // 2``).
    lyap_tol : float
        ``|lambda|`` below this (per forcing period) counts as zero.

    zeta, a_A, Omega_A, phi_A : float
        Extended model (dashpot, moving spring support; :mod:`stickslip.damped`);
        ``zeta != 0`` or ``a_A != 0`` runs the extended kernel.

    Returns
    -------
    Classification
    """
    import xarray as xr

    if zeta != 0 or a_A != 0:
        from .damped import classify_extended

        return classify_extended(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A,
                                 phi_A=phi_A, x0=x0, v0=v0, n_transient=n_transient,
                                 n_record=n_record, strobe_phase=strobe_phase, tol=tol,
                                 p_max=p_max, lyap_tol=lyap_tol, root_tol=root_tol)

    out, P, r = _run_and_analyse(a, Omega, eta, x0, v0, n_transient, n_record, strobe_phase,
                                 tol, p_max, lyap_tol, 1, root_tol)
    T = 2 * math.pi / float(Omega)
    n_idx = n_transient + np.arange(n_record)
    strobe = xr.Dataset({"x": ("n", P[0, :, 0], {"units": "1", "long_name": "position"}),
                         "v": ("n", P[0, :, 1], {"units": "1", "long_name": "velocity"})},
                        coords={"n": n_idx, "t": ("n", (2 * math.pi * n_idx + strobe_phase)
                                                  / float(Omega))})
    per = int(out["period"][0])
    return Classification(
        a=float(a), Omega=float(Omega), eta=float(eta),
        response=RESPONSES[int(out["response"][0])], period=per,
        lyapunov=float(out["lyapunov"][0]), lyapunov_per_time=float(out["lyapunov"][0]) / T,
        n_stick_per_period=int(out["n_stick_per_period"][0]),
        n_reversals_per_period=int(out["n_reversals_per_period"][0]),
        multipliers=out["multipliers"][0], n_distinct=int(out["n_distinct"][0]),
        spread=float(out["spread"][0]),
        correlation_dimension=float(out["correlation_dimension"][0]),
        converged=bool(out["converged"][0]), strobe=strobe)


def classify_batch(a, Omega, eta, *, zeta=0.0, a_A=0.0, Omega_A=None, phi_A=0.0, x0=0.0,
                   v0=0.0, n_transient=DEFAULTS["n_transient"],
                   n_record=DEFAULTS["n_record"], strobe_phase=0.0, tol=DEFAULTS["tol"],
                   p_max=DEFAULTS["p_max"], lyap_tol=DEFAULTS["lyap_tol"], threads=None,
                   root_tol=None):
    """Classify many points at once; returns an ``xarray.Dataset`` along ``point``.

    ``response`` is an integer variable with CF ``flag_values``/``flag_meanings``;
    ``a``, ``Omega``, ``eta`` are coordinates along ``point``.  The result is
    the same whatever the number of threads (each point is independent).
    ``zeta``, ``a_A``, ``Omega_A``, ``phi_A`` (broadcast with the others): any
    non-zero ``zeta`` or ``a_A`` runs the extended model for the whole batch
    (:func:`stickslip.damped.classify_batch_extended`, which adds them as
    coordinates).
    """
    import xarray as xr

    if np.any(np.asarray(zeta) != 0) or np.any(np.asarray(a_A) != 0):
        from .damped import classify_batch_extended

        return classify_batch_extended(
            a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A, x0=x0, v0=v0,
            n_transient=n_transient, n_record=n_record, strobe_phase=strobe_phase, tol=tol,
            p_max=p_max, lyap_tol=lyap_tol, threads=threads, root_tol=root_tol)

    from .scenes import PARAM_ATTRS, flag_attrs

    a_, om_, eta_ = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float))
                                          for v in (a, Omega, eta)))
    out, P, r = _run_and_analyse(a_.ravel(), om_.ravel(), eta_.ravel(), x0, v0, n_transient,
                                 n_record, strobe_phase, tol, p_max, lyap_tol, threads,
                                 root_tol)
    from .trajectory import RUN_STATUS

    mult = np.abs(out["multipliers"])
    ds = xr.Dataset(
        {
            "response": ("point", out["response"],
                         flag_attrs(RESPONSES, "long-term response")),
            "period": ("point", out["period"].astype(np.int32),
                       {"long_name": "period in forcing periods (0: not periodic)",
                        "units": "1"}),
            "lyapunov": ("point", out["lyapunov"],
                         {"long_name": "largest Lyapunov exponent of the stroboscopic map "
                                       "(per forcing period)", "units": "1"}),
            "n_stick_per_period": ("point", out["n_stick_per_period"].astype(np.int32),
                                   {"long_name": "stick phases per orbit period",
                                    "units": "1"}),
            "n_reversals_per_period": ("point", out["n_reversals_per_period"].astype(np.int32),
                                       {"long_name": "reversals per orbit period",
                                        "units": "1"}),
            "max_multiplier": ("point", _max_or_nan(mult),
                               {"long_name": "largest |Floquet multiplier| (periodic only)",
                                "units": "1"}),
            "n_distinct": ("point", out["n_distinct"].astype(np.int32),
                           {"long_name": "distinct Poincare points at resolution tol",
                            "units": "1"}),
            "spread": ("point", out["spread"],
                       {"long_name": "extent of the Poincare points", "units": "1"}),
            "correlation_dimension": ("point", out["correlation_dimension"],
                                      {"long_name": "correlation dimension of the Poincare "
                                                    "points", "units": "1"}),
            "converged": ("point", out["converged"].astype(np.int8),
                          flag_attrs({0: "unsettled", 1: "settled"},
                                     "label unchanged from the second half of the record")),
            "max_abs_slide_end_x": ("point", r["final"][:, eng.FINAL_MAX_ABS_SLIDE_END_X],
                                    {"long_name": "largest |x| where a sliding phase ended in "
                                                  "the record (NaN: none)", "units": "1"}),
            "status": ("point", r["status"].astype(np.int8),
                       flag_attrs(RUN_STATUS, "outcome of the run")),
        },
        coords={"point": ("point", np.arange(a_.size), {"long_name": "point index",
                                                         "units": "1"}),
                "a": ("point", a_.ravel(), PARAM_ATTRS["a"]),
                "Omega": ("point", om_.ravel(), PARAM_ATTRS["Omega"]),
                "eta": ("point", eta_.ravel(), PARAM_ATTRS["eta"])},
        attrs={"n_transient": n_transient, "n_record": n_record, "strobe_phase": strobe_phase,
               "tol": tol, "p_max": p_max, "lyap_tol": lyap_tol})
    return ds


def _max_or_nan(mult):
    out = np.full(mult.shape[0], np.nan)
    ok = np.all(np.isfinite(mult), axis=1)
    out[ok] = mult[ok].max(axis=1)
    return out
