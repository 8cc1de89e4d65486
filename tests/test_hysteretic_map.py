"""The map of settled responses of the block on a hysteretic spring over (u_y, Omega)
(paper/hysteretic_map.py, the scene kind ``hysteretic_response_map``): its measures
where the ledger and the linear classifier know the answer, against the independent
solver, chunked as the pipeline chunks it, refused bad settings and its CF file."""

import math

import netCDF4
import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from reference_hysteretic import reference_run
from scene_checks import assert_one_line_config_errors
from test_cli import assert_one_line_error, main_run

from stickslip import classify
from stickslip.model import io
from stickslip.model.params import ParameterError
from stickslip.paper.hysteretic_map import (hysteretic_response_map, hysteretic_response_points,
                                            period_flags, plot_hysteretic_response_map)
from stickslip.workflow import pipeline
from stickslip.workflow.registry import resolve_config
from stickslip.workflow.scene_kind import KINDS

A, ETA = 10.0, 1 / 3
#: a test-sized scene: 3 x 4 points, short runs
SMALL = {"kind": "hysteretic_response_map", "u_y": [0.3, 3.0], "Omega": [0.2, 0.9],
         "n_u_y": 3, "n_Omega": 4, "n_transient": 30, "n_record": 8, "p_max": 4,
         "exponents": True}
#: the linear model's Omega values: a sliding cycle (0.6, 0.9), a stick-slip one (0.09),
#: the chaotic window (0.118)
LINEAR_OMEGAS = (0.09, 0.118, 0.6, 0.9)


@pytest.fixture(scope="module")
def known_points():
    """The ledger's yielding point from three plastic states, and u_y = 1e6 (the spring
    never yields from rest: the linear model) at LINEAR_OMEGAS."""
    ledger = {z0: hysteretic_response_points(1.0, 0.9, a=A, eta=ETA, alpha=0.1, z0=z0,
                                             exponents=True)
              for z0 in (-0.5, 0.0, 0.5)}
    linear = hysteretic_response_points(1e6, LINEAR_OMEGAS, a=A, eta=ETA, alpha=0.1,
                                        exponents=True)
    return ledger, linear


def test_ledger_point_is_a_unique_yielding_one_cycle(known_points):
    """(a, Omega, eta) = (10, 0.9, 1/3), alpha = 0.1, u_y = 1 (claims.py future_hysteretic):
    one cycle, two yield starts a period, sliding throughout, reached from every z0."""
    ledger, _ = known_points
    peaks = []
    for ds in ledger.values():
        assert int(ds.period[0]) == 1 and int(ds.status[0]) == 0
        assert float(ds.yields_per_period[0]) == 2.0
        assert float(ds.stick_fraction[0]) == 0.0
        assert float(ds.lyapunov[0]) < 0  # an attracting cycle
        peaks.append(float(ds.peak_abs_x[0]))
    # the cycle reverses at |x| = 1.435 (the ledger) and x keeps moving past the reversal
    assert min(peaks) > 1.435
    assert np.ptp(peaks) < 1e-6  # one cycle whatever the start


def test_huge_yield_displacement_is_the_linear_models_period(known_points):
    """u_y = 1e6: the section's period is today's classifier's at the same point, and the
    spring never yields."""
    _, linear = known_points
    for i, om in enumerate(LINEAR_OMEGAS):
        c = classify(A, om, ETA)
        assert int(linear.period[i]) == c.period, om
        meaning = dict(zip(linear.response.attrs["flag_values"].tolist(),
                           linear.response.attrs["flag_meanings"].split()))
        assert meaning[int(linear.response[i])] == c.response, om
    # the chaotic window: no period within the record, and a positive exponent
    assert int(linear.period[1]) == 0 and float(linear.lyapunov[1]) > 0.05
    assert np.all(linear.yields_per_period.values == 0.0)
    assert np.all(linear.stick_fraction.values[2:] == 0.0)  # the sliding cycles never stick
    assert 0.0 < linear.stick_fraction.values[0] < 1.0     # the stick-slip cycle does


