"""``stickslip.Building`` and ``stickslip.building_response``: the user API of the building.

* The building's matrices (SI) against the slow reference's own construction
  (``tests/reference_building.py``'s ``_Building``, written independently), the
  fixed-base periods against closed forms (one storey; two equal storeys, the golden
  ratio), and the dimensionless form against its definition (the fixed-base
  fundamental frequency becomes 1, the base's kinetic force mu, the base spring
  ``(omega_b / omega_1)^2``);
* every bad input refused once, at construction, on one line naming the item;
* the response against the slow reference ``sliding_building_reference`` (peaks,
  residual, stick starts, energies), the energy balance, and the dataset's CF
  metadata (units and long names on every variable).
"""

import math

import numpy as np
import pytest
from reference_building import _Building

import stickslip
from stickslip import Building, ParameterError
from stickslip.model.building import G
from stickslip.records.io import G_STANDARD

MASSES = [2.0e5, 2.0e5, 1.5e5]
STIFF = [4.0e8, 3.5e8, 3.0e8]


def test_exported_from_the_package():
    from stickslip.records.building_response import building_response

    assert stickslip.Building is Building
    assert stickslip.building_response is building_response


def test_gravity_is_the_records_standard_gravity():
    assert G == G_STANDARD


# ------------------------------------------------------------------ the matrices (SI)
@pytest.mark.parametrize("kw", [
    {},
    {"base_period": 2.5, "base_zeta": 0.1},
    {"damping": [0.02, 0.05, 0.1], "base_mass": 3.0e5, "mu": 0.08, "mu_static": 0.1,
     "dampers": [(0, 4.0e4, 5.0e4), (2, 1.0e4, 1.0e4)]},
])
def test_matrices_agree_with_the_reference_construction(kw):
    kw = {"damping": 0.02, "mu": 0.06, **kw}
    b = Building(MASSES, STIFF, **kw)
    args = dict(kw)
    ref = _Building(MASSES, STIFF, args.pop("damping"), args.pop("base_mass", None),
                    args.pop("base_period", None), args.pop("mu"), args.pop("mu_static", None),
                    args.pop("base_zeta", 0.0), args.pop("dampers", ()))
    si = b.matrices
    assert b.total_mass == pytest.approx(ref.M_tot, rel=1e-15)
    np.testing.assert_allclose(si.mass, ref.mass, rtol=1e-15)
    np.testing.assert_allclose(si.K, ref.K, rtol=1e-13, atol=1e-6 * max(STIFF))
    scale_c = np.max(np.abs(ref.C))
    np.testing.assert_allclose(si.C, ref.C, rtol=1e-12, atol=1e-12 * scale_c)
    np.testing.assert_array_equal(si.G, ref.Gall)
    np.testing.assert_allclose(si.f_kin, [e[1] for e in ref.elements], rtol=1e-15)
    np.testing.assert_allclose(si.f_static, [e[2] for e in ref.elements], rtol=1e-15)
    np.testing.assert_allclose(b.fixed_base_frequencies, ref.omega_fixed, rtol=1e-13)


def test_fixed_base_periods_closed_forms():
    m, k = 1.0e5, 4.0e7
    assert Building([m], [k], mu=0.1).fixed_base_periods[0] == pytest.approx(
        2 * math.pi * math.sqrt(m / k), rel=1e-14)
    # two equal storeys: omega^2 = (3 -+ sqrt 5)/2 k/m
    w2 = np.array([(3 - math.sqrt(5)) / 2, (3 + math.sqrt(5)) / 2]) * k / m
    b = Building([m, m], [k, k], mu=0.1)
    np.testing.assert_allclose(b.fixed_base_frequencies, np.sqrt(w2), rtol=1e-14)
    np.testing.assert_allclose(b.fixed_base_periods, 2 * np.pi / np.sqrt(w2), rtol=1e-14)
    # the base slab defaults to the first floor's mass
    assert b.base_mass == m and b.total_mass == 3 * m


