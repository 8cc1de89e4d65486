"""Figures of a shear building on a friction base (docs/building.md).

* :func:`building_response_figure` -- one record: the ground acceleration, the isolator
  (base) displacement with the base's sticking intervals shaded, the worst storey's drift
  isolated and on a fixed base, the base's force-displacement hysteresis, and the peak
  drift and peak absolute floor acceleration profiles against the fixed-base building
  (the dataset of the scene kind ``building_record_response``);
* :func:`building_spectrum_maps` -- filled contours over (isolation period, friction), one
  row per record: the worst storey's peak drift over the fixed-base one, and the peak
  isolator displacement (the scene kind ``building_spectrum``);
* :func:`isolator_force` -- the force the building puts on its isolator, from the floors'
  absolute accelerations (what the hysteresis panel draws).

Drawn from the datasets alone (never from paths), in the package's style
(:mod:`stickslip.paper.plotting`).
"""

from __future__ import annotations

import numpy as np

from .plotting import BLUE, GREY, RED, _plt

__all__ = ["building_response_figure", "building_spectrum_maps", "isolator_force",
           "BUILDING_SPECTRUM_PANELS"]

G = 9.80665

#: panel title, the quantity drawn (a function of the dataset and one record), its unit
BUILDING_SPECTRUM_PANELS = {
    "drift_ratio": "worst peak drift / fixed base",
    "peak_base_displacement": "peak isolator displacement (cm)",
}


def isolator_force(ds):
    """The force of the building on its isolator over the building's weight, against time.

    ``-sum_j m_j a_j / (M_tot g)`` with ``a_j`` the absolute acceleration of floor ``j``
    (the base slab first) and ``m_j`` its mass (``floor_mass``): Newton's law for the whole
    building, whose only horizontal support is the isolator (friction, and the restoring
    spring and dashpot when there are). While the base slides on a flat slider it is
    ``mu_k sgn(u_b')``.

    Parameters
    ----------
    ds : xarray.Dataset
        With ``floor_acceleration(time, floor)`` (m s-2) and ``floor_mass(floor)`` (kg).

    Returns
    -------
    numpy.ndarray
        One value per time sample (dimensionless).

    Raises
    ------
    KeyError
        The dataset lacks ``floor_acceleration`` or ``floor_mass``.
    """
    m = ds["floor_mass"].values
    acc = ds["floor_acceleration"].transpose("time", "floor").values
    return -(acc @ m) / (m.sum() * G)


def _title(ds):
    a = ds.attrs
    n = ds.sizes.get("storey", 0)
    tb = a.get("base_period", -1.0)
    base = (f"flat slider, $\\mu = {a['mu']:g}$" if tb is None or float(tb) <= 0
            else f"$T_b = {a['base_period']:g}$ s, $\\mu = {a['mu']:g}$")
    mus = a.get("mu_static")
    if mus is not None and float(mus) != float(a["mu"]):
        base += f", $\\mu_s = {mus:g}$"
    return f"{a.get('record', '')}: {n}-storey building on a friction base ({base})"


def _worst(ds, name):
    """Index of the storey whose peak ``name`` is largest."""
    return int(np.argmax(ds[name].values))


def building_response_figure(ds):
    """One record: isolator displacement, drift, hysteresis and peak profiles.

    Left, top to bottom: the ground acceleration; the base (isolator) displacement
    relative to the ground, the base's sticking intervals shaded, its peak (dot) and
    residual (dashed); the drift of the storey whose isolated peak is the worst, isolated
    (black) and on a fixed base (red). Right: the isolator force per building weight
    (:func:`isolator_force`) against the base displacement; the peak drift of each storey
    and the peak absolute acceleration of each floor (-1: the base slab), isolated and
    fixed-base.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset of the scene kind ``building_record_response``: ``time``,
        ``ground_acceleration``, ``base_displacement``, ``drift``, ``floor_acceleration``,
        ``floor_mass``, the peaks, and ``fixed_base_*`` (``fixed_base_time``); a
        ``base_sticking`` history shades the sticking intervals when present.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    KeyError
        A variable the figure draws is missing.
    """
    plt = _plt()
    t = ds["time"].values
    fig = plt.figure(figsize=(10.0, 6.4))
    gs = fig.add_gridspec(3, 3, width_ratios=(2.2, 1.0, 1.0))
    ax_g = fig.add_subplot(gs[0, 0])
    ax_u = fig.add_subplot(gs[1, 0], sharex=ax_g)
    ax_d = fig.add_subplot(gs[2, 0], sharex=ax_g)
    ax_h = fig.add_subplot(gs[0:2, 1:])
    ax_pd = fig.add_subplot(gs[2, 1])
    ax_pa = fig.add_subplot(gs[2, 2])
    ax_g.plot(t, ds["ground_acceleration"].values / G, color="k", lw=0.6)
    ax_g.set_ylabel(r"$\ddot{x}_g$ (g)")
    ax_g.tick_params(labelbottom=False)
    _base_history(ax_u, t, ds)
    j = _worst(ds, "peak_drift")
    ax_d.plot(ds["fixed_base_time"].values, 100.0 * ds["fixed_base_drift"].isel(storey=j),
              color=RED, lw=0.6, label="fixed base")
    ax_d.plot(t, 100.0 * ds["drift"].isel(storey=j), color="k", lw=0.7, label="isolated")
    ax_d.set_ylabel(f"drift, storey {j} (cm)")
    ax_d.set_xlabel("t (s)")
    ax_d.legend(loc="upper right", frameon=False, fontsize=7, ncol=2)
    u = ds["base_displacement"].values
    ax_h.plot(100.0 * u, isolator_force(ds), color="k", lw=0.6)
    if "mu" in ds.attrs:
        for s in (-1.0, 1.0):  # the kinetic friction bound of a flat slider
            ax_h.axhline(s * float(ds.attrs["mu"]), color=BLUE, lw=0.6, ls=":")
    ax_h.axhline(0.0, color=GREY, lw=0.5)
    ax_h.axvline(0.0, color=GREY, lw=0.5)
    ax_h.set_xlabel(r"base displacement $u_b$ (cm)")
    ax_h.set_ylabel(r"isolator force / weight $-\sum_j m_j \ddot{x}_j / (M g)$")
    _profile(ax_pd, ds["storey"].values, 100.0 * ds["peak_drift"].values,
             100.0 * ds["fixed_base_peak_drift"].values, "storey", "peak drift (cm)")
    _profile(ax_pa, ds["floor"].values, ds["peak_floor_acceleration"].values / G,
             ds["fixed_base_peak_floor_acceleration"].values / G, "floor (-1: base slab)",
             "peak abs. acc. (g)")
    ax_pa.legend(loc="lower right", frameon=False, fontsize=6)
    fig.suptitle(_title(ds), fontsize=9)
    fig.tight_layout()
    return fig


