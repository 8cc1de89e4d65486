"""Two-parameter continuation of an event-structure boundary (where an orbit ends or changes).

A boundary point is an orbit of ``P^p`` whose event-structure margin vanishes
(:meth:`stickslip.continuation.orbit.Model.structure`: a sliding phase grazing
``v_rel = 0``, a reversal turning into a stick start, ...).  It is located in
``parameter`` by :func:`continue_orbit`'s machinery (a secant on the margin
over corrected orbits from the branch side, not a bisection on samples), and
the curve is followed in ``parameter2`` by natural continuation: for each new
value of ``parameter2`` the free parameter is predicted by secant
extrapolation of the last two boundary points, an orbit is located by Newton
a little inside the branch side, and the branch is continued from there
through the boundary, which is located again.  The curve therefore cannot pass
a turning point in ``parameter2`` (a step that fails is halved; below
``min_step2`` the curve ends with its reason).
"""

from __future__ import annotations

import math
import time

import numpy as np
import xarray as xr

from stickslip.model.params import ParameterError
from .branch import (_FLAG, _MARGIN_FLAG, BIFURCATIONS, ContinuationError, _Branch, _Point,
                     _jacobian, _start, _tangent, _validated, _validated_options, _verify,
                     locate_orbit, unpack_system)
from .hysteretic_orbit import (HYSTERETIC_PARAMETERS, HystereticModel,
                               check_hysteretic_parameter, hysteretic_setup, wants_hysteretic)
from .orbit import (PARAMETERS, Model, _plain, canonical_signature, check_parameter,
                    stuck_to_support, support_velocity)

__all__ = ["continue_boundary"]


#: Boundary kinds of :func:`continue_boundary`: located event-structure ends, or a
#: smooth bifurcation of the branch.
KINDS = ("event", "fold", "branch_point", "period_doubling", "neimark_sacker")


def _to_boundary(model, pt, direction, stop, tol, step, max_steps, kind="event"):
    """Continue from ``pt`` in ``direction`` of the free parameter; the located boundary.

    Returns (point, name, branch) or (None, None, branch); ``name`` is the
    vanishing margin (``kind="event"``) or ``kind``.
    """
    if pt.t[-1] * direction < 0:
        pt.t = -pt.t
    br = _Branch(model, tol=tol, max_iter=12, step=step, min_step=max(1e-10, 1e-5 * step),
                 max_step=10 * step, max_steps=max_steps, stop=stop,
                 margin_tol=1e-12 * (1.0 + model.params["a"] * model.params["Omega"]),
                 through=False)
    if kind != "event":
        br.stop_flags = (kind,)
    br.run(pt, direction)
    order = np.argsort([p.pos for p in br.points])
    for k in order:
        flag = br.flags[k]
        if kind == "event":
            if flag in (_FLAG["grazing"], _FLAG["signature_change"]) and br.notes[k]:
                return br.points[k], br.notes[k], br
        elif flag == _FLAG[kind]:
            return br.points[k], kind, br
    return None, None, br


