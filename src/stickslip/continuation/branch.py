"""Pseudo-arclength continuation of periodic orbits of the stroboscopic map.

A period-``p`` orbit is a zero of ``R(y, lam) = P^p(y; lam) - y`` with ``y = (x, v)``
the state at forcing phase 0 and ``lam`` the free parameter (with a yielding spring
``y = (x, v, z)``, the model of :mod:`.hysteretic_orbit`; the loop is the same).  The
branch is followed in ``u = (x, v, lam)`` by a tangent predictor and a Newton corrector
on the bordered system ``[R(u); t . (u - u_pred)] = 0``:

* ``dR/dy = M - I`` is exact (the kernel's monodromy through phase flows and
  saltation matrices), ``dR/dlam`` is a central difference of the kernel map
  (:meth:`Model.d_lambda`).  The difference only makes Newton's rate slightly
  less than quadratic; it cannot move a converged point, because convergence
  is judged on the residual ``R`` itself, which the kernel computes exactly
  (event times to 1e-13).
* A step is accepted when Newton converges (scaled residual <= ``tol``), the
  event signature over ``p`` periods is the branch's, the corrector moved less
  than the step, and the tangent turned by less than ~25 degrees; otherwise it
  is halved.  Fast convergence lengthens it (up to ``max_step``).
* Bifurcations are located, not stepped over: between two accepted points the
  zero of a test function is solved for along the predictor line (Illinois
  regula falsi on corrected points, each an orbit): the tangent's parameter
  component (fold, mu = +1), ``det(M - I)`` with the parameter monotone
  (branch point, e.g. a pitchfork), ``det(M + I)`` (period doubling, mu = -1)
  and ``det M - 1`` on a complex pair (Neimark-Sacker).  A step refused because
  the event signature changed is traced to the event-structure margin that
  vanishes (:meth:`Model.structure`), whose zero is solved for by a secant
  iteration in the parameter from the branch side (each iterate an orbit
  located by Newton at fixed parameter, with the branch's signature).  Also a
  step that cannot be shortened below ``min_step`` while the tangent turns
  sharply is accepted (a fold next to a non-smooth boundary).  A multiplier
  that touches +1 and returns (a neutral family of orbits crossing the
  branch, e.g. the sliding cycle at Omega = 1/2) is located as the maximum of
  the largest real multiplier.
"""

from __future__ import annotations

import math
import time

import numpy as np
import xarray as xr

from stickslip.model.params import ParameterError
from .hysteretic_orbit import HystereticModel, hysteretic_setup, wants_hysteretic
from .orbit import (PARAMETERS, Model, _plain, canonical_signature, check_parameter,
                    start_velocity)

__all__ = ["continue_orbit", "BIFURCATIONS", "ContinuationError", "locate_orbit"]

#: CF flag values -> meanings of the ``bifurcation`` variable.
BIFURCATIONS = {0: "none", 1: "fold", 2: "period_doubling", 3: "neimark_sacker",
                4: "grazing", 5: "signature_change", 6: "end", 7: "neutral", 8: "branch_point"}
_FLAG = {v: k for k, v in BIFURCATIONS.items()}

#: Which bifurcation a vanishing event-structure margin is.
_MARGIN_FLAG = {"graze": "grazing", "reversal": "grazing", "stick_start": "signature_change",
                "slide_length": "signature_change", "stick_graze": "grazing",
                "stick_end": "grazing", "yield_graze": "grazing", "yield_start": "grazing",
                "coincidence": "signature_change"}


class ContinuationError(RuntimeError):
    """No orbit could be located or continued (the message says where and why)."""


class _Point:
    """A corrected branch point: state, parameter, monodromy, tangent and structure."""

    __slots__ = ("u", "M", "t", "iters", "rnorm", "sig", "margins", "counts", "pos")

    def __init__(self, u, M, t, iters, rnorm, counts):
        self.u, self.M, self.t, self.iters, self.rnorm = u, M, t, iters, rnorm
        self.counts = counts
        self.sig = None
        self.margins = None
        self.pos = 0.0  # arclength coordinate along the branch (for ordering)

    @property
    def mu(self):
        return np.linalg.eigvals(self.M)


def _tangent(J, t_ref=None):
    """Unit null vector of the 2 x 3 Jacobian ``J`` (cross product of its rows), or of
    the 3 x 4 one of the yielding spring's section (the last right singular vector;
    None where ``J`` is rank deficient, as on a family of orbits)."""
    if J.shape[0] == 2:
        t = np.cross(J[0], J[1])
        nt = np.linalg.norm(t)
        if not nt > 0:
            return None
        t = t / nt
    else:
        _, sv, vt = np.linalg.svd(J)
        if not sv[-1] > 1e-10 * sv[0]:
            return None
        t = vt[-1]
    if t_ref is not None and float(t @ t_ref) < 0:
        t = -t
    return t


def _jacobian(model, u, M, counts):
    y, lam = u[:-1], u[-1]
    dl = model.d_lambda(y, lam, counts)
    return np.column_stack([M - np.eye(len(y)), dl])


