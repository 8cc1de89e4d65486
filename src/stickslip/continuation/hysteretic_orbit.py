"""Periodic orbits of the block on a yielding spring: the stroboscopic map on (x, v, z).

With the bilinear hysteretic spring (``docs/physics.md``) the state at forcing phase 0
is ``y = (x, v, z)``, ``z`` the plastic part, and :func:`stickslip.continue_orbit`
follows a fixed point of ``P^p`` in ``u = (x, v, z, lam)``.  This module is the
orbit model that continuation needs, the counterpart of
:class:`stickslip.continuation.orbit.Model` for the engine that takes the system as
data (``docs/engine.md``):

* the map, its residual and its exact state Jacobian from one engine run with its
  tangent maps (:func:`stickslip.solve.pwl_tangent.run_sections`: the product, phase
  by phase, of the flows' ``exp(A s)`` and, at every event, the saltation matrix
  ``I + (f+ - f-) c^T / (c . f-)`` of the event row that fired);
* the parameter derivative by central differences (:meth:`Model.d_lambda`);
* the event signature (letters ``S E R`` of the contact, ``Y`` yield start and ``U``
  yield end of the spring) and the margins of every event-structure boundary: the
  contact's, as for the linear spring, and the spring's ``yield_graze`` (an
  elastic phase's ``|z|`` touches ``u_y`` with zero rate: a yielding phase is born)
  and ``yield_start`` (a yielding phase shrinks to zero length, seen from the
  yielding side), and ``coincidence`` (an event of the contact and the next one,
  of the spring, or the reverse, coincide and swap order: a reversal at the
  instant the support stands still is a yield end).

A section point that yields (``|z| = u_y``, ``z u' > 0``) keeps ``z = +-u_y`` when
the parameter moves ``u_y``, as a stuck one keeps ``v = v_B`` (:meth:`moved`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from stickslip.kernels.pwl import layout as L
from stickslip.kernels.pwl import loop as pwl_loop
from stickslip.kernels.pwl.elements import friction_contact, hysteretic_spring
from stickslip.model.params import ParameterError
from stickslip.solve.pwl_tangent import run_sections
from stickslip.solve.trajectory import SimulationError
from stickslip.solve.trajectory import simulate_on_engine as simulate  # the Newton's solver

from .orbit import (MARGIN_NAMES, PARAMETERS, Evaluation, Model, _plain, check_in_table,
                    stuck_to_support, support_velocity)

__all__ = ["HYSTERETIC_PARAMETERS", "HYSTERETIC_MARGIN_NAMES", "HystereticModel",
           "wants_hysteretic", "hysteretic_setup", "check_hysteretic_parameter"]

#: Continuation parameters with a yielding spring: (lower bound, lower bound included,
#: upper bound, upper bound included, meaning).
HYSTERETIC_PARAMETERS = {
    **{k: (*PARAMETERS[k][:3], True, PARAMETERS[k][3]) for k in ("a", "Omega", "eta", "zeta")},
    "alpha": (0.0, True, 1.0, False, "post-yield stiffness ratio (1: the linear spring)"),
    "u_y": (0.0, False, math.inf, False, "yield displacement u_y/x_s"),
}

#: The linear spring's margins, the spring's two, and the gap between the two elements'
#: events.
HYSTERETIC_MARGIN_NAMES = MARGIN_NAMES + ("yield_graze", "yield_start", "coincidence")

#: Event letters: the contact's (S stick start, E stick end, R reversal), the spring's
#: (Y yield start, U yield end: unloading).
LETTERS = {L.EV_STICK_START: "S", L.EV_STICK_END: "E", L.EV_REVERSAL: "R",
           L.EV_YIELD_START: "Y", L.EV_YIELD_END: "U"}

# | |z| - u_y | <= YIELD_SNAP (1 + u_y): the section point sits on the yield surface
# (Newton's z equation is linear there, z = +-u_y, so its iterates land on it to rounding)
YIELD_SNAP = 1e-9
#: Terms of the Taylor series of a phase's flow inside one cell of a margin's grid.
N_TAYLOR = 24
#: The mechanical states of the engine's augmented state, in the order of ``y``.
MECH = (L.X, L.V, L.Z)
# the augmented states the one-mass orbit uses (support A fixed, no record)
_ACT = np.array([L.X, L.V, L.Z, L.PB, L.QB, L.ONE])
_MODEL_KEYS = ("zeta", "alpha", "u_y", "z0")
#: Event budget of a run, per forcing period: an orbit has a few events a period, and a
#: run that spends this many (a cascade of events, such as the engine recorded next to
#: a slide end at |f_req| = eta before its departures kept the law's slide) is refused
#: instead of filling memory.
EVENTS_PER_PERIOD = 1000
#: Forcing periods a start without ``x0, v0`` settles over, and those it is recorded over.
SETTLE_PERIODS = 400
RECORD_PERIODS = 130


def check_hysteretic_parameter(name, value, label=None):
    """Raise :class:`ParameterError` unless ``value`` is allowed for parameter ``name``.

    Returns
    -------
    float

    Raises
    ------
    ParameterError
        ``name`` is not a continuation parameter of the yielding spring, or ``value``
        lies outside its range.
    """
    return check_in_table(name, value, label, HYSTERETIC_PARAMETERS, " with a yielding spring")


def wants_hysteretic(a, parameter, model):
    """Whether a :func:`continue_orbit` call is one of the yielding spring."""
    from stickslip.model.system import System

    if isinstance(a, System):
        return a.is_hysteretic
    return parameter in ("alpha", "u_y") or any(k in model for k in ("alpha", "u_y", "z0"))


def hysteretic_setup(a, Omega, eta, parameter, stop, model):
    """Validated ``(params, stop)`` of a continuation with a yielding spring.

    ``params`` holds ``a, Omega, eta, zeta, alpha, u_y, z0``.

    Raises
    ------
    ParameterError
        A parameter, the spring or ``stop`` outside its range, a model keyword the
        yielding spring's continuation does not take, or a System given with
        model parameters.
    """
    from stickslip.model.params import validate_spring
    from stickslip.model.system import System

    if isinstance(a, System):
        if Omega is not None or eta is not None or model:
            raise ParameterError("give either a System or the model parameters (a, Omega, eta, "
                                 "zeta, alpha, u_y, z0), not both")
        if a.a_A != 0.0:
            raise ParameterError(f"a_A must be 0 for the continuation of a yielding spring "
                                 f"(support A fixed), got {_plain(a.a_A)}")
        a, Omega, eta, model = a.a, a.Omega, a.eta, {"zeta": a.zeta, "alpha": a.alpha,
                                                    "u_y": a.u_y, "z0": a.z0}
    if Omega is None or eta is None:
        raise ParameterError("Omega and eta are required (or pass a System as the first "
                             "argument)")
    if parameter not in HYSTERETIC_PARAMETERS:
        check_hysteretic_parameter(parameter, 0.0)
    unknown = set(model) - set(_MODEL_KEYS)
    if unknown:
        raise ParameterError(f"unknown model keyword(s) {sorted(unknown)} with a yielding spring;"
                             f" allowed: {list(_MODEL_KEYS)} (support A fixed)")
    for k in ("alpha", "u_y"):
        if model.get(k) is None:
            raise ParameterError(f"{k} ({HYSTERETIC_PARAMETERS[k][4]}) is required to continue "
                                 f"an orbit of the yielding spring")
    params = {k: check_hysteretic_parameter(k, v) for k, v in
              (("a", a), ("Omega", Omega), ("eta", eta), ("zeta", model.get("zeta", 0.0)),
               ("alpha", model["alpha"]), ("u_y", model["u_y"]))}
    params["z0"] = validate_spring(params["alpha"], params["u_y"], model.get("z0", 0.0))[2]
    stop = check_hysteretic_parameter(parameter, stop, f"stop (the end value of {parameter})")
    if stop == params[parameter]:
        raise ParameterError(f"stop must differ from the start value {parameter}="
                             f"{_plain(params[parameter])}")
    return params, stop


def _expm(A):
    """``exp(A)`` of a small matrix: Taylor series of ``A / 2^k`` (norm <= 1/2, N_TAYLOR
    terms: the tail is below rounding), squared ``k`` times.

    (The defective phase matrices -- a free mass, a sticking block -- need no
    special care, and a few small products are cheaper here than a Pade solve.)
    """
    norm = float(np.max(np.sum(np.abs(A), axis=1))) if A.size else 0.0
    k = max(0, math.ceil(math.log2(norm / 0.5))) if norm > 0.5 else 0
    B = A / 2.0 ** k
    E = np.eye(A.shape[0])
    term = np.eye(A.shape[0])
    for j in range(1, N_TAYLOR):
        term = term @ B / j
        E = E + term
    for _ in range(k):
        E = E @ E
    return E


def _par(q):
    """The engine's parameter array (``layout.P_*``) of parameters ``q``."""
    par = np.zeros(L.N_PAR)
    par[L.P_A], par[L.P_OM], par[L.P_ETA] = q["a"], q["Omega"], q["eta"]
    par[L.P_ZETA], par[L.P_ALPHA], par[L.P_UY] = q.get("zeta", 0.0), q["alpha"], q["u_y"]
    par[L.P_OMA] = q["Omega"]
    return par


