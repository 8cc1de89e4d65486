"""Continuation beyond the core (issue 26): period doublings against classify, the branch
switch to the doubled orbit, why no Neimark-Sacker point exists, boundary curves against
the default map_comparison's labels, and the scene kinds orbit_branch / boundary_curves.

Independent truths: classify() sweeps and simulate() residuals (not the batch kernel
the continuation runs on), the saltation determinants (|f| - eta)/(|f| + eta) of the
reversals read from simulate()'s events, and condition (17) via maps.g.
"""

import math

import numpy as np
import pytest

from stickslip import classify_batch, simulate
from stickslip.continuation import BIFURCATIONS, ContinuationError, continue_orbit
from stickslip.continuation.switch import continue_doubled
from stickslip.workflow.registry import ConfigError

ETA = 1.0 / 3.0
FLAG = {v: k for k, v in BIFURCATIONS.items()}
#: the SESER orbit at a = 10, Omega = 0.125 (800 periods from rest, phase 0)
SESER_125 = (0.05193308254918988, 0.1010879826911531)
#: the default map_comparison grid (config/config.yaml)
GRID_A = np.geomspace(0.1, 100.0, 160)
GRID_OMEGA = np.geomspace(0.05, 10.0, 160)


def _P(a, Omega, y, p=1, **kw):
    tr = simulate(a, Omega, ETA, p * 2 * math.pi / Omega, x0=float(y[0]), v0=float(y[1]),
                  outputs=(), as_xarray=False, **kw)
    return np.array([tr.final_state["x"], tr.final_state["v"]])


def _residual(a, Omega, y, p=1):
    y = np.asarray(y, float)
    return float(np.max(np.abs(_P(a, Omega, y, p) - y)) / (1 + np.max(np.abs(y))))


@pytest.fixture(scope="module")
def seser():
    """The SESER orbit from Omega = 0.125 down through its period doubling at 0.1223."""
    return continue_orbit(10.0, 0.125, ETA, parameter="Omega", stop=0.118, step=0.002,
                          max_step=0.01, x0=SESER_125[0], v0=SESER_125[1])


def _pd(ds):
    sel = np.flatnonzero(ds.bifurcation.values == FLAG["period_doubling"])
    assert sel.size == 1
    return int(sel[0])


# --- period doubling against a fine classify sweep ------------------------------------

def test_period_doubling_bracketed_by_a_fine_classify_sweep(seser):
    from stickslip.continuation.branch import locate_orbit
    from stickslip.continuation.orbit import Model

    k = _pd(seser)
    om_pd = float(seser.Omega[k])
    y_pd = np.array([float(seser.x[k]), float(seser.v[k])])
    # the sweep: 5e-5 apart, 4 points on each side, each started 1e-6 off the period-1
    # orbit at its own Omega (located by Newton there, checked by simulate)
    h = 5e-5
    ks = np.r_[-4:0, 1:5]
    oms = om_pd + ks * h
    mdl = Model({"a": 10.0, "Omega": om_pd, "eta": ETA}, "Omega", 1)
    ys = []
    for om in oms:
        y, _ = locate_orbit(mdl, y_pd, om, tol=1e-12)
        assert _residual(10.0, om, y) <= 1e-10
        ys.append(y)
    ys = np.array(ys)
    c = classify_batch(10.0, oms, ETA, x0=ys[:, 0] + 1e-6, v0=ys[:, 1])
    on = [(int(p), int(n), int(r)) == (1, 2, 1) for p, n, r in
          zip(c.period.values, c.n_stick_per_period.values, c.n_reversals_per_period.values)]
    # classify keeps the orbit (period 1, 2 sticks, 1 reversal) exactly on the stable side:
    # the change of label lies between the two sweep points that bracket the located point
    assert on == [False] * 4 + [True] * 4, list(zip(oms, on))
    assert oms[3] < om_pd < oms[4]


# --- branch switch: the doubled orbit --------------------------------------------------

