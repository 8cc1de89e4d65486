"""The yielding spring's event signals for the extended model's driver (``damped_engine``).

A bilinear hysteretic spring (``docs/physics.md``) changes the extended model only by
constants while it is in one phase: elastic, ``r = u + (1 - alpha)(z - u)`` (``z - u``
is constant); yielding, ``r = alpha u + (1 - alpha) rho u_y`` (stiffness alpha, which the
driver runs in the rescaled time ``s' = sqrt(alpha) s``).  Its events are two more
zeros per phase, each a signal of ``damped_phases`` (a free damped oscillation plus up
to two harmonics) searched by the same never-skip search:

* **yield start** (elastic): ``u_y - z`` or ``u_y + z`` reaching 0, i.e. ``u`` reaching
  a level.  The displacement of a free damped oscillation ``y`` is the velocity of
  another one, ``Y`` with ``Y(0) = -(y'(0) + 2 zeta y(0))``, ``Y'(0) = y(0)`` (``Y'' +
  2 zeta Y' + Y = 0`` gives ``Y = -(y' + 2 zeta y)``), so a displacement level is a
  velocity-type signal.  A tangential touch starts no yielding (``u' = 0`` there).
* **yield end** (yielding): ``rho u'`` reaching 0; a touch ends yielding (``u' = 0``).

Every builder returns its signal scaled to O(1) (the search's rounding level is
absolute) and whether the signal can reach zero at all (a bound of its range): most
phases of a cycle stay well inside the yield surface and are settled by the bound.
"""

import math

from .cache import configure as _configure_cache

# numba's cache directory, named after a hash of the kernels' sources, is set
# before numba loads (an edited kernel is never served from a stale cache)
_configure_cache()

from numba import njit  # noqa: E402

from . import damped_phases as dp  # noqa: E402
from .phases import stick_end_phase, wrap_phase  # noqa: E402

# Which spring event ends a phase (0: none, the contact's or the horizon).
YS_NONE = 0
YS_UP = 1  # u_y - z reached 0: yields with rho = +1
YS_DOWN = 2  # u_y + z reached 0: yields with rho = -1
YS_END = 3  # rho u' reached 0: elastic again
# The search's rounding level of a scaled signal (``damped_phases.find_zero``'s).
TOUCH_TOL = 64.0 * dp.EPS
# Rounding-level touches of the yield surface stepped past in one search (then the
# caller continues the phase: a bounded, clear outcome).
MAX_TOUCHES = 64


@njit(cache=True)
def _pair(om, p1, q1, oa, p2, q2):
    """Two harmonics (rates om, oa) as the signal's slots; one slot when the rates agree."""
    if oa == om:
        return p1 + p2, q1 + q2, 0.0, 0.0
    return p1, q1, p2, q2


@njit(cache=True)
def slide_reach(z, u_y, y0, y1, h_s, h_c, sps, cps):
    """Whether the signals of :func:`slide_levels` can reach zero: (up, down).

    ``|y| <= hypot(y, y')``, which never grows, and ``|h| <= hypot(h_s, h_c)`` bound the
    elongation's excursion; a reach equal to the base is at most a touch, which starts no
    yielding.
    """
    q = h_s * sps + h_c * cps
    amp = math.hypot(h_s, h_c)
    ry = dp._norm(y0, y1)
    return ry - y0 + amp - q > u_y - z, ry + y0 + amp + q > u_y + z


@njit(cache=True)
def slide_levels(dm, z, u_y, y0, y1, h_s, h_c, oa, sps, cps):
    """Yield-start signals of an elastic sliding phase: ``(up, down, up_can, down_can)``.

    The elongation is ``u(s) = u(0) + (y(s) - y0) + (h(s) - h(0))`` with the free part
    ``(y0, y1)`` and ``h = h_s sin(psi) + h_c cos(psi)`` (``x_p - x_A``, rate ``oa``,
    ``sin, cos`` of psi at the start ``sps, cps``).  ``up`` is ``(u_y - z) - (u - u(0))``,
    ``down`` is ``(u_y + z) + (u - u(0))``.  ``|y| <= hypot(y, y')``, which never grows,
    and ``|h| <= hypot(h_s, h_c)`` bound their reach (a reach equal to the base is at
    most a touch).
    """
    yy0 = -(y1 + 2.0 * dm.zeta * y0)  # Y with Y' = y: a velocity-type free part
    yy1 = y0
    p = h_s * cps - h_c * sps
    q = h_s * sps + h_c * cps
    amp = dp._norm(p, q)
    ry = dp._norm(y0, y1)
    # (a reach equal to the base is at most a touch, which starts no yielding)
    up_can = ry - y0 + amp - q > u_y - z
    down_can = ry + y0 + amp + q > u_y + z
    inv = 1.0 / (u_y + abs(z) + dp._norm(yy0, yy1) + amp)
    up = dp.signal_bundle(dm, 1.0, 0.0, (u_y - z) * inv, -1.0, yy0 * inv, yy1 * inv, oa,
                          p * inv, q * inv, amp * inv, 0.0, 0.0, 0.0, 0.0)
    down = dp.signal_bundle(dm, 1.0, 0.0, (u_y + z) * inv, 1.0, yy0 * inv, yy1 * inv, oa,
                            p * inv, q * inv, amp * inv, 0.0, 0.0, 0.0, 0.0)
    return up, down, up_can, down_can


