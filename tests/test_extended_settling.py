"""The extended model is classified like the paper's (issue 24): settled adaptively on the
stroboscopic map over the common forcing period, with true provenance.

Independent truths: long `simulate` runs of the extended model (their stroboscopic
samples recur at the reported period and at no proper divisor that is a whole number
of forcing periods), and the multipliers of the map from central differences of
simulated maps.
"""

import math

import numpy as np
import pytest

from stickslip import ParameterError, System, attractors, classify, classify_batch, simulate

A, ETA = 10.0, 1 / 3
PROBES = [  # the probes: (Omega, model)
    (0.6, {"zeta": 0.05}), (0.09, {"zeta": 0.05}), (0.6, {"zeta": 0.2}),
    (0.09, {"zeta": 0.2}), (0.6, {"a_A": 1.0, "Omega_A": 0.6}),
    (0.6, {"a_A": 1.0, "Omega_A": 0.85}), (0.09, {"a_A": 1.0, "Omega_A": 0.6}),
]


def _strobe(Omega, model, x0, v0, n_transient, n_record):
    T = 2 * math.pi / Omega
    tr = simulate(A, Omega, ETA, (n_transient + n_record) * T + 1e-9 * T, x0=x0, v0=v0,
                  transient=n_transient * T - 1e-9 * T, strobe_phase=0.0, **model)
    return np.stack([tr.strobe["x"].values, tr.strobe["v"].values], axis=-1)[:n_record]


@pytest.mark.parametrize("Omega, model", PROBES)
def test_probes_are_settled_with_true_provenance(Omega, model):
    c = classify(A, Omega, ETA, **model)
    q = System(A, Omega, ETA, **model).common_period
    assert c.converged and c.settled_by in ("recurrence", "newton", "stuck_forever")
    assert c.periods_simulated >= 700 and c.events_simulated > 0
    assert c.period >= 1 and c.period % q == 0
    # a long independent run recurs at the reported period and at no proper divisor
    # that is a whole number of forcing periods
    S = _strobe(Omega, model, 0.0, 0.0, 3000, 4 * c.period + 1)
    thr = 1e-8 * (1 + np.abs(S).max())
    assert np.abs(S[c.period:] - S[:-c.period]).max() <= thr
    for d in range(q, c.period, q):
        if c.period % d == 0:
            assert np.abs(S[d:] - S[:-d]).max() > thr


def test_common_period_twelve_is_the_map():
    """Omega_A / Omega = 0.85 / 0.6 = 17/12: the forcing repeats after 12 base periods."""
    s = System(A, 0.6, ETA, a_A=1.0, Omega_A=0.85)
    assert s.common_period == 12 and s.kernel_kind == "extended"
    c = classify(s)
    assert c.period == 12
    # samples of the stored record are one common period apart
    assert np.all(np.diff(c.strobe["n"].values) == 12)


@pytest.mark.parametrize("Omega, model", [(0.6, {"zeta": 0.05}), (0.6, {"a_A": 1.0})])
def test_multipliers_are_those_of_the_simulated_map(Omega, model):
    c = classify(A, Omega, ETA, **model)
    assert c.period == 1
    y = np.array([c.strobe["x"].values[-1], c.strobe["v"].values[-1]])
    h, J = 1e-6, np.empty((2, 2))
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        plus = _strobe(Omega, model, *(y + e), 1, 1)[0]
        minus = _strobe(Omega, model, *(y - e), 1, 1)[0]
        J[:, k] = (plus - minus) / (2 * h)
    fd = np.sort_complex(np.linalg.eigvals(J))
    np.testing.assert_allclose(np.sort_complex(c.multipliers), fd, atol=1e-5)
    # the exponent of a recurrence-settled record is its finite-time estimate
    assert c.lyapunov == pytest.approx(math.log(np.abs(fd).max()), rel=0.02)


def test_incommensurate_support_is_classified_from_its_record_without_newton():
    s = System(A, 0.6, ETA, a_A=1.0, Omega_A=0.6 * math.sqrt(2))
    assert s.common_period == 0
    c = classify(s)
    assert c.settled_by != "newton"
    assert c.periods_simulated == 700  # one record: no continuation without a map
    assert np.isnan(c.multipliers).all() or c.period > 0


def test_system_and_keywords_give_the_same_answer_and_bad_input_is_refused():
    s = System(A, 0.09, ETA, zeta=0.05)
    a, b = classify(s), classify(A, 0.09, ETA, zeta=0.05)
    assert (a.response, a.period, a.settled_by, a.lyapunov) == \
        (b.response, b.period, b.settled_by, b.lyapunov)
    with pytest.raises(ParameterError, match="not both"):
        classify(s, 0.6, ETA)
    with pytest.raises(ParameterError, match="zeta"):
        System(A, 0.6, ETA, zeta=-1.0)
    with pytest.raises(ParameterError, match="Omega"):
        System(A, 0.0, ETA)
    with pytest.raises(ParameterError, match="real number"):
        System("ten", 0.6, ETA)
    with pytest.raises(AttributeError):
        s.a = 1.0  # immutable


def test_a_batch_of_mixed_forcing_periods_matches_single_points():
    Om_A = np.array([0.6, 0.85, 0.6 * math.sqrt(2)])
    ds = classify_batch(A, 0.6, ETA, a_A=1.0, Omega_A=Om_A)
    assert list(ds["Omega_A"].values) == list(Om_A)
    for k, oa in enumerate(Om_A):
        c = classify(A, 0.6, ETA, a_A=1.0, Omega_A=oa)
        assert int(ds["period"][k]) == c.period
        assert ds["settled_by"].attrs["flag_meanings"].split()[int(ds["settled_by"][k])] \
            == c.settled_by


def test_attractors_of_the_damped_model():
    """zeta = 0.05 at a point where the paper's model has endless sticking and the sliding
    cycle side by side: both persist, each reached from its own starts."""
    ds = attractors(System(1.5, 0.8, ETA, zeta=0.05), ics=([-4, 0, 4], [-4, 0, 4]))
    resp = set(ds["attractor_response"].values.tolist())
    assert resp == {0, 1}  # stick, slide
    assert (ds["basin"].values >= 0).all()
