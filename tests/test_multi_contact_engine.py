"""The multi-contact engine (``kernels/pwl/multi_loop``, ``solve/multi_run``) against
independent truths.

* the slow solve_ivp reference of the shear building on a friction base with friction
  dampers (``tests/reference_building.py``): event by event (times, contacts, kinds),
  peaks over continuous time, energies, for 1 to 3 storeys, a base alone, with storey
  dampers, several contacts leaving at one instant, a harmonic ground;
* the one-mass limit (one DOF, one contact) against today's single-block isolator
  (:func:`stickslip.isolator_response`, its own closed-form kernel);
* a base that never slides against the fixed-base building solved mode by mode
  (Nigam-Jennings, ``fixed_base_response``), and storeys locked by dampers that never
  slip against the single-block isolator of the total mass;
* zero friction under a harmonic ground against Naeim and Kelly's two-mass steady state;
* the friction law at one instant against the reference's enumeration and against a
  bounded minimisation (scipy);
* the energy balance ``E_in = E_kin + E_strain + E_damp + sum E_f`` to 1e-10 of the gross
  input in every run.

The building is made dimensionless as the tests' own helper does it (time 1/omega_1 of
the fixed-base building, mass the total, force ``M_tot g``); the reference runs in SI.
"""

import math

import numpy as np
import pytest
import reference_building as R
from law_instants import bounded_minimum, random_instant

from stickslip.model.params import ParameterError
from stickslip.solve.multi_run import run_multi_contact

G = 9.80665
MASSES = [2.0e5, 2.0e5, 1.5e5]
STIFF = [4.0e8, 3.5e8, 3.0e8]
KINDS = ("stick_start", "stick_end", "reversal")


def _synthetic(n=300, dt=0.01, seed=1, scale=3.0):
    rng = np.random.default_rng(seed)
    return np.convolve(rng.normal(size=n), np.ones(5) / 5, "same") * scale, dt


def _building(masses, stiffnesses, damping=0.05, base_mass=None, base_period=None, mu=0.05,
              mu_static=None, base_zeta=0.0, dampers=()):
    return R._Building(masses, stiffnesses, damping, base_mass, base_period, mu, mu_static,
                       base_zeta, dampers)


def _run(b, ground, **kw):
    """The engine on the reference's building ``b``: (run, SI scales of its peaks, w1).

    Quantities: u_b, the drifts, the absolute accelerations (base and floors), the base
    shear -- the reference's peaks, in its order.
    """
    w1, Mt, N = float(b.omega_fixed[0]), b.M_tot, b.N
    fk = np.array([e[1] for e in b.elements]) / (Mt * G)
    fs = np.array([e[2] for e in b.elements]) / (Mt * G)
    ms = b.mass[1:]
    Dq = np.vstack([np.eye(N)[0], b.D, np.zeros((N + 1, N))])
    Da = np.vstack([np.zeros((1 + b.n, N)), np.eye(N), np.concatenate(([0.0], ms)) / Mt])
    dg = np.concatenate((np.zeros(1 + b.n), np.ones(N), [ms.sum() / Mt]))
    outs = {"Dq": Dq, "Dv": np.zeros_like(Dq), "Da": Da, "dg": dg}
    if isinstance(ground, R.HarmonicGround):
        force = {"harmonic": (ground.amplitude * w1 ** 2 / G, ground.Omega / w1,
                              ground.phase)}
    else:
        acc, dt = ground
        force = {"record": np.asarray(acc) / G, "h_rec": w1 * dt}
    kw.setdefault("t_end", w1 * 300.0)
    for key in ("q0", "v0"):
        if key in kw:
            kw[key] = np.asarray(kw[key]) * (w1 * w1 / G if key == "q0" else w1 / G)
    if "sample_times" in kw:
        kw["sample_times"] = np.asarray(kw["sample_times"]) * w1
    run = run_multi_contact(b.mass / Mt, b.K / (Mt * w1 ** 2), b.C / (Mt * w1), b.Gall, fk,
                            fs, outputs=outs, **force, **kw)
    L = G / w1 ** 2
    scale = np.concatenate((np.full(1 + b.n, L), np.full(N, G), [Mt * G]))
    return run, scale, w1


def _ref_peaks(ref):
    return np.concatenate(([ref["peak_base_displacement"]], ref["peak_drift"],
                           ref["peak_floor_acceleration"], [ref["peak_base_shear"]]))