def locate_orbit(model, y, lam, *, tol, max_iter=30):
    """Newton at fixed parameter: a fixed point of ``P^p`` near ``y``.

    Returns
    -------
    (y, Evaluation) or None when Newton does not converge within ``max_iter``.
    """
    y = np.array(y, dtype=float)
    last = math.inf
    for it in range(max_iter):
        ev = model.evaluate(y, lam)
        if not ev.ok:
            return None
        rn = ev.rnorm(y)
        if rn <= tol:
            return y, ev
        if it >= 4 and rn >= last:
            return None
        last = rn
        A = ev.monodromy - np.eye(len(y))
        if not abs(np.linalg.det(A)) > 1e-14:
            return None
        y = y + np.linalg.solve(A, -ev.residual)
    return None


def _evaluated(model, u):
    """The orbit model evaluated at ``u = (x, v, [z,] parameter)``; None where the
    parameter leaves its range or the run does not end cleanly."""
    try:
        model.check(u[-1])
    except ParameterError:
        return None
    ev = model.evaluate(u[:-1], u[-1])
    return ev if ev.ok else None


def _correct(model, u_pred, t, *, tol, max_iter, lam_fixed=None):
    """Newton on ``[R(u); t . (u - u_pred)] = 0`` (or at ``lam = lam_fixed``).

    Returns a :class:`_Point` (tangent oriented along ``t``) or None.
    """
    u = np.array(u_pred, dtype=float)
    if lam_fixed is not None:
        u[-1] = lam_fixed
    last = math.inf
    for it in range(max_iter + 1):
        ev = _evaluated(model, u)
        if ev is None:
            return None
        rn = ev.rnorm(u[:-1])
        J = _jacobian(model, u, ev.monodromy, ev.counts)
        if not np.all(np.isfinite(J)):
            return None
        if rn <= tol:
            tn = _tangent(J, t)
            if tn is None:
                return None
            return _Point(u, ev.monodromy, tn, it, rn, ev.counts)
        if it == max_iter or (it >= 3 and rn >= last):
            return None
        last = rn
        if lam_fixed is None:
            A = np.vstack([J, t])
            b = -np.concatenate([ev.residual, [t @ (u - u_pred)]])
        else:
            A = np.vstack([J, np.eye(len(u))[-1]])
            b = -np.concatenate([ev.residual, [0.0]])
        try:
            du = np.linalg.solve(A, b)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(du)):
            return None
        u = u + du
    return None


def _top_real(M):
    """The largest real multiplier (-inf for a complex pair): a neutral point has it at +1."""
    mu = np.linalg.eigvals(M)
    re = [m.real for m in mu if abs(m.imag) <= 1e-12 * max(1.0, abs(m))]
    return max(re) if re else -math.inf


def _tests(pt):
    """Smooth test functions at a point: fold, period doubling, Neimark-Sacker."""
    M = pt.M
    if M.shape[0] != 2:
        return _tests_det(pt)
    tr, det = M[0, 0] + M[1, 1], np.linalg.det(M)
    complex_pair = tr * tr - 4 * det < 0
    return {"fold": pt.t[2], "branch_point": 1.0 - tr + det, "period_doubling": 1.0 + tr + det,
            "neimark_sacker": (det - 1.0) if complex_pair else math.nan}


def _tests_det(pt):
    """:func:`_tests` of an n x n monodromy: ``det(I - M)``, ``det(I + M)`` and, on a
    complex pair, its squared modulus less 1 (the 2 x 2 forms' values)."""
    M = pt.M
    eye = np.eye(M.shape[0])
    mu = np.linalg.eigvals(M)
    pair = [m for m in mu if m.imag > 1e-12 * max(1.0, abs(m))]
    return {"fold": pt.t[-1], "branch_point": float(np.linalg.det(eye - M)),
            "period_doubling": float(np.linalg.det(eye + M)),
            "neimark_sacker": (abs(pair[0]) ** 2 - 1.0) if pair else math.nan}