def continue_boundary(a, Omega=None, eta=None, *, parameter, toward, parameter2, stop,
                      kind="event",
                      x0=None, v0=None, period=None, step=0.01, step2=0.01, min_step2=1e-5,
                      max_step2=0.05, max_points=400, tol=1e-12, progress=None, **model):
    """Locate a boundary of an orbit's branch in ``parameter``; follow it in ``parameter2``.

    Parameters
    ----------
    a, Omega, eta : float
        A point on the orbit's branch; or a :class:`stickslip.System` as ``a``.
    parameter : str
        The parameter in which the boundary is located (solved for at every curve point).
    toward : float
        The orbit is continued in ``parameter`` towards this value until its
        event structure ends (a located grazing or signature change).
    parameter2 : str
        The curve parameter (another of ``a, Omega, eta, zeta, a_A, Omega_A``; with a
        yielding spring another of ``a, Omega, eta, zeta, alpha, u_y``).
    stop : float
        End value of ``parameter2``.
    kind : {"event", "fold", "branch_point", "period_doubling", "neimark_sacker"}
        What is continued: the first event-structure boundary (a grazing or a
        signature change, default) or the first located smooth bifurcation of
        that kind, towards ``toward``.
    x0, v0, period
        As in :func:`continue_orbit`.
    step : float
        Initial step in ``parameter`` while the orbit is continued to its
        boundary (adapted between 1e-5 and 10 times it); a window narrower than
        a few steps, such as a period-5 window 1e-4 wide in ``Omega``, needs a
        smaller one.
    step2, min_step2, max_step2 : float
        Initial, smallest and largest step in ``parameter2`` (halved on a
        failed point, grown by 1.5 after easy ones).
    max_points : int
        Bound on attempted curve points; reaching it ends the curve with that reason.
    tol : float
        Newton's tolerance on the scaled residual.
    progress : bool or None
        A bar on stderr of the way covered in ``parameter2`` towards ``stop`` (in %):
        None (default) only on a terminal, True always, False never.
    **model
        ``zeta``, ``a_A``, ``Omega_A``, ``phi_A``; or the yielding spring's ``alpha``,
        ``u_y``, ``z0`` (the start guess's plastic state) and ``zeta`` (or a System
        whose spring yields): the orbit is then a fixed point on the section of
        ``(x, v, z)`` (:mod:`stickslip.continuation.hysteretic_orbit`, support A
        fixed), and ``parameter``, ``parameter2`` may be ``alpha`` (in ``[0, 1)``) or
        ``u_y`` (> 0, finite).

    Returns
    -------
    xarray.Dataset
        Along ``point``: ``parameter2`` (coordinate), ``parameter``, ``x``, ``v``
        (and ``z`` with a yielding spring),
        ``boundary`` (the vanishing margin: graze, reversal, stick_start,
        slide_length), ``bifurcation`` (CF flags of :data:`BIFURCATIONS`),
        ``margin`` (its value at the located orbit, >= 0), ``max_multiplier``,
        ``residual`` (independent :func:`stickslip.simulate` check; the yielding spring's
        margins ``yield_graze``, ``yield_start``, ``coincidence`` too).  Attributes:
        ``end_reason``, ``kernel_runs``, ``wall_time_s``.

    Raises
    ------
    ParameterError
        A parameter or option outside its range (named in the message).
    ContinuationError
        No orbit at the start, or no event-structure boundary towards ``toward``.
    """
    if wants_hysteretic(a, parameter, model) or parameter2 in ("alpha", "u_y"):
        params, toward, period, stop = _validated_hysteretic_curve(
            a, Omega, eta, model, parameter, toward, parameter2, stop, kind, x0, v0, period,
            step, step2, min_step2, max_step2, max_points, tol)
        m = HystereticModel(params, parameter, period or 0)
    else:
        params, toward, period, stop = _validated_curve(
            a, Omega, eta, model, parameter, toward, parameter2, stop, kind, x0, v0, period,
            step, step2, min_step2, max_step2, max_points, tol)
        m = Model(params, parameter, period or 0)
    from stickslip.model.progress import progress_bar

    t0 = time.perf_counter()
    with progress_bar(100, f"continue_boundary in {parameter2}", progress, unit="%") as bar:
        pt, name, side = _first_boundary(m, params, parameter, toward, x0, v0, tol, step,
                                         kind)
        curve = [_Entry({parameter: pt.u[-1], parameter2: params[parameter2]}, pt, name)]
        end_reason = _follow_curve(m, params, parameter, parameter2, stop, curve, side, step,
                                   step2, min_step2, max_step2, max_points, tol, kind, bar)
    return _curve_dataset(m, params, parameter, parameter2, curve, end_reason,
                          time.perf_counter() - t0)