def _balance(run):
    """Input less everything it became, over the gross input."""
    out = (run.energy_kinetic_final + run.energy_strain_final + run.energy_damping
           + run.energy_friction.sum() - run.energy_initial)
    return (run.energy_input - out) / run.energy_gross


def _assert_events_agree(run, ref, w1, rtol=1e-9):
    ev = [(t, e, k) for t, e, k, _ in ref["events"] if k != "touch"]
    mine = [(float(t) / w1, int(e), KINDS[int(k)]) for t, e, k, _ in run.events]
    assert [x[1:] for x in mine] == [x[1:] for x in ev]
    t_ref = np.array([x[0] for x in ev])
    np.testing.assert_allclose([x[0] for x in mine], t_ref, rtol=rtol,
                               atol=rtol * max(1.0, float(np.max(t_ref, initial=0.0))))


def _assert_peaks_agree(b, run, scale, ref):
    """Peaks to 1e-9, drifts also to 1e-11 of the base's peak (the reference's absolute
    tolerance is a fraction of the largest displacement: a drift far smaller than the
    base's slide carries that error)."""
    pk, pr = run.peaks * scale, _ref_peaks(ref)
    nd = 1 + b.n
    np.testing.assert_allclose(pk[nd:], pr[nd:], rtol=1e-9)
    np.testing.assert_allclose(pk[:nd], pr[:nd], rtol=1e-9, atol=1e-11 * pr[0])


def _assert_agrees_with_reference(b, ref, run, scale, w1):
    assert run.status_name == "ok"
    _assert_events_agree(run, ref, w1)
    _assert_peaks_agree(b, run, scale, ref)
    J = b.M_tot * G * G / w1 ** 2
    assert run.energy_input * J == pytest.approx(ref["input_energy"], rel=1e-9)
    np.testing.assert_allclose(run.energy_friction * J, ref["friction_energy"], rtol=1e-9,
                               atol=1e-12 * ref["input_energy"])
    # the runs stop at different instants of the final ringing (each once its
    # certificate holds): what the dashpots took plus what is left is the same
    left = run.energy_damping + run.energy_kinetic_final + run.energy_strain_final
    left_ref = ref["damping_energy"] + ref["kinetic_energy"] + ref["strain_energy"]
    assert left * J == pytest.approx(left_ref, rel=1e-8)
    assert run.q[0] * G / w1 ** 2 == pytest.approx(ref["residual_base_displacement"],
                                                    rel=1e-9, abs=1e-12)
    np.testing.assert_array_equal(run.n_stick_starts, ref["n_stick_starts"])
    assert abs(_balance(run)) < 1e-10


# ------------------------------------------------------------- against the reference
FOUR_STOREY = ([2e5, 2e5, 1.8e5, 1.5e5], [4e8, 3.6e8, 3.2e8, 2.8e8])
FOUR_DAMPERS = {"mu": 0.05, "mu_static": 0.07, "base_period": 2.5,
                "dampers": [(0, 1.5e5, 2e5), (1, 1e5, 1.3e5), (2, 8e4, 8e4), (3, 5e4, 7e4)]}
CASES = [
    pytest.param([2.0e5], [3.0e8], {"mu": 0.05, "mu_static": 0.07, "base_period": 2.5,
                                    "base_zeta": 0.05}, id="1-storey"),
    pytest.param([2.0e5, 1.5e5], [3.5e8, 3.0e8], {"mu": 0.04, "base_period": 3.0},
                 id="2-storey-no-base-dashpot"),
    pytest.param(MASSES, STIFF, {"mu": 0.05, "mu_static": 0.08, "base_period": 2.5,
                                 "base_zeta": 0.05}, id="3-storey"),
    pytest.param(MASSES, STIFF, {"mu": 0.05, "dampers": [(0, 2e5, 3e5), (1, 1e5, 1e5)]},
                 id="flat-slider-two-dampers"),
    pytest.param(MASSES, STIFF, {"mu": 0.04, "mu_static": 0.06, "base_period": 3.0,
                                 "dampers": [(2, 5e4, 8e4)]}, id="top-damper"),
    # five contacts at rest at once: the active-set law here, the enumeration there
    pytest.param(*FOUR_STOREY, {**FOUR_DAMPERS, "record": (200, 2)},
                 id="4-storey-four-dampers"),
    # seed 1: a damper's slide end at t = 1.1203 s, a stick of 4 ms, a break: two zeros
    # of g . v within one of the reference's solver steps, found by its dense-output scan
    pytest.param(*FOUR_STOREY, {**FOUR_DAMPERS, "record": (200, 1), "hidden": 1},
                 id="4-storey-four-dampers-seed-1"),
]


