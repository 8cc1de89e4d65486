"""Scene kinds ``trade_study`` (stickslip and its peers, error against cost) and
``building_trade_study`` (OpenSees against the exact building on a sliding base)."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register)
from .building import BENCH_MASSES, BENCH_STIFFNESSES, _check_building
from .records import _RECORD, _locate

# --- trade_study ---------------------------------------------------------------

def _trade_study_compute(scene, s, part, log):
    from stickslip.peers import trade_study

    quick = s["quick"]
    ds = trade_study.run_trade_study(cases=trade_study.CASES[1:2] if quick else None,
                                     settings=trade_study.QUICK_SETTINGS if quick else None,
                                     repeats=s["repeats"], log=log)
    knobs = trade_study.map_knobs(n_coarse=8, n_fine=12, n_transient=60, n_record=20) \
        if quick else trade_study.map_knobs()
    for k, v in knobs.items():
        ds[k] = ((), v, {"long_name": k.replace("_", " "), "units": "1"})
    return ds


def _trade_study_tables(scene, s, datasets, out_dir, log):
    from stickslip.peers import trade_study

    trade_study.to_csv(datasets["main"], out_dir / "trade_study.csv")
    for row in trade_study.speedups(datasets["main"]):
        log(f"speedup {row}")


def _plot_pareto(datasets, s):
    from stickslip.paper import plotting

    return plotting.pareto(_one(datasets))


register(SceneKind(
    name="trade_study", description="speed against accuracy of the exact solver and baselines",
    kernels=lambda s: frozenset({"baselines"}),
    settings={"repeats": {"type": "integer", "minimum": 1, "maximum": 100, "default": 3,
                          "description": "timing repeats (median)"},
              "quick": {"type": "boolean", "default": False,
                        "description": "one case and few settings (the test config)"}},
    group="studies",
    caption="Speed against accuracy: error at the stroboscopic points against CPU time "
            "(log-log), one line per method, for each case.",
    tables_caption="Errors against the exact solver at root_tol = 1e-15 and CPU seconds "
                   "(median of repeats) for every method and accuracy setting.",
    required_variables=frozenset({"method", "case", "cpu_seconds", "strobe_error", "ok"}),
    compute=_trade_study_compute, tables=_trade_study_tables,
    figures=(FigureSpec(plot=_plot_pareto),)))


# --- building_trade_study ------------------------------------------------------------

_OPENSEES_MISSING = ("openseespy is not installed: OpenSees runs skipped, the exact engine "
                     "only (pip install 'stickslip[peers]'; on Debian also apt-get install "
                     "libblas3 liblapack3)")


def _building_trade_inputs(s):
    src, _ = _locate("record", s["record"])
    return [src]


def _building_trade_check(key, s):
    from stickslip.model.params import ParameterError
    from stickslip.peers.building_trade_study import storey_dashpot_damping

    _, rec = _locate(f"{key}.record", s["record"])
    _check_building(key, {"masses": s["masses"], "stiffnesses": s["stiffnesses"],
                          "damping": 0.0, "base_mass": None, "dampers": [], "mu": s["mu"]})
    try:
        storey_dashpot_damping(s["masses"], s["stiffnesses"], s["zeta_1"])
    except ParameterError as exc:
        raise ConfigError(f"config key {key}.zeta_1: {exc}") from None
    d = s["duration"]
    _need(d is None or d >= 2 * rec.dt, f"{key}.duration",
          f"must be at least two record samples ({2 * rec.dt:g} s), got {d!r}")


def _opensees_available():
    """``(True, "")``, or ``(False, the one line saying why not)``."""
    from stickslip.records.opensees import import_opensees

    try:
        import_opensees()
    except ImportError as exc:
        return False, f"{_OPENSEES_MISSING}: {exc}"
    return True, ""


def _building_trade_compute(scene, s, part, log):
    from stickslip.peers.building_trade_study import building_trade_study

    src, rec = _locate("record", s["record"])
    available, why = _opensees_available()
    if not available:
        log(why)
    ds = building_trade_study(rec, masses=s["masses"], stiffnesses=s["stiffnesses"],
                              zeta_1=s["zeta_1"], mu=s["mu"], pre_slides=s["pre_slides"],
                              steps_per_sample=s["steps_per_sample"],
                              extra_time=s["extra_time"], duration=s["duration"],
                              repeats=s["repeats"], opensees=available, log=log)
    ds.attrs.update({"record_path": src.origin or src.path, "record_sha256": src.sha256,
                     "target": float(s["target"]), "opensees_note": why})
    return ds


def _building_trade_tables(scene, s, datasets, out_dir, log):
    import numpy as np

    from stickslip.model.io import write_text_atomic
    from stickslip.peers.building_trade_study import cheapest_within

    ds = datasets["main"]
    cols = ("base_rel_error", "drift_rel_error", "residual_error", "cpu_seconds",
            "failed_steps", "ok")
    lines = [",".join(("pre_slide_m", "steps_per_sample", "analysis_dt_s", *cols))]
    for i, delta in enumerate(ds["pre_slide"].values):
        for j, n in enumerate(ds["steps_per_sample"].values):
            vals = [f"{ds[c].values[i, j]:.6g}" for c in cols]
            lines.append(",".join((f"{delta:.3g}", str(int(n)),
                                   f"{ds['analysis_dt'].values[j]:.6g}", *vals)))
    write_text_atomic(out_dir / f"{scene}.csv", "\n".join(lines) + "\n")
    target = float(ds.attrs.get("target", s["target"]))
    best = cheapest_within(ds, target)
    engine = float(ds["engine_cpu_seconds"])
    head = ("method,pre_slide_m,steps_per_sample,analysis_dt_s,base_rel_error,"
            "drift_rel_error,cpu_seconds,cost_over_engine")
    rows = [head, f"exact engine,,,,0,0,{engine:.6g},1"]
    if best is None:
        rows.append(f"opensees (none within {target:g}),,,,,,,")
        log(f"no OpenSees run within {target:g} on both peaks")
    else:
        rows.append(",".join(("opensees", f"{best['pre_slide']:.3g}",
                              str(best["steps_per_sample"]), f"{best['analysis_dt']:.6g}",
                              f"{best['base_rel_error']:.6g}", f"{best['drift_rel_error']:.6g}",
                              f"{best['cpu_seconds']:.6g}", f"{best['cost_ratio']:.4g}")))
        log(f"cheapest OpenSees run within {target:g}: pre-slide {best['pre_slide']:.0e} m, "
            f"{best['steps_per_sample']} steps per sample, {best['cpu_seconds']:.3g} s CPU "
            f"= {best['cost_ratio']:.0f} x the exact engine's {engine:.3g} s")
    write_text_atomic(out_dir / f"{scene}_cheapest.csv", "\n".join(rows) + "\n")
    n = int(np.sum(ds["ok"].values == 1))
    log(f"wrote {scene}.csv ({n} OpenSees runs) and {scene}_cheapest.csv")


def _plot_building_trade(datasets, s):
    import numpy as np

    from stickslip.paper.plotting import RED, _plt

    ds = _one(datasets)
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6), sharex=True)
    cpu = ds["cpu_seconds"].values
    ok = ds["ok"].values == 1
    engine = float(ds["engine_cpu_seconds"])
    target = float(ds.attrs.get("target", 1e-4))
    floor = 1e-8
    colours = plt.get_cmap("viridis")
    deltas = ds["pre_slide"].values
    for ax, name, label in ((axes[0], "base_rel_error", "|peak base displacement error| / peak"),
                            (axes[1], "drift_rel_error", "|peak drift error| / peak (worst)")):
        err = np.abs(ds[name].values)
        for i, delta in enumerate(deltas):
            m = ok[i]
            if m.any():  # along the refinement of the step
                ax.plot(cpu[i][m], np.maximum(err[i][m], floor), "o-", ms=4,
                        color=colours(i / max(1, len(deltas) - 1) * 0.85),
                        label=f"OpenSees, pre-slide $10^{{{np.log10(delta):.3g}}}$ m")
        ax.axhline(target, color="k", ls="--", lw=0.8, label=f"target {target:g}")
        ax.plot([engine], [floor], "*", ms=12, color=RED, clip_on=False,
                label="exact engine (the reference: its error is below the axis)")
        ax.axvline(engine, color=RED, lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(bottom=floor)
        ax.set_xlabel("CPU seconds")
        ax.set_ylabel(label)
    if not ok.any():
        axes[0].text(0.5, 0.5, "OpenSees not run\n(openseespy not installed)",
                     transform=axes[0].transAxes, ha="center", va="center", fontsize=8)
    axes[0].legend(fontsize=6)
    a = ds.attrs
    fig.suptitle(f"{a.get('record', '')}: {len(a['masses'])}-storey building on a flat "
                 f"slider, $\\mu = {a['mu']:g}$ (exact peak base displacement "
                 f"{100 * float(ds['exact_peak_base_displacement']):.4g} cm)", fontsize=9)
    fig.tight_layout()
    return fig


_BTS_POS = {"type": "number", "exclusiveMinimum": 0}

register(SceneKind(
    name="building_trade_study",
    kernels=lambda s: frozenset({"pwl"}),
    description="speed against accuracy for a shear building on a flat slider: OpenSees "
                "(zeroLength storeys, ElasticPP slider, Newmark) over pre-slide x step "
                "against the exact building_response",
    settings={"record": {**_RECORD, "default": "el_centro"},
              "masses": {"type": "array", "minItems": 1, "maxItems": 10, "items": _BTS_POS,
                         "default": list(BENCH_MASSES),
                         "description": "floor masses (kg), storey 0 first; the base slab "
                                        "is as heavy as the first floor"},
              "stiffnesses": {"type": "array", "minItems": 1, "maxItems": 10,
                              "items": _BTS_POS, "default": list(BENCH_STIFFNESSES),
                              "description": "storey stiffnesses (N/m), one per storey"},
              "zeta_1": {"type": "number", "minimum": 0, "exclusiveMaximum": 1,
                         "default": 0.02,
                         "description": "fundamental damping ratio of the storey dashpots "
                                        "beta k_i (stiffness-proportional: the fixed-base "
                                        "modal ratios beta omega_r / 2)"},
              "mu": {**_BTS_POS, "default": 0.06,
                     "description": "friction coefficient of the flat slider (static = "
                                    "kinetic: OpenSees's slider has one)"},
              "pre_slides": {"type": "array", "minItems": 1, "items": _BTS_POS,
                             "default": [1e-5, 1e-6, 1e-7, 1e-8],
                             "description": "OpenSees's elastic pre-slide of the slider (m)"},
              "steps_per_sample": {"type": "array", "minItems": 1,
                                   "items": {"type": "integer", "minimum": 1,
                                             "maximum": 4096},
                                   "default": [4, 16, 64],
                                   "description": "OpenSees analysis steps per record sample"},
              "target": {**_BTS_POS, "default": 1e-4,
                         "description": "relative error on both peaks of the cost table"},
              "extra_time": {"type": "number", "minimum": 0, "default": 10.0,
                             "description": "seconds of zero ground motion after the record "
                                            "(OpenSees)"},
              "duration": {"type": ["number", "null"], "exclusiveMinimum": 0, "default": None,
                           "description": "use the record's first seconds only (null: all "
                                          "of it; the tests' quick settings)"},
              "repeats": {"type": "integer", "minimum": 1, "maximum": 100, "default": 3,
                          "description": "timing repeats of the exact run (median)"}},
    group="studies",
    caption="Speed against accuracy for a shear building on a flat slider under a recorded "
            "ground motion: the relative error of OpenSees's peak base displacement (left) "
            "and of its peak drift, the worst storey's (right), against exact "
            "stickslip.building_response, over CPU seconds, one line per elastic pre-slide "
            "of the regularised slider through its steps per record sample; dashed: the "
            "target accuracy; red star and line: the exact engine's CPU time (its answer is "
            "the reference, 3e-12 from an independent solve_ivp reference in "
            "benchmarks/REPORT-building-opensees.md).",
    tables_caption="Every OpenSees run (pre-slide, steps per sample, signed relative errors "
                   "of both peaks, residual error, CPU seconds, failed Newton steps), and the "
                   "cheapest run within the target on both peaks against the exact engine's "
                   "CPU time.",
    required_variables=frozenset({"base_rel_error", "drift_rel_error", "cpu_seconds", "ok",
                                  "engine_cpu_seconds", "exact_peak_base_displacement",
                                  "exact_peak_drift"}),
    compute=_building_trade_compute, check=_building_trade_check,
    tables=_building_trade_tables,
    inputs=_building_trade_inputs,
    figures=(FigureSpec(plot=_plot_building_trade),),
    extra={"comment": "Physical units (SI): masses in kg, stiffnesses in N/m, displacements "
                      "in m, times in s."}))