def _validated_curve(a, Omega, eta, model, parameter, toward, parameter2, stop, kind, x0,
                     v0, period, step, step2, min_step2, max_step2, max_points, tol):
    """:func:`continue_boundary`'s inputs checked: ``(params, toward, period, stop)``.

    ``params`` holds the start value of ``parameter2`` (its default where the
    system leaves it out).

    Raises
    ------
    ParameterError
        The first parameter or option outside its range (named in the message).
    """
    _check_curve_names(parameter, parameter2, kind, PARAMETERS, "")
    a, Omega, eta, model = unpack_system(a, Omega, eta, model)
    opts = {"step": 0.01, "max_step": 0.05, "min_step": 1e-7, "tol": tol, "max_steps": 2000}
    params, toward, period = _validated(a, Omega, eta, parameter, toward, x0, v0, period,
                                        model, opts)
    if parameter2 not in params:
        params[parameter2] = {"zeta": 0.0, "a_A": 0.0, "Omega_A": params["Omega"]}.get(
            parameter2, 0.0)
    stop = check_parameter(parameter2, stop, f"stop (the end value of {parameter2})")
    if stop == params[parameter2]:
        raise ParameterError(f"stop must differ from the start value {parameter2}="
                             f"{_plain(params[parameter2])}")
    _check_curve_options(step, step2, min_step2, max_step2, max_points)
    return params, toward, period, stop


def _check_curve_names(parameter, parameter2, kind, table, of):
    """Raise :class:`ParameterError` unless ``parameter2`` is in ``table`` (``of``
    qualifies its list), differs from ``parameter``, and ``kind`` is a boundary kind.

    Raises
    ------
    ParameterError
        The first of them that is not allowed (named in the message).
    """
    if parameter2 not in table:
        raise ParameterError(f"parameter2 must be one of {sorted(table)}{of}, got "
                             f"{parameter2!r}")
    if kind not in KINDS:
        raise ParameterError(f"kind must be one of {list(KINDS)}, got {kind!r}")
    if parameter2 == parameter:
        raise ParameterError(f"parameter2 must differ from parameter ({parameter!r})")


def _validated_hysteretic_curve(a, Omega, eta, model, parameter, toward, parameter2, stop,
                                kind, x0, v0, period, step, step2, min_step2, max_step2,
                                max_points, tol):
    """:func:`_validated_curve` of a yielding spring: ``(params, toward, period, stop)``.

    Raises
    ------
    ParameterError
        The first parameter or option outside its range (named in the message).
    """
    _check_curve_names(parameter, parameter2, kind, HYSTERETIC_PARAMETERS,
                       " with a yielding spring")
    try:
        params, toward = hysteretic_setup(a, Omega, eta, parameter, toward, model)
    except ParameterError as e:  # its check of the end value names toward here
        msg = str(e)
        if not msg.startswith("stop"):
            raise
        raise ParameterError("toward" + msg[4:].replace("(the end value of", "(the value "
                                                        "continued towards, of")) from None
    stop = check_hysteretic_parameter(parameter2, stop, f"stop (the end value of {parameter2})")
    if stop == params[parameter2]:
        raise ParameterError(f"stop must differ from the start value {parameter2}="
                             f"{_plain(params[parameter2])}")
    opts = {"step": 0.01, "max_step": 0.05, "min_step": 1e-7, "tol": tol, "max_steps": 2000}
    period = _validated_options(x0, v0, period, opts)
    _check_curve_options(step, step2, min_step2, max_step2, max_points)
    return params, toward, period, stop


def _first_boundary(m, params, parameter, toward, x0, v0, tol, step, kind):
    """The boundary located in ``parameter`` from the start orbit: ``(point, name, side)``.

    ``side`` is the direction of ``parameter`` in which the boundary lies from the
    branch's orbits.

    Raises
    ------
    ContinuationError
        No orbit at the start, or no boundary of ``kind`` towards ``toward``.
    """
    start = _start(m, params, parameter, x0, v0, tol, 30)
    direction = 1.0 if toward > params[parameter] else -1.0
    pt, name, _ = _to_boundary(m, start, direction, toward, tol, float(step), 2000, kind)
    if pt is None:
        what = "event-structure boundary" if kind == "event" else kind
        raise ContinuationError(f"no {what} found continuing {parameter} "
                                f"from {_plain(params[parameter])} towards {_plain(toward)}")
    m.structure(pt.u[:-1], pt.u[-1])
    return pt, name, direction