def test_switch_to_the_doubled_orbit_at_the_period_doubling(seser):
    k = _pd(seser)
    om_pd = float(seser.Omega[k])
    d2 = continue_doubled(seser, stop=0.125, step=0.002, max_step=0.01, max_steps=30)
    assert set(d2.period.values) == {2}
    assert d2.attrs["doubling"] == "subcritical"  # exists where the period-1 orbit is stable
    assert 1e-3 < d2.attrs["doubling_coefficient"] < 1e-2  # Omega - Omega_pd = c s^2
    first = d2.isel(step=0)
    assert 0 < float(first.Omega) - om_pd < 1e-5
    assert abs(float(first.max_multiplier) - 1.0) < 1e-2  # mu^2 -> 1 at the doubling
    assert np.all(d2.Omega.values > om_pd) and np.all(d2.stable.values == 0)
    # a genuine period-2 orbit: P^2(y) = y by simulation, P(y) far from y, and its two
    # section points straddle the period-1 orbit along the -1 eigenvector
    for j in range(0, d2.sizes["step"], 5):
        q = d2.isel(step=j)
        y = np.array([float(q.x), float(q.v)])
        assert _residual(10.0, float(q.Omega), y, p=2) <= 1e-10
        assert np.max(np.abs(_P(10.0, float(q.Omega), y) - y)) > 1e-3
        img = _P(10.0, float(q.Omega), y)
        assert np.allclose(img, [float(q.x_orbit[1]), float(q.v_orbit[1])], atol=1e-10)
    assert set(d2.signature.values) == {"SESERSESER"}
    # on the other side there is none: a clear error naming the side
    with pytest.raises(ContinuationError, match=r"Omega > 0\.1223"):
        continue_doubled(seser, stop=0.118, max_steps=5)


def test_switch_refuses_a_branch_without_period_doubling():
    from stickslip.model.params import ParameterError

    ds = continue_orbit(10.0, 0.6, ETA, parameter="Omega", stop=0.58)
    with pytest.raises(ParameterError, match="no located period doubling"):
        continue_doubled(ds, stop=0.5)


# --- why no Neimark-Sacker point -------------------------------------------------------

def _saltation_product(a, Omega, y, zeta=0.0):
    """det of the monodromy from simulate's events: prod over reversals of
    (|f| - eta)/(|f| + eta), times exp(-2 zeta T) (the sliding flows' determinant)."""
    tr = simulate(a, Omega, ETA, 2 * math.pi / Omega, x0=float(y[0]), v0=float(y[1]),
                  zeta=zeta, outputs=("events",), as_xarray=False)
    ev = tr.events
    r = 1.0
    for t, code, x in zip(ev["t"], ev["code"], ev["x"]):
        if code == 2 and t < 2 * math.pi / Omega:
            th = Omega * t
            f = -a * Omega**2 * math.sin(th) + 2 * zeta * a * Omega * math.cos(th) + x
            r *= (abs(f) - ETA) / (abs(f) + ETA)
    return r * math.exp(-2 * zeta * 2 * math.pi / Omega)


@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_complex_pair_modulus_is_the_saltation_product_below_one(zeta):
    ds = continue_orbit(10.0, 0.6, ETA, parameter="Omega", stop=0.56, zeta=zeta)
    assert set(ds.signature.values) == {"RR"}
    for j in range(ds.sizes["step"]):
        q = ds.isel(step=j)
        mu = q.multiplier_real.values + 1j * q.multiplier_imag.values
        prod = _saltation_product(10.0, float(q.Omega), (float(q.x), float(q.v)), zeta)
        assert abs(np.prod(mu).real - prod) <= 1e-10
        assert prod < 1.0
        if abs(mu[0].imag) > 0:  # a complex pair: |mu| = sqrt(det M) < 1, never 1
            assert np.allclose(np.abs(mu), math.sqrt(prod), atol=1e-10)


def test_orbits_with_a_sticking_phase_have_a_zero_multiplier(seser):
    mu = np.abs(seser.multiplier_real.values + 1j * seser.multiplier_imag.values)
    assert np.all(mu.min(axis=1) <= 1e-12)  # rank one: no complex pair, no Neimark-Sacker


# --- boundary curves against the default map_comparison's labels -----------------------

