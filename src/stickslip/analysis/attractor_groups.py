"""What the attractor analyses share: start grids, grouping starts into attractors, the dataset.

:func:`stickslip.attractors` groups the settled starts of one parameter point into
distinct attractors (the rules are in :mod:`stickslip.analysis.basins`), for the
linear spring on the section of ``(x, v)`` and for the hysteretic spring on that of
``(x, v, z)`` (:mod:`stickslip.analysis.hysteretic_basins`): the grid of starts, the
grouping (of section points of any dimension) and the dataset of attractors and
basins live here.
"""

from __future__ import annotations

import numpy as np

from stickslip.model.params import ParameterError

from .responses import RESPONSE_CODES, RESPONSES, SETTLED_BY

ATTRACTOR_DEFAULTS = {
    "ics": (np.linspace(-4.0, 4.0, 9), np.linspace(-4.0, 4.0, 9)),
    "match_tol": 1e-3,  # relative to 1 + max|P|; orbits are located to ~tol / (1 - |mu|)
    "cloud_cover": 0.9,
    "cloud_radius": 0.05,
}


def _ic_grid(ics):
    if ics is None:
        ics = ATTRACTOR_DEFAULTS["ics"]
    try:
        xs, vs = (np.atleast_1d(np.asarray(q, dtype=float)) for q in ics)
    except (TypeError, ValueError) as err:
        raise ParameterError("ics must be a pair (x0 values, v0 values) of 1-D arrays") from err
    if xs.ndim != 1 or vs.ndim != 1 or xs.size < 1 or vs.size < 1:
        raise ParameterError("ics must be a pair (x0 values, v0 values) of 1-D arrays")
    if not (np.all(np.isfinite(xs)) and np.all(np.isfinite(vs))):
        raise ParameterError("ics must be finite")
    return xs, vs


def _same_cloud(A, B, cover, radius):
    ext = max(np.ptp(A, axis=0).max(), np.ptp(B, axis=0).max(), 1e-12)
    d = np.sqrt(((A[:, None, :] - B[None, :, :]) ** 2).sum(-1))
    r = radius * ext
    return (d.min(axis=1) <= r).mean() >= cover and (d.min(axis=0) <= r).mean() >= cover


def _group(out, P, pts, sel, match_tol, cover, radius):
    """Attractor ids (-1: unsettled) of the starts ``sel`` of one parameter point.

    Returns ``(ids, reps)`` with ``reps`` the index (into ``out``) of each
    attractor's first member.
    """
    ids = np.full(sel.size, -1, dtype=np.int64)
    reps = []
    for k, i in enumerate(sel):
        if not out["converged"][i]:
            continue
        lab = out["response"][i]
        for aid, j in enumerate(reps):
            if out["response"][j] != lab:
                continue
            if lab == RESPONSE_CODES["stick"]:
                same = True
            elif pts[i] is not None and pts[j] is not None:
                if len(pts[i]) != len(pts[j]):
                    continue
                scale = 1.0 + max(np.abs(pts[i]).max(), np.abs(pts[j]).max())
                d = np.abs(pts[i][:, None, :] - pts[j][None, :, :]).max(-1)
                same = d.min(axis=1).max() <= match_tol * scale
            elif pts[i] is None and pts[j] is None:
                same = _same_cloud(P[i], P[j], cover, radius)
            else:
                same = False
            if same:
                ids[k] = aid
                break
        else:
            ids[k] = len(reps)
            reps.append(i)
    return ids, reps


