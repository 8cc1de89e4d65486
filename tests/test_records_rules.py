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


def test_a_start_held_exactly_at_the_static_bound_sticks():
    """|f_req| = 1 on a plateau (the static bound included): stuck for the whole record,
    either sign, and after a plateau that falls back inside the bound."""
    for level in (MU_S, -MU_S):
        r = _run(level)
        assert r.status == K.ST_REST and r.event_kind.size == 0, level
        assert r.res[K.R_PEAK_Y] == 0.0 and r.res[K.R_Y_FINAL] == 0.0
    rec = Record.from_array(np.r_[np.full(40, MU_S), np.full(40, 0.08)], 0.01, units="g",
                            name="step")
    r = record_run(rec, 1.0, MU, MU_S)
    assert r.status == K.ST_REST and r.event_kind.size == 0


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_plateau_at_the_static_bound_that_rises_releases_at_its_end(sign):
    """A = 1 for samples 0..39, then a ramp to 1.3 over the next step: the release is at
    the plateau's last sample instant, tau_r = 39 h, exactly; then the slide against A,
    y'' + y = eta - A(s) with A = 1 + k s (k = 0.3 / h), from rest:
    y = (eta - 1)(1 - cos s) - k (s - sin s), s = tau - tau_r (times -1 for A < 0)."""
    levels = sign * np.r_[np.full(40, MU_S), np.full(40, 1.3 * MU_S)]
    rec = Record.from_array(levels, 0.01, units="g", name="plateau")
    om = 2 * math.pi  # period 1 s
    h = om * rec.dt
    t = np.array([0.3, 0.39, 0.392, 0.395, 0.399])
    r = record_run(rec, 1.0, MU, MU_S, sample_times=t)
    assert r.event_kind[0] == K.K_STICK_END
    assert r.event_tau[0] == 39 * h  # exactly the plateau's end
    assert r.event_y[0] == 0.0
    k = 0.3 / h
    s = om * t - 39 * h
    want = np.where(s > 0, sign * ((ETA - 1) * (1 - np.cos(s)) - k * (s - np.sin(s))), 0.0)
    np.testing.assert_allclose(r.samples[:, 0], want, rtol=0, atol=1e-13)
    assert r.samples[:2, 3].tolist() == [1.0, 1.0] and r.samples[2:, 3].tolist() == [0.0] * 3
    assert r.event_tau[1] > om * 0.4  # nothing else on the ramp


def test_a_start_above_the_static_bound_slides_against_the_ground_and_sticks_at_pi():
    for level in (0.11, -0.11, 0.13):
        A = level / MU_S
        r = _run(level)
        assert r.status == K.ST_REST
        # no stick end first: it was never stuck; the first stop is the closed form's
        assert r.event_kind[0] == K.K_STICK_START
        assert r.event_tau[0] == pytest.approx(math.pi, abs=1e-9)
        assert r.event_y[0] == pytest.approx(-2 * (A - math.copysign(ETA, A)), abs=1e-9)


@pytest.mark.parametrize("c1, c3", [(0.0, 0.0), (0.0, 1e-3), (0.0, -1e-3), (1e-17, 0.0),
                                    (-1e-17, 0.0), (1e-17, 1e-3), (-1e-17, -1e-3),
                                    (-1e-17, 1e-3), (1e-17, -1e-3)])
def test_sticking_at_the_bound_releases_only_where_the_required_force_exceeds_it(c1, c3):
    """The release search's degenerate start (g = 1 - b f_req = 0, g' at the rounding
    level, g'' = 0) against the cubic g itself: no release when g never falls below
    g(0) on the interval, a release at once when it falls from the start, else still
    degenerate (rounding decides)."""
    for b in (1.0, -1.0):
        prm = np.zeros(K.N_P)
        prm[K.P_SIG], prm[K.P_LAM] = b, b  # f_req(0) = b: on the bound
        prm[K.P_C1], prm[K.P_C3] = b * c1, b * c3  # g = b c1 s + b^2 c3 s^3 in b's frame
        s = np.geomspace(1e-12, 0.1, 2000)  # the cubic down to where its terms cross
        g = b * (prm[K.P_C3] * s ** 3 + prm[K.P_C1] * s)  # 1 - b f_req, 1 - b lam = 0
        out = K._held_at_bound(prm, 0.0, b)
        if np.all(g >= 0.0):
            assert out == K.Z_NONE, (b, c1, c3)
        elif np.all(np.diff(np.r_[0.0, g]) < 0.0):
            assert out == K.Z_ROOT, (b, c1, c3)
        else:
            assert out == K.Z_DEGENERATE, (b, c1, c3)
