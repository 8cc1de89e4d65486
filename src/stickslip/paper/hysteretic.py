"""The paper's future work, a hysteretic spring: bifurcation diagrams of the yielding block.

The layout of :func:`stickslip.paper.scenes.bifurcation_chunk` (Fig. 7: the positions
``x~`` where sliding phases end in the recorded periods, red where the block keeps
sliding, blue where it sticks) against ``Omega``, ``u_y``, ``alpha`` or the initial
plastic state ``z0``, for the block on a bilinear hysteretic spring (``docs/physics.md``),
run exactly by the engine that takes the system as data (``docs/engine.md``).  Each
point also counts the yield starts of its recorded periods, which tells where the spring
takes part.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError

__all__ = ["hysteretic_bifurcation", "plot_hysteretic_bifurcation", "HYSTERETIC_SWEPT",
           "CLASSIFY_MIN_RECORD", "CLASSIFY_MAX_PERIODS"]

#: The fewest recorded periods the classification of a diagram's point uses, and its
#: default budget of forcing periods per point.
CLASSIFY_MIN_RECORD = 16
CLASSIFY_MAX_PERIODS = 5000

#: The parameters a hysteretic bifurcation diagram can sweep, with their CF attributes.
HYSTERETIC_SWEPT = {
    "Omega": {"long_name": "frequency ratio omega_b/omega", "units": "1"},
    "u_y": {"long_name": "yield displacement u_y/x_s", "units": "1"},
    "alpha": {"long_name": "post-yield stiffness ratio", "units": "1"},
    "z0": {"long_name": "initial state z(0)/x_s of the elasto-plastic part", "units": "1"},
}


def hysteretic_bifurcation(swept, values, *, a=10.0, Omega=0.6, eta=1 / 3, zeta=0.0,
                           alpha=0.1, u_y=1.0, z0=0.0, n_transient=200, n_record=40,
                           max_slide_ends_per_period=64, exponents=True,
                           max_periods=CLASSIFY_MAX_PERIODS, progress=None):
    """Slide-end positions of the recorded periods against ``swept``, the spring yielding.

    Parameters
    ----------
    swept : {"Omega", "u_y", "alpha", "z0"}
        The parameter along the horizontal axis; ``values`` its values (the keyword of
        the same name is then ignored).
    a, Omega, eta, zeta, alpha, u_y : float
        The block (:class:`stickslip.System`).
    z0 : float
        The elasto-plastic part's state at tau = 0 (``|z0| <= u_y``); every point starts
        at ``x = v = 0``.
    n_transient, n_record : int
        Forcing periods run before recording, and recorded.
    max_slide_ends_per_period : int
        Slide ends kept per recorded period (the rest are counted, not stored).
    exponents : bool
        Also classify every point (:func:`stickslip.classify_batch` on the section of
        ``(x, v, z)``, from the same start, ``n_transient`` periods and at least
        :data:`CLASSIFY_MIN_RECORD` recorded, settled within ``max_periods``): its
        long-term response and largest Lyapunov exponent.
    max_periods : int
        The classifier's budget of forcing periods per point.
    progress : callable, optional
        Called with the number of points done after each point.

    Returns
    -------
    xarray.Dataset
        ``x_tilde(swept, slide_end)``, ``sticks(swept, slide_end)`` (flags, -1 fill),
        ``n_slide_ends(swept)``, ``n_yield_starts(swept)``, ``status(swept)``; with
        ``exponents``, ``response(swept)`` (CF flags), ``lyapunov(swept)`` (per forcing
        period) and ``period(swept)`` (the classifier's, 0: not periodic).

    Raises
    ------
    ParameterError
        An unknown ``swept``, run lengths below 1, or a model parameter out of range
        (named, before any run).
    """
    import xarray as xr

    from stickslip.model.metadata import flag_attrs
    from stickslip.model.system import System
    from stickslip.solve.trajectory import RUN_STATUS, simulate

    if swept not in HYSTERETIC_SWEPT:
        raise ParameterError(f"swept must be one of {sorted(HYSTERETIC_SWEPT)}, got {swept!r}")
    if int(n_transient) < 0 or int(n_record) < 1:
        raise ParameterError(f"n_transient must be >= 0 and n_record >= 1, got "
                             f"{n_transient!r}, {n_record!r}")
    values = np.atleast_1d(np.asarray(values, dtype=float))
    base = {"a": a, "Omega": Omega, "eta": eta, "zeta": zeta, "alpha": alpha, "u_y": u_y,
            "z0": z0}
    systems = [System(**{**base, swept: float(v)}) for v in values]  # all checked first
    cap = max_slide_ends_per_period * int(n_record)
    x = np.full((values.size, cap), np.nan)
    sticks = np.full((values.size, cap), -1, dtype=np.int8)
    n_se = np.zeros(values.size, dtype=np.int32)
    n_ys = np.zeros(values.size, dtype=np.int32)
    status = np.zeros(values.size, dtype=np.int8)
    for i, system in enumerate(systems):
        period = 2 * math.pi / system.Omega
        tr = simulate(system, (n_transient + n_record) * period,
                      transient=n_transient * period, outputs={"events"})
        ev = tr.events
        ends = ev[(ev["kind"] == "stick_start") | (ev["kind"] == "reversal")]
        n_se[i] = ends.size
        k = min(ends.size, cap)
        x[i, :k] = ends["x"][:k]
        sticks[i, :k] = ends["kind"][:k] == "stick_start"
        n_ys[i] = int(np.count_nonzero(ev["kind"] == "yield_start"))
        status[i] = {v: c for c, v in RUN_STATUS.items()}[tr.status]
        if progress is not None:
            progress(i + 1)
    width = int(min(max(n_se.max(initial=0), 1), cap))
    coords = {swept: (swept, values, HYSTERETIC_SWEPT[swept]),
              "slide_end": ("slide_end", np.arange(width),
                            {"long_name": "index of a slide end in the recorded periods",
                             "units": "1"})}
    for name, value in base.items():
        if name != swept:
            coords[name] = ((), float(value), {"long_name": name, "units": "1"})
    ds = xr.Dataset(
        {
            "x_tilde": ((swept, "slide_end"), x[:, :width],
                        {"long_name": "position x/x_s where a sliding phase ends (v_rel = 0)",
                         "units": "1"}),
            "sticks": ((swept, "slide_end"), sticks[:, :width],
                       flag_attrs({-1: "no_slide_end", 0: "keeps_sliding",
                                   1: "sticking_starts"}, "outcome at the slide end")),
            "n_slide_ends": (swept, n_se, {"long_name": "slide ends in the recorded periods",
                                           "units": "1"}),
            "n_yield_starts": (swept, n_ys,
                               {"long_name": "yield starts of the spring in the recorded "
                                             "periods", "units": "1"}),
            "status": (swept, status, flag_attrs(RUN_STATUS, "outcome of the run")),
        },
        coords=coords,
        attrs={"swept": swept, "n_transient": int(n_transient), "n_record": int(n_record),
               "spring": "bilinear hysteretic"})
    if exponents:
        ds = ds.assign(_classified(swept, values, base, n_transient, n_record, max_periods))
    return ds


def _classified(swept, values, base, n_transient, n_record, max_periods):
    """The classifier's response, largest exponent and period of each point (1-D arrays)."""
    from stickslip.analysis.classification import classify_batch

    kw = {k: (values if k == swept else v) for k, v in base.items()}
    c = classify_batch(kw.pop("a"), kw.pop("Omega"), kw.pop("eta"), **kw,
                       n_transient=int(n_transient),
                       n_record=max(int(n_record), CLASSIFY_MIN_RECORD),
                       max_periods=int(max_periods), threads=1)
    return {name: (swept, c[name].values, dict(c[name].attrs))
            for name in ("response", "lyapunov", "period")}


def plot_hysteretic_bifurcation(ds, ax=None):
    """Fig. 7's layout for the yielding spring: red keeps sliding, blue sticking starts.

    Under the diagram, where the dataset has them (``exponents``): a strip of the
    classified response and the largest Lyapunov exponent; at the bottom the yield
    starts per recorded period.
    """
    from .plotting import BLUE, GREY, RED, _plt, _response_strip

    plt = _plt()
    swept = ds.attrs["swept"]
    p = ds[swept].values
    xt = ds.x_tilde.values
    st = ds.sticks.values
    pp = np.broadcast_to(p[:, None], xt.shape)
    ok = np.isfinite(xt)
    strips = "lyapunov" in ds and "response" in ds
    ratios = [4, 0.45, 1.2, 1] if strips else [4, 1]
    fig, axes = plt.subplots(len(ratios), 1, figsize=(6.0, 5.6 if strips else 4.4),
                             sharex=True, gridspec_kw={"height_ratios": ratios})
    ax, ax2 = axes[0], axes[-1]
    for mask, colour, label in ((ok & (st == 0), RED, "keeps sliding"),
                                (ok & (st == 1), BLUE, "sticking starts")):
        ax.scatter(pp[mask], xt[mask], s=0.6, color=colour, lw=0, rasterized=True, label=label)
    ax.set_ylabel(r"$\tilde{x}/x_s$")
    fixed = ", ".join(f"{k} = {float(ds[k]):.3g}" for k in ("a", "Omega", "eta", "alpha", "u_y",
                                                            "z0")
                      if k != swept and k in ds.coords)
    ax.set_title(f"bilinear hysteretic spring: {fixed}", fontsize=9)
    ax.legend(markerscale=10, loc="upper left", fontsize=8)
    if strips:
        _response_strip(axes[1], p, ds, False)
        lam = ds.lyapunov.values
        # -inf (an exact zero multiplier: a stick or yield start) is left out of the line
        axes[2].plot(p, np.where(np.isfinite(lam), lam, np.nan), color="k", lw=0.8)
        axes[2].axhline(0.0, color=GREY, lw=0.6)
        axes[2].margins(y=0.15)
        axes[2].set_ylabel(r"$\lambda_{max}$")
    ax2.plot(p, ds.n_yield_starts.values / float(ds.attrs["n_record"]), color="k", lw=0.8)
    ax2.set_ylabel("yields\n/ period", fontsize=8)
    ax2.set_xlabel({"Omega": r"$\Omega$", "u_y": r"$u_y/x_s$", "alpha": r"$\alpha$",
                    "z0": r"$z_0/x_s$"}[swept])
    ax2.set_xlim(p.min(), p.max())
    return fig
