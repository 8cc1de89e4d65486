"""Figures of recorded ground motions: one response, and isolator spectra (issue 25).

* :func:`record_response_figure` -- ground acceleration, the displacement u(t) relative to
  the friction surface with the sticking intervals shaded, and the force-displacement loop,
  from :func:`stickslip.records.isolator_response` with ``dt``;
* :func:`hybrid_response_figure` -- the hybrid isolator (a bilinear hysteretic bearing
  beside the slider, ``spring="bilinear"``): u(t) and the bearing's plastic part, the
  bearing force against u (its hysteresis loops) and where the input energy went;
* :func:`spectrum_maps` -- filled contours of peak displacement, residual displacement and
  peak total acceleration over (isolation period, friction), one row per record;
* :func:`spectrum_lines` -- the classic design chart: peak displacement against the period
  for several friction coefficients, one panel per record.

Drawn from the datasets alone (never from paths), in the package's style
(:mod:`stickslip.paper.plotting`).
"""

from __future__ import annotations

import numpy as np

from .plotting import BLUE, GREY, RED, _plt

__all__ = ["record_response_figure", "hybrid_response_figure", "spectrum_maps",
           "spectrum_lines", "SPECTRUM_PANELS", "isolator_trade_figure"]

G = 9.80665

#: variable -> (panel title, scale to the drawn unit, drawn unit, signed)
SPECTRUM_PANELS = {
    "peak_displacement": ("peak displacement", 100.0, "cm", False),
    "residual_displacement": ("residual displacement", 100.0, "cm", True),
    "peak_total_acceleration": ("peak total acceleration", 1.0 / G, "g", False),
}


def _record_title(ds):
    a = ds.attrs
    eta = a.get("eta", 1.0)
    mus = (f", $\\mu_s = {a['mu_static']:g}$" if isinstance(a.get("mu_static"), float)
           and eta != 1.0 else "")
    return (f"{a.get('record', '')}, {a.get('configuration', 'isolator')}: "
            f"$T = {a['period']:g}$ s, $\\mu = {a['mu']:g}${mus}, $\\zeta = {a['zeta']:g}$")


def _draw_ground(ax, t, ds):
    """The ground acceleration (g) against t, its time labels left to the panel below."""
    ax.plot(t, ds["ground_acceleration"].values / G, color="k", lw=0.6)
    ax.set_ylabel(r"$\ddot{x}_g$ (g)")
    ax.tick_params(labelbottom=False)


def _mark_history(ax, t, u, stick, ds):
    """On the u(t) panel (cm): the sticking intervals shaded, the residual displacement
    (dashed), the peak (dot) and the axes' labels."""
    ax.fill_between(t, 0, 1, where=stick, color=BLUE, alpha=0.15, lw=0,
                    transform=ax.get_xaxis_transform(), label="sticking")
    ax.axhline(100.0 * float(ds["residual_displacement"]), color=GREY, lw=0.8, ls="--",
               label="residual")
    tp = float(ds["time_of_peak_displacement"])
    up = float(np.interp(tp, t, u)) if t.size else 0.0
    ax.plot([tp], [100.0 * up], "o", ms=3.5, color=RED,
            label=f"peak {100.0 * float(ds['peak_displacement']):.3g} cm")
    ax.set_ylabel(r"$u = x - x_g$ (cm)")
    ax.set_xlabel("t (s)")


