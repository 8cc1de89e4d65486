"""The grouping of located orbits into attractors, at its resolution ``match_tol``.

Two periodic orbits are one attractor when their sets of stroboscopic points agree
within ``match_tol * (1 + max|P|)`` (``stickslip.analysis.basins``).  Checked here:

* a real coexistence: the mirror-image pair of stable period-1 stick-slip orbits at
  a = 10, Omega = 0.113, eta = 1/3 (each the other's image under the model's symmetry
  ``x -> -x``, ``t -> t + pi/Omega``, checked with ``simulate``) is two attractors, and
  one once ``match_tol`` exceeds their separation;
* orbits located by the project's tools (the sliding cycle of (16), a period-3
  orbit settled by ``classify``) copied a few tolerances apart, through the grouping
  function itself: two; the same orbit with a located orbit's error, from another
  start or at another point of its cycle: one -- and a tolerance 10 times looser
  (tighter) merges (splits) them, so it is the documented tolerance that decides.
"""

import math

import numpy as np
import pytest

from stickslip import classify, simulate
from stickslip.analysis.basins import (ATTRACTOR_DEFAULTS, _group, attractors,
                                       symmetric_cycle_state)
from stickslip.analysis.classification import RESPONSE_CODES

TOL = ATTRACTOR_DEFAULTS["match_tol"]
COVER, RADIUS = ATTRACTOR_DEFAULTS["cloud_cover"], ATTRACTOR_DEFAULTS["cloud_radius"]
SLIDE, STICK_SLIP = RESPONSE_CODES["slide"], RESPONSE_CODES["stick-slip"]
P3_POINT = (2.716203247675568, 0.42186234002233064, 1 / 3)


def _scale(*orbits):
    return 1.0 + max(np.abs(o).max() for o in orbits)


def _ids(orbits, labels, converged=None, match_tol=TOL):
    """Attractor ids of settled starts whose located orbits are ``orbits`` ((p, 2) each)."""
    n = len(orbits)
    out = {"converged": np.ones(n, bool) if converged is None else np.asarray(converged),
           "response": np.asarray(labels)}
    P = np.zeros((n, 8, 2))  # the record (only non-periodic sets are grouped by it)
    ids, reps = _group(out, P, [np.asarray(o, float) for o in orbits], np.arange(n),
                       match_tol, COVER, RADIUS)
    assert len(reps) == len(set(ids[ids >= 0].tolist()))
    return ids.tolist()


@pytest.fixture(scope="module")
def p1():
    """The symmetric sliding cycle's point at phase 0 (closed form (16)), as a (1, 2) set."""
    return np.array([symmetric_cycle_state(10.0, 0.6, 1 / 3)])


@pytest.fixture(scope="module")
def p3():
    """The three section points of a stable period-3 stick-slip orbit settled by classify."""
    c = classify(*P3_POINT, n_transient=100, n_record=60)
    assert c.period == 3 and c.converged and np.abs(c.multipliers).max() < 1
    pts = np.stack([c.strobe.x.values[-3:], c.strobe.v.values[-3:]], axis=-1)
    assert np.ptp(pts[:, 0]) > 0.1  # three well separated points
    return pts


def test_the_mirror_image_pair_is_two_attractors_until_the_tolerance_spans_it():
    a, om, eta = 10.0, 0.113, 1 / 3
    starts = [[0.0, 0.0], [0.07, -0.17], [-0.39, -0.056], [2.0, 1.0], [-2.0, -1.0]]
    ds = attractors(a, om, eta, starts=starts)
    assert ds.sizes["attractor"] == 2
    assert ds["attractor_period"].values.tolist() == [1, 1]
    assert np.all(ds["attractor_response"].values == STICK_SLIP)
    assert np.all(ds["attractor_max_multiplier"].values < 1)  # both stable
    assert sorted(set(ds["basin"].values.tolist())) == [0, 1]  # each reached
    A = np.array([float(ds["attractor_x"][0]), float(ds["attractor_v"][0])])
    B = np.array([float(ds["attractor_x"][1]), float(ds["attractor_v"][1])])
    # B is A's image under the symmetry: -(A's state half a forcing period later)
    fs = simulate(a, om, eta, math.pi / om, x0=A[0], v0=A[1], outputs=(),
                  as_xarray=False).final_state
    np.testing.assert_allclose([-fs["x"], -fs["v"]], B, atol=1e-8)
    # their separation in units of the grouping's scale: far above the default tolerance
    ratio = np.abs(A - B).max() / _scale(A, B)
    assert ratio > 100 * TOL
    assert attractors(a, om, eta, starts=starts, match_tol=ratio / 3).sizes["attractor"] == 2
    assert attractors(a, om, eta, starts=starts, match_tol=3 * ratio).sizes["attractor"] == 1


@pytest.mark.parametrize("direction", [(1.0, 0.0), (0.0, -1.0), (1.0, 1.0)])
def test_two_orbits_a_few_tolerances_apart_are_two(p1, p3, direction):
    for base, lab in ((p1, SLIDE), (p3, STICK_SLIP)):
        shift = 3.0 * TOL * _scale(base) * np.asarray(direction)
        other = base + shift
        assert _ids([base, other], [lab, lab]) == [0, 1]
        assert _ids([other, base], [lab, lab]) == [0, 1]
        # ten times looser: one
        assert _ids([base, other], [lab, lab], match_tol=10 * TOL) == [0, 0]


def test_a_period_three_orbit_differing_at_one_point_is_another_orbit(p3):
    other = p3.copy()
    other[1] += 3.0 * TOL * _scale(p3)
    assert _ids([p3, other, np.roll(other, 1, axis=0)], [STICK_SLIP] * 3) == [0, 1, 1]
    assert _ids([p3, other], [STICK_SLIP] * 2, match_tol=10 * TOL) == [0, 0]


def test_the_same_orbit_from_other_starts_and_its_cyclic_shifts_is_one(p1, p3):
    for base, lab in ((p1, SLIDE), (p3, STICK_SLIP)):
        # located from other starts: within a located orbit's error, here 0.8 match_tol
        # (in units of 1 + max|P|) in the max norm, on every point
        err = 0.8 * TOL * _scale(base)
        copies = [base + err * np.array(s) for s in ((1, 1), (1, -1), (-1, 1))]
        orbits = [base] + [np.roll(c, k, axis=0) for k, c in enumerate(copies, start=1)]
        assert _ids(orbits, [lab] * 4) == [0, 0, 0, 0]
        # ten times tighter: every copy is an attractor of its own
        assert _ids(orbits, [lab] * 4, match_tol=TOL / 10) == [0, 1, 2, 3]
    # the exact cyclic shifts of a period-3 orbit: one
    assert _ids([np.roll(p3, k, axis=0) for k in range(3)], [STICK_SLIP] * 3) == [0, 0, 0]


def test_a_period_two_orbit_next_to_a_fixed_point_is_another_attractor(p1):
    # just past a period doubling the two points of the doubled orbit lie within the
    # tolerance of the period-1 orbit's point: still two attractors (periods differ)
    e = np.array([[0.3, -0.3]]) * TOL * _scale(p1)
    p2 = np.concatenate([p1 + e, p1 - e])
    assert _ids([p2, p1], [SLIDE, SLIDE]) == [0, 1]
    assert _ids([p1, p2], [SLIDE, SLIDE]) == [0, 1]


def test_unsettled_starts_belong_to_no_attractor(p1, p3):
    ids = _ids([p3, p3, p1, p3], [STICK_SLIP, STICK_SLIP, SLIDE, STICK_SLIP],
               converged=[False, True, True, True])
    assert ids == [-1, 0, 1, 0]