def _augmented(q, t, x, v, z):
    """The engine's augmented state at time ``t`` (forcing phase ``Omega t``, support A fixed)."""
    Y = np.zeros(L.DIM)
    th = math.fmod(q["Omega"] * t, 2.0 * math.pi)
    Y[L.X], Y[L.V], Y[L.Z] = x, v, z
    Y[L.PB], Y[L.QB], Y[L.ONE] = q["a"] * math.sin(th), q["a"] * math.cos(th), 1.0
    return Y


class _Segment:
    """One phase of a run: its times, phases, start state, matrix and event rows."""

    __slots__ = ("t0", "t1", "ph", "sg", "Y0", "M", "rows", "owner", "code")

    def __init__(self, t0, t1, ph, sg, Y0, M, rows, owner, code):
        self.t0, self.t1, self.ph, self.sg, self.Y0 = t0, t1, ph, sg, Y0
        self.M, self.rows, self.owner, self.code = M, rows, owner, code



def _phases(par, q, Y):
    """The engine's start phases (contact, spring) and signs at augmented state ``Y``."""
    f_int = np.zeros(L.DIM)
    pwl_loop._internal_force(par, f_int)
    frow = np.zeros(L.DIM)
    ph = np.zeros(2, dtype=np.int64)
    sg = np.zeros(2)
    ph[0], sg[0] = friction_contact.contact_start(par, Y, f_int, frow, 0.0)
    ph[1], sg[1] = hysteretic_spring.spring_start(par, Y)
    return ph, sg, f_int