def _follow_curve(m, params, parameter, parameter2, stop, curve, side, step, step2,
                  min_step2, max_step2, max_points, tol, kind, bar=None):
    """Follow the boundary curve from ``curve``'s one point to ``stop``; the end reason.

    Natural continuation in the drive parameter (``parameter2`` first), the roles of
    the two parameters swapped where the curve is steep or turns; ``curve`` is
    extended in place.  ``bar`` (a progress bar over 100) shows the share of the way
    from the start to ``stop`` in ``parameter2`` covered so far.
    """
    lo2, hi2 = sorted((params[parameter2], stop))
    drive, free = parameter2, parameter
    dir2 = dir_d = 1.0 if stop > params[parameter2] else -1.0
    # side: the boundary lies on this side of the orbits in ``free`` (None: unknown)
    h = step2
    unit = 1.0  # step limits are in parameter2; after a swap, scaled to the drive
    since_swap = 0
    end_reason = f"max_points={max_points} reached"
    for _ in range(int(max_points)):
        last = curve[-1]
        l2 = last.vals[parameter2]
        if (stop - l2) * dir2 <= 0:
            if drive != parameter2 and len(curve) >= 2:
                # a swapped step went past the stop: redo it driven by parameter2,
                # landing on the stop value exactly
                curve.pop()
                drive, free, dir_d = parameter2, parameter, dir2
                h = abs(stop - curve[-1].vals[parameter2])
                unit, side, since_swap = 1.0, None, 0
                continue
            end_reason = "stop reached"
            break
        if not lo2 <= l2 <= hi2:
            end_reason = (f"the curve left {parameter2} in [{_plain(lo2)}, {_plain(hi2)}] "
                          f"after a turning point, at {parameter2}={float(l2)!r}")
            curve.pop()
            break
        nxt = last.vals[drive] + dir_d * h
        if drive == parameter2 and dir_d == dir2 and (stop - nxt) * dir_d <= 0:
            nxt = stop
        got = _curve_point(m, drive, free, curve, nxt, side, tol, kind,
                           min(1e-4, step) if drive == parameter2 else 1e-4)
        if got is not None:
            pt, name, side_found = got
            curve.append(_Entry({drive: nxt, free: pt.u[-1]}, pt, name))
            _show_share(bar, curve[0].vals[parameter2], curve[-1].vals[parameter2], stop)
            side = side_found
            since_swap += 1
            h = min(max_step2 * unit, 1.5 * h)
            # the curve steeper in the free than in the drive parameter: swap their roles
            if len(curve) >= 3 and since_swap >= 2 and _steep(curve, drive, free):
                drive, free, dir_d, h, unit = _swapped(curve, drive, free, unit)
                side, since_swap = None, 0
            continue
        if h / 2 >= min_step2 * unit:
            h /= 2
            continue
        if len(curve) >= 2 and since_swap >= 1:
            # a turning point in the drive parameter: continue in the other one
            drive, free, dir_d, h, unit = _swapped(curve, drive, free, unit)
            side, since_swap = None, 0
            continue
        end_reason = (f"no boundary point at {drive}={float(nxt)!r} with a step of "
                      f"min_step2={min_step2:g}")
        break
    return end_reason


def _show_share(bar, start, value, stop):
    """Move ``bar`` (over 100) to the share of ``start -> stop`` that ``value`` reached."""
    if bar is None or stop == start:
        return
    share = int(100 * min(1.0, max(0.0, (value - start) / (stop - start))))
    if share > bar.n:
        bar.update(share - bar.n)


