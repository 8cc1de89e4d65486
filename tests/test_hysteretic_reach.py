"""The yielding spring wherever the model is reached: attractor counts, boundary curves,
the period-doubling switch's refusal and the threads of its batch classification.

Independent truths: today's linear answers (``alpha = 1``, ``u_y = inf``), the
attractors' own labels on the same starts, the closed form (16) of the symmetric
sliding cycle, a play operator stepped on a fine grid for the stuck block (the
spring yields as B drags it), and the yield-start boundary of the yielding 1-cycle,
``u_y = eta (1 + 1/|cos(pi/(2 Omega))|)`` (there the orbit is the linear spring's
symmetric cycle with ``z = x``, whose peak that is, for every ``alpha``).
"""

import math

import numpy as np
import pytest
import xarray as xr

from stickslip import attractors, classify_batch, count_attractors
from stickslip.analysis import hysteretic_basins as hb
from stickslip.analysis.basins import attractor_count_map, symmetric_cycle_state
from stickslip.analysis.hysteretic_classification import settle_each
from stickslip.analysis.responses import RESPONSE_CODES
from stickslip.continuation import continue_boundary, continue_doubled, continue_orbit
from stickslip.model.params import ParameterError

ICS = ([-4.0, 0.0, 4.0], [-4.0, 0.0, 4.0])
A, ETA, ALPHA, U_Y = 1.5, 1 / 3, 0.1, 1.0
COUNTS = ("n_attractors", "n_unsettled_starts", "has_stick", "has_sliding_cycle")


def _yield_start_u_y(Omega, eta=ETA):
    """The yield-start boundary of the yielding 1-cycle (docs/continuation.md)."""
    return eta * (1.0 + 1.0 / np.abs(np.cos(np.pi / (2.0 * np.asarray(Omega)))))


@pytest.fixture(scope="module")
def linear_counts():
    return count_attractors(A, [0.8, 0.6], ETA, ics=ICS)


@pytest.fixture(scope="module")
def yielding_counts():
    return count_attractors(A, [0.8, 0.6], ETA, ics=ICS, alpha=ALPHA, u_y=U_Y)


@pytest.fixture(scope="module")
def yielding_attractors():
    return {om: attractors(A, om, ETA, ics=ICS, alpha=ALPHA, u_y=U_Y) for om in (0.8, 0.6)}


# -- count_attractors and attractor_count_map ------------------------------------------

@pytest.mark.parametrize("spring", [{"alpha": 1.0, "u_y": 1.0}, {"alpha": 0.1, "u_y": math.inf},
                                    {"alpha": 1.0}])
def test_a_linear_spring_counts_as_today(linear_counts, spring):
    ds = count_attractors(A, [0.8, 0.6], ETA, ics=ICS, **spring)
    for k in COUNTS:
        np.testing.assert_array_equal(ds[k].values, linear_counts[k].values)
    assert linear_counts["n_attractors"].values.tolist() == [2, 1]  # stick + cycle; cycle


def test_the_extended_models_keywords_count_as_attractors_groups():
    ds = count_attractors(A, 0.8, ETA, ics=ICS, zeta=0.05)
    at = attractors(A, 0.8, ETA, ics=ICS, zeta=0.05)
    assert int(ds["n_attractors"][0]) == at.sizes["attractor"]
    assert ds.attrs["zeta"] == 0.05


def test_the_map_of_a_linear_spring_is_todays_map():
    kw = dict(ics=([0.0, 2.0], [0.0]), n_transient=100, n_record=32)
    today = attractor_count_map((1.5, 1.5), (0.6, 0.8), 1, 2, [ETA], **kw)
    ds = attractor_count_map((1.5, 1.5), (0.6, 0.8), 1, 2, [ETA], alpha=1.0, u_y=1.0, **kw)
    for k in (*COUNTS, "overlap"):
        np.testing.assert_array_equal(ds[k].values, today[k].values)


def test_the_map_takes_the_spring_as_one_value(yielding_counts):
    kw = dict(ics=ICS, alpha=ALPHA, u_y=U_Y)
    ds = attractor_count_map((A, A), (0.6, 0.8), 1, 2, [ETA], **kw)
    assert ds["n_attractors"].values[0, 0].tolist() == yielding_counts[
        "n_attractors"].values[::-1].tolist()
    assert ds.attrs["alpha"] == ALPHA and ds.attrs["u_y"] == U_Y
    with pytest.raises(ParameterError, match="u_y must be one value"):
        attractor_count_map((A, A), (0.6, 0.8), 1, 2, [ETA], ics=ICS, alpha=ALPHA,
                            u_y=[1.0, 2.0])


