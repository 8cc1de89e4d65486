"""Publication figures of the paper, drawn from arrays / xarray objects (never from paths).

Colours follow the paper: blue = sticking, pink = sliding cycle (Fig. 6),
red = the block keeps sliding (Fig. 7-10), dashed green = the locus (22).
"""

from __future__ import annotations

import numpy as np

# the style, the files and the warm-up live in figure_files; named here too, as before
from .figure_files import (  # noqa: F401
    LAYOUT_TABLES,
    STYLE,
    _lean_font_subsets,
    _plt,
    save,
    warm_matplotlib,
    warm_matplotlib_steps,
)

__all__ = ["STYLE", "fig05", "fig06", "bifurcation", "sweep_1d", "sweep_map", "sweep_figure",
           "time_history", "phase_portrait", "map_comparison", "locus_fit", "pareto", "save",
           "warm_matplotlib", "warm_matplotlib_steps"]

BLUE = "#1f5fbf"
PINK = "#f4a6c6"
RED = "#d62728"
GREEN = "#2ca02c"
GREY = "#bbbbbb"


def fig05(ds):
    """Fig. 5: sticking duration (colour) beside the region map in the (alpha, lambda) plane.

    ``ds`` has ``duration(lam, alpha)`` (forcing periods, phases started at the
    forcing phase ``ds.attrs['start_phase']``) and ``region(lam, alpha)`` with CF
    flags (see ``scenes.stick_duration_map``).
    """
    plt = _plt()
    fig, (ax_d, ax_r) = plt.subplots(1, 2, figsize=(10.0, 4.0), sharey=True)
    al = ds["alpha"].values
    lm = ds["lam"].values
    dur = ds["duration"].values
    top = float(np.nanmax(dur)) if np.isfinite(dur).any() else 1.0
    im = ax_d.pcolormesh(al, lm, dur, cmap="viridis", vmin=0.0, vmax=top, shading="auto",
                         rasterized=True)
    codes = ds["region"].values
    ax_d.contourf(al, lm, (codes == 0).astype(float), levels=[0.5, 1.5], colors=["#ffffff"])
    ax_d.contourf(al, lm, (codes == 7).astype(float), levels=[0.5, 1.5], colors=["#e6e6e6"])
    ax_d.text(0.0, 0.0, "endless", ha="center", va="center", fontsize=9)
    fig.colorbar(im, ax=ax_d, label="duration (forcing periods)")
    th0 = float(ds.attrs.get("start_phase", 0.0))
    ax_d.set_title(rf"Sticking duration, start at $\Omega\tau_0 = {th0:g}$ ($x_B = 0$)")
    _stick_region_panel(ax_r, ds)
    for ax in (ax_d, ax_r):
        _diamond(ax, al)
        ax.set_xlim(al.min(), al.max())
        ax.set_ylim(lm.min(), lm.max())
        ax.set_xlabel(r"$\alpha = a(1-\Omega^2)$")
    ax_d.set_ylabel(r"$\lambda = C/x_s$")
    fig.tight_layout()
    return fig


def _diamond(ax, al):
    aa = np.linspace(al.min(), al.max(), 400)
    for s in (1, -1):
        ax.plot(aa, s * (1 - np.abs(aa)), color="k", lw=0.8)
        ax.plot(aa, s * (np.abs(aa) - 1), color="k", lw=0.6, ls=":")
    ax.axhline(1, color="k", lw=0.8)
    ax.axhline(-1, color="k", lw=0.8)


