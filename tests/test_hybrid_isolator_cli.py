"""``stickslip isolator RECORD ... --spring bilinear --alpha A --u-y UY``: the hybrid
isolator from the command line -- its results as the API gives them, its time history
and figure, and its options refused in one line (exit 2) before any work."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from reference_records import synthetic_record
from stickslip import isolator_response, read_record
from stickslip.cli import main

PERIOD, MU, ALPHA, U_Y = 2.0, 0.05, 0.1, 0.01
SPRING = ("--spring", "bilinear", "--alpha", str(ALPHA), "--u-y", str(U_Y))


@pytest.fixture(scope="module")
def rec_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "quake.csv"
    synthetic_record(n=900, dt=0.01, pga=3.0).to_csv(path)
    return path


def _api(path, **kw):
    return isolator_response(read_record(path), PERIOD, MU, spring="bilinear", alpha=ALPHA,
                             u_y=U_Y, **kw)


def test_json_is_the_apis_hybrid_isolator(rec_path, capsys):
    rc = main(["isolator", str(rec_path), "--period", str(PERIOD), "--mu", str(MU), *SPRING,
               "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    ds = _api(rec_path)
    for name in ("hysteretic_energy", "peak_spring_force", "residual_plastic_displacement",
                 "n_yield_starts", "peak_displacement", "friction_energy", "input_energy"):
        assert out["results"][name] == ds[name].item(), name
        assert out["units"][name] == ds[name].attrs["units"]
    assert set(out["results"]) == set(out["units"])
    p = out["parameters"]
    assert (p["spring"], p["alpha"], p["u_y"]) == ("bilinear", ALPHA, U_Y)
    r = out["results"]
    assert r["n_yield_starts"] >= 2 and r["hysteretic_energy"] > 0
    # the energy balance the hybrid isolator reports: input = friction + damping +
    # hysteretic + stored
    parts = sum(r[k] for k in ("friction_energy", "damping_energy", "hysteretic_energy",
                               "final_energy"))
    assert parts == pytest.approx(r["input_energy"], rel=1e-9)
    # the bearing yields: its peak force is above the elastic limit (1 - alpha) k u_y and
    # below the bilinear envelope at the peak displacement
    k = (2 * math.pi / PERIOD) ** 2
    assert (1 - ALPHA) * k * U_Y < r["peak_spring_force"] <= \
        ALPHA * k * r["peak_displacement"] + (1 - ALPHA) * k * U_Y + 1e-12


def test_text_summary_names_the_bearing_and_its_results(rec_path, capsys):
    assert main(["isolator", str(rec_path), "--period", str(PERIOD), "--mu", str(MU),
                 *SPRING]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "bilinear bearing alpha = 0.1, u_y = 0.01 m" in lines[0]
    rows = {ln.split()[0]: ln.split() for ln in lines[1:]}
    ds = _api(rec_path)
    assert float(rows["hysteretic_energy"][1]) == pytest.approx(float(ds.hysteretic_energy),
                                                                rel=1e-8)
    assert rows["hysteretic_energy"][2] == "J"
    assert int(rows["n_yield_starts"][1]) == int(ds.n_yield_starts)


def test_linear_summary_has_no_bearing_rows(rec_path, capsys):
    assert main(["isolator", str(rec_path), "--period", str(PERIOD), "--mu", str(MU)]) == 0
    text = capsys.readouterr().out
    assert "hysteretic_energy" not in text and "bilinear" not in text


def test_out_and_plot_write_the_bearings_history(rec_path, tmp_path, capsys):
    out, fig = tmp_path / "ts.nc", tmp_path / "fig.png"
    assert main(["isolator", str(rec_path), "--period", str(PERIOD), "--mu", str(MU), *SPRING,
                 "--dt", "0.02", "--out", str(out), "--plot", str(fig)]) == 0
    assert fig.stat().st_size > 10_000
    with xr.open_dataset(out) as ds:
        assert {"plastic_part", "spring_force", "displacement"} <= set(ds.data_vars)
        assert ds.attrs["spring"] == "bilinear" and ds.attrs["alpha"] == ALPHA
        assert ds.time.values[1] == pytest.approx(0.02)
        k = (2 * math.pi / PERIOD) ** 2  # r = k (alpha u + (1 - alpha) z), per unit mass
        np.testing.assert_allclose(ds.spring_force, k * (ALPHA * ds.displacement
                                                         + (1 - ALPHA) * ds.plastic_part),
                                   rtol=0, atol=1e-12 * k)
        assert float(abs(ds.plastic_part).max()) <= U_Y * (1 + 1e-12)


@pytest.mark.parametrize("opts, words", [
    (("--alpha", "0.1"), ("--alpha", "--spring bilinear")),
    (("--u-y", "0.01"), ("--u-y", "--spring bilinear")),
    (("--alpha", "0.1", "--u-y", "0.01"), ("--alpha and --u-y",)),
    (("--spring", "linear", "--u-y", "0.01"), ("--u-y",)),
    (("--spring", "bilinear"), ("needs --alpha and --u-y",)),
    (("--spring", "bilinear", "--alpha", "0.1"), ("needs --u-y",)),
    (("--spring", "bilinear", "--u-y", "0.01"), ("needs --alpha",)),
    (("--spring", "bilinear", "--alpha", "1.5", "--u-y", "0.01"), ("alpha", "[0, 1]")),
    (("--spring", "bilinear", "--alpha", "-0.1", "--u-y", "0.01"), ("alpha", "[0, 1]")),
    (("--spring", "bilinear", "--alpha", "nan", "--u-y", "0.01"), ("alpha", "[0, 1]")),
    (("--spring", "bilinear", "--alpha", "0.1", "--u-y", "0"), ("u_y", "> 0")),
    (("--spring", "bilinear", "--alpha", "0.1", "--u-y", "-0.01"), ("u_y", "> 0")),
    (("--spring", "bilinear", "--alpha", "0.1", "--u-y", "inf"), ("u_y", "finite")),
    (("--spring", "bilinear", "--alpha", "0.1", "--u-y", "nan"), ("u_y", "> 0")),
    (("--configuration", "belt", *SPRING), ("--configuration must be isolator",)),
])
def test_bad_spring_options_are_one_line_exit_2_before_any_work(tmp_path, capsys, opts,
                                                                words):
    """Checked before the record is read: a missing record is not what is reported."""
    out = tmp_path / "ts.nc"
    rc = main(["isolator", str(tmp_path / "missing.csv"), "--period", "2", "--mu", "0.05",
               *opts, "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("stickslip: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err and "no such file" not in err
    for w in words:
        assert w in err, (w, err)
    assert not out.exists()


def test_an_unknown_spring_is_refused_by_argparse(rec_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["isolator", str(rec_path), "--period", "2", "--mu", "0.05", "--spring", "lrb"])
    assert exc.value.code == 2 and "--spring" in capsys.readouterr().err
