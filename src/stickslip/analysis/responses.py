"""What the classifiers share: response labels, the result type, record statistics.

The linear model's classifier (:mod:`stickslip.analysis.classification`, the section
of ``(x, v)``) and the hysteretic spring's
(:mod:`stickslip.analysis.hysteretic_classification`, the section of ``(x, v, z)``)
label a point the same way: the labels and settling codes, the
:class:`Classification` they return, the statistics of a record of section points
(recurrence periods, extent, correlation dimension; any dimension of the points) and
the dataset of :func:`stickslip.classify_batch`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from stickslip.kernels import engine as eng

__all__ = ["RESPONSES", "RESPONSE_CODES", "SETTLED_BY", "SETTLED_CODES", "Classification",
           "LYAPUNOV_START"]

RESPONSES = {0: "stick", 1: "slide", 2: "stick-slip", 3: "quasi-periodic", 4: "chaotic",
             5: "undetermined"}
RESPONSE_CODES = {v: k for k, v in RESPONSES.items()}

#: How a point's response was settled (``converged`` is true for codes 1-4).
SETTLED_BY = {0: "unsettled", 1: "stuck_forever", 2: "recurrence", 3: "newton", 4: "exponents",
              5: "run_failed"}
SETTLED_CODES = {v: k for k, v in SETTLED_BY.items()}


@dataclass
class Classification:
    """What the motion becomes after the transient, and why (see the module docs).

    Periods and exponents are counted in base forcing periods ``T = 2 pi / Omega``;
    the Poincare section is the forcing phase ``strobe_phase`` of :func:`classify`.

    Attributes
    ----------
    a, Omega, eta : float
        The point (the paper's parameters; a :class:`stickslip.System`'s others are
        its own).
    response : str
        One of :data:`RESPONSES`: ``"stick"`` (ends sticking for ever), ``"slide"``
        (periodic, no sticking phase), ``"stick-slip"`` (periodic, with sticking
        phases), ``"quasi-periodic"`` (not periodic, ``lyapunov <= lyap_tol``: see
        the module docs, "Labels"), ``"chaotic"`` (not periodic, ``lyapunov >
        lyap_tol``), ``"undetermined"`` (a run ended on an event or step budget).
    period : int
        The orbit's period in base forcing periods: the smallest ``p <= p_max``
        after which the Poincare points repeat within ``tol`` (or the located
        orbit's minimal period); 1 for ``stick``.  **0 means not periodic** (no such
        ``p``: quasi-periodic, chaotic or undetermined).  With a moving spring
        support it is a multiple of ``forcing_period``.
    lyapunov : float
        Largest Lyapunov exponent of the stroboscopic map, per base period, from the
        exact one-period Jacobians of the last record: ``< 0`` contracting (a stable
        orbit), ``~ 0`` neutral, ``> 0`` chaotic; 0 for ``stick``.
    lyapunov_per_time : float
        The same per unit of dimensionless time ``tau`` (``lyapunov / T``).
    n_stick_per_period, n_reversals_per_period : int
        Stick phases and reversals in one period of the orbit; 0 when not periodic.
    multipliers : numpy.ndarray of complex, shape (2,)
        Floquet multipliers (eigenvalues of the monodromy matrix over ``period``);
        ``max |m| < 1`` is a stable orbit.  **NaN when not periodic** (quasi-periodic,
        chaotic, undetermined: no orbit to take them of); for ``stick`` the sticking
        map's ``1`` and ``0``.  Shape (3,) for a yielding spring, on (x, v, z): an orbit
        with no yield start lists the two of (x, v) at its plastic offset and then the 1
        along the offset, which ``lyapunov`` leaves out
        (:mod:`stickslip.analysis.hysteretic_classification`).
    n_distinct : int
        Distinct Poincare points at resolution ``tol`` times the record's scale
        (about ``period`` for a periodic orbit; about the record's length otherwise).
    spread : float
        Largest extent of the Poincare points along x or v (0 for a fixed point).
    correlation_dimension : float
        Grassberger-Procaccia estimate of the Poincare points' dimension (about 1
        on an invariant curve, fractional for a strange attractor); NaN for
        periodic and stick responses.
    converged : bool
        The response is settled: ``settled_by`` is ``stuck_forever``,
        ``recurrence``, ``newton`` or ``exponents``.  False: the label is the last
        record's verdict, not confirmed within ``max_periods``/``max_events``.
    strobe : xarray.Dataset
        The last record's Poincare points ``x(n)``, ``v(n)`` (and ``z(n)`` for a
        yielding spring; not in the repr).
    periods_simulated : int
        Base forcing periods simulated in all, Newton's runs included.
    settled_by : str
        How the response was settled, one of :data:`SETTLED_BY` (``unsettled``:
        not within the budget; ``run_failed``: a run ended on a budget).
    events_simulated : int
        Events in all the runs.
    forcing_period : int
        The forcing's common period in base periods
        (:attr:`stickslip.System.common_period`): 1 for a fixed spring support,
        ``q`` where ``Omega_A / Omega = p / q`` with ``q <=``
        :data:`~stickslip.model.system.COMMON_PERIOD_MAX` (64).  **0: no common
        period of at most 64 base periods** -- an incommensurate ratio, or a
        commensurate one with a longer period (68/67 included): there is then no
        stroboscopic map, and the response is labelled from one record sampled
        once per base period, without Newton's method (a response repeating only
        after more than ``p_max`` base periods is then not periodic here).
    """

    a: float
    Omega: float
    eta: float
    response: str
    period: int
    lyapunov: float
    lyapunov_per_time: float
    n_stick_per_period: int
    n_reversals_per_period: int
    multipliers: np.ndarray
    n_distinct: int
    spread: float
    correlation_dimension: float
    converged: bool
    strobe: object = field(repr=False, default=None)
    periods_simulated: int = 0
    settled_by: str = "unsettled"
    events_simulated: int = 0
    forcing_period: int = 1


#: Start vector of the tangent iteration (any vector off the maps' kernels).
LYAPUNOV_START = (0.8, 0.6)



def _period(P, scale, tol, p_max):
    """Smallest p <= p_max with |P[n+p] - P[n]| <= tol*scale for all n; 0 if none.

    Compiled (:mod:`stickslip.kernels.recurrence`): each candidate p stops at the first
    sample that breaks it.
    """
    from stickslip.kernels.recurrence import smallest_periods

    thr = np.ascontiguousarray(np.broadcast_to(tol * np.asarray(scale, dtype=np.float64),
                                               P.shape[:1]))
    return smallest_periods(np.ascontiguousarray(P, dtype=np.float64), thr, int(p_max))


def _extent(P):
    """(largest |P|, spread) per record, NaN samples ignored (:mod:`..kernels.recurrence`)."""
    from stickslip.kernels.recurrence import record_extent

    return record_extent(np.ascontiguousarray(P, dtype=np.float64))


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



def _slow_approach(lyap, lam1, lam2, N):
    """Still converging: a contracting record (lambda < 0) whose exponent is the same on
    both halves (within 5 %), or contracts faster than 2 / N per period."""
    steady = np.abs(lam1 - lam2) <= 0.05 * np.abs(lyap)
    return (lyap < 0) & (steady | (lyap < -2.0 / N))


def _approached_period(P, lyap, thr, p_max):
    """The period a slowly converging record ``P`` (N, d) approaches; 0 if none.

    The first p whose recurrence distance is within ``thr`` over the last quarter, or
    shrinks from the first quarter to the last at the rate the exponent ``lyap``
    predicts (within half of it).
    """
    N = P.shape[0]
    q = max(N // 4, 2)
    predicted = lyap * (N - q)
    for p in range(1, min(p_max, q - 1) + 1):
        d = np.max(np.abs(P[p:] - P[:-p]), axis=1)
        early, late = d[:q].max(), d[-q:].max()
        if late <= thr:
            return p  # settled after all at this period
        if late < early and abs(math.log(late / early) - predicted) <= 0.5 * abs(predicted):
            return p
    return 0


def _late_recurrence(P, p, q):
    """max over the last ``q`` samples of |P[n + p] - P[n]| (inf-norm), per point."""
    return np.max(np.abs(P[:, -q:] - P[:, -q - p:-p]), axis=(1, 2))


def _recurrence_shrinks(P, p, scale, tol):
    """Whether |P[n + p] - P[n]| is smaller over the last quarter of the record than over
    the first (by 0.1 %), or already within ``10 tol scale``: the record approaches
    a period-p orbit rather than running on another one (on a periodic record the
    two maxima agree to the tolerance)."""
    n, N = P.shape[:2]
    q = max(N // 4, 2)
    if N - p < 2 * q:
        return np.zeros(n, bool)
    d = np.max(np.abs(P[:, p:] - P[:, :-p]), axis=2)
    early, late = d[:, :q].max(axis=1), d[:, -q:].max(axis=1)
    return (late < (1.0 - 1e-3) * early) | (late <= 10.0 * tol * scale)


def _candidate_period(P, scale, p_max):
    """Period for Newton's method: the smallest p whose late recurrence is within 2.5x the best.

    (For a slowly contracting period-p orbit the late recurrence distances at
    multiples of p grow about linearly with the multiple, so the best is at p or
    a small multiple of it; the divisor check after Newton finds the minimal one.)
    """
    n, N = P.shape[:2]
    q = max(N // 4, 2)
    top = min(p_max, N - q - 1)
    if top < 1:
        return np.zeros(n, dtype=np.int64)
    d = np.stack([_late_recurrence(P, p, q) for p in range(1, top + 1)], axis=1)
    d = np.where(np.isfinite(d), d, np.inf)
    best = d.min(axis=1)
    ok = d <= 2.5 * best[:, None]
    cand = 1 + np.argmax(ok, axis=1)
    cand[~np.isfinite(best) | (best > 0.5 * scale)] = 0  # nowhere near periodic
    return cand



#: classify_batch's plain per-point variables: name -> (dtype, long_name), units "1"
_BATCH_VARIABLES = {
    "period": (np.int32, "period in forcing periods (0: not periodic)"),
    "lyapunov": (None, "largest Lyapunov exponent of the stroboscopic map (per forcing "
                       "period)"),
    "n_stick_per_period": (np.int32, "stick phases per orbit period"),
    "n_reversals_per_period": (np.int32, "reversals per orbit period"),
    "max_multiplier": (None, "largest |Floquet multiplier| (periodic only)"),
    "n_distinct": (np.int32, "distinct Poincare points at resolution tol"),
    "spread": (None, "extent of the Poincare points"),
    "correlation_dimension": (None, "correlation dimension of the Poincare points"),
    "periods_simulated": (np.int32, "forcing periods simulated (Newton runs included)"),
    "events_simulated": (np.int64, "events simulated"),
    "max_abs_slide_end_x": (None, "largest |x| where a sliding phase ended in the last "
                                  "record (NaN: none)"),
}


def _batch_dataset(out, r, a_, om_, eta_):
    """The per-point results of :func:`classify_batch` as a CF-attributed Dataset."""
    import xarray as xr

    from stickslip.model.metadata import PARAM_ATTRS, flag_attrs
    from stickslip.solve.trajectory import RUN_STATUS

    values = {**out, "max_multiplier": _max_or_nan(np.abs(out["multipliers"])),
              "max_abs_slide_end_x": r["final"][:, eng.FINAL_MAX_ABS_SLIDE_END_X]}
    data = {"response": ("point", out["response"], flag_attrs(RESPONSES, "long-term response"))}
    for name, (dtype, long_name) in _BATCH_VARIABLES.items():
        v = values[name] if dtype is None else values[name].astype(dtype)
        data[name] = ("point", v, {"long_name": long_name, "units": "1"})
    data["converged"] = ("point", out["converged"].astype(np.int8),
                         flag_attrs({0: "unsettled", 1: "settled"},
                                    "response settled within the budget"))
    data["settled_by"] = ("point", out["settled_by"].astype(np.int8),
                          flag_attrs(SETTLED_BY, "how the long-term response was settled"))
    data["status"] = ("point", r["status"].astype(np.int8),
                      flag_attrs(RUN_STATUS, "outcome of the last run"))
    order = ["response", "period", "lyapunov", "n_stick_per_period", "n_reversals_per_period",
             "max_multiplier", "n_distinct", "spread", "correlation_dimension", "converged",
             "settled_by", "periods_simulated", "events_simulated", "max_abs_slide_end_x",
             "status"]
    return xr.Dataset(
        {k: data[k] for k in order},
        coords={"point": ("point", np.arange(a_.size), {"long_name": "point index",
                                                         "units": "1"}),
                "a": ("point", a_, PARAM_ATTRS["a"]),
                "Omega": ("point", om_, PARAM_ATTRS["Omega"]),
                "eta": ("point", eta_, PARAM_ATTRS["eta"])})


def _max_or_nan(mult):
    out = np.full(mult.shape[0], np.nan)
    ok = np.all(np.isfinite(mult), axis=1)
    out[ok] = mult[ok].max(axis=1)
    return out