class _Branch:
    """The continuation loop and its bookkeeping."""

    def __init__(self, model, *, tol, max_iter, step, min_step, max_step, max_steps,
                 stop, margin_tol, through):
        self.m = model
        self.tol, self.max_iter = tol, max_iter
        self.h, self.min_step, self.max_step = step, min_step, max_step
        self.max_steps, self.stop = max_steps, stop
        self.margin_tol = margin_tol
        self.through = through
        self.stop_flags = ()  # located bifurcations that end the branch (boundary curves)
        self.stopped = None
        self.points, self.flags, self.notes = [], [], []
        self.end_reason = None
        self.n_rejected = 0

    # -- helpers ----------------------------------------------------------------
    def structure(self, pt):
        if pt.sig is None:
            pt.sig, pt.margins = self.m.structure(pt.u[:-1], pt.u[-1])
        return pt

    def corrected(self, base, s, sig=None):
        """Corrected point at distance ``s`` along ``base``'s tangent (None if refused)."""
        pt = _correct(self.m, base.u + s * base.t, base.t, tol=self.tol, max_iter=self.max_iter)
        if pt is None or np.linalg.norm(pt.u - (base.u + s * base.t)) > max(abs(s), 1e-12):
            return None
        pt.pos = base.pos + s
        self.structure(pt)
        if sig is not None and canonical_signature(pt.sig) != canonical_signature(sig):
            return None
        return pt

    def add(self, pt, flag="none", note=""):
        self.points.append(self.structure(pt))
        self.flags.append(_FLAG[flag])
        self.notes.append(note)

    # -- location of smooth bifurcations -----------------------------------------
    def locate_sign_change(self, p0, p1, s1, name):
        """Zero of test ``name`` between ``p0`` (s = 0) and ``p1`` (s = s1): Illinois."""
        f0, f1 = _tests(p0)[name], _tests(p1)[name]
        lo, hi, flo, fhi = 0.0, s1, f0, f1
        best = None
        side = 0
        for _ in range(80):  # superlinear; 80 bounds it with a clear outcome
            s = hi - fhi * (hi - lo) / (fhi - flo)
            if not (lo < s < hi):
                s = 0.5 * (lo + hi)
            pt = self.corrected(p0, s, p0.sig)
            if pt is None:
                return None
            f = _tests(pt)[name]
            best = pt
            if f == 0 or abs(hi - lo) <= 1e-14 * max(1.0, abs(s1)):
                break
            if (f > 0) == (fhi > 0):
                hi, fhi = s, f
                if side == -1:
                    flo *= 0.5
                side = -1
            else:
                lo, flo = s, f
                if side == 1:
                    fhi *= 0.5
                side = 1
            if abs(f) <= 1e-14:
                break
        return best

    # -- location of event-structure boundaries ----------------------------------
    def locate_margin(self, prev, p0, s_fail):
        """Zero of the vanishing event-structure margin beyond ``p0`` (towards ``s_fail``).

        The margin is the one whose linear extrapolation from the last two
        accepted points vanishes first.  Its zero is solved for in the
        parameter itself: a secant iteration on ``margin(lam)``, each value from
        an orbit located by Newton at fixed ``lam`` (exact monodromy, no
        parameter derivative -- next to the boundary the map may jump within
        any finite-difference step) with the branch's signature, no farther
        from its predictor than the predicted move and with a smaller margin
        than the last (not the other branch of a nearby fold).  The secant
        aims 0.1 % short of its root, so that it approaches from the branch
        side; an iterate off the branch (no orbit, another signature, a
        negative margin) halves the interval instead.
        Returns (point, margin name) or (None, name of the nearest margin).
        """
        m0 = p0.margins
        for k in self.m.margin_names:  # margins already at the tolerance count first
            if math.isfinite(m0[k]) and m0[k] <= self.margin_tol:
                return p0, k
        if prev is None or abs(p0.t[-1]) == 0.0:
            return None, None
        lam0, lam_prev = p0.u[-1], prev.u[-1]
        cands = []
        for k in self.m.margin_names:
            a_, b_ = prev.margins[k], m0[k]
            if math.isfinite(a_) and math.isfinite(b_) and b_ < a_ and lam0 != lam_prev:
                cands.append((b_ / (a_ - b_), k))
        if not cands:
            return None, None
        name = min(cands)[1]
        dydl = p0.t[:-1] / p0.t[-1]
        lo, hi = lam0, lam0 + s_fail * p0.t[-1]  # the branch side is lo; hi may be off it
        pts = [(lam_prev, prev.margins[name]), (lam0, m0[name])]
        best = p0
        for _ in range(100):  # bounded: secant steps and halvings
            (la, ma), (lb, mb) = pts[-2], pts[-1]
            if abs(mb) <= self.margin_tol or abs(hi - lo) <= 4e-16 * max(1.0, abs(lo)):
                break
            l_star = lb - mb * (lb - la) / (mb - ma) if mb != ma else math.nan
            l_try = lo + (1.0 - 1e-3) * (l_star - lo) if math.isfinite(l_star) else math.nan
            if not (min(lo, hi) < l_try < max(lo, hi)):
                l_try = 0.5 * (lo + hi)
            try:
                self.m.check(l_try)
            except ParameterError:
                hi = l_try
                continue
            y_pred = best.u[:-1] + (l_try - best.u[-1]) * dydl
            got = locate_orbit(self.m, y_pred, l_try, tol=self.tol, max_iter=self.max_iter)
            if got is None:
                hi = l_try
                continue
            y, ev = got
            # the same branch: Newton moved less than the predicted move (not across a
            # nearby fold to the other branch), and the margin keeps decreasing
            move = abs(l_try - best.u[-1]) * np.max(np.abs(dydl))
            if np.max(np.abs(y - y_pred)) > max(move, 1e-9 * (1.0 + np.max(np.abs(y)))):
                hi = l_try
                continue
            sig, margins = self.m.structure(y, l_try)
            # (a margin within the tolerance below 0 on the branch's signature is a
            # touch at the rounding level: accepted)
            if (canonical_signature(sig) != canonical_signature(p0.sig)
                    or not margins[name] >= -self.margin_tol
                    or not margins[name] < best.margins[name]):
                hi = l_try
                continue
            lo = l_try
            pt = _Point(np.append(y, l_try), ev.monodromy, p0.t.copy(), 0,
                        ev.rnorm(y), ev.counts)
            pt.sig, pt.margins = sig, margins
            pt.pos = p0.pos + float((pt.u - p0.u) @ p0.t)
            best = pt
            pts.append((l_try, margins[name]))
        if not abs(best.margins[name]) <= self.margin_tol:
            return None, name
        return best, name

    # -- the loop ---------------------------------------------------------------
    def run(self, start, direction):
        m = self.m
        cur = self.structure(start)
        self.add(cur)
        prev = None
        stop = self.stop
        for _ in range(self.max_steps):
            if self.stopped:
                self.end_reason = f"{self.stopped} located"
                return
            lam = cur.u[-1]
            if (stop - lam) * direction <= 0:
                self.end_reason = "stop reached"
                self.flags[-1] = _FLAG["end"]
                return
            h = self.h
            if cur.t[-1] != 0 and (stop - (lam + h * cur.t[-1])) * direction < 0:
                # the step would pass the stop value: land on it exactly
                if self._land(cur):
                    return
                h = 0.5 * abs((stop - lam) / cur.t[-1])
                if h < self.min_step:
                    self.end_reason = (f"no orbit at {m.parameter}={_plain(stop)} (the stop) "
                                       f"within min_step={self.min_step:g}")
                    self.flags[-1] = _FLAG["end"]
                    return
                self.h = h
            nxt = self.corrected(cur, h)
            ok = nxt is not None and canonical_signature(nxt.sig) == canonical_signature(cur.sig)
            # the tangent may turn by at most ~25 degrees per step -- unless the step
            # cannot be shortened any more (a fold sharper than min_step: accepted,
            # the fold test function then locates it)
            ok = ok and (float(nxt.t @ cur.t) > 0.9 or h / 2 < self.min_step)
            if not ok:
                self.n_rejected += 1
                if h / 2 >= self.min_step:
                    self.h = h / 2
                    continue
                # the step cannot be shortened any more: an event-structure boundary
                # (or the branch cannot be followed) between cur and cur + h t
                pt, name = self.locate_margin(prev, cur, max(h, 1e-12))
                if pt is None:
                    near = (f" (nearest: {name} = {cur.margins[name]:.3g})"
                            if name else "")
                    self.end_reason = (f"step below min_step={self.min_step:g} at "
                                       f"{m.parameter}={float(lam)!r} without an identified "
                                       f"event-structure boundary{near}")
                    self.flags[-1] = _FLAG["end"]
                    return
                if pt is not cur:
                    self.add(pt, _MARGIN_FLAG[name], name)
                else:
                    self.flags[-1] = _FLAG[_MARGIN_FLAG[name]]
                    self.notes[-1] = name
                # does the orbit persist with a new signature?
                after = self.corrected(pt, 1e-6 * (1.0 + np.linalg.norm(pt.u))) \
                    if self.through else None
                if after is None or canonical_signature(after.sig) == canonical_signature(pt.sig):
                    self.end_reason = (f"event-structure boundary ({name}) at "
                                       f"{m.parameter}={float(pt.u[-1])!r}: the orbit does not "
                                       "persist "
                                       "with another signature" if self.through else
                                       f"event-structure boundary ({name})")
                    return
                prev, cur = None, after
                self.add(cur)
                self.h = max(self.min_step, min(self.max_step, 1e-3))
                continue
            # the corrected point passed the stop value: land on it exactly
            if (stop - nxt.u[-1]) * direction < 0 and self._land(cur):
                return
            self._bifurcations(cur, nxt, h)
            self.add(nxt)
            prev, cur = cur, nxt
            if nxt.iters <= 2:
                self.h = min(self.max_step, 1.5 * h)
            elif nxt.iters >= 5:
                self.h = max(self.min_step, 0.7 * h)
        self.end_reason = f"max_steps={self.max_steps} reached"
        self.flags[-1] = _FLAG["end"]

    def _land(self, cur):
        """The last point at ``parameter = stop`` exactly (True when it is on the branch)."""
        lam = cur.u[-1]
        if cur.t[-1] == 0:
            return False
        s = (self.stop - lam) / cur.t[-1]
        last = _correct(self.m, cur.u + s * cur.t, cur.t, tol=self.tol, max_iter=self.max_iter,
                        lam_fixed=self.stop)
        if last is None:
            return False
        self.structure(last)
        if canonical_signature(last.sig) != canonical_signature(cur.sig):
            return False
        last.pos = cur.pos + float((last.u - cur.u) @ cur.t)
        self._bifurcations(cur, last, float((last.u - cur.u) @ cur.t))
        self.add(last, "end")
        self.end_reason = "stop reached"
        return True

    def _bifurcations(self, p0, p1, s1):
        """Locate smooth bifurcations between accepted points and append them in order."""
        found = []
        t0, t1 = _tests(p0), _tests(p1)
        for name in ("fold", "branch_point", "period_doubling", "neimark_sacker"):
            a, b = t0[name], t1[name]
            if name == "branch_point" and (t0["fold"] > 0) != (t1["fold"] > 0):
                continue  # det(M - I) changes sign at a fold too: that one is the fold
            if math.isfinite(a) and math.isfinite(b) and (a > 0) != (b > 0) and a != 0:
                pt = self.locate_sign_change(p0, p1, s1, name)
                if pt is not None:
                    found.append((float((pt.u - p0.u) @ p0.t), pt, name))
        # neutral: the largest real multiplier near +1 with a local maximum around p0
        if len(self.points) >= 2:
            pm = self.points[-2]
            q = [_top_real(x.M) for x in (pm, p0, p1)]
            if q[1] >= q[0] and q[1] >= q[2] and q[1] > 1.0 - 0.2 and pm.sig == p0.sig:
                back = float((pm.u - p0.u) @ p0.t)
                # maximise over [back, s1] along p0's line (p0 at 0)
                pt = self.locate_neutral_two_sided(p0, back, s1)
                if pt is not None and abs(_top_real(pt.M) - 1.0) <= 1e-6:
                    found.append((float((pt.u - p0.u) @ p0.t), pt, "neutral"))
        for _, pt, name in found:
            if any(np.array_equal(pt.u, q.u) for q in self.points):
                continue
            self.add(pt, name)  # ordered by ``pos`` when the dataset is built
            if name in self.stop_flags:
                self.stopped = name

    def locate_neutral_two_sided(self, p0, back, s1):
        """Maximum of the largest real multiplier on [back, s1] of ``p0``'s line (golden)."""
        gr = (math.sqrt(5.0) - 1.0) / 2.0
        lo, hi = back, s1

        def f(s):
            pt = self.corrected(p0, s, p0.sig) if s != 0 else p0
            return (-_top_real(pt.M), pt) if pt is not None else (math.inf, None)

        c, d = hi - gr * (hi - lo), lo + gr * (hi - lo)
        (fc, pc), (fd, pd) = f(c), f(d)
        for _ in range(100):  # golden section, bounded
            if hi - lo <= 1e-10 * max(1.0, abs(s1)):
                break
            if fc < fd:
                hi, d, fd, pd = d, c, fc, pc
                c = hi - gr * (hi - lo)
                fc, pc = f(c)
            else:
                lo, c, fc, pc = c, d, fd, pd
                d = lo + gr * (hi - lo)
                fd, pd = f(d)
        return pc if fc < fd else pd


