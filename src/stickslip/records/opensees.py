"""OpenSees, the peer earthquake engineers use, on the friction isolator (issue 25).

:func:`opensees_isolator_response` runs the model an earthquake engineer would build
in OpenSees (openseespy) for the isolator configuration of
:func:`stickslip.isolator_response` at ``mu_static = mu`` (classical Coulomb):

* ``model="ElasticPP"``: one ``zeroLength`` element, direction 1, holding the
  isolator spring (``Elastic``, k = m omega^2) and the friction analogue
  (``ElasticPP``: initial stiffness ``k_init = k_init_factor * k``, yield force
  ``mu m g``, i.e. an elastic pre-slip of ``mu m g / k_init = x_s / k_init_factor``);
  a ``Viscous`` dashpot (c = 2 zeta m omega) when ``zeta > 0``;
* ``model="flatSlider"``: a 2-d ``flatSliderBearing`` with ``Coulomb`` friction
  (``mu``, normal force from a static gravity load ``m g`` through a stiff axial
  material, initial stiffness ``k_init``) beside a ``zeroLength`` spring (and dashpot).

Both: unit mass, ``UniformExcitation`` with a ``Path`` series (the acceleration linear
between samples, the exact solver's convention), 10 s (``extra_time``) of zero ground
motion after the record, ``Newmark`` average acceleration (gamma = 1/2, beta = 1/4),
``NormDispIncr`` and ``Newton``.  When Newton fails on a step, the fallbacks a user
would try, in order: ``ModifiedNewton``, ``KrylovNewton``, then the step halved (two
half steps, each with the same chain, down to ``max_halvings`` levels).  Every
fallback used is counted in the result and logged (logger ``stickslip.records.
opensees``, level INFO).  OpenSees' own output goes to a log file (appended to one
temporary file per process unless ``log_path`` is given), never to a device node.

openseespy is imported only when a run is asked for; it is in the ``[peers]`` extra
(``pip install 'stickslip[peers]'``) and needs the system's BLAS/LAPACK (Debian:
``apt-get install libblas3 liblapack3``).  OpenSees keeps one global model per
process: calls are not thread-safe.
"""

from __future__ import annotations

import logging
import math
import os
import tempfile
import time
from dataclasses import dataclass, field

import numpy as np

from stickslip.model.params import ParameterError

from .io import G_STANDARD
from .response import _check_real as _real
from .response import as_record

__all__ = ["opensees_isolator_response", "OpenSeesResult", "OpenSeesError",
           "import_opensees", "MODELS"]

MODELS = ("ElasticPP", "flatSlider")
FALLBACKS = ("ModifiedNewton", "KrylovNewton", "halved_step")
log = logging.getLogger(__name__)


class OpenSeesError(RuntimeError):
    """An OpenSees run that failed on a step even after every fallback."""


def import_opensees():
    """``openseespy.opensees``, or an ImportError that says how to install it."""
    try:
        import openseespy.opensees as ops
    except ImportError as exc:  # not installed, or its shared libraries are missing
        raise ImportError(
            "the OpenSees peer needs openseespy: pip install 'stickslip[peers]' "
            "(on Debian it also needs the system BLAS/LAPACK: apt-get install libblas3 "
            f"liblapack3); import failed with: {exc}") from exc
    return ops


@dataclass
class OpenSeesResult:
    """One OpenSees run (SI units, unit mass).

    ``peak_displacement`` is the largest ``|u|`` over the analysis steps,
    ``residual_displacement`` ``u`` at the last step (``extra_time`` after the
    record), ``peak_total_acceleration`` the largest ``|u'' + a_g|`` over the steps.
    ``wall_time`` (s) is the transient analysis alone (model building and the gravity
    step excluded), ``cpu_time`` the process's CPU time over it (less sensitive to a
    loaded machine).  ``n_failed_steps`` counts the steps on which Newton failed (each
    then solved by a fallback); ``fallbacks`` how often each fallback solved a step
    (``halved_step``: halvings made).
    """

    peak_displacement: float
    residual_displacement: float
    peak_total_acceleration: float
    wall_time: float
    cpu_time: float
    n_failed_steps: int
    n_steps: int
    dt_analysis: float
    k_init: float
    model: str
    fallbacks: dict = field(default_factory=dict)
    log_path: str = ""

    def as_dict(self):
        return dict(self.__dict__)