def test_measures_match_the_independent_solver():
    """Over the same window of a short run at a stick-slip point that yields: the yield
    starts, the stick fraction (from the reference's events) and the peak |x| (the
    reference's state maximised over the window) of tests/reference_hysteretic.py."""
    om, u_y, n0, n1 = 0.2, 0.5, 1, 3
    ds = hysteretic_response_points(u_y, om, a=A, eta=ETA, alpha=0.1, n_transient=n0,
                                    n_record=2, p_max=1, samples_per_tau=16)
    T = 2 * math.pi / om
    ref = reference_run(A, om, ETA, n1 * T, alpha=0.1, u_y=u_y)
    t0, t1 = n0 * T, n1 * T
    ev = [(t, k) for t, k, *_ in ref.events if t0 <= t <= t1]
    assert sum(k == "yield_start" for _, k in ev) / 2 == float(ds.yields_per_period[0])
    toggles = [(t, k) for t, k in ev if k in ("stick_start", "stick_end")]
    assert toggles, "the point must stick and slide in the window"
    sticking, since, total = toggles[0][1] == "stick_end", t0, 0.0
    for t, k in toggles:
        if k == "stick_end" and sticking:
            total += t - since
        since = t if k == "stick_start" else since
        sticking = k == "stick_start"
    total += (t1 - since) if sticking else 0.0
    assert float(ds.stick_fraction[0]) == pytest.approx(total / (t1 - t0), abs=1e-8)
    # the reference's peak: its largest |x| on a grid of 1/128, refined around it
    tt = np.arange(t0, t1, 1 / 128)
    k = int(np.argmax([abs(ref.state(t)[0]) for t in tt]))
    best = minimize_scalar(lambda t: -abs(ref.state(t)[0]), method="bounded",
                           bounds=(max(t0, tt[k] - 1 / 128), min(t1, tt[k] + 1 / 128)),
                           options={"xatol": 1e-10})
    peak_ref = -best.fun
    # samples every 1/16: low by at most max|x''| h^2 / 8 (|x''| <= a Omega^2 + |r| + 1)
    bound = (A * om ** 2 + peak_ref + 1.0) / (8 * 16 ** 2)
    assert peak_ref - bound - 1e-8 <= float(ds.peak_abs_x[0]) <= peak_ref + 1e-8


def test_two_chunkings_give_identical_arrays(tmp_path):
    """The pipeline's chunks (of 5 and of 12 points) reduce to the same dataset, equal to
    the direct computation."""
    out = {}
    for cs in (5, 12):
        cfg = {"results": str(tmp_path / f"r{cs}"), "chunk_size": cs, "scenes": {"m": SMALL}}
        (path,) = pipeline.run_scene(cfg, "m", tmp_path / f"m{cs}.nc", threads=1,
                                     progress=False)
        out[cs] = io.open_checked(path).load()
    s = resolve_config({"scenes": {"m": SMALL}})["scenes"]["m"]
    direct = hysteretic_response_map(np.geomspace(0.3, 3.0, 3), np.linspace(0.2, 0.9, 4),
                                     n_transient=30, n_record=8, p_max=4, a=s["a"],
                                     eta=s["eta"], alpha=s["alpha"], exponents=True)
    for name in KINDS["hysteretic_response_map"].required_variables | {"lyapunov",
                                                                        "response"}:
        assert out[5][name].dims == ("u_y", "Omega")
        np.testing.assert_array_equal(out[5][name].values, out[12][name].values)
        np.testing.assert_array_equal(out[5][name].values, direct[name].values)


def test_the_file_carries_cf_attributes(tmp_path):
    cfg = {"results": str(tmp_path / "r"), "scenes": {"m": SMALL}}
    (path,) = pipeline.run_scene(cfg, "m", tmp_path / "m.nc", threads=1, progress=False)
    ds = io.open_checked(path)
    flags = period_flags(4)
    assert list(ds.period.attrs["flag_values"]) == sorted(flags)
    assert ds.period.attrs["flag_meanings"].split() == [flags[k] for k in sorted(flags)]
    assert ds.period.attrs["flag_meanings"].split()[:3] == ["run_failed", "none", "period_1"]
    assert ds.status.attrs["flag_meanings"].split()[0] == "ok"
    for name in ("yields_per_period", "stick_fraction", "peak_abs_x", "u_y", "Omega"):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"]
    with netCDF4.Dataset(path) as nc:  # missing values declared in the file
        for name in ("yields_per_period", "stick_fraction", "peak_abs_x"):
            assert math.isnan(nc[name].getncattr("_FillValue"))
        assert list(nc["stick_fraction"].getncattr("valid_range")) == [0.0, 1.0]
    assert ds.attrs["alpha"] == 0.1 and ds.attrs["p_max"] == 4
    plot_hysteretic_response_map(ds.load())


