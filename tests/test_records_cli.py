"""``stickslip isolator``: results as the API gives them, bad input in one line (exit 2)."""

import json

import numpy as np
import pytest

from stickslip import isolator_response, read_record
from stickslip.cli import main


def _fixture(tmp_path):
    rng = np.random.default_rng(1)
    vals = np.convolve(rng.standard_normal(400), np.ones(9) / 9, mode="same") * 0.3
    lines = ["PEER NGA STRONG MOTION DATABASE RECORD", "Fixture, 1/1/2000, here, 000",
             "ACCELERATION TIME SERIES IN UNITS OF G", f"NPTS=   {vals.size}, DT=   .0100 SEC,"]
    lines += ["".join(f"{v:15.7E}" for v in vals[i:i + 5]) for i in range(0, vals.size, 5)]
    p = tmp_path / "fixture.AT2"
    p.write_text("\n".join(lines) + "\n")
    return p


def test_isolator_json_matches_the_api(tmp_path, capsys):
    p = _fixture(tmp_path)
    rc = main(["isolator", str(p), "--period", "1.5", "--mu", "0.05", "--mu-static", "0.07",
               "--zeta", "0.05", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    ds = isolator_response(read_record(p), 1.5, 0.05, 0.07, 0.05)
    for name, value in out["results"].items():
        assert value == ds[name].item(), name
        assert out["units"][name] == ds[name].attrs["units"]
    assert out["parameters"]["mu_static"] == 0.07 and out["parameters"]["npts"] == 400
    assert out["results"]["n_stick_starts"] > 0


def test_isolator_text_output_and_belt(tmp_path, capsys):
    p = _fixture(tmp_path)
    assert main(["isolator", str(p), "--period", "2", "--mu", "0.04",
                 "--configuration", "belt"]) == 0
    text = capsys.readouterr().out
    ds = isolator_response(read_record(p), 2.0, 0.04, configuration="belt")
    line = next(ln for ln in text.splitlines() if ln.startswith("peak_displacement"))
    assert float(line.split()[1]) == pytest.approx(float(ds.peak_displacement), rel=1e-8)
    assert "belt" in text.splitlines()[0]


@pytest.mark.parametrize("args, match", [
    (["--period", "2", "--mu", "0.05"], "no such file"),
    (["--period", "-2", "--mu", "0.05"], "period must be a finite number > 0"),
    (["--period", "2", "--mu", "0.05", "--mu-static", "0.01"], "mu_static must be"),
    (["--period", "2", "--mu", "0.05", "--units", "m/s2"], "contradicts the header"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, args, match):
    p = _fixture(tmp_path)
    target = str(tmp_path / "missing.AT2") if match == "no such file" else str(p)
    rc = main(["isolator", target, *args])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("stickslip: error: ") and match in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_registering_the_command_loads_no_numpy():
    import subprocess
    import sys

    code = ("import sys, stickslip.cli; stickslip.cli.build_parser(); "
            "assert 'numpy' not in sys.modules and 'numba' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)