def test_yielding_counts_are_the_attractors_own_labels(yielding_counts, yielding_attractors):
    for k, om in enumerate((0.8, 0.6)):
        at = yielding_attractors[om]
        labels = at["attractor_response"].values
        assert int(yielding_counts["n_attractors"][k]) == at.sizes["attractor"]
        assert int(yielding_counts["n_unsettled_starts"][k]) == int((at["basin"] < 0).sum())
        assert bool(yielding_counts["has_stick"][k]) == bool(np.any(
            labels == RESPONSE_CODES["stick"]))
        assert bool(yielding_counts["has_sliding_cycle"][k]) == bool(np.any(
            labels == RESPONSE_CODES["slide"]))
    assert yielding_counts["u_y"].values.tolist() == [U_Y, U_Y]
    assert yielding_counts["alpha"].values.tolist() == [ALPHA, ALPHA]


def test_sticking_and_the_elastic_family_coexist(yielding_attractors):
    """At Omega = 0.6 the linear starts all reach the sliding cycle; with the yielding
    spring the block also sticks for ever (the spring yields each way as B drags it),
    beside the family of elastic cycles: the linear cycle shifted by (1 - alpha) w."""
    at = yielding_attractors[0.6]
    labels = at["attractor_response"].values
    assert sorted(labels.tolist()) == [RESPONSE_CODES["stick"], RESPONSE_CODES["slide"]]
    k = int(np.flatnonzero(labels == RESPONSE_CODES["slide"])[0])
    assert int(at["attractor_elastic_family"][k]) == 1
    x, v, z = (float(at[f"attractor_{c}"][k]) for c in "xvz")
    x_c, v_c = symmetric_cycle_state(A, 0.6, ETA)  # the closed form (16)
    assert abs(x + (1.0 - ALPHA) * (z - x) - x_c) <= 1e-9
    assert abs(v - v_c) <= 1e-9
    # the stuck block: x = lam + a sin(Omega t), z its play operator on a fine grid
    j = int(np.flatnonzero(labels == RESPONSE_CODES["stick"])[0])
    lam, z0 = float(at["attractor_x"][j]), float(at["attractor_z"][j])
    assert float(at["attractor_v"][j]) == pytest.approx(A * 0.6, abs=1e-12)
    n = 100_000
    t = np.linspace(0.0, 4 * math.pi / 0.6, 2 * n + 1)
    X = lam + A * np.sin(0.6 * t)
    Z = np.empty_like(X)
    Z[0] = z0
    for i in range(1, X.size):
        Z[i] = min(U_Y, max(-U_Y, Z[i - 1] + X[i] - X[i - 1]))
    f_req = -A * 0.36 * np.sin(0.6 * t) + ALPHA * X + (1.0 - ALPHA) * Z
    assert np.abs(f_req).max() < 1.0  # it holds
    assert abs(Z[n] - z0) < 1e-9 and abs(Z[2 * n] - z0) < 1e-9  # a periodic plastic cycle


def test_one_attractor_where_the_linear_spring_has_two(linear_counts, yielding_counts):
    """At Omega = 0.8 the linear cycle's spring excursion exceeds 2 u_y: no member of the
    elastic family (the linear cycle shifted, |z| <= u_y throughout) exists, and no
    yielding cycle is reached; sticking alone remains.  At 0.6 it fits."""
    from stickslip import simulate

    assert linear_counts["n_attractors"].values.tolist() == [2, 1]
    assert yielding_counts["n_attractors"].values.tolist() == [1, 2]
    assert yielding_counts["has_stick"].values.tolist() == [1, 1]
    assert yielding_counts["has_sliding_cycle"].values.tolist() == [0, 1]
    for om, fits in ((0.8, False), (0.6, True)):
        x0, v0 = symmetric_cycle_state(A, om, ETA)
        T = 2 * math.pi / om
        x = simulate(A, om, ETA, T, x0=x0, v0=v0, outputs=("dense",),
                     sample_times=np.linspace(0.0, T, 4001)).dense["x"].values
        assert (x.max() - x.min() < 2 * U_Y) == fits


def test_counts_do_not_depend_on_threads(yielding_counts):
    ds = count_attractors(A, [0.8, 0.6], ETA, ics=ICS, alpha=ALPHA, u_y=U_Y, threads=2)
    xr.testing.assert_identical(ds, count_attractors(A, [0.8, 0.6], ETA, ics=ICS, alpha=ALPHA,
                                                     u_y=U_Y, threads=1))
    xr.testing.assert_identical(ds, yielding_counts)