def test_a_failed_run_is_a_declared_missing_point(monkeypatch):
    """A run that stops before its horizon: period -1 (run_failed), NaN measures."""
    from stickslip.solve import trajectory

    def fail(*args, **kw):
        raise trajectory.EventBudgetExceeded("event budget 10 spent at t = 1")

    monkeypatch.setattr(trajectory, "simulate", fail)
    ds = hysteretic_response_points([0.5, 1.0], 0.6, n_transient=2, n_record=2, p_max=1)
    assert np.all(ds.period.values == -1)
    assert np.all(np.isnan(ds.peak_abs_x.values)) and np.all(np.isnan(ds.stick_fraction))
    meanings = ds.status.attrs["flag_meanings"].split()
    assert {meanings[list(ds.status.attrs["flag_values"]).index(v)]
            for v in ds.status.values} == {"event_budget_exhausted"}


def test_bad_scene_settings_are_refused_before_any_job():
    base = {k: SMALL[k] for k in ("kind", "n_u_y", "n_Omega")}
    assert_one_line_config_errors([
        ({**base, "u_y": [0.0, 1.0]}, "scenes.s.u_y", "minimum of 0"),
        ({**base, "Omega": [0.9, 0.2]}, "scenes.s.Omega", "increasing"),
        ({**base, "alpha": 1.5}, "scenes.s.alpha", "1"),
        ({**base, "z0": 0.5}, "scenes.s.z0", "|z0| must be <= u_y"),
        ({**base, "p_max": 8, "n_record": 10}, "scenes.s.n_record", ">= 2 p_max = 16"),
        ({**base, "p_max": 0}, "scenes.s.p_max", ""),
        ({**base, "samples_per_tau": 0.5}, "scenes.s.samples_per_tau", ""),
    ])


@pytest.mark.parametrize("scene, key, text", [
    ({"kind": "hysteretic_response_map", "z0": 0.3}, "scenes.bad.z0", "|z0| must be <= u_y"),
    ({"kind": "hysteretic_bifurcation", "swept": "z0", "range": [-2.0, 0.0]},
     "scenes.bad.range", "values must be >= -1.0"),
])
def test_check_config_refuses_a_bad_plastic_state_in_one_line(tmp_path, scene, key, text):
    """``stickslip check-config`` (what ``make study`` runs before any job): exit 2."""
    import yaml

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"scenes": {"bad": scene}}))
    assert_one_line_error(main_run("check-config", str(path)), 2, key, text)


@pytest.mark.parametrize("kw, name", [({"p_max": 0}, "p_max"), ({"n_record": 3}, "n_record"),
                                      ({"tol": 0.0}, "tol"), ({"z0": 2.0}, "z0"),
                                      ({"alpha": -0.1}, "alpha")])
def test_bad_api_values_are_refused_naming_the_parameter(kw, name):
    with pytest.raises(ParameterError, match=name) as exc:
        hysteretic_response_points([0.5, 1.0], 0.6, **kw)
    assert "\n" not in str(exc.value)


def test_a_weak_spring_at_omega_sqrt_alpha_holds_the_block_for_ever():
    """At Omega = sqrt(alpha) the support's inertial force and the post-yield spring force
    cancel (f_req = (alpha a - a Omega^2) sin + alpha c + (1 - alpha) z), so a low yield
    force keeps |f_req| <= 1: the block sticks for the whole record while the spring
    yields twice a period.  Checked on the run's own forces: sticking throughout, and the
    force needed to stick (x_B'' + r from the dense output) within the static limit."""
    from stickslip import simulate

    om, u_y = math.sqrt(0.1), 0.25
    ds = hysteretic_response_points(u_y, om, a=A, eta=ETA, alpha=0.1)
    assert float(ds.stick_fraction[0]) == 1.0 and float(ds.yields_per_period[0]) == 2.0
    T = 2 * math.pi / om
    tr = simulate(A, om, ETA, 232 * T, alpha=0.1, u_y=u_y, transient=200 * T, dt=0.01)
    d = tr.dense
    assert bool(d.sticking.all())
    f_req = -A * om ** 2 * np.sin(om * d.t.values) + d.r.values
    assert np.max(np.abs(f_req)) <= 1.0
