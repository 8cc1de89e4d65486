"""Scene kinds beyond the paper: the dashpot and moving spring support of eq. (1)."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _draw, _pair, _run_lengths,
                          register, _DASHPOT, _PAPER_POINT)

# --- beyond the paper: dashpot and moving spring support (eq. 1) ---------------


def _den_hartog_grid(s, part):
    import numpy as np

    Z, AA, OM = np.meshgrid(np.asarray(s["zeta"], dtype=float), np.geomspace(*s["a"], s["n_a"]),
                            np.geomspace(*s["Omega"], s["n_Omega"]), indexing="ij")
    return {"a": AA.ravel(), "Omega": OM.ravel(), "zeta": Z.ravel()}


def _den_hartog_points(scene, s, part, points, threads):
    from stickslip.paper.beyond import classify_viscous_points

    return classify_viscous_points(points["a"], points["Omega"], s["eta"], points["zeta"],
                                   n_transient=s["n_transient"], n_record=s["n_record"],
                                   threads=threads)


def _den_hartog_reduce(scene, s, part, ds):
    import numpy as np

    from stickslip.paper.beyond import viscous_maps_from_points

    ds = ds.load()
    ds.attrs.update({"n_transient": s["n_transient"], "n_record": s["n_record"]})
    return viscous_maps_from_points(ds, np.asarray(s["zeta"], dtype=float),
                                    np.geomspace(*s["a"], s["n_a"]),
                                    np.geomspace(*s["Omega"], s["n_Omega"]), s["eta"],
                                    Omega_range=tuple(s["Omega"]))


def _den_hartog_check(key, s):
    _check_pair(f"{key}.a", s["a"], lo=0, lo_open=True)
    _check_pair(f"{key}.Omega", s["Omega"], lo=0, lo_open=True)


def _den_hartog_tables(scene, s, datasets, out_dir, log):
    from stickslip.paper.beyond import den_hartog_disagreements, den_hartog_summary

    summary = den_hartog_summary(datasets["main"])
    summary.to_csv(out_dir / "den_hartog_summary.csv", index=False)
    den_hartog_disagreements(datasets["main"]).to_csv(out_dir / "den_hartog_disagreements.csv",
                                                      index=False)
    for row in summary.to_dict("records"):
        log(f"{row}")


register(SceneKind(
    name="den_hartog_viscous",
    kernels=lambda s: frozenset({"extended"}),
    description="responses over (a, Omega) for several dashpot ratios zeta with Den Hartog's "
                "combined Coulomb + viscous non-stop boundary",
    settings={"a": _pair("a range (log axis)", item=_A_POS),
              "Omega": _pair("Omega range (log axis)", item=_OMEGA),
              "n_a": _n(60), "n_Omega": _n(60), "eta": _ETA,
              "zeta": {"type": "array", "minItems": 1, "items": _DASHPOT,
                       "description": "dashpot ratios, one panel each"},
              **_run_lengths(500, 200)},
    required=("a", "Omega", "eta", "zeta"), group="sweeps",
    caption="Beyond the paper (eq. 1 with a dashpot, A fixed): simulated long-term responses "
            "from rest over (a, Omega) for each damping ratio zeta, with Den Hartog's "
            "combined Coulomb + viscous non-stop boundary a = eta g_zeta(Omega) (black; "
            "docs/physics.md) drawn over them.",
    tables_caption="Points where the simulation and Den Hartog's non-stop boundary disagree: "
                   "counts per zeta (summary) and the list (sliding below the boundary, or "
                   "not ending on the cycle above it).",
    required_variables=frozenset({"response", "nonstop_predicted", "a_boundary"}),
    grid=_den_hartog_grid, compute_points=_den_hartog_points, reduce=_den_hartog_reduce,
    check=_den_hartog_check, tables=_den_hartog_tables,
    figures=(FigureSpec(plot=_draw("stickslip.paper.beyond", "plot_viscous_maps")),)))


def _no_undamped_resonance(key, s, omega_a):
    import numpy as np

    if s["zeta"] == 0:
        oa = np.atleast_1d(np.asarray(omega_a, dtype=float))
        _need(np.all(np.abs((1 - oa) * (1 + oa)) >= 1e-6), key,
              "with zeta = 0 Omega_A must stay 1e-6 away from 1 (undamped resonance of the "
              "spring support)")


def _spring_grid_omega_a(s):
    import numpy as np

    return np.unique(np.r_[np.geomspace(*s["Omega_A"], s["n_Omega_A"]), s["Omega"]])


def _spring_compute(scene, s, part, log):
    import numpy as np

    from stickslip.paper import beyond as damped_studies

    return damped_studies.spring_support_study(
        a=s["a"], Omega=s["Omega"], eta=s["eta"], zeta=s["zeta"],
        a_A=np.linspace(*s["a_A"], s["n_a_A"]), Omega_A=_spring_grid_omega_a(s),
        n_transient=s["n_transient"], n_record=s["n_record"], threads=None)


def _spring_check(key, s):
    _check_pair(f"{key}.a_A", s["a_A"], lo=0)
    _check_pair(f"{key}.Omega_A", s["Omega_A"], lo=0, lo_open=True)
    _no_undamped_resonance(f"{key}.Omega_A", s, _spring_grid_omega_a(s))


register(SceneKind(
    name="spring_support",
    kernels=lambda s: frozenset({"extended"}),
    description="long-term response against the spring support's amplitude a_A and "
                "frequency Omega_A (x_A = a_A sin(Omega_A tau))",
    settings={**_PAPER_POINT,
              "a_A": _pair("a_A range (linear axis)", [0.0, 8.0]), "n_a_A": _n(33),
              "Omega_A": _pair("Omega_A range (log axis; Omega is added)", [0.1, 2.0],
                               item=_OMEGA),
              "n_Omega_A": _n(39),
              **_run_lengths(300, 100)},
    group="studies",
    caption="Beyond the paper (eq. 1 with a moving spring support): long-term response from "
            "rest at a = 10, Omega = 0.6, eta = 1/3 against the amplitude a_A and frequency "
            "Omega_A of the spring support (dashed: Omega_A = Omega); right, the fraction of "
            "time spent sticking. Incommensurate Omega_A gives attracting two-frequency "
            "(quasi-periodic) responses.",
    required_variables=frozenset({"response", "lyapunov", "stick_fraction"}),
    compute=_spring_compute, check=_spring_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.beyond", "plot_spring_support_study")),)))


def _spring_bifurcation_compute(scene, s, part, log):
    import numpy as np

    from stickslip.paper import beyond as damped_studies

    return damped_studies.spring_support_bifurcation(
        np.linspace(*s["a_A"], s["n"]), a=s["a"], Omega=s["Omega"], eta=s["eta"],
        zeta=s["zeta"], Omega_A=s["Omega_A"], n_transient=s["n_transient"],
        n_record=s["n_record"], threads=None)


def _spring_bifurcation_check(key, s):
    _check_pair(f"{key}.a_A", s["a_A"], lo=0)
    _no_undamped_resonance(f"{key}.Omega_A", s, s["Omega_A"])


register(SceneKind(
    name="spring_support_bifurcation",
    kernels=lambda s: frozenset({"extended"}),
    description="slide-end positions against the spring support's amplitude a_A",
    settings={**_PAPER_POINT,
              "Omega_A": {**_OMEGA, "default": 0.85},
              "a_A": _pair("a_A range", [0.0, 6.0]), "n": _n(241),
              **_run_lengths(300, 60, record_min=1)},
    group="studies",
    caption="Beyond the paper (eq. 1 with a moving spring support): slide-end positions in "
            "the recorded periods against the spring support's amplitude a_A at fixed "
            "Omega_A (red: keeps sliding, blue: sticking starts), a = 10, Omega = 0.6, "
            "eta = 1/3, from rest.",
    required_variables=frozenset({"x_tilde", "sticks", "n_slide_ends", "status"}),
    compute=_spring_bifurcation_compute, check=_spring_bifurcation_check,
    figures=(FigureSpec(plot=_draw("stickslip.paper.beyond", "plot_spring_support_bifurcation")),)))