def test_base_spring_and_dashpot():
    b = Building(MASSES, STIFF, base_period=2.0, base_zeta=0.15, mu=0.05)
    M = sum(MASSES) + MASSES[0]
    wb = math.pi
    assert b.base_stiffness == pytest.approx(M * wb * wb, rel=1e-15)
    assert b.base_damping == pytest.approx(2 * 0.15 * M * wb, rel=1e-15)
    flat = Building(MASSES, STIFF, mu=0.05)
    assert flat.base_stiffness == 0.0 and flat.base_damping == 0.0
    assert np.linalg.matrix_rank(flat.matrices.K) == len(MASSES)  # the base floats


# ------------------------------------------------------------------ dimensionless form
def test_dimensionless_matrices_times_the_scales_are_the_si_ones():
    b = Building(MASSES, STIFF, [0.02, 0.04, 0.06], base_period=3.0, base_zeta=0.05,
                 mu=0.07, mu_static=0.09, dampers=[(1, 3.0e4, 4.0e4)])
    d, si = b.dimensionless(), b.matrices
    w, M = b.omega_ref, b.total_mass
    assert b.length_scale == pytest.approx(G / w ** 2, rel=1e-15)
    assert b.force_scale == pytest.approx(M * G, rel=1e-15)
    assert b.energy_scale == pytest.approx(b.force_scale * b.length_scale, rel=1e-15)
    assert b.time_scale * w == pytest.approx(1.0, rel=1e-15)
    np.testing.assert_allclose(d.mass * M, si.mass, rtol=1e-15)
    np.testing.assert_allclose(d.K * M * w * w, si.K, rtol=1e-14, atol=1e-9 * max(STIFF))
    np.testing.assert_allclose(d.C * M * w, si.C, rtol=1e-14, atol=1e-14 * np.abs(si.C).max())
    np.testing.assert_allclose(d.f_kin * b.force_scale, si.f_kin, rtol=1e-15)
    np.testing.assert_allclose(d.f_static * b.force_scale, si.f_static, rtol=1e-15)
    # what the form means: tau = omega_1 t makes the fixed-base fundamental 1, the base's
    # forces are mu and mu_static, the base spring (omega_b / omega_1)^2
    from scipy.linalg import eigh

    Kfix = d.K[1:, 1:]  # the base held: the fixed-base building
    lam = eigh(Kfix, np.diag(d.mass[1:]), eigvals_only=True)
    assert lam[0] == pytest.approx(1.0, rel=1e-13)
    np.testing.assert_allclose(np.sqrt(lam), b.fixed_base_frequencies / w, rtol=1e-13)
    assert d.f_kin[0] == pytest.approx(0.07, rel=1e-15)
    assert d.f_static[0] == pytest.approx(0.09, rel=1e-15)
    kb = d.K[0, 0] - (-d.K[0, 1:].sum())  # the storeys' share of row 0 sums to zero
    assert kb == pytest.approx((2 * math.pi / 3.0 / w) ** 2, rel=1e-9)


def test_a_rigid_body_motion_costs_no_storey_force():
    """``K`` and ``C`` of a flat slider annihilate the rigid translation (1, ..., 1)."""
    b = Building(MASSES, STIFF, mu=0.05)
    one = np.ones(len(MASSES) + 1)
    for A in (b.matrices.K, b.matrices.C):
        assert np.max(np.abs(A @ one)) <= 1e-9 * np.max(np.abs(A))