def _detail_dataset(a, Omega, eta, xs, vs, out, P, pts, ids, reps, match_tol, explicit):
    import xarray as xr

    from stickslip.model.metadata import PARAM_ATTRS, flag_attrs

    n = len(reps)
    resp = out["response"][reps].astype(np.int8) if n else np.zeros(0, np.int8)
    per = out["period"][reps].astype(np.int32) if n else np.zeros(0, np.int32)
    xr_, vr_ = np.full(n, np.nan), np.full(n, np.nan)
    for k, j in enumerate(reps):
        src = pts[j] if pts[j] is not None else P[j]
        xr_[k], vr_[k] = (src[-1] if pts[j] is None else src[0])[:2]
    mult = np.abs(out["multipliers"][reps]) if n else np.zeros((0, 2))
    with np.errstate(invalid="ignore"):
        mmax = np.where(np.all(np.isfinite(mult), axis=1), np.nanmax(
            np.where(np.isfinite(mult), mult, -1.0), axis=1), np.nan) if n else np.zeros(0)
    size = np.array([(ids == k).sum() for k in range(n)], dtype=np.int32)
    names = {-1: "unsettled"}
    for k in range(n):
        lab = RESPONSES[int(resp[k])].replace("-", "_")
        names[k] = f"attractor_{k}_{lab}" + (f"_p{per[k]}" if per[k] > 0 and lab != "stick"
                                             else "")
    if explicit:
        shape, dims = (xs.size,), ("start",)
        start_coords = {"start": ("start", np.arange(xs.size), {"long_name": "start index",
                                                                 "units": "1"}),
                        "x0": ("start", xs, {"long_name": "initial position at forcing "
                                                          "phase 0", "units": "1"}),
                        "v0": ("start", vs, {"long_name": "initial velocity at forcing "
                                                          "phase 0", "units": "1"})}
    else:
        shape, dims = (vs.size, xs.size), ("v0", "x0")
        start_coords = {"x0": ("x0", xs, {"long_name": "initial position at forcing phase 0",
                                          "units": "1"}),
                        "v0": ("v0", vs, {"long_name": "initial velocity at forcing phase 0",
                                          "units": "1"})}
    basin = ids.reshape(shape).astype(np.int16)
    battrs = {"long_name": "attractor reached from the start (id along attractor)",
              "flag_values": np.array(sorted(names), dtype=np.int16),
              "flag_meanings": " ".join(names[k] for k in sorted(names)), "units": "1"}
    ds = xr.Dataset(
        {
            "attractor_response": ("attractor", resp, flag_attrs(RESPONSES, "long-term "
                                                                            "response")),
            "attractor_period": ("attractor", per, {"long_name": "period in forcing periods "
                                                                  "(0: not periodic)",
                                                     "units": "1"}),
            "attractor_x": ("attractor", xr_, {"long_name": "representative position at "
                                                            "forcing phase 0", "units": "1"}),
            "attractor_v": ("attractor", vr_, {"long_name": "representative velocity at "
                                                            "forcing phase 0", "units": "1"}),
            "attractor_max_multiplier": ("attractor", mmax,
                                         {"long_name": "largest |Floquet multiplier| "
                                                       "(periodic only)", "units": "1"}),
            "attractor_lyapunov": ("attractor", out["lyapunov"][reps] if n else np.zeros(0),
                                   {"long_name": "largest Lyapunov exponent per forcing "
                                                 "period", "units": "1"}),
            "basin_size": ("attractor", size, {"long_name": "starts on the grid reaching it",
                                               "units": "1"}),
            "basin": (dims, basin, battrs),
            "response": (dims, out["response"].reshape(shape).astype(np.int8),
                         flag_attrs(RESPONSES, "long-term response from the start")),
            "settled_by": (dims, out["settled_by"].reshape(shape).astype(np.int8),
                           flag_attrs(SETTLED_BY, "how the response was settled")),
            "periods_simulated": (dims,
                                  out["periods_simulated"].reshape(shape).astype(np.int32),
                                  {"long_name": "forcing periods simulated", "units": "1"}),
        },
        coords={"attractor": ("attractor", np.arange(n, dtype=np.int16),
                              {"long_name": "attractor id", "units": "1"}),
                **start_coords,
                "a": ((), float(a), PARAM_ATTRS["a"]),
                "Omega": ((), float(Omega), PARAM_ATTRS["Omega"]),
                "eta": ((), float(eta), PARAM_ATTRS["eta"])},
        attrs={"match_tol": float(match_tol), "n_attractors": int(n)})
    return ds