@pytest.mark.parametrize("masses,stiff,kw", CASES)
def test_event_by_event_against_the_reference(masses, stiff, kw):
    kw = dict(kw)
    n, seed = kw.pop("record", (300, 1))
    hidden = kw.pop("hidden", 0)
    acc, dt = _synthetic(n, seed=seed)
    ref = R.sliding_building_reference(masses, stiff, 0.05, ground=(acc, dt), **kw)
    # seed 1's pair of zeros lies inside one solver step: the reference's scan finds it
    assert ref["n_hidden_zeros"] >= hidden
    b = _building(masses, stiff, 0.05, **kw)
    run, scale, w1 = _run(b, (acc, dt))
    assert run.rested and len(run.events) > 5
    _assert_agrees_with_reference(b, ref, run, scale, w1)


def test_the_reference_finds_two_zeros_within_one_solver_step():
    """The reference's dense-output scan against a closed form: on q'' = -q from (0, 1),
    ``g = c - cos(t - 1/2)`` (a linear form of (q, v)) dips below zero on
    ``|t - 1/2| < acos c``, inside one DOP853 step, positive at both its ends."""
    from scipy.integrate import solve_ivp

    c = 1.0 - 1e-4
    # cos(t - 1/2) = q sin(1/2) + v cos(1/2) for q = sin t, v = cos t
    cy = -np.array([[math.sin(0.5), math.cos(0.5)]])
    forms = (cy, np.zeros(1), np.array([c]), np.array([-math.inf]), np.array([1e-12]))

    def g(t, y):
        return cy[0] @ y + c

    g.terminal, g.direction = True, -1
    sol = solve_ivp(lambda t, y: np.array([y[1], -y[0]]), (0.0, 1.0), [0.0, 1.0],
                    method="DOP853", rtol=1e-12, atol=1e-14, events=g, dense_output=True)
    ts = sol.sol.ts
    i = np.searchsorted(ts, 0.5) - 1
    assert ts[i] < 0.5 - math.acos(c) and ts[i + 1] > 0.5 + math.acos(c)  # one step
    assert sol.status == 0  # solve_ivp's sign check misses both zeros
    hidden = R._hidden_exit(sol, forms, lambda t: np.zeros_like(t), 1.0, 12)
    assert hidden is not None and hidden[1] == 0
    assert hidden[0] == pytest.approx(0.5 - math.acos(c), abs=1e-10)
    # with the dip kept above zero (c raised past 1) nothing is found
    lifted = (cy, np.zeros(1), np.array([1.0 + 1e-6]), forms[3], forms[4])
    assert R._hidden_exit(sol, lifted, lambda t: np.zeros_like(t), 1.0, 12) is None


def test_several_contacts_leave_at_one_instant():
    """A ground step: the base and both dampers break loose together at t = 0."""
    acc = np.full(40, 6.0)
    kw = {"mu": 0.05, "mu_static": 0.06, "dampers": [(0, 1e5, 1.2e5), (1, 5e4, 5e4)]}
    ref = R.sliding_building_reference(MASSES, STIFF, 0.05, ground=(acc, 0.01), **kw)
    b = _building(MASSES, STIFF, 0.05, **kw)
    run, scale, w1 = _run(b, (acc, 0.01))
    first = run.events[run.events["t"] == 0.0]
    assert set(first["element"]) == {0, 1, 2} and np.all(first["kind"] == 1)
    _assert_agrees_with_reference(b, ref, run, scale, w1)