def _stick_region_panel(ax, ds):
    """The reference map of Fig. 5: which equation ends the phase."""
    from matplotlib.colors import ListedColormap

    codes = ds["region"].values
    al = ds["alpha"].values
    lm = ds["lam"].values
    # endless (white diamond), A1/A1' light, A2/A2' mid, A3/A3' light yellow, incompatible grey
    cmap = ListedColormap(["#ffffff", "#fde9a0", "#f7cf57", "#fde9a0", "#fde9a0", "#f7cf57",
                           "#fde9a0", "#e6e6e6"])
    ax.pcolormesh(al, lm, codes, cmap=cmap, vmin=-0.5, vmax=7.5, shading="auto",
                  rasterized=True)
    meanings = ds["region"].attrs["flag_meanings"].split()
    values = ds["region"].attrs["flag_values"]
    for v, name in zip(values, meanings):
        mask = codes == v
        if not mask.any() or name in ("incompatible",):
            continue
        ii, jj = np.nonzero(mask)
        label = {"endless": "endless"}.get(name, name.replace("_prime", "′"))
        ax.text(np.median(al[jj]), np.median(lm[ii]), label, ha="center", va="center",
                fontsize=9)
    ax.text(0.0, 0.5 * (1 + lm.max()), "incompatible with sticking", ha="center", fontsize=8)
    ax.text(0.0, 0.5 * (-1 + lm.min()), "incompatible with sticking", ha="center", fontsize=8)
    ax.set_title("End by (8), (9) or the earlier of both")


def _eta_panels(ds, width, height):
    """One log-log a-Omega panel per eta, sharing the a axis."""
    plt = _plt()
    etas = ds["eta"].values
    fig, axes = plt.subplots(1, len(etas), figsize=(width * len(etas), height), sharey=True,
                             squeeze=False)
    om = ds["Omega"].values
    a = ds["a"].values
    for ax, eta in zip(axes[0], etas):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(om.min(), om.max())
        ax.set_ylim(a.min(), a.max())
        ax.set_title(rf"$\eta = {_frac(eta)}$")
        ax.set_xlabel(r"$\Omega = \omega_b/\omega$")
    axes[0][0].set_ylabel(r"$a = A/x_s$")
    return plt, fig, axes[0], etas, om, a


def fig06(ds):
    """Fig. 6: partition of the a-Omega plane for each eta (log-log)."""
    from matplotlib.colors import ListedColormap

    plt, fig, axes, etas, om, a = _eta_panels(ds, 3.3, 3.2)
    for ax, eta in zip(axes, etas):
        sub = ds.sel(eta=eta)
        stick = sub["sticking_possible"].values.astype(float)
        slide = sub["sliding_possible"].values.astype(float)
        ax.pcolormesh(om, a, np.where(stick > 0, 1.0, np.nan), cmap=ListedColormap([BLUE]),
                      shading="auto", alpha=0.75, rasterized=True)
        ax.pcolormesh(om, a, np.where(slide > 0, 1.0, np.nan), cmap=ListedColormap([PINK]),
                      shading="auto", alpha=0.75, rasterized=True)
        loc = sub["locus_a"].values
        m = om <= 1
        ax.plot(om[m], loc[m], ls="--", color=GREEN, lw=1.2, label=r"$a\Omega^2 = c(\eta)$")
    from matplotlib.patches import Patch

    axes[-1].legend(handles=[Patch(color=BLUE, alpha=0.75, label="endless sticking (11)"),
                                Patch(color=PINK, alpha=0.75, label="sliding cycle (17)"),
                                plt.Line2D([], [], ls="--", color=GREEN, label="locus (22)")],
                       loc="lower right")
    fig.tight_layout()
    return fig


def _frac(x):
    from fractions import Fraction

    short = f"{float(x):g}"
    if len(short) <= 5:
        return short  # 0.6, 0.09, 10: as the paper writes them
    f = Fraction(float(x)).limit_denominator(12)
    if abs(float(f) - float(x)) > 1e-12 * max(1.0, abs(float(x))):
        return f"{float(x):g}"  # not a simple fraction (e.g. 0.09): print the number
    return f"{f.numerator}/{f.denominator}" if f.denominator != 1 else f"{f.numerator}"