# ------------------------------------------------------------------ the value itself
def test_immutable_equal_hashable_and_repr_round_trips():
    b = Building(MASSES, STIFF, base_period=2.5, mu=0.06, mu_static=0.08,
                 dampers=[(1, 2.0e4)])
    with pytest.raises(AttributeError, match="immutable"):
        b.mu = 0.1
    with pytest.raises(ValueError):
        b.matrices.K[0, 0] = 1.0  # the arrays are read-only
    assert b.dampers == ((1, 2.0e4, 2.0e4),)
    again = eval(repr(b), {"Building": Building})
    assert again == b and hash(again) == hash(b)
    assert Building(**b.parameters()) == b
    assert b != Building(MASSES, STIFF, base_period=2.5, mu=0.06)
    assert repr(Building([1.0], [2.0], mu=0.1)) == "Building(masses=[1], stiffnesses=[2], " \
        "damping=0.02, mu=0.1)"
    odd = Building([2.0e5, 1 / 3], [2.6e8, math.pi], [0.02, 0.05130255063931749],
                   base_mass=7.123456789, mu=0.06)
    assert eval(repr(odd), {"Building": Building}) == odd  # every digit kept where needed


def test_pickles_and_copies_to_an_equal_building():
    import copy
    import pickle

    b = Building(MASSES, STIFF, [0.02, 0.03, 0.04], base_period=2.5, mu=0.06,
                 dampers=[(2, 1.0e4, 2.0e4)])
    for again in (pickle.loads(pickle.dumps(b)), copy.deepcopy(b), copy.copy(b)):
        assert again == b and repr(again) == repr(b)
        np.testing.assert_array_equal(again.matrices.C, b.matrices.C)


def test_mu_is_required():
    with pytest.raises(TypeError, match="mu"):
        Building(MASSES, STIFF)


BAD = [
    ({"masses": [1e5, -1.0, 1e5]}, "masses[1] must be a finite mass > 0"),
    ({"masses": [1e5, 0.0, 1e5]}, "masses[1]"),
    ({"masses": [1e5, float("nan"), 1e5]}, "masses[1]"),
    ({"masses": [1e5, "x", 1e5]}, "masses[1]"),
    ({"stiffnesses": [1e8, 1e8, 0.0]}, "stiffnesses[2] must be a finite stiffness > 0"),
    ({"stiffnesses": [1e8, float("inf"), 1e8]}, "stiffnesses[1]"),
    ({"masses": [], "stiffnesses": []}, "masses must list 1 to 10 floor masses"),
    ({"masses": [1e5] * 11, "stiffnesses": [1e8] * 11}, "1 to 10"),
    ({"stiffnesses": [1e8, 1e8]}, "stiffnesses must list one stiffness per storey (3"),
    ({"masses": 1e5}, "masses must be a list of numbers"),
    ({"masses": np.ones((3, 1))}, "masses must be a list of numbers"),
    ({"damping": 1.0}, "damping must be a damping ratio in [0, 1)"),
    ({"damping": -0.01}, "damping must be"),
    ({"damping": [0.02, 0.02]}, "damping must be one ratio or one per mode (3)"),
    ({"damping": [0.02, 1.2, 0.02]}, "damping[1]"),
    ({"base_mass": 0.0}, "base_mass must be a finite mass > 0"),
    ({"base_period": 0.0}, "base_period must be a finite period > 0"),
    ({"base_period": -2.0}, "base_period"),
    ({"base_zeta": 0.1}, "base_zeta = 0.1 needs a base_period"),
    ({"base_period": 2.0, "base_zeta": -0.1}, "base_zeta must be a finite damping ratio >= 0"),
    ({"mu": -0.01}, "mu must be a finite friction coefficient >= 0"),
    ({"mu": True}, "mu must be"),
    ({"mu_static": 0.05}, "mu_static must be a finite number >= mu = 0.06"),
    ({"dampers": [(3, 1e4, 1e4)]}, "dampers[0]: storey must be an integer in [0, 2]"),
    ({"dampers": [(-1, 1e4, 1e4)]}, "dampers[0]: storey"),
    ({"dampers": [(1.0, 1e4, 1e4)]}, "dampers[0]: storey must be an integer"),
    ({"dampers": [(0, 1e4), (1, -1.0, 1.0)]}, "dampers[1]: slip_force must be a finite force "
                                              ">= 0"),
    ({"dampers": [(0, 1e4, 5e3)]}, "dampers[0]: static_slip_force must be a finite force >= "
                                   "slip_force"),
    ({"dampers": [(0, 1e4), (0, 2e4)]}, "dampers[1]: storey 0 already has a damper"),
    ({"dampers": [(0,)]}, "dampers[0] must be (storey, slip_force[, static_slip_force])"),
    ({"dampers": 5}, "dampers must be a list"),
]