_LOG = []


def _default_log():
    """One temporary log file per process, appended to by every run."""
    if not _LOG:
        fd, path = tempfile.mkstemp(prefix="stickslip-opensees-", suffix=".log")
        os.close(fd)
        _LOG.append(path)
    return _LOG[0]



def _build_elasticpp(ops, k, c, fy, ki):
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    ops.node(1, 0.0)
    ops.node(2, 0.0)
    ops.fix(1, 1)
    ops.mass(2, 1.0)
    ops.uniaxialMaterial("Elastic", 1, k)
    ops.uniaxialMaterial("ElasticPP", 2, ki, fy / ki)
    mats = [1, 2]
    if c > 0:
        ops.uniaxialMaterial("Viscous", 3, c, 1.0)
        mats.append(3)
    ops.element("zeroLength", 1, 1, 2, "-mat", *mats, "-dir", *([1] * len(mats)))


def _build_flat_slider(ops, k, c, mu, ki, tol):
    g = G_STANDARD
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 0.0)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 0, 0, 1)
    ops.mass(2, 1.0, 0.0, 0.0)
    ops.frictionModel("Coulomb", 1, mu)
    # axial: stiff enough that the vertical settlement (g / 1e9 k) is nothing; Mz: inert
    ops.uniaxialMaterial("Elastic", 1, 1e9 * max(k, ki))
    ops.uniaxialMaterial("Elastic", 2, 1.0)
    # local x (axial) along global Y, local y (shear) along -X: nodes coincide
    ops.element("flatSliderBearing", 1, 1, 2, 1, ki, "-P", 1, "-Mz", 2,
                "-orient", 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, "-maxIter", 100, tol)
    ops.uniaxialMaterial("Elastic", 3, k)
    mats = [3]
    if c > 0:
        ops.uniaxialMaterial("Viscous", 4, c, 1.0)
        mats.append(4)
    ops.element("zeroLength", 2, 1, 2, "-mat", *mats, "-dir", *([1] * len(mats)))
    # gravity m g on the bearing, static, then held
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ops.load(2, 0.0, -g, 0.0)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-14, 50)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    if ops.analyze(1) != 0:
        raise OpenSeesError("the flatSliderBearing gravity step did not converge")
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()


def _checked_inputs(record, period, mu, zeta, k_init_factor, extra_time, model,
                    dt_analysis):
    """The inputs checked, in the order of the signature, and the analysis substeps.

    Returns ``(record, period, mu, zeta, k_init_factor, extra_time, nsub)``, the reals as
    floats and ``nsub`` the whole number of analysis steps per record sample.

    Raises
    ------
    ParameterError
        An input out of range.
    """
    record = as_record(record)
    period = _real("period", period, lambda v: v > 0, "a finite number > 0 (s)")
    mu = _real("mu", mu, lambda v: v > 0, "a finite number > 0")
    zeta = _real("zeta", zeta, lambda v: v >= 0, "a finite number >= 0")
    k_init_factor = _real("k_init_factor", k_init_factor, lambda v: v > 1,
                          "a finite number > 1")
    extra_time = _real("extra_time", extra_time, lambda v: v >= 0, "a finite number >= 0 (s)")
    if model not in MODELS:
        raise ParameterError(f"model must be one of {MODELS}, got {model!r}")
    if dt_analysis is None:
        dt_analysis = record.dt
    dt_analysis = _real("dt_analysis", dt_analysis, lambda v: 0 < v <= record.dt,
                        f"a finite number in (0, {record.dt}] (s)")
    nsub = round(record.dt / dt_analysis)
    if abs(nsub * dt_analysis - record.dt) > 1e-9 * record.dt:
        raise ParameterError(f"dt_analysis must divide the record's dt = {record.dt} s into "
                             f"whole steps, got {dt_analysis!r}")
    return record, period, mu, zeta, k_init_factor, extra_time, nsub


def _isolator_constants(period, mu, zeta, k_init_factor):
    """``(k, c, fy, ki)``: spring, dashpot, friction force and initial stiffness."""
    omega = 2.0 * math.pi / period
    k = omega * omega  # unit mass
    c = 2.0 * zeta * omega
    fy = mu * G_STANDARD
    ki = k_init_factor * k
    return k, c, fy, ki


