"""Sweep scenes: flattened parameter grids, their chunks and the reshaping back to a grid."""

from __future__ import annotations

import numpy as np

__all__ = ["map_grid_from_points"]


def map_grid_from_points(ds, grid):
    """Reshape a classified flat ``point`` dataset to (eta, a, Omega) and add the analytic maps.

    The analytic masks are evaluated lazily with dask over the same chunks, and
    the whole dataset is computed in one parallel pass.
    """
    import xarray as xr

    from .. import maps, scenes

    etas = np.unique(grid["eta"])
    a = np.unique(grid["a"])
    om = np.unique(grid["Omega"])
    shape = (etas.size, a.size, om.size)
    sp = xr.apply_ufunc(maps.sticking_possible, ds["a"], ds["Omega"], dask="parallelized",
                        output_dtypes=[bool])
    ss = xr.apply_ufunc(maps.sticking_stable, ds["a"], ds["Omega"], ds["eta"],
                        dask="parallelized", output_dtypes=[bool])
    sl = xr.apply_ufunc(maps.sliding_possible, ds["a"], ds["Omega"], ds["eta"],
                        dask="parallelized", output_dtypes=[bool])
    region = xr.apply_ufunc(maps.response_regions, ds["a"], ds["Omega"], ds["eta"],
                            dask="parallelized", output_dtypes=[np.int8])
    work = ds.drop_vars(["a", "Omega", "eta", "point"]).assign(
        sticking_possible=sp.astype(np.int8), sticking_stable=ss.astype(np.int8),
        sliding_possible=sl.astype(np.int8), region=region)
    computed = work.compute()  # one dask pass over all chunks
    out = {}
    for name, var in computed.data_vars.items():
        out[name] = (("eta", "a", "Omega"), var.values.reshape(shape), dict(ds[name].attrs)
                     if name in ds else {})
    res = xr.Dataset(out, coords={"eta": ("eta", etas, scenes.PARAM_ATTRS["eta"]),
                                  "a": ("a", a, scenes.PARAM_ATTRS["a"]),
                                  "Omega": ("Omega", om, scenes.PARAM_ATTRS["Omega"])})
    res["sticking_possible"].attrs = scenes.flag_attrs(scenes.BOOL_FLAGS,
                                                       "endless sticking possible (11)")
    res["sticking_stable"].attrs = scenes.flag_attrs(scenes.BOOL_FLAGS,
                                                     "endless sticking stable (12)")
    res["sliding_possible"].attrs = scenes.flag_attrs(
        scenes.BOOL_FLAGS, "symmetric sliding cycle possible (17)")
    res["region"].attrs = scenes.flag_attrs(maps.ANALYTIC_REGIONS, "analytic region of Fig. 6")
    res["locus_a"] = (("eta", "Omega"), np.stack([maps.locus_a(om, e) for e in etas]),
                      {"long_name": "a on the locus (22) with the paper's c(eta)",
                       "units": "1"})
    res.attrs.update({k: v for k, v in ds.attrs.items() if k in ("n_transient", "n_record")})
    return res
