"""Coexisting attractors and basins: the overlap region's two cycles, uniqueness, refinement."""

import math

import numpy as np
import pytest

from stickslip import classify, simulate

from stickslip.model import io

from stickslip.analysis import maps
from stickslip.analysis.basins import (attractors, count_attractors, overlap_comparison,
                                  symmetric_cycle_state)
from stickslip.model.params import ParameterError

BISTABLE = (1.5, 0.8, 1 / 3)  # inside the analytic overlap: (11) and (17) hold
UNIQUE = (10.0, 0.6, 1 / 3)  # (17) only: the sliding cycle attracts every start
FAST = {"n_transient": 100, "n_record": 60}


def test_symmetric_cycle_state_closes_after_one_period():
    """The state of (16) at phase 0 returns to itself after one forcing period (exact solver)."""
    a, om, eta = UNIQUE
    x, v = symmetric_cycle_state(a, om, eta)
    tr = simulate(a, om, eta, 2 * math.pi / om, x0=x, v0=v, outputs=("events",))
    assert tr.final_state["x"] == pytest.approx(x, abs=1e-10)
    assert tr.final_state["v"] == pytest.approx(v, abs=1e-10)
    ev = tr.events
    assert list(ev["kind"]) == ["reversal", "reversal"]  # two reversals, no sticking
    np.testing.assert_allclose(ev["x"], 0.0, atol=1e-9)  # at x = 0, half a period apart
    assert ev["t"][1] - ev["t"][0] == pytest.approx(math.pi / om, rel=1e-9)


def test_bistable_point_in_overlap_sticks_from_rest_and_slides_on_the_cycle():
    a, om, eta = BISTABLE
    assert maps.response_regions(a, om, eta) == 4  # analytic overlap
    lam = 0.2
    assert abs(float(maps.alpha(a, om))) + lam <= 1  # inside the endless-sticking diamond
    rest = classify(a, om, eta, x0=lam, v0=a * om, **FAST)  # at rest on the support
    assert rest.response == "stick" and rest.settled_by == "stuck_forever"
    xc, vc = symmetric_cycle_state(a, om, eta)
    cyc = classify(a, om, eta, x0=xc, v0=vc, **FAST)
    assert cyc.response == "slide" and cyc.period == 1 and cyc.n_reversals_per_period == 2
    assert cyc.converged and np.abs(cyc.multipliers).max() < 1
    ds = attractors(a, om, eta, starts=[[lam, a * om], [xc, vc]], **FAST)
    assert ds.sizes["attractor"] == 2
    assert ds["basin"].values.tolist() == [0, 1]
    labels = ds["attractor_response"].attrs["flag_meanings"].split()
    codes = list(ds["attractor_response"].attrs["flag_values"])
    got = [labels[codes.index(c)] for c in ds["attractor_response"].values]
    assert got == ["stick", "slide"]
    # the sliding attractor is the analytic cycle of (16)
    assert float(ds["attractor_x"][1]) == pytest.approx(xc, abs=1e-6)
    assert float(ds["attractor_v"][1]) == pytest.approx(vc, abs=1e-6)


def test_unique_attractor_from_every_start():
    a, om, eta = UNIQUE
    ds = attractors(a, om, eta, ics=(np.linspace(-4, 4, 4), np.linspace(-4, 4, 4)), **FAST)
    assert ds.sizes["attractor"] == 1
    assert np.all(ds["basin"].values == 0) and int(ds["basin_size"][0]) == 16
    xc, vc = symmetric_cycle_state(a, om, eta)
    assert float(ds["attractor_x"][0]) == pytest.approx(xc, abs=1e-6)
    assert float(ds["attractor_v"][0]) == pytest.approx(vc, abs=1e-6)


def test_period_three_orbit_is_one_attractor_from_each_of_its_points():
    a, om, eta = 2.716203247675568, 0.42186234002233064, 1 / 3
    c = classify(a, om, eta, **FAST)
    assert c.period == 3 and c.converged
    pts = np.stack([c.strobe.x.values[-3:], c.strobe.v.values[-3:]], axis=-1)
    assert np.ptp(pts[:, 0]) > 1e-3  # three distinct section points
    ds = attractors(a, om, eta, starts=pts, **FAST)
    assert ds.sizes["attractor"] == 1 and int(ds["attractor_period"][0]) == 3
    assert ds["basin"].values.tolist() == [0, 0, 0]


def test_count_unchanged_when_start_grid_is_refined():
    pts = np.array([BISTABLE, (5.0, 0.9, 1.0), UNIQUE])
    counts = []
    for n in (4, 8):
        g = np.linspace(-4, 4, n)
        ds = count_attractors(pts[:, 0], pts[:, 1], pts[:, 2], ics=(g, g), **FAST)
        assert np.all(ds["n_unsettled_starts"].values == 0)
        counts.append(ds["n_attractors"].values)
    np.testing.assert_array_equal(counts[0], counts[1])
    assert counts[0].tolist()[0] == 2 and counts[0].tolist()[2] == 1
    assert counts[0][1] >= 2  # (5, 0.9, 1): stick-slip and stick coexist