def _build_transient(ops, model, record, nsub, extra_time, k, c, mu, fy, ki, tol,
                     max_iter):
    """The model, the ground motion and the transient analysis; the number of steps."""
    if model == "ElasticPP":
        _build_elasticpp(ops, k, c, fy, ki)
    else:
        _build_flat_slider(ops, k, c, mu, ki, min(1e-12, tol))
    n_extra = int(math.ceil(extra_time / record.dt - 1e-9))
    acc = np.concatenate((record.acceleration, np.zeros(n_extra + 1)))
    _transient_analysis(ops, record.dt, acc, tol, max_iter)
    return (acc.size - 1) * nsub


def _transient_analysis(ops, dt, acc, tol, max_iter):
    """Ground acceleration ``acc`` (samples ``dt`` apart, linear between them) as a uniform
    excitation, and the transient analysis: Newmark average acceleration, Newton,
    ``NormDispIncr`` at ``tol`` in at most ``max_iter`` iterations (also the benchmarks'
    OpenSees runs)."""
    ops.timeSeries("Path", 1, "-dt", dt, "-values", *acc.tolist())
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", tol, int(max_iter))
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")


def _envelope_recorders(ops):
    """The envelopes a user records: ``(folder, |u| file, |u'' + a_g| file)``."""
    # |u| relative; |u'' + a_g| total (-timeSeries)
    env_dir = tempfile.mkdtemp(prefix="stickslip-opensees-")
    env_u = os.path.join(env_dir, "disp.txt")
    env_a = os.path.join(env_dir, "accel.txt")
    ops.recorder("EnvelopeNode", "-file", env_u, "-precision", 17, "-node", 2, "-dof", 1,
                 "disp")
    ops.recorder("EnvelopeNode", "-file", env_a, "-precision", 17, "-timeSeries", 1,
                 "-node", 2, "-dof", 1, "accel")
    return env_dir, env_u, env_a


def _solve_step(ops, step, depth, max_halvings, counts):
    """One step of length ``step`` from the committed state, with fallbacks."""
    for alg in FALLBACKS[:2]:
        ops.algorithm(alg)
        ok = ops.analyze(1, step)
        ops.algorithm("Newton")
        if ok == 0:
            counts[alg] += 1
            return True
    if depth >= max_halvings:
        return False
    counts["halved_step"] += 1
    for _ in range(2):
        if (ops.analyze(1, 0.5 * step) != 0
                and not _solve_step(ops, 0.5 * step, depth + 1, max_halvings, counts)):
            return False
    return True


def _analyze_steps(ops, n_steps, dt, max_halvings, counts, run, log_path):
    """Every step, by Newton or else a fallback; the number of steps Newton failed on.

    ``counts`` counts the fallbacks used; ``run`` names the run in the error message.

    Raises
    ------
    OpenSeesError
        A step failed after every fallback (the model is wiped first).
    """
    failed = 0
    done = 0
    while done < n_steps:
        # all remaining steps in one call; on a failure OpenSees reverts the step
        ok = ops.analyze(n_steps - done, dt)
        done = round(ops.getTime() / dt)
        if ok == 0:
            break
        failed += 1
        if not _solve_step(ops, dt, 0, max_halvings, counts):
            ops.wipe()
            raise OpenSeesError(f"OpenSees ({run}) failed at t = {done * dt:.6g} s after "
                                f"every fallback (log: {log_path})")
        done += 1
    return failed


def _timed_analysis(ops, n_steps, dt, max_halvings, run, log_path):
    """:func:`_analyze_steps` timed: ``(steps Newton failed on, {fallback: times used},
    wall s, CPU s)`` (also the benchmarks' OpenSees runs).

    Raises
    ------
    OpenSeesError
        A step failed after every fallback (the model is wiped first).
    """
    counts = dict.fromkeys(FALLBACKS, 0)
    t0 = time.perf_counter()
    c0 = time.process_time()
    failed = _analyze_steps(ops, n_steps, dt, max_halvings, counts, run, log_path)
    wall = time.perf_counter() - t0
    return failed, counts, wall, time.process_time() - c0


def _read_envelopes(env_dir, env_u, env_a):
    """``(peak |u|, peak |u'' + a_g|)`` from the envelope files, which it removes."""
    try:
        peak_u = float(np.loadtxt(env_u)[-1])
        peak_a = float(np.loadtxt(env_a)[-1])
    finally:
        for f in (env_u, env_a):
            if os.path.exists(f):
                os.remove(f)
        os.rmdir(env_dir)
    return peak_u, peak_a


