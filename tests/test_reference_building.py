"""Checks of the building references (``tests/reference_building.py``) themselves.

* Nigam-Jennings: its recurrence against the SDOF's closed forms (step: the overshoot peak
  ``a/omega^2 (1 + exp(-zeta pi / sqrt(1 - zeta^2)))`` between samples; ramp), and the
  modal superposition against a direct integration of the MDOF (solve_ivp in the physical
  coordinates), histories and continuous-time peaks;
* Naeim-Kelly's two-mass closed form against a long numerical run reaching steady state;
* the sliding reference in its limits: friction that never breaks gives the fixed-base
  building; stiff storeys approach today's single-block isolator
  (:func:`stickslip.isolator_response`) on a short synthetic record; zero friction on a
  base with a restoring spring gives the linear isolated building (two-mass closed form);
* energy balance, each element's friction energy against ``F_k`` times its slip path, the
  friction law at one instant against a bounded minimisation, dampers that never slip or
  have no force.
"""

import math

import numpy as np
import pytest
from reference_building import (
    HarmonicGround,
    fixed_base_modes,
    fixed_base_response,
    resolve_at_rest,
    shear_stiffness,
    sliding_building_reference,
    two_mass_harmonic,
)
from scipy.integrate import solve_ivp
from law_instants import bounded_minimum, random_instant

MASSES = [2.0e5, 2.0e5, 1.5e5]
STIFF = [4.0e8, 3.5e8, 3.0e8]


def _synthetic(n=300, dt=0.01, seed=1, scale=3.0):
    rng = np.random.default_rng(seed)
    return np.convolve(rng.normal(size=n), np.ones(5) / 5, "same") * scale, dt


def _pulse(t_len=1.5, dt=0.01, amp=4.0):
    t = np.arange(0.0, t_len, dt)
    return amp * np.sin(2 * np.pi * t / 0.6) * np.exp(-((t - 0.6) / 0.4) ** 2), dt


# ------------------------------------------------------------------ Nigam-Jennings
@pytest.mark.parametrize("zeta,dt", [(0.05, 0.01), (0.2, 0.037), (0.0, 0.013)])
def test_step_response_and_its_peak_between_samples(zeta, dt):
    """A constant ground acceleration: y(t) and the overshoot peak, both closed forms."""
    m, k, a0 = 1.0e5, 4.0e7, 2.5
    om = math.sqrt(k / m)
    T = 2 * math.pi / om
    n = int(round(3 * T / dt)) + 1
    res = fixed_base_response([m], [k], zeta, (np.full(n, a0), dt), dt_out=dt / 7)
    wd = om * math.sqrt(1 - zeta ** 2)
    t = res["time"]
    inside = t <= (n - 1) * dt
    y = -a0 / om ** 2 * (1 - np.exp(-zeta * om * t) * (np.cos(wd * t)
                                                      + zeta / math.sqrt(1 - zeta ** 2)
                                                      * np.sin(wd * t)))
    np.testing.assert_allclose(res["drift"][0][inside], y[inside], rtol=0,
                               atol=1e-12 * a0 / om ** 2)
    peak = a0 / om ** 2 * (1 + math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)))
    assert (math.pi / wd / dt) % 1 > 0.05  # the peak falls between samples
    assert res["peak_drift"][0] == pytest.approx(peak, rel=1e-12)
    # absolute acceleration = -(2 zeta om y' + om^2 y); base shear = m times it
    assert res["peak_base_shear"] == pytest.approx(m * res["peak_floor_acceleration"][1],
                                                   rel=1e-14)
    assert res["peak_floor_acceleration"][0] == pytest.approx(a0)  # the ground


def test_ramp_response_closed_form():
    """a_g = c t, sampled at a coarse step: exact for any step (Chopra's ramp response)."""
    m, k, zeta, c, dt = 1.0e5, 4.0e7, 0.07, 3.0, 0.05
    om = math.sqrt(k / m)
    wd = om * math.sqrt(1 - zeta ** 2)
    n = 40
    res = fixed_base_response([m], [k], zeta, (c * dt * np.arange(n), dt), dt_out=0.003)
    t = res["time"]
    inside = t <= (n - 1) * dt
    y = -(c / om ** 2) * (t - 2 * zeta / om + np.exp(-zeta * om * t)
                          * (2 * zeta / om * np.cos(wd * t)
                             - (1 - 2 * zeta ** 2) / wd * np.sin(wd * t)))
    scale = c * n * dt / om ** 2
    np.testing.assert_allclose(res["drift"][0][inside], y[inside], rtol=0, atol=1e-12 * scale)