def test_the_phase_released_from_rest_is_the_references():
    """Random buildings released from rest under a ground step: the phase chosen at t = 0
    (every contact at rest resolved together) is the reference's."""
    rng = np.random.default_rng(0)
    n_moving = 0
    for _ in range(40):
        m = list(rng.uniform(1e5, 3e5, 3))
        k = list(rng.uniform(1e8, 4e8, 3))
        mu = float(rng.uniform(0.02, 0.1))
        dampers = [(j, f, f * rng.uniform(1, 2))
                   for j, f in enumerate(rng.uniform(1e4, 4e5, 3))]
        b = _building(m, k, 0.05, mu=mu, mu_static=mu * rng.uniform(1.0, 2.0),
                      dampers=dampers)
        ag = float(rng.uniform(-8, 8))
        ph, _ = R._resolve(b, 0.0, np.zeros(4), np.zeros(4), ag, set(b.active), set(), 1e-12)
        run, _, w1 = _run(b, (np.full(2, ag), 1e-3), t_end=1e-9, rest_certificate=False)
        at0 = run.events[run.events["t"] == 0.0]
        assert sorted(at0["element"]) == sorted(ph.sig)
        assert np.all(at0["kind"] == 1)
        n_moving += len(ph.sig)
    assert n_moving > 20  # the cases do exercise departures


def test_harmonic_ground_with_friction_against_the_reference():
    kw = {"mu": 0.1, "mu_static": 0.15, "base_period": 2.0}
    gr = R.HarmonicGround(0.1, 2 * math.pi)
    ref = R.sliding_building_reference([2e5, 2e5], [3e8, 3e8], 0.03, ground=gr, t_end=4.0,
                                       **kw)
    b = _building([2e5, 2e5], [3e8, 3e8], 0.03, **kw)
    run, scale, w1 = _run(b, gr, t_end=4.0 * float(b.omega_fixed[0]))
    assert not run.rested and run.t_end == pytest.approx(4.0 * w1, rel=1e-15)
    assert run.n_stick_starts[0] >= 2
    _assert_events_agree(run, ref, w1)
    _assert_peaks_agree(b, run, scale, ref)
    assert abs(_balance(run)) < 1e-10
    J = b.M_tot * G * G / w1 ** 2
    assert run.energy_damping * J == pytest.approx(ref["damping_energy"], rel=1e-9)


def test_histories_against_the_reference():
    kw = {"mu": 0.05, "base_period": 2.5, "dampers": [(1, 8e4, 1e5)]}
    acc, dt = _synthetic(200, seed=4)
    ref = R.sliding_building_reference(MASSES, STIFF, 0.05, ground=(acc, dt), dt_out=0.01,
                                       **kw)
    b = _building(MASSES, STIFF, 0.05, **kw)
    t = ref["time"]
    run, scale, w1 = _run(b, (acc, dt), sample_times=t)
    d = run.dense
    assert d["n_filled"] == t.size
    L = G / w1 ** 2
    np.testing.assert_allclose(d["q"][:, 0] * L, ref["base_displacement"], rtol=0,
                               atol=1e-9 * ref["peak_base_displacement"])
    drift = (d["q"][:, 1:] - d["q"][:, :-1]) * L
    np.testing.assert_allclose(drift.T, ref["drift"], rtol=0,
                               atol=1e-9 * np.max(ref["peak_drift"]))
    np.testing.assert_allclose(d["a_abs"].T * G, ref["floor_acceleration"], rtol=0,
                               atol=1e-9 * np.max(ref["peak_floor_acceleration"]))
    # the samples never exceed the continuous-time peaks
    assert np.all(np.abs(d["q"][:, 0]) <= run.peaks[0] * (1 + 1e-14))
    # a contact's force: within its bound stuck, the kinetic force sliding
    f_s = np.array([e[2] for e in b.elements]) / (b.M_tot * G)
    f_k = np.array([e[1] for e in b.elements]) / (b.M_tot * G)
    stuck = d["phase"] == 0
    assert np.all(np.abs(d["force"][stuck]) <= np.broadcast_to(f_s, stuck.shape)[stuck]
                  * (1 + 1e-9))
    sl = ~stuck
    np.testing.assert_array_equal(d["force"][sl], -(np.broadcast_to(f_k, sl.shape)
                                                    * d["phase"])[sl])


# ----------------------------------------------------------------------- limits
@pytest.fixture(scope="module")
def isolator_case():
    from stickslip import isolator_response
    from stickslip.records.io import Record

    acc, dt = _synthetic(400, seed=2, scale=4.0)
    return Record("synthetic", dt, acc), isolator_response