def record_response_figure(ds):
    """Ground acceleration, u(t) with sticking shaded, and the force-displacement loop.

    A hybrid isolator's dataset (``spring="bilinear"``) is drawn by
    :func:`hybrid_response_figure`.
    """
    if ds.attrs.get("spring") == "bilinear":
        return hybrid_response_figure(ds)
    plt = _plt()
    t = ds["time"].values
    u = ds["displacement"].values
    stick = ds["sticking"].values.astype(bool)
    fig = plt.figure(figsize=(9.0, 4.6))
    gs = fig.add_gridspec(2, 2, width_ratios=(1.7, 1.0))
    ax_g = fig.add_subplot(gs[0, 0])
    ax_u = fig.add_subplot(gs[1, 0], sharex=ax_g)
    ax_f = fig.add_subplot(gs[:, 1])
    _draw_ground(ax_g, t, ds)
    ax_u.plot(t, 100.0 * u, color="k", lw=0.8)
    _mark_history(ax_u, t, u, stick, ds)
    ax_u.legend(loc="upper right", frameon=False)
    # the force on the mass per unit weight, -x''/g (spring + dashpot + friction)
    force = -ds["total_acceleration"].values / G
    ax_f.plot(100.0 * u, force, color="k", lw=0.6)
    ax_f.set_xlabel(r"$u$ (cm)")
    ax_f.set_ylabel(r"$-\ddot{x}/g$ (force on the mass per weight)")
    ax_f.axhline(0.0, color=GREY, lw=0.5)
    ax_f.axvline(0.0, color=GREY, lw=0.5)
    fig.suptitle(_record_title(ds), fontsize=9)
    fig.tight_layout()
    return fig


#: (variable, label, colour) of the energy panel of :func:`hybrid_response_figure`
_HYBRID_ENERGIES = (("friction_energy", "friction", BLUE),
                    ("hysteretic_energy", "bearing (hysteretic)", RED),
                    ("damping_energy", "dashpot", GREY),
                    ("final_energy", "stored at rest", "k"))


def _hybrid_title(ds):
    a = ds.attrs
    return (_record_title(ds) + f"; bearing $\\alpha = {a['alpha']:g}$, "
            f"$u_y = {100.0 * a['u_y']:.3g}$ cm ($T$ elastic)")


def _draw_energies(ax, ds):
    """Input energy (one bar) beside its parts stacked (friction + ... + stored)."""
    bottom = 0.0
    for name, label, colour in _HYBRID_ENERGIES:
        if name in ds:
            v = float(ds[name])
            ax.bar(1, v, bottom=bottom, color=colour, alpha=0.75, width=0.6, label=label)
            bottom += v
    if "input_energy" in ds:
        ax.bar(0, float(ds["input_energy"]), color="0.6", width=0.6)
    ax.set_xticks([0, 1], ["input", "dissipated\n+ stored"])
    ax.set_xlim(-0.5, 3.0)
    ax.set_ylabel(r"energy (J kg$^{-1}$)")
    ax.legend(loc="center right", frameon=False, fontsize=6)