def _direct_mdof(masses, stiffnesses, zeta, acc, dt, t_out, t_extra=0.0):
    """M y'' + C y' + K y = -M 1 a_g by solve_ivp in physical coordinates (restarted per sample)."""
    m = np.asarray(masses, float)
    K = shear_stiffness(stiffnesses)
    _, _, _, _, Cs = fixed_base_modes(masses, stiffnesses, zeta)
    n = m.size
    a = np.concatenate((acc, [0.0]))
    Mi = 1.0 / m

    def rhs_for(k):
        a0, a1 = (a[k], (a[k + 1] - a[k]) / dt) if k < a.size - 1 else (0.0, 0.0)

        def rhs(t, s):
            y, v = s[:n], s[n:]
            ag = a0 + a1 * (t - k * dt)
            return np.concatenate((v, Mi * (-Cs @ v - K @ y) - ag))
        return rhs

    s = np.zeros(2 * n)
    n_int = a.size - 1 + int(math.ceil(t_extra / dt))
    sols = []
    for k in range(n_int):
        sol = solve_ivp(rhs_for(k), (k * dt, (k + 1) * dt), s, method="DOP853", rtol=1e-12,
                        atol=1e-16, dense_output=True)
        sols.append(sol.sol)
        s = sol.y[:, -1]
    kk = np.minimum((t_out / dt).astype(int), n_int - 1)
    Y = np.empty((2 * n, t_out.size))
    for j, (tt, k) in enumerate(zip(t_out, kk)):
        Y[:, j] = sols[k](tt)
    y, v = Y[:n], Y[n:]
    drift = y - np.vstack((np.zeros(t_out.size), y[:-1]))
    absacc = Mi[:, None] * (-Cs @ v - K @ y)
    return drift, absacc, m @ absacc


def test_modal_superposition_against_direct_integration():
    """Histories to 1e-9 of their peak; continuous peaks above any sample and close to them."""
    acc, dt = _synthetic(200)
    res = fixed_base_response(MASSES, STIFF, [0.05, 0.03, 0.02], (acc, dt), dt_out=0.002)
    t = res["time"]
    drift, absacc, shear = _direct_mdof(MASSES, STIFF, [0.05, 0.03, 0.02], acc, dt, t)
    for ref, got in ((drift, res["drift"]), (absacc, res["floor_acceleration"][1:]),
                     (shear, res["base_shear"])):
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * np.max(np.abs(ref)))
    # fine sampling of the direct solution (every 0.1 ms, over the record and the ringing)
    tf = np.arange(0.0, res["t_end"], 1e-4)
    drift_f, absacc_f, shear_f = _direct_mdof(MASSES, STIFF, [0.05, 0.03, 0.02], acc, dt, tf,
                                              t_extra=res["t_end"] - acc.size * dt)
    quantities = ((res["peak_drift"], drift_f, 0),
                  (res["peak_floor_acceleration"][1:], absacc_f, 1),
                  (np.array([res["peak_base_shear"]]), np.atleast_2d(shear_f), 2))
    for peak, fine, which in quantities:
        for i, row in enumerate(fine):
            j = int(np.argmax(np.abs(row)))
            # refine around the best sample of the direct solution, on a 1e-7 s grid
            tl = np.arange(tf[max(j - 1, 0)], tf[min(j + 1, tf.size - 1)], 1e-7)
            loc = _direct_mdof(MASSES, STIFF, [0.05, 0.03, 0.02], acc, dt, tl,
                               t_extra=res["t_end"] - acc.size * dt)[which]
            best = np.max(np.abs(np.atleast_2d(loc)[i]))
            assert peak[i] >= best * (1 - 1e-10)
            assert peak[i] == pytest.approx(best, rel=1e-9)


def test_post_record_ringing_bound_is_honoured():
    """Stopping where the bound holds: no later value is above the peaks (a longer run)."""
    om1 = fixed_base_modes(MASSES, STIFF, 0.02)[0][0]
    dt = 0.01
    acc = 2.0 * np.sin(om1 * dt * np.arange(200))  # resonant to the end: the frame rings on
    res = fixed_base_response(MASSES, STIFF, 0.02, (acc, dt))
    assert res["t_end"] > acc.size * dt
    t = np.arange(res["t_end"], res["t_end"] + 3.0, 5e-4)
    drift, absacc, _ = _direct_mdof(MASSES, STIFF, 0.02, acc, dt, t,
                                    t_extra=res["t_end"] + 3.0 - acc.size * dt)
    assert np.all(np.max(np.abs(drift), axis=1) <= res["peak_drift"])
    assert np.all(np.max(np.abs(absacc), axis=1) <= res["peak_floor_acceleration"][1:])