_MODEL_KEYS = ("zeta", "a_A", "Omega_A", "phi_A")
_UNITS = {"a": "1", "Omega": "1", "eta": "1", "zeta": "1", "a_A": "1", "Omega_A": "1"}


def unpack_system(a, Omega, eta, model):
    """``(a, Omega, eta, model keywords)`` from a :class:`stickslip.System` or from themselves.

    Raises
    ------
    ParameterError
        A system given together with model parameters, or ``Omega``/``eta`` missing.
    """
    from stickslip.model.system import System

    if isinstance(a, System):
        if Omega is not None or eta is not None or model:
            raise ParameterError("give either a System or the model parameters (a, Omega, eta, "
                                 "zeta, a_A, Omega_A, phi_A), not both")
        a.require_linear_spring("continuation")
        kw = {k: v for k, v in a.model_kwargs().items() if v is not None}
        return a.a, a.Omega, a.eta, kw
    if Omega is None or eta is None:
        raise ParameterError("Omega and eta are required (or pass a System as the first "
                             "argument)")
    return a, Omega, eta, model


def _validated(a, Omega, eta, parameter, stop, x0, v0, period, model, options):
    """Check every input before any work; returns (params dict, stop, period or None)."""
    if parameter not in PARAMETERS:
        raise ParameterError(f"parameter must be one of {sorted(PARAMETERS)}, got {parameter!r}")
    unknown = set(model) - set(_MODEL_KEYS)
    if unknown:
        raise ParameterError(f"unknown model keyword(s) {sorted(unknown)}; allowed: "
                             f"{list(_MODEL_KEYS)}")
    params = {"a": check_parameter("a", a), "Omega": check_parameter("Omega", Omega),
              "eta": check_parameter("eta", eta)}
    for k in ("zeta", "a_A", "Omega_A"):
        if model.get(k) is not None:
            params[k] = check_parameter(k, model[k])
    if "phi_A" in model:
        phi = float(model["phi_A"])
        if not (0.0 <= phi < 2 * math.pi):
            raise ParameterError(f"phi_A (spring-support phase) must lie in [0, 2 pi), got "
                                 f"{_plain(model['phi_A'])}")
        params["phi_A"] = phi
    if parameter in ("zeta", "a_A", "Omega_A") and parameter not in params:
        params[parameter] = {"zeta": 0.0, "a_A": 0.0, "Omega_A": params["Omega"]}[parameter]
    # P^p is the map of a periodic system only when the spring support moves with the
    # base's frequency: Omega_A = Omega (then it follows Omega along the branch)
    if parameter == "Omega_A":
        raise ParameterError("parameter 'Omega_A' cannot be continued: the phase-0 map is a "
                             "map of a periodic system only at Omega_A = Omega (the support "
                             "then follows Omega)")
    if "Omega_A" in params:
        if (params.get("a_A") or parameter == "a_A") and params["Omega_A"] != params["Omega"]:
            raise ParameterError(f"Omega_A must equal Omega when the spring support moves "
                                 f"(a_A > 0): the phase-0 map is then periodic; got Omega_A="
                                 f"{_plain(params['Omega_A'])}, Omega={_plain(params['Omega'])}")
        del params["Omega_A"]
    stop = check_parameter(parameter, stop, f"stop (the end value of {parameter})")
    if stop == params[parameter]:
        raise ParameterError(f"stop must differ from the start value {parameter}="
                             f"{_plain(params[parameter])}")
    return params, stop, _validated_options(x0, v0, period, options)


