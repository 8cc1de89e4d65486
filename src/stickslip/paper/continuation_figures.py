"""Figures of continued orbits: branch diagrams and boundary curves over the Fig. 6 maps.

Drawn from the datasets of :mod:`stickslip.continuation.studies` only (never from
paths); colours follow :mod:`stickslip.paper.plotting` (blue: endless sticking (11),
pink: the sliding cycle (17), dashed green: the locus (22)).
"""

from __future__ import annotations

import numpy as np

from .plotting import BLUE, GREEN, PINK, RESPONSE_COLOURS, SYMBOLS, _frac, _plt

__all__ = ["branch_diagram", "boundary_curves"]

#: Marker and colour of each located bifurcation (flag meaning -> style).
BIFURCATION_STYLE = {
    "fold": ("s", "#1f77b4"), "period_doubling": ("D", "#d62728"),
    "neimark_sacker": ("h", "#9467bd"), "grazing": ("v", "#ff7f0e"),
    "signature_change": ("^", "#8c564b"), "neutral": ("o", "#7f7f7f"),
    "branch_point": ("P", "#2ca02c"), "end": ("|", "k"),
}
#: Colours of the boundary curves, in the order of the dataset's curves.
CURVE_COLOURS = ("#c2185b", "#000000", "#d62728", "#2ca02c", "#9467bd", "#8c564b",
                 "#ff7f0e", "#17becf")


def _flags(var):
    return dict(zip((int(v) for v in np.atleast_1d(var.attrs["flag_values"])),
                    var.attrs["flag_meanings"].split()))


def _segments(mask):
    """Runs of equal values of a boolean array: ``[(start, stop, value), ...]``."""
    out, start = [], 0
    for k in range(1, mask.size + 1):
        if k == mask.size or mask[k] != mask[start]:
            out.append((start, k, bool(mask[start])))
            start = k
    return out


def branch_diagram(ds):
    """Branch diagram: the parameter against ``x`` on the section (forcing phase 0).

    ``ds`` is :func:`stickslip.continuation.studies.branch_study`'s dataset (or
    :func:`continue_orbit`'s).  Every point of the orbit on the section is drawn
    (a period-``p`` orbit has ``p``); stable stretches solid, unstable dashed;
    located bifurcations marked and labelled with their parameter value.  Below,
    the largest multiplier modulus along the branches (1: dotted).
    """
    plt = _plt()
    from matplotlib.lines import Line2D

    par = ds.attrs["parameter"]
    fig, (ax, axm) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.3]})
    branch = ds["branch"].values if "branch" in ds else np.zeros(ds.sizes["step"], int)
    xs = ds["x_orbit"].values if "x_orbit" in ds else ds["x"].values[:, None]
    lam = ds[par].values
    flags = _flags(ds["bifurcation"])
    colours = ("k", "#d62728", "#1f77b4", "#2ca02c")
    handles = []
    for b in np.unique(branch):
        idx = np.flatnonzero(branch == b)
        col = colours[int(b) % len(colours)]
        st = ds["stable"].values[idx].astype(bool)
        p = int(ds["period"].values[idx[0]])
        for k0, k1, stable in _segments(st):
            sl = idx[max(k0 - 1, 0):k1]  # overlap one point: no gaps between stretches
            for j in range(p):
                ax.plot(lam[sl], xs[sl, j], color=col, lw=1.3, ls="-" if stable else "--")
        axm.plot(lam[idx], ds["max_multiplier"].values[idx], color=col, lw=1.0)
        handles.append(Line2D([], [], color=col, label=f"period {p}" + (
            "" if b == 0 else " (switched at the period doubling)")))
    seen = set()
    for k in np.flatnonzero(ds["bifurcation"].values != 0):
        name = flags.get(int(ds["bifurcation"].values[k]), "?")
        if name == "end":
            continue
        marker, col = BIFURCATION_STYLE.get(name, ("x", "k"))
        note = str(ds["event_boundary"].values[k]) if "event_boundary" in ds else ""
        label = name.replace("_", " ") + (f" ({note})" if note else "")
        p = int(ds["period"].values[k])
        for j in range(p):
            ax.plot(lam[k], xs[k, j], marker=marker, color=col, ms=7, mec="k", mew=0.6,
                    ls="none")
        ax.annotate(f"{label}\n{SYMBOLS.get(par, par)} = {lam[k]:.7g}", (lam[k], xs[k, 0]),
                    textcoords="offset points", xytext=(6, 6), fontsize=7)
        if name not in seen:
            seen.add(name)
            handles.append(Line2D([], [], marker=marker, color=col, mec="k", ls="none",
                                  label=name.replace("_", " ")))
    handles += [Line2D([], [], color="k", ls="-", label="stable"),
                Line2D([], [], color="k", ls="--", label="unstable")]
    ax.legend(handles=handles, loc="best", fontsize=7)
    ax.set_ylabel(r"$x/x_s$ at forcing phase 0")
    fixed = ", ".join(rf"${SYMBOLS.get(k, k).strip('$')} = {_frac(ds.attrs[k])}$"
                      for k in ("a", "Omega", "eta") if k in ds.attrs and k != par)
    ax.set_title(f"Continued orbit, {fixed}")
    axm.axhline(1.0, color="k", lw=0.6, ls=":")
    if np.nanmax(ds["max_multiplier"].values) > 3.0:
        axm.set_yscale("log")
    axm.set_ylabel(r"max $|\mu|$")
    axm.set_xlabel(SYMBOLS.get(par, par))
    fig.tight_layout()
    return fig


