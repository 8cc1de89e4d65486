"""The paper's future work, a hysteretic spring: a map of settled responses over (u_y, Omega).

For the block on a bilinear hysteretic spring (``docs/physics.md``) at fixed
``(a, eta, zeta, alpha, z0)``, each point of a grid over the yield displacement
``u_y`` and the frequency ratio ``Omega`` is run exactly by the engine that takes the
system as data (``docs/engine.md``) from rest for ``n_transient`` forcing periods,
then recorded for ``n_record``.  Four measures of the settled response, none of which
needs an exponent:

* ``period``: the smallest ``p <= p_max`` at which the section at forcing phase 0,
  the points ``(x, v, z)``, repeats over the whole record (0: none within it);
* ``yields_per_period``: yield starts of the spring per forcing period;
* ``stick_fraction``: the fraction of the recorded time the block sticks to B
  (exact, from the events);
* ``peak_abs_x``: the largest ``|x|`` over the record, at its events and samples.

:func:`hysteretic_response_points` computes flat points (one chunk of the
pipeline's grid), :func:`hysteretic_map_from_points` reshapes them to the grid,
:func:`hysteretic_response_map` does both, :func:`plot_hysteretic_response_map`
draws the period map with a categorical colour bar.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError

__all__ = ["hysteretic_response_points", "hysteretic_map_from_points",
           "hysteretic_response_map", "plot_hysteretic_response_map", "period_flags",
           "MAP_DEFAULTS", "P_MAX_LIMIT"]

#: Defaults of the map's run: forcing periods, the largest period looked for, the
#: section's tolerance (relative to 1 + max |(x, v, z)|, as the classifier's) and the
#: samples per unit of tau for the peak of |x|.
MAP_DEFAULTS = {"n_transient": 200, "n_record": 32, "p_max": 8, "tol": 1e-7,
                "samples_per_tau": 16}
#: The largest p_max (the period's flags are int8).
P_MAX_LIMIT = 64
#: the period's codes besides 1 ... p_max
RUN_FAILED, NOT_PERIODIC = -1, 0

_MEASURES = ("period", "yields_per_period", "stick_fraction", "peak_abs_x", "status")
_CLASSIFIED = ("response", "lyapunov")  # with exponents=True
_AXES = {"u_y": {"long_name": "yield displacement u_y/x_s", "units": "1"},
         "Omega": {"long_name": "frequency ratio omega_b/omega", "units": "1"}}


def period_flags(p_max):
    """``{code: meaning}`` of the ``period`` variable: -1 failed run, 0 none, 1 ... p_max."""
    flags = {RUN_FAILED: "run_failed", NOT_PERIODIC: "none"}
    flags.update({p: f"period_{p}" for p in range(1, int(p_max) + 1)})
    return flags


def _check_run(n_transient, n_record, p_max, tol, samples_per_tau):
    """Refuse run settings outside their ranges (one line naming the setting)."""
    if not (isinstance(p_max, (int, np.integer)) and 1 <= p_max <= P_MAX_LIMIT):
        raise ParameterError(f"p_max must be an integer in [1, {P_MAX_LIMIT}], got {p_max!r}")
    if not (isinstance(n_transient, (int, np.integer)) and n_transient >= 0):
        raise ParameterError(f"n_transient must be an integer >= 0, got {n_transient!r}")
    if not (isinstance(n_record, (int, np.integer)) and n_record >= 2 * p_max):
        raise ParameterError(f"n_record must be an integer >= 2 p_max = {2 * p_max} (each "
                             f"period confirmed over p_max samples at least), got "
                             f"{n_record!r}")
    if not (isinstance(tol, (int, float)) and 0.0 < tol < 1.0):
        raise ParameterError(f"tol must be in (0, 1), got {tol!r}")
    if not (isinstance(samples_per_tau, (int, float)) and 1.0 <= samples_per_tau <= 1e4):
        raise ParameterError(f"samples_per_tau must be in [1, 1e4], got {samples_per_tau!r}")


def _stick_time(ev, t0, t1, stuck_at_end):
    """Time in [t0, t1] spent sticking, from the stick starts and ends in the window.

    The block sticks at ``t0`` iff the first of them is a stick end (or, with none in
    the window, iff it sticks at the end).
    """
    toggles = ev[(ev["kind"] == "stick_start") | (ev["kind"] == "stick_end")]
    sticking = (toggles["kind"][0] == "stick_end") if toggles.size else bool(stuck_at_end)
    total, since = 0.0, t0
    for t, kind in zip(toggles["t"], toggles["kind"]):
        if sticking and kind == "stick_end":
            total += t - since
        if kind == "stick_start":
            since = t
        sticking = kind == "stick_start"
    return total + (t1 - since if sticking else 0.0)


def _section_period(strobe, p_max, tol):
    """Smallest period of the section (x, v, z) within the record (0: none)."""
    from stickslip.kernels.recurrence import smallest_periods

    cols = [strobe["x"], strobe["v"]] + ([strobe["z"]] if "z" in strobe else [])
    P = np.ascontiguousarray(np.stack(cols, axis=-1)[None], dtype=np.float64)
    thr = np.array([tol * (1.0 + np.max(np.abs(P)))])
    return int(smallest_periods(P, thr, int(p_max))[0])


def _one_point(system, n_transient, n_record, p_max, tol, samples_per_tau):
    """The four measures and the run status of one system (NaN and -1 if it failed)."""
    from stickslip.solve.trajectory import RUN_STATUS, SimulationError, simulate

    codes = {v: c for c, v in RUN_STATUS.items()}
    T = 2 * math.pi / system.Omega
    t0, t1 = n_transient * T, (n_transient + n_record) * T
    try:
        tr = simulate(system, t1, transient=t0, strobe_phase=0.0,
                      dt=1.0 / samples_per_tau, outputs={"events", "strobe", "dense"},
                      as_xarray=False)
    except SimulationError as exc:
        failed = "event_budget_exhausted" if "budget" in str(exc) else "degenerate"
        return RUN_FAILED, math.nan, math.nan, math.nan, codes[failed]
    ev = tr.events
    yields = np.count_nonzero(ev["kind"] == "yield_start") / n_record
    frac = _stick_time(ev, t0, t1, tr.final_state["phase"] == "stick") / (t1 - t0)
    peak = max(np.max(np.abs(tr.dense["x"]), initial=0.0),
               np.max(np.abs(ev["x"]), initial=0.0), np.max(np.abs(tr.strobe["x"])))
    period = _section_period(tr.strobe, p_max, tol)
    return period, yields, min(frac, 1.0), peak, codes[tr.status]


def _point_attrs(p_max):
    from stickslip.model.metadata import flag_attrs
    from stickslip.solve.trajectory import RUN_STATUS

    return {
        "period": flag_attrs(period_flags(p_max), "smallest period of the section (x, v, z) "
                             "at forcing phase 0 within the record, in forcing periods"),
        "yields_per_period": {"long_name": "yield starts of the spring per forcing period "
                                           "in the record", "units": "1"},
        "stick_fraction": {"long_name": "fraction of the recorded time the block sticks "
                                        "to B", "units": "1", "valid_range": [0.0, 1.0]},
        "peak_abs_x": {"long_name": "largest |x|/x_s in the record (at its events and at "
                                    "samples every 1/samples_per_tau)", "units": "1"},
        "status": flag_attrs(RUN_STATUS, "outcome of the run"),
    }


def hysteretic_response_points(u_y, Omega, *, a=10.0, eta=1 / 3, zeta=0.0, alpha=0.1,
                               z0=0.0, n_transient=MAP_DEFAULTS["n_transient"],
                               n_record=MAP_DEFAULTS["n_record"], p_max=MAP_DEFAULTS["p_max"],
                               tol=MAP_DEFAULTS["tol"],
                               samples_per_tau=MAP_DEFAULTS["samples_per_tau"],
                               exponents=False, max_periods=5000, progress=None):
    """The settled response of flat points ``(u_y[i], Omega[i])``, along ``point``.

    Parameters
    ----------
    u_y, Omega : array_like
        Yield displacement (``> 0``, in x_s) and frequency ratio of each point
        (broadcast together).
    a, eta, zeta, alpha, z0 : float
        The rest of the model (:class:`stickslip.System`); every run starts at
        ``x = v = 0`` with ``z = z0``.
    n_transient, n_record : int
        Forcing periods run before recording, and recorded (``n_record >= 2 p_max``).
    p_max : int
        The largest period looked for, in ``[1, 64]``.
    tol : float
        The section repeats when every sample is within ``tol (1 + max |(x, v, z)|)``
        of the one ``p`` periods later.
    samples_per_tau : float
        Samples of ``x`` per unit of tau for the peak (``>= 1``): it is the largest
        ``|x|`` at the events and samples, so it errs low by at most
        ``max |x''| / (8 samples_per_tau^2)``.
    exponents : bool
        Also classify every point (:func:`stickslip.classify_batch` on the section of
        ``(x, v, z)``: the same start and transient, at least 16 recorded periods,
        settled within ``max_periods``): its long-term response and largest exponent.
    max_periods : int
        The classifier's budget of forcing periods per point.
    progress : callable, optional
        Called with the number of points done after each point.

    Returns
    -------
    xarray.Dataset
        ``period`` (CF flags: -1 run failed, 0 none, 1 ... p_max), ``yields_per_period``,
        ``stick_fraction``, ``peak_abs_x`` (NaN where the run failed) and ``status``
        along ``point``, with the coordinates ``u_y`` and ``Omega``; with
        ``exponents``, also ``response`` (CF flags) and ``lyapunov`` (per forcing period).

    Raises
    ------
    ParameterError
        A model parameter or a run setting out of its range (named, before any run).
    """
    import xarray as xr

    from stickslip.model.system import System

    _check_run(n_transient, n_record, p_max, tol, samples_per_tau)
    u_y, Omega = (np.ravel(v) for v in np.broadcast_arrays(
        np.asarray(u_y, dtype=float), np.asarray(Omega, dtype=float)))
    systems = [System(a, om, eta, zeta=zeta, alpha=alpha, u_y=uy, z0=z0)
               for uy, om in zip(u_y, Omega)]  # every point checked before any run
    out = {"period": np.zeros(u_y.size, dtype=np.int8), "status": np.zeros(u_y.size, np.int8),
           **{k: np.zeros(u_y.size) for k in ("yields_per_period", "stick_fraction",
                                               "peak_abs_x")}}
    for i, system in enumerate(systems):
        values = _one_point(system, n_transient, n_record, p_max, tol, samples_per_tau)
        for name, value in zip(_MEASURES, values):
            out[name][i] = value
        if progress is not None:
            progress(i + 1)
    attrs = _point_attrs(p_max)
    ds = xr.Dataset({k: ("point", out[k], attrs[k]) for k in _MEASURES},
                    coords={"u_y": ("point", u_y, _AXES["u_y"]),
                            "Omega": ("point", Omega, _AXES["Omega"])},
                    attrs=_run_attrs(a, eta, zeta, alpha, z0, n_transient, n_record,
                                     p_max, tol, samples_per_tau))
    if exponents:
        ds = ds.assign(_classified_points(u_y, Omega, a, eta, zeta, alpha, z0, n_transient,
                                          n_record, max_periods))
    return ds


def _classified_points(u_y, Omega, a, eta, zeta, alpha, z0, n_transient, n_record,
                       max_periods):
    """The classifier's response and largest exponent of each point (along ``point``)."""
    from stickslip.analysis.classification import classify_batch

    from .hysteretic import CLASSIFY_MIN_RECORD

    c = classify_batch(a, Omega, eta, zeta=zeta, alpha=alpha, u_y=u_y, z0=z0,
                       n_transient=int(n_transient),
                       n_record=max(int(n_record), CLASSIFY_MIN_RECORD),
                       max_periods=int(max_periods), threads=1)
    return {k: ("point", c[k].values, dict(c[k].attrs)) for k in _CLASSIFIED}