def test_sliding_cycle_curve_separates_the_default_map_labels():
    from scipy.interpolate import PchipInterpolator

    from stickslip.analysis import maps
    from stickslip.continuation import continue_boundary

    cv = continue_boundary(10.0, 0.6, ETA, parameter="a", toward=0.1, parameter2="Omega",
                           stop=0.4, step2=0.01, max_step2=0.01)
    assert cv.attrs["end_reason"] == "stop reached"
    assert np.all(cv.residual.values <= 1e-10)
    om_c, a_c = cv.Omega.values, cv.a.values
    order = np.argsort(om_c)
    curve = PchipInterpolator(np.log(om_c[order]), np.log(a_c[order]))
    step = math.log(GRID_A[1] / GRID_A[0])
    pts = []  # the default grid's points within 3 steps of the curve, over its Omega range
    for om in GRID_OMEGA[(GRID_OMEGA > om_c.min()) & (GRID_OMEGA < om_c.max())]:
        la = float(curve(math.log(om)))
        assert abs(math.exp(la) - ETA * maps.g(np.array([om]))[0]) <= 1e-3 * math.exp(la)
        k = int(np.searchsorted(GRID_A, math.exp(la)))
        pts += [(GRID_A[j], om, (math.log(GRID_A[j]) - la) / step) for j in range(k - 3, k + 3)]
    a, om, side = map(np.array, zip(*pts))
    assert om.size >= 60 and np.all(np.abs(side) > 0.02)  # no point on the curve itself
    settle = dict(n_transient=100, n_record=100, max_periods=10000, max_events=5_000_000)

    def symmetric_cycle(c, strict=True):
        sym = ((c.response.values == 1) & (c.period.values == 1)
               & (c.n_reversals_per_period.values == 2))
        return sym & (c.max_abs_slide_end_x.values <= 1e-6) if strict else sym

    # the map's own labels (from rest): no symmetric cycle below the curve, at any distance
    rest = classify_batch(a, om, ETA, **settle)
    assert not np.any(symmetric_cycle(rest) & (side < 0))
    # started on the cycle of the nearest curve point: it persists at every point above
    # (a two-reversal period-1 slide; near Omega = 1/2 it contracts too slowly for the
    # 1e-6 symmetry test) and at none below
    near = [int(np.argmin(np.abs(om_c - o))) for o in om]
    on = classify_batch(a, om, ETA, x0=cv.x.values[near], v0=cv.v.values[near], **settle)
    assert np.all(symmetric_cycle(on, strict=False)[side > 0])
    assert not np.any(symmetric_cycle(on, strict=False)[side < 0])


# --- the scene kinds --------------------------------------------------------------------

_BRANCH = {"kind": "orbit_branch", "a": 10.0, "Omega": 0.6, "eta": ETA, "parameter": "Omega",
           "stop": 0.57}
_CURVE = {"a": 10.0, "Omega": 0.6, "parameter": "a", "toward": 0.1, "stop": 0.58,
          "step2": 0.01, "label": "(17)"}
_CURVES = {"kind": "boundary_curves", "eta": ETA, "curves": [_CURVE], "n_a": 24,
           "n_Omega": 30}


@pytest.mark.parametrize("scene, key", [
    ({**_BRANCH, "stop": -0.1}, r"scenes\.s\.stop: a value of Omega must be > 0"),
    ({**_BRANCH, "parameter": "eta", "stop": 1.5}, r"scenes\.s\.stop: .*\[0, 1\]"),
    ({**_BRANCH, "stop": 0.6}, r"scenes\.s\.stop: must differ"),
    ({**_BRANCH, "parameter": "Omega_A"}, r"scenes\.s\.parameter"),
    ({**_BRANCH, "x0": 0.1}, r"scenes\.s\.x0: x0 and v0"),
    ({**_BRANCH, "step": 0.5}, r"scenes\.s\.step: need min_step <= step <= max_step"),
    ({**_BRANCH, "period": 0}, r"scenes\.s\.period"),
    ({**_CURVES, "curves": []}, r"scenes\.s\.curves"),
    ({**_CURVES, "curves": [{**_CURVE, "parameter": "eta"}]},
     r"scenes\.s\.curves\.0\.parameter"),
    ({**_CURVES, "curves": [{**_CURVE, "toward": -1.0}]},
     r"scenes\.s\.curves\.0\.toward: a value of a must be >= 0"),
    ({**_CURVES, "curves": [{**_CURVE, "stop": 0.6}]}, r"scenes\.s\.curves\.0\.stop: must"),
    ({**_CURVES, "curves": [{**_CURVE, "kind": "hopf"}]}, r"scenes\.s\.curves\.0\.kind"),
    ({**_CURVES, "curves": [{**_CURVE, "speed": 1}]}, r"scenes\.s\.curves\.0\.speed"),
    ({**_CURVES, "zoom": {"a": [1.0, 2.0]}}, r"scenes\.s\.zoom: needs both"),
    ({**_CURVES, "zoom": {"a": [2.0, 1.0], "Omega": [0.4, 0.6]}}, r"scenes\.s\.zoom\.a"),
    ({**_CURVES, "classified_map": "nope"},
     r"scenes\.s\.classified_map: no map_comparison scene 'nope'"),
])
def test_bad_scene_settings_are_one_line_config_errors(scene, key):
    from stickslip.workflow import pipeline

    with pytest.raises(ConfigError, match=key) as exc:
        pipeline.plan({"scenes": {"s": scene}})
    assert "\n" not in str(exc.value)


