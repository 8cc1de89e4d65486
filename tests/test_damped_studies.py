"""Datasets, table and figures of the extended-model studies (tiny grids)."""

import numpy as np
import pytest
from xarray import open_dataset

from stickslip.paper import beyond as dstud
from stickslip.analysis.classification import RESPONSE_CODES
from stickslip.model.io import cf_attrs, verify_file, write_netcdf
from stickslip.paper.plotting import save
from stickslip.workflow.registry import ConfigError


def _cf_complete(ds, path):
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "long_name" in var.attrs, name
        assert "units" in var.attrs or "flag_values" in var.attrs, name
    ds = ds.assign_attrs(cf_attrs("extended-model study (test)"))
    write_netcdf(ds, path)  # the project's writer checks CF metadata itself
    verify_file(path)  # raises unless it reads back with its checksum


def test_viscous_maps_table_and_figure(tmp_path):
    ds = dstud.viscous_response_maps(a_range=(0.5, 20), Omega_range=(0.3, 1.5), n_a=5,
                                     n_Omega=4, zetas=(0.0, 0.2), n_transient=100,
                                     n_record=40, threads=1)
    _cf_complete(ds, tmp_path / "maps.nc")
    assert ds.response.shape == (2, 5, 4)
    # the prediction is the boundary on the grid, and the table lists exactly the mismatches
    np.testing.assert_array_equal(ds.nonstop_predicted.values == 1,
                                  ds.a.values[None, :, None] > ds.a_boundary.values[:, None, :])
    df = dstud.den_hartog_disagreements(ds)
    slide = ds.response.values == RESPONSE_CODES["slide"]
    assert len(df) == int((slide != (ds.nonstop_predicted.values == 1)).sum())
    summ = dstud.den_hartog_summary(ds)
    assert list(summ.points) == [20, 20]
    assert summ.slide_below_boundary.sum() + summ.not_slide_above_boundary.sum() == len(df)
    save(dstud.plot_viscous_maps(ds), tmp_path / "maps")
    assert (tmp_path / "maps.png").stat().st_size > 0


def test_spring_support_study_and_figure(tmp_path):
    st = dstud.spring_support_study(a_A=[0.0, 2.0], Omega_A=[0.6, 0.6 * np.sqrt(2), 1.2],
                                    n_transient=60, n_record=20, threads=1)
    _cf_complete(st, tmp_path / "spring.nc")
    # a_A = 0 is the paper's sliding cycle at a = 10, Omega = 0.6, whatever Omega_A
    assert np.all(st.response.values[0] == RESPONSE_CODES["slide"])
    assert np.all(st.stick_fraction.values[0] == 0)
    assert np.all((st.stick_fraction.values >= 0) & (st.stick_fraction.values <= 1))
    save(dstud.plot_spring_support_study(st), tmp_path / "spring")
    assert (tmp_path / "spring.png").stat().st_size > 0


def test_spring_support_bifurcation(tmp_path):
    ds = dstud.spring_support_bifurcation([0.0, 1.5, 3.0], n_transient=60, n_record=10,
                                          threads=1)
    _cf_complete(ds, tmp_path / "bif.nc")
    # a_A = 0: the paper's symmetric cycle (reversals at x = 0, approached as the
    # cycle attracts), two slide ends per period
    assert ds.n_slide_ends.values[0] == 20
    np.testing.assert_allclose(ds.x_tilde.values[0, :20], 0.0, atol=1e-3)
    assert np.all(ds.sticks.values[0, :20] == 0)
    assert np.all(ds.status.values == 0)
    save(dstud.plot_spring_support_bifurcation(ds), tmp_path / "bif")
    assert (tmp_path / "bif.png").stat().st_size > 0


def test_spring_support_scenes_through_the_registry(tmp_path):
    """The two spring-support kinds compute, write (CF, settings hash) and draw in-process.

    (config/test.yaml runs den_hartog_viscous through Snakemake; these two run here,
    without a process per job.)
    """
    from stickslip.workflow import pipeline

    cfg = {"scenes": {
        "spring": {"kind": "spring_support", "a_A": [0.0, 2.0], "n_a_A": 2,
                   "Omega_A": [0.5, 1.5], "n_Omega_A": 2, "n_transient": 30, "n_record": 16},
        "spring_bif": {"kind": "spring_support_bifurcation", "a_A": [0.0, 2.0], "n": 3,
                       "n_transient": 30, "n_record": 8}}}
    for scene in cfg["scenes"]:
        ds = pipeline.compute_dataset(cfg, scene)
        path = tmp_path / f"{scene}.nc"
        write_netcdf(ds, path)
        pipeline.plot_figure(cfg, scene, [str(path)], tmp_path / scene)
        assert (tmp_path / f"{scene}.png").stat().st_size > 0
    # Omega_A = Omega (0.6) is added to the grid, and zeta = 0 refuses Omega_A near 1
    with open_dataset(tmp_path / "spring.nc") as ds:
        assert 0.6 in ds.Omega_A.values
    bad = {"scenes": {"s": {"kind": "spring_support_bifurcation", "Omega_A": 1.0}}}
    with pytest.raises(ConfigError, match="Omega_A"):
        pipeline.plan(bad)