SYMBOLS = {"a": r"$a$", "Omega": r"$\Omega$", "eta": r"$\eta$", "x0": r"$x_0/x_s$",
           "v0": r"$v_0/(\omega x_s)$", "phase0": r"$\varphi_0$", "zeta": r"$\zeta$",
           "a_A": r"$a_A$", "Omega_A": r"$\Omega_A$", "phi_A": r"$\varphi_A$"}
#: which swept parameter goes on the x axis of a map first, then y, then facets
AXIS_PREFERENCE = ("Omega", "x0", "a", "v0", "eta", "phase0", "zeta", "a_A", "Omega_A",
                   "phi_A")
SLIDE_END_STYLE = {  # kind -> (colour, marker, size, label)
    "keeps_sliding": (RED, ".", 0.4, "keeps sliding"),
    "sticking_starts": (BLUE, ".", 0.4, "sticking starts"),
    "sticks_for_ever": ("k", "x", 9.0, r"sticks for ever at $\tilde{x}$"),
}


def _swept(ds):
    return ds.attrs["swept"].split()


def _fixed_title(ds, swept):
    sym = {"a": "a", "Omega": r"\Omega", "eta": r"\eta", "x0": "x_0", "v0": "v_0"}
    parts = [rf"${sym.get(k, k)} = {_frac(float(ds[k]))}$" for k in ("a", "Omega", "eta", "x0",
                                                                     "v0")
             if k in ds.coords and ds[k].ndim == 0 and k not in swept
             and (k in ("a", "Omega", "eta") or float(ds[k]) != 0)]
    return ", ".join(parts)


def _flag_meanings(var):
    return dict(zip((int(v) for v in var.attrs["flag_values"]),
                    var.attrs["flag_meanings"].split()))


