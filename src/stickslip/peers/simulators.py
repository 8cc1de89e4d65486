"""Switch models of the oscillator in the maintained simulators of the Python ecosystem.

Optional baselines for the trade study (install with ``pip install stickslip[peers]``):

* :func:`pathsim_switch` -- PathSim's block diagram with ``ZeroCrossing`` events,
  written as PathSim's own stick-slip example does it (a ``Switch`` block feeds the
  position integrator either the block velocity or the support velocity; events
  switch it and turn the velocity integrator off while sticking);
* :func:`diffrax_switch` -- diffrax ``diffeqsolve`` with a directional
  ``diffrax.Event`` located by ``optimistix.Bisection`` (the documented
  ``optimistix.Newton`` fails on this problem, see the code), restarted after each event
  inside a ``jax.lax.while_loop`` (so the whole run is one jitted function that
  ``jax.vmap`` batches over parameters: :func:`diffrax_sweep`);
* :func:`numbalsoda_switch` -- numbalsoda's LSODA called from a numba-compiled
  loop; numbalsoda has no event location, so the loop checks the event function
  on a grid of cells and refines a sign change by Illinois regula falsi,
  re-integrating from the cell start.

The modified Coulomb law is the same in all three (and in :mod:`stickslip.peers.baselines`):
at ``v_rel = 0`` the block sticks only if ``|f_req| <= eta``, otherwise it reverses;
it leaves sticking when ``|f_req|`` reaches the static level 1; ``f_req = x + u''``
with ``u = a sin(Omega tau)``.  All return :class:`stickslip.peers.baselines.BaselineResult`.
Time is dimensionless (tau) throughout.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.kernels.cache import configure as _configure_cache

# numba's cache directory, keyed by the kernels' sources, is set before numba loads
_configure_cache()

from numba import njit  # noqa: E402

from .baselines import BaselineResult, _check  # noqa: E402

__all__ = ["PEERS", "peer_available", "pathsim_switch", "diffrax_switch", "diffrax_sweep",
           "numbalsoda_switch"]

#: the peer methods and the package each needs
PEERS = {"pathsim": "pathsim", "diffrax": "diffrax", "numbalsoda": "numbalsoda"}

# sliding starts from rest (x0 = v0 = 0): v_rel = -a Omega < 0; the paper's runs.
_EV_STICK_START, _EV_STICK_END, _EV_REVERSAL = 0, 1, 2


def _require(package):
    import importlib

    try:
        return importlib.import_module(package)
    except ImportError as exc:
        raise ImportError(f"the {package} peer needs the optional package {package!r}: "
                          "pip install 'stickslip[peers]'") from exc


def peer_available(name):
    """Whether the package of peer ``name`` (a key of :data:`PEERS`) imports.

    Raises
    ------
    ValueError
        If ``name`` is not a key of :data:`PEERS`.
    """
    import importlib.util

    if name not in PEERS:
        raise ValueError(f"peer must be one of {sorted(PEERS)}, got {name!r}")
    return importlib.util.find_spec(PEERS[name]) is not None


def _start_mode(a, Om, x0, v0):
    """Initial mode from the start rule: stick iff v_rel = 0 and |f_req| <= 1."""
    w = v0 - a * Om
    sticking = w == 0.0 and abs(x0) <= 1.0
    sig = math.copysign(1.0, w) if w != 0.0 else -math.copysign(1.0, x0)
    return sticking, sig


def _result(method, ev, sample_t, samples, cost, sticking, ok=True, message=""):
    ev = np.asarray(ev, dtype=float).reshape(-1, 3)
    return BaselineResult(method, ev[:, 0].copy(), ev[:, 1].copy(), ev[:, 2].astype(int),
                          sample_t, samples[:, 0].copy(), samples[:, 1].copy(), int(cost),
                          bool(sticking), ok, message)


# ---------------------------------------------------------------------------
# PathSim
# ---------------------------------------------------------------------------

def pathsim_switch(a, Om, eta, t_end, *, rtol=1e-6, sample_t=None, x0=0.0, v0=0.0,
                   solver="RKDP54"):
    """Switch model as a PathSim block diagram with zero-crossing events.

    Blocks: support velocity ``Source``, velocity and position ``Integrator`` s, a
    ``Switch`` that feeds the position integrator the block velocity (sliding) or the
    support velocity (sticking), spring ``Amplifier(-1)``, kinetic friction
    ``Function`` (``-eta sig``, ``sig`` a discrete mode set by the events) and an
    ``Adder``.  Events: ``ZeroCrossingDown`` on ``sig v_rel`` (slide end: stick if
    ``|f_req| <= eta``, else reverse) and ``ZeroCrossingUp`` on ``|f_req| - 1``
    (stick end); ``Schedule`` events at the requested sample times read the state.

    Parameters
    ----------
    a, Om, eta : float
        Model parameters (validated as in :func:`stickslip.simulate`).
    t_end : float
        Horizon (tau).
    rtol : float
        Relative local-truncation-error tolerance of the adaptive solver; the
        absolute one is ``rtol * 1e-3`` and the event tolerance (on the event
        function's value) ``rtol * 1e-3``.
    sample_t : array_like, optional
        Equally spaced sample times ``k * dt``, ``k = 1, 2, ...`` (PathSim's
        ``Schedule`` is periodic); NaN where a sample was not reached.
    solver : str
        A PathSim adaptive explicit solver class name (``RKDP54``, ``RKBS32``, ...).

    Returns
    -------
    BaselineResult
        ``cost`` is the number of accepted time steps.

    Raises
    ------
    ImportError
        If pathsim is not installed.
    stickslip.model.params.ParameterError
        On invalid parameters.
    ValueError
        If ``sample_t`` is not equally spaced from its spacing.
    """
    _check(a, Om, eta, t_end)  # bad input is refused first, installed or not
    _require("pathsim")
    from pathsim import Simulation, solvers

    sample_t = np.asarray([] if sample_t is None else sample_t, dtype=float)
    samples = np.full((sample_t.size, 2), np.nan)
    if sample_t.size:
        _check_equally_spaced(sample_t, " for the PathSim peer")
    sticking, sig = _start_mode(a, Om, x0, v0)
    mode = {"sig": sig}
    blocks, connections = _pathsim_diagram(a, Om, eta, x0, v0, sticking, mode)
    Iv, Ix, Sw = blocks[1], blocks[2], blocks[6]
    ev = []
    events = _pathsim_switch_events(a, Om, eta, rtol * 1e-3, sticking, mode, Iv, Ix, Sw, ev)
    if sample_t.size:
        events.append(_pathsim_sampler(a, Om, sample_t, samples, Iv, Ix, Sw))
    Solver = getattr(solvers, solver)
    sim = Simulation(blocks, connections, events, dt=0.01, dt_max=1.0, log=False,
                     Solver=Solver, tolerance_lte_rel=rtol, tolerance_lte_abs=rtol * 1e-3)
    n_steps = 0
    stats = sim.run(t_end)
    if isinstance(stats, dict):
        n_steps = int(stats.get("successful_steps", stats.get("total_steps", 0)))
    return _result(f"pathsim-{solver}", ev, sample_t, samples, n_steps,
                   Sw.switch_state == 1)


def _pathsim_diagram(a, Om, eta, x0, v0, sticking, mode):
    """``(blocks, connections)``: ``blocks`` are ``[Sr, Iv, Ix, Ak, Ff, Ad, Sw]``."""
    from pathsim import Connection
    from pathsim.blocks import Adder, Amplifier, Function, Integrator, Source, Switch

    Sr = Source(lambda t: a * Om * math.cos(Om * t))  # support velocity u'
    Iv = Integrator(float(v0))  # block velocity (sliding only)
    Ix = Integrator(float(x0))  # block position
    Ak = Amplifier(-1.0)  # spring force -x
    Ff = Function(lambda v: -eta * mode["sig"])  # kinetic friction, mode from the events
    Ad = Adder()
    Sw = Switch(1 if sticking else 0)  # 0: block velocity, 1: support velocity
    blocks = [Sr, Iv, Ix, Ak, Ff, Ad, Sw]
    connections = [Connection(Iv, Sw[0]), Connection(Sr, Sw[1]), Connection(Sw, Ix, Ff),
                   Connection(Ix, Ak), Connection(Ak, Ad[0]), Connection(Ff, Ad[1]),
                   Connection(Ad, Iv)]
    return blocks, connections


def _pathsim_switch_events(a, Om, eta, tol_evt, sticking, mode, Iv, Ix, Sw, ev):
    """The slide-end and stick-end zero crossings; their actions append to ``ev``.

    Only the event of the current mode is on; each action switches the diagram
    (``Sw``, ``Iv``, ``mode``) and the events.
    """
    from pathsim.events import ZeroCrossingDown, ZeroCrossingUp

    def x_now():
        return float(Ix.state.item())

    def f_req(t):
        return x_now() - a * Om * Om * math.sin(Om * t)

    def slide_evt(t):  # sig v_rel: crosses zero downwards at the slide end
        return mode["sig"] * (float(Sw.outputs[0]) - a * Om * math.cos(Om * t))

    def slide_act(t):
        f = f_req(t)
        if abs(f) <= eta:  # modified Coulomb law: hold only with |f_req| <= eta
            Sw.select(1)
            Iv.off()
            e_slide.off()
            e_stick.on()
            ev.append((t, x_now(), _EV_STICK_START))
        else:
            mode["sig"] = -math.copysign(1.0, f)
            ev.append((t, x_now(), _EV_REVERSAL))

    def stick_evt(t):  # |f_req| - 1: crosses zero upwards at the stick end
        return abs(f_req(t)) - 1.0

    def stick_act(t):
        mode["sig"] = -math.copysign(1.0, f_req(t))
        Iv.on()
        Iv.state = a * Om * math.cos(Om * t)  # leaves with the support's velocity
        Sw.select(0)
        e_stick.off()
        e_slide.on()
        ev.append((t, x_now(), _EV_STICK_END))

    e_slide = ZeroCrossingDown(func_evt=slide_evt, func_act=slide_act, tolerance=tol_evt)
    e_stick = ZeroCrossingUp(func_evt=stick_evt, func_act=stick_act, tolerance=tol_evt)
    (e_slide.off if sticking else e_stick.off)()
    return [e_slide, e_stick]


def _pathsim_sampler(a, Om, sample_t, samples, Iv, Ix, Sw):
    """A periodic ``Schedule`` that writes the state at ``sample_t`` into ``samples``."""
    from pathsim.events import Schedule

    count = {"k": 0}

    def sample_act(t):
        k = count["k"]
        if k < sample_t.size:
            v = a * Om * math.cos(Om * t) if Sw.switch_state == 1 else \
                float(Iv.state.item())
            samples[k] = (float(Ix.state.item()), v)
        count["k"] = k + 1

    return Schedule(t_start=float(sample_t[0]), t_period=float(sample_t[0]),
                    func_act=sample_act)


# ---------------------------------------------------------------------------
# diffrax (JAX)
# ---------------------------------------------------------------------------

_DIFFRAX_CACHE = {}


def _diffrax_parts(diffrax, rtol):
    """``(term, solver, controller, event)`` of the switch model's ``diffeqsolve``.

    The vector field and the event function take ``args = (a, Om, eta, sticking,
    sig)``; both modes are evaluated and the current one selected (``jnp.where``),
    so that one traced function serves every mode.
    """
    import jax.numpy as jnp
    import optimistix as optx

    def field(t, y, args):
        a, Om, eta, sticking, sig = args
        slide = jnp.stack([y[1], -y[0] - eta * sig])
        stick = jnp.stack([a * Om * jnp.cos(Om * t), -a * Om * Om * jnp.sin(Om * t)])
        return jnp.where(sticking, stick, slide)

    def cond(t, y, args, **kwargs):
        a, Om, eta, sticking, sig = args
        w = y[1] - a * Om * jnp.cos(Om * t)
        f = y[0] - a * Om * Om * jnp.sin(Om * t)
        return jnp.where(sticking, jnp.abs(f) - 1.0, -sig * w)

    term = diffrax.ODETerm(field)
    solver = diffrax.Tsit5()
    controller = diffrax.PIDController(rtol=rtol, atol=rtol * 1e-3)
    # Event time on the dense interpolant, bracketed by diffrax's (tprev, tnext): bisection.
    # The documented optx.Newton stopped with "maximum number of steps in the nonlinear
    # solver" at rtol 1e-3 and at eta = 1 (measured; docs/trade_study.md).  The time
    # tolerance follows the step control, floored at 1e-12 (the ulp of t ~ 300 is 6e-14).
    root_tol = max(rtol * 1e-3, 1e-12)
    # (expand_if_necessary: under vmap the root find also runs, masked, on points without
    # an event, whose interval holds no root; unexpanded, bisection raises there)
    bisect = optx.Bisection(rtol=0.0, atol=root_tol, expand_if_necessary=True)
    event = diffrax.Event(cond, bisect, direction=True)
    return term, solver, controller, event


def _diffrax_run_fn(rtol, max_segments, max_steps, n_samples):
    """Build (once per static setting) the jitted single-point run of the switch model.

    The run is a ``lax.while_loop`` over segments; a segment is one ``diffeqsolve``
    from the current time to the next sample time, terminated early by the event
    of the current mode.  Modes: sliding with sign ``sig`` (``y' = (v, -x - eta
    sig)``, event ``-sig v_rel`` crossing zero upwards) or sticking (``y' = (u',
    u'')``, what a user writes; event ``|f_req| - 1`` crossing zero upwards).
    """
    key = (rtol, max_segments, max_steps, n_samples)
    if key in _DIFFRAX_CACHE:
        return _DIFFRAX_CACHE[key]
    jax = _require("jax")
    jax.config.update("jax_enable_x64", True)  # float64 throughout, as the exact solver
    diffrax = _require("diffrax")
    import jax.numpy as jnp

    term, solver, controller, event = _diffrax_parts(diffrax, rtol)

    def run(a, Om, eta, t_end, T_sample, x0, v0, stick0, sig0):
        ev_buf = jnp.full((max_segments, 3), jnp.nan)
        smp = jnp.full((max(n_samples, 1), 2), jnp.nan)

        def body(c):
            t, x, v, sticking, sig, k, n_ev, n_seg, steps, ev_buf, smp, ok, code = c
            t1 = jnp.minimum((k + 1) * T_sample, t_end)
            sol = diffrax.diffeqsolve(term, solver, t, t1, None, jnp.stack([x, v]),
                                      args=(a, Om, eta, sticking, sig), event=event,
                                      stepsize_controller=controller, max_steps=max_steps,
                                      throw=False)
            tn = sol.ts[-1]
            xn, vn = sol.ys[-1, 0], sol.ys[-1, 1]
            fired = sol.event_mask
            seg_ok = ((sol.result == diffrax.RESULTS.successful)
                      | (sol.result == diffrax.RESULTS.event_occurred))
            code = jnp.where(ok & ~seg_ok, sol.result._value, code)
            ok = ok & seg_ok
            f = xn - a * Om * Om * jnp.sin(Om * tn)
            ub = a * Om * jnp.cos(Om * tn)
            hold = (~sticking) & (jnp.abs(f) <= eta)  # modified Coulomb law
            kind = jnp.where(sticking, 1.0, jnp.where(hold, 0.0, 2.0))
            new_sticking = jnp.where(fired, hold, sticking)
            new_sig = jnp.where(fired & ~hold, -jnp.sign(f), sig)
            vn = jnp.where(fired, ub, vn)  # events lie on v_rel = 0: restart exactly there
            ev_buf = jnp.where(fired, ev_buf.at[n_ev].set(jnp.stack([tn, xn, kind])), ev_buf)
            # no event: the segment reached t1; a sample when t1 is a sample time
            take = (~fired) & (k < n_samples) & ((k + 1) * T_sample <= t_end * (1 + 1e-12))
            smp = jnp.where(take, smp.at[jnp.minimum(k, smp.shape[0] - 1)].set(
                jnp.stack([xn, vn])), smp)
            k = jnp.where(fired, k, k + 1)
            return (tn, xn, vn, new_sticking, new_sig, k, n_ev + fired.astype(int), n_seg + 1,
                    steps + sol.stats["num_steps"], ev_buf, smp, ok, code)

        def go(c):
            t, ok, n_seg = c[0], c[11], c[7]
            return (t < t_end) & ok & (n_seg < max_segments)

        c0 = (jnp.asarray(0.0), jnp.asarray(x0, float), jnp.asarray(v0, float),
              jnp.asarray(stick0), jnp.asarray(sig0, float), jnp.asarray(0),
              jnp.asarray(0), jnp.asarray(0), jnp.asarray(0), ev_buf, smp, jnp.asarray(True),
              jnp.asarray(0))
        c = jax.lax.while_loop(go, body, c0)
        t, x, v, sticking, sig, k, n_ev, n_seg, steps, ev_buf, smp, ok, code = c
        ok = ok & (t >= t_end)
        return dict(t=t, x=x, v=v, sticking=sticking, n_events=n_ev, events=ev_buf,
                    samples=smp, steps=steps, ok=ok, n_segments=n_seg, result=code)

    fns = (jax.jit(run), jax.jit(jax.vmap(run)))
    _DIFFRAX_CACHE[key] = fns
    return fns


def diffrax_switch(a, Om, eta, t_end, *, rtol=1e-6, sample_t=None, x0=0.0, v0=0.0,
                   max_segments=20000, max_steps=100000):
    """Switch model with diffrax (Tsit5, PID step control, ``diffrax.Event`` + bisection).

    Parameters
    ----------
    a, Om, eta, t_end : float
        Model parameters and horizon (tau).
    rtol : float
        Relative step tolerance; absolute ``rtol * 1e-3``; event time tolerance
        ``max(rtol * 1e-3, 1e-12)``.
    sample_t : array_like, optional
        Equally spaced sample times ``k * dt`` (the run's segments end there).
    max_segments : int
        Bound on events plus samples; the run reports failure at the bound.
    max_steps : int
        Bound on the solver steps of one segment.

    Returns
    -------
    BaselineResult
        ``cost`` is the number of solver steps.  The first call per ``rtol`` and
        sample count compiles (seconds); time later calls.

    Raises
    ------
    ImportError
        If diffrax (with jax) is not installed.
    stickslip.model.params.ParameterError
        On invalid parameters.
    ValueError
        If ``sample_t`` is not equally spaced from its spacing.
    """
    _check(a, Om, eta, t_end)
    sample_t = np.asarray([] if sample_t is None else sample_t, dtype=float)
    T_s = _sample_spacing(sample_t, t_end)
    one, _ = _diffrax_run_fn(float(rtol), int(max_segments), int(max_steps), sample_t.size)
    sticking, sig = _start_mode(a, Om, x0, v0)
    out = one(float(a), float(Om), float(eta), float(t_end), T_s, float(x0), float(v0),
              sticking, sig)
    out = {k: np.asarray(v) for k, v in out.items()}
    n_ev = int(out["n_events"])
    ok = bool(out["ok"])
    msg = "" if ok else _diffrax_failure(out)
    return _result("diffrax-Tsit5", out["events"][:n_ev], sample_t,
                   out["samples"][:sample_t.size], int(out["steps"]), bool(out["sticking"]),
                   ok, msg)


def _diffrax_failure(out):
    import diffrax

    code = int(out["result"])
    msgs = diffrax.RESULTS._index_to_message
    why = "segment bound reached" if code == 0 else \
        (msgs[code].splitlines()[0] if code < len(msgs) else f"result {code}")
    return f"stopped at t={float(out['t']):.6g} after {int(out['n_segments'])} segments: {why}"


def _sample_spacing(sample_t, t_end):
    if not sample_t.size:
        return float(t_end) * 2.0  # no samples: one segment to t_end
    _check_equally_spaced(sample_t)
    return float(sample_t[0])


def _check_equally_spaced(sample_t, suffix=""):
    """Raise ValueError unless ``sample_t`` is ``k * sample_t[0]``, ``k = 1, 2, ...``."""
    dts = float(sample_t[0])
    if not np.allclose(sample_t, dts * np.arange(1, sample_t.size + 1), rtol=1e-12, atol=0):
        raise ValueError("sample_t must be k * dt, k = 1, 2, ..." + suffix)


def diffrax_sweep(a, Om, eta, *, n_periods, rtol=1e-8, max_segments=None, max_steps=100000):
    """Batch of runs over parameter arrays with ``jax.vmap`` (one jitted call).

    Each point runs ``n_periods`` forcing periods from rest, one segment per period
    plus one per event; returns the final state per point.

    Parameters
    ----------
    a, Om, eta : array_like
        Broadcast to one 1-D array of points.
    n_periods : int
        Forcing periods per point (``>= 1``).
    rtol : float
        As in :func:`diffrax_switch`.
    max_segments : int, optional
        Bound on events plus periods per point (default ``200 * n_periods``).

    Returns
    -------
    dict of numpy arrays
        ``x, v, sticking, n_events, steps, ok, t`` (time reached) and ``result``
        (diffrax's result code of the failing segment, 0 when none failed) per point.

    Raises
    ------
    ImportError
        If diffrax is not installed.
    stickslip.model.params.ParameterError
        On invalid parameters or ``n_periods < 1``.
    """
    from stickslip.model.params import ParameterError, validate_model

    a, Om, eta = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, float)) for v in (a, Om, eta)))
    validate_model(a, Om, eta)
    if int(n_periods) < 1:
        raise ParameterError(f"n_periods must be >= 1, got {n_periods}")
    n_periods = int(n_periods)
    max_segments = 200 * n_periods if max_segments is None else int(max_segments)
    _, batch = _diffrax_run_fn(float(rtol), max_segments, int(max_steps), 0)
    n = a.size
    t_end = n_periods * 2 * np.pi / Om.ravel()
    z = np.zeros(n)
    # one segment per point (no samples): segments end at events only
    out = batch(a.ravel(), Om.ravel(), eta.ravel(), t_end, 2.0 * t_end, z, z,
                np.zeros(n, bool), -np.ones(n))
    return {k: np.asarray(out[k]) for k in ("x", "v", "sticking", "n_events", "steps", "ok",
                                            "t", "result")}


# ---------------------------------------------------------------------------
# numbalsoda (LSODA from numba)
# ---------------------------------------------------------------------------

_LSODA = {}


def _lsoda_rhs(t, u, du, p):
    """The switch model's right-hand side for numbalsoda (compiled as a cfunc)."""
    # p = (a, Omega, eta, sticking, sig)
    if p[3] != 0.0:  # sticking: the block moves with the support (x' = u', v' = u'')
        du[0] = p[0] * p[1] * math.cos(p[1] * t)
        du[1] = -p[0] * p[1] * p[1] * math.sin(p[1] * t)
    else:  # sliding: x'' + x = -eta sig
        du[0] = u[1]
        du[1] = -u[0] - p[2] * p[4]


@njit(cache=True)
def _lsoda_event(t, x, v, p):
    """The event function of the current mode: it crosses zero upwards at the event."""
    if p[3] != 0.0:
        return abs(x - p[0] * p[1] * p[1] * math.sin(p[1] * t)) - 1.0
    return -p[4] * (v - p[0] * p[1] * math.cos(p[1] * t))


@njit(cache=True)
def _lsoda_first_crossing(grid, y, usol, n, p):
    """The first grid cell end ``i`` where the event function turns >= 0 (-1: none)."""
    ga = _lsoda_event(grid[0], y[0], y[1], p)
    for i in range(1, n + 1):
        gb = _lsoda_event(grid[i], usol[i, 0], usol[i, 1], p)
        if ga <= 0.0 and gb >= 0.0 and (ga < 0.0 or i == 1):
            return i
        ga = gb
    return -1


@njit  # not cache=True: ``lsoda`` holds numbalsoda's ctypes pointer (cannot be pickled)
def _lsoda_to(lsoda, funcptr, y0, t0, t1, p, rtol, atol, tt):
    """LSODA from (t0, y0) to t1: (success, x(t1), v(t1), event function at t1)."""
    tt[0], tt[1] = t0, t1
    u, success = lsoda(funcptr, y0, tt, p, rtol, atol, 500000)
    return success, u[1, 0], u[1, 1], _lsoda_event(t1, u[1, 0], u[1, 1], p)


@njit  # not cache=True: ``lsoda`` holds numbalsoda's ctypes pointer (cannot be pickled)
def _lsoda_locate(lsoda, funcptr, ta, tb, ya, yb, p, rtol, atol, tt):
    """The event in the cell ``[ta, tb]`` (states ``ya``, ``yb``), re-integrating from ``ta``.

    Returns ``(success, LSODA calls, event time, x at the event)``; ``yb`` is
    overwritten.
    """
    calls = 0
    fa = _lsoda_event(ta, ya[0], ya[1], p)
    fb = _lsoda_event(tb, yb[0], yb[1], p)
    t0, y0 = ta, ya.copy()
    if fa >= 0.0:
        # restart on an event (g = 0 there) and g >= 0 again at the first cell's
        # end: a phase shorter than a cell.  Halve towards the start until g < 0
        # to bracket its end (bounded; at the bound the event is taken at once).
        tm = tb
        for _ in range(50):
            tm = ta + 0.5 * (tm - ta)
            success, xm, vm, gm = _lsoda_to(lsoda, funcptr, ya, ta, tm, p, rtol, atol, tt)
            calls += 1
            if not success:
                return False, calls, tb, yb[0]
            if gm < 0.0:
                ta, fa = tm, gm
                break
            tb, fb = tm, gm
            yb[0], yb[1] = xm, vm
    # Illinois regula falsi on the bracket
    side = 0
    xtol = max(atol, 4e-16 * max(1.0, abs(tb)))
    for _ in range(100):  # bounded: at the bound the bracket end is used
        if tb - ta <= xtol:
            break
        tc = (ta * fb - tb * fa) / (fb - fa)
        if not (ta < tc < tb):
            tc = 0.5 * (ta + tb)
        success, xc, vc, fc = _lsoda_to(lsoda, funcptr, y0, t0, tc, p, rtol, atol, tt)
        calls += 1
        if not success:
            return False, calls, tb, yb[0]
        if fc >= 0.0:
            tb, fb = tc, fc
            yb[0], yb[1] = xc, vc
            if side == 1:
                fa *= 0.5
            side = 1
        else:
            ta, fa = tc, fc
            if side == -1:
                fb *= 0.5
            side = -1
    return True, calls, tb, yb[0]


@njit(cache=True)
def _lsoda_next_mode(t, x, a, Om, eta, p):
    """The modified Coulomb law at the event ``(t, x)``: sets the mode in ``p``; the kind."""
    f = x - a * Om * Om * math.sin(Om * t)
    if p[3] != 0.0:
        p[3] = 0.0
        p[4] = -1.0 if f > 0 else 1.0
        return 1
    if abs(f) <= eta:
        p[3] = 1.0
        return 0
    p[4] = -1.0 if f > 0 else 1.0
    return 2


def _lsoda_kernel_fn():
    """Compile (once per process) the rhs cfunc and the numba driver loop.

    The rhs, the event function and the driver's pieces that do not call LSODA are
    cached on disk; the driver and its LSODA calls are not: they call numbalsoda's
    LSODA through a ctypes pointer into its shared library, which numba cannot pickle
    (they are compiled once per process, ~5-20 s).
    """
    if _LSODA:
        return _LSODA["rhs"], _LSODA["kernel"]
    nbl = _require("numbalsoda")
    from numba import cfunc

    lsoda = nbl.lsoda
    rhs = cfunc(nbl.lsoda_sig, cache=True)(_lsoda_rhs)

    @njit  # not cache=True: it holds numbalsoda's ctypes pointer (cannot be pickled)
    def kernel(funcptr, a, Om, eta, t_end, T_s, n_samples, x0, v0, stick0, sig0, rtol, atol,
               cell, cells_per_call, max_calls, ev_buf, smp):
        p = np.empty(5)
        p[0], p[1], p[2] = a, Om, eta
        p[3] = 1.0 if stick0 else 0.0
        p[4] = sig0
        y = np.empty(2)
        y[0], y[1] = x0, v0
        t = 0.0
        k = 0  # next sample index
        n_ev = 0
        calls = 0
        tt = np.empty(2)
        while t < t_end:
            if calls >= max_calls:
                return n_ev, calls, t, y[0], y[1], p[3] != 0.0, False
            t_stop = t_end
            if k < n_samples:
                t_stop = min(t_stop, (k + 1) * T_s)
            # LSODA over a window of grid cells: one call, states at the cell ends
            n = min(cells_per_call, max(1, int(math.ceil((t_stop - t) / cell))))
            grid = np.empty(n + 1)
            for i in range(n + 1):
                grid[i] = min(t + i * cell, t_stop)
            grid[n] = min(t + n * cell, t_stop)
            usol, success = lsoda(funcptr, y, grid, p, rtol, atol, 500000)
            calls += 1
            if not success:
                return n_ev, calls, t, y[0], y[1], p[3] != 0.0, False
            hit = _lsoda_first_crossing(grid, y, usol, n, p)
            if hit < 0:
                t = grid[n]
                y[0], y[1] = usol[n, 0], usol[n, 1]
                if k < n_samples and t >= (k + 1) * T_s:
                    smp[k, 0], smp[k, 1] = y[0], y[1]
                    k += 1
                continue
            success, n_calls, t_ev, x_ev = _lsoda_locate(
                lsoda, funcptr, grid[hit - 1], grid[hit], usol[hit - 1].copy(),
                usol[hit].copy(), p, rtol, atol, tt)
            calls += n_calls
            if not success:
                return n_ev, calls, t, y[0], y[1], p[3] != 0.0, False
            # the event: the modified Coulomb law decides the next mode
            t = t_ev
            y[0] = x_ev
            y[1] = a * Om * math.cos(Om * t)  # events lie on v_rel = 0
            kind = _lsoda_next_mode(t, y[0], a, Om, eta, p)
            if n_ev < ev_buf.shape[0]:
                ev_buf[n_ev, 0], ev_buf[n_ev, 1], ev_buf[n_ev, 2] = t, y[0], kind
            n_ev += 1
        return n_ev, calls, t, y[0], y[1], p[3] != 0.0, True

    _LSODA["rhs"], _LSODA["kernel"] = rhs, kernel
    return rhs, kernel


def numbalsoda_switch(a, Om, eta, t_end, *, rtol=1e-6, sample_t=None, x0=0.0, v0=0.0,
                      cell=0.05, cells_per_call=64, max_events=10**6, max_calls=10**7):
    """Switch model with numbalsoda's LSODA in a numba-compiled event loop.

    Parameters
    ----------
    a, Om, eta, t_end : float
        Model parameters and horizon (tau).
    rtol : float
        LSODA relative tolerance; absolute ``rtol * 1e-3``; event times are refined
        to ``max(rtol * 1e-3, 4 ulp)``.
    sample_t : array_like, optional
        Equally spaced sample times ``k * dt``.
    cell : float
        Grid spacing on which the event function is checked for a sign change
        (an event pair closer than this is missed: the price of having no event
        location in the integrator).
    cells_per_call : int
        Grid cells per LSODA call.
    max_events, max_calls : int
        Bounds; the run reports failure at ``max_calls``.

    Returns
    -------
    BaselineResult
        ``cost`` is the number of LSODA calls.

    Raises
    ------
    ImportError
        If numbalsoda is not installed.
    stickslip.model.params.ParameterError
        On invalid parameters.
    ValueError
        If ``sample_t`` is not equally spaced or ``cell`` is not positive.
    """
    _check(a, Om, eta, t_end)
    if not cell > 0:
        raise ValueError(f"cell must be > 0, got {cell}")
    sample_t = np.asarray([] if sample_t is None else sample_t, dtype=float)
    T_s = _sample_spacing(sample_t, t_end)
    rhs, kernel = _lsoda_kernel_fn()
    sticking, sig = _start_mode(a, Om, x0, v0)
    ev = np.full((max_events, 3), np.nan)
    smp = np.full((max(sample_t.size, 1), 2), np.nan)
    n_ev, calls, t, x, v, stuck, ok = kernel(
        rhs.address, float(a), float(Om), float(eta), float(t_end), T_s, sample_t.size,
        float(x0), float(v0), sticking, sig, float(rtol), float(rtol) * 1e-3, float(cell),
        int(cells_per_call), int(max_calls), ev, smp)
    msg = "" if ok else f"LSODA failed or call bound reached at t={t:.6g}"
    return _result("numbalsoda-LSODA", ev[:min(n_ev, max_events)], sample_t,
                   smp[:sample_t.size], calls, stuck, ok, msg)