def _assembled(par, ph, sg, f_int):
    """Phase matrix, event rows and their owners (0 contact, 1 spring) as the engine's."""
    M = np.zeros((L.DIM, L.DIM))
    rows = np.zeros((pwl_loop.MAX_EVENT_ROWS, L.DIM))
    touch = np.zeros(pwl_loop.MAX_EVENT_ROWS, dtype=np.bool_)
    ids = np.zeros(pwl_loop.MAX_EVENT_ROWS, dtype=np.int64)
    owner = np.zeros(pwl_loop.MAX_EVENT_ROWS, dtype=np.int64)
    n = pwl_loop._assemble(par, ph, sg, f_int, M, rows, touch, ids, owner)
    return M, rows[:n].copy(), owner[:n].copy()


def _required_force(par, f_int, Y):
    """``f_req = x_B'' + F_int`` at augmented state ``Y``, and its row."""
    row = np.zeros(L.DIM)
    friction_contact.required_force_row(par, f_int, row)
    return float(row @ Y), row


def _segments(q, y0, events, t_end):
    """The phases of a run from section point ``y0`` (as it starts) to ``t_end``.

    The phases follow the events' codes by the engine's transition rules (a stick end
    or reversal slides against ``f_req``, a yield start yields towards ``z``).

    Returns
    -------
    list of _Segment, and the final (phases, signs)
    """
    par = _par(q)
    Y = _augmented(q, 0.0, *y0)
    ph, sg, f_int = _phases(par, q, Y)
    out, t_prev = [], 0.0
    for e in events:
        M, rows, owner = _assembled(par, ph, sg, f_int)
        out.append(_Segment(t_prev, float(e["t"]), ph.copy(), sg.copy(), Y, M, rows, owner,
                            int(e["code"])))
        Y = _augmented(q, float(e["t"]), float(e["x"]), float(e["v"]), float(e["z"]))
        code = int(e["code"])
        if code == L.EV_STICK_START:
            ph[0], sg[0] = L.STICK, 0.0
        elif code in (L.EV_STICK_END, L.EV_REVERSAL):
            f, _ = _required_force(par, f_int, Y)
            ph[0], sg[0] = L.SLIDE, (-1.0 if f > 0.0 else 1.0)
        elif code == L.EV_YIELD_START:
            ph[1], sg[1] = L.YIELDING, (1.0 if Y[L.Z] > 0.0 else -1.0)
        else:
            ph[1], sg[1] = L.ELASTIC, 0.0
        t_prev = float(e["t"])
    M, rows, owner = _assembled(par, ph, sg, f_int)
    out.append(_Segment(t_prev, t_end, ph.copy(), sg.copy(), Y, M, rows, owner, -1))
    return out, (ph, sg)