def _base_history(ax, t, ds):
    """u_b(t) (cm) with the base's sticking shaded, its peak (dot) and residual (dashed)."""
    u = ds["base_displacement"].values
    if "base_sticking" in ds:
        ax.fill_between(t, 0, 1, where=ds["base_sticking"].values.astype(bool), color=BLUE,
                        alpha=0.15, lw=0, transform=ax.get_xaxis_transform(),
                        label="base sticks")
    ax.plot(t, 100.0 * u, color="k", lw=0.8)
    ax.axhline(100.0 * float(ds["residual_base_displacement"]), color=GREY, lw=0.8, ls="--",
               label="residual")
    peak = 100.0 * float(ds["peak_base_displacement"])
    if "time_of_peak_base_displacement" in ds and u.size:
        tp = float(ds["time_of_peak_base_displacement"])  # the continuous-time peak
        up = 100.0 * float(np.interp(tp, t, u))
        ax.plot([tp], [np.sign(up) * peak], "o", ms=3.5, color=RED, label=f"peak {peak:.3g} cm")
    ax.set_ylabel(r"$u_b$ (cm)")
    ax.tick_params(labelbottom=False)
    ax.legend(loc="upper right", frameon=False, fontsize=7)


def _profile(ax, levels, isolated, fixed, what, label):
    """A height profile: one value per storey (or floor) against its index."""
    ax.plot(fixed, levels, "s-", color=RED, ms=3, lw=0.8, label="fixed base")
    ax.plot(isolated, levels, "o-", color="k", ms=3, lw=0.8, label="isolated")
    ax.set_yticks(levels)
    ax.set_ylabel(what)
    ax.set_xlabel(label)
    ax.set_xlim(left=0.0)


def _spectrum_panel(ds, rec, name):
    if name == "drift_ratio":
        return (ds["max_peak_drift"].sel(record=rec)
                / ds["fixed_base_max_peak_drift"].sel(record=rec)).values
    return 100.0 * ds[name].sel(record=rec).values


def building_spectrum_maps(ds):
    """Filled contours over (period, mu): one row per record, drift ratio and isolator
    displacement (:data:`BUILDING_SPECTRUM_PANELS`).

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset of the scene kind ``building_spectrum``: ``max_peak_drift``,
        ``peak_base_displacement`` along ``(record, period, mu)`` and
        ``fixed_base_max_peak_drift(record)``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    KeyError
        A variable the figure draws is missing.
    """
    plt = _plt()
    recs = [str(r) for r in ds["record"].values]
    T = ds["period"].values
    mu = ds["mu"].values
    panels = list(BUILDING_SPECTRUM_PANELS.items())
    fig, axes = plt.subplots(len(recs), len(panels), squeeze=False, sharex=True, sharey=True,
                             figsize=(3.4 * len(panels), 2.3 * len(recs) + 0.4))
    for i, rec in enumerate(recs):
        for j, (name, title) in enumerate(panels):
            ax = axes[i, j]
            z = _spectrum_panel(ds, rec, name).T  # (mu, period)
            finite = z[np.isfinite(z)]
            if T.size > 1 and mu.size > 1 and finite.size and np.ptp(finite) > 0:
                cs = ax.contourf(T, mu, z, levels=12, cmap="viridis")
                fig.colorbar(cs, ax=ax)
            else:
                ax.text(0.5, 0.5, "constant" if finite.size else "no data",
                        transform=ax.transAxes, ha="center", va="center")
            if i == 0:
                ax.set_title(title, fontsize=9)
            if j == 0:
                ax.set_ylabel(f"{rec}\n" + r"$\mu$")
            if i == len(recs) - 1:
                ax.set_xlabel(r"$T_b$ (s)")
    a = ds.attrs
    fig.suptitle(f"{ds.sizes.get('storey', '')}-storey building on a friction base, "
                 f"$\\eta = \\mu/\\mu_s = {a.get('eta', 1.0):g}$", fontsize=9)
    fig.tight_layout()
    return fig
