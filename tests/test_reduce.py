"""The workflow's reduce, in process and fast: chunk files -> the (eta, a, Omega) scene grid.

Truths: each grid cell equals a direct ``classify_batch`` of that one point and the
analytic flags evaluated at that point; the result does not depend on the order the chunk
files are given in; a chunk whose values changed (still readable, old checksum) is refused,
named and set aside.
"""

import netCDF4
import numpy as np
import pytest

from stickslip.model import io

from stickslip.analysis import maps
from stickslip.analysis.classification import classify_batch

from stickslip.workflow import pipeline

SCENE = {"kind": "map_comparison", "a": [0.5, 50.0], "Omega": [0.1, 2.0], "n_a": 4,
         "n_Omega": 3, "eta": [1 / 3, 1.0], "n_transient": 40, "n_record": 16}


@pytest.fixture(scope="module")
def chunks(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("chunks")
    cfg = {"chunk_size": 7, "scenes": {"mc": dict(SCENE)}}
    (dataset,) = pipeline.plan(cfg).datasets.values()
    assert dataset.n_points == 24
    n = pipeline.n_chunks(cfg, dataset.n_points)
    assert n == 4  # 24 points in chunks of 7: the last one is short
    paths = []
    for i in range(n):
        p = tmp / f"main_{i:04d}.nc"
        io.write_netcdf(pipeline.compute_chunk(cfg, "mc", i), p)
        paths.append(p)
    return cfg, paths


def test_reduced_grid_is_the_pointwise_truth(chunks):
    cfg, paths = chunks
    ds = pipeline.reduce_chunks(cfg, "mc", paths[::-1])  # order of the files is irrelevant
    a = np.geomspace(0.5, 50.0, 4)
    om = np.geomspace(0.1, 2.0, 3)
    np.testing.assert_allclose(ds["a"].values, a)
    np.testing.assert_allclose(ds["Omega"].values, om)
    np.testing.assert_allclose(ds["eta"].values, [1 / 3, 1.0])
    for e in (1 / 3, 1.0):
        for aa in a:
            direct = classify_batch(aa, om, e, n_transient=40, n_record=16)
            cell = ds.sel(eta=e, a=aa)
            np.testing.assert_array_equal(cell["response"].values, direct["response"].values)
            np.testing.assert_array_equal(cell["period"].values, direct["period"].values)
            np.testing.assert_array_equal(cell["lyapunov"].values, direct["lyapunov"].values)
            for j, o in enumerate(om):
                assert int(cell["region"].values[j]) == int(maps.response_regions(aa, o, e))
                assert bool(cell["sticking_possible"].values[j]) == \
                    bool(abs(aa * (1 - o**2)) <= 1)
                assert bool(cell["sticking_stable"].values[j]) == \
                    bool(abs(aa * (1 - o**2)) <= e)
                assert bool(cell["sliding_possible"].values[j]) == \
                    bool(maps.sliding_possible(aa, o, e))


def test_reduce_refuses_a_chunk_whose_values_changed(chunks, tmp_path):
    cfg, paths = chunks
    copies = []
    for p in paths:
        q = tmp_path / p.name
        q.write_bytes(p.read_bytes())
        copies.append(q)
    with netCDF4.Dataset(copies[2], "a") as nc:
        nc["lyapunov"][0] = nc["lyapunov"][0] + 1e-3
    with pytest.raises(io.CorruptDatasetError, match="main_0002"):
        pipeline.reduce_chunks(cfg, "mc", copies)
    assert not copies[2].exists()  # set aside, so that a rerun recomputes it
    assert (tmp_path / "main_0002.nc.corrupt").exists()