def _response_strip(ax, p, ds, log_x):
    """The classified response along the swept axis, one coloured cell per point."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    flags = _flag_meanings(ds["response"])
    codes = sorted(flags)
    colours = [RESPONSE_COLOURS.get(flags[c], "#000000") for c in codes]
    idx = np.searchsorted(codes, ds["response"].values)
    edges = _edges(p, log_x)
    ax.pcolormesh(edges, [0, 1], idx[None, :], cmap=ListedColormap(colours), vmin=-0.5,
                  vmax=len(codes) - 0.5, rasterized=True)
    ax.set_yticks([])
    ax.set_ylabel("response", rotation=0, ha="right", va="center")
    present = sorted(set(ds["response"].values.tolist()))
    ax.legend(handles=[Patch(color=colours[codes.index(c)], label=flags[c]) for c in present],
              loc="upper left", bbox_to_anchor=(1.0, 1.3), fontsize=7, frameon=False)


def _edges(p, log_x, inside=False):
    """Cell edges around the grid values ``p`` (midpoints; geometric on log axes).

    The outer cells extend half a cell past the end points, unless ``inside``:
    then the outer edges are the end points themselves (half cells there), so a
    map covers exactly the swept range (a grid from Omega = 0.05 never draws
    cells at Omega < 0).
    """
    if p.size == 1:
        return np.array([p[0] * 0.99, p[0] * 1.01]) if p[0] else np.array([-0.5, 0.5])
    if log_x:
        lp = np.log(p)
        mid = 0.5 * (lp[1:] + lp[:-1])
        ends = [lp[0], lp[-1]] if inside else [2 * lp[0] - mid[0], 2 * lp[-1] - mid[-1]]
        return np.exp(np.concatenate([[ends[0]], mid, [ends[1]]]))
    mid = 0.5 * (p[1:] + p[:-1])
    ends = [p[0], p[-1]] if inside else [2 * p[0] - mid[0], 2 * p[-1] - mid[-1]]
    return np.concatenate([[ends[0]], mid, [ends[1]]])


def sweep_1d(ds, variable=None):
    """A 1-D sweep: the bifurcation-style diagram, the response strip, the largest exponent.

    The top panel shows the slide ends (``slide_end_x``; runs that stick for
    ever get their own marker), else the stroboscopic positions
    (``poincare_x``), else ``variable``; below it a strip of the classified
    ``response`` and the largest Lyapunov exponent along the swept axis.
    """
    plt = _plt()
    (swept,) = _swept(ds)
    p = ds[swept].values
    log_x = swept in ds.attrs.get("log_axes", "").split()
    fig, axes = plt.subplots(3, 1, figsize=(6.4, 4.8), sharex=True,
                             gridspec_kw={"height_ratios": [5, 0.45, 1.6], "hspace": 0.08})
    ax = axes[0]
    if variable is None and "slide_end_x" in ds:
        x = ds["slide_end_x"].values
        kind = ds["slide_end_kind"].values
        pp = np.broadcast_to(p[:, None], x.shape)
        flags = _flag_meanings(ds["slide_end_kind"])
        dot = float(np.clip(400.0 / max(p.size, 1), 0.4, 4.0))  # 0.4 at the paper's 1000
        for code, name in sorted(flags.items()):
            if name not in SLIDE_END_STYLE:
                continue  # empty slots
            m = np.isfinite(x) & (kind == code)
            colour, marker, size, label = SLIDE_END_STYLE[name]
            size = dot if marker == "." else size
            if m.any():
                ax.scatter(pp[m], x[m], s=size, color=colour, marker=marker,
                           lw=0.6 if marker == "x" else 0, rasterized=True, label=label)
        ax.set_ylabel(r"$\tilde{x}/x_s$")
        ax.legend(markerscale=1.0, loc="upper right", handler_map=None, scatterpoints=1,
                  fontsize=7)
        for h in ax.get_legend().legend_handles:
            h.set_sizes([12.0])
    elif variable is None and "poincare_x" in ds:
        x = ds["poincare_x"].values
        pp = np.broadcast_to(p[:, None], x.shape)
        ax.scatter(pp, x, s=0.4, color="k", lw=0, rasterized=True)
        ax.set_ylabel(r"$x/x_s$ at $t = nT$")
    else:
        name = variable or next(v for v in ds.data_vars if ds[v].dims == (swept,)
                                and v not in ("response", "lyapunov", "status"))
        ax.plot(p, ds[name].values, ".", ms=2, color="k")
        ax.set_ylabel(ds[name].attrs.get("long_name", name), fontsize=7)
    _response_strip(axes[1], p, ds, log_x)
    lam = ds["lyapunov"].values
    axes[2].plot(p, lam, color="k", lw=0.8)
    axes[2].axhline(0.0, color=GREY, lw=0.6)
    axes[2].set_ylabel(r"$\lambda_{max}$")
    axes[2].set_xlabel(SYMBOLS.get(swept, swept))
    if log_x:
        axes[2].set_xscale("log")
    axes[2].set_xlim(p.min(), p.max()) if p.size > 1 else None
    title = _fixed_title(ds, [swept])
    ax.set_title(f"Bifurcation diagram, {title}" if title else "Bifurcation diagram")
    return fig


def bifurcation(ds):
    """Fig. 7-10: slide-end positions against the swept parameter, with the response strip
    and the largest Lyapunov exponent below (see :func:`sweep_1d`)."""
    return sweep_1d(ds)


def sweep_map(ds, x=None, y=None, facet=None, variable=None):
    """A 2-D or 3-D sweep: a map of ``variable`` over (x, y), one panel per facet value.

    Categorical variables (CF flags) get one colour per meaning and a legend,
    others a colour bar.  Defaults: ``variable`` is ``response`` when stored;
    the axes follow :data:`AXIS_PREFERENCE`.
    """
    plt = _plt()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    swept = _swept(ds)
    order = sorted(swept, key=AXIS_PREFERENCE.index)
    x = x or next(d for d in order if d not in (y, facet))
    y = y or next(d for d in order if d not in (x, facet))
    rest = [d for d in swept if d not in (x, y)]
    facet = facet or (rest[0] if rest else None)
    if variable is None:
        cands = [v for v in ds.data_vars if set(ds[v].dims) == set(swept) and v != "status"]
        variable = "response" if "response" in ds else (cands[0] if cands else "status")
    var = ds[variable]
    logs = ds.attrs.get("log_axes", "").split()
    fvals = ds[facet].values if facet else [None]
    fig, axes = plt.subplots(1, len(fvals), figsize=(3.4 * len(fvals) + 0.8, 3.4),
                             sharey=True, squeeze=False)
    categorical = "flag_values" in var.attrs
    if categorical:
        flags = _flag_meanings(var)
        codes = sorted(flags)
        colours = [RESPONSE_COLOURS.get(flags[c], plt.get_cmap("tab10")(i % 10))
                   for i, c in enumerate(codes)]
        cmap = ListedColormap(colours)
    mesh = None
    for ax, fv in zip(axes[0], fvals):
        sub = var.sel({facet: fv}) if facet else var
        vals = sub.transpose(y, x).values
        xs, ys = ds[x].values, ds[y].values
        # the map covers the swept range only (no cells outside the grid)
        xe, ye = _edges(xs, x in logs, inside=True), _edges(ys, y in logs, inside=True)
        if categorical:
            mesh = ax.pcolormesh(xe, ye, np.searchsorted(codes, vals), cmap=cmap, vmin=-0.5,
                                 vmax=len(codes) - 0.5, rasterized=True)
        else:
            mesh = ax.pcolormesh(xe, ye, vals, cmap="viridis", rasterized=True)
        if x in logs:
            ax.set_xscale("log")
        if y in logs:
            ax.set_yscale("log")
        ax.set_xlabel(SYMBOLS.get(x, x))
        if facet:
            ax.set_title(f"{SYMBOLS.get(facet, facet)} = {_frac(fv)}")
    axes[0][0].set_ylabel(SYMBOLS.get(y, y))
    if categorical:
        present = sorted(set(np.unique(var.values).tolist()) & set(codes))
        fig.legend(handles=[Patch(color=colours[codes.index(c)], label=flags[c])
                            for c in present], loc="lower center", ncol=6, frameon=False,
                   bbox_to_anchor=(0.5, -0.1))
    else:
        fig.colorbar(mesh, ax=axes[0].tolist(), label=var.attrs.get("long_name", variable))
    title = _fixed_title(ds, swept)
    fig.suptitle(f"{var.attrs.get('long_name', variable)}" + (f", {title}" if title else ""),
                 fontsize=9)
    return fig


def sweep_figure(ds, x=None, y=None, facet=None, variable=None):
    """The default figure of a sweep: :func:`sweep_1d` for one swept parameter, else
    :func:`sweep_map`."""
    if len(_swept(ds)) == 1:
        return sweep_1d(ds, variable=variable)
    return sweep_map(ds, x=x, y=y, facet=facet, variable=variable)


def time_history(ds, last=60.0):
    """Fig. 11/13/15: last ``last`` time units of position and velocity."""
    plt = _plt()
    t = ds["t"].values
    m = t >= t.max() - last
    fig, axes = plt.subplots(2, 1, figsize=(6.0, 4.0), sharex=True)
    axes[0].plot(t[m], ds["x"].values[m], color="k", lw=1.0)
    axes[1].plot(t[m], ds["v"].values[m], color="k", lw=1.0)
    if "x_base" in ds:
        axes[0].plot(t[m], ds["x_base"].values[m], color=GREY, lw=0.8, ls="--",
                     label="support B")
        axes[1].plot(t[m], ds["v_base"].values[m], color=GREY, lw=0.8, ls="--")
        axes[0].legend(loc="upper right")
    stick = ds["sticking"].values[m].astype(bool)
    for ax in axes:
        ymin, ymax = ax.get_ylim()
        ax.fill_between(t[m], ymin, ymax, where=stick, color=BLUE, alpha=0.12, lw=0,
                        label="sticking")
        ax.set_ylim(ymin, ymax)
    axes[0].set_ylabel(r"$x/x_s$")
    axes[1].set_ylabel(r"$\dot{x}/(\omega x_s)$")
    axes[1].set_xlabel(r"$\tau = \omega t$")
    axes[0].set_title(_case_title(ds))
    fig.tight_layout()
    return fig


def _case_title(ds):
    return (rf"$a = {_frac(ds.attrs['a'])}$, $\eta = {_frac(ds.attrs['eta'])}$, "
            rf"$\Omega = {_frac(ds.attrs['Omega'])}$")


def phase_portrait(ds, last=60.0):
    """Fig. 12/14/16: phase portrait of the whole run and a 3-D view of the last ``last``."""
    plt = _plt()
    t = ds["t"].values
    x = ds["x"].values
    v = ds["v"].values
    fig = plt.figure(figsize=(7.6, 3.4))
    ax = fig.add_subplot(1, 2, 1)
    ax.plot(x, v, color="k", lw=0.3)
    m = t >= t.max() - last
    ax.plot(x[m], v[m], color=RED, lw=1.0, label=f"last {last:g}")
    ax.set_xlabel(r"$x/x_s$")
    ax.set_ylabel(r"$\dot{x}/(\omega x_s)$")
    ax.legend(loc="upper right")
    ax.set_title(_case_title(ds))
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    ax3.plot(t[m], x[m], v[m], color=RED, lw=0.9)
    ax3.set_xlabel(r"$\tau$")
    ax3.set_ylabel(r"$x/x_s$")
    ax3.set_zlabel(r"$\dot{x}/(\omega x_s)$")
    fig.tight_layout()
    return fig


RESPONSE_COLOURS = {
    "stick": BLUE, "slide": PINK, "stick-slip": "#ffd27f", "quasi-periodic": "#9edae5",
    "chaotic": "#555555", "undetermined": "#ff7f0e",
}


def map_comparison(ds):
    """Simulated long-term responses (pixels) with the analytic boundaries (lines).

    ``ds`` has ``response(eta, a, Omega)`` with CF flags, plus ``sticking_possible``,
    ``sliding_possible`` and ``locus_a``.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    plt, fig, axes, etas, om, a = _eta_panels(ds, 3.4, 3.4)
    meanings = ds["response"].attrs["flag_meanings"].split()
    values = list(ds["response"].attrs["flag_values"])
    colours = [RESPONSE_COLOURS.get(mn, "#000000") for mn in meanings]
    cmap = ListedColormap(colours)
    for ax, eta in zip(axes, etas):
        sub = ds.sel(eta=eta)
        r = sub["response"].transpose("a", "Omega").values
        idx = np.searchsorted(values, r)
        ax.pcolormesh(om, a, idx, cmap=cmap, vmin=-0.5, vmax=len(values) - 0.5,
                      shading="auto", rasterized=True)
        OM, AA = np.meshgrid(om, a)
        ax.contour(OM, AA, sub["sticking_possible"].transpose("a", "Omega").values
                   .astype(float), levels=[0.5], colors=[BLUE], linewidths=1.2)
        ax.contour(OM, AA, sub["sliding_possible"].transpose("a", "Omega").values
                   .astype(float), levels=[0.5], colors=["#c2185b"], linewidths=1.2)
        m = om <= 1
        ax.plot(om[m], sub["locus_a"].values[m], "--", color=GREEN, lw=1.2)
    handles = [Patch(color=c, label=mn) for c, mn in zip(colours, meanings)]
    handles += [plt.Line2D([], [], color=BLUE, label="(11) boundary"),
                plt.Line2D([], [], color="#c2185b", label="(17) boundary"),
                plt.Line2D([], [], color=GREEN, ls="--", label="locus (22)")]
    fig.legend(handles=handles, loc="lower center", ncol=5, frameon=False,
               bbox_to_anchor=(0.5, -0.08))
    fig.tight_layout()
    return fig


