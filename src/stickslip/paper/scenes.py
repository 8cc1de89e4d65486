"""Datasets of the scenes (a figure or a study): each computes only what its figure needs.

Every builder returns an ``xarray.Dataset`` with CF metadata (``units`` and
``long_name`` on every variable, flags on categorical ones); the pipeline adds
the global provenance attributes and writes it.
"""

from __future__ import annotations


import numpy as np
import xarray as xr

from ..analysis import maps
from stickslip.model.metadata import BOOL_FLAGS, PARAM_ATTRS, flag_attrs  # noqa: F401 (re-exported)

__all__ = ["stick_duration_map", "STICK_START_PHASE", "reference_maps", "bifurcation_chunk",
           "history_dataset", "flag_attrs", "PARAM_ATTRS"]

def _bool_var(dims, values, long_name):
    return (dims, np.asarray(values).astype(np.int8), flag_attrs(BOOL_FLAGS, long_name))


#: Forcing phase at which the sticking phases of Fig. 5 begin (see stick_duration_map).
STICK_START_PHASE = 0.0


def stick_duration_map(alpha_range=(-3.0, 3.0), lam_range=(-1.5, 1.5), n_alpha=601,
                       n_lam=301):
    """Fig. 5 data: sticking duration and region codes over the (alpha, lambda) plane.

    The duration assumes the sticking phase begins at forcing phase
    ``theta0 = 0`` (:data:`STICK_START_PHASE`), where the support passes its
    centre (x_B = 0) moving forwards.  That is the paper's own reading of
    lambda: "C denotes the block position at the beginning of this phase" and
    ``x = x_B + C``, so x_B = 0 at the start; the force needed there is
    ``f_req = lambda``, which makes the start compatible exactly for
    ``|lambda| <= 1`` -- the lateral unshaded bands of the figure.  A start at
    ``theta0 = pi`` (x_B = 0 moving backwards) is the mirror image
    ``alpha -> -alpha``.  In forcing phase the duration depends on
    (alpha, lambda) only; it is stored in forcing periods (divide by Omega
    and multiply by 2 pi for tau).

    Raises
    ------
    ValueError
        If a range is not increasing or a grid has fewer than 2 points.
    """
    for name, rng, n in (("alpha_range", alpha_range, n_alpha), ("lam_range", lam_range, n_lam)):
        if not (float(rng[0]) < float(rng[1])) or int(n) < 2:
            raise ValueError(f"{name} must be increasing and its grid >= 2 points, got "
                             f"{rng}, {n}")
    al = np.linspace(*alpha_range, n_alpha)
    lm = np.linspace(*lam_range, n_lam)
    AL, LM = np.meshgrid(al, lm)
    region = maps.stick_region(AL, LM)
    # with Omega = 1 the closed form returns the duration in forcing phase
    phase = maps.stick_end_time(AL, LM, 1.0, STICK_START_PHASE)
    periods = np.where(np.isfinite(phase), phase / (2.0 * np.pi), np.nan)
    return xr.Dataset(
        {"region": (("lam", "alpha"), region,
                    flag_attrs(maps.STICK_REGIONS, "equation ending a sticking phase")),
         "duration": (("lam", "alpha"), periods,
                      {"long_name": "sticking phase duration started at forcing phase 0, "
                                    "in forcing periods",
                       "units": "1",
                       "comment": "NaN where sticking never ends (region endless) or cannot "
                                  "start (incompatible); tau = 2 pi duration / Omega"})},
        coords={"alpha": ("alpha", al, {"long_name": "force amplitude a(1-Omega^2)",
                                        "units": "1"}),
                "lam": ("lam", lm, {"long_name": "sticking offset C/x_s", "units": "1"})},
        attrs={"start_phase": STICK_START_PHASE})


def reference_maps(a_range, Omega_range, n_a, n_Omega, etas):
    """Fig. 6 data: conditions (11), (12), (17) and the locus (22) on a log grid."""
    a = np.geomspace(*a_range, n_a)
    om = np.geomspace(*Omega_range, n_Omega)
    etas = np.asarray(etas, dtype=float)
    OM, AA = np.meshgrid(om, a)
    gv = maps.g(om)
    sp = maps.sticking_possible(AA, OM)
    ss = np.stack([maps.sticking_stable(AA, OM, e) for e in etas])
    sl = np.stack([maps.sliding_possible(AA, OM, e) for e in etas])
    region = np.stack([maps.response_regions(AA, OM, e) for e in etas])
    locus = np.stack([maps.locus_a(om, e) for e in etas])
    return xr.Dataset(
        {
            "sticking_possible": _bool_var(("a", "Omega"), sp, "endless sticking possible (11)"),
            "sticking_stable": _bool_var(("eta", "a", "Omega"), ss,
                                         "endless sticking stable (12)"),
            "sliding_possible": _bool_var(("eta", "a", "Omega"), sl,
                                          "symmetric sliding cycle possible (17)"),
            "region": (("eta", "a", "Omega"), region,
                       flag_attrs(maps.ANALYTIC_REGIONS, "analytic region of Fig. 6")),
            "g": ("Omega", gv, {"long_name": "g(Omega) of eq. (18)", "units": "1"}),
            "locus_a": (("eta", "Omega"), locus,
                        {"long_name": "a on the locus a Omega^2 = c(eta), eq. (22)",
                         "units": "1"}),
        },
        coords={"a": ("a", a, PARAM_ATTRS["a"]), "Omega": ("Omega", om, PARAM_ATTRS["Omega"]),
                "eta": ("eta", etas, PARAM_ATTRS["eta"])})