class HystereticModel(Model):
    """A model point with a yielding spring, a free parameter and a period.

    Parameters
    ----------
    params : dict
        ``a, Omega, eta, zeta, alpha, u_y`` (and ``z0``, the start guess's plastic
        state).
    parameter : str
        The free parameter (a key of :data:`HYSTERETIC_PARAMETERS`).
    period : int
        ``p``: the orbit is a fixed point of ``P^p`` on (x, v, z).
    """

    table = HYSTERETIC_PARAMETERS
    margin_names = HYSTERETIC_MARGIN_NAMES
    dim = 3
    letters = "S stick start, E stick end, R reversal, Y yield start, U yield end"

    parameter_check = staticmethod(check_hysteretic_parameter)

    # -- the section point as a run starts from it ----------------------------
    def start_state(self, y, q):
        """``(x, v, z)`` a run from section point ``y`` starts with at parameters ``q``.

        ``v`` snaps onto the support's velocity within STUCK_SNAP (it sticks); ``z``
        onto ``+-u_y`` within YIELD_SNAP (beyond ``u_y`` as well: the plastic part is
        bounded by it).
        """
        x, v, z = (float(c) for c in y)
        if stuck_to_support(v, q):
            v = support_velocity(q)
        uy = q["u_y"]
        if abs(z) >= uy - YIELD_SNAP * (1.0 + uy):
            z = math.copysign(uy, z)
        return x, v, z

    def pinned(self, y, q):
        """Indices of the start state held on a constraint: 1 (stuck), 2 (yielding)."""
        x, v, z = self.start_state(y, q)
        out = []
        if stuck_to_support(y[1], q):
            out.append(1)
        if abs(z) == q["u_y"] and z * v > 0.0:
            out.append(2)
        return out

    def moved(self, y, lam, at):
        """The section point ``y`` (an orbit's at ``lam``) as it starts at parameter ``at``:
        stuck, it keeps the support's velocity; yielding, it stays on the yield surface."""
        q = self.at(lam)
        pins = self.pinned(y, q)
        if not pins:
            return y
        x, v, z = self.start_state(y, q)
        q1 = self.at(at)
        if 1 in pins:
            v = support_velocity(q1)
        if 2 in pins:
            z = math.copysign(q1["u_y"], z)
        return np.array([x, v, z])

    def stuck(self, y, lam):
        """Whether section point ``y`` sticks to the support or yields at ``lam``."""
        return bool(self.pinned(y, self.at(lam)))

    # -- the map ----------------------------------------------------------------
    def _simulate(self, y0, q, n_periods, outputs):
        self.n_runs += 1
        try:
            return simulate(q["a"], q["Omega"], q["eta"], n_periods * 2.0 * math.pi / q["Omega"],
                            x0=y0[0], v0=y0[1], z0=y0[2], zeta=q.get("zeta", 0.0),
                            alpha=q["alpha"], u_y=q["u_y"], outputs=outputs, as_xarray=False,
                            max_events=EVENTS_PER_PERIOD * n_periods)
        except (SimulationError, ParameterError):
            return None

    def _sections(self, y, q, tangent):
        """One engine run of ``p`` periods from ``y``: its sections, Jacobians, counts."""
        self.n_runs += 1
        T = 2.0 * math.pi / q["Omega"]
        r = run_sections(_par(q), self.start_state(y, q), 0.0, 0.0, self.p * T,
                         T * np.arange(1, self.p + 1), tangent=tangent,
                         max_events=EVENTS_PER_PERIOD * self.p)
        ok = r.status == pwl_loop.RUN_OK and bool(np.all(np.isfinite(r.strobe)))
        return r, ok, tuple(int(c) for c in r.counts.ravel())

    def image(self, y, lam, parameter=None):
        """``P^p(y)`` at ``lam`` (NaN where the run fails) and its per-period event counts."""
        r, ok, counts = self._sections(y, self.at(lam, parameter), False)
        if not ok:
            return np.full(3, np.nan), None
        return r.strobe[-1].copy(), counts

    def evaluate(self, y, lam):
        """Residual, exact monodromy and per-period event counts at ``(y, lam)``.

        Returns
        -------
        Evaluation
        """
        r, ok, counts = self._sections(y, self.at(lam), True)
        M = np.eye(3)
        for j in range(self.p):
            M = r.jac[j] @ M
        img = r.strobe[-1].copy()
        ok = ok and bool(np.all(np.isfinite(M)))
        return Evaluation(ok=ok, image=img, residual=img - np.asarray(y, float), monodromy=M,
                          counts=counts if ok else None)

    def verify_point(self, u):
        """Scaled residual of ``P^p(y) - y`` on (x, v, z) from a fresh strobed
        :func:`stickslip.simulate` run, and the orbit's ``p`` section points."""
        q = self.at(u[-1])
        y0 = self.start_state(u[:-1], q)
        try:
            tr = simulate(q["a"], q["Omega"], q["eta"], self.p * 2 * math.pi / q["Omega"],
                          x0=y0[0], v0=y0[1], z0=y0[2], zeta=q.get("zeta", 0.0),
                          alpha=q["alpha"], u_y=q["u_y"], outputs=("strobe",),
                          strobe_phase=0.0, as_xarray=False,
                          max_events=EVENTS_PER_PERIOD * self.p)
        except SimulationError:  # (NaN: the run did not finish; the point is not verified)
            return (math.nan, *(np.full(self.p, np.nan) for _ in "xvz"))
        fs, st = tr.final_state, tr.strobe
        res = (max(abs(fs[k] - u[i]) for i, k in enumerate("xvz"))
               / (1.0 + max(abs(c) for c in u[:-1])))
        return (res, *(np.asarray(st[k][:self.p]) for k in "xvz"))

    def settled_guess(self, x0, v0):
        """``(x, v, z)`` to start Newton from, and the period when not given (``p = 0``).

        With ``x0, v0``: they and the plastic state ``z0`` (period 1 by default).
        Else the response settled from rest (``x = v = 0``, ``z = z0``) over
        SETTLE_PERIODS forcing periods, and its smallest period in [1, 64] over the
        RECORD_PERIODS after them (sections equal to 1e-7); None when none is.
        """
        q = self.params
        if x0 is not None:
            self.p = self.p or 1
            return np.array([float(x0), float(v0), q["z0"]])
        T = 2.0 * math.pi / q["Omega"]
        try:
            tr = simulate(q["a"], q["Omega"], q["eta"], (SETTLE_PERIODS + RECORD_PERIODS) * T,
                          z0=q["z0"], zeta=q["zeta"], alpha=q["alpha"], u_y=q["u_y"],
                          transient=SETTLE_PERIODS * T, outputs=("strobe",), strobe_phase=0.0,
                          as_xarray=False,
                          max_events=EVENTS_PER_PERIOD * (SETTLE_PERIODS + RECORD_PERIODS))
        except SimulationError:
            return None
        S = np.column_stack([tr.strobe[k] for k in "xvz"])
        scale = 1.0 + np.max(np.abs(S))
        for p in range(1, 65):
            if self.p and p != self.p:
                continue
            if np.max(np.abs(S[p:] - S[:-p])) <= 1e-7 * scale:
                self.p = p
                return S[-1].copy()
        return None

    def start_problem(self, y, lam):
        """Why the orbit through ``y`` cannot be continued (None when it can).

        An orbit that never yields keeps its plastic offset ``u - z`` for ever: it
        lies in a family of orbits (the linear spring's, shifted), with the
        multiplier +1, and no branch is isolated.
        """
        q = self.at(lam)
        tr = self._simulate(self.start_state(y, q), q, self.p, ("events",))
        if tr is not None and not np.any(tr.events["code"] == L.EV_YIELD_START):
            return (f"the period-{self.p} orbit never yields at {self.parameter}="
                    f"{_plain(lam)}: its plastic offset u - z is neutral (a family of orbits, "
                    f"multiplier +1); continue it as the linear spring's (without alpha, u_y)")
        return None

    # -- event structure ---------------------------------------------------------
    def events(self, y, lam, n_periods=None):
        """Events of ``n_periods`` (default ``2 p``) forcing periods from ``y`` at phase 0,
        the parameters, and the start state."""
        q = self.at(lam)
        n = 2 * self.p if n_periods is None else n_periods
        y0 = self.start_state(y, q)
        tr = self._simulate(y0, q, n, ("events",))
        return (tr.events if tr is not None else None), q, y0

    def structure(self, y, lam):
        """Signature (event letters over ``p`` periods) and the event-structure margins.

        The contact's margins are those of :meth:`Model.structure`, on the phases of
        this model (``f_req = x_B'' + F_int`` with the spring force ``alpha x +
        (1 - alpha) z``); the spring adds

        * ``yield_graze``: smallest ``u_y - |z|`` at an interior extremum of ``z``
          (``u' = 0``) inside an elastic phase (0: ``|z|`` touches the yield
          surface with zero rate, a yielding phase is born -- or the elastic dip
          between two yielding phases closes);
        * ``yield_start``: smallest ``u'^2 / (2 |u''|)`` at a yield start, ``u''``
          the elastic side's (the height by which the elastic path would have
          crossed the yield surface, linear in the distance to the boundary; 0: the
          yielding phase shrinks to zero length; ``inf`` where ``rho u'' >= 0``);
        * ``coincidence``: the shortest time from an event of one element (contact,
          spring) to the next event, of the other (0: they coincide and swap order).

        Extrema are the sign changes of the (linear, exact) rate row on a grid of
        >= 64 points <= 0.05 apart refined geometrically towards the phase's ends,
        each solved for by Brent's method on the phase's exact flow.

        Returns
        -------
        signature : str
        margins : dict of float (``inf`` where the orbit has no such event)
        """
        ev, q, y0 = self.events(y, lam)
        margins = dict.fromkeys(self.margin_names, math.inf)
        if ev is None:
            return "", {k: -math.inf for k in self.margin_names}
        T = self.p * 2.0 * math.pi / q["Omega"]
        one = (ev["t"] >= 0.0) & (ev["t"] < T)
        sig = "".join(LETTERS[int(c)] for c in ev["code"][one])
        segs, _ = _segments(q, y0, ev, 2.0 * T)
        _margins(q, segs, T, margins)
        return sig, margins