def _validated_options(x0, v0, period, options):
    """Check the start guess, the period and the options; returns the period or None."""
    if (x0 is None) != (v0 is None):
        raise ParameterError("x0 and v0 must be given together (or neither)")
    if x0 is not None and not (math.isfinite(float(x0)) and math.isfinite(float(v0))):
        raise ParameterError(f"x0 and v0 must be finite, got {_plain(x0)}, {_plain(v0)}")
    if period is not None:
        if int(period) != period or not 1 <= int(period) <= 64:
            raise ParameterError(f"period must be an integer in [1, 64], got {_plain(period)}")
        period = int(period)
    for k in ("step", "max_step", "min_step", "tol"):
        v = options[k]
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{k} must be a finite number > 0, got {_plain(v)}")
    if not options["min_step"] <= options["step"] <= options["max_step"]:
        raise ParameterError(f"need min_step <= step <= max_step, got "
                             f"{_plain(options['min_step'])}, {_plain(options['step'])}, "
                             f"{_plain(options['max_step'])}")
    if not 1e-15 <= options["tol"] <= 1e-6:
        raise ParameterError(f"tol must lie in [1e-15, 1e-6], got {_plain(options['tol'])}")
    ms = options["max_steps"]
    if int(ms) != ms or not 1 <= ms <= 1_000_000:
        raise ParameterError(f"max_steps must be an integer in [1, 1e6], got {_plain(ms)}")
    return period