def test_classified_map_must_have_the_curves_eta():
    from stickslip.workflow import pipeline

    cfg = {"scenes": {"m": {"kind": "map_comparison", "a": [1.0, 2.0], "Omega": [0.5, 0.6],
                            "eta": [1.0]},
                      "s": {**_CURVES, "classified_map": "m"}}}
    with pytest.raises(ConfigError, match=r"classified_map: scene m has no panel at eta"):
        pipeline.plan(cfg)


def test_scenes_compute_write_and_draw(tmp_path):
    """orbit_branch and boundary_curves through the workflow's own steps, the curves drawn
    over a (tiny) map_comparison scene's classified map; CF NetCDF, figures from files."""
    import xarray as xr

    from stickslip.model import io
    from stickslip.workflow import pipeline

    cfg = {"scenes": {
        "branch": _BRANCH,
        "cmap": {"kind": "map_comparison", "a": [0.8, 1.5], "Omega": [0.5, 0.7], "n_a": 3,
                 "n_Omega": 3, "eta": [ETA]},
        "curves": {**_CURVES, "classified_map": "cmap",
                   "zoom": {"a": [0.8, 1.5], "Omega": [0.5, 0.7]}}}}
    plan = pipeline.plan(cfg)
    fig = plan.figures["curves"]
    assert fig.parts == ("main", "classified") and fig.datasets == ("curves", "cmap")
    # the classified map changes the figure only, not the curves' data (a plot key)
    plan2 = pipeline.plan({"scenes": {"curves": _CURVES}})
    assert plan2.datasets["curves"].hash == plan.datasets["curves"].hash
    paths = {}
    for scene in ("branch", "curves"):
        ds = pipeline.compute_dataset(cfg, scene)
        paths[scene] = tmp_path / f"{scene}.nc"
        io.write_netcdf(ds, paths[scene])  # refuses a dataset without CF metadata
    paths["cmap"] = tmp_path / "cmap.nc"
    pipeline.run_scene(cfg, "cmap", paths["cmap"], threads=1)
    with xr.open_dataset(paths["branch"]) as b:
        assert b.bifurcation.attrs["flag_meanings"].split() == [
            BIFURCATIONS[k] for k in sorted(BIFURCATIONS)]
        assert list(b.bifurcation.attrs["flag_values"]) == sorted(BIFURCATIONS)
        assert b.Omega.attrs["units"] == "1" and b.x.attrs["long_name"]
        assert float(b.Omega[-1]) == 0.57 and np.all(b.residual.values <= 1e-10)
        for om, x, v in zip(b.Omega.values[::4], b.x.values[::4], b.v.values[::4]):
            assert _residual(10.0, om, (x, v)) <= 1e-10
    with xr.open_dataset(paths["curves"]) as c:
        assert c.sizes["curve_id"] == 1 and str(c.curve_label.values[0]) == "(17)"
        from stickslip.analysis import maps

        assert np.allclose(c.a.values, ETA * maps.g(c.Omega.values), rtol=1e-9)
        assert c.sticking_possible.dims == ("map_a", "map_Omega")
    from test_pipeline import cf_checker_problems, undeclared_missing_values

    for scene in ("branch", "curves"):  # IOOS compliance-checker at cf:1.10, as the pipeline's
        assert cf_checker_problems(paths[scene]) == []
        assert undeclared_missing_values(paths[scene]) == []
    for fid in ("branch", "curves"):
        data = [str(paths[plan.datasets[d].scene]) for d in plan.figures[fid].datasets]
        pipeline.plot_figure(cfg, fid, data, tmp_path / fid)
        assert (tmp_path / f"{fid}.png").stat().st_size > 10_000