def bifurcation_chunk(swept, values, fixed, *, n_transient, n_record, threads=None,
                      max_slide_ends_per_period=64):
    """Slide-end positions of the recorded periods for a chunk of a bifurcation diagram.

    Parameters
    ----------
    swept : {"a", "Omega"}
        The parameter along the diagram's horizontal axis.
    values : array_like
        Its values in this chunk.
    fixed : dict
        The other two of ``a``, ``Omega``, ``eta``.
    """
    from stickslip.solve.sweep import run_sweep

    values = np.asarray(values, dtype=float)
    p = {"a": fixed.get("a"), "Omega": fixed.get("Omega"), "eta": fixed["eta"]}
    p[swept] = values
    res = run_sweep(p["a"], p["Omega"], p["eta"], n_transient=n_transient,
                    n_record=n_record, outputs=("slide_ends",), threads=threads,
                    max_slide_ends_per_period=max_slide_ends_per_period)
    n_se = res["n_slide_ends"]
    width = int(min(max(n_se.max(initial=0), 1), res["slide_x"].shape[1]))
    x = res["slide_x"][:, :width]
    sticks = res["slide_sticks"][:, :width]
    final = res["final"]
    from stickslip.kernels import engine as eng

    # points that stick forever before the window: show where they last stuck
    stuck = (res["status"] == eng.RUN_STUCK_FOREVER) & (n_se == 0)
    x[stuck, 0] = final[stuck, eng.FINAL_LAST_SLIDE_END_X]
    sticks[stuck, 0] = 1
    from stickslip.solve.trajectory import RUN_STATUS

    coords = {swept: (swept, values, PARAM_ATTRS[swept]),
              "slide_end": ("slide_end", np.arange(width),
                            {"long_name": "index of a slide end in the recorded periods",
                             "units": "1"})}
    for k in ("a", "Omega", "eta"):
        if k != swept:
            coords[k] = ((), float(p[k]), PARAM_ATTRS[k])
    ds = xr.Dataset(
        {
            "x_tilde": ((swept, "slide_end"), x,
                        {"long_name": "position x/x_s where a sliding phase ends (v_rel = 0)",
                         "units": "1"}),
            "sticks": ((swept, "slide_end"), sticks,
                       # -1 pads the rows of points with fewer slide ends: declared
                       # as a flag (a _FillValue would turn the int8 codes into floats)
                       flag_attrs({-1: "no_slide_end", 0: "keeps_sliding",
                                   1: "sticking_starts"}, "outcome at the slide end")),
            "n_slide_ends": (swept, n_se.astype(np.int32),
                             {"long_name": "slide ends in the recorded periods",
                              "units": "1"}),
            "status": (swept, res["status"].astype(np.int8),
                       flag_attrs(RUN_STATUS, "outcome of the run")),
        },
        coords=coords,
        attrs={"swept": swept, "n_transient": n_transient, "n_record": n_record,
               "truncated_points": int(res["slide_truncated"].sum())})
    return ds


def history_dataset(a, Omega, eta, *, t_end, dt, x0=0.0, v0=0.0):
    """Dense closed-form samples for Fig. 11-16 (the whole run, 0 to ``t_end``, step ``dt``).

    The scene's defaults for ``t_end`` and ``dt`` live in the registry of scene kinds.
    """
    from stickslip.solve.trajectory import EVENT_KINDS, simulate

    tr = simulate(a, Omega, eta, t_end, x0=x0, v0=v0, dt=dt, outputs=("dense", "events"))
    d = tr.dense
    t = d["t"].values
    ds = xr.Dataset(
        {"x": ("t", d["x"].values, {"long_name": "position x/x_s", "units": "1"}),
         "v": ("t", d["v"].values, {"long_name": "velocity v/(omega x_s)", "units": "1"}),
         "sticking": _bool_var("t", d["sticking"].values, "block sticks to the support"),
         "x_base": ("t", a * np.sin(Omega * t), {"long_name": "support position x_B/x_s",
                                                  "units": "1"}),
         "v_base": ("t", a * Omega * np.cos(Omega * t),
                    {"long_name": "support velocity", "units": "1"}),
         "event_t": ("event", tr.events["t"], {"long_name": "event time", "units": "1"}),
         "event_kind": ("event", tr.events["code"],
                        flag_attrs(EVENT_KINDS, "event kind"))},
        coords={"t": ("t", t, {"long_name": "dimensionless time tau = omega t", "units": "1"}),
                "a": ((), float(a), PARAM_ATTRS["a"]),
                "Omega": ((), float(Omega), PARAM_ATTRS["Omega"]),
                "eta": ((), float(eta), PARAM_ATTRS["eta"])},
        attrs={"a": float(a), "Omega": float(Omega), "eta": float(eta),
               "stuck_forever": int(tr.stuck_forever)})
    return ds
