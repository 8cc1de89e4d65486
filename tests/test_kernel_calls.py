"""One kernel pass per call, and validation that costs what a scalar check costs.

A call of :func:`stickslip.simulate` runs its kernel once, whatever the model and the
outputs (the event buffers grow inside the kernel, they are not rerun larger); the
classifier's records run one batch kernel per block.  Scalars in range are checked
with plain float comparisons, never through the array path, and every refusal says
what it said before, word for word, for scalars and arrays alike.
"""

import math

import numpy as np
import pytest

from stickslip import ParameterError, System, simulate
from stickslip.kernels import damped_engine as kern
from stickslip.kernels import engine as eng
from stickslip.model import params
from stickslip.model.params import (validate_extended, validate_finite, validate_model,
                                    validate_phase, validate_positive)

A, ETA = 10.0, 1 / 3
MODELS = {"paper": {}, "zeta": {"zeta": 0.05},
          "zeta, a_A": {"zeta": 0.05, "a_A": 1.0, "Omega_A": 0.6}}
OUTPUTS = {"events": {"outputs": ("events",)},
           "slide ends": {"outputs": ("events", "slide_ends")},
           "strobe": {"strobe_phase": 0.3},
           "dense": {"dt": 0.5},
           "nothing": {"outputs": ()}}


class _Counter:
    """A kernel entry point that counts its calls from Python."""

    def __init__(self, kernel):
        self.kernel, self.calls = kernel, 0

    def __call__(self, *args):
        self.calls += 1
        return self.kernel(*args)


@pytest.fixture
def counted(monkeypatch):
    """The two single-point kernels, counted (compiled before they are replaced)."""
    simulate(A, 0.6, ETA, 1.0)
    simulate(A, 0.6, ETA, 1.0, zeta=0.05)
    paper, ext = _Counter(eng.run_point), _Counter(kern.run_point_ext)
    monkeypatch.setattr(eng, "run_point", paper)
    monkeypatch.setattr(kern, "run_point_ext", ext)
    return paper, ext


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("out", OUTPUTS)
def test_simulate_runs_its_kernel_once(counted, model, out):
    """3000 events at Omega = 0.6 (the old extended path reran past 1024 of them)."""
    paper, ext = counted
    tr = simulate(A, 0.6, ETA, 1500 * 2 * math.pi / 0.6, **MODELS[model], **OUTPUTS[out])
    assert tr.n_events > 2048
    assert (paper.calls, ext.calls) == ((1, 0) if model == "paper" else (0, 1))
    if "events" in OUTPUTS[out].get("outputs", ("events",)):
        assert tr.events.size == tr.n_events  # every event stored, none lost to a buffer


def test_simulate_extended_runs_its_kernel_once(counted):
    from stickslip.damped import simulate_extended

    paper, ext = counted
    tr = simulate_extended(A, 0.6, ETA, 1500 * 2 * math.pi / 0.6,
                           outputs=("events", "slide_ends"))
    assert tr.events.size == tr.n_events > 2048
    assert (paper.calls, ext.calls) == (0, 1)


def _ext_run(cap, max_store, t_end=4000.0, om=0.09):
    """The extended kernel from rest with event buffers of ``cap`` rows (zeta = 0.05)."""
    win = eng.Window(*eng.wrap_phase(om * t_end), 0, 0.0, 0.0)
    final = np.zeros(eng.N_FINAL)
    res = kern.run_point_ext(A, om, ETA, 0.05, 0.0, om, 0.0, 0.0, 0.0, 0.0, 0.0, win.k_end,
                             win.th_end, 0, 0.0, 1e-13, 10**6, max_store, np.zeros((cap, 4)),
                             np.zeros((cap, 3)), 0.0, np.zeros((0, 2)), np.zeros(0),
                             np.zeros((0, 3)), final, np.zeros((0, 2, 2)), np.zeros((0, 3)))
    return res, final