@pytest.mark.parametrize("change,words", BAD, ids=[w for _, w in BAD])
def test_bad_input_is_one_line_naming_the_item(change, words):
    kw = {"masses": MASSES, "stiffnesses": STIFF, "mu": 0.06, **change}
    with pytest.raises(ParameterError) as info:
        Building(**kw)
    msg = str(info.value)
    assert "\n" not in msg
    assert words in msg, msg


def test_good_edge_cases_are_accepted():
    Building([1.0], [1.0], damping=0.0, mu=0.0)  # frictionless, undamped: a model still
    Building([1.0] * 10, [1.0] * 10, damping=[0.5] * 10, mu=0.1, dampers=[(9, 0.0)])
    b = Building(np.array([1.0, 2.0]), np.array([3.0, 4.0]), np.float32(0.05),
                 mu=np.float64(0.1), dampers=[(np.int64(1), 2, None)])
    assert b.dampers == ((1, 2.0, 2.0),) and b.damping == (0.05000000074505806,) * 2


# ------------------------------------------------------------------ the response
def _synthetic_record(n=300, dt=0.01, seed=1, scale=3.0):
    from stickslip.records.io import Record

    rng = np.random.default_rng(seed)
    acc = np.convolve(rng.normal(size=n), np.ones(5) / 5, "same") * scale
    return Record(name="synthetic", dt=dt, acceleration=acc, source="test")


BUILDING = {"masses": MASSES, "stiffnesses": STIFF, "damping": 0.02, "base_period": 2.5,
            "mu": 0.05, "mu_static": 0.06, "base_zeta": 0.05, "dampers": [(1, 3.0e4, 4.0e4)]}


def test_peak_rows_are_the_reference_quantities():
    """The runner's output rows give u_b, the drifts, the absolute accelerations and the
    base shear (floors only) of any state, as the reference's definitions (SI) say."""
    from stickslip.records.building_response import _peak_rows

    b = Building(**BUILDING)
    rows = _peak_rows(b)
    rng = np.random.default_rng(3)
    q, v, qdd = rng.normal(size=(3, b.n_dof))
    ag = 0.7
    Q = rows["Dq"] @ q + rows["Dv"] @ v + rows["Da"] @ qdd + rows["dg"] * ag
    n = b.n_storeys
    m_si = np.concatenate(([b.base_mass], MASSES))
    assert Q[0] == q[0]
    np.testing.assert_allclose(Q[1:1 + n], np.diff(q), rtol=1e-15)
    np.testing.assert_allclose(Q[1 + n:2 + 2 * n], qdd + ag, rtol=1e-15)
    # base shear in units of M_tot g: sum over the floors (not the slab) of m_i a_i
    shear_si = np.dot(m_si[1:], (qdd[1:] + ag) * b.acceleration_scale)
    assert Q[-1] * b.force_scale == pytest.approx(shear_si, rel=1e-14)


