"""A whole sample interval's energies from its phase's forms (``kernels/pwl/multi_forms``)
against independent integrals.

* The input ``-int a_g (Mass 1 . v)`` and damping ``int v^T C v`` over an interval, as
  forms of the start state, against adaptive quadrature (scipy ``quad``) of the same
  integrands on the flow ``expm(M s) y`` (scipy), for the stuck and the sliding phase of
  a 3-storey building on a friction base and for random start states;
* a run on a record takes its whole intervals by the forms (most of its steps), and
  its energy balance still closes.
"""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import expm

from stickslip.kernels.pwl import multi_contacts as MC
from stickslip.kernels.pwl import multi_forms as MF
from stickslip.kernels.pwl import multi_loop as ML
from stickslip.kernels.pwl import multi_observe as MO
from stickslip.solve.multi_run import run_multi_contact


def _system():
    """A 3-storey shear building on a base (dimensionless; q = (u_b, x_0, x_1, x_2))."""
    mass = np.array([0.25, 0.25, 0.25, 0.25])
    k = np.array([3.0, 2.5, 2.0])
    Ks = np.diag(k + np.concatenate((k[1:], [0.0]))) - np.diag(k[1:], 1) - np.diag(k[1:], -1)
    T = np.hstack((-np.ones((3, 1)), np.eye(3)))
    K = T.T @ Ks @ T
    K[0, 0] += 0.16
    C = T.T @ (0.02 * Ks + 0.01 * np.diag(mass[1:])) @ T
    C[0, 0] += 0.04
    G = np.eye(4)[:1]
    return mass, K, C, G, np.array([0.05]), np.array([0.07])


def _phase_matrix(sysm, ph):
    mass = sysm[0]
    N = mass.size
    d = 2 * N + 3
    agc, fb = ML._forcing_block(np.zeros(ML.N_FP))
    stuck = np.zeros(1, dtype=np.int64)
    n_s = MC.stuck_list(ph, sysm[6], stuck)
    M = np.zeros((d, d))
    lam = np.zeros((1, d))
    work = (np.zeros((1, 1)), np.zeros((1, N)), np.zeros((N, N)), np.zeros(N))
    assert MC.assemble_phase(sysm, agc, fb, ph, stuck, n_s, M, lam, work)
    return M, agc


@pytest.mark.parametrize("phase", [0, 1, -1], ids=["stuck", "sliding +", "sliding -"])
def test_the_forms_are_the_integrals_on_the_flow(phase):
    mass, K, C, G, fk, fs = _system()
    sysm = (mass, K, C, G, fk, fs, fs > 0, np.array([1.0]))
    ph = np.array([phase], dtype=np.int64)
    M, agc = _phase_matrix(sysm, ph)
    N = mass.size
    h = 0.2
    cache = MF.new_cache(N)
    slot = MF.phase_slot(cache, ph)
    MF.build_forms(cache, slot, M, h, sysm)
    assert cache[0][slot, 1] == MF.SLOT_BUILT
    rng = np.random.default_rng(7)
    for _ in range(4):
        y = np.concatenate((rng.normal(size=2 * N), rng.normal(size=2), [1.0]))
        if phase == 0:
            y[N] = 0.0  # the base at rest
        obs = np.zeros(MO.N_OBS)
        MF.interval_energies(cache[1], cache[2], slot, True, agc, y, obs)

        def v(s, y=y):
            return (expm(M * s) @ y)[N:2 * N]

        def a_g(s, y=y):
            return agc * (y[2 * N] + y[2 * N + 1] * s)  # the record's piece G0 + G1 s

        e_in = -quad(lambda s: a_g(s) * (mass @ v(s)), 0.0, h, epsabs=0, epsrel=1e-13)[0]
        e_d = quad(lambda s: v(s) @ C @ v(s), 0.0, h, epsabs=0, epsrel=1e-13)[0]
        assert obs[MO.OBS_E_IN] == pytest.approx(e_in, rel=1e-11, abs=1e-14)
        assert obs[MO.OBS_E_GROSS] == pytest.approx(abs(e_in), rel=1e-11, abs=1e-14)
        assert obs[MO.OBS_E_DAMP] == pytest.approx(e_d, rel=1e-11, abs=1e-14)


def test_a_phase_too_fast_for_the_interval_keeps_the_series():
    """|M| h above the series' step norm: the phase is never built."""
    mass, K, C, G, fk, fs = _system()
    sysm = (mass, K * 1e4, C, G, fk, fs, fs > 0, np.array([1.0]))
    ph = np.array([1], dtype=np.int64)
    M, _ = _phase_matrix(sysm, ph)
    cache = MF.new_cache(mass.size)
    slot = MF.phase_slot(cache, ph)
    MF.build_forms(cache, slot, M, 0.2, sysm)
    assert cache[0][slot, 1] == MF.SLOT_NEVER


def test_a_record_run_takes_its_whole_intervals_by_the_forms():
    mass, K, C, G, fk, fs = _system()
    rng = np.random.default_rng(3)
    acc = np.convolve(rng.normal(size=400), np.ones(5) / 5, "same") * 0.3
    run = run_multi_contact(mass, K, C, G, fk, fs, record=acc, h_rec=0.2, t_end=400.0)
    assert run.status_name == "ok" and run.rested and len(run.events) > 5
    assert run.n_form_steps > 0.5 * acc.size
    out = (run.energy_kinetic_final + run.energy_strain_final + run.energy_damping
           + run.energy_friction.sum() - run.energy_initial)
    assert abs(run.energy_input - out) <= 1e-10 * run.energy_gross