def _start(model, params, parameter, x0, v0, tol, max_iter):
    """The start point: Newton from (x0, v0), or from the settled response."""
    lam = params[parameter]
    if isinstance(model, HystereticModel):
        y0 = model.settled_guess(x0, v0)
        if y0 is None:
            raise ContinuationError(f"no periodic response (period <= 64) settled at the start "
                                    f"point {parameter}={_plain(lam)}; give x0, v0 and period")
    elif x0 is None:
        from stickslip.analysis.classification import classify

        kw = {k: params[k] for k in _MODEL_KEYS if k in params}
        c = classify(params["a"], params["Omega"], params["eta"], **kw)
        if not c.period or c.period < 1:
            raise ContinuationError(
                f"no periodic response at the start point ({c.response!r}, period "
                f"{_plain(c.period)}); give x0, v0 and period")
        if model.p == 0:
            model.p = int(c.period)
        y0 = np.array([float(c.strobe["x"][-1]), float(c.strobe["v"][-1])])
    else:
        y0 = np.array([float(x0), float(v0)])
        if model.p == 0:
            model.p = 1
    got = locate_orbit(model, y0, lam, tol=tol, max_iter=max_iter)
    if got is None:
        raise ContinuationError(
            f"Newton found no period-{model.p} orbit near ({', '.join('xvz'[:len(y0)])}) = "
            f"({', '.join(_plain(c) for c in y0)}) at {parameter}={_plain(lam)}")
    y, ev = got
    problem = model.start_problem(y, lam) if isinstance(model, HystereticModel) else None
    if problem:
        raise ContinuationError(problem)
    u = np.append(y, lam)
    J = _jacobian(model, u, ev.monodromy, ev.counts)
    t = _tangent(J)
    if t is None:
        raise ContinuationError(f"the branch tangent is undefined at the start point "
                                f"{parameter}={_plain(lam)}")
    return _Point(u, ev.monodromy, t, 0, ev.rnorm(y), ev.counts)