def _check_curve_options(step, step2, min_step2, max_step2, max_points):
    """Raise :class:`ParameterError` naming the first step option out of its range."""
    for k, v in (("step", step), ("step2", step2), ("min_step2", min_step2),
                 ("max_step2", max_step2)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{k} must be a finite number > 0, got {_plain(v)}")
    if not min_step2 <= step2 <= max_step2:
        raise ParameterError(f"need min_step2 <= step2 <= max_step2, got {_plain(min_step2)}, "
                             f"{_plain(step2)}, {_plain(max_step2)}")
    if int(max_points) != max_points or not 1 <= max_points <= 100_000:
        raise ParameterError(f"max_points must be an integer in [1, 1e5], got {_plain(max_points)}")


class _Entry:
    """One curve point: both parameter values, the located orbit and the boundary name."""

    __slots__ = ("vals", "pt", "name")

    def __init__(self, vals, pt, name):
        self.vals, self.pt, self.name = dict(vals), pt, name


def _steep(curve, drive, free):
    """The last two points moved (relative to |value|) 3x farther in ``free`` than in ``drive``."""
    a, b = curve[-2].vals, curve[-1].vals
    sd = abs(b[drive] - a[drive]) / max(abs(b[drive]), 1e-6)
    sf = abs(b[free] - a[free]) / max(abs(b[free]), 1e-6)
    return sf > 3.0 * sd


def _swapped(curve, drive, free, unit):
    """Swap the roles: the new drive moves on in the direction it was moving.

    Returns (drive, free, direction, step, unit): the step is the new drive's
    last move, ``unit`` converts the step limits (given in ``parameter2``) by
    the ratio of the two parameters' last moves.
    """
    a, b = curve[-2].vals, curve[-1].vals
    d, d_old = b[free] - a[free], b[drive] - a[drive]
    ratio = abs(d / d_old) if d_old != 0 else 1.0
    unit = unit * min(max(ratio, 1e-6), 1e6)
    return free, drive, (1.0 if d > 0 else -1.0), abs(d), unit


def _curve_point(m, drive, free, curve, val, side, tol, kind, offset):
    """The boundary point at ``drive = val`` with ``free`` solved for (None if not found).

    ``side``: the boundary lies in this direction of ``free`` from the branch's
    orbits; ``None`` (after a swap of roles) tries both.  ``offset``: the first
    distance in ``free`` (relative to max(1, |free|)) of the start orbit from the
    boundary: at most the window's width.  Returns
    ``(point, name, side)``.
    """
    try:
        m.parameter_check(drive, val)
    except ParameterError:
        return None
    q_last = {**m.params, **curve[-1].vals}  # the parameters of the last curve point
    m.parameter = free
    m.params[drive] = float(val)
    # predictor: secant through the last two points (state and free parameter)
    ea = curve[-1]
    ya = np.append(ea.pt.u[:-1], ea.vals[free])
    if len(curve) >= 2:
        eb = curve[-2]
        yb = np.append(eb.pt.u[:-1], eb.vals[free])
        den = ea.vals[drive] - eb.vals[drive]
        u_pred = ya + (val - ea.vals[drive]) / den * (ya - yb) if den != 0 else ya.copy()
    else:
        u_pred = ya.copy()
    lam1 = u_pred[-1]
    scale = max(1.0, abs(lam1))
    # the offset covers the predictor's likely error (a quarter of its extrapolation)
    base = offset * scale + 0.25 * abs(lam1 - ya[-1])
    for direction in ((side,) if side is not None else (1.0, -1.0)):
        for k in range(8):  # offsets base ... 128 base; bounded
            off = base * 2.0 ** k
            lam_s = lam1 - direction * off
            try:
                m.parameter_check(free, lam_s)
            except ParameterError:
                break
            guess = _pinned_guess(m, u_pred[:-1].copy(), ea.pt.u[:-1], q_last, m.at(lam_s))
            got = locate_orbit(m, guess, lam_s, tol=tol)
            if got is None:
                continue
            y, ev = got
            sig, _ = m.structure(y, lam_s)
            if ea.pt.sig is not None and canonical_signature(sig) != canonical_signature(ea.pt.sig):
                continue
            u = np.append(y, lam_s)
            t = _tangent(_jacobian(m, u, ev.monodromy, ev.counts))
            if t is None:
                continue
            start = _Point(u, ev.monodromy, t, 0, ev.rnorm(y), ev.counts)
            stop = lam1 + direction * 4 * off + direction * 1e-3 * scale
            try:
                stop = m.parameter_check(free, stop)
            except ParameterError:
                stop = lam1 + direction * 2 * off
            # first step: the arclength that moves the free parameter by ``off`` (the
            # branch may be steep: |dy/dlam| >> 1)
            step = min(0.05, max(1e-6, off / max(abs(t[-1]), 1e-9)))
            pt, name, _ = _to_boundary(m, start, direction, stop, tol, step, 400, kind)
            if pt is not None:
                m.structure(pt.u[:-1], pt.u[-1])
                return pt, name, direction
            break
    return None


def _pinned_guess(m, guess, y_last, q_last, q_new):
    """The state guess at parameters ``q_new`` of an orbit whose last section point
    ``y_last`` (at ``q_last``) sticks or yields: a stuck one moves with the support's
    velocity, a yielding one stays on the yield surface."""
    if isinstance(m, HystereticModel):
        pins = m.pinned(y_last, q_last)
        if 1 in pins:
            guess[1] = support_velocity(q_new)
        if 2 in pins:
            guess[2] = math.copysign(q_new["u_y"], guess[2])
    elif stuck_to_support(y_last[1], q_last):
        guess[1] = support_velocity(q_new)
    return guess


def _curve_dataset(m, params, parameter, parameter2, curve, end_reason, wall):
    n = len(curve)
    pts = [c.pt for c in curve]
    f = {"units": "1"}
    plastic = isinstance(m, HystereticModel)
    table = HYSTERETIC_PARAMETERS if plastic else PARAMETERS
    resid = []
    for c in curve:
        m.params.update(c.vals)
        u = np.append(c.pt.u[:-1], c.vals[m.parameter])
        resid.append(m.verify_point(u)[0] if plastic else _verify(m, u))
    mx = [float(np.max(np.abs(p.mu))) for p in pts]
    flags = np.array([_FLAG[c.name] if c.name in _FLAG else _FLAG[_MARGIN_FLAG[c.name]]
                      for c in curve], np.int8)
    ds = xr.Dataset({
        parameter: ("point", [c.vals[parameter] for c in curve],
                    {**f, "long_name": f"{table[parameter][-1]} at the boundary"}),
        "x": ("point", [p.u[0] for p in pts], {**f, "long_name": "position at forcing phase 0"}),
        "v": ("point", [p.u[1] for p in pts], {**f, "long_name": "velocity at forcing phase 0"}),
        "boundary": ("point", np.array([c.name for c in curve], dtype=object),
                     {"long_name": "vanishing event-structure margin (graze: a sliding phase "
                                   "touches v_rel = 0; reversal: a reversal turns into a "
                                   "stick start; stick_start; slide_length; stick_graze; "
                                   "stick_end; with a yielding spring yield_graze, "
                                   "yield_start, coincidence), "
                                   "or the smooth bifurcation continued"}),
        "bifurcation": ("point", flags, {
            "long_name": "kind of boundary",
            "flag_values": np.array(sorted(BIFURCATIONS), np.int8),
            "flag_meanings": " ".join(BIFURCATIONS[k] for k in sorted(BIFURCATIONS))}),
        "margin": ("point", [c.pt.margins.get(c.name, math.nan) for c in curve],
                   {**f, "long_name": "the vanishing margin at the located orbit (NaN for a "
                                      "smooth bifurcation)"}),
        "max_multiplier": ("point", mx, {**f, "long_name": "largest Floquet multiplier modulus"}),
        "signature": ("point", np.array([p.sig for p in pts], dtype=object),
                      {"long_name": "event sequence of the orbit over its period"}),
        "residual": ("point", resid, {**f, "long_name": "max|P^p(y) - y| / (1 + max|y|) from "
                                                        "an independent stickslip.simulate run"}),
    }, coords={"point": ("point", np.arange(n), {"long_name": "curve point", "units": "1"}),
               parameter2: ("point", [c.vals[parameter2] for c in curve],
                            {**f, "long_name": table[parameter2][-1]})})
    if plastic:
        ds["z"] = ("point", [p.u[2] for p in pts],
                   {**f, "long_name": "plastic part of the spring at forcing phase 0"})
    ds.attrs.update({"Conventions": "CF-1.10", "parameter": parameter, "parameter2": parameter2,
                     "period": m.p, "end_reason": end_reason, "kernel_runs": m.n_runs,
                     "wall_time_s": wall,
                     **{k: v for k, v in params.items() if k not in (parameter, parameter2)}})
    return ds
