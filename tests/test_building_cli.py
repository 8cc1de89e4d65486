"""``stickslip building``: results as the API gives them, bad input on one line (exit 2).

The JSON summary against :func:`stickslip.building_response` of the same building (its
options map onto :class:`stickslip.Building`), the NetCDF time histories (CF, readable,
checksummed), and every expected failure as one ``stickslip: error:`` line: exit 2 for
bad input, 1 for a run that ends on a budget.
"""

import json

import numpy as np
import pytest
from test_cli import assert_one_line_error, main_run

from stickslip import Building, building_response, read_record
from stickslip.cli import main

BASE = ["--storeys", "3", "--mass", "2e5", "--stiffness", "4e8", "--mu", "0.05"]


@pytest.fixture()
def record_csv(tmp_path):
    rng = np.random.default_rng(1)
    acc = np.convolve(rng.normal(size=300), np.ones(5) / 5, "same") * 0.3
    p = tmp_path / "rec.csv"
    p.write_text("time (s),acc (g)\n" + "".join(f"{0.01 * i:.2f},{a:.9f}\n"
                                                for i, a in enumerate(acc)))
    return p


def test_json_matches_the_api(record_csv, capsys):
    args = ["--masses", "2e5,2e5,1.5e5", "--stiffnesses", "4e8,3.5e8,3e8", "--damping",
            "0.02,0.04,0.06", "--base-period", "2.5", "--mu", "0.05", "--mu-static", "0.06",
            "--base-zeta", "0.05", "--damper", "1:3e4:4e4"]
    assert main(["building", str(record_csv), *args, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    b = Building([2e5, 2e5, 1.5e5], [4e8, 3.5e8, 3e8], [0.02, 0.04, 0.06], base_period=2.5,
                 mu=0.05, mu_static=0.06, base_zeta=0.05, dampers=[(1, 3e4, 4e4)])
    ds = building_response(read_record(record_csv), b)
    for name, value in out["results"].items():
        np.testing.assert_array_equal(value, ds[name].values, err_msg=name)
        assert out["units"][name] == ds[name].attrs["units"]
    assert Building(**{k: v for k, v in out["parameters"].items()
                       if k not in ("record", "npts", "dt")}) == b
    assert out["parameters"]["npts"] == 300
    assert len(out["results"]["peak_drift"]) == 3
    assert len(out["results"]["peak_floor_acceleration"]) == 4  # the base slab and 3 floors
    assert out["results"]["n_stick_starts"] > 0


def test_text_output_names_every_result(record_csv, capsys):
    from stickslip.records.building_cli import PROFILES, SUMMARY

    assert main(["building", str(record_csv), *BASE]) == 0
    text = capsys.readouterr().out
    assert text.startswith("# rec: 300 samples at 0.01 s; Building(masses=[200000] * 3")
    names = [line.split()[0] for line in text.splitlines() if not line.startswith("#")]
    assert names == list(SUMMARY + PROFILES)


def test_out_writes_cf_netcdf_time_histories(record_csv, tmp_path):
    from stickslip.model.io import open_checked

    out = tmp_path / "h.nc"
    assert main(["building", str(record_csv), *BASE, "--dt", "0.02", "--out", str(out)]) == 0
    with open_checked(out) as ds:  # the checksum and the CF attributes
        assert ds.attrs["history"].endswith("stickslip building")
        assert ds.sizes["time"] >= 150 and float(ds.time[1]) == pytest.approx(0.02)
        assert ds.drift.dims == ("time", "storey") and ds.sizes["floor"] == 4
        assert float(np.abs(ds.base_displacement).max()) <= float(
            ds.peak_base_displacement) * (1 + 1e-12)


BAD = [
    (["--storeys", "0", "--mass", "1", "--stiffness", "1", "--mu", "0.05"], "--storeys"),
    (["--storeys", "11", "--mass", "1", "--stiffness", "1", "--mu", "0.05"], "1 to 10"),
    (["--mass", "1", "--stiffness", "1", "--mu", "0.05"], "--mass needs --storeys"),
    (["--storeys", "2", "--stiffness", "1", "--mu", "0.05"], "give the mass"),
    (["--storeys", "2", "--mass", "1", "--masses", "1,1", "--stiffness", "1", "--mu", "0.05"],
     "not both"),
    (["--storeys", "3", "--masses", "1,1", "--stiffness", "1", "--mu", "0.05"],
     "--masses lists 2 values but --storeys is 3"),
    (["--masses", "1,1", "--stiffnesses", "1,1,1", "--mu", "0.05"],
     "--stiffnesses must list one stiffness per storey"),
    (["--masses", "1,-2", "--stiffnesses", "1,1", "--mu", "0.05"], "--masses[1] must be"),
    (["--masses", "1,x", "--stiffnesses", "1,1", "--mu", "0.05"], "--masses: 'x' is not"),
    (["--masses", "1,1", "--stiffnesses", "1,0", "--mu", "0.05"], "--stiffnesses[1]"),
    ([*BASE, "--damping", "1.5"], "--damping must be a damping ratio in [0, 1)"),
    ([*BASE, "--damping", "0.1,0.1"], "--damping must be one ratio or one per mode"),
    ([*BASE, "--base-period", "-1"], "--base-period must be"),
    ([*BASE, "--base-zeta", "0.1"], "needs a base_period"),
    ([*BASE, "--mu-static", "0.01"], "--mu-static must be"),
    (["--storeys", "3", "--mass", "2e5", "--stiffness", "4e8", "--mu", "-1"], "--mu must be"),
    (["--storeys", "3", "--mass", "2e5", "--stiffness", "4e8", "--mu", "0"],
     "mu must be > 0 under a record"),
    ([*BASE, "--damper", "3:1e4"], "--damper 3:1e4: storey must be an integer in [0, 2]"),
    ([*BASE, "--damper", "1:-5"], "--damper 1:-5: slip_force must be"),
    ([*BASE, "--damper", "1:5:1"], "--damper 1:5:1: static_slip_force must be"),
    ([*BASE, "--damper", "1"], "--damper 1: give STOREY:SLIP"),
    ([*BASE, "--damper", "a:1"], "is not an integer"),
    ([*BASE, "--damper", "1:2", "--damper", "1:3"], "storey 1 already has a damper"),
    ([*BASE, "--dt", "0.01"], "--dt sets the step"),
    ([*BASE, "--out", "h.txt"], "must end in .nc"),
    ([*BASE, "--max-post-time", "-1"], "max_post_time must be"),
    (["--storeys", "3", "--mass", "2e5", "--stiffness", "4e8"], "--mu"),  # argparse
    ([*BASE, "--storeys", "x"], "--storeys"),  # argparse
]


@pytest.mark.parametrize("args,words", BAD, ids=[w for _, w in BAD])
def test_bad_input_is_one_line_with_exit_2(record_csv, args, words):
    r = main_run("building", str(record_csv), *args)
    assert_one_line_error(r, 2, words)


def test_unknown_record_and_missing_folder(record_csv, tmp_path):
    assert_one_line_error(main_run("building", "no_such_record", *BASE), 2, "no_such_record")
    r = main_run("building", str(record_csv), *BASE, "--out", str(tmp_path / "no" / "h.nc"))
    assert_one_line_error(r, 1, "no such folder")


def test_a_run_that_cannot_rest_in_time_is_one_line_with_exit_1(record_csv, tmp_path):
    out = tmp_path / "h.nc"
    r = main_run("building", str(record_csv), *BASE, "--max-post-time", "1e-6",
                 "--out", str(out))
    assert_one_line_error(r, 1, "before every contact came to rest",
                          "no rest within max_post_time = 1e-06 s")
    assert not out.exists()