def continue_orbit(a, Omega=None, eta=None, *, parameter, stop, x0=None, v0=None, period=None,
                   step=0.01, max_step=0.05, min_step=1e-7, tol=1e-12, max_steps=2000,
                   through_signature_changes=True, **model):
    """Follow a period-``p`` orbit of the phase-0 stroboscopic map in one parameter.

    Pseudo-arclength continuation of a fixed point ``y = (x, v)`` of ``P^p``
    in ``u = (x, v, parameter)``, with bifurcations located on the way (see
    :mod:`stickslip.continuation.branch`).  The state Jacobian is exact (the
    kernel's monodromy through every event); the parameter derivative is a
    central difference of the kernel map.  That does not limit the accuracy of
    the branch: every point is accepted on the residual ``P^p(y) - y`` itself,
    computed exactly by the kernel, so an inexact derivative can slow Newton
    down but cannot move the point it converges to.

    Parameters
    ----------
    a, Omega, eta : float
        Start point (``a >= 0``, ``Omega > 0``, ``0 <= eta <= 1``); or a
        :class:`stickslip.System` as ``a`` (then no other model parameters).
    parameter : {"a", "Omega", "eta", "zeta", "a_A", "alpha", "u_y"}
        The continuation parameter.  (``Omega_A`` is refused: with ``a_A > 0``
        the phase-0 map is a map of a periodic system only at ``Omega_A =
        Omega``, which the support then keeps along the branch.)  With a yielding
        spring (``alpha`` and ``u_y`` given, or a System whose spring yields) the
        orbit is a fixed point on the section of ``(x, v, z)``
        (:mod:`stickslip.continuation.hysteretic_orbit`): ``alpha`` in ``[0, 1)``,
        ``u_y > 0`` finite, support A fixed.
    stop : float
        Value of ``parameter`` at which to stop (the branch is followed towards it).
    x0, v0 : float, optional
        Guess of the orbit's state at forcing phase 0; default: the response
        settled by :func:`stickslip.classify` at the start point (with a yielding
        spring: by :func:`stickslip.simulate` from rest with ``z = z0``).
    period : int, optional
        ``p`` in [1, 64]; default: the classifier's period (or 1 with ``x0, v0``).
    step, max_step, min_step : float
        Initial, largest and smallest pseudo-arclength step in (x, v, parameter).
    tol : float
        Newton's tolerance on ``max|P^p(y) - y| / (1 + max|y|)``, in [1e-15, 1e-6].
    max_steps : int
        Bound on continuation steps (accepted or refused); reaching it ends the
        branch with ``end_reason = "max_steps=... reached"``.
    through_signature_changes : bool
        At a located event-structure boundary, try to go on with the new event
        sequence (the branch ends there when the orbit does not persist).
    **model
        ``zeta``, ``a_A``, ``Omega_A`` (must equal ``Omega`` when ``a_A > 0``),
        ``phi_A`` of the extended model (its margins from its own closed forms);
        or ``alpha``, ``u_y``, ``z0`` (the guess's plastic state) and ``zeta`` of
        the yielding spring.

    Returns
    -------
    xarray.Dataset
        Along ``step``: the parameter (coordinate of its own name), ``x``, ``v``,
        ``period``, ``multiplier_real``/``multiplier_imag`` (``step, multiplier``),
        ``max_multiplier``, ``stable``, ``signature`` (event letters over ``p``
        periods: S stick start, E stick end, R reversal; Y yield start, U yield
        end), ``bifurcation`` (CF flags :data:`BIFURCATIONS`), the event-structure
        margins (``margin_graze`` ...; ``margin_yield_graze``,
        ``margin_yield_start``, ``margin_coincidence`` with a yielding spring),
        ``residual`` (scaled, from an independent :func:`stickslip.simulate` run),
        ``newton_iterations`` and ``arclength``; with a yielding spring also ``z``
        and ``z_orbit``, and three multipliers.
        Attributes: the fixed parameters, ``end_reason``, ``kernel_runs`` and
        ``wall_time_s``.

    Raises
    ------
    ParameterError
        A parameter, ``stop`` or an option outside its range (named in the message).
    ContinuationError
        No orbit at the start point, or no defined branch tangent there; with a
        yielding spring, an orbit that never yields (a family of orbits).
    """
    opts = {"step": step, "max_step": max_step, "min_step": min_step, "tol": tol,
            "max_steps": max_steps}
    if wants_hysteretic(a, parameter, model):
        params, stop = hysteretic_setup(a, Omega, eta, parameter, stop, model)
        m = HystereticModel(params, parameter, _validated_options(x0, v0, period, opts) or 0)
    else:
        a, Omega, eta, model = unpack_system(a, Omega, eta, model)
        params, stop, period = _validated(a, Omega, eta, parameter, stop, x0, v0, period,
                                          model, opts)
        m = Model(params, parameter, period or 0)
    t_start = time.perf_counter()
    max_iter = 12
    start = _start(m, params, parameter, x0, v0, tol, 30)
    direction = 1.0 if stop > params[parameter] else -1.0
    if start.t[-1] * direction < 0:
        start.t = -start.t
    br = _Branch(m, tol=tol, max_iter=max_iter, step=step, min_step=min_step,
                 max_step=max_step, max_steps=int(max_steps), stop=stop,
                 margin_tol=1e-12 * (1.0 + params["a"] * params["Omega"]),
                 through=through_signature_changes)
    br.run(start, direction)
    ds = _dataset(br, m, params, parameter)
    ds.attrs["wall_time_s"] = time.perf_counter() - t_start
    return ds


def _verify(model, u, section=False):
    """Scaled residual of ``P^p(y) - y`` from :func:`stickslip.simulate` (not the batch kernel).

    With ``section``: also the orbit's ``p`` states at forcing phase 0 (``x``, ``v``
    arrays, the first one ``y`` itself) from the same run.
    """
    from stickslip.solve.trajectory import simulate

    q = model.at(u[2])
    kw = {k: q[k] for k in _MODEL_KEYS if k in q}
    tr = simulate(q["a"], q["Omega"], q["eta"], model.p * 2 * math.pi / q["Omega"],
                  x0=float(u[0]), v0=start_velocity(u[1], q),
                  outputs=("strobe",) if section else (),
                  strobe_phase=0.0 if section else None, as_xarray=False, **kw)
    fs = tr.final_state
    res = max(abs(fs["x"] - u[0]), abs(fs["v"] - u[1])) / (1.0 + max(abs(u[0]), abs(u[1])))
    if not section:
        return res
    return res, np.asarray(tr.strobe["x"][:model.p]), np.asarray(tr.strobe["v"][:model.p])


