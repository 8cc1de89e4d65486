"""Element: the block's dry-friction contact with support B (modified Coulomb law).

Phases: ``STICK`` (the block moves with B: its acceleration row is B's) and
``SLIDE`` with sign ``sigma`` of the relative velocity (kinetic force ``-eta sigma``).
The force needed to stick, ``f_req = x_B'' + F_int`` (``F_int`` the other elements'
forces on the block), is a row of the augmented state like everything else.

Events: sliding, ``g = sigma v_rel`` reaching 0 (a touch counts: the relative
acceleration vanishes there and the law decides); sticking, ``1 - f_req`` or
``1 + f_req`` reaching 0 (a tangential touch of the static bound does not end it).
Transitions (paper, Sec. 2, and ``docs/physics.md``): at ``v_rel = 0`` the block
sticks iff ``|f_req| <= eta``, else reverses with ``sigma = -sgn f_req``; sticking
ends at ``f_req = b = +-1`` into sliding with ``sigma = -b``.
"""

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory is keyed by the kernels' sources (kernels/cache.py)
_configure_cache()

from numba import njit  # noqa: E402

from .. import layout as L  # noqa: E402

# local event ids
SLIDE_END = 0
STICK_END_UP = 1
STICK_END_DOWN = 2


@njit(cache=True)
def required_force_row(par, f_int, row):
    """row . Y = f_req = x_B'' + F_int (x_B'' = -Omega^2 P_B)."""
    for i in range(L.DIM):
        row[i] = f_int[i]
    row[L.PB] -= par[L.P_OM] * par[L.P_OM]


@njit(cache=True)
def contact_velocity_row(par, phase, sign, f_int, M):
    """The block's acceleration row v' of the phase matrix M."""
    for i in range(L.DIM):
        M[L.V, i] = 0.0
    if phase == L.STICK:
        M[L.V, L.PB] = -par[L.P_OM] * par[L.P_OM]  # moves with B
    else:
        for i in range(L.DIM):
            M[L.V, i] = -f_int[i]
        M[L.V, L.ONE] -= par[L.P_ETA] * sign  # kinetic friction -eta sigma


@njit(cache=True)
def contact_events(par, phase, sign, f_int, rows, touch, ids, n):
    """Append this phase's event rows (``g > 0`` allowed); returns the new count."""
    for i in range(L.DIM):
        rows[n, i] = 0.0
    if phase == L.SLIDE:
        rows[n, L.V] = sign
        rows[n, L.QB] = -sign * par[L.P_OM]  # sigma (v - x_B')
        touch[n] = True
        ids[n] = SLIDE_END
        return n + 1
    required_force_row(par, f_int, rows[n])
    for i in range(L.DIM):
        rows[n + 1, i] = rows[n, i]
        rows[n, i] = -rows[n, i]
    rows[n, L.ONE] += 1.0  # 1 - f_req
    rows[n + 1, L.ONE] += 1.0  # 1 + f_req
    touch[n] = False
    touch[n + 1] = False
    ids[n] = STICK_END_UP
    ids[n + 1] = STICK_END_DOWN
    return n + 2


@njit(cache=True)
def contact_transition(par, which, y, f_int, row, edge):
    """(phase, sign, event code) after event ``which`` at state y (y may be set)."""
    if which == SLIDE_END:
        required_force_row(par, f_int, row)
        f = 0.0
        for i in range(L.DIM):
            f += row[i] * y[i]
        # v = x_B' exactly: what rounding left of v_rel would decide how every row
        # that vanishes with it leaves zero in the next phase
        y[L.V] = par[L.P_OM] * y[L.QB]
        if abs(f) <= par[L.P_ETA] + edge:
            return L.STICK, 0.0, L.EV_STICK_START
        return L.SLIDE, (-1.0 if f > 0.0 else 1.0), L.EV_REVERSAL
    if which == STICK_END_UP:
        return L.SLIDE, -1.0, L.EV_STICK_END
    return L.SLIDE, 1.0, L.EV_STICK_END


@njit(cache=True)
def contact_start(par, y, f_int, row, start_sliding):
    """The phase and sign at tau = 0 (stick iff v_rel = 0 and |f_req| <= 1)."""
    vrel = y[L.V] - par[L.P_OM] * y[L.QB]
    required_force_row(par, f_int, row)
    f = 0.0
    for i in range(L.DIM):
        f += row[i] * y[i]
    if vrel != 0.0:
        return L.SLIDE, (1.0 if vrel > 0.0 else -1.0)
    if start_sliding != 0.0:
        return L.SLIDE, start_sliding
    if abs(f) <= 1.0:
        return L.STICK, 0.0
    return L.SLIDE, (-1.0 if f > 0.0 else 1.0)