# ----------------------------------------------------------------- Naeim-Kelly two-mass
def test_two_mass_closed_form_against_a_long_run():
    m_s, m_b = 3.0e5, 1.0e5
    k_s = m_s * (2 * math.pi / 0.4) ** 2
    k_b = (m_s + m_b) * (2 * math.pi / 2.0) ** 2
    zs, zb, Om, amp = 0.05, 0.2, 2 * math.pi / 1.3, 0.05
    nk = two_mass_harmonic(m_s, k_s, zs, m_b, k_b, zb, Om, amp)
    M = m_s + m_b
    c_s = 2 * zs * m_s * math.sqrt(k_s / m_s)
    c_b = 2 * zb * M * math.sqrt(k_b / M)
    Mm = np.array([[M, m_s], [m_s, m_s]])
    Cm = np.diag([c_b, c_s])
    Km = np.diag([k_b, k_s])
    Mi = np.linalg.inv(Mm)

    def rhs(t, s):
        ag = -amp * Om ** 2 * math.sin(Om * t)
        return np.concatenate((s[2:], Mi @ (-Cm @ s[2:] - Km @ s[:2] - np.array([M, m_s]) * ag)))

    T = 2 * math.pi / Om
    t_end = 40 * T  # transients below e^{-0.63 * 52} of their start
    tt = np.linspace(t_end - T, t_end, 200)
    sol = solve_ivp(rhs, (0.0, t_end), np.zeros(4), method="DOP853", rtol=1e-12, atol=1e-15,
                    t_eval=tt)
    ub, vb, vs, vsd = nk["state"](tt)
    np.testing.assert_allclose(sol.y[0], ub, rtol=0, atol=1e-8 * nk["base_amplitude"])
    np.testing.assert_allclose(sol.y[1], vs, rtol=0, atol=1e-8 * nk["drift_amplitude"])
    np.testing.assert_allclose(sol.y[2], vb, rtol=0, atol=1e-8 * Om * nk["base_amplitude"])
    # the steady amplitude is the amplitude of the history
    assert np.max(np.abs(sol.y[0])) == pytest.approx(nk["base_amplitude"], rel=1e-4)
    # rigid structure: the isolator's SDOF transmissibility |H| = r^2 / |1 - r^2 + 2 i zb r|
    rig = two_mass_harmonic(m_s, 1e6 * k_s, zs, m_b, k_b, zb, Om, amp)
    r = Om / math.sqrt(k_b / M)
    assert rig["base_amplitude"] == pytest.approx(amp * r ** 2 / abs(1 - r ** 2 + 2j * zb * r),
                                                  rel=1e-5)


# --------------------------------------------------------------- the sliding reference
def test_friction_never_breaking_is_the_fixed_base_building():
    acc, dt = _synthetic(300)
    zeta = [0.05, 0.04, 0.03]
    fb = fixed_base_response(MASSES, STIFF, zeta, (acc, dt), dt_out=0.01)
    sb = sliding_building_reference(MASSES, STIFF, zeta, mu=10.0, base_period=3.0,
                                    base_zeta=0.1, ground=(acc, dt), dt_out=0.01)
    assert sb["events"] == []
    assert sb["peak_base_displacement"] < 1e-14  # rounding of the held base only
    assert abs(sb["residual_base_displacement"]) < 1e-14
    np.testing.assert_allclose(sb["peak_drift"], fb["peak_drift"], rtol=1e-9)
    np.testing.assert_allclose(sb["peak_floor_acceleration"], fb["peak_floor_acceleration"],
                               rtol=1e-9)
    assert sb["peak_base_shear"] == pytest.approx(fb["peak_base_shear"], rel=1e-9)
    nt = fb["time"].size
    np.testing.assert_allclose(sb["drift"][:, :nt], fb["drift"], rtol=0,
                               atol=1e-9 * np.max(fb["peak_drift"]))
    np.testing.assert_allclose(sb["floor_acceleration"][:, :nt], fb["floor_acceleration"],
                               rtol=0, atol=1e-9 * np.max(fb["peak_floor_acceleration"]))
    assert abs(sb["energy_residual"]) < 1e-10
    assert np.all(sb["friction_energy"] == 0.0)