class _Flow:
    """A phase's exact flow over ``[0, span]`` on a grid of cells <= 0.05 long.

    The cells' start states come from one ``exp(M h)`` applied in turn (rounding
    grows by ~n ulps over n <= 20000 cells); inside a cell the state is its Taylor
    series of N_TAYLOR terms (``|M| h <= 1``: the tail is below rounding).
    """

    def __init__(self, sgm, span):
        self.Ma = sgm.M[np.ix_(_ACT, _ACT)]
        self.n = int(min(max(64, math.ceil(span / 0.05)), 20_000))
        self.h = span / self.n
        E = _expm(self.Ma * self.h)
        Ys = np.empty((self.n + 1, _ACT.size))
        Ys[0] = sgm.Y0[_ACT]
        for k in range(self.n):
            Ys[k + 1] = E @ Ys[k]
        self.Ys = Ys

    def series(self, k, c):
        """Coefficients (ascending powers of the time in cell ``k``) of ``c . Y``."""
        C = np.empty((N_TAYLOR, _ACT.size))
        C[0] = self.Ys[k]
        for j in range(1, N_TAYLOR):
            C[j] = self.Ma @ C[j - 1] / j
        return C @ c

    def rate_zeros(self, c, s_min=0.0):
        """Zeros of ``(c M) . Y`` in ``(s_min, span)``: list of (s, c . Y(s), rising).

        Sign changes on the cells' ends, and inside the first and last cells at
        points refined geometrically towards the phase's ends (down to 1e-9 of a
        cell: a dip next to an event is found); each zero solved for by Brent's
        method on its cell's series.
        """
        c = np.asarray(c)[_ACT]
        cm = c @ self.Ma
        d = self.Ys @ cm
        # (the phase's own ends are not interior: its first point is 1e-9 of a cell in,
        # so that a rate that starts at zero -- z' after a yield end -- is no extremum)
        fr = np.logspace(-9, 0, 12)[:-1]
        cells = {k: np.array([0.0, self.h]) for k in range(self.n)}
        cells[0] = np.concatenate([self.h * fr, [self.h]])
        cells[self.n - 1] = np.concatenate([[0.0], self.h * (1.0 - fr[::-1])])
        if self.n == 1:
            cells[0] = np.concatenate([self.h * fr, self.h * (1.0 - fr[::-1])])
        out = []
        for k in range(self.n):
            if k not in (0, self.n - 1) and np.sign(d[k]) * np.sign(d[k + 1]) >= 0:
                continue
            pd = self.series(k, cm)[::-1]
            tau = cells[k]
            dv = np.polyval(pd, tau)
            for i in np.flatnonzero(np.sign(dv[:-1]) * np.sign(dv[1:]) < 0):
                r = brentq(lambda x: np.polyval(pd, x), tau[i], tau[i + 1], xtol=1e-16,
                           rtol=4 * np.finfo(float).eps, maxiter=200)
                s = k * self.h + r
                if s > s_min:
                    out.append((s, float(np.polyval(self.series(k, c)[::-1], r)), dv[i] < 0))
        return out


