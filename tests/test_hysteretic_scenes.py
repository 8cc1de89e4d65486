"""The hysteretic spring's bifurcation diagrams (paper/hysteretic.py, the scene kind) and
what they show: a response that remembers the plastic offset where the cycle stays
elastic, and forgets it where the cycle yields."""

import math

import numpy as np
import pytest

from stickslip import simulate
from stickslip.paper.hysteretic import hysteretic_bifurcation, plot_hysteretic_bifurcation
from stickslip.paper.scenes import bifurcation_chunk
from stickslip.model import io
from stickslip.workflow import pipeline
from stickslip.workflow.registry import ConfigError, StaleDatasetError, resolve_config
from stickslip.workflow.scene_kind import KINDS

A, ETA = 10.0, 1 / 3


def test_linear_limit_is_the_papers_fig7_chunk():
    """alpha = 1: the same slide-end positions and outcomes as the paper's Fig. 7 code."""
    om = np.array([0.09, 0.33, 0.6, 0.9])
    ours = hysteretic_bifurcation("Omega", om, a=A, eta=ETA, alpha=1.0, u_y=math.inf,
                                  n_transient=60, n_record=10)
    ref = bifurcation_chunk("Omega", om, {"a": A, "eta": ETA}, n_transient=60, n_record=10)
    assert np.array_equal(ours.n_slide_ends.values, ref.n_slide_ends.values)
    w = min(ours.sizes["slide_end"], ref.sizes["slide_end"])
    np.testing.assert_allclose(ours.x_tilde.values[:, :w], ref.x_tilde.values[:, :w],
                               rtol=0, atol=1e-12, equal_nan=True)
    assert np.array_equal(ours.sticks.values[:, :w], ref.sticks.values[:, :w])
    assert ours.n_yield_starts.sum() == 0


def _reversals(Om, z0, periods=300, record=20):
    T = 2 * math.pi / Om
    ev = simulate(A, Om, ETA, periods * T, alpha=0.1, u_y=1.0, z0=z0,
                  transient=(periods - record) * T).events
    return ev[ev["kind"] == "reversal"], ev


def test_elastic_cycle_remembers_the_plastic_offset():
    """At Omega = 0.6 the settled sliding cycle never yields, and where it reverses
    depends on the plastic state the run started with: a family of cycles, not one."""
    x_rev = []
    for z0 in (-0.5, 0.0, 0.5):
        rev, ev = _reversals(0.6, z0)
        assert rev.size >= 30 and not np.any(ev["kind"] == "yield_start")
        assert np.ptp(rev["x"]) < 1e-9  # settled: the same point every reversal
        x_rev.append(rev["x"][0])
    assert min(abs(x_rev[0] - x_rev[1]), abs(x_rev[1] - x_rev[2])) > 0.05
    # the linear spring reverses at x = 0 (the paper's symmetric cycle)
    lin = simulate(A, 0.6, ETA, 300 * 2 * math.pi / 0.6).events
    assert abs(lin[lin["kind"] == "reversal"]["x"][-1]) < 1e-9


def test_yielding_cycle_forgets_the_plastic_offset():
    """At Omega = 0.9 the cycle yields twice a period and every start ends on it."""
    cycles = []
    for z0 in (-0.5, 0.0, 0.5):
        rev, ev = _reversals(0.9, z0)
        assert np.count_nonzero(ev["kind"] == "yield_start") == 2 * 20
        cycles.append(np.sort(np.unique(np.round(rev["x"], 9))))
    assert all(c.size == 2 for c in cycles)
    assert np.allclose(cycles[0], cycles[1], atol=1e-8)
    assert np.allclose(cycles[1], cycles[2], atol=1e-8)
    assert cycles[0][1] > 1.0  # the reversals move out to |x| > 1 (0 for the linear spring)