def _without_release(ev):
    """The events less a release at t = 0 (the reference's stick end; the isolator has
    none: it starts sliding)."""
    if ev[0]["t"] == 0.0:
        assert ev[0]["kind"] == 1
        return ev[1:]
    return ev


@pytest.mark.parametrize("period,mu,mu_static,zeta", [(2.0, 0.1, None, 0.05),
                                                      (3.0, 0.05, 0.08, 0.0),
                                                      (2.5, 0.04, 0.06, 0.1)])
def test_one_mass_is_the_single_block_isolator(isolator_case, period, mu, mu_static, zeta):
    """N = 1, one contact: x'' + 2 zeta x' + x = -A + f, |f| <= 1 stuck, eta sliding."""
    rec, isolator_response = isolator_case
    iso = isolator_response(rec, period, mu, mu_static, zeta)
    mu_s = mu if mu_static is None else mu_static
    om = 2 * math.pi / period
    a_u = mu_s * G
    x_u = a_u / om ** 2
    outs = {"Dq": [[1.0], [0.0]], "Dv": [[0.0], [0.0]], "Da": [[0.0], [1.0]], "dg": [0, 1.0]}
    run = run_multi_contact([1.0], [[1.0]], [[2 * zeta]], [[1.0]], [mu / mu_s], [1.0],
                            record=rec.acceleration / a_u, h_rec=om * rec.dt, t_end=1e4,
                            outputs=outs)
    assert run.status_name == "ok" and run.rested
    ev = _without_release(run.events)
    np.testing.assert_array_equal(ev["kind"], np.asarray(iso.event_kind))
    np.testing.assert_allclose(ev["t"] / om, np.asarray(iso.event_time), rtol=1e-12)
    np.testing.assert_allclose(ev["displacement"] * x_u,
                               np.asarray(iso.event_displacement), rtol=1e-12,
                               atol=1e-12 * float(iso.peak_displacement))
    assert run.peaks[0] * x_u == pytest.approx(float(iso.peak_displacement), rel=1e-12)
    assert run.peaks[1] * a_u == pytest.approx(float(iso.peak_total_acceleration), rel=1e-12)
    assert run.q[0] * x_u == pytest.approx(float(iso.residual_displacement), rel=1e-12)
    assert run.n_stick_starts[0] == int(iso.n_stick_starts)
    e_u = (om * x_u) ** 2
    assert run.energy_input * e_u == pytest.approx(float(iso.input_energy), rel=1e-10)
    assert run.energy_friction[0] * e_u == pytest.approx(float(iso.friction_energy),
                                                          rel=1e-12)
    assert abs(_balance(run)) < 1e-10


def test_a_base_that_never_slides_is_the_fixed_base_building():
    acc, dt = _synthetic(300)
    zeta = [0.05, 0.04, 0.03]
    fb = R.fixed_base_response(MASSES, STIFF, zeta, (acc, dt), dt_out=0.01)
    b = _building(MASSES, STIFF, zeta, mu=10.0, base_period=3.0, base_zeta=0.1)
    run, scale, w1 = _run(b, (acc, dt), sample_times=fb["time"])
    assert run.status_name == "ok" and run.rested and len(run.events) == 0
    pk = run.peaks * scale
    assert pk[0] < 1e-14
    np.testing.assert_allclose(pk[1:4], fb["peak_drift"], rtol=1e-9)
    np.testing.assert_allclose(pk[4:8], fb["peak_floor_acceleration"], rtol=1e-9)
    assert pk[8] == pytest.approx(fb["peak_base_shear"], rel=1e-9)
    q = run.dense["q"] * G / w1 ** 2
    np.testing.assert_allclose((q[:, 1:] - q[:, :-1]).T, fb["drift"], rtol=0,
                               atol=1e-9 * np.max(fb["peak_drift"]))
    assert np.all(run.energy_friction == 0.0)
    assert abs(_balance(run)) < 1e-10


