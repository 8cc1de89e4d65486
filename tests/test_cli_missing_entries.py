"""Entries a user looks for: one record's time history and plot, isolator_spectrum at the top
level, a command line for continuation, and progress bars on long calls."""

import math

import numpy as np
import pytest
import xarray as xr

import stickslip
from stickslip import ParameterError, classify_batch, simulate
from stickslip.cli import main
from test_cli import assert_one_line_error, main_run

ETA = 1.0 / 3.0


@pytest.fixture(scope="module")
def record_csv(tmp_path_factory):
    """A decaying 1 Hz ground motion, 0.3 g peak, 10 s at 100 Hz, as a two-column CSV."""
    path = tmp_path_factory.mktemp("rec") / "rec.csv"
    t = np.arange(0.0, 10.0, 0.01)
    a = 0.3 * np.sin(2 * np.pi * t) * np.exp(-0.2 * t)
    np.savetxt(path, np.c_[t, a], delimiter=",", header="time_s,accel_g", comments="")
    return path


def test_isolator_writes_the_time_history_and_its_plot(record_csv, tmp_path, capsys):
    from stickslip import isolator_response, read_record

    ts, fig = tmp_path / "ts.nc", tmp_path / "fig.png"
    rc = main(["isolator", str(record_csv), "--units", "g", "--period", "2.5", "--mu", "0.05",
               "--out", str(ts), "--plot", str(fig)])
    assert rc == 0, capsys.readouterr().err
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and fig.stat().st_size > 10_000
    rec = read_record(record_csv, units="g")
    ref = isolator_response(rec, 2.5, 0.05, dt=rec.dt)
    with xr.open_dataset(ts) as ds:
        np.testing.assert_array_equal(ds.displacement.values, ref.displacement.values)
        assert ds.displacement.attrs["units"] == "m" and ds.time.attrs["units"] == "s"
        assert ds.ground_acceleration.attrs["units"] == "m s-2"
        # the ground motion is the record's, in m/s^2, at the record's own samples
        np.testing.assert_allclose(ds.ground_acceleration.values[:-1][::10],
                                   rec.acceleration[::10], rtol=1e-12, atol=1e-12)
        # energy balance per unit mass: input = friction + damping + final (zeta = 0)
        e_in, e_f = float(ds.input_energy), float(ds.friction_energy)
        assert abs(e_in - e_f - float(ds.final_energy)) <= 1e-9 * e_in
        assert ds.attrs["Conventions"].startswith("CF") and "history" in ds.attrs
    err = capsys.readouterr().err
    assert f"time history written to {ts}" in err and f"figure written to {fig}" in err


@pytest.mark.parametrize("extra,match,code", [
    (["--dt", "0.01"], "--dt sets the step", 2),
    (["--plot", "fig.jpg"], "must end in .png or .pdf", 2),
    (["--out", "ts.csv"], "must end in .nc", 2),
    (["--out", "no/such/folder/ts.nc"], "no such folder", 1),
])
def test_isolator_refuses_bad_history_options(record_csv, tmp_path, monkeypatch, capsys,
                                              extra, match, code):
    monkeypatch.chdir(tmp_path)
    rc = main(["isolator", str(record_csv), "--units", "g", "--period", "2.5", "--mu", "0.05",
               *extra])
    err = capsys.readouterr().err
    assert rc == code and match in err and len(err.strip().splitlines()) == 1, err
    assert not list(tmp_path.iterdir())


def test_isolator_spectrum_is_importable_from_the_top_level():
    from stickslip.records import isolator_spectrum

    assert stickslip.isolator_spectrum is isolator_spectrum
    assert "isolator_spectrum" in dir(stickslip)


def test_continue_writes_a_branch_of_true_orbits(tmp_path, capsys):
    out = tmp_path / "branch.nc"
    rc = main(["continue", "--a", "10", "--Omega", "0.6", "--eta", repr(ETA),
               "--parameter", "Omega", "--stop", "0.5", "--out", str(out)])
    assert rc == 0
    assert "stop reached" in capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        om, x, v = ds.Omega.values, ds.x.values, ds.v.values
        assert om[0] == 0.6 and om[-1] == pytest.approx(0.5, abs=1e-12) and om.size >= 3
    # every point is a period-1 orbit: one forcing period of an independent run returns
    for o, x0, v0 in zip(om, x, v):
        fs = simulate(10.0, o, ETA, 2 * math.pi / o, x0=x0, v0=v0, outputs=(),
                      as_xarray=False).final_state
        assert max(abs(fs["x"] - x0), abs(fs["v"] - v0)) < 1e-9


