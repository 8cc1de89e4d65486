"""The general sweep kind, in-process: grids, outputs, labels, relabelling, CLI input checks."""

import json

import numpy as np
import pytest
import xarray as xr

import stickslip
from stickslip.analysis import classification
from stickslip import cli
from stickslip.model import io
from stickslip.paper import plotting
from stickslip.workflow import pipeline, sweeps
from stickslip.workflow.registry import StaleDatasetError, scene_settings


def run(grid, outputs, **kw):
    """A sweep scene computed and reduced in-process, as the workflow does."""
    cfg = {"scenes": {"s": {"kind": "sweep", "grid": grid, "outputs": outputs,
                            "n_transient": kw.pop("n_transient", 40),
                            "n_record": kw.pop("n_record", 16), **kw}}}
    s = scene_settings(cfg, "s")
    ds = pipeline.run_points("s", s, "main", sweeps.flat_grid(s), threads=1)
    return sweeps.reduce_points("s", s, "main", ds)


def test_grid_values_and_dims_follow_the_grid():
    ds = run({"Omega": {"log": [0.1, 1.0], "n": 3}, "eta": 0.5, "a": {"lin": [1.0, 3.0], "n": 2},
              "v0": [0.5, -0.5]}, ["period"])
    assert ds["period"].dims == ("a", "Omega", "v0")  # one dim per swept parameter
    np.testing.assert_array_equal(ds["Omega"].values, np.geomspace(0.1, 1.0, 3))
    np.testing.assert_array_equal(ds["a"].values, np.linspace(1.0, 3.0, 2))
    np.testing.assert_array_equal(ds["v0"].values, [0.5, -0.5])
    assert ds["eta"].ndim == 0 and float(ds["eta"]) == 0.5 and float(ds["x0"]) == 0.0
    # each grid point is the classifier's answer at that point and start
    om = np.geomspace(0.1, 1.0, 3)[1]
    c = classification.classify_batch([3.0], [om], 0.5, v0=-0.5, n_transient=40, n_record=16)
    assert int(ds["period"].sel(a=3.0, Omega=om, v0=-0.5)) == int(c["period"][0])


def test_labels_are_the_classifiers():
    a = np.geomspace(0.5, 50.0, 4)
    om = np.geomspace(0.08, 2.0, 5)
    ds = run({"a": a.tolist(), "Omega": om.tolist(), "eta": 1 / 3},
             ["response", "period", "lyapunov", "converged"])
    AA, OM = np.meshgrid(a, om, indexing="ij")
    ref = classification.classify_batch(AA.ravel(), OM.ravel(), 1 / 3, n_transient=40,
                                        n_record=16)
    for v in ("response", "period", "lyapunov", "converged"):
        np.testing.assert_array_equal(ds[v].values.ravel(), ref[v].values)


def test_only_what_is_asked_is_computed(monkeypatch):
    def boom(*args, **kw):
        raise AssertionError("the classifier (tangent propagation) ran")

    monkeypatch.setattr(classification, "classify_batch", boom)
    ds = run({"a": 10.0, "Omega": [0.3, 0.6], "eta": 0.5, "x0": [0.0, 1.0]},
             ["poincare", "stick_fraction"])
    assert set(ds.data_vars) == {"poincare_x", "poincare_v", "poincare_stick_starts",
                                 "poincare_reversals", "stick_fraction", "status"}
    with pytest.raises(AssertionError, match="classifier"):
        run({"a": 10.0, "Omega": [0.3, 0.6], "eta": 0.5}, ["response"])


def test_one_d_sweeps_mark_endless_sticking_apart():
    # a = 10, eta = 1: endless sticking near Omega = 1, stick-slip and sliding further out
    ds = run({"a": 10.0, "Omega": [0.9, 0.99, 1.0, 1.08], "eta": 1.0}, ["slide_end_x",
                                                                        "stick_fraction"],
             n_transient=300, n_record=20)
    assert ds["response"].dims == ("Omega",) and ds["lyapunov"].dims == ("Omega",)
    kind = ds["slide_end_kind"].values
    resp = ds["response"].values
    stick = resp == classification.RESPONSE_CODES["stick"]
    for om in (0.99, 1.0):  # an independent check of the label
        assert stickslip.classify(10.0, om, 1.0, n_transient=300, n_record=20).response == \
            "stick"
    assert stick.tolist() == [False, True, True, False]
    assert np.all(kind[stick, 0] == 2) and np.all(kind[stick, 1:] == -1)
    assert not np.any(kind[~stick] == 2)
    np.testing.assert_allclose(ds["stick_fraction"].values[stick], 1.0)
    fig = plotting.sweep_figure(ds)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "sticks for ever at $\\tilde{x}$" in labels and "sticks for ever" not in \
        " ".join(labels).replace("sticks for ever at $\\tilde{x}$", "")
    strip = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
    assert "stick" in strip