def test_scene_kind_resolves_checks_and_computes():
    cfg = resolve_config({"scenes": {"h": {"kind": "hysteretic_bifurcation", "swept": "u_y",
                                           "range": [0.5, 2.0], "n": 3, "n_transient": 20,
                                           "n_record": 4}}})
    s = cfg["scenes"]["h"]
    kind = KINDS["hysteretic_bifurcation"]
    kind.check("scenes.h", s)
    ds = kind.compute("h", s, None, lambda msg: None)
    assert set(kind.required_variables) <= set(ds.data_vars)
    np.testing.assert_allclose(ds.u_y.values, [0.5, 1.25, 2.0])
    assert float(ds.Omega) == 0.6 and ds.attrs["swept"] == "u_y"
    plot_hysteretic_bifurcation(ds)


@pytest.mark.parametrize("scene, key", [
    ({"swept": "alpha", "range": [0.5, 1.5]}, "range"),
    ({"swept": "u_y", "range": [0.0, 1.0]}, "range"),
    ({"swept": "zeta"}, "swept"),
    ({"alpha": 1.5}, "alpha"),
    ({"swept": "z0", "range": [-1.5, 0.5]}, "range"),   # |z0| > u_y = 1
    ({"swept": "z0", "u_y": 0.4, "range": [-0.5, 0.5]}, "range"),
    ({"swept": "u_y", "z0": 0.5, "range": [0.2, 2.0]}, "z0"),  # u_y = 0.2 < |z0|
    ({"swept": "Omega", "z0": -1.5}, "z0"),
    ({"swept": "alpha", "z0": 1.2, "u_y": 1.0, "range": [0.0, 1.0]}, "z0"),
])
def test_bad_scene_settings_are_refused_naming_the_key(scene, key):
    kind = KINDS["hysteretic_bifurcation"]
    with pytest.raises(ConfigError, match=rf"scenes\.h\.{key}"):
        s = resolve_config({"scenes": {"h": {"kind": "hysteretic_bifurcation",
                                             **scene}}})["scenes"]["h"]
        kind.check("scenes.h", s)


def _z0_scene(Omega, **kw):
    return {"kind": "hysteretic_bifurcation", "swept": "z0", "Omega": Omega, "u_y": 1.0,
            "range": [-0.5, 0.5], "n": 3, "n_transient": 280, "n_record": 20, **kw}


def test_z0_sweep_from_the_config_shows_memory_only_where_the_cycle_stays_elastic():
    """The ledger's finding through the scene: at Omega = 0.6 the settled reversal
    position moves with z0 (the elastic cycle keeps the plastic offset), at 0.9 every
    z0 ends on the one yielding cycle (claims.py, future_hysteretic)."""
    kind = KINDS["hysteretic_bifurcation"]
    spread, yields = {}, {}
    for om in (0.6, 0.9):
        s = resolve_config({"scenes": {"h": _z0_scene(om)}})["scenes"]["h"]
        ds = kind.compute("h", s, None, lambda msg: None)
        np.testing.assert_allclose(ds.z0.values, [-0.5, 0.0, 0.5])
        assert float(ds.u_y) == 1.0
        # the largest slide-end position of each z0's settled record
        spread[om] = np.ptp(np.nanmax(ds.x_tilde.values, axis=1))
        yields[om] = set(ds.n_yield_starts.values.tolist())
    assert spread[0.6] > 0.05 and yields[0.6] == {0}
    assert spread[0.9] < 1e-8 and yields[0.9] == {2 * 20}  # twice a period, every start


def test_a_changed_z0_makes_the_dataset_stale(tmp_path):
    """Results follow inputs: the dataset of z0 = 0 is refused once the scene's z0 is 0.2
    (the workflow reruns it), and the new dataset records the new start."""
    scene = {"kind": "hysteretic_bifurcation", "swept": "u_y", "range": [0.5, 2.0], "n": 2,
             "n_transient": 10, "n_record": 2}
    cfg0 = {"scenes": {"h": scene}}
    cfg1 = {"scenes": {"h": {**scene, "z0": 0.2}}}
    path = tmp_path / "h.nc"
    io.write_netcdf(pipeline.compute_dataset(cfg0, "h"), path)
    s1 = resolve_config(cfg1)["scenes"]["h"]
    with pytest.raises(StaleDatasetError):
        pipeline.open_scene_dataset(path, "h", s1)
    io.write_netcdf(pipeline.compute_dataset(cfg1, "h"), path)
    assert float(pipeline.open_scene_dataset(path, "h", s1).z0) == 0.2