class _FakeRun:
    """What the runner returns, with made-up dimensionless values (the plumbing's test)."""

    def __init__(self, b, rested=True, times=None):
        nq, nc = 1 + b.n_storeys + b.n_dof + 1, b.n_contacts
        self.status, self.status_name = (0, "ok") if rested else (2, "event_budget")
        w = b.omega_ref
        self.rested, self.t_rest, self.t_end = rested, 4.0 * w, 4.0 * w  # 4 s
        self.events = np.array([(1.0 * w, 0, 1, 0.0), (3.5 * w, 0, 0, -0.3)],  # rest at 3.5 s
                               dtype=[("t", "f8"), ("element", "i8"), ("kind", "i1"),
                                      ("displacement", "f8")])
        self.q, self.v = np.linspace(-0.3, 0.2, b.n_dof), np.zeros(b.n_dof)
        self.peaks, self.peak_times = np.arange(1.0, nq + 1), np.linspace(0.5, 5.0, nq)
        self.n_stick_starts = np.arange(3, 3 + nc)
        self.energy_friction = np.linspace(1.0, 2.0, nc)
        self.energy_damping, self.energy_kinetic_final, self.energy_strain_final = 0.5, 0.0, .25
        self.energy_input = 0.5 + 0.25 + self.energy_friction.sum()
        self.energy_gross = 2 * self.energy_input
        if times is not None:
            nt = len(times)
            self.dense = {"q": np.ones((nt, b.n_dof)) * np.arange(b.n_dof),
                          "a_abs": np.ones((nt, b.n_dof)),
                          "force": np.full((nt, nc), 0.01),
                          "phase": np.zeros((nt, nc))}


def test_the_dataset_scales_labels_and_cf_metadata(monkeypatch):
    import stickslip.records.building_response as BR
    from stickslip.model.io import check_cf

    b = Building(**BUILDING)
    rec = _synthetic_record()
    calls = []

    def fake(mass, K, C, G_, f_kin, f_static, **kw):
        calls.append(kw)
        d = b.dimensionless()
        for got, want in zip((mass, K, C, G_, f_kin, f_static), d):
            np.testing.assert_array_equal(got, want)
        np.testing.assert_allclose(kw["record"], rec.acceleration / G, rtol=1e-15)
        assert kw["h_rec"] == pytest.approx(b.omega_ref * rec.dt, rel=1e-15)
        return _FakeRun(b, times=kw.get("sample_times"))

    monkeypatch.setattr(BR, "_runner", lambda: fake)
    ds = stickslip.building_response(rec, b, dt=0.05)
    assert len(calls) == 2  # the record's history, then again up to the rest at 3.5 s
    assert calls[0]["t_end"] == pytest.approx(b.omega_ref * (3.0 + 600.0), rel=1e-15)
    np.testing.assert_allclose(calls[0]["sample_times"] / b.omega_ref,
                               0.05 * np.arange(61), rtol=1e-14)
    np.testing.assert_allclose(calls[1]["sample_times"] / b.omega_ref,
                               0.05 * np.arange(71), rtol=1e-14)
    np.testing.assert_allclose(ds.time, 0.05 * np.arange(71), rtol=1e-14)
    L, F, E = b.length_scale, b.force_scale, b.energy_scale
    n = b.n_storeys
    assert float(ds.peak_base_displacement) == pytest.approx(1.0 * L, rel=1e-15)
    assert float(ds.residual_base_displacement) == pytest.approx(-0.3 * L, rel=1e-15)
    np.testing.assert_allclose(ds.peak_drift, np.arange(2.0, 2.0 + n) * L, rtol=1e-15)
    np.testing.assert_allclose(ds.peak_floor_acceleration,
                               np.arange(2.0 + n, 3.0 + 2 * n) * G, rtol=1e-15)
    assert list(ds.floor.values) == list(range(-1, n))
    assert float(ds.peak_base_shear) == pytest.approx((3.0 + 2 * n) * F, rel=1e-15)
    assert float(ds.rest_time) == pytest.approx(3.5, rel=1e-15)
    assert float(ds.run_end_time) == pytest.approx(4.0, rel=1e-15)
    assert int(ds.n_stick_starts) == 3 and list(ds.n_damper_stick_starts.values) == [4]
    assert float(ds.energy_balance_residual) == pytest.approx(0.0, abs=1e-15)
    assert float(ds.input_energy) == pytest.approx((0.75 + 3.0) * E, rel=1e-15)
    np.testing.assert_allclose(ds.drift.isel(time=0), np.ones(n) * L, rtol=1e-15)
    np.testing.assert_allclose(ds.base_shear, np.sum(MASSES) * G, rtol=1e-14)
    np.testing.assert_allclose(ds.base_friction_force, 0.01 * F, rtol=1e-15)
    assert ds.attrs["rested"] == 1 and ds.attrs["status"] == "ok"
    ds.attrs.update(source="x", history="x", references="x")  # what the CLI adds
    check_cf(ds)  # units and long_name on every variable and coordinate
    for name, var in ds.variables.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), name


