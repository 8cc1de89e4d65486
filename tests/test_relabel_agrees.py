"""classify_dataset never contradicts the classifier that wrote the data (issue 23, item 4)."""

from pathlib import Path

import numpy as np
import xarray as xr

import stickslip
from stickslip.cli import main

EXAMPLE = Path(__file__).resolve().parents[1] / "config" / "examples" / "initial_conditions.yaml"


def test_readme_example_relabels_to_its_stored_labels(tmp_path):
    """The README's example: the initial-conditions sweep of the chaotic window, relabelled
    with default settings, agrees with its stored labels and periods at every point."""
    out = tmp_path / "ic.nc"
    assert main(["sweep", str(EXAMPLE), "--scene", "initial_conditions", "--out", str(out)]) == 0
    with xr.open_dataset(out, chunks={}) as ds:
        lab = stickslip.classify_dataset(ds).compute()
        stored = ds[["response", "period"]].load()
        lyap = ds["lyapunov"].load()
        no_label = stickslip.classify_dataset(ds.drop_vars(["response", "period"])).compute()
    resp = stored["response"].values
    assert set(np.unique(resp)) >= {2, 4}  # stable stick-slip starts and chaotic ones
    np.testing.assert_array_equal(lab["response"].values, resp)
    np.testing.assert_array_equal(lab["period"].values, stored["period"].values)
    # the stable orbits (settled after the stored record, lambda < 0) are never called
    # quasi-periodic: without the stored label a negative exponent leaves them undetermined
    stable = (resp == 2) & (lyap.values < 0)
    assert stable.sum() > 20
    assert not np.any(no_label["response"].values[stable] == 3)
    unresolved = stable & (no_label["period"].values == 0)
    assert np.all(no_label["response"].values[unresolved] == 5)
    assert np.all(no_label["label_source"].values[unresolved] == 3)