def _run_attrs(a, eta, zeta, alpha, z0, n_transient, n_record, p_max, tol, samples_per_tau):
    return {"a": float(a), "eta": float(eta), "zeta": float(zeta), "alpha": float(alpha),
            "z0": float(z0), "n_transient": int(n_transient), "n_record": int(n_record),
            "p_max": int(p_max), "tol": float(tol), "samples_per_tau": float(samples_per_tau),
            "spring": "bilinear hysteretic"}


def hysteretic_map_from_points(ds, u_y, Omega):
    """Reshape flat points (``meshgrid(u_y, Omega, indexing="ij")`` order) to (u_y, Omega).

    Raises
    ------
    ParameterError
        If ``ds`` does not hold ``u_y.size * Omega.size`` points on that grid.
    """
    import xarray as xr

    u_y = np.asarray(u_y, dtype=float)
    Omega = np.asarray(Omega, dtype=float)
    shape = (u_y.size, Omega.size)
    UY, OM = np.meshgrid(u_y, Omega, indexing="ij")
    if (ds.sizes.get("point") != UY.size
            or not np.array_equal(np.asarray(ds["u_y"].values), UY.ravel())
            or not np.array_equal(np.asarray(ds["Omega"].values), OM.ravel())):
        raise ParameterError(f"the points are not the {shape[0]} x {shape[1]} grid of "
                             f"(u_y, Omega) in meshgrid order")
    data = {k: (("u_y", "Omega"), np.asarray(ds[k].values).reshape(shape), dict(ds[k].attrs))
            for k in _MEASURES + _CLASSIFIED if k in ds}
    return xr.Dataset(data, coords={"u_y": ("u_y", u_y, _AXES["u_y"]),
                                    "Omega": ("Omega", Omega, _AXES["Omega"])},
                      attrs={k: ds.attrs[k] for k in ds.attrs if k in _RUN_KEYS})