@pytest.fixture(scope="module")
def pulse_isolator():
    from stickslip import isolator_response
    from stickslip.records.io import Record

    acc, dt = _pulse()
    rec = Record("pulse", dt, acc)
    iso = isolator_response(rec, 2.0, 0.1, None, 0.05)
    return rec, iso


def test_stiff_storeys_approach_the_single_block_isolator(pulse_isolator):
    """The gap to the single block (total mass) falls with the storey period."""
    rec, iso = pulse_isolator
    m, k = [1.0e5, 1.0e5], [2.0e8, 2.0e8]
    p_iso, r_iso = float(iso.peak_displacement), float(iso.residual_displacement)
    assert p_iso > 0.05 and int(iso.n_stick_starts) >= 1
    gaps = []
    for f in (10.0, 100.0, 1000.0):
        sb = sliding_building_reference(m, [x * f for x in k], 0.05, mu=0.1, base_period=2.0,
                                        base_zeta=0.05, ground=rec)
        gaps.append((abs(sb["peak_base_displacement"] - p_iso),
                     abs(sb["residual_base_displacement"] - r_iso)))
        assert abs(sb["energy_residual"]) < 1e-10
    gp, gr = np.array(gaps).T
    assert np.all(gp[:-1] > 2.5 * gp[1:]) and np.all(gr[:-1] > 2.5 * gr[1:])
    assert gp[-1] < 1e-3 * p_iso and gr[-1] < 1e-3 * p_iso


@pytest.mark.parametrize("mu_static,slip", [(None, 1e12), (0.15, 1e12), (0.15, 1.0)])
def test_locked_storeys_are_the_single_block_isolator(pulse_isolator, mu_static, slip):
    """Every storey locked by a damper that never slips: one block of the total mass.

    ``slip = 1`` N: a kinetic slip force far below the force the storey carries, but a
    static one it never reaches; a stuck damper keeps its static bound when the base
    changes phase (a kinetic bound there would let it slip).
    """
    from stickslip import isolator_response

    rec, iso = pulse_isolator
    if mu_static is not None:
        iso = isolator_response(rec, 2.0, 0.1, mu_static, 0.05)
    m, k = [1.0e5, 1.0e5], [2.0e8, 2.0e8]
    sb = sliding_building_reference(m, k, 0.05, mu=0.1, mu_static=mu_static, base_period=2.0,
                                    base_zeta=0.05, dampers=[(0, slip, 1e12), (1, slip, 1e12)],
                                    ground=rec)
    p = float(iso.peak_displacement)
    assert sb["peak_base_displacement"] == pytest.approx(p, rel=1e-9)
    assert sb["residual_base_displacement"] == pytest.approx(float(iso.residual_displacement),
                                                             rel=1e-9)
    assert np.max(sb["peak_drift"]) < 1e-12 * p
    base_events = [(t, kind) for t, e, kind, _ in sb["events"] if e == 0]
    kinds = ("stick_start", "stick_end", "reversal")
    assert [kinds.index(kd) for _, kd in base_events] == list(np.asarray(iso.event_kind))
    np.testing.assert_allclose([t for t, _ in base_events], np.asarray(iso.event_time),
                               rtol=0, atol=1e-9)
    assert int(sb["n_stick_starts"][0]) == int(iso.n_stick_starts)
    # every floor moves with the slab: one absolute acceleration, the isolator's
    np.testing.assert_allclose(sb["peak_floor_acceleration"],
                               float(iso.peak_total_acceleration), rtol=1e-9)
    assert sb["peak_search_tail"] < 1e-10