def test_extended_buffers_grow_inside_one_pass():
    """Buffers of 3 rows doubled in the kernel hold exactly a roomy run's events."""
    (st, n_ev, n_se, _, _, ev, se), fin = _ext_run(4096, 10**6)
    assert st == eng.RUN_OK and 40 < n_ev < 4096 and 0 < n_se < n_ev
    (st2, n_ev2, n_se2, _, _, ev2, se2), fin2 = _ext_run(3, 10**6)
    assert (st2, n_ev2, n_se2) == (st, n_ev, n_se)
    assert ev2.shape[0] >= n_ev and se2.shape[0] >= n_se  # grown
    assert np.array_equal(ev2[:n_ev], ev[:n_ev]) and np.array_equal(se2[:n_se], se[:n_se])
    assert np.array_equal(fin2, fin)
    # up to max_store rows only; the rest is counted, not stored
    (st3, n_ev3, n_se3, _, _, ev3, se3), _ = _ext_run(3, 20)
    assert (n_ev3, n_se3) == (n_ev, n_se) and ev3.shape[0] == se3.shape[0] == 20
    assert np.array_equal(ev3, ev[:20])
    # max_store no larger than the buffers (the batch kernels): no growth at all
    (_, n_ev4, _, _, _, ev4, _), _ = _ext_run(3, 0)
    assert n_ev4 == n_ev and ev4.shape[0] == 3 and np.array_equal(ev4, ev[:3])


@pytest.mark.parametrize("model", MODELS)
def test_stored_event_limit_is_the_same_for_both_models(model):
    """More events in the window than max_stored_events: refused, whatever the model."""
    with pytest.raises(Exception, match="exceed max_stored_events=10"):
        simulate(A, 0.6, ETA, 40 * 2 * math.pi / 0.6, max_stored_events=10, **MODELS[model])
    tr = simulate(A, 0.6, ETA, 40 * 2 * math.pi / 0.6, max_stored_events=80, **MODELS[model])
    assert tr.events.size == 80


def test_classifier_records_run_one_batch_kernel_per_block(monkeypatch):
    """Each record block of the classifier is one pass of the batch kernel."""
    from stickslip import classify
    from stickslip.solve import strobe_map

    classify(A, 0.6, ETA, zeta=0.05, n_transient=5, n_record=8)  # compiled first
    kernels = {}
    for name in ("run_batch_ext", "run_batch_ext_serial"):
        kernels[name] = _Counter(getattr(kern, name))
        monkeypatch.setattr(kern, name, kernels[name])
    sweeps = []
    sweep = strobe_map.StrobeMap.sweep

    def counted_sweep(self, *args, **kw):
        sweeps.append(1)
        return sweep(self, *args, **kw)

    monkeypatch.setattr(strobe_map.StrobeMap, "sweep", counted_sweep)
    res = classify(A, 0.6, ETA, zeta=0.05, n_transient=20, n_record=16)
    assert len(sweeps) >= 1
    assert sum(k.calls for k in kernels.values()) == len(sweeps)
    assert res.converged and res.period == 1  # the damped sliding cycle


# -- validation --------------------------------------------------------------------