@pytest.mark.parametrize("mu_static,slip", [(None, 1e12), (0.15, 1.0)])
def test_locked_storeys_are_the_single_block_isolator(mu_static, slip):
    """Every storey held by a damper that never slips: one block of the total mass.

    ``slip = 1`` N: a kinetic slip force far below the storey's force, a static one it
    never reaches (a stuck damper keeps its static bound when the base changes phase).
    """
    from stickslip import isolator_response
    from stickslip.records.io import Record

    acc, dt = _synthetic(300, seed=5, scale=4.0)
    iso = isolator_response(Record("synthetic", dt, acc), 2.0, 0.1, mu_static, 0.05)
    b = _building([1.0e5, 1.0e5], [2.0e8, 2.0e8], 0.05, mu=0.1, mu_static=mu_static,
                  base_period=2.0, base_zeta=0.05, dampers=[(0, slip, 1e12), (1, slip, 1e12)])
    run, scale, w1 = _run(b, (acc, dt))
    assert run.status_name == "ok" and run.rested
    pk = run.peaks * scale
    p = float(iso.peak_displacement)
    assert pk[0] == pytest.approx(p, rel=1e-12)
    assert run.q[0] * G / w1 ** 2 == pytest.approx(float(iso.residual_displacement),
                                                    rel=1e-12)
    assert np.max(pk[1:3]) < 1e-12 * p
    base = _without_release(run.events[run.events["element"] == 0])
    assert len(base) == len(run.events) - 1 == len(np.asarray(iso.event_kind))
    np.testing.assert_array_equal(base["kind"], np.asarray(iso.event_kind))
    np.testing.assert_allclose(base["t"] / w1, np.asarray(iso.event_time), rtol=1e-12)
    np.testing.assert_allclose(pk[3:6], float(iso.peak_total_acceleration), rtol=1e-12)
    assert abs(_balance(run)) < 1e-10


def test_zero_friction_is_the_linear_isolated_building():
    """mu = 0 on a spring and dashpot: Naeim and Kelly's two-mass steady state."""
    m_s, m_b = 3.0e5, 1.0e5
    k_s = m_s * (2 * math.pi / 0.4) ** 2
    Tb, zb, zs = 2.0, 0.1, 0.05
    k_b = (m_s + m_b) * (2 * math.pi / Tb) ** 2
    Om, amp = 2 * math.pi / 1.3, 0.05
    nk = R.two_mass_harmonic(m_s, k_s, zs, m_b, k_b, zb, Om, amp)
    ub, vb, ds, vds = nk["state"](0.0)
    T = 2 * math.pi / Om
    b = _building([m_s], [k_s], zs, base_mass=m_b, base_period=Tb, mu=0.0, base_zeta=zb)
    t = np.linspace(0.0, 3 * T, 151)
    w1 = float(b.omega_fixed[0])
    run, scale, _ = _run(b, R.HarmonicGround(amp, Om), q0=[ub, ub + ds], v0=[vb, vb + vds],
                         t_end=3 * T * w1, sample_times=t)
    assert len(run.events) == 0 and not run.rested
    q = run.dense["q"] * G / w1 ** 2
    ub_t, _, ds_t, _ = nk["state"](t)
    np.testing.assert_allclose(q[:, 0], ub_t, rtol=0, atol=1e-10 * nk["base_amplitude"])
    np.testing.assert_allclose(q[:, 1] - q[:, 0], ds_t, rtol=0,
                               atol=1e-10 * nk["drift_amplitude"])
    pk = run.peaks * scale
    assert pk[0] == pytest.approx(nk["base_amplitude"], rel=1e-10)
    assert pk[1] == pytest.approx(nk["drift_amplitude"], rel=1e-10)
    assert abs(_balance(run)) < 1e-10


def test_rest_for_good_holds_when_the_run_goes_on():
    """The certificate's promise, checked by running on with every event searched: no
    later transition, no later peak, and the same history after the rest (the free
    flow of the all-stuck phase) as the run that stopped there."""
    acc, dt = _synthetic(300)
    b = _building(MASSES, STIFF, 0.05, mu=0.05, base_period=2.5,
                  dampers=[(0, 1.5e5, 2e5), (2, 4e4, 5e4)])
    w1 = float(b.omega_fixed[0])
    rest, _, _ = _run(b, (acc, dt))
    assert rest.rested and rest.t_rest >= 3.0 * w1
    t_on = rest.t_rest + 40.0
    # the last sample a little inside t_on: times * w1 must not pass t_end by an ulp
    times = np.linspace(rest.t_rest - 5.0, t_on - 1e-9, 400) / w1
    rest, _, _ = _run(b, (acc, dt), sample_times=times)
    on, _, _ = _run(b, (acc, dt), t_end=t_on, rest_certificate=False, sample_times=times)
    assert not on.rested and on.t_end == pytest.approx(t_on, rel=1e-15)
    assert len(on.events) == len(rest.events) and on.n_transitions == rest.n_transitions
    np.testing.assert_array_equal(on.events["t"], rest.events["t"])
    assert np.all(on.peaks <= rest.peaks * (1 + 1e-12) + 1e-12 * np.max(rest.peaks))
    assert rest.dense["n_filled"] == times.size == on.dense["n_filled"]
    for key in ("q", "v", "a_abs", "force"):
        scale = np.max(np.abs(on.dense[key]))
        np.testing.assert_allclose(rest.dense[key], on.dense[key], rtol=0, atol=1e-12 * scale)
    np.testing.assert_array_equal(rest.dense["phase"][times * w1 > rest.t_rest], 0.0)
    assert abs(_balance(on)) < 1e-10