def hybrid_response_figure(ds):
    """The hybrid isolator on a record: u(t), the bearing's loops, the energies.

    Left, the ground acceleration, and the displacement u = x - x_g relative to the
    ground with the sticking intervals shaded, the bearing's plastic part z, the peak
    (dot) and the residual displacement (dashed); right, the bearing force per unit weight
    r/g against u (its hysteresis loops; dotted, the post-yield branches
    r = alpha k u +- (1 - alpha) k u_y)
    and the input energy beside where it went (friction, the bearing's hysteresis, the
    dashpot, stored at rest).

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stickslip.records.isolator_response` with ``spring="bilinear"`` and ``dt``
        (the time history with ``spring_force`` and ``plastic_part``).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    KeyError
        ``ds`` has no time history (computed without ``dt``).
    """
    plt = _plt()
    t = ds["time"].values
    u = ds["displacement"].values
    stick = ds["sticking"].values.astype(bool)
    fig = plt.figure(figsize=(9.0, 5.2))
    gs = fig.add_gridspec(3, 2, width_ratios=(1.7, 1.0), height_ratios=(1.0, 1.4, 1.4))
    ax_g = fig.add_subplot(gs[0, 0])
    ax_u = fig.add_subplot(gs[1:, 0], sharex=ax_g)
    ax_f = fig.add_subplot(gs[:2, 1])
    ax_e = fig.add_subplot(gs[2, 1])
    _draw_ground(ax_g, t, ds)
    ax_u.plot(t, 100.0 * u, color="k", lw=0.8, label="$u$")
    ax_u.plot(t, 100.0 * ds["plastic_part"].values, color=RED, lw=0.6,
              label="bearing's plastic part $z$")
    _mark_history(ax_u, t, u, stick, ds)
    ax_u.legend(loc="best", frameon=False, fontsize=7)
    # the bearing force per unit weight: r = alpha k u + (1 - alpha) k z
    ax_f.plot(100.0 * u, ds["spring_force"].values / G, color="k", lw=0.6)
    # the post-yield branches r = alpha k u +- (1 - alpha) k u_y the loops yield along
    a = ds.attrs
    k = (2.0 * np.pi / a["period"]) ** 2
    ue = np.array([u.min(), u.max()]) if u.size else np.zeros(2)
    for sign in (-1.0, 1.0):
        ax_f.plot(100.0 * ue, (a["alpha"] * k * ue + sign * (1.0 - a["alpha"]) * k * a["u_y"])
                  / G, color=GREY, lw=0.6, ls=":")
    ax_f.set_xlabel(r"$u$ (cm)")
    ax_f.set_ylabel(r"bearing force per weight $r/g$")
    ax_f.axhline(0.0, color=GREY, lw=0.5)
    ax_f.axvline(0.0, color=GREY, lw=0.5)
    _draw_energies(ax_e, ds)
    fig.suptitle(_hybrid_title(ds), fontsize=9)
    fig.tight_layout()
    return fig


def spectrum_maps(ds, variables=None):
    """Filled contours over (period, mu): one row per record, one column per quantity."""
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.ticker import MaxNLocator

    plt = _plt()
    variables = [v for v in (variables or SPECTRUM_PANELS) if v in ds]
    recs = [str(r) for r in ds["record"].values]
    T = ds["period"].values
    mu = ds["mu"].values
    fig, axes = plt.subplots(len(recs), len(variables), squeeze=False, sharex=True,
                             sharey=True,
                             figsize=(3.2 * len(variables), 2.3 * len(recs) + 0.4))
    for i, rec in enumerate(recs):
        for j, name in enumerate(variables):
            title, scale, unit, signed = SPECTRUM_PANELS[name]
            ax = axes[i, j]
            z = scale * ds[name].sel(record=rec).values.T  # (mu, period)
            finite = z[np.isfinite(z)]
            kw = {"levels": 12}
            if signed and finite.size:
                lim = max(float(np.abs(finite).max()), 1e-12)
                levels = MaxNLocator(12, symmetric=True).tick_values(-lim, lim)
                kw.update(cmap="RdBu_r", norm=TwoSlopeNorm(0.0, levels[0], levels[-1]),
                          levels=levels)
            else:
                kw["cmap"] = "viridis"
            if T.size > 1 and mu.size > 1 and finite.size and np.ptp(finite) > 0:
                cs = ax.contourf(T, mu, z, **kw)
                fig.colorbar(cs, ax=ax, label=unit)
            else:
                ax.text(0.5, 0.5, "constant" if finite.size else "no data",
                        transform=ax.transAxes, ha="center", va="center")
            if i == 0:
                ax.set_title(title)
            if j == 0:
                ax.set_ylabel(f"{rec}\n" + r"$\mu$")
            if i == len(recs) - 1:
                ax.set_xlabel("T (s)")
    fig.suptitle(_spectrum_title(ds), fontsize=9)
    fig.tight_layout()
    return fig


def _spectrum_title(ds):
    a = ds.attrs
    return (f"exact {a.get('configuration', 'isolator')} response, "
            f"$\\eta = \\mu/\\mu_s = {a.get('eta', 1.0):g}$, $\\zeta = {a.get('zeta', 0.0):g}$")


