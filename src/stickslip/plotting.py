"""Publication figures of the paper, drawn from arrays / xarray objects (never from paths).

Colours follow the paper: blue = sticking, pink = sliding cycle (Fig. 6),
red = the block keeps sliding (Fig. 7-10), dashed green = the locus (22).
"""

from __future__ import annotations

import numpy as np

__all__ = ["STYLE", "fig05", "fig06", "bifurcation", "time_history", "phase_portrait",
           "map_comparison", "save"]

BLUE = "#1f5fbf"
PINK = "#f4a6c6"
RED = "#d62728"
GREEN = "#2ca02c"
GREY = "#bbbbbb"
STYLE = {
    "font.size": 9, "axes.labelsize": 10, "axes.titlesize": 10, "legend.fontsize": 8,
    "xtick.direction": "in", "ytick.direction": "in", "figure.dpi": 150,
    "savefig.bbox": "tight", "pdf.fonttype": 42,
}


def _plt():
    from ._extras import require

    (matplotlib,) = require("plot", "matplotlib", what="drawing figures")
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    plt.rcParams.update(STYLE)
    return plt


def save(fig, stem):
    """Write ``stem.png`` and ``stem.pdf``."""
    from pathlib import Path

    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(stem.with_suffix(".png"), dpi=200)
    fig.savefig(stem.with_suffix(".pdf"))
    _plt().close(fig)


def fig05(ds):
    """Fig. 5: sticking-duration regions in the (alpha, lambda) plane.

    ``ds`` has ``region(lam, alpha)`` with CF flags (see ``scenes.stick_duration_map``).
    """
    plt = _plt()
    from matplotlib.colors import ListedColormap

    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    codes = ds["region"].values
    al = ds["alpha"].values
    lm = ds["lam"].values
    # endless (white diamond), A1/A1' light, A2/A2' mid, A3/A3' light yellow, incompatible grey
    cmap = ListedColormap(["#ffffff", "#fde9a0", "#f7cf57", "#fde9a0", "#fde9a0", "#f7cf57",
                           "#fde9a0", "#e6e6e6"])
    ax.pcolormesh(al, lm, codes, cmap=cmap, vmin=-0.5, vmax=7.5, shading="auto",
                  rasterized=True)
    aa = np.linspace(al.min(), al.max(), 400)
    for s in (1, -1):
        ax.plot(aa, s * (1 - np.abs(aa)), color="k", lw=0.8)
        ax.plot(aa, s * (np.abs(aa) - 1), color="k", lw=0.6, ls=":")
    ax.axhline(1, color="k", lw=0.8)
    ax.axhline(-1, color="k", lw=0.8)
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
    ax.set_xlim(al.min(), al.max())
    ax.set_ylim(lm.min(), lm.max())
    ax.set_xlabel(r"$\alpha = a(1-\Omega^2)$")
    ax.set_ylabel(r"$\lambda = C/x_s$")
    ax.set_title("Sticking duration: end by (8), (9) or the earlier of both")
    return fig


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


def bifurcation(ds):
    """Fig. 7-10: slide-end positions against the swept parameter.

    ``ds`` has ``x_tilde(point, slide_end)`` and ``sticks(point, slide_end)``
    and a coordinate named by ``ds.attrs['swept']`` along ``point``.
    """
    plt = _plt()
    swept = ds.attrs["swept"]
    p = ds[swept].values
    x = ds["x_tilde"].values
    st = ds["sticks"].values
    pp = np.broadcast_to(p[:, None], x.shape)
    ok = np.isfinite(x)
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    slide = ok & (st == 0)
    stick = ok & (st == 1)
    ax.scatter(pp[slide], x[slide], s=0.4, color=RED, lw=0, rasterized=True,
               label="keeps sliding")
    ax.scatter(pp[stick], x[stick], s=0.4, color=BLUE, lw=0, rasterized=True,
               label="sticking starts")
    sym = {"Omega": r"$\Omega$", "a": r"$a$"}[swept]
    ax.set_xlabel(sym)
    ax.set_ylabel(r"$\tilde{x}/x_s$")
    if ds.attrs.get("log_x", 0):
        ax.set_xscale("log")
    sym_of = {"a": "a", "Omega": r"\Omega", "eta": r"\eta"}
    fixed = ", ".join(rf"${sym_of[k]} = {_frac(float(ds[k]))}$"
                      for k in ("a", "Omega", "eta") if k != swept)
    ax.set_title(f"Bifurcation diagram, {fixed}")
    ax.legend(markerscale=12, loc="upper right")
    ax.set_xlim(p.min(), p.max())
    return fig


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
    "chaotic": "#555555", "unsettled": "#ff7f0e",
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