def _fallbacks_used(counts, failed, n_steps, model, k_init_factor, dt):
    """The fallbacks that solved a step (name: count), logged when there were any."""
    used = {name: n for name, n in counts.items() if n}
    if failed:
        log.info("OpenSees %s (k_init = %g k, dt = %g s): Newton failed on %d of %d steps; "
                 "solved by %s", model, k_init_factor, dt, failed, n_steps,
                 ", ".join(f"{name} x{n}" for name, n in used.items()))
    return used


def opensees_isolator_response(record, period, mu, *, dt_analysis=None, k_init_factor=1e4,
                               model="ElasticPP", zeta=0.0, extra_time=10.0, tol=None,
                               max_iter=50, max_halvings=8, log_path=None):
    """Response of the isolator (``mu_static = mu``) computed by OpenSees.

    Parameters
    ----------
    record : Record or path
        The ground motion (:func:`stickslip.read_record`).
    period : float
        Isolation period ``2 pi sqrt(m/k)`` (s).
    mu : float
        Friction coefficient (kinetic = static: OpenSees' models have one).
    dt_analysis : float, optional
        Analysis step (s); default the record's ``dt``.  It must divide ``dt`` into
        a whole number of steps (within 1e-9).
    k_init_factor : float
        Initial (pre-slip) stiffness of the friction element over the isolator
        spring's ``k = m omega^2``: the elastic pre-slip is ``x_s / k_init_factor``
        with ``x_s = mu g / omega^2``.
    model : {"ElasticPP", "flatSlider"}
        ``zeroLength`` with ``ElasticPP``, or ``flatSliderBearing`` with ``Coulomb``
        friction (see the module's docstring).
    zeta : float
        Viscous damping ratio (a ``Viscous`` dashpot ``c = 2 zeta m omega``).
    extra_time : float
        Zero ground motion analysed after the record (s), so the mass can come to rest.
    tol : float, optional
        ``NormDispIncr`` tolerance (m); default ``1e-12 x_s``.
    max_iter : int
        Iterations per solution attempt.
    max_halvings : int
        Deepest halving of a failed step.
    log_path : str, optional
        File OpenSees' output is appended to (default: one temporary file per
        process; its path is in the result).

    Returns
    -------
    OpenSeesResult

    Raises
    ------
    ImportError
        openseespy is not installed or cannot load (the message says how to fix it).
    ParameterError
        An input out of range.
    OpenSeesError
        A step failed after every fallback.
    """
    record, period, mu, zeta, k_init_factor, extra_time, nsub = _checked_inputs(
        record, period, mu, zeta, k_init_factor, extra_time, model, dt_analysis)
    dt = record.dt / nsub
    max_halvings = int(max_halvings)
    ops = import_opensees()
    k, c, fy, ki = _isolator_constants(period, mu, zeta, k_init_factor)
    # default tolerance 1e-12 x_s, x_s = mu g / omega^2 = fy / k
    tol = 1e-12 * (fy / k) if tol is None else _real("tol", tol, lambda v: v > 0, "> 0")
    log_path = os.fspath(_default_log() if log_path is None else log_path)
    ops.wipe()
    ops.logFile(log_path, "-append", "-noEcho")  # a file, never a device node
    n_steps = _build_transient(ops, model, record, nsub, extra_time, k, c, mu, fy, ki, tol,
                               max_iter)
    env = _envelope_recorders(ops)
    failed, counts, wall, cpu = _timed_analysis(
        ops, n_steps, dt, max_halvings, f"{model}, k_init = {k_init_factor:g} k, dt = {dt:g} s",
        log_path)
    residual = ops.nodeDisp(2, 1)
    ops.wipe()  # closes the recorders
    peak_u, peak_a = _read_envelopes(*env)
    used = _fallbacks_used(counts, failed, n_steps, model, k_init_factor, dt)
    return OpenSeesResult(peak_displacement=peak_u, residual_displacement=residual,
                          peak_total_acceleration=peak_a, wall_time=wall, cpu_time=cpu,
                          n_failed_steps=failed, n_steps=n_steps, dt_analysis=dt, k_init=ki,
                          model=model, fallbacks=used, log_path=log_path)
