"""Studies of the extended model: datasets, the Den Hartog disagreement table, figures.

* :func:`viscous_response_maps` -- simulated long-term responses over (a, Omega) for
  several dashpot ratios zeta (A fixed) with Den Hartog's combined Coulomb + viscous
  non-stop boundary (:func:`stickslip.analysis.maps.g_viscous`) on the same grid;
* :func:`den_hartog_disagreements` -- the points where the simulated response and
  the boundary disagree (a table), and :func:`den_hartog_summary` (counts per zeta);
* :func:`spring_support_study` -- the response at a = 10, eta = 1/3 over the spring
  support's amplitude a_A and frequency Omega_A (Omega_A != Omega);
* :func:`spring_support_bifurcation` -- slide-end positions against a_A (a
  bifurcation diagram of the spring support's amplitude at fixed Omega_A);
* :func:`plot_viscous_maps`, :func:`plot_spring_support_study`,
  :func:`plot_spring_support_bifurcation` -- their figures.

Every dataset carries CF metadata (``units``, ``long_name``, flags).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..analysis import maps

__all__ = ["viscous_response_maps", "classify_viscous_points", "viscous_maps_from_points",
           "den_hartog_disagreements", "den_hartog_summary",
           "spring_support_study", "spring_support_bifurcation", "plot_viscous_maps",
           "plot_spring_support_study", "plot_spring_support_bifurcation"]

_EXT_ATTRS = {
    "zeta": {"long_name": "damping ratio c/(2 sqrt(k m))", "units": "1"},
    "a_A": {"long_name": "spring support amplitude A_A/x_s", "units": "1"},
    "Omega_A": {"long_name": "spring support frequency ratio omega_A/omega", "units": "1"},
}


def viscous_response_maps(a_range=(0.3, 30.0), Omega_range=(0.1, 2.0), n_a=40, n_Omega=40,
                          eta=1 / 3, zetas=(0.0, 0.05, 0.2), n_transient=300, n_record=100,
                          threads=None):
    """Simulated responses and Den Hartog's non-stop boundary over a log (a, Omega) grid.

    Parameters
    ----------
    a_range, Omega_range : (float, float)
        Grid extents (log-spaced, ``n_a`` by ``n_Omega`` points).
    eta : float
        Friction ratio.
    zetas : sequence of float
        Dashpot ratios (``zeta = 0`` runs the paper's kernel).
    n_transient, n_record : int
        Forcing periods discarded and recorded by the classification.
    threads : int, optional
        numba threads.

    Returns
    -------
    xarray.Dataset
        ``response(zeta, a, Omega)`` (flags of :data:`stickslip.analysis.classification.RESPONSES`),
        ``n_stick_per_period``, ``nonstop_predicted(zeta, a, Omega)`` (a > eta g_zeta),
        ``a_boundary(zeta, Omega)`` = eta g_zeta(Omega) (and ``a_boundary_fine`` on 400
        values of Omega, for drawing).

    Raises
    ------
    ParameterError
        A parameter outside its range.
    """
    a = np.geomspace(*a_range, n_a)
    om = np.geomspace(*Omega_range, n_Omega)
    zetas = np.asarray(zetas, dtype=float)
    Z, AA, OM = np.meshgrid(zetas, a, om, indexing="ij")
    ds = classify_viscous_points(AA.ravel(), OM.ravel(), eta, Z.ravel(),
                                 n_transient=n_transient, n_record=n_record, threads=threads)
    return viscous_maps_from_points(ds, zetas, a, om, eta, Omega_range=Omega_range)


_POINT_VARIABLES = ("response", "period", "lyapunov", "n_stick_per_period", "converged",
                    "status")


def classify_viscous_points(a, Omega, eta, zeta, *, n_transient, n_record, threads=None):
    """Classify flat points (A fixed), one batch per value of zeta (zeta = 0: today's kernel).

    Returns a Dataset along ``point`` with ``response``, ``period``, ``lyapunov``,
    ``n_stick_per_period``, ``converged``, ``status`` and the coordinates ``a``,
    ``Omega``, ``zeta`` -- the same variables whatever the zetas of the batch, so
    chunks combine.

    Raises
    ------
    ParameterError
        A parameter outside its range.
    """
    from stickslip.analysis.classification import classify_batch

    a, Omega, zeta = (np.asarray(v, dtype=float).ravel() for v in (a, Omega, zeta))
    out = {}
    attrs = {}
    for z in np.unique(zeta):
        idx = np.flatnonzero(zeta == z)
        ds = classify_batch(a[idx], Omega[idx], eta, zeta=float(z), n_transient=n_transient,
                            n_record=n_record, threads=threads)
        for name in _POINT_VARIABLES:
            if name not in out:
                out[name] = np.zeros(a.size, dtype=ds[name].dtype)
                attrs[name] = dict(ds[name].attrs)
            out[name][idx] = ds[name].values
    from stickslip.model.metadata import PARAM_ATTRS

    return xr.Dataset({k: ("point", v, attrs[k]) for k, v in out.items()},
                      coords={"a": ("point", a, PARAM_ATTRS["a"]),
                              "Omega": ("point", Omega, PARAM_ATTRS["Omega"]),
                              "zeta": ("point", zeta, _EXT_ATTRS["zeta"])},
                      attrs={"eta": float(eta), "n_transient": n_transient,
                             "n_record": n_record})


def viscous_maps_from_points(ds, zetas, a, Omega, eta, *, Omega_range=None):
    """Reshape a classified flat ``point`` dataset to (zeta, a, Omega) and add the boundary.

    ``ds`` holds the points of ``meshgrid(zetas, a, Omega, indexing="ij")`` in that
    order (``response``, ``n_stick_per_period`` at least); the result is the dataset of
    :func:`viscous_response_maps`.
    """
    from stickslip.analysis.classification import RESPONSES
    from stickslip.model.metadata import PARAM_ATTRS, flag_attrs

    zetas = np.asarray(zetas, dtype=float)
    a = np.asarray(a, dtype=float)
    om = np.asarray(Omega, dtype=float)
    shape = (zetas.size, a.size, om.size)
    resp = np.asarray(ds["response"].values, dtype=np.int8).reshape(shape)
    nst = np.asarray(ds["n_stick_per_period"].values, dtype=np.int32).reshape(shape)
    bound = np.stack([eta * maps.g_viscous(om, z) for z in zetas])
    pred = (a[None, :, None] > bound[:, None, :]).astype(np.int8)
    lo, hi = Omega_range if Omega_range is not None else (om.min(), om.max())
    om_fine = np.geomspace(lo, hi, 400)  # the boundary drawn finer than the grid
    bound_fine = np.stack([eta * maps.g_viscous(om_fine, z) for z in zetas])
    return xr.Dataset(
        {
            "response": (("zeta", "a", "Omega"), resp,
                         flag_attrs(RESPONSES, "simulated long-term response from x = v = 0")),
            "n_stick_per_period": (("zeta", "a", "Omega"), nst,
                                   {"long_name": "stick phases per orbit period",
                                    "units": "1"}),
            "nonstop_predicted": (("zeta", "a", "Omega"), pred,
                                  flag_attrs({0: "false", 1: "true"},
                                             "Den Hartog non-stop cycle exists "
                                             "(a > eta g_zeta(Omega))")),
            "a_boundary": (("zeta", "Omega"), bound,
                           {"long_name": "Den Hartog non-stop boundary eta g_zeta(Omega)",
                            "units": "1"}),
            "a_boundary_fine": (("zeta", "Omega_fine"), bound_fine,
                                {"long_name": "Den Hartog non-stop boundary eta g_zeta(Omega) "
                                              "on a fine Omega grid", "units": "1"}),
        },
        coords={"zeta": ("zeta", zetas, _EXT_ATTRS["zeta"]), "a": ("a", a, PARAM_ATTRS["a"]),
                "Omega": ("Omega", om, PARAM_ATTRS["Omega"]),
                "Omega_fine": ("Omega_fine", om_fine, PARAM_ATTRS["Omega"])},
        attrs={"eta": float(eta), **{k: ds.attrs[k] for k in ("n_transient", "n_record")
                                     if k in ds.attrs}})


def den_hartog_disagreements(ds):
    """Points where the simulation and Den Hartog's boundary disagree (a table).

    A disagreement is either a simulated ``slide`` response where the boundary says
    no non-stop cycle exists (impossible for the symmetric cycle: a different
    sliding orbit, or a failure of the boundary), or a point above the boundary
    whose simulation from rest does not end on it (the cycle exists but another
    attractor -- sticking, stick-slip -- captures the start, or the run has not
    settled).

    Returns
    -------
    pandas.DataFrame
        Columns ``zeta, a, Omega, response, a_boundary, kind`` (``kind`` is
        ``"slide_below_boundary"`` or ``"not_slide_above_boundary"``), sorted.
    """
    import pandas as pd

    from stickslip.analysis.classification import RESPONSE_CODES, RESPONSES

    slide = ds.response.values == RESPONSE_CODES["slide"]
    pred = ds.nonstop_predicted.values == 1
    rows = []
    for kind, mask in (("slide_below_boundary", slide & ~pred),
                       ("not_slide_above_boundary", ~slide & pred)):
        for iz, ia, io in zip(*np.nonzero(mask)):
            rows.append({"zeta": float(ds.zeta.values[iz]), "a": float(ds.a.values[ia]),
                         "Omega": float(ds.Omega.values[io]),
                         "response": RESPONSES[int(ds.response.values[iz, ia, io])],
                         "a_boundary": float(ds.a_boundary.values[iz, io]), "kind": kind})
    df = pd.DataFrame(rows, columns=["zeta", "a", "Omega", "response", "a_boundary", "kind"])
    return df.sort_values(["zeta", "Omega", "a"]).reset_index(drop=True)


def den_hartog_summary(ds):
    """Per zeta: points, simulated slides, predicted non-stop, and both kinds of disagreement.

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    from stickslip.analysis.classification import RESPONSE_CODES

    rows = []
    for iz, z in enumerate(ds.zeta.values):
        slide = ds.response.values[iz] == RESPONSE_CODES["slide"]
        pred = ds.nonstop_predicted.values[iz] == 1
        rows.append({"zeta": float(z), "points": int(slide.size), "slide": int(slide.sum()),
                     "predicted_nonstop": int(pred.sum()),
                     "slide_below_boundary": int((slide & ~pred).sum()),
                     "not_slide_above_boundary": int((~slide & pred).sum())})
    return pd.DataFrame(rows)


def spring_support_study(a=10.0, Omega=0.6, eta=1 / 3, zeta=0.0, a_A=None, Omega_A=None,
                         n_transient=300, n_record=100, threads=None):
    """Long-term response over the spring support's amplitude and frequency.

    Parameters
    ----------
    a, Omega, eta, zeta : float
        The base forcing (the paper's a = 10, eta = 1/3) and the dashpot.
    a_A, Omega_A : array_like, optional
        Grid of the spring support's amplitude (default 0 ... 8, 33 values) and
        frequency ratio (default 0.1 ... 2, 39 log-spaced values and ``Omega``).

    Returns
    -------
    xarray.Dataset
        ``response``, ``lyapunov``, ``n_stick_per_period``, ``max_abs_slide_end_x`` and
        ``stick_fraction`` (fraction of the record spent sticking) over
        ``(a_A, Omega_A)``.

    Raises
    ------
    ParameterError
        A parameter outside its range.
    """
    from stickslip.analysis.classification import RESPONSES
    from stickslip.analysis.classification import classify_batch
    from stickslip.solve.sweep import run_sweep_extended
    from stickslip.model.metadata import flag_attrs

    a_A = np.linspace(0.0, 8.0, 33) if a_A is None else np.asarray(a_A, dtype=float)
    Omega_A = (np.unique(np.r_[np.geomspace(0.1, 2.0, 39), Omega]) if Omega_A is None
               else np.asarray(Omega_A, dtype=float))
    OA, AA = np.meshgrid(Omega_A, a_A)
    shape = AA.shape
    # one record per point, as the study always was (no extension beyond it)
    ds = classify_batch(a, Omega, eta, zeta=zeta, a_A=AA.ravel(), Omega_A=OA.ravel(),
                        n_transient=n_transient, n_record=n_record, threads=threads,
                        max_periods=n_transient + n_record)
    r = run_sweep_extended(a, Omega, eta, zeta=zeta, a_A=AA.ravel(), Omega_A=OA.ravel(),
                           n_transient=n_transient, n_record=n_record, outputs=("counts",),
                           threads=threads)
    T = 2 * np.pi / Omega
    frac = r["stick_time"].sum(axis=1) / (n_record * T)

    def grid(v):
        return np.asarray(v).reshape(shape)

    return xr.Dataset(
        {
            "response": (("a_A", "Omega_A"), grid(ds.response.values),
                         flag_attrs(RESPONSES, "long-term response from x = v = 0")),
            "lyapunov": (("a_A", "Omega_A"), grid(ds.lyapunov.values),
                         {"long_name": "largest Lyapunov exponent of the stroboscopic map "
                                       "(per forcing period of the base)", "units": "1"}),
            "n_stick_per_period": (("a_A", "Omega_A"), grid(ds.n_stick_per_period.values),
                                   {"long_name": "stick phases per orbit period "
                                                 "(periodic only)", "units": "1"}),
            "max_abs_slide_end_x": (("a_A", "Omega_A"), grid(ds.max_abs_slide_end_x.values),
                                    {"long_name": "largest |x| at a slide end in the record",
                                     "units": "1"}),
            "stick_fraction": (("a_A", "Omega_A"), grid(frac),
                               {"long_name": "fraction of the record spent sticking",
                                "units": "1"}),
        },
        coords={"a_A": ("a_A", a_A, _EXT_ATTRS["a_A"]),
                "Omega_A": ("Omega_A", Omega_A, _EXT_ATTRS["Omega_A"])},
        attrs={"a": float(a), "Omega": float(Omega), "eta": float(eta), "zeta": float(zeta),
               "n_transient": n_transient, "n_record": n_record})


def spring_support_bifurcation(a_A=None, *, a=10.0, Omega=0.6, eta=1 / 3, zeta=0.0,
                               Omega_A=0.85, phi_A=0.0, n_transient=300, n_record=60,
                               threads=None, max_slide_ends_per_period=64):
    """Slide-end positions of the recorded periods against the spring support's amplitude.

    The layout of :func:`stickslip.paper.scenes.bifurcation_chunk` with ``a_A`` swept:
    ``x_tilde(a_A, slide_end)``, ``sticks(a_A, slide_end)`` (flags, -1 fill),
    ``n_slide_ends(a_A)``, ``status(a_A)``.

    Raises
    ------
    ParameterError
        A parameter outside its range.
    """
    from stickslip.kernels import engine as eng
    from stickslip.solve.sweep import run_sweep_extended
    from stickslip.model.metadata import PARAM_ATTRS, flag_attrs
    from stickslip.solve.trajectory import RUN_STATUS

    a_A = np.linspace(0.0, 6.0, 241) if a_A is None else np.asarray(a_A, dtype=float)
    res = run_sweep_extended(a, Omega, eta, zeta=zeta, a_A=a_A, Omega_A=Omega_A, phi_A=phi_A,
                             n_transient=n_transient, n_record=n_record,
                             outputs=("slide_ends",), threads=threads,
                             max_slide_ends_per_period=max_slide_ends_per_period)
    n_se = res["n_slide_ends"]
    width = int(min(max(n_se.max(initial=0), 1), res["slide_x"].shape[1]))
    x = res["slide_x"][:, :width]
    sticks = res["slide_sticks"][:, :width]
    stuck = (res["status"] == eng.RUN_STUCK_FOREVER) & (n_se == 0)
    x[stuck, 0] = res["final"][stuck, eng.FINAL_LAST_SLIDE_END_X]
    sticks[stuck, 0] = 1
    ds = xr.Dataset(
        {
            "x_tilde": (("a_A", "slide_end"), x,
                        {"long_name": "position x/x_s where a sliding phase ends (v_rel = 0)",
                         "units": "1"}),
            "sticks": (("a_A", "slide_end"), sticks,
                       flag_attrs({0: "keeps_sliding", 1: "sticking_starts"},
                                  "outcome at the slide end")),
            "n_slide_ends": ("a_A", n_se.astype(np.int32),
                             {"long_name": "slide ends in the recorded periods", "units": "1"}),
            "status": ("a_A", res["status"].astype(np.int8),
                       flag_attrs(RUN_STATUS, "outcome of the run")),
        },
        coords={"a_A": ("a_A", a_A, _EXT_ATTRS["a_A"]),
                "slide_end": ("slide_end", np.arange(width),
                              {"long_name": "index of a slide end in the recorded periods",
                               "units": "1"}),
                "a": ((), float(a), PARAM_ATTRS["a"]),
                "Omega": ((), float(Omega), PARAM_ATTRS["Omega"]),
                "eta": ((), float(eta), PARAM_ATTRS["eta"]),
                "zeta": ((), float(zeta), _EXT_ATTRS["zeta"]),
                "Omega_A": ((), float(Omega_A), _EXT_ATTRS["Omega_A"])},
        attrs={"swept": "a_A", "n_transient": n_transient, "n_record": n_record,
               "phi_A": float(phi_A), "truncated_points": int(res["slide_truncated"].sum())})
    ds["sticks"].encoding["_FillValue"] = np.int8(-1)
    return ds


def _response_colours():
    """The shared response colours (:data:`plotting.RESPONSE_COLOURS`) in code order."""
    from stickslip.analysis.classification import RESPONSES

    from .plotting import RESPONSE_COLOURS

    return [RESPONSE_COLOURS[RESPONSES[k]] for k in sorted(RESPONSES)]


def _response_cmap():
    from matplotlib.colors import BoundaryNorm, ListedColormap

    cmap = ListedColormap(_response_colours())
    return cmap, BoundaryNorm(np.arange(-0.5, 6.5), cmap.N)


def _legend(ax):
    from matplotlib.patches import Patch

    from stickslip.analysis.classification import RESPONSES

    colours = _response_colours()
    ax.legend(handles=[Patch(color=colours[k], label=v) for k, v in sorted(RESPONSES.items())],
              loc="lower left", fontsize=6, framealpha=0.8)


def plot_viscous_maps(ds):
    """One panel per zeta: simulated responses, Den Hartog's boundary drawn over them."""
    from .plotting import _plt

    plt = _plt()
    nz = ds.sizes["zeta"]
    fig, axes = plt.subplots(1, nz, figsize=(3.2 * nz, 3.0), sharey=True, squeeze=False)
    cmap, norm = _response_cmap()
    for i, ax in enumerate(axes[0]):
        ax.pcolormesh(ds.Omega.values, ds.a.values, ds.response.values[i], cmap=cmap,
                      norm=norm, shading="nearest")
        b = ds.a_boundary_fine.values[i]
        ax.plot(ds.Omega_fine.values, np.where(np.isfinite(b), b, np.nan), "k-", lw=1.0,
                label="Den Hartog non-stop boundary")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(ds.a.values[0], ds.a.values[-1])
        ax.set_xlabel(r"$\Omega$")
        ax.set_title(rf"$\zeta = {float(ds.zeta.values[i]):g}$, $\eta = {ds.attrs['eta']:.3g}$")
    axes[0, 0].set_ylabel("a")
    _legend(axes[0, 0])
    axes[0, -1].legend(loc="upper right", fontsize=6)
    return fig


def plot_spring_support_study(ds):
    """Response and sticking fraction over (Omega_A, a_A), with Omega_A = Omega marked."""
    from .plotting import _plt

    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(7.0, 3.0), sharey=True)
    cmap, norm = _response_cmap()
    x, y = ds.Omega_A.values, ds.a_A.values
    axes[0].pcolormesh(x, y, ds.response.values, cmap=cmap, norm=norm, shading="nearest")
    _legend(axes[0])
    m = axes[1].pcolormesh(x, y, ds.stick_fraction.values, cmap="Blues", vmin=0, vmax=1,
                           shading="nearest")
    fig.colorbar(m, ax=axes[1], label="fraction of time sticking")
    for ax in axes:
        ax.axvline(ds.attrs["Omega"], color="k", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel(r"$\Omega_A$")
    axes[0].set_ylabel(r"$a_A$")
    fig.suptitle(rf"a = {ds.attrs['a']:g}, $\Omega$ = {ds.attrs['Omega']:g}, "
                 rf"$\eta$ = {ds.attrs['eta']:.3g}, $\zeta$ = {ds.attrs['zeta']:g}", fontsize=9)
    return fig


def plot_spring_support_bifurcation(ds):
    """Slide-end positions against a_A: red keeps sliding, blue sticking starts."""
    from .plotting import BLUE, RED, _plt

    plt = _plt()
    p = ds.a_A.values
    x = ds.x_tilde.values
    st = ds.sticks.values
    pp = np.broadcast_to(p[:, None], x.shape)
    ok = np.isfinite(x)
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    for mask, colour, label in ((ok & (st == 0), RED, "keeps sliding"),
                                (ok & (st == 1), BLUE, "sticking starts")):
        ax.scatter(pp[mask], x[mask], s=0.6, color=colour, lw=0, rasterized=True, label=label)
    ax.set_xlabel(r"$a_A$")
    ax.set_ylabel(r"$\tilde{x}/x_s$")
    ax.set_title(rf"a = {float(ds.a):g}, $\Omega$ = {float(ds.Omega):g}, "
                 rf"$\eta$ = {float(ds.eta):.3g}, $\zeta$ = {float(ds.zeta):g}, "
                 rf"$\Omega_A$ = {float(ds.Omega_A):g}", fontsize=9)
    ax.legend(markerscale=10, loc="upper left")
    ax.set_xlim(p.min(), p.max())
    return fig