def test_exponent_strip_of_the_elastic_cycle_is_the_closed_forms():
    """At Omega = 0.6 the settled cycle never yields for u_y = 2, 3 (nor for the linear
    spring): it is the paper's symmetric cycle shifted by the plastic offset, so its
    largest exponent is ln of the closed-form multiplier modulus (sliding_cycle.py), to
    the classifier's stated accuracy (lyap_tol per period)."""
    from stickslip.analysis.classification import DEFAULTS
    from stickslip.paper.sliding_cycle import floquet_max

    want = math.log(float(floquet_max(A, 0.6, ETA)))
    ds = hysteretic_bifurcation("u_y", [2.0, 3.0], a=A, Omega=0.6, eta=ETA, alpha=0.1,
                                n_transient=150, n_record=30)
    lin = hysteretic_bifurcation("Omega", [0.6], a=A, eta=ETA, alpha=1.0, u_y=math.inf,
                                 n_transient=150, n_record=30)
    assert (ds.n_yield_starts.values == 0).all()
    for lam in (*ds.lyapunov.values, *lin.lyapunov.values):
        assert abs(lam - want) < DEFAULTS["lyap_tol"], (lam, want)
    meanings = ds.response.attrs["flag_meanings"].split()
    assert {meanings[list(ds.response.attrs["flag_values"]).index(v)]
            for v in ds.response.values} == {"slide"}
    assert (ds.period.values == 1).all()


def test_chaotic_window_has_a_positive_exponent_and_the_strips_are_drawn():
    """The linear limit at Omega = 0.118 (the paper's chaotic window; claims.py) is
    chaotic with a positive exponent; the sliding cycle at 0.6 is not.  The figure gains
    the response and exponent strips (four panels; two without them)."""
    ds = hysteretic_bifurcation("Omega", [0.118, 0.6], a=A, eta=ETA, alpha=1.0, u_y=math.inf,
                                n_transient=300, n_record=60)
    assert ds.lyapunov.values[0] > 0.05 > 0 > ds.lyapunov.values[1]
    meanings = ds.response.attrs["flag_meanings"].split()
    assert meanings[list(ds.response.attrs["flag_values"]).index(ds.response.values[0])] \
        == "chaotic"
    assert len(plot_hysteretic_bifurcation(ds).axes) == 4
    assert len(plot_hysteretic_bifurcation(ds.drop_vars(["lyapunov", "response"])).axes) == 2


def test_alpha_sweep_from_the_config_ends_on_the_linear_cycle():
    """swept: alpha over [0.1, 1] at Omega = 0.9, u_y = 1: the yielding cycle (two yields
    a period, reversals at |x| = 1.4355, the ledger's) and, at alpha = 1, the paper's
    symmetric cycle (no yield, reversals at x = 0)."""
    s = resolve_config({"scenes": {"h": {"kind": "hysteretic_bifurcation", "swept": "alpha",
                                         "range": [0.1, 1.0], "n": 2, "Omega": 0.9,
                                         "n_transient": 280, "n_record": 20}}})["scenes"]["h"]
    ds = KINDS["hysteretic_bifurcation"].compute("h", s, None, lambda msg: None)
    np.testing.assert_allclose(ds.alpha.values, [0.1, 1.0])
    assert ds.n_yield_starts.values.tolist() == [2 * 20, 0]
    x = ds.x_tilde.values
    assert abs(np.nanmax(np.abs(x[0])) - 1.4355) < 5e-5 and np.ptp(np.abs(x[0][:40])) < 1e-8
    assert np.nanmax(np.abs(x[1])) < 1e-9