def test_an_unfinished_run_is_a_clear_error(monkeypatch):
    import stickslip.records.building_response as BR
    from stickslip.records.response import RecordSimulationError

    b = Building(**BUILDING)
    monkeypatch.setattr(BR, "_runner", lambda: lambda *a, **k: _FakeRun(b, rested=False))
    with pytest.raises(RecordSimulationError, match="'event_budget'.*raise max_events"):
        stickslip.building_response(_synthetic_record(), b)


def test_no_rest_within_max_post_time_is_a_clear_error():
    from stickslip.records.response import RecordSimulationError

    _runner_or_skip()
    with pytest.raises(RecordSimulationError, match="no rest within max_post_time = 0.001 s"):
        stickslip.building_response(_synthetic_record(), Building(**BUILDING),
                                    max_post_time=1e-3)
    with pytest.raises(RecordSimulationError, match="'event_budget'.*raise max_events"):
        stickslip.building_response(_synthetic_record(), Building(**BUILDING), max_events=3)


@pytest.mark.parametrize("kw,words", [
    ({"dt": 0.0}, "dt must be a finite number of seconds > 0"),
    ({"dt": "x"}, "dt must be"),
    ({"max_post_time": -1.0}, "max_post_time must be"),
    ({"max_events": 0}, "max_events must be an integer >= 1"),
    ({"max_events": 2.5}, "max_events must be"),
])
def test_bad_options_are_refused(kw, words):
    with pytest.raises(ParameterError, match=words.replace("(", r"\(")):
        stickslip.building_response(_synthetic_record(), Building(**BUILDING), **kw)


def test_bad_building_or_record_is_refused():
    with pytest.raises(ParameterError, match="building must be a stickslip.Building"):
        stickslip.building_response(_synthetic_record(), dict(BUILDING))
    with pytest.raises(ParameterError, match="mu must be > 0 under a record"):
        stickslip.building_response(_synthetic_record(),
                                    Building(MASSES, STIFF, base_period=2.0, mu=0.0))
    with pytest.raises(ParameterError, match="no_such_record"):
        stickslip.building_response("no_such_record", Building(**BUILDING))


# ------------------------------------------------ against the slow reference (exact runner)
def _runner_or_skip():
    return pytest.importorskip("stickslip.solve.multi_run",
                               reason="the multi-contact runner has not landed yet")


FLAT = {**BUILDING, "base_period": None, "base_zeta": 0.0, "dampers": []}


# (the flat slider with modal damping 0.02, 0.05, 0.08: the base's velocity touches zero
# twice within one DOP853 step near t = 1.962 s, a short stick that the reference's scan
# of each step's dense output finds, as the exact run does)
@pytest.mark.parametrize("kw", [BUILDING, FLAT, {**FLAT, "damping": [0.02, 0.05, 0.08]}],
                         ids=["spring+damper", "flat slider", "flat slider, modal damping"])
