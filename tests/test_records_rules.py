"""The friction law at the start of a record response, against the law and closed forms.

The isolator's mass starts at rest on the ground (``record_run``, zeta = 0).  In units
of ``x_s = mu_s g / omega^2`` and ``tau = omega t`` the coordinate relative to the
ground obeys ``y'' + y = f - A``, ``A = x_g'' / (mu_s g)``; static friction holds the
mass while ``|f_req| = |y + A| <= 1``.  A ground acceleration held between the kinetic
and the static bound from the first sample on moves nothing; one held above it
(``A > 1``) breaks the mass loose at once, sliding against ``A`` with the kinetic force
``eta``: ``y = -(A - eta)(1 - cos tau)``, until ``y' = 0`` at ``tau = pi``,
``y = -2 (A - eta)``, where ``|f_req| = |A - 2 (A - eta)| <= eta`` -- a stick start.
"""

import math

import numpy as np
import pytest

from stickslip.records import Record
from stickslip.records import _kernel as K
from stickslip.records.response import record_run

MU, MU_S = 0.05, 0.1
ETA = MU / MU_S


def _run(level_in_g, n=80):
    rec = Record.from_array(np.full(n, level_in_g), 0.01, units="g", name="step")
    return record_run(rec, 1.0, MU, MU_S)  # period 1 s: the record lasts 0.8 s, tau 5.0


def test_a_start_between_the_kinetic_and_the_static_bound_sticks():
    for level in (0.06, 0.09, 0.0999999, -0.09):  # mu < |x_g''| / g < mu_s
        r = _run(level)
        assert r.status == K.ST_REST
        assert r.event_kind.size == 0, level  # it never moves relative to the ground
        assert r.res[K.R_PEAK_Y] == 0.0 and r.res[K.R_Y_FINAL] == 0.0


@pytest.mark.xfail(strict=True, reason="a ground acceleration held exactly at the static "
                   "bound (|f_req| = 1 on a plateau) ends the run with ST_DEGENERATE "
                   "instead of sticking on: the release search cannot leave a zero of "
                   "1 - |f_req| whose derivatives all vanish")
def test_a_start_held_exactly_at_the_static_bound_sticks():
    r = _run(MU_S)
    assert r.status == K.ST_REST and r.event_kind.size == 0


def test_a_start_above_the_static_bound_slides_against_the_ground_and_sticks_at_pi():
    for level in (0.11, -0.11, 0.13):
        A = level / MU_S
        r = _run(level)
        assert r.status == K.ST_REST
        # no stick end first: it was never stuck; the first stop is the closed form's
        assert r.event_kind[0] == K.K_STICK_START
        assert r.event_tau[0] == pytest.approx(math.pi, abs=1e-9)
        assert r.event_y[0] == pytest.approx(-2 * (A - math.copysign(ETA, A)), abs=1e-9)
