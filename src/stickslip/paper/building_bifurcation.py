"""The two-mass building under the paper's harmonic base: Fig. 7's diagram, flexible above.

The scene ``building_bifurcation``: the base slab and one storey (Naeim and Kelly's
two-mass model, the slab as heavy as the floor) on the paper's friction base
(:class:`stickslip.HarmonicBuilding`: the paper's spring is the base spring, on the
ground), at the paper's ``(a, eta)``, against ``Omega``, for a few storey-to-base
frequency ratios ``omega_s / omega_b`` (``omega_s = sqrt(k_s / m_s)``, the storey on a
fixed base) and the rigid superstructure.  Beside them, the paper's own Fig. 7 model
(the spring on a fixed support) at the same ``(a, eta)``.  Every row is drawn in the
relative coordinate ``u_b = x - x_B`` of the base, where its sliding phases end in the
recorded periods (red keeps sliding, blue sticks), with strips of the classified
long-term response and the largest Lyapunov exponent
(:func:`stickslip.analysis.building_classification.classify_building` on the section
of ``(q, v)``; the paper's :func:`stickslip.classify_batch` for Fig. 7's row) and the
storey's drift.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError

__all__ = ["two_mass_building", "building_bifurcation", "plot_building_bifurcation",
           "RIGID", "PAPER_FIG7"]

#: Codes of the diagram's rows besides the storey frequency ratios.
RIGID = math.inf  # the rigid superstructure (omega_s / omega_b = inf)
PAPER_FIG7 = -1.0  # the paper's Fig. 7 model (the spring on a fixed support)
_BASE_PERIOD = 2.0  # s: any period gives the same dimensionless model
_MASS = 1.0e5  # kg: likewise


def two_mass_building(ratio, *, eta=1 / 3, damping=0.02, mass_ratio=1.0, mu_static=0.15):
    """The two-mass building: a base slab and one storey with ``omega_s = ratio omega_b``.

    Parameters
    ----------
    ratio : float
        ``omega_s / omega_b`` (> 0; ``inf``: any, the caller runs it rigid).
    eta : float
        ``mu / mu_static`` in [0, 1].
    damping : float
        The storey's damping ratio, in [0, 1).
    mass_ratio : float
        Storey mass over the base slab's (> 0).
    mu_static : float
        The base's static friction coefficient (> 0); with ``eta`` it sets ``mu``.  The
        dimensionless model does not depend on it.

    Returns
    -------
    stickslip.Building

    Raises
    ------
    ParameterError
        A value out of range (named).
    """
    from stickslip.model.building import Building

    if not (isinstance(ratio, (int, float)) and ratio > 0):
        raise ParameterError(f"ratio must be a frequency ratio omega_s / omega_b > 0 (inf: "
                             f"rigid), got {ratio!r}")
    if not (isinstance(eta, (int, float)) and 0 <= eta <= 1):
        raise ParameterError(f"eta must be in [0, 1], got {eta!r}")
    if not (isinstance(mass_ratio, (int, float)) and math.isfinite(mass_ratio)
            and mass_ratio > 0):
        raise ParameterError(f"mass_ratio must be a finite number > 0, got {mass_ratio!r}")
    wb = 2 * math.pi / _BASE_PERIOD
    m_s = _MASS * mass_ratio
    r = 1.0 if math.isinf(ratio) else float(ratio)
    return Building([m_s], [m_s * (r * wb) ** 2], damping=damping, base_mass=_MASS,
                    base_period=_BASE_PERIOD, mu=eta * mu_static, mu_static=mu_static)


def _row_building(ratio, a, Omega, eta, damping, mass_ratio):
    from stickslip.solve.building_harmonic import HarmonicBuilding

    b = two_mass_building(ratio, eta=eta, damping=damping, mass_ratio=mass_ratio)
    return HarmonicBuilding(b, a, Omega, rigid_superstructure=math.isinf(ratio))


def _building_point(model, n_transient, n_record, samples, settings):
    """One point of a building row: slide ends, sampled peaks, the classification."""
    from stickslip.analysis.building_classification import classify_building
    from stickslip.solve.building_harmonic import run_harmonic

    T = model.period
    N = model.n_dof
    r = run_harmonic(model, max(n_transient, 1e-9) * T) if n_transient else None
    q0 = np.zeros(N) if r is None else r.q
    v0 = np.zeros(N) if r is None else r.v
    status = 0 if r is None else r.status
    times = T * np.arange(n_record * samples + 1) / samples
    rec = run_harmonic(model, n_record * T, q0=q0, v0=v0, sample_times=times)
    status = status or rec.status
    ev = rec.events
    ends = ev[(ev["element"] == 0) & (ev["kind"] != 1)]  # the base's slide ends
    q = rec.dense["q"]
    drift = np.abs(q[:, 1] - q[:, 0]).max() if N > 1 else 0.0
    c = classify_building(model, q0=q0, v0=v0, n_transient=0, n_record=n_record, **settings)
    return ends, float(np.abs(q[:, 0]).max()), float(drift), c, status


def _paper_row(a, Omega, eta, n_transient, n_record, settings):
    """Fig. 7's model in the relative coordinate: slide ends of z = x - x_B, the labels."""
    from stickslip.analysis.classification import classify_batch
    from stickslip.solve.trajectory import simulate

    ends, peaks = [], []
    for om in Omega:
        T = 2 * math.pi / om
        tr = simulate(a, om, eta, (n_transient + n_record) * T, transient=n_transient * T,
                      outputs={"events"})
        ev = tr.events
        ev = ev[(ev["kind"] == "stick_start") | (ev["kind"] == "reversal")]
        z = ev["x"] - a * np.sin(om * ev["t"])
        ends.append((z, ev["kind"] == "stick_start"))
        peaks.append(float(np.abs(z).max()) if z.size else math.nan)
    c = classify_batch(a, Omega, eta, n_transient=n_transient, n_record=max(n_record, 16),
                       max_periods=settings.get("max_periods", 2000), threads=1)
    return ends, c


