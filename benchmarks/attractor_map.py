"""Coexisting attractors over the Fig. 6 plane and the basins of one bistable point.

Computes (on demand; not a test) the number of attractors reached from a grid of
starts on an (a, Omega) grid for eta = 1/3 and 1, the comparison with the
analytic overlap region, and the basins of (5, 0.9, 1); writes the datasets and
figures under ``results/attractors/`` (not tracked) and prints the table.

    PYTHONPATH=src python benchmarks/attractor_map.py [--n 40] [--starts 4] [--basin-n 41]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=40, help="a and Omega grid size")
    ap.add_argument("--starts", type=int, default=4, help="starts per axis in [-4, 4]")
    ap.add_argument("--basin-n", type=int, default=41)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="results/attractors")
    args = ap.parse_args()
    from stickslip.model import io
    from stickslip.paper.attractor_plots import attractor_count_figure, basins_figure
    from stickslip.analysis.basins import attractor_count_map, attractors, overlap_comparison
    from stickslip.paper.plotting import save

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    settle = {"n_transient": 100, "n_record": 100, "max_periods": 5000}
    g = np.linspace(-4.0, 4.0, args.starts)
    t = time.perf_counter()
    cm = attractor_count_map((0.1, 100.0), (0.05, 10.0), args.n, args.n, [1 / 3, 1.0],
                             ics=(g, g), threads=args.threads, **settle)
    t_map = time.perf_counter() - t
    cm.attrs.update(io.cf_attrs("stickslip attractor count map"))
    io.write_netcdf(cm, out / "attractor_count_map.nc")
    save(attractor_count_figure(cm), out / "attractor_count_map")
    table = overlap_comparison(cm.stack(point=("eta", "a", "Omega")).reset_index("point"))
    print(f"attractor count map: {args.n} x {args.n} per eta, {args.starts} x {args.starts} "
          f"starts in [-4, 4]^2, settle={settle}: {t_map:.1f} s")
    for i, e in enumerate(table["eta"].values):
        row = {k: int(table[k].values[i]) for k in table.data_vars}
        print(f"eta={e:.4g}: {row}")
    for k in (1, 2, 3):
        print(f"points with {k} attractors per eta:",
              [int((cm['n_attractors'].sel(eta=e) == k).sum()) for e in cm['eta'].values])
    b = np.linspace(-4.0, 4.0, args.basin_n)
    t = time.perf_counter()
    ds = attractors(5.0, 0.9, 1.0, ics=(b, b), threads=args.threads, **settle)
    print(f"basins of (5, 0.9, 1) on {args.basin_n}^2 starts: {time.perf_counter() - t:.1f} s; "
          f"{ds.sizes['attractor']} attractors, basin sizes {ds['basin_size'].values.tolist()}, "
          f"responses {ds['attractor_response'].values.tolist()}, periods "
          f"{ds['attractor_period'].values.tolist()}, x {np.round(ds['attractor_x'].values, 5)}")
    ds.attrs.update(io.cf_attrs("stickslip basins (5, 0.9, 1)"))
    io.write_netcdf(ds, out / "basins_a5_Omega09_eta1.nc")
    save(basins_figure(ds), out / "basins_a5_Omega09_eta1")


if __name__ == "__main__":
    main()