_RUN_KEYS = ("a", "eta", "zeta", "alpha", "z0", "n_transient", "n_record", "p_max", "tol",
             "samples_per_tau", "spring")


def hysteretic_response_map(u_y, Omega, **kw):
    """The settled response over the grid ``u_y`` x ``Omega`` (both 1-D).

    Keywords as :func:`hysteretic_response_points`; returns its variables over
    ``(u_y, Omega)``.

    Raises
    ------
    ParameterError
        As :func:`hysteretic_response_points`.
    """
    u_y = np.atleast_1d(np.asarray(u_y, dtype=float))
    Omega = np.atleast_1d(np.asarray(Omega, dtype=float))
    UY, OM = np.meshgrid(u_y, Omega, indexing="ij")
    return hysteretic_map_from_points(hysteretic_response_points(UY.ravel(), OM.ravel(), **kw),
                                      u_y, Omega)


#: failed runs black, no period dark grey, then period 1 pale (most of the map), 2, 3, ...
_FAILED_COLOUR, _NONE_COLOUR = "#000000", "#777777"
_LAM_SPAN = 0.5  # the exponent's colour scale, per forcing period
_PERIOD_COLOURS = ["#f7e7b4", "#f4a6c6", "#1f5fbf", "#2ca02c", "#ff7f0e", "#9467bd",
                   "#8c564b", "#17becf", "#bcbd22", "#d62728"]