@pytest.mark.parametrize("kw", [
    {"mu": 0.05, "mu_static": 0.08, "base_period": 2.5, "base_zeta": 0.05},
    {"mu": 0.05, "dampers": [(0, 2e5, 3e5), (1, 1e5, 1e5)]},
])
def test_the_peak_walk_agrees_with_monitor_rows(kw):
    """Extrema inside a step two ways: a root walk on each step's rate polynomial, or
    monitor rows whose zeros end the step (and re-form the series there)."""
    acc, dt = _synthetic(300)
    b = _building(MASSES, STIFF, 0.05, **kw)
    walk, _, _ = _run(b, (acc, dt))
    mon, _, _ = _run(b, (acc, dt), peak_method="monitor")
    assert walk.status_name == mon.status_name == "ok"
    np.testing.assert_allclose(mon.peaks, walk.peaks, rtol=1e-12)
    np.testing.assert_array_equal(mon.events["kind"], walk.events["kind"])
    np.testing.assert_allclose(mon.events["t"], walk.events["t"], rtol=1e-12)
    assert mon.n_extrema >= walk.n_extrema > 0 and mon.n_steps > walk.n_steps
    assert abs(_balance(mon)) < 1e-10


def test_a_frictionless_base_never_rests():
    acc, dt = _synthetic(100)
    b = _building(MASSES, STIFF, 0.05, mu=0.0, base_period=2.0, base_zeta=0.1,
                  dampers=[(0, 5e4, 6e4)])
    w1 = float(b.omega_fixed[0])
    run, _, _ = _run(b, (acc, dt), t_end=5.0 * w1)
    assert run.status_name == "ok" and not run.rested
    assert run.t_end == pytest.approx(5.0 * w1, rel=1e-15)
    assert abs(_balance(run)) < 1e-10


