"""The claims ledger's figure, drawn from the ledger dataset of
:func:`stickslip.paper.claims.compute_ledger` only."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_ledger"]


def plot_ledger(ds):
    """The ledger's figure: (a) Floquet map per eta, (b) Omega sweeps at a = 10 with the
    (11)/(12)/(17) boundaries, (c) a sweeps at Omega = 1/3 to large a, with exponents.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    KeyError
        If ``ds`` is not a ledger dataset (see :func:`compute_ledger`).
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from stickslip.analysis.classification import RESPONSE_CODES

    from .plotting import RESPONSE_COLOURS, _frac, _plt

    plt = _plt()
    fe = ds["floquet_eta"].values
    se = ds["sweep_eta"].values
    ncol = max(fe.size, se.size)
    fig, axes = plt.subplots(3, ncol, figsize=(3.6 * ncol, 9.6), squeeze=False)
    fa, fo = ds["floquet_a"].values, ds["floquet_Omega"].values
    for j, e in enumerate(fe):
        ax = axes[0, j]
        im = ax.pcolormesh(fo, fa, ds["floquet_max"].values[j], cmap="magma", vmin=0.0,
                           vmax=1.0, shading="auto", rasterized=True)
        m = np.isclose(ds["check_eta"].values, e)
        ax.plot(ds["check_Omega"].values[m], ds["check_a"].values[m], "c+", ms=6,
                label="simulated check")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(rf"(a) sliding cycle, $\eta = {_frac(e)}$")
        ax.set_xlabel(r"$\Omega$")
        ax.set_ylabel(r"$a$")
    fig.colorbar(im, ax=axes[0, fe.size - 1], label=r"largest $|\mu|$ (Floquet)")
    axes[0, 0].legend(loc="lower left", fontsize=7)
    meanings = ds["omega_sweep_response"].attrs["flag_meanings"].split()
    values = list(ds["omega_sweep_response"].attrs["flag_values"])
    colours = [RESPONSE_COLOURS.get(mn, "#000000") for mn in meanings]
    cmap = ListedColormap(colours)
    for row, (dim, rname, lname, xlog) in enumerate(
            (("omega_sweep", "omega_sweep_response", "omega_sweep_lyapunov", False),
             ("a_sweep", "a_sweep_response", "a_sweep_lyapunov", True)), start=1):
        x = ds[dim].values
        for j, e in enumerate(se):
            ax = axes[row, j]
            lam = ds[lname].values[j]
            idx = np.searchsorted(values, ds[rname].values[j])
            ax.pcolormesh(_edges(x, xlog), [-1.05, -0.85], idx[None, :], cmap=cmap, vmin=-0.5,
                          vmax=len(values) - 0.5, shading="auto", rasterized=True)
            # endless sticking has no exponent worth drawing (the map is constant)
            moving = ds[rname].values[j] != RESPONSE_CODES["stick"]
            ax.plot(x, np.where(moving, np.clip(lam, -0.8, 0.5), np.nan), color="k", lw=0.8)
            ax.axhline(0.0, color=GREY_LINE, lw=0.6)
            ax.set_ylim(-1.05, 0.5)
            ax.set_ylabel(r"largest exponent $\lambda$ (clipped at $-0.8$)")
            if xlog:
                ax.set_xscale("log")
                ax.set_xlabel(r"$a$")
                ax.set_title(rf"(c) $\Omega = 1/3$, $\eta = {_frac(e)}$")
            else:
                ax.set_xlabel(r"$\Omega$")
                ax.set_title(rf"(b) $a = 10$, $\eta = {_frac(e)}$")
                m = np.isclose(ds["boundary_eta"].values, e)
                styles = {"(11)": ("#1f5fbf", "-"), "(12)": ("#1f5fbf", ":"),
                          "(17)": ("#c2185b", "--")}
                for cond, om_b in zip(ds["boundary_condition"].values[m],
                                      ds["boundary_Omega"].values[m]):
                    c, ls = styles[str(cond)]
                    ax.axvline(om_b, color=c, ls=ls, lw=0.8)
            ax.set_xlim(x.min(), x.max())
    for ax in axes.ravel():
        if not ax.has_data():
            ax.axis("off")
    handles = [Patch(color=c, label=mn) for c, mn in zip(colours, meanings)]
    handles += [plt.Line2D([], [], color="#1f5fbf", label="(11) boundary"),
                plt.Line2D([], [], color="#1f5fbf", ls=":", label="(12) boundary"),
                plt.Line2D([], [], color="#c2185b", ls="--", label="(17) boundary"),
                plt.Line2D([], [], color="k", label=r"largest exponent $\lambda$")]
    fig.legend(handles=handles, loc="lower center", ncol=5, frameon=False,
               bbox_to_anchor=(0.5, -0.04))
    fig.tight_layout()
    return fig


GREY_LINE = "#999999"


def _edges(x, log):
    """Cell edges around the grid values (geometric midpoints on a log axis)."""
    t = np.log(x) if log else np.asarray(x, dtype=float)
    mid = 0.5 * (t[1:] + t[:-1])
    e = np.concatenate(([t[0] - (mid[0] - t[0])], mid, [t[-1] + (t[-1] - mid[-1])]))
    return np.exp(e) if log else e