def test_zero_friction_is_the_linear_isolated_building():
    """mu = 0 on a spring and dashpot: the two-mass steady state, started on it."""
    m_s, m_b = 3.0e5, 1.0e5
    k_s = m_s * (2 * math.pi / 0.4) ** 2
    Tb, zb, zs = 2.0, 0.1, 0.05
    k_b = (m_s + m_b) * (2 * math.pi / Tb) ** 2
    Om, amp = 2 * math.pi / 1.3, 0.05
    nk = two_mass_harmonic(m_s, k_s, zs, m_b, k_b, zb, Om, amp)
    ub, vb, ds, vds = nk["state"](0.0)
    T = 2 * math.pi / Om
    sb = sliding_building_reference([m_s], [k_s], zs, base_mass=m_b, base_period=Tb, mu=0.0,
                                    base_zeta=zb, ground=HarmonicGround(amp, Om),
                                    initial=([ub, ub + ds], [vb, vb + vds]), t_end=3 * T,
                                    dt_out=T / 50)
    assert sb["events"] == []
    t = sb["time"]
    ub_t, _, ds_t, _ = nk["state"](t)
    np.testing.assert_allclose(sb["base_displacement"], ub_t, rtol=0,
                               atol=1e-9 * nk["base_amplitude"])
    np.testing.assert_allclose(sb["drift"][0], ds_t, rtol=0, atol=1e-9 * nk["drift_amplitude"])
    assert sb["peak_base_displacement"] == pytest.approx(nk["base_amplitude"], rel=1e-9)
    assert sb["peak_drift"][0] == pytest.approx(nk["drift_amplitude"], rel=1e-9)
    assert abs(sb["energy_residual"]) < 1e-9


def _slip_paths(res, n_elem):
    """Sum of |Delta relative displacement| over each element's slides, from its events."""
    paths = np.zeros(n_elem)
    start = {}
    for _, e, kind, disp in res["events"]:
        if kind == "stick_end":
            start[e] = disp
        elif kind in ("reversal", "touch") and e in start:
            paths[e] += abs(disp - start[e])
            start[e] = disp
        elif kind == "stick_start" and e in start:
            paths[e] += abs(disp - start.pop(e))
    return paths, start


@pytest.mark.parametrize("kw", [
    {"mu": 0.05, "mu_static": 0.08, "base_period": 2.5, "base_zeta": 0.05},
    {"mu": 0.05, "dampers": [(0, 2e5, 3e5), (1, 1e5, 1e5)]},
    {"mu": 0.04, "mu_static": 0.06, "base_period": 3.0, "dampers": [(2, 5e4, 8e4)]},
])
def test_energy_balance_and_friction_energy_per_element(kw):
    acc, dt = _synthetic(300)
    res = sliding_building_reference(MASSES, STIFF, 0.05, ground=(acc, dt), **kw)
    assert abs(res["energy_residual"]) < 1e-10
    assert res["input_energy"] > 0 and res["damping_energy"] > 0
    n_elem = 1 + len(kw.get("dampers", ()))
    paths, open_slides = _slip_paths(res, n_elem)
    assert not open_slides  # every contact sticks at the end
    assert np.all(paths > 0)
    fk = [kw["mu"] * (sum(MASSES) + MASSES[0]) * 9.80665] + [d[1] for d in kw.get("dampers", ())]
    np.testing.assert_allclose(res["friction_energy"], np.array(fk) * paths, rtol=1e-9)
    assert res["n_stick_starts"][0] == sum(1 for e in res["events"]
                                           if e[1] == 0 and e[2] == "stick_start")


def test_dampers_that_never_slip_or_have_no_force_change_nothing():
    acc, dt = _synthetic(200)
    kw = {"mu": 0.05, "base_period": 2.5, "ground": (acc, dt)}
    base = sliding_building_reference(MASSES, STIFF, 0.05, **kw)
    none = sliding_building_reference(MASSES, STIFF, 0.05, dampers=[(0, 0.0, 0.0)], **kw)
    for key in ("peak_base_displacement", "residual_base_displacement", "peak_base_shear"):
        assert none[key] == pytest.approx(base[key], rel=1e-11)
    # a locked top storey: the top two floors move as one (its drift stays 0)
    locked = sliding_building_reference(MASSES, STIFF, 0.05, dampers=[(2, 1e9, 1e9)], **kw)
    assert locked["peak_drift"][2] == pytest.approx(0.0, abs=1e-15)
    assert locked["peak_base_displacement"] != pytest.approx(base["peak_base_displacement"],
                                                             rel=1e-3)


def test_friction_law_at_one_instant_is_the_bounded_minimum():
    """resolve_at_rest against scipy's bounded minimisation of 1/2 f W f + a f."""
    rng = np.random.default_rng(3)
    for _ in range(30):
        k, W, a_free, b = random_instant(rng, 4)
        f, a, modes = resolve_at_rest(W, a_free, b)
        np.testing.assert_allclose(f, bounded_minimum(W, a_free, b), atol=1e-6)
        for e in range(k):
            if modes[e] == 0:
                assert abs(f[e]) <= b[e] * (1 + 1e-12) and a[e] == 0.0
            else:  # departs in the sense of its acceleration, friction against it
                assert np.sign(a[e]) == modes[e] and f[e] == -b[e] * modes[e]
    # the degenerate case (on the bound with a = 0): a broken element leaves
    W = np.array([[1.0]])
    _, _, modes = resolve_at_rest(W, np.array([-1.0]), [1.0])
    assert modes == [0]
    _, _, modes = resolve_at_rest(W, np.array([-1.0]), [1.0], leaving=[0])
    assert modes == [-1] or modes == [1]