@njit(cache=True)
def stick_levels(dm, z, u_y, a, om, sth, cth, a_A, oa, sps, cps):
    """Yield-start signals of an elastic sticking phase: ``(up, down, up_can, down_can)``.

    Stuck, ``u = x_B + lam - x_A``: ``u - u(0)`` is the increment of ``a sin(theta)``
    (``p = a cos(theta0)``, ``q = a sin(theta0)``) and of ``-a_A sin(psi)``.  With one
    rate the reach bound is the exact range, so ``not (up_can or down_can)`` says the
    phase never yields.
    """
    p1, q1, p2, q2 = _pair(om, a * cth, a * sth, oa, -a_A * cps, -a_A * sps)
    amp1 = dp._norm(p1, q1)
    amp2 = dp._norm(p2, q2)
    up_can = (amp1 - q1) + (amp2 - q2) > u_y - z
    down_can = (amp1 + q1) + (amp2 + q2) > u_y + z
    inv = 1.0 / (u_y + abs(z) + amp1 + amp2)
    up = dp.signal_bundle(dm, 0.0, 0.0, (u_y - z) * inv, -1.0, 0.0, 0.0, om, p1 * inv,
                          q1 * inv, amp1 * inv, oa, p2 * inv, q2 * inv, amp2 * inv)
    down = dp.signal_bundle(dm, 0.0, 0.0, (u_y + z) * inv, 1.0, 0.0, 0.0, om, p1 * inv,
                            q1 * inv, amp1 * inv, oa, p2 * inv, q2 * inv, amp2 * inv)
    return up, down, up_can, down_can


@njit(cache=True)
def stick_unyield(dm, rho, a, om, sth, cth, a_A, oa, sps, cps):
    """Yield-end signal of a yielding sticking phase: ``rho u'`` with ``u' = x_B' - x_A'``.

    Returns the signal and ``rho u'(0)``.
    """
    du0 = a * om * cth - a_A * oa * cps
    p1, q1, p2, q2 = _pair(om, -a * om * sth, a * om * cth, oa, a_A * oa * sps,
                           -a_A * oa * cps)
    amp1 = dp._norm(p1, q1)
    amp2 = dp._norm(p2, q2)
    den = abs(du0) + amp1 + amp2
    inv = 1.0 / den if den > 0.0 else 1.0  # (u' = 0 for ever: the caller ends at once)
    sg = dp.signal_bundle(dm, 0.0, 1.0, rho * du0 * inv, rho, 0.0, 0.0, om, p1 * inv,
                          q1 * inv, amp1 * inv, oa, p2 * inv, q2 * inv, amp2 * inv)
    return sg, rho * du0


