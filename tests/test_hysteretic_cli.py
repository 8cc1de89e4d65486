"""``--alpha --u-y --z0``: the yielding spring from the command line (simulate, classify,
continue)."""

import csv

import numpy as np
import pytest
import xarray as xr

from stickslip import simulate
from test_cli import SIM, assert_one_line_error, main_run

SPRING = ("--alpha", "0.1", "--u-y", "1.0")


def test_events_csv_carries_the_plastic_part_and_the_yield_kinds(tmp_path):
    out = tmp_path / "ev.csv"
    r = main_run(*SIM, *SPRING, "--events", str(out))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0]) == ["t", "x", "v", "z", "kind"]
    ref = simulate(10.0, 0.6, 1 / 3, 100.0, alpha=0.1, u_y=1.0).events
    assert [row["kind"] for row in rows] == list(ref["kind"])
    assert {"yield_start", "yield_end"} <= {row["kind"] for row in rows}
    assert np.array_equal([float(row["z"]) for row in rows], ref["z"])


def test_linear_spring_keeps_the_four_columns(tmp_path):
    out = tmp_path / "ev.csv"
    assert main_run(*SIM, "--events", str(out)).returncode == 0
    assert out.read_text().splitlines()[0] == "t,x,v,kind"


def test_dense_history_has_z_and_r_and_says_how_it_was_made(tmp_path):
    out = tmp_path / "d.nc"
    r = main_run(*SIM, *SPRING, "--events", str(tmp_path / "e.csv"), "--dense", "0.5",
                 "--out", str(out))
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(out) as ds:
        assert {"z", "r", "f", "sticking"} <= set(ds.data_vars)
        assert ds.z.attrs["units"] == "1" and "plastic" in ds.z.attrs["long_name"]
        assert "--alpha 0.1" in ds.attrs["history"] and "--u-y 1.0" in ds.attrs["history"]
        np.testing.assert_allclose(ds.r, 0.1 * ds.x + 0.9 * ds.z, atol=1e-12)
        assert float(abs(ds.z).max()) <= 1.0


@pytest.mark.parametrize("opts, word", [
    (("--alpha", "1.5", "--u-y", "1"), "alpha"),
    (("--alpha", "0.5", "--u-y", "-1"), "u_y"),
    (("--alpha", "0.5", "--u-y", "1", "--z0", "2"), "z0"),
    (("--z0", "0.3"), "z0"),
])
def test_bad_spring_options_are_one_line_errors(tmp_path, opts, word):
    out = tmp_path / "ev.csv"
    r = main_run(*SIM, *opts, "--events", str(out))
    assert_one_line_error(r, 2, word)
    assert not out.exists()


def test_classify_settles_the_yielding_spring_as_the_api(capsys):
    """classify --alpha --u-y --json: the API's classification on the section of (x, v, z)."""
    import json

    from stickslip import cli, classify

    point = ("--a", "10", "--Omega", "0.9", "--eta", repr(1 / 3))
    assert cli.main(["classify", *point, *SPRING, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = classify(10.0, 0.9, 1 / 3, alpha=0.1, u_y=1.0)
    assert (out["alpha"], out["u_y"], out["z0"]) == (0.1, 1.0, 0.0)
    assert (out["response"], out["period"]) == (ref.response, ref.period)
    assert out["lyapunov"] == ref.lyapunov
    assert out["max_multiplier"] == max(abs(m) for m in ref.multipliers)


def test_classify_bad_spring_option_is_one_line():
    r = main_run("classify", "--a", "10", "--Omega", "0.6", "--eta", "0.3", "--alpha", "0.1",
                 "--u-y", "0")
    assert_one_line_error(r, 2, "u_y")


def test_continue_in_u_y_writes_the_api_branch(tmp_path):
    from stickslip import continue_orbit

    out = tmp_path / "branch.nc"
    r = main_run("continue", "--a", "10", "--Omega", "0.9", "--eta", repr(1 / 3), *SPRING,
                 "--parameter", "u_y", "--stop", "1.1", "--out", str(out))
    assert r.returncode == 0, r.stderr
    ref = continue_orbit(10.0, 0.9, 1 / 3, parameter="u_y", stop=1.1, alpha=0.1, u_y=1.0,
                         z0=0.0)
    with xr.open_dataset(out) as ds:
        assert float(ds.u_y[0]) == 1.0 and float(ds.u_y[-1]) == pytest.approx(1.1)
        for name in ("u_y", "x", "v", "z"):
            np.testing.assert_array_equal(ds[name].values, ref[name].values)


def test_continue_refuses_a_moving_support_with_a_yielding_spring(tmp_path):
    out = tmp_path / "branch.nc"
    r = main_run("continue", "--a", "10", "--Omega", "0.9", "--eta", "0.3", *SPRING,
                 "--a-A", "1", "--parameter", "u_y", "--stop", "1.1", "--out", str(out))
    assert_one_line_error(r, 2, "a_A")
    assert not out.exists()