#: Each refusal as the user reads it, word for word: (call, message).
MESSAGES = [
    (lambda: validate_model(-1.0, 0.6, 0.5),
     "a (dimensionless base amplitude A/x_s) must be >= 0, got -1.0"),
    (lambda: validate_model(1.0, 0.0, 0.5),
     "Omega (frequency ratio omega_b/omega) must be > 0, got 0.0"),
    (lambda: validate_model(1.0, 0.6, 1.5),
     "eta (kinetic/static friction ratio F_k/F_s) must lie in [0, 1], got 1.5"),
    (lambda: validate_model(float("nan"), 0.6, 0.5), "a must be finite, got nan"),
    (lambda: validate_model(1.0, float("inf"), 0.5), "Omega must be finite, got inf"),
    (lambda: validate_model("x", 0.6, 0.5), "a must be a real number, got 'x'"),
    (lambda: validate_extended(-0.1, 0.0, 0.6, 0.0),
     "zeta (damping ratio c/(2 sqrt(k m))) must be >= 0, got -0.1"),
    (lambda: validate_extended(0.0, -1.0, 0.6, 0.0),
     "a_A (spring support amplitude A_A/x_s) must be >= 0, got -1.0"),
    (lambda: validate_extended(0.0, 1.0, 0.0, 0.0),
     "Omega_A (spring support frequency ratio omega_A/omega) must be > 0, got 0.0"),
    (lambda: validate_extended(0.0, 1.0, 1.0 + 1e-7, 0.0),
     "Omega_A must stay 1e-6 away from 1 (undamped resonance of the spring support) when "
     "zeta = 0 and a_A > 0, got Omega_A=1.0000001"),
    (lambda: validate_extended(0.0, 0.0, 0.6, 7.0),
     "phi_A (spring support phase at tau = 0) must lie in [0, 2 pi), got 7.0"),
    (lambda: validate_phase("phase0", -0.5),
     "phase0 (forcing phase at tau = 0) must lie in [0, 2 pi), got -0.5"),
    (lambda: validate_positive("t_end", 0.0), "t_end must be > 0, got 0.0"),
    (lambda: validate_positive("transient", -1, allow_zero=True),
     "transient must be >= 0, got -1"),
    (lambda: validate_positive("dt", float("inf")), "dt must be finite, got inf"),
    (lambda: validate_positive("dt", [1.0, 2.0]), "dt must be a scalar, got [1.0, 2.0]"),
    (lambda: validate_finite("x0", float("nan")), "x0 must be finite, got nan"),
    (lambda: validate_finite("x0", np.array([1.0])), "x0 must be a scalar, got array([1.])"),
    (lambda: validate_model(np.array([1.0, -2.0]), 0.6, 0.5),
     "a (dimensionless base amplitude A/x_s) must be >= 0, got array([ 1., -2.])"),
    (lambda: validate_model(1.0, np.array([0.6, np.nan]), 0.5),
     "Omega must be finite, got array([0.6, nan])"),
    (lambda: validate_extended(np.array([0.0, 0.0]), 1.0, np.array([0.5, 1.0]), 0.0),
     "Omega_A must stay 1e-6 away from 1 (undamped resonance of the spring support) when "
     "zeta = 0 and a_A > 0, got Omega_A=array([0.5, 1. ])"),
    (lambda: validate_phase("phi_A", np.array([0.0, 6.3])),
     "phi_A (forcing phase at tau = 0) must lie in [0, 2 pi), got array([0. , 6.3])"),
    (lambda: System(10.0, 0.6, 2.0),
     "eta (kinetic/static friction ratio F_k/F_s) must lie in [0, 1], got 2.0"),
    (lambda: System(10.0, 0.6, 0.5, zeta=-1),
     "zeta (damping ratio c/(2 sqrt(k m))) must be >= 0, got -1.0"),
    (lambda: System(10.0, 0.6, 0.5, a_A=1.0, Omega_A=1.0),
     "Omega_A must stay 1e-6 away from 1 (undamped resonance of the spring support) when "
     "zeta = 0 and a_A > 0, got Omega_A=1.0"),
    (lambda: System(10.0, 0.6, 0.5, phi_A=2 * math.pi),
     "phi_A (spring support phase at tau = 0) must lie in [0, 2 pi), got 6.283185307179586"),
    (lambda: System(10.0, float("nan"), 0.5), "Omega must be finite, got nan"),
    (lambda: System(10.0, 0.6, None), "eta must be a real number, got None"),
    (lambda: simulate(A, 0.6, ETA, -1.0), "t_end must be > 0, got -1.0"),
    (lambda: simulate(A, 0.6, ETA, 1.0, phase0=2 * math.pi),
     "phase0 (forcing phase at tau = 0) must lie in [0, 2 pi), got 6.283185307179586"),
]