def test_attractor_dataset_is_cf_and_round_trips(tmp_path):
    ds = attractors(*BISTABLE, ics=(np.linspace(-4, 4, 3), np.linspace(-4, 4, 2)), **FAST)
    for name, var in ds.variables.items():
        assert "long_name" in var.attrs, name
    b = ds["basin"]
    assert len(b.attrs["flag_values"]) == len(b.attrs["flag_meanings"].split())
    assert b.attrs["flag_meanings"].split()[0] == "unsettled"
    path = tmp_path / "basins.nc"
    ds.attrs.update(io.cf_attrs("basins test"))  # the pipeline's global attributes
    io.write_netcdf(ds, path)
    back = io.open_checked(path).load()
    np.testing.assert_array_equal(back["basin"].values, ds["basin"].values)


def test_overlap_comparison_counts():
    import xarray as xr

    a = np.array([1.5, 1.5, 10.0, 10.0])
    om = np.array([0.8, 0.8, 0.6, 0.6])
    ov = maps.sticking_possible(a, om) & maps.sliding_possible(a, om, 1 / 3)
    assert ov.tolist() == [True, True, False, False]
    ds = xr.Dataset({"n_attractors": ("point", [2, 1, 2, 1])},
                    coords={"a": ("point", a), "Omega": ("point", om),
                            "eta": ("point", np.full(4, 1 / 3))})
    t = overlap_comparison(ds)
    assert t["overlap_points"].values.tolist() == [2]
    assert t["overlap_bistable"].values.tolist() == [1]
    assert t["bistable_points"].values.tolist() == [2]
    assert t["bistable_outside_overlap"].values.tolist() == [1]


def test_bad_starts_are_rejected_before_any_work():
    with pytest.raises(ParameterError, match="starts"):
        attractors(*UNIQUE, starts=[[0.0, np.nan]])
    with pytest.raises(ParameterError, match="ics"):
        attractors(*UNIQUE, ics=([0.0], [[1.0, 2.0]]))
    with pytest.raises(ParameterError, match="no symmetric cycle"):
        symmetric_cycle_state(0.1, 0.8, 1.0)


def test_one_orbit_whatever_the_forcing_phase_of_the_start():
    """The cycle of (16) started a quarter and half a period on is still one attractor."""
    a, om, eta = UNIQUE
    xc, vc = symmetric_cycle_state(a, om, eta)
    starts = [[xc, vc, 0.0]]
    for phase in (0.5 * math.pi, math.pi):
        tr = simulate(a, om, eta, phase / om, x0=xc, v0=vc, outputs=())
        starts.append([tr.final_state["x"], tr.final_state["v"], phase])
    assert abs(starts[2][0] + xc) < 1e-9  # half a period on: the mirror state (-x, -v)
    ds = attractors(a, om, eta, starts=starts, **FAST)
    assert ds.sizes["attractor"] == 1 and ds["basin"].values.tolist() == [0, 0, 0]
    assert float(ds["attractor_x"][0]) == pytest.approx(xc, abs=1e-6)


def test_figures_show_every_attractor_and_count():
    import xarray as xr

    from stickslip.paper.attractor_plots import attractor_count_figure, basins_figure

    ds = attractors(*BISTABLE, starts=[[0.2, BISTABLE[0] * BISTABLE[1]],
                                       list(symmetric_cycle_state(*BISTABLE))], **FAST)
    fig = basins_figure(ds)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["stick (1 starts)", "slide, period 1 (1 starts)"]
    a = np.array([1.0, 10.0])
    om = np.array([0.5, 2.0])
    cm = xr.Dataset({"n_attractors": (("eta", "a", "Omega"), np.array([[[1, 2], [3, 7]]])),
                     "overlap": (("eta", "a", "Omega"), np.zeros((1, 2, 2), np.int8))},
                    coords={"eta": [1 / 3], "a": a, "Omega": om})
    fig = attractor_count_figure(cm)
    assert len(fig.axes) == 1
    shown = fig.axes[0].collections[0].get_array()
    assert np.asarray(shown).ravel().tolist() == [1, 2, 3, 4]  # 7 shows as ">= 4"


def test_scene_kinds_compute_basins_and_the_overlap_table(tmp_path):
    from stickslip.workflow import registry

    cfg = registry.resolve_config({"scenes": {
        "b": {"kind": "basins", "a": BISTABLE[0], "Omega": BISTABLE[1], "eta": BISTABLE[2],
              "starts": 3},
        "m": {"kind": "attractor_map", "a": [1.5, 10.0], "Omega": [0.6, 0.8], "n_a": 2,
              "n_Omega": 2, "eta": [1 / 3], "starts": 3}}})
    kinds = registry.KINDS
    ds = kinds["basins"].compute("b", cfg["scenes"]["b"], "main", lambda msg: None)
    assert ds.sizes["attractor"] == 2 and ds["basin"].shape == (3, 3)
    m = kinds["attractor_map"].compute("m", cfg["scenes"]["m"], "main", lambda msg: None)
    kinds["attractor_map"].tables("m", cfg["scenes"]["m"], {"main": m}, tmp_path,
                                  lambda msg: None)
    rows = (tmp_path / "m_overlap.csv").read_text().splitlines()
    assert rows[0].split(",")[:3] == ["eta", "overlap_points", "overlap_bistable"]
    # (1.5, 0.8) is in the overlap and bistable; (10, 0.6) is outside with one attractor
    assert int(m["overlap"].sel(a=1.5, Omega=0.8).squeeze()) == 1
    assert int(m["n_attractors"].sel(a=1.5, Omega=0.8).squeeze()) == 2
    assert int(m["n_attractors"].sel(a=10.0, Omega=0.6).squeeze()) == 1