def building_bifurcation(Omega, ratios=(3.0, 10.0), *, a=10.0, eta=1 / 3, damping=0.02,
                         mass_ratio=1.0, n_transient=300, n_record=60, samples_per_period=64,
                         max_periods=2000, paper=True, progress=None):
    """Fig. 7's diagram for the two-mass building, per storey frequency ratio.

    Parameters
    ----------
    Omega : array_like
        The forcing frequencies over ``omega_b`` (> 0).
    ratios : sequence of float
        ``omega_s / omega_b`` of the flexible rows (> 0); the rigid superstructure's row
        (:data:`RIGID`) is always added, and with ``paper`` the paper's Fig. 7 model's
        (:data:`PAPER_FIG7`).
    a, eta : float
        The paper's amplitude (ground, in ``x_s``) and friction ratio.
    damping, mass_ratio : float
        The storey's damping ratio and its mass over the base slab's.
    n_transient, n_record : int
        Forcing periods run before recording, and recorded (>= 8).
    samples_per_period : int
        Samples per recorded period of the sampled peaks (base displacement, drift).
    max_periods : int
        The classifier's budget per point (its record is the diagram's).
    paper : bool
        Add the paper's Fig. 7 model as a row.
    progress : callable, optional
        Called with the number of points done.

    Returns
    -------
    xarray.Dataset
        Along ``(row, Omega)``: ``response`` (CF flags), ``period``, ``lyapunov``,
        ``n_stick_per_period``, ``converged``, ``n_slide_ends``, ``status``,
        ``peak_base_displacement`` and ``peak_drift`` (sampled); along ``(row, Omega,
        slide_end)``: ``u_tilde`` (the base's relative displacement where its sliding
        phases end) and ``sticks`` (flags).  ``row`` holds the ratio (``inf`` rigid,
        ``-1`` Fig. 7's model).

    Raises
    ------
    ParameterError
        A parameter out of range (named, before any run).
    """
    import xarray as xr

    from stickslip.analysis.responses import RESPONSE_CODES, RESPONSES
    from stickslip.model.metadata import flag_attrs

    Omega = np.atleast_1d(np.asarray(Omega, dtype=float))
    if Omega.ndim != 1 or not np.all(np.isfinite(Omega)) or np.any(Omega <= 0):
        raise ParameterError("Omega must be finite frequency ratios > 0")
    for name, v, lo in (("n_transient", n_transient, 0), ("n_record", n_record, 8),
                        ("samples_per_period", samples_per_period, 1)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ParameterError(f"{name} must be an integer >= {lo}, got {v!r}")
    rows = [float(r) for r in ratios] + [RIGID]
    for r in rows:
        _row_building(r, a, 1.0, eta, damping, mass_ratio)  # every setting checked first
    if paper:
        rows.append(PAPER_FIG7)
    nr, no = len(rows), Omega.size
    settings = {"max_periods": int(max_periods), "p_max": max(n_record // 2, 1)}
    per = {k: np.zeros((nr, no), dtype=np.int64) for k in
           ("response", "period", "n_stick_per_period", "converged", "n_slide_ends",
            "status")}
    lyap = np.full((nr, no), np.nan)
    peak_u = np.full((nr, no), np.nan)
    peak_d = np.full((nr, no), np.nan)
    ends = [[None] * no for _ in range(nr)]
    done = 0
    for i, r in enumerate(rows):
        if r == PAPER_FIG7:
            pe, c = _paper_row(a, Omega, eta, n_transient, n_record, settings)
            for j in range(no):
                ends[i][j] = pe[j]
                peak_u[i, j] = np.abs(pe[j][0]).max() if pe[j][0].size else math.nan
            per["response"][i] = c.response.values
            per["period"][i] = c.period.values
            per["n_stick_per_period"][i] = c.n_stick_per_period.values
            per["converged"][i] = c.converged.values
            lyap[i] = c.lyapunov.values
            done += no
            if progress is not None:
                progress(done)
            continue
        for j, om in enumerate(Omega):
            model = _row_building(r, a, float(om), eta, damping, mass_ratio)
            ev, pu, pd, c, st = _building_point(model, n_transient, n_record,
                                                samples_per_period, settings)
            ends[i][j] = (ev["displacement"], ev["kind"] == 0)
            peak_u[i, j], peak_d[i, j] = pu, (pd if math.isfinite(r) else 0.0)
            per["response"][i, j] = RESPONSE_CODES[c.response]
            per["period"][i, j] = c.period
            per["n_stick_per_period"][i, j] = c.n_stick_per_period
            per["converged"][i, j] = int(c.converged)
            per["status"][i, j] = st
            lyap[i, j] = c.lyapunov
            done += 1
            if progress is not None:
                progress(done)
    width = max(max((e[0].size for row in ends for e in row), default=1), 1)
    u = np.full((nr, no, width), np.nan)
    sticks = np.full((nr, no, width), -1, dtype=np.int8)
    for i in range(nr):
        for j in range(no):
            z, s = ends[i][j]
            per["n_slide_ends"][i, j] = z.size
            u[i, j, :z.size] = z
            sticks[i, j, :z.size] = s
    one = {"units": "1"}
    two = ("row", "Omega")
    ds = xr.Dataset(
        {
            "u_tilde": (two + ("slide_end",), u,
                        {"long_name": "base displacement u_b/x_s relative to the ground "
                                      "where a sliding phase of the base ends", **one}),
            "sticks": (two + ("slide_end",), sticks,
                       flag_attrs({-1: "no_slide_end", 0: "keeps_sliding",
                                   1: "sticking_starts"}, "outcome at the slide end")),
            "n_slide_ends": (two, per["n_slide_ends"].astype(np.int32),
                             {"long_name": "the base's slide ends in the recorded periods",
                              **one}),
            "response": (two, per["response"].astype(np.int8),
                         flag_attrs(RESPONSES, "long-term response of the base")),
            "period": (two, per["period"].astype(np.int32),
                       {"long_name": "period in forcing periods (0: not periodic)", **one}),
            "lyapunov": (two, lyap, {"long_name": "largest Lyapunov exponent of the "
                                                  "stroboscopic map (per forcing period)",
                                     **one}),
            "n_stick_per_period": (two, per["n_stick_per_period"].astype(np.int32),
                                   {"long_name": "base stick phases per orbit period",
                                    **one}),
            "converged": (two, per["converged"].astype(np.int8),
                          flag_attrs({0: "unsettled", 1: "settled"},
                                     "response settled within the budget")),
            "peak_base_displacement": (two, peak_u, {
                "long_name": "largest |u_b|/x_s in the recorded periods (sampled; Fig. 7's "
                             "row: at its slide ends)", **one}),
            "peak_drift": (two, peak_d, {
                "long_name": "largest storey drift |x_0 - u_b|/x_s in the recorded periods "
                             "(sampled)", **one}),
            "status": (two, per["status"].astype(np.int8),
                       {"long_name": "run status (0: ran through)", **one}),
        },
        coords={"row": ("row", np.array(rows), {
                    "long_name": "storey-to-base frequency ratio omega_s/omega_b (inf: rigid "
                                 "superstructure; -1: the paper's Fig. 7 model, spring on a "
                                 "fixed support)", **one}),
                "Omega": ("Omega", Omega, {"long_name": "ground frequency over omega_b",
                                           **one}),
                "slide_end": ("slide_end", np.arange(width),
                              {"long_name": "index of a slide end in the recorded periods",
                               **one})},
        attrs={"a": float(a), "eta": float(eta), "damping": float(damping),
               "mass_ratio": float(mass_ratio), "n_transient": int(n_transient),
               "n_record": int(n_record), "samples_per_period": int(samples_per_period),
               "max_periods": int(max_periods),
               "model": "two-mass building (base slab + one storey) on the paper's friction "
                        "base, the base spring on the ground; tau = omega_b t, lengths in "
                        "x_s = F_s/k_b"})
    return ds


def _row_label(r):
    if r == PAPER_FIG7:
        return "paper's Fig. 7 model (spring on a fixed support)"
    if math.isinf(r):
        return r"rigid building ($\omega_s/\omega_b = \infty$)"
    return rf"$\omega_s/\omega_b = {r:g}$"


def plot_building_bifurcation(ds):
    """One block per row: the slide ends (red keeps sliding, blue sticks; where they reach
    past 20 x_s a symmetric-log axis, linear within 1 x_s, so that the resonances near
    Omega = 1 and the stick-slip band both show), the response strip, the largest
    exponent and, for a flexible storey, the sampled peak drift (on a log axis where it
    spans more than a factor 30)."""
    from .plotting import BLUE, GREY, RED, _plt, _response_strip

    plt = _plt()
    rows = ds.row.values
    om = ds.Omega.values
    kinds = []
    for r in rows:
        kinds += ["diagram", "response", "lyapunov"] + (["drift"] if 0 < r < math.inf else [])
    size = {"diagram": 2.6, "response": 0.35, "lyapunov": 0.8, "drift": 0.7}
    heights = [size[k] for k in kinds]
    fig, axes = plt.subplots(len(kinds), 1, figsize=(7.6, 0.62 * sum(heights) + 1.0),
                             sharex=True, gridspec_kw={"height_ratios": heights,
                                                       "hspace": 0.35})
    fig.subplots_adjust(right=0.8, top=0.94, bottom=0.05)
    k = 0
    for i, r in enumerate(rows):
        sub = ds.isel(row=i)
        ax = axes[k]
        ut, st = sub.u_tilde.values, sub.sticks.values
        pp = np.broadcast_to(om[:, None], ut.shape)
        ok = np.isfinite(ut)
        for mask, colour, label in ((ok & (st == 0), RED, "keeps sliding"),
                                    (ok & (st == 1), BLUE, "sticking starts")):
            ax.scatter(pp[mask], ut[mask], s=0.6, color=colour, lw=0, rasterized=True,
                       label=label)
        if ok.any() and np.abs(ut[ok]).max() > 20.0:  # resonances beside the band
            ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylabel(r"$\tilde{u}_b/x_s$")
        ax.set_title(_row_label(r), fontsize=9)
        if i == 0:
            ax.legend(markerscale=10, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7,
                      frameon=False)
        _response_strip(axes[k + 1], om, sub, False)
        axes[k + 1].set_ylabel("")
        lam = sub.lyapunov.values
        axl = axes[k + 2]
        axl.plot(om, np.where(np.isfinite(lam), lam, np.nan), color="k", lw=0.8)
        axl.axhline(0.0, color=GREY, lw=0.6)
        axl.set_ylabel(r"$\lambda_{max}$", fontsize=8)
        k += 3
        if 0 < r < math.inf:
            axd = axes[k]
            drift = np.where(sub.peak_drift.values > 0, sub.peak_drift.values, np.nan)
            axd.plot(om, drift, color=BLUE, lw=0.8)
            if np.isfinite(drift).any() and np.nanmax(drift) > 30 * np.nanmin(drift):
                axd.set_yscale("log")
                axd.yaxis.set_minor_formatter(plt.NullFormatter())
            axd.set_ylabel("drift\n$/x_s$", fontsize=7)
            k += 1
    axes[-1].set_xlabel(r"$\Omega = \omega/\omega_b$")
    axes[-1].set_xlim(om.min(), om.max())
    fig.suptitle(f"two-mass building on the paper's friction base: a = {ds.attrs['a']:g}, "
                 f"eta = {ds.attrs['eta']:.3g}", fontsize=9)
    return fig