def _dataset(br, m, params, parameter):
    order = np.argsort([p.pos for p in br.points], kind="stable")
    pts = [br.points[i] for i in order]
    flags = np.array([br.flags[i] for i in order], dtype=np.int8)
    notes = [br.notes[i] for i in order]
    n = len(pts)
    mu = np.array([np.sort_complex(p.mu)[::-1] for p in pts]).reshape(n, m.dim)
    mx = np.abs(mu).max(axis=1)
    plastic = isinstance(m, HystereticModel)
    checked = [m.verify_point(p.u) if plastic else _verify(m, p.u, section=True) for p in pts]
    state = "x, v, z" if plastic else "x, v"
    dims = ("step",)
    f = {"units": "1"}
    data = {
        "x": (dims, [p.u[0] for p in pts], {**f, "long_name": "position at forcing phase 0"}),
        "v": (dims, [p.u[1] for p in pts], {**f, "long_name": "velocity at forcing phase 0"}),
        "period": (dims, np.full(n, m.p, np.int32),
                   {"long_name": "period of the orbit in forcing periods", "units": "1"}),
        "multiplier_real": (("step", "multiplier"), mu.real,
                            {**f, "long_name": "Floquet multipliers, real part"}),
        "multiplier_imag": (("step", "multiplier"), mu.imag,
                            {**f, "long_name": "Floquet multipliers, imaginary part"}),
        "max_multiplier": (dims, mx, {**f, "long_name": "largest Floquet multiplier modulus"}),
        "stable": (dims, (mx < 1.0).astype(np.int8),
                   {"long_name": "linearly stable (all |multipliers| < 1)",
                    "flag_values": np.array([0, 1], np.int8),
                    "flag_meanings": "unstable stable"}),
        "signature": (dims, np.array([p.sig for p in pts], dtype=object),
                      {"long_name": f"event sequence over one orbit period ({m.letters}), "
                                    "from forcing phase 0"}),
        "bifurcation": (dims, flags, {
            "long_name": "bifurcation located at this step",
            "flag_values": np.array(sorted(BIFURCATIONS), np.int8),
            "flag_meanings": " ".join(BIFURCATIONS[k] for k in sorted(BIFURCATIONS))}),
        "event_boundary": (dims, np.array(notes, dtype=object),
                           {"long_name": "event-structure margin that vanishes here "
                                         f"({', '.join(m.margin_names)}; empty elsewhere)"}),
        "residual": (dims, [c[0] for c in checked],
                     {**f, "long_name": "max|P^p(y) - y| / (1 + max|y|) from an independent "
                                        "stickslip.simulate run"}),
        "newton_iterations": (dims, np.array([p.iters for p in pts], np.int32),
                              {"units": "1", "long_name": "corrector iterations"}),
        "x_orbit": (("step", "section"), np.array([c[1] for c in checked]).reshape(n, m.p),
                    {**f, "long_name": "position at forcing phase 0 after k forcing periods "
                                       "(the orbit's p points on the section; k = 0: x)"}),
        "v_orbit": (("step", "section"), np.array([c[2] for c in checked]).reshape(n, m.p),
                    {**f, "long_name": "velocity at forcing phase 0 after k forcing periods"}),
        "arclength": (dims, [p.pos for p in pts],
                      {**f, "long_name": f"pseudo-arclength in ({state}, parameter)"}),
    }
    if plastic:
        data["z"] = (dims, [p.u[2] for p in pts],
                     {**f, "long_name": "plastic part of the spring at forcing phase 0"})
        data["z_orbit"] = (("step", "section"), np.array([c[3] for c in checked]).reshape(n, m.p),
                           {**f, "long_name": "plastic part at forcing phase 0 after k forcing "
                                              "periods"})
    for k in m.margin_names:
        data[f"margin_{k}"] = (dims, [p.margins[k] for p in pts], {
            **f, "long_name": f"event-structure margin '{k}' (> 0 on the branch; "
                              "inf: the orbit has no such event)"})
    lam = [p.u[-1] for p in pts]
    meaning = m.table[parameter][-1]
    ds = xr.Dataset(data, coords={
        "step": ("step", np.arange(n), {"long_name": "continuation step", "units": "1"}),
        parameter: ("step", lam, {"units": _UNITS.get(parameter, "1"), "long_name": meaning}),
        "multiplier": ("multiplier", list(range(m.dim)),
                       {"long_name": "multiplier index, by decreasing real part", "units": "1"}),
        "section": ("section", np.arange(m.p), {"long_name": "forcing periods from the "
                                                             f"orbit's point {state}",
                                                "units": "1"})})
    ds.attrs.update({
        "Conventions": "CF-1.10",
        "title": f"period-{m.p} orbit continued in {parameter}",
        "parameter": parameter,
        **{k: v for k, v in params.items() if k != parameter},
        "end_reason": br.end_reason or "",
        "rejected_steps": br.n_rejected,
        "kernel_runs": m.n_runs,
    })
    return ds