def test_classify_dataset_relabels_lazily_as_the_classifier_does(tmp_path):
    ds = run({"a": {"log": [0.5, 30.0], "n": 5}, "Omega": {"log": [0.08, 2.0], "n": 6},
              "eta": [1 / 3, 1.0]},
             ["response", "period", "n_stick_per_period", "poincare_statistics", "converged",
              "poincare", "lyapunov"], n_transient=100, n_record=40,
             max_periods=140)  # the classifier sees exactly the stored record
    ds.attrs.update(io.cf_attrs("test"))
    io.write_netcdf(ds.drop_vars("lyapunov"), tmp_path / "s.nc")
    lazy = xr.open_dataset(tmp_path / "s.nc", chunks={})  # chunked on disk: dask arrays
    assert lazy["poincare_x"].chunks is not None
    lab = stickslip.classify_dataset(lazy)
    assert lab["response"].chunks is not None  # still lazy
    lab = lab.compute()
    # where no exponent is needed (settled, periodic or stuck): the classifier's labels
    settled = (ds["converged"].values == 1) & np.isin(ds["response"].values, [0, 1, 2])
    assert settled.sum() > 20
    for v in ("response", "period", "n_stick_per_period", "n_distinct", "spread"):
        np.testing.assert_array_equal(lab[v].values[settled], ds[v].values[settled])
    # where the record shows no period the stored label stands, never a new one ...
    aperiodic = lab["aperiodic"].values == 1
    assert aperiodic.sum() > 0
    np.testing.assert_array_equal(lab["response"].values[aperiodic],
                                  ds["response"].values[aperiodic])
    assert np.all(lab["label_source"].values[aperiodic] == 1)
    # ... and without a stored label or exponent such points are undetermined
    bare = stickslip.classify_dataset(lazy.drop_vars("response")).compute()
    assert np.all(bare["response"].values[bare["aperiodic"].values == 1] == 5)
    # with the stored exponent, settled aperiodic points get the classifier's label too
    with_lyap = stickslip.classify_dataset(lazy.assign(lyapunov=ds["lyapunov"])).compute()
    ok = ds["converged"].values == 1
    np.testing.assert_array_equal(with_lyap["response"].values[ok], ds["response"].values[ok])
    # a coarser tolerance finds at least as many periodic points
    coarse = stickslip.classify_dataset(lazy, tol=1e-3).compute()
    assert (coarse["period"] > 0).sum() >= (lab["period"] > 0).sum()
    with pytest.raises(KeyError, match="poincare"):
        stickslip.classify_dataset(ds.drop_vars("poincare_x"))


def test_a_chunk_of_other_settings_is_refused(tmp_path):
    cfg = {"chunk_size": 4, "scenes": {"s": {"kind": "sweep", "outputs": ["period"],
                                             "grid": {"a": 10.0, "Omega": [0.3, 0.5],
                                                      "eta": 0.5},
                                             "n_transient": 10, "n_record": 8}}}
    io.write_netcdf(pipeline.compute_chunk(cfg, "s", 0), tmp_path / "main_0000.nc")
    cfg["scenes"]["s"]["n_transient"] = 11
    with pytest.raises(StaleDatasetError, match="scene s"):
        pipeline.reduce_chunks(cfg, "s", [tmp_path / "main_0000.nc"])


