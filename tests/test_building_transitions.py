"""The multi-contact law at one instant, against the slow reference's, state by state.

``stickslip.kernels.pwl.multi_contacts.resolve_event`` (the kernel) and
``tests/reference_building.py``'s ``_resolve`` (NumPy, written independently) decide the
phase after an event from the same state: which contacts at rest stick, which depart
and in which direction.  The states are drawn where the transitions of several contacts
at one instant matter: the base slider and friction dampers all at rest, the static
bounds just above or below the forces that would hold them (so that one contact
breaking loose moves the others: a cascade), contacts arriving from a slide (their bound
the kinetic one), and contacts breaking loose (the event's own).  After the kernel's
resolution, every contact at rest has ``g_e . v = 0`` to rounding (the velocity's
projection), whatever tiny relative velocity it arrived with.
"""

import numpy as np
import pytest

from reference_building import _Building, _resolve
from stickslip.model.building import Building

MASSES = [2.0e5, 1.8e5, 1.5e5]
STIFF = [4.0e8, 3.5e8, 3.0e8]


def _case(rng):
    """A random building with a damper in every storey and a state at one instant.

    Returns ``(Building, q, v, a_g, phase, broken)`` in SI: every contact at rest
    (``|g_e . v|`` at most 1e-14 of the velocity scale), each stuck or arriving from a
    slide, its static bound within 30 % of the force that would hold it with every
    contact stuck, and possibly one contact just broken loose.
    """
    N = 4
    q = rng.normal(size=N) * 1e-3
    v = rng.normal(size=N) * 0.05
    # every contact at rest: project v so that G v = 0 (the base and each storey's drift)
    Gm = np.zeros((4, N))
    Gm[0, 0] = 1.0
    for j in range(3):
        Gm[j + 1, j + 1], Gm[j + 1, j] = 1.0, -1.0
    mass = np.concatenate(([MASSES[0]], MASSES))
    Mi = np.diag(1.0 / mass)
    v = v - Mi @ Gm.T @ np.linalg.solve(Gm @ Mi @ Gm.T, Gm @ v)
    v = v + Mi @ Gm.T @ (rng.normal(size=4) * 1e-14 * 0.05 * mass[0])  # arrived, rounded
    ag = float(rng.normal() * 3.0)
    # the forces that hold every contact stuck, from the reference's own construction
    base = Building(MASSES, STIFF, damping=0.03, base_period=2.0, mu=0.05,
                    dampers=[(j, 1e4, 1e4) for j in range(3)])
    m = base.matrices
    F = -m.K @ q - m.C @ v - m.mass * ag
    W = Gm @ Mi @ Gm.T
    lam = -np.linalg.solve(W, Gm @ Mi @ F)
    f_s = np.abs(lam) * rng.uniform(0.7, 1.3, size=4) + 1.0
    f_k = f_s * rng.uniform(0.5, 1.0, size=4)
    weight = base.total_mass * 9.80665
    b = Building(MASSES, STIFF, damping=0.03, base_period=2.0, mu=f_k[0] / weight,
                 mu_static=f_s[0] / weight,
                 dampers=[(j, f_k[j + 1], f_s[j + 1]) for j in range(3)])
    phase = rng.choice([0, 0, 1, -1], size=4)
    broken = np.zeros(4, dtype=bool)
    stuck = np.flatnonzero(phase == 0)
    if stuck.size and rng.uniform() < 0.6:
        broken[rng.choice(stuck)] = True  # the event's own: a stuck contact breaks loose
    return b, q, v, ag, phase, broken


def _kernel(b, q, v, ag, phase, broken, vtol):
    from stickslip.kernels.pwl import multi_contacts as MC

    m = b.matrices
    N = b.n_dof
    sysm = (np.array(m.mass), np.array(m.K), np.array(m.C), np.array(m.G),
            np.array(m.f_kin), np.array(m.f_static), np.ones(b.n_contacts, dtype=np.bool_),
            np.ones(1))
    y = np.zeros(2 * N + 3)
    y[:N], y[N:2 * N], y[2 * N + 2] = q, v, 1.0
    new_ph = np.zeros(b.n_contacts, dtype=np.int64)
    brk = broken.copy()
    out = MC.resolve_event(sysm, y, ag, vtol, phase.astype(np.int64), brk, new_ph)
    assert out == MC.LAW_OK
    return new_ph, y[N:2 * N]