def _map_panel(ax, sub, eta, classified=None):
    """Fig. 6's regions (``sub``: one eta's maps over ``a``, ``Omega``), and the classified
    responses of ``eta`` underneath if given."""
    from matplotlib.colors import ListedColormap

    om, a = sub["Omega"].values, sub["a"].values
    if classified is not None:
        cl = classified.sel(eta=eta, method="nearest")
        meanings = cl["response"].attrs["flag_meanings"].split()
        values = list(np.atleast_1d(cl["response"].attrs["flag_values"]))
        colours = [RESPONSE_COLOURS.get(mn, "#000000") for mn in meanings]
        r = cl["response"].transpose("a", "Omega").values
        ax.pcolormesh(cl["Omega"].values, cl["a"].values, np.searchsorted(values, r),
                      cmap=ListedColormap(colours), vmin=-0.5, vmax=len(values) - 0.5,
                      shading="auto", rasterized=True)
        OM, AA = np.meshgrid(om, a)
        ax.contour(OM, AA, sub["sticking_possible"].transpose("a", "Omega").values
                   .astype(float), levels=[0.5], colors=[BLUE], linewidths=0.9)
        ax.contour(OM, AA, sub["sliding_possible"].transpose("a", "Omega").values
                   .astype(float), levels=[0.5], colors=["#c2185b"], linewidths=0.9,
                   linestyles=":")
    else:
        stick = sub["sticking_possible"].transpose("a", "Omega").values
        slide = sub["sliding_possible"].transpose("a", "Omega").values
        ax.pcolormesh(om, a, np.where(stick > 0, 1.0, np.nan), cmap=ListedColormap([BLUE]),
                      shading="auto", alpha=0.45, rasterized=True)
        ax.pcolormesh(om, a, np.where(slide > 0, 1.0, np.nan), cmap=ListedColormap([PINK]),
                      shading="auto", alpha=0.6, rasterized=True)
    m = om <= 1
    ax.plot(om[m], sub["locus_a"].values[m], ls="--", color=GREEN, lw=1.0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Omega = \omega_b/\omega$")
    ax.set_ylabel(r"$a = A/x_s$")


def _curves(ax, ds, markers=True):
    """Each curve in continuation order; curves with the same label share a colour."""
    from matplotlib.lines import Line2D

    labels = [str(x) for x in ds["curve_label"].values]
    distinct = list(dict.fromkeys(labels))
    for c in ds["curve_id"].values:
        sel = ds["curve"].values == c
        col = CURVE_COLOURS[distinct.index(labels[int(c)]) % len(CURVE_COLOURS)]
        ax.plot(ds["Omega"].values[sel], ds["a"].values[sel], color=col, lw=1.8,
                marker="." if markers else None, ms=3)
    return [Line2D([], [], color=CURVE_COLOURS[k % len(CURVE_COLOURS)], lw=1.8, label=lab)
            for k, lab in enumerate(distinct)]


def boundary_curves(ds, classified=None, zoom=None):
    """Boundary curves in (a, Omega) over Fig. 6's maps of their eta.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stickslip.continuation.studies.boundary_study`'s curves merged with
        Fig. 6's maps of that eta on ``(map_a, map_Omega)``
        (:func:`stickslip.paper.scenes.reference_maps`; the ``boundary_curves``
        scene's dataset).
    classified : xarray.Dataset, optional
        A classified map (``map_comparison``'s dataset): a second panel draws the
        curves over its simulated responses at the curves' eta.
    zoom : dict, optional
        ``{"a": [lo, hi], "Omega": [lo, hi]}``: a further panel, the curves over
        the same background in that window (linear axes, points marked).
    """
    plt = _plt()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    eta = float(ds.attrs["eta"])
    maps = ds[["sticking_possible", "sliding_possible", "locus_a"]].rename(
        {"map_a": "a", "map_Omega": "Omega"})
    panels = [("maps", None)]
    if classified is not None:
        panels.append(("classified", None))
    if zoom:
        panels.append(("classified" if classified is not None else "maps", zoom))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4.3), squeeze=False)
    handles = []
    for ax, (what, window) in zip(axes[0], panels):
        _map_panel(ax, maps, eta, classified if what == "classified" else None)
        handles = _curves(ax, ds, markers=window is not None)
        if window:
            ax.set_xscale("linear")
            ax.set_yscale("linear")
            ax.set_xlim(*window["Omega"])
            ax.set_ylim(*window["a"])
            ax.set_title("zoom" + (" (classified responses)" if what == "classified" else ""))
        else:
            ax.set_xlim(maps["Omega"].values.min(), maps["Omega"].values.max())
            ax.set_ylim(maps["a"].values.min(), maps["a"].values.max())
            ax.set_title(rf"$\eta = {_frac(eta)}$: " + ("Fig. 6 maps" if what == "maps" else
                                                         "classified responses"))
    handles += [Patch(color=BLUE, alpha=0.45, label="endless sticking (11)"),
                Patch(color=PINK, alpha=0.6, label="sliding cycle (17)"),
                Line2D([], [], ls="--", color=GREEN, label="locus (22)")]
    if classified is not None:
        meanings = classified["response"].attrs["flag_meanings"].split()
        handles += [Patch(color=RESPONSE_COLOURS.get(mn, "#000000"), label=mn)
                    for mn in meanings]
    fig.legend(handles=handles, loc="lower center", ncol=3, frameon=False, fontsize=7,
               bbox_to_anchor=(0.5, -0.02 - 0.035 * (len(handles) // 3)))
    fig.tight_layout()
    return fig