def test_resolution_at_one_instant_is_consistent():
    """Random buildings at rest under a ground step: the phase chosen at t = 0 obeys the law.

    Every element held stuck needs at most its static force (with the others at their
    kinetic forces if they slide), every element leaving accelerates in its sense.  Catches
    a resolution that forgets to re-solve once an element breaks loose (its force drops to
    the kinetic one and may break another).
    """
    import reference_building as R

    rng = np.random.default_rng(0)
    for _ in range(200):
        m = list(rng.uniform(1e5, 3e5, 3))
        k = list(rng.uniform(1e8, 4e8, 3))
        mu = rng.uniform(0.02, 0.1)
        dampers = [(j, f, f * rng.uniform(1, 2)) for j, f in enumerate(rng.uniform(1e4, 4e5, 3))]
        b = R._Building(m, k, 0.05, None, None, mu, mu * rng.uniform(1.0, 2.0), 0.0, dampers)
        q = v = np.zeros(4)
        ag = rng.uniform(-8, 8)
        ph, _ = R._resolve(b, 0.0, q, v, ag, set(b.active), set(), 1e-12)
        lam = R._lam(ph, q, v, ag)
        for i, e in enumerate(ph.stuck):
            assert abs(lam[i]) <= b.elements[e][2] * (1 + 1e-9)
        acc = R._acc(ph, q, v, ag)
        for e, s in ph.sig.items():
            assert s * (b.elements[e][0] @ acc) > 0


def test_several_elements_leave_at_one_instant():
    """A step of the ground: base and dampers all break loose at t = 0, consistently."""
    acc = np.full(40, 6.0)
    res = sliding_building_reference(MASSES, STIFF, 0.05, mu=0.05, mu_static=0.06,
                                     dampers=[(0, 1e5, 1.2e5), (1, 5e4, 5e4)], ground=(acc, 0.01))
    first = [(e, kind) for t, e, kind, _ in res["events"] if t == 0.0]
    assert {e for e, _ in first} == {0, 1, 2} and all(k == "stick_end" for _, k in first)
    assert abs(res["energy_residual"]) < 1e-10


def test_harmonic_ground_with_friction_balances_energy():
    res = sliding_building_reference([2e5, 2e5], [3e8, 3e8], 0.03, mu=0.1, mu_static=0.15,
                                     base_period=2.0, ground=HarmonicGround(0.1, 2 * math.pi),
                                     t_end=4.0)
    assert res["n_stick_starts"][0] >= 2
    assert abs(res["energy_residual"]) < 1e-10


def test_modal_damping_matrix_is_classical():
    """Ratios beta omega_r / 2 give C_s = beta K_s (stiffness-proportional storey dashpots)."""
    om, Phi, _, gamma, _ = fixed_base_modes(MASSES, STIFF, 0.0)
    beta = 0.003
    _, _, _, _, Cs = fixed_base_modes(MASSES, STIFF, beta * om / 2)
    K = shear_stiffness(STIFF)
    np.testing.assert_allclose(Cs, beta * K, rtol=0, atol=1e-12 * beta * np.max(K))
    np.testing.assert_allclose(Phi.T @ np.diag(MASSES) @ Phi, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(Phi @ gamma, np.ones(3), atol=1e-12)  # sum phi gamma = 1


def test_bad_building_is_refused():
    with pytest.raises(ValueError, match="positive"):
        fixed_base_modes([1.0, -1.0], [1.0, 1.0], 0.05)
    with pytest.raises(ValueError, match="length"):
        fixed_base_modes([1.0], [1.0, 1.0], 0.05)
    with pytest.raises(ValueError, match="damper"):
        sliding_building_reference([1.0], [1.0], dampers=[(1, 1.0, 1.0)], ground=([0.0], 0.1))
    with pytest.raises(ValueError, match="mu"):
        sliding_building_reference([1.0], [1.0], mu=0.1, mu_static=0.05, ground=([0.0], 0.1))