def mu_line_indices(n_mu, n_lines):
    """Indices of ``n_lines`` friction coefficients spread over a grid of ``n_mu``."""
    k = max(1, min(int(n_lines), n_mu))
    return sorted({int(round(x)) for x in np.linspace(0, n_mu - 1, k)})


def spectrum_lines(ds, mu_lines=5):
    """Peak displacement against the isolation period for several mu, one panel per record."""
    plt = _plt()
    recs = [str(r) for r in ds["record"].values]
    T = ds["period"].values
    mu = ds["mu"].values
    idx = mu_line_indices(mu.size, mu_lines)
    ncol = min(len(recs), 2)
    nrow = -(-len(recs) // ncol)
    fig, axes = plt.subplots(nrow, ncol, squeeze=False, sharex=True,
                             figsize=(3.8 * ncol, 2.7 * nrow + 0.3))
    cmap = plt.get_cmap("viridis")
    for i, rec in enumerate(recs):
        ax = axes[i // ncol, i % ncol]
        for n, k in enumerate(idx):
            y = 100.0 * ds["peak_displacement"].sel(record=rec).isel(mu=k).values
            ax.plot(T, y, color=cmap(n / max(len(idx) - 1, 1)), lw=1.1,
                    marker="." if T.size < 12 else None, label=rf"$\mu = {mu[k]:.3g}$")
        ax.set_title(rec)
        if i % ncol == 0:
            ax.set_ylabel("peak displacement (cm)")
        if i + ncol >= len(recs):
            ax.set_xlabel("T (s)")
        ax.set_ylim(bottom=0)
        if i == 0:
            ax.legend(frameon=False, fontsize=7)
    for j in range(len(recs), nrow * ncol):
        axes[j // ncol, j % ncol].set_visible(False)
    fig.suptitle(_spectrum_title(ds), fontsize=9)
    fig.tight_layout()
    return fig


def isolator_trade_figure(ds):
    """OpenSees against the exact isolator: |error| of the peak (relative) and of the
    residual displacement (mm) against CPU seconds, one line per initial stiffness
    k_i through its steps per sample (in that order: Newton's failures make a coarse step
    cost more); the exact runs' CPU times as vertical lines."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6))
    method = ds["method"].values
    ok = ds["ok"].values == 1
    cpu = ds["cpu_seconds"].values
    kfs = ds["k_init_factor"].values
    steps = ds["steps_per_sample"].values
    panels = ((axes[0], np.abs(ds["peak_rel_error"].values), "|peak error| / peak"),
              (axes[1], 1e3 * np.abs(ds["residual_error"].values), "|residual error| (mm)"))
    colours = plt.get_cmap("viridis")
    opensees_kfs = sorted({float(k) for k, m in zip(kfs, method) if m == "opensees"})
    for ax, err, label in panels:
        for i, kf in enumerate(opensees_kfs):
            m = ok & (method == "opensees") & (kfs == kf)
            if m.any():
                order = np.argsort(steps[m])  # along the refinement of the step
                ax.plot(cpu[m][order], np.maximum(err[m][order], 1e-16), "o-", ms=4,
                        color=colours(i / max(1, len(opensees_kfs) - 1) * 0.85),
                        label=f"OpenSees $k_i = 10^{{{np.log10(kf):.3g}}}\\,k$")
        for name, ls in (("exact", "-"), ("exact_no_energy", ":")):
            m = method == name
            if m.any():
                ax.axvline(float(cpu[m][0]), color=RED, ls=ls,
                           label="exact" + (" (no energy budget)" if ls == ":" else ""))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU seconds")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=6)
    a = ds.attrs
    fig.suptitle(f"{a.get('record', '')}: $T = {a['period']:g}$ s, $\\mu = {a['mu']:g}$ "
                 f"(exact peak {100 * a['exact_peak_displacement']:.3g} cm)", fontsize=9)
    fig.tight_layout()
    return fig