def _reference(b, q, v, ag, phase, broken, vtol):
    p = b.parameters()
    rb = _Building(p["masses"], p["stiffnesses"], p["damping"], p["base_mass"],
                   p["base_period"], p["mu"], p["mu_static"], p["base_zeta"],
                   [tuple(d) for d in p["dampers"]])
    was_stuck = {e for e in range(4) if phase[e] == 0}
    ph, _ = _resolve(rb, 0.0, q, v, ag, was_stuck, {e for e in range(4) if broken[e]}, vtol)
    out = np.zeros(4, dtype=np.int64)
    for e, s in ph.sig.items():
        out[e] = int(s)
    return out


def test_the_law_at_rest_is_the_references_for_several_contacts_at_once():
    rng = np.random.default_rng(2026)
    kinds = {"cascade": 0, "arrival sticks": 0, "departs": 0}
    for _ in range(250):
        b, q, v, ag, phase, broken = _case(rng)
        vtol = 1e-10 * 0.05
        got, _ = _kernel(b, q, v, ag, phase, broken, vtol)
        want = _reference(b, q, v, ag, phase, broken, vtol)
        np.testing.assert_array_equal(got, want, err_msg=f"phase {phase}, broken {broken}")
        kinds["departs"] += int((got != 0).sum())
        kinds["arrival sticks"] += int(((phase != 0) & (got == 0)).sum())
        kinds["cascade"] += int(((phase == 0) & ~broken & (got != 0)).sum() > 0
                                and broken.any())
    # the draw exercises what it is for: cascades, arrivals that stick, departures
    assert min(kinds.values()) >= 10, kinds


def test_contacts_left_at_rest_have_no_relative_velocity():
    """The kernel projects v so that every contact it leaves stuck has g_e . v = 0 to
    rounding: the 1e-14 relative velocity a contact arrives with does not survive."""
    rng = np.random.default_rng(7)
    n_stuck = 0
    for _ in range(100):
        b, q, v, ag, phase, broken = _case(rng)
        got, v_after = _kernel(b, q, v, ag, phase, broken, 1e-10 * 0.05)
        G = np.asarray(b.matrices.G)
        w = G @ v_after
        for e in np.flatnonzero(got == 0):
            assert abs(w[e]) <= 1e-16 * 0.05 * 8, (e, w[e])
            n_stuck += 1
    assert n_stuck >= 50


@pytest.mark.parametrize("seed", [0, 1])
def test_a_damper_arriving_sticks_only_within_its_kinetic_bound(seed):
    """One damper arriving from a slide, every other contact stuck: it sticks iff the
    force that would hold it is within F_k (not F_s) -- the modified Coulomb law."""
    rng = np.random.default_rng(seed)
    for _ in range(40):
        b, q, v, ag, _, _ = _case(rng)
        phase = np.array([0, 0, 1, 0])
        got, _ = _kernel(b, q, v, ag, phase, np.zeros(4, dtype=bool), 1e-10 * 0.05)
        want = _reference(b, q, v, ag, phase, np.zeros(4, dtype=bool), 1e-10 * 0.05)
        np.testing.assert_array_equal(got, want)


def test_a_contact_broken_loose_exactly_at_its_bound_departs():
    """F_k = F_s and the force that would hold the contact exactly its bound (the instant
    its break row fires): it departs (the force it needs is still growing), the
    others, well inside their bounds, stick -- as in the reference."""
    rng = np.random.default_rng(11)
    n_depart = 0
    for _ in range(60):
        b0, q, v, ag, _, _ = _case(rng)
        m = b0.matrices
        Gm = np.asarray(m.G)
        Mi = np.diag(1.0 / np.asarray(m.mass))
        F = -m.K @ q - m.C @ v - m.mass * ag
        lam = -np.linalg.solve(Gm @ Mi @ Gm.T, Gm @ Mi @ F)
        e = int(rng.integers(0, 4))
        f_s = 3.0 * np.abs(lam) + 1.0
        f_s[e] = abs(lam[e])  # exactly at the bound, F_k = F_s
        f_k = np.where(np.arange(4) == e, f_s, 0.6 * f_s)
        weight = b0.total_mass * 9.80665
        b = Building(MASSES, STIFF, damping=0.03, base_period=2.0, mu=f_k[0] / weight,
                     mu_static=f_s[0] / weight,
                     dampers=[(j, f_k[j + 1], f_s[j + 1]) for j in range(3)])
        phase = np.zeros(4, dtype=np.int64)
        broken = np.arange(4) == e
        got, _ = _kernel(b, q, v, ag, phase, broken, 1e-10 * 0.05)
        want = _reference(b, q, v, ag, phase, broken, 1e-10 * 0.05)
        np.testing.assert_array_equal(got, want)
        assert want[e] != 0 and np.all(np.delete(want, e) == 0)
        n_depart += 1
    assert n_depart == 60