def test_a_small_run_agrees_with_the_slow_reference(kw):
    from reference_building import sliding_building_reference

    _runner_or_skip()
    rec = _synthetic_record()
    b = Building(**kw)
    ds = stickslip.building_response(rec, b)
    ref = sliding_building_reference(**kw, ground=rec)
    rtol = 1e-7  # the reference's DOP853 at rtol 1e-12 over a few hundred steps
    for name in ("peak_base_displacement", "peak_base_shear"):
        assert float(ds[name]) == pytest.approx(ref[name], rel=rtol), name
    assert float(ds.residual_base_displacement) == pytest.approx(
        ref["residual_base_displacement"], rel=rtol, abs=1e-9)
    np.testing.assert_allclose(ds.peak_drift, ref["peak_drift"], rtol=rtol)
    np.testing.assert_allclose(ds.peak_floor_acceleration, ref["peak_floor_acceleration"],
                               rtol=rtol)
    assert int(ds.n_stick_starts) == ref["n_stick_starts"][0]
    assert list(ds.n_damper_stick_starts.values) == list(ref["n_stick_starts"][1:])
    e_in = ref["input_energy"]
    assert float(ds.input_energy) == pytest.approx(e_in, rel=rtol)
    assert float(ds.base_friction_energy) == pytest.approx(ref["friction_energy"][0],
                                                           rel=rtol)
    np.testing.assert_allclose(ds.damper_friction_energy, ref["friction_energy"][1:],
                               rtol=rtol, atol=rtol * e_in)
    # the runs stop at different instants after the rest (each where its own certificate
    # holds), while the superstructure rings on: damping and final energies are compared
    # together (input - friction), the rest time at the last stick start
    after = ("damping_energy", "final_kinetic_energy", "final_strain_energy")
    ref_after = ref["damping_energy"] + ref["kinetic_energy"] + ref["strain_energy"]
    assert sum(float(ds[k]) for k in after) == pytest.approx(ref_after, rel=rtol)
    t_ref = max(t for t, e, kind, _ in ref["events"] if kind == "stick_start")
    assert float(ds.rest_time) == pytest.approx(t_ref, rel=1e-9)
    assert float(ds.run_end_time) >= float(ds.rest_time)
    assert abs(float(ds.energy_balance_residual)) <= 1e-10
    # every event, in order: time, contact, kind and the contact's displacement
    from stickslip.records.building_response import EVENT_NAMES

    ref_ev = [e for e in ref["events"] if e[2] != "touch"]
    assert ds.sizes["event"] == len(ref_ev)
    np.testing.assert_allclose(ds.event_time, [e[0] for e in ref_ev], rtol=1e-9)
    assert list(ds.event_contact.values) == [e[1] for e in ref_ev]
    assert [EVENT_NAMES[k] for k in ds.event_kind.values] == [e[2] for e in ref_ev]
    np.testing.assert_allclose(ds.event_displacement, [e[3] for e in ref_ev], rtol=0,
                               atol=rtol * float(ds.peak_base_displacement))


def test_histories_agree_with_the_peaks_and_the_reference():
    from reference_building import sliding_building_reference

    _runner_or_skip()
    rec = _synthetic_record()
    b = Building(**BUILDING)
    ds = stickslip.building_response(rec, b, dt=0.01)
    ref = sliding_building_reference(**BUILDING, ground=rec, dt_out=0.01)
    k = min(ds.sizes["time"], ref["time"].size)
    np.testing.assert_allclose(ds.time[:k], ref["time"][:k], rtol=1e-12)
    scale = float(ds.peak_base_displacement)
    np.testing.assert_allclose(ds.base_displacement[:k], ref["base_displacement"][:k],
                               rtol=0, atol=1e-7 * scale)
    np.testing.assert_allclose(ds.drift[:k], ref["drift"][:, :k].T, rtol=0,
                               atol=1e-7 * float(ds.peak_drift.max()))
    np.testing.assert_allclose(ds.floor_acceleration[:k], ref["floor_acceleration"][:, :k].T,
                               rtol=0, atol=1e-7 * float(ds.peak_floor_acceleration.max()))
    np.testing.assert_allclose(ds.base_shear[:k], ref["base_shear"][:k], rtol=0,
                               atol=1e-7 * float(ds.peak_base_shear))
    # samples never exceed the continuous-time peaks; the base friction stays in its bounds
    assert float(np.abs(ds.base_displacement).max()) <= scale * (1 + 1e-12)
    assert float(np.abs(ds.base_shear).max()) <= float(ds.peak_base_shear) * (1 + 1e-12)
    f_s = b.mu_static * b.total_mass * G
    assert float(np.abs(ds.base_friction_force).max()) <= f_s * (1 + 1e-12)
    sliding = ds.base_sticking.values == 0
    np.testing.assert_allclose(np.abs(ds.base_friction_force.values[sliding]),
                               b.mu * b.total_mass * G, rtol=1e-12)
    (storey, f_k, f_s), = b.dampers
    assert float(np.abs(ds.damper_force).max()) <= f_s * (1 + 1e-12)
    slips = ds.damper_sticking.values[:, 0] == 0
    assert 0 < slips.sum() < slips.size  # it both slips and sticks on this record
    np.testing.assert_allclose(np.abs(ds.damper_force.values[slips, 0]), f_k, rtol=1e-12)
    # sticking: the storey's drift is frozen between two samples that both stick
    both = ~slips[1:] & ~slips[:-1]
    d = ds.drift.values[:, storey]
    np.testing.assert_allclose(d[1:][both], d[:-1][both], rtol=0, atol=1e-12 * abs(d).max())