def test_explicit_starts_with_z0_and_a_mixed_batch(yielding_counts, linear_counts):
    starts = np.array([[x, v, 0.0] for v in ICS[1] for x in ICS[0]])
    # one point linear (u_y = inf), one yielding: each as it is counted alone
    ds = count_attractors(A, 0.8, ETA, starts=starts, alpha=ALPHA, u_y=[math.inf, U_Y])
    assert ds["n_attractors"].values.tolist() == [int(linear_counts["n_attractors"][0]),
                                                  int(yielding_counts["n_attractors"][0])]


@pytest.mark.parametrize("kw, name", [
    ({"alpha": 1.5, "u_y": 1.0}, "alpha"),
    ({"alpha": 0.1, "u_y": -1.0}, "u_y"),
    ({"alpha": 0.1, "u_y": 1.0, "z0": 2.0}, "z0"),
    ({"alpha": 0.1, "u_y": 1.0, "zeta": [0.1, 0.2]}, "zeta"),
    ({"alpha": 0.1, "u_y": 1.0, "threads": 1.5}, "threads"),
    ({"alpha": 0.1, "u_y": 1.0, "n_record": 4}, "n_record"),
    ({"alpha": 0.1, "u_y": 1.0, "bogus": 1}, "bogus"),
    ({"alpha": [1.0, 0.1], "u_y": 1.0, "starts": [[0.0, 0.0, 0.5]]}, "z0"),
    ({"alpha": [1.0, 0.1], "u_y": 0.4, "starts": [[0.0, 0.0, 0.5]]}, "z0"),
])
def test_bad_input_is_refused_before_any_run(monkeypatch, kw, name):
    import stickslip.analysis.basins as basins

    def boom(*args, **kwargs):
        raise AssertionError("ran before the input was checked")

    monkeypatch.setattr(hb, "settle_hysteretic", boom)
    monkeypatch.setattr(basins, "_settle_starts", boom)
    kw = dict(kw)
    ics = None if "starts" in kw else ICS
    with pytest.raises(ParameterError) as err:
        count_attractors(A, [0.8, 0.6], ETA, ics=ics, **kw)
    msg = str(err.value)
    assert name in msg and "\n" not in msg


# -- continue_boundary and continue_doubled ---------------------------------------------

@pytest.fixture(scope="module")
def yield_start_curve():
    return continue_boundary(10.0, 0.9, ETA, parameter="u_y", toward=2.5, parameter2="Omega",
                             stop=0.905, alpha=ALPHA, u_y=2.0, step=0.05, step2=5e-4,
                             max_step2=2e-3, progress=False)


def test_the_yield_start_curve_in_u_y_and_Omega_is_the_closed_form(yield_start_curve):
    c = yield_start_curve
    assert c.attrs["end_reason"] == "stop reached" and c.sizes["point"] >= 5
    assert float(c["Omega"][0]) == 0.9 and float(c["Omega"][-1]) == 0.905
    assert set(c["boundary"].values) == {"yield_start"}
    np.testing.assert_allclose(c["u_y"].values, _yield_start_u_y(c["Omega"].values),
                               rtol=0, atol=1e-9)
    assert np.all(c["residual"].values <= 1e-10)
    # there the orbit is the linear cycle with z = x
    np.testing.assert_allclose(c["z"].values, c["x"].values, rtol=0, atol=1e-8)
    assert np.all(np.abs(c["margin"].values) <= 1e-10)


def test_the_yield_start_curve_does_not_move_with_alpha():
    c = continue_boundary(10.0, 0.9, ETA, parameter="u_y", toward=2.5, parameter2="alpha",
                          stop=0.3, alpha=ALPHA, u_y=2.0, step=0.05, step2=0.05, max_step2=0.1,
                          progress=False)
    assert c.attrs["end_reason"] == "stop reached"
    assert float(c["alpha"][-1]) == 0.3 and c.sizes["point"] >= 3
    np.testing.assert_allclose(c["u_y"].values, _yield_start_u_y(0.9), rtol=0, atol=1e-9)
    assert np.all(c["residual"].values <= 1e-10)


def test_a_hysteretic_system_gives_the_same_curve():
    from stickslip import System

    kw = dict(parameter="u_y", toward=2.5, parameter2="alpha", stop=0.2, step=0.05,
              step2=0.05, max_step2=0.1, progress=False)
    by_system = continue_boundary(System(10.0, 0.9, ETA, alpha=ALPHA, u_y=2.0), **kw)
    by_keywords = continue_boundary(10.0, 0.9, ETA, alpha=ALPHA, u_y=2.0, **kw)
    for k in ("u_y", "x", "v", "z"):
        np.testing.assert_array_equal(by_system[k].values, by_keywords[k].values)