def plot_hysteretic_response_map(ds):
    """The period map over (Omega, u_y) with a categorical colour bar; yields beside it.

    Left: the section's smallest period, one colour per category present (none: dark
    grey, failed runs: black); then yield starts per forcing period; where the dataset
    has it (``exponents``), the largest Lyapunov exponent.  ``u_y`` on a log axis.
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.ticker import FuncFormatter

    from .plotting import _edges, _plt

    plt = _plt()
    per = ds["period"]
    flags = dict(zip((int(v) for v in per.attrs["flag_values"]),
                     per.attrs["flag_meanings"].split()))
    codes = sorted(flags)
    colours = {c: (_NONE_COLOUR if c == NOT_PERIODIC else _FAILED_COLOUR if c == RUN_FAILED
                   else _PERIOD_COLOURS[(c - 1) % len(_PERIOD_COLOURS)]) for c in codes}
    present = [c for c in codes if np.any(per.values == c)] or [NOT_PERIODIC]
    cmap = ListedColormap([colours[c] for c in present])
    norm = BoundaryNorm(np.arange(len(present) + 1) - 0.5, cmap.N)
    om, uy = ds["Omega"].values, ds["u_y"].values
    xe, ye = _edges(om, False, inside=True), _edges(uy, True, inside=True)
    n_panels = 3 if "lyapunov" in ds else 2
    fig, axes = plt.subplots(1, n_panels, figsize=(4.2 * n_panels, 3.4), sharey=True)
    mesh = axes[0].pcolormesh(xe, ye, np.searchsorted(present, per.values), cmap=cmap,
                              norm=norm, edgecolors="face", rasterized=True)
    bar = fig.colorbar(mesh, ax=axes[0], ticks=np.arange(len(present)))
    bar.ax.set_yticklabels([flags[c].replace("period_", "") for c in present], fontsize=7)
    bar.set_label("period of the section (forcing periods)", fontsize=8)
    ym = axes[1].pcolormesh(xe, ye, ds["yields_per_period"].values, cmap="viridis",
                            rasterized=True)
    fig.colorbar(ym, ax=axes[1]).set_label("yield starts / forcing period", fontsize=8)
    if n_panels == 3:
        lam = ds["lyapunov"].values
        # -inf (an exact zero multiplier) and below: the end of the scale; 0 is white
        lm = axes[2].pcolormesh(xe, ye, np.where(np.isnan(lam), np.nan,
                                                 np.clip(lam, -_LAM_SPAN, _LAM_SPAN)),
                                cmap="RdBu_r", vmin=-_LAM_SPAN, vmax=_LAM_SPAN,
                                rasterized=True)
        fig.colorbar(lm, ax=axes[2], extend="both").set_label(
            r"largest exponent $\lambda_{max}$ / forcing period", fontsize=8)
    ticks = [t * 10.0 ** k for k in range(-3, 4) for t in (1, 2, 5)
             if uy.min() <= t * 10.0 ** k <= uy.max()]
    for ax in axes:
        ax.set_yscale("log")
        ax.set_yticks(ticks)
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: ""))
        ax.set_xlabel(r"$\Omega$")
    axes[0].set_ylabel(r"$u_y/x_s$")
    fig.suptitle(rf"bilinear hysteretic spring: a = {ds.attrs['a']:g}, "
                 rf"$\eta$ = {ds.attrs['eta']:.3g}, $\alpha$ = {ds.attrs['alpha']:g}, "
                 rf"$\zeta$ = {ds.attrs['zeta']:g}, from rest ($z_0$ = {ds.attrs['z0']:g})",
                 fontsize=9)
    return fig