def test_a_base_that_never_slides_is_the_fixed_base_building():
    """Friction too high to break: the modal Nigam-Jennings solution, written independently."""
    from reference_building import fixed_base_response

    _runner_or_skip()
    rec = _synthetic_record()
    damping = [0.02, 0.05, 0.08]
    ds = stickslip.building_response(rec, Building(MASSES, STIFF, damping, mu=1.0e3))
    ref = fixed_base_response(MASSES, STIFF, damping, rec)
    assert int(ds.n_stick_starts) == 0 and ds.sizes["event"] == 0
    # held by the stuck phase's constraint, to rounding
    assert float(ds.peak_base_displacement) <= 1e-12 * float(ds.peak_drift.max())
    assert float(ds.base_friction_energy) == 0.0
    np.testing.assert_allclose(ds.peak_drift, ref["peak_drift"], rtol=1e-9)
    # floor -1 is the base slab, which moves with the ground: the record's peak
    np.testing.assert_allclose(ds.peak_floor_acceleration, ref["peak_floor_acceleration"],
                               rtol=1e-9)
    assert float(ds.peak_base_shear) == pytest.approx(ref["peak_base_shear"], rel=1e-9)


def test_a_damper_without_force_is_no_damper_and_the_response_is_odd():
    """Two limits of the model itself: a damper with zero slip forces is no element (the
    same run as without it); the ground's sign reversed reverses every signed result and
    keeps every peak, count and energy (the law is odd in the velocities and forces)."""
    from stickslip.records.io import Record

    _runner_or_skip()
    rec = _synthetic_record()
    kw = {**BUILDING, "dampers": []}
    ds = stickslip.building_response(rec, Building(**kw))
    dz = stickslip.building_response(rec, Building(**{**kw, "dampers": [(1, 0.0, 0.0)]}))
    assert list(dz.n_damper_stick_starts.values) == [0]
    assert float(dz.damper_friction_energy[0]) == 0.0
    for name in ("peak_base_displacement", "residual_base_displacement", "peak_drift",
                 "peak_floor_acceleration", "peak_base_shear", "n_stick_starts",
                 "input_energy", "base_friction_energy"):
        np.testing.assert_allclose(dz[name], ds[name], rtol=1e-12, err_msg=name)
    neg = Record(name="reversed", dt=rec.dt, acceleration=-rec.acceleration, source="test")
    dn = stickslip.building_response(neg, Building(**kw))
    assert float(dn.residual_base_displacement) == pytest.approx(
        -float(ds.residual_base_displacement), rel=1e-10)
    np.testing.assert_allclose(dn.event_displacement, -ds.event_displacement, rtol=1e-10)
    for name in ("peak_base_displacement", "peak_drift", "peak_floor_acceleration",
                 "peak_base_shear", "n_stick_starts", "input_energy", "base_friction_energy",
                 "rest_time"):
        np.testing.assert_allclose(dn[name], ds[name], rtol=1e-10, err_msg=name)