# ---------------------------------------------------------------- the law at rest
def test_the_law_at_rest_is_the_references_and_the_bounded_minimum():
    from stickslip.kernels.pwl.multi_contacts import LAW_OK, resolve_at_rest

    rng = np.random.default_rng(3)
    for trial in range(60):
        k, W, a_free, b = random_instant(rng, 5)
        leaving = rng.random(k) < 0.3 if trial % 2 else np.zeros(k, bool)
        f, a, modes = np.zeros(k), np.zeros(k), np.zeros(k, dtype=np.int64)
        assert resolve_at_rest(W, a_free, b, leaving, k, f, a, modes) == LAW_OK
        f_r, a_r, modes_r = R.resolve_at_rest(W, a_free, b, np.nonzero(leaving)[0])
        assert list(modes) == list(modes_r)
        np.testing.assert_allclose(f, f_r, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(f, bounded_minimum(W, a_free, b), atol=1e-6)


def test_a_falling_row_with_a_rounding_curvature_has_no_false_exit():
    """A stuck contact's F_s - lambda falling linearly, its curvature at rounding level
    (the projection P of a stiff phase): no zero before p / |p'| (the step bound's root
    once cancelled to 0, and the walk reported an exit at the step's end)."""
    from stickslip.kernels.pwl import flow as F

    g = np.array([1.31960674e-01, -2.27770264e-01, -6.26879636e-19])
    h = 0.23150959276833816
    _, _, b2, b3 = F.majorant(g, 3, h)
    out, s = F.first_exit(g, 3, 0.0, h, b2, b3, False, 1e-13, 64 * F.EPS * 0.36)
    assert out == F.NO_EXIT and s == h
    out, s = F.first_exit(g, 3, 0.0, 1.0, b2, b3, False, 1e-13, 64 * F.EPS * 0.36)
    assert out == F.EXIT and s == pytest.approx(-g[0] / g[1], rel=1e-12)


def test_the_law_for_many_contacts_is_the_enumerations():
    """Above MAX_ENUMERATED the law is the QP's solution by an active-set method,
    checked against the law's conditions: the same outcome as the enumeration (and as
    scipy's bounded minimum) on random instants of up to 8 contacts."""
    from stickslip.kernels.pwl import multi_contacts as MC

    rng = np.random.default_rng(7)
    n_departing = 0
    for trial in range(80):
        k, W, a_free, b = random_instant(rng, 8)
        leaving = rng.random(k) < 0.3 if trial % 2 else np.zeros(k, bool)
        f, a, modes = np.zeros(k), np.zeros(k), np.zeros(k, dtype=np.int64)
        assert MC.resolve_at_rest(W, a_free, b, leaving, k, f, a, modes) == MC.LAW_OK
        f2, a2, modes2 = np.zeros(k), np.zeros(k), np.zeros(k, dtype=np.int64)
        ws = (np.zeros((k, k)), np.zeros(k), np.zeros(k, dtype=np.int64),
              np.zeros(k, dtype=np.int64))
        tol = 1e-11 * max(np.max(np.abs(a_free)), np.max(np.abs(W) * b))
        out = MC._resolve_by_active_set(W, a_free, b, leaving, k, tol, f2, a2, modes2, *ws)
        assert out == MC.LAW_OK
        assert list(modes2) == list(modes)
        np.testing.assert_allclose(f2, f, rtol=1e-12, atol=1e-12)
        n_departing += int(np.count_nonzero(modes))
    assert n_departing > 50


# -------------------------------------------------------------------- bad input
@pytest.mark.parametrize("change,name", [
    ({"mass": [1.0, -1.0]}, "mass"),
    ({"K": [[1.0, 0.5], [0.0, 1.0]]}, "K"),
    ({"C": np.eye(3)}, "C"),
    ({"G": [[1.0, 0.0], [2.0, 0.0]]}, "G"),
    ({"f_kin": [0.2, -0.1]}, "f_kin"),
    ({"f_static": [0.1, 0.3]}, "f_static"),
    ({"h_rec": 0.0}, "h_rec"),
    ({"t_end": -1.0}, "t_end"),
    ({"record": None}, "record"),
    ({"harmonic": (1.0, 1.0, 0.0)}, "harmonic"),
    ({"sample_times": [0.5, 0.2]}, "sample_times"),
    ({"outputs": {"Dq": np.zeros((1, 3))}}, "outputs"),
])
def test_bad_input_is_one_line_naming_it(change, name):
    kw = {"mass": [1.0, 0.5], "K": [[2.0, -1.0], [-1.0, 1.0]], "C": np.zeros((2, 2)),
          "G": [[1.0, 0.0], [-1.0, 1.0]], "f_kin": [0.2, 0.1], "f_static": [0.3, 0.2],
          "record": np.ones(10), "h_rec": 0.1, "t_end": 10.0}
    kw.update(change)
    args = [kw.pop(k) for k in ("mass", "K", "C", "G", "f_kin", "f_static")]
    with pytest.raises(ParameterError) as err:
        run_multi_contact(*args, **kw)
    msg = str(err.value)
    assert "\n" not in msg and name in msg


# --------------------------------------------------------------------- El Centro
@pytest.mark.slow
@pytest.mark.parametrize("kw", [
    {"mu": 0.05, "mu_static": 0.07, "base_period": 2.5, "base_zeta": 0.05},
    {"mu": 0.04, "base_period": 3.0, "dampers": [(0, 1.5e5, 2e5), (2, 4e4, 5e4)]},
])
def test_el_centro_against_the_reference(kw):
    from stickslip import read_record

    rec = read_record("el_centro")
    acc, dt = rec.acceleration, rec.dt  # the whole record: ~20 s of the reference each
    ref = R.sliding_building_reference(MASSES, STIFF, 0.05, ground=(acc, dt), **kw)
    b = _building(MASSES, STIFF, 0.05, **kw)
    run, scale, w1 = _run(b, (acc, dt))
    assert run.rested
    _assert_agrees_with_reference(b, ref, run, scale, w1)