@njit(cache=True)
def slide_unyield(dm, rho, du0, y0, y1, h_s, h_c, oa, sps, cps):
    """Yield-end signal of a yielding sliding phase: ``rho u'`` (``u'(0) = du0``).

    ``u' = y' + h'`` with the free part ``(y0, y1)`` and ``h = h_s sin(psi) + h_c
    cos(psi)`` (rate ``oa``): ``h' = oa (h_s cos(psi) - h_c sin(psi))``.
    """
    p = -oa * (h_s * sps + h_c * cps)
    q = oa * (h_s * cps - h_c * sps)
    amp = dp._norm(p, q)
    den = abs(du0) + 2.0 * dp._norm(y0, y1) + amp
    inv = 1.0 / den if den > 0.0 else 1.0
    return dp.signal_bundle(dm, 1.0, 1.0, rho * du0 * inv, rho, y0 * inv, y1 * inv, oa,
                            p * inv, q * inv, amp * inv, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def search(sg, s0, s_hi, root_tol):
    """``damped_phases.find_zero`` of a spring signal, with its start decided first when
    it sits on zero (a start on the yield surface, a yield end's ``u' = 0``): it fires at
    once (``Z_ROOT`` at 0) when its first derivative of order 1 to 3 above rounding is
    negative, as the engine's departure rule; otherwise the search leaves zero.  A
    yield start (a signal whose touch does not fire) whose dip below zero stays within
    rounding is a touch: the search steps past it (at most :data:`MAX_TOUCHES` times,
    then ``Z_BUDGET``: the caller continues the phase).

    Returns (s, status, evaluations).
    """
    if s0 == 0.0 and sg.base == 0.0:
        pt = dp._point0(sg)
        for d in (pt.d1, pt.d2, pt.d3):
            if d < -TOUCH_TOL:
                return 0.0, dp.Z_ROOT, 0
            if d > TOUCH_TOL:
                break
        else:
            if sg.touch:
                return 0.0, dp.Z_ROOT, 0  # u' = 0 to third order: yielding ends
    ne = 0
    for _ in range(MAX_TOUCHES):
        s, st, n1, _ = dp.find_zero_call(sg, s0, s_hi, root_tol)
        ne += n1
        if sg.touch or st != dp.Z_ROOT:
            return s, st, ne
        # a yield start: a crossing whose dip below zero stays within the signal's
        # rounding (depth g'^2 / 2 g'' at the root) is a touch, as the engine's walk
        # has it, and the search goes on past it
        pt = dp.evaluate(s, sg)
        ne += 1
        if not (pt.d2 > 0.0) or pt.d1 * pt.d1 > 2.0 * pt.d2 * TOUCH_TOL:
            return s, st, ne
        pm, n2, ok = dp._minimum(sg, pt, root_tol)
        ne += n2
        if not ok or pm.g < -TOUCH_TOL or pm.s < s:
            return s, st, ne
        s0, st2, n3, _ = dp._past_touch(sg, pm, s_hi, TOUCH_TOL)
        ne += n3
        if st2 != dp._Z_ON:
            return s0, st2, ne
    return s0, dp.Z_BUDGET, ne


@njit(cache=True)
def first_of(sg_a, can_a, sg_b, can_b, s0, s_hi, root_tol):
    """The earlier zero of two signals in ``(s0, s_hi]`` (``s0 > 0``: both are known
    positive on ``[0, s0]``); a signal that cannot reach zero is not searched, the
    second only up to the first's zero.

    Returns (s, ``damped_phases`` Z_* status, which: 1 the first, 2 the second, 0
    none, evaluations); status ``Z_HORIZON`` with ``s = s_hi`` when neither fires.
    """
    s = s_hi
    st = dp.Z_HORIZON
    which = 0
    ne = 0
    if can_a:
        s1, st1, n1 = search(sg_a, s0, s_hi, root_tol)
        ne += n1
        if st1 != dp.Z_HORIZON:
            s, st, which = s1, st1, 1
    if can_b:
        s2, st2, n2 = search(sg_b, s0, s, root_tol)
        ne += n2
        if st2 != dp.Z_HORIZON and (which == 0 or s2 < s or st == dp.Z_BUDGET):
            s, st, which = s2, st2, 2
    return s, st, which, ne


@njit(cache=True)
def stick_rate_form(a, a_A, same, cd, sd):
    """One rate: ``a sin(theta) - a_A sin(theta + dphi) = R sin(theta + delta)`` while
    sticking (``cd, sd``: cos and sin of dphi; ``a_A`` counts only when ``same``).

    Returns (R, cos(delta), sin(delta), delta).
    """
    p = a
    q = 0.0
    if same:
        p -= a_A * cd
        q -= a_A * sd
    if q == 0.0:
        return p, 1.0, 0.0, 0.0
    dl = math.atan2(q, p)
    return math.hypot(p, q), math.cos(dl), math.sin(dl), dl


@njit(cache=True)
def stick_levels_closed(z, u_y, ru, cdu, sdu, delu, th0, sth, cth):
    """One rate, elastic and stuck: the forcing-phase advance to a yield start.

    ``z - z0 = R (sin(phi) - sin(phi0))`` with ``phi = theta + delta``: ``z = +-u_y`` is
    ``(R / u_y) sin(phi) + lam = +-1``, the first *outward* crossing of the paper's
    sticking closed form (``phases.stick_end_phase``; a tangential touch starts no
    yielding, as it ends no sticking).  Returns (dtheta (inf: never), b = +-1 the
    side).
    """
    _, ph2 = wrap_phase(th0 + delu)
    s2 = sth * cdu + cth * sdu
    c2 = cth * cdu - sth * sdu
    dth, b, _, _ = stick_end_phase(ph2, s2, c2, (z - ru * s2) / u_y, ru / u_y)
    return dth, b


@njit(cache=True)
def stick_unyield_closed(rho, ru, cdu, sdu, sth, cth):
    """One rate, yielding and stuck: the forcing-phase advance to the yield end.

    ``u' = Omega R cos(phi)``: the first zero of ``cos(phi)`` after ``phi0``, where
    ``rho R cos(phi0) > 0``; ``pi/2 - atan2`` in the half-turn where cos has the sign
    of its start.  Returns the advance in ``(0, pi)``, or 0 when ``rho u'`` is not
    positive at the start (the spring is elastic at once).
    """
    s2 = sth * cdu + cth * sdu
    c2 = cth * cdu - sth * sdu
    if not (rho * ru * c2 > 0.0):
        return 0.0
    sg = 1.0 if c2 > 0.0 else -1.0
    return 0.5 * math.pi - math.atan2(sg * s2, sg * c2)