def test_continue_follows_a_boundary_on_condition_17(tmp_path, capsys):
    """The sliding cycle's end in a, followed in Omega: a = eta g(Omega) (paper, eq. 17)."""
    from stickslip.analysis import maps

    out = tmp_path / "curve.nc"
    rc = main(["continue", "--a", "10", "--Omega", "0.6", "--eta", repr(ETA),
               "--parameter", "a", "--stop", "0.1", "--x0", "0.7177", "--v0", "0.0206",
               "--boundary-in", "Omega", "--boundary-stop", "0.58", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["end_reason"] == "stop reached" and ds.sizes["point"] >= 2
        for a, o in zip(ds.a.values, ds.Omega.values):
            assert a == pytest.approx(ETA * maps.g(o), rel=1e-8)


@pytest.mark.parametrize("extra,match", [
    (["--boundary-in", "Omega"], "--boundary-in PARAMETER2 and --boundary-stop"),
    (["--x0", "0.7"], "--x0 and --v0 go together"),
    (["--Omega-A", "0.85"], "--a-A"),
    (["--step", "-1"], "step must be a finite number > 0, got -1.0"),
])
def test_continue_refuses_bad_input_in_one_line(tmp_path, extra, match):
    r = main_run("continue", "--a", "10", "--Omega", "0.6", "--eta", "0.3", "--parameter",
                 "Omega", "--stop", "0.5", "--out", str(tmp_path / "b.nc"), *extra)
    assert_one_line_error(r, 2, match)
    assert not (tmp_path / "b.nc").exists()


# ---------------------------------------------------------------------------
# progress
# ---------------------------------------------------------------------------

def test_classify_batch_progress_shown_when_asked_and_silent_otherwise(capsys):
    args = ([10.0, 10.0, 1.5], [0.6, 0.09, 0.8], ETA)
    kw = dict(n_transient=20, n_record=16, max_periods=200)
    quiet = classify_batch(*args, **kw)
    assert capsys.readouterr().err == ""  # under pytest stderr is no terminal
    shown = classify_batch(*args, progress=True, **kw)
    err = capsys.readouterr().err
    assert "classify_batch" in err and "3/3" in err, err
    xr.testing.assert_identical(quiet, shown)
    with pytest.raises(ParameterError, match="progress"):
        classify_batch(*args, progress="yes", **kw)


def test_isolator_spectrum_progress_gives_the_same_spectrum(record_csv, capsys):
    from stickslip import isolator_spectrum, read_record

    rec = read_record(record_csv, units="g")
    period, mu = np.linspace(1.0, 4.0, 12), np.linspace(0.02, 0.1, 9)
    quiet = isolator_spectrum([rec], period, mu, threads=1)
    assert capsys.readouterr().err == ""
    shown = isolator_spectrum([rec], period, mu, threads=1, progress=True)
    err = capsys.readouterr().err
    assert "isolator_spectrum" in err and "108/108" in err, err
    xr.testing.assert_identical(quiet, shown)


def test_continue_boundary_progress_reaches_the_stop(capsys):
    from stickslip.continuation import continue_boundary

    ds = continue_boundary(10.0, 0.6, ETA, parameter="a", toward=0.1, parameter2="Omega",
                           stop=0.59, x0=0.7177, v0=0.0206, progress=True)
    err = capsys.readouterr().err
    assert ds.attrs["end_reason"] == "stop reached"
    assert "continue_boundary in Omega" in err and "100/100" in err, err


def test_the_workflow_progress_line_is_tqdm():
    """The hand-written progress line is gone; a chunk's bar is a tqdm bar on a terminal."""
    from stickslip.model.progress import progress_bar
    from stickslip.workflow import pipeline

    assert not hasattr(pipeline, "_progress")
    import io

    import tqdm

    bar = progress_bar(4, "sweep", True)
    assert isinstance(bar, tqdm.tqdm)
    bar.close()
    buf = io.StringIO()
    meter = tqdm.tqdm(total=4, file=buf)
    report = pipeline._bar_reporter(meter)
    report("s", 3, 4, 0.0)
    report("s", 4, 4, 0.0)
    meter.close()
    assert meter.n == 4 and "4/4" in buf.getvalue()
