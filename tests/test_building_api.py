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