BAD = [
    (["--scene", "nope"], {}, "--scene nope"),
    ([], {"outputs": ["response", "bogus"]}, "scenes.s.outputs"),
    ([], {"grid": {"a": 10.0, "Omega": {"lin": [1.0, 1.0], "n": 3}, "eta": 0.5}},
     "scenes.s.grid.Omega.lin"),
    ([], {"grid": {"a": 10.0, "Omega": {"log": [2.0, 1.0], "n": 3}, "eta": 0.5}},
     "scenes.s.grid.Omega.log"),
    ([], {"grid": {"a": 10.0, "Omega": {"lin": [0.1, 1.0], "n": 0}, "eta": 0.5}},
     "scenes.s.grid.Omega.n"),
    ([], {"grid": {"a": 10.0, "Omega": [0.5], "eta": [0.5, 1.5]}}, "scenes.s.grid.eta"),
    ([], {"grid": {"a": -1.0, "Omega": [0.5], "eta": 0.5}}, "scenes.s.grid.a"),
    ([], {"grid": {"a": 1.0, "Omega": [0.5], "eta": 0.5, "b": 1.0}}, "scenes.s.grid.b"),
]


@pytest.mark.parametrize("args,change,key", BAD)
def test_cli_sweep_refuses_bad_input_before_work(tmp_path, capsys, args, change, key):
    import yaml

    scene = {"kind": "sweep", "grid": {"a": 10.0, "Omega": [0.5, 0.6], "eta": 0.5}}
    scene.update(change)
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"scenes": {"s": scene}}))
    out = tmp_path / "out.nc"
    rc = cli.main(["sweep", str(cfg), "--scene", "s", "--out", str(out), *args])
    err = capsys.readouterr().err
    assert rc != 0 and key in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists() and list(tmp_path.iterdir()) == [cfg]


def test_cli_classify(capsys):
    assert cli.main(["classify", "--a", "10", "--Omega", "0.6", "--eta", "0.3333333333333333",
                     "--n-transient", "100", "--n-record", "32", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    ref = stickslip.classify(10.0, 0.6, 1 / 3, n_transient=100, n_record=32)
    assert got["response"] == ref.response and got["period"] == ref.period
    assert got["lyapunov"] == pytest.approx(ref.lyapunov, abs=0)
    assert cli.main(["classify", "--a", "10", "--Omega", "0.6", "--eta", "2"]) == 2
    assert "eta" in capsys.readouterr().err


def test_every_sweepable_parameter_reaches_the_solver():
    """compute_points passes the grid's extended names as keywords: both entry points take them."""
    import inspect

    from stickslip.solve.sweep import run_sweep

    for f in (classification.classify_batch, run_sweep):
        params = inspect.signature(f).parameters
        assert all(k in params for k in sweeps.SWEEPABLE if k not in sweeps.REQUIRED), f
    for name in sweeps.EXTENDED:
        cfg = {"scenes": {"s": {"kind": "sweep",
                                "grid": {"a": 1.0, "Omega": [0.5], "eta": 0.5, name: 0.1}}}}
        assert scene_settings(cfg, "s")["grid"][name] == 0.1


@pytest.mark.parametrize("kind_settings", [
    # points with different slide-end counts: sub-batches are padded when combined
    {"kind": "bifurcation", "swept": "Omega", "range": [0.05, 1.5], "n": 300, "a": 10.0,
     "eta": 1 / 3, "n_transient": 30, "n_record": 8},
    {"kind": "sweep", "grid": {"a": {"log": [0.5, 50.0], "n": 15}, "Omega": {"log": [0.08, 2.0],
                                                                        "n": 20},
                               "eta": 1 / 3},
     "outputs": ["response", "period", "lyapunov", "converged", "slide_end_x"],
     "n_transient": 30, "n_record": 16},
])
def test_a_chunk_is_the_same_on_one_thread_and_on_a_pool_of_two(kind_settings):
    """threads = 2 runs sub-batches on two Python threads (serial, GIL-free kernels):
    the chunk must equal the one-thread chunk, variable by variable, dtypes included."""
    cfg = {"scenes": {"s": kind_settings}}
    s = scene_settings(cfg, "s")
    from stickslip.workflow.registry import kind_of

    points = kind_of(s).grid(s, "main")
    one = pipeline.run_points("s", s, "main", points, threads=1, progress=lambda *a: None)
    calls = []
    two = pipeline.run_points("s", s, "main", points, threads=2,
                              progress=lambda *a: calls.append(a[1]))
    assert len(calls) >= 2  # really split into sub-batches
    xr.testing.assert_identical(one, two)
    if "slide_end_kind" in one:
        assert one["slide_end_kind"].dtype == np.int8
        assert (one["slide_end_kind"].values == -1).any()  # padded rows are "no slide end"