@pytest.mark.parametrize("kw, start", [
    ({"parameter2": "Omega_A"}, "parameter2"),
    ({"parameter2": "u_y"}, "parameter2 must differ"),
    ({"toward": -1.0}, "toward"),
    ({"toward": 2.0}, "toward must differ"),
    ({"stop": 1.5, "parameter2": "alpha"}, "stop (the end value of alpha)"),
    ({"a_A": 0.5}, "unknown model keyword"),
    ({"kind": "cusp"}, "kind"),
])
def test_boundary_bad_input_is_one_line(kw, start):
    args = dict(parameter="u_y", toward=2.5, parameter2="Omega", stop=0.905, alpha=ALPHA,
                u_y=2.0, progress=False)
    args.update(kw)
    with pytest.raises(ParameterError) as err:
        continue_boundary(10.0, 0.9, ETA, **args)
    assert start in str(err.value) and "\n" not in str(err.value)


def test_a_linear_model_asked_for_a_spring_parameter_names_it():
    with pytest.raises(ParameterError, match="alpha .* is required"):
        continue_boundary(10.0, 0.6, ETA, parameter="a", toward=0.1, parameter2="alpha",
                          stop=0.5)


def test_continue_doubled_refuses_a_yielding_branch():
    br = continue_orbit(10.0, 0.9, ETA, parameter="u_y", stop=1.05, alpha=ALPHA, u_y=1.0,
                        max_step=0.1)
    with pytest.raises(ParameterError) as err:
        continue_doubled(br, stop=1.2)
    msg = str(err.value)
    assert msg.startswith("branch:") and "alpha" in msg and "u_y" in msg and "\n" not in msg


# -- threads ----------------------------------------------------------------------------

def test_classify_batch_of_a_yielding_spring_does_not_depend_on_threads():
    Om = np.linspace(0.08, 1.2, 12)
    one = classify_batch(10.0, Om, ETA, alpha=ALPHA, u_y=U_Y, threads=1)
    two = classify_batch(10.0, Om, ETA, alpha=ALPHA, u_y=U_Y, threads=2)
    xr.testing.assert_identical(one, two)
    assert np.all(one["converged"].values)


def test_attractors_do_not_depend_on_threads(yielding_attractors):
    ds = attractors(A, 0.6, ETA, ics=ICS, alpha=ALPHA, u_y=U_Y, threads=2)
    xr.testing.assert_identical(ds, yielding_attractors[0.6])


def test_settle_each_keeps_the_order_and_raises_the_first_failure():
    assert settle_each(lambda i: i * i, range(7), threads=2) == [i * i for i in range(7)]

    def fail(i):
        if i >= 3:
            raise ParameterError(f"item {i}")
        return i

    with pytest.raises(ParameterError, match="item 3"):
        settle_each(fail, range(6), threads=2)


@pytest.mark.parametrize("threads", [0.5, "two", True])
def test_classify_batch_refuses_threads_that_are_no_count(threads):
    with pytest.raises(ParameterError, match="threads must be a whole number"):
        classify_batch(10.0, [0.5, 0.6], ETA, alpha=ALPHA, u_y=U_Y, threads=threads)


# -- the command line -------------------------------------------------------------------

def test_cli_boundary_of_a_yielding_spring_is_the_api_curve(tmp_path, yield_start_curve):
    from stickslip.cli import main

    out = tmp_path / "curve.nc"
    code = main(["continue", "--a", "10", "--Omega", "0.9", "--eta", repr(ETA), "--alpha",
                 "0.1", "--u-y", "2", "--parameter", "u_y", "--stop", "2.5", "--step", "0.05",
                 "--boundary-in", "Omega", "--boundary-stop", "0.9005", "--out", str(out)])
    assert code == 0
    with xr.open_dataset(out) as ds:
        np.testing.assert_allclose(ds["u_y"].values, _yield_start_u_y(ds["Omega"].values),
                                   rtol=0, atol=1e-9)
        assert float(ds["u_y"][0]) == float(yield_start_curve["u_y"][0])


def test_cli_spring_parameter_as_curve_parameter_of_a_linear_spring(tmp_path, capsys):
    """--boundary-in u_y without a yielding spring: its alpha (1) is refused by name."""
    from stickslip.cli import main

    code = main(["continue", "--a", "10", "--Omega", "0.6", "--eta", repr(ETA), "--parameter",
                 "a", "--stop", "0.1", "--boundary-in", "u_y", "--boundary-stop", "2",
                 "--out", str(tmp_path / "c.nc")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and err.startswith("stickslip: error: alpha") and "[0, 1)" in err
    assert len(err.splitlines()) == 1