@pytest.mark.parametrize("call,message", MESSAGES, ids=[m[:40] for _, m in MESSAGES])
def test_refusals_say_what_they_said(call, message):
    with pytest.raises(ParameterError) as exc:
        call()
    assert str(exc.value) == message


#: In-range and out-of-range values of each extended parameter (scalar fast path).
EXT_VALUES = {
    "zeta": [-1e-300, -0.0, 0.0, 5e-324, 0.05, 3, float("nan"), float("inf")],
    "a_A": [-1.0, -0.0, 0.0, 1, 2.5, float("nan"), -float("inf")],
    "Omega_A": [-1.0, 0.0, 5e-324, 0.6, 1.0, 1.0 - 4e-7, 1.0 + 6e-7, 1.5, float("nan")],
    "phi_A": [-1e-300, -0.0, 0.0, 3.0, 2 * math.pi, math.nextafter(2 * math.pi, 0), 7,
              float("nan")],
}


@pytest.mark.parametrize("name", EXT_VALUES)
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_extended_fast_path_refuses_exactly_what_the_array_path_refuses(name, zeta):
    """Scalars (plain comparisons) and one-element arrays (the array path): one verdict,
    one message; a System says the same."""
    base = {"zeta": zeta, "a_A": 1.0, "Omega_A": 0.6, "phi_A": 0.0}

    def verdict(call):
        try:
            call()
        except ParameterError as exc:
            return str(exc).rsplit(", got", 1)[0]  # the message less the value's repr
        return "ok"

    for v in EXT_VALUES[name]:
        args = dict(base, **{name: v})
        arr = dict(base, **{name: np.array([v])})
        scalar = verdict(lambda: validate_extended(*args.values()))
        assert scalar == verdict(lambda: validate_extended(*arr.values())), (name, v)
        assert verdict(lambda: System(1.0, 0.6, 0.5, **args)) == scalar, (name, v)
    for v in EXT_VALUES[name]:
        args = dict(base, **{name: v})
        assert (verdict(lambda: validate_extended(*args.values())) == "ok") == (
            math.isfinite(v) and _in_range(**args)), (name, v)


def _in_range(zeta, a_A, Omega_A, phi_A):
    """The ranges of docs/physics.md, written out independently."""
    resonant = zeta == 0 and a_A > 0 and abs(Omega_A - 1.0) < 5e-7
    return (zeta >= 0 and a_A >= 0 and Omega_A > 0 and 0 <= phi_A < 2 * math.pi
            and not resonant)


def test_scalars_in_range_never_take_the_array_path(monkeypatch):
    """The common call checks floats only: no array is built, no reduction runs."""
    def boom(*args, **kw):
        raise AssertionError("the array path ran for scalars in range")

    monkeypatch.setattr(params, "_as_array", boom)
    monkeypatch.setattr(params, "_refuse", boom)
    s = System(10.0, np.float64(0.6), 1 / 3, zeta=0.05, a_A=1, Omega_A=0.6, phi_A=1.0)
    assert (s.a, s.Omega, s.eta, s.zeta, s.a_A, s.Omega_A) == (10.0, 0.6, 1 / 3, 0.05, 1.0,
                                                                0.6)
    validate_model(10, 0.6, True)
    validate_extended(0.0, 0.0, 0.6, 0.0)
    assert validate_positive("t_end", 3) == 3.0 and validate_finite("x0", -2.0) == -2.0
    assert float(validate_phase("phase0", 1.0)) == 1.0
    simulate(A, 0.6, ETA, 1.0)
    simulate(A, 0.6, ETA, 1.0, zeta=0.05, strobe_phase=0.5, dt=0.25)
    with pytest.raises(AssertionError):  # arrays still go through it
        validate_model(np.array([1.0]), 0.6, 0.5)
