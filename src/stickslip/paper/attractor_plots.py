"""Figures of coexisting attractors: basins of one point, attractor counts over the plane.

Drawn from the datasets of :mod:`stickslip.analysis.basins` only (never from paths);
colours follow :mod:`stickslip.paper.plotting`.
"""

from __future__ import annotations

import numpy as np

from .plotting import BLUE, RESPONSE_COLOURS, _eta_panels, _frac, _plt

__all__ = ["basins_figure", "attractor_count_figure"]


def basins_figure(ds):
    """Basin map over the start grid (x0, v0) with each attractor's representative state.

    ``ds`` is what :func:`stickslip.attractors` returns.
    """
    plt = _plt()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from stickslip.analysis.classification import RESPONSES

    n = ds.sizes["attractor"]
    base = plt.get_cmap("tab10")
    colours = ["#ffffff"] + [base(k % 10) for k in range(n)]
    cmap = ListedColormap(colours)
    fig, ax = plt.subplots(figsize=(4.6, 4.0))
    basin = ds["basin"].values.astype(float)
    if basin.ndim == 2:  # a grid of starts
        ax.pcolormesh(ds["x0"].values, ds["v0"].values, basin + 1, cmap=cmap, vmin=-0.5,
                      vmax=n + 0.5, shading="auto", rasterized=True)
    else:  # explicit starts
        ax.scatter(ds["x0"].values, ds["v0"].values, c=basin + 1, cmap=cmap, vmin=-0.5,
                   vmax=n + 0.5, s=25, edgecolors="k", linewidths=0.5)
    handles = []
    for k in range(n):
        lab = RESPONSES[int(ds["attractor_response"].values[k])]
        per = int(ds["attractor_period"].values[k])
        text = f"{lab}" + (f", period {per}" if per > 0 and lab != "stick" else "")
        text += f" ({int(ds['basin_size'].values[k])} starts)"
        handles.append(Patch(color=colours[k + 1], label=text))
        ax.plot(ds["attractor_x"].values[k], ds["attractor_v"].values[k], marker="*", ms=11,
                mec="k", mfc=colours[k + 1])
    if np.any(basin < 0):
        handles.append(Patch(facecolor="#ffffff", edgecolor="k", label="unsettled"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=7,
              ncol=2, frameon=False)
    ax.set_xlabel(r"$x_0/x_s$ (forcing phase 0)")
    ax.set_ylabel(r"$\dot{x}_0/(\omega x_s)$")
    ax.set_title(rf"basins: $a = {float(ds['a']):g}$, $\Omega = {float(ds['Omega']):g}$, "
                 rf"$\eta = {_frac(float(ds['eta']))}$")
    fig.tight_layout()
    return fig


def attractor_count_figure(ds):
    """Number of coexisting attractors per (a, Omega), one panel per eta, with the overlap.

    ``ds`` is what :func:`stickslip.analysis.basins.attractor_count_map` returns; the
    analytic overlap ((11) and (17) at once) is outlined in black, the
    endless-sticking boundary (11) in blue.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from ..analysis import maps

    plt, fig, axes, etas, om, a = _eta_panels(ds, 3.4, 3.4)
    # 0 (no start settled), 1, 2, 3 and >= 4 attractors
    colours = ["#eeeeee", RESPONSE_COLOURS["stick-slip"], "#d62728", "#6a1b9a", "#000000"]
    top = len(colours) - 1
    cmap = ListedColormap(colours)
    OM, AA = np.meshgrid(om, a)
    for ax, eta in zip(axes, etas):
        sub = ds.sel(eta=eta)
        cnt = np.minimum(sub["n_attractors"].transpose("a", "Omega").values, top)
        ax.pcolormesh(om, a, cnt, cmap=cmap, vmin=-0.5, vmax=top + 0.5, shading="auto",
                      rasterized=True)
        ax.contour(OM, AA, sub["overlap"].transpose("a", "Omega").values.astype(float),
                   levels=[0.5], colors=["k"], linewidths=1.2)
        ax.contour(OM, AA, maps.sticking_possible(AA, OM).astype(float), levels=[0.5],
                   colors=[BLUE], linewidths=0.8, linestyles=":")
    names = ["0 (unsettled)", "1 attractor", "2 attractors", "3 attractors", ">= 4"]
    handles = [Patch(color=c, label=lab) for c, lab in zip(colours, names)]
    handles += [plt.Line2D([], [], color="k", label="analytic overlap (11)+(17)"),
                plt.Line2D([], [], color=BLUE, ls=":", label="(11) boundary")]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False,
               bbox_to_anchor=(0.5, -0.08))
    fig.tight_layout()
    return fig