def _margins(q, segs, T, margins):
    """Fill ``margins`` from the phases of a run (those that start in [0, T))."""
    par = _par(q)
    f_int = np.zeros(L.DIM)
    pwl_loop._internal_force(par, f_int)
    eta, uy = q["eta"], q["u_y"]
    contact = [k for k, s in enumerate(segs) if 0 <= s.code <= L.EV_REVERSAL]
    ez = np.zeros(L.DIM)
    ez[L.Z] = 1.0
    for k, sgm in enumerate(segs):
        if sgm.t0 >= T or sgm.code < 0:
            break
        length = sgm.t1 - sgm.t0
        Ye = segs[k + 1].Y0
        if sgm.t1 < T:  # the event that ends this phase falls on the orbit's period
            f, _ = _required_force(par, f_int, Ye)
            later = segs[k + 1].code
            if later >= 0 and (later <= L.EV_REVERSAL) != (sgm.code <= L.EV_REVERSAL):
                margins["coincidence"] = min(margins["coincidence"], segs[k + 1].t1 - sgm.t1)
            if sgm.code == L.EV_REVERSAL:
                margins["reversal"] = min(margins["reversal"], abs(f) - eta)
            elif sgm.code == L.EV_STICK_START:
                margins["stick_start"] = min(margins["stick_start"], eta - abs(f))
            elif sgm.code == L.EV_STICK_END:
                # the next contact event: a stick start closes the sliding phase
                later = [j for j in contact if j > k]
                if later and segs[later[0]].code == L.EV_STICK_START:
                    margins["slide_length"] = min(margins["slide_length"],
                                                  segs[later[0]].t1 - sgm.t1)
            elif sgm.code == L.EV_YIELD_START:
                rho = 1.0 if Ye[L.Z] > 0 else -1.0
                du, ddu = (sgm.M @ Ye)[L.Z], (sgm.M @ (sgm.M @ Ye))[L.Z]
                if rho * ddu < 0.0:
                    margins["yield_start"] = min(margins["yield_start"],
                                                 du * du / (2.0 * -rho * ddu))
        if k == 0:
            # the phase the section cuts: the one that crosses T is the same, whole
            continue
        if sgm.ph[0] == L.SLIDE:
            c = sgm.rows[list(sgm.owner).index(0)]  # sigma v_rel
            for _, g, rising in _Flow(sgm, length).rate_zeros(c) if length > 0 else ():
                if rising:
                    margins["graze"] = min(margins["graze"], g)
        else:
            _, r = _required_force(par, f_int, sgm.Y0)
            span = length + (2.0 * math.pi / q["Omega"] if sgm.code == L.EV_STICK_END else 0.0)
            for s, f, _ in _Flow(sgm, span).rate_zeros(r) if span > 0 else ():
                if s < length - 1e-9:
                    margins["stick_graze"] = min(margins["stick_graze"], 1.0 - abs(f))
                elif sgm.code == L.EV_STICK_END:
                    # the first extremum of f_req at or after the end, the stick flow continued
                    margins["stick_end"] = min(margins["stick_end"], abs(f) - 1.0)
                    break
        if sgm.ph[1] == L.ELASTIC:
            # Sliding without a dashpot after a yield end, the block oscillates freely
            # about a fixed centre (constant friction force, stiffness 1), starting from
            # an extremum on the yield surface: every later extremum on that side is on
            # it again, a touch that starts no yielding whatever the parameters -- not a
            # boundary.  Those are left out.
            rho = math.copysign(1.0, sgm.Y0[L.Z])
            free = (sgm.ph[0] == L.SLIDE and q.get("zeta", 0.0) == 0.0
                    and segs[k - 1].code == L.EV_YIELD_END)
            for _, z, _ in _Flow(sgm, length).rate_zeros(ez) if length > 0 else ():
                if not (free and z * rho > 0.0):
                    margins["yield_graze"] = min(margins["yield_graze"], uy - abs(z))