def locus_fit(fit):
    """Simulated lower boundary of sliding (points) and the fitted / paper's locus (22)."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(7.6, 3.2))
    if fit is None:
        for ax in axes:
            ax.text(0.5, 0.5, "no locus study configured (locus_eta is empty)",
                    ha="center", va="center", transform=ax.transAxes)
        return fig
    om = fit["Omega"].values
    cmap = plt.get_cmap("viridis")
    etas = fit["eta"].values
    for i, eta in enumerate(etas):
        col = cmap(i / max(len(etas) - 1, 1))
        axes[0].plot(om, fit["a_min"].values[i], "o", ms=2.5, color=col,
                     label=rf"$\eta={eta:.3g}$")
        axes[0].plot(om, fit["c_fit"].values[i] / om**2, "-", color=col, lw=0.8)
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_xlabel(r"$\Omega$")
    axes[0].set_ylabel(r"lower boundary of simulated sliding, $a$")
    axes[0].legend(fontsize=6, ncol=2)
    axes[1].plot(etas, fit["c_fit"].values, "o-", color="k",
                 label="geometric mean of $a_{min}\\Omega^2$")
    if "c_envelope" in fit:
        axes[1].plot(etas, fit["c_envelope"].values, "s-", color="#c2185b",
                     label="tight lower bound (min over $\\Omega$)")
    ee = np.linspace(0, 1, 50)
    axes[1].plot(ee, 9 * ee / 8 - 1 / 8, "--", color=GREEN, label=r"paper: $9\eta/8 - 1/8$")
    axes[1].set_xlabel(r"$\eta$")
    axes[1].set_ylabel(r"$c(\eta)$ in $a\Omega^2 = c$")
    axes[1].legend()
    fig.tight_layout()
    return fig


METHOD_STYLE = {
    "exact": ("k", "o", "-"), "solve_ivp-RK45": ("#1f77b4", "s", "--"),
    "solve_ivp-DOP853": ("#ff7f0e", "^", "--"), "solve_ivp-LSODA": ("#2ca02c", "v", "--"),
    "moreau-jean": ("#9467bd", "D", ":"), "smoothed-radau": ("#8c564b", "x", "-."),
    "pathsim-RKDP54": ("#e377c2", "P", "-."), "diffrax-Tsit5": ("#17becf", "*", "-."),
    "numbalsoda-LSODA": ("#bcbd22", "h", "-."),
}


def pareto(ds):
    """Error at the stroboscopic points against CPU seconds, one panel per case."""
    plt = _plt()
    cases = list(dict.fromkeys(ds["case"].values.tolist()))
    n = len(cases)
    cols = min(n, 3)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.0 * rows), squeeze=False)
    for ax, case in zip(axes.ravel(), cases):
        m_case = ds["case"].values == case
        for method in dict.fromkeys(ds["method"].values.tolist()):
            m = m_case & (ds["method"].values == method) & (ds["ok"].values == 1)
            if not m.any():
                continue
            cpu = ds["cpu_seconds"].values[m]
            err = np.maximum(ds["strobe_error"].values[m], 1e-16)
            order = np.argsort(cpu)
            c, mk, ls = METHOD_STYLE.get(method, ("grey", ".", "-"))
            ax.plot(cpu[order], err[order], ls=ls, marker=mk, color=c, ms=4, label=method)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(case, fontsize=9)
        ax.set_xlabel("CPU seconds (median)")
        ax.set_ylabel(r"max $|x - x_{ref}|$ at $t = nT$")
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    axes.ravel()[0].legend(fontsize=6)
    fig.tight_layout()
    return fig
