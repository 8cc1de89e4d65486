"""Branch switching at a period doubling: the doubled orbit, continued (issue 26).

At a period doubling of a period-``p`` orbit (a multiplier ``mu = -1`` at
``lam_pd``, state ``y_pd``) a period-``2p`` orbit branches off: it is a fixed
point of ``P^(2p)`` with ``y = y_pd + s e + O(s^2)``, ``lam = lam_pd + c s^2 +
O(s^3)``, ``e`` the eigenvector of ``mu = -1``.  Its first point is located by
Newton on the bordered system ``[P^(2p)(y; lam) - y; e . (y - y_pd) - s] = 0``
in ``(y, lam)`` (the period-``p`` orbit solves it too, but only at a parameter
``s / (e . dy/dlam)`` away; the doubled one is ``c s^2`` away and is the one
Newton finds from ``(y_pd + s e, lam_pd)``), checked not to be the period-``p``
orbit, and the branch is then continued by :func:`continue_orbit` with period
``2p``.
"""

from __future__ import annotations

import math

import numpy as np

from stickslip.model.params import ParameterError
from .branch import _FLAG, ContinuationError, _evaluated, continue_orbit
from .orbit import Model, check_parameter

__all__ = ["continue_doubled"]

_MODEL = ("zeta", "a_A", "Omega_A", "phi_A")


def _bordered(model, y_pd, lam_pd, e, s, tol, max_iter=30):
    """``(y, lam, Evaluation)`` of the period-2p orbit with ``e . (y - y_pd) = s``, or None."""
    u = np.r_[y_pd + s * e, lam_pd]
    last = math.inf
    for it in range(max_iter):
        ev = _evaluated(model, u)
        if ev is None:
            return None
        rn = ev.rnorm(u[:2])
        g = float(e @ (u[:2] - y_pd) - s)
        if rn <= tol and abs(g) <= 1e-14 * (1.0 + abs(s)):
            return u[:2].copy(), float(u[2]), ev
        if it >= 4 and rn >= last:
            return None
        last = rn
        dl = model.d_lambda(u[:2], u[2], ev.counts)
        if not np.all(np.isfinite(dl)):
            return None
        J = np.vstack([np.column_stack([ev.monodromy - np.eye(2), dl]), np.r_[e, 0.0]])
        try:
            du = np.linalg.solve(J, -np.r_[ev.residual, g])
        except np.linalg.LinAlgError:
            return None
        u = u + du
    return None


def continue_doubled(branch, *, stop, index=None, amplitude=1e-2, tol=1e-12, **options):
    """Switch to the period-doubled orbit at a located period doubling and continue it.

    Parameters
    ----------
    branch : xarray.Dataset
        A branch from :func:`continue_orbit` with a ``period_doubling`` point, of the
        linear spring (a yielding spring's branch, on ``(x, v, z)``, is refused).
    stop : float
        End value of the branch's parameter for the doubled orbit.  It must lie on
        the side of the period doubling where the doubled orbit exists (found
        from its first point; the message says which side).
    index : int, optional
        The ``step`` of the period doubling (default: the first one).
    amplitude : float
        ``s``: distance of the first doubled point from the period doubling along
        the multiplier's eigenvector (tried as ``s``, ``-s``, then halved, down to
        ``s / 64``), in (0, 1].
    tol : float
        Newton's tolerance on the scaled residual.
    **options
        Passed to :func:`continue_orbit` (``step``, ``max_step``, ``min_step``,
        ``max_steps``, ``through_signature_changes``).

    Returns
    -------
    xarray.Dataset
        :func:`continue_orbit`'s dataset of the period-``2p`` orbit, with the
        attributes ``switched_from`` (the period doubling), ``doubling``
        (``supercritical``: the doubled orbit exists where the period-``p`` orbit is
        unstable; ``subcritical``: where it is stable) and
        ``doubling_coefficient`` (``c`` in ``lam - lam_pd = c s^2``, from the first
        point).

    Raises
    ------
    ParameterError
        No period doubling at ``index``, ``stop``/``amplitude`` outside its range, or a
        branch of the yielding spring (``alpha``, ``u_y``: not supported, before any run).
    ContinuationError
        No doubled orbit next to the period doubling, or ``stop`` on the side where
        it does not exist.
    """
    parameter = branch.attrs.get("parameter")
    if parameter not in branch.coords:
        raise ParameterError("branch must be a dataset of continue_orbit (its 'parameter' "
                             "attribute names a coordinate)")
    spring = [k for k in ("alpha", "u_y") if k in branch.attrs or k in branch.coords]
    if spring or "z" in branch:
        raise ParameterError(f"branch: continue_doubled switches on the linear spring's "
                             f"branches only; this one has a yielding spring "
                             f"({', '.join(spring) or 'z'} given): no period-doubling switch on "
                             f"the section of (x, v, z) yet")
    flags = branch["bifurcation"].values
    pds = np.flatnonzero(flags == _FLAG["period_doubling"])
    if index is None:
        if pds.size == 0:
            raise ParameterError("the branch has no located period doubling (bifurcation "
                                 "flag period_doubling)")
        index = int(pds[0])
    if int(index) != index or not 0 <= index < flags.size or flags[index] != \
            _FLAG["period_doubling"]:
        raise ParameterError(f"index must be a step with bifurcation period_doubling, one of "
                             f"{pds.tolist()}; got {index!r}")
    if not (isinstance(amplitude, (int, float)) and 0 < amplitude <= 1):
        raise ParameterError(f"amplitude must be a number in (0, 1], got {amplitude!r}")
    stop = check_parameter(parameter, stop, f"stop (the end value of {parameter})")
    pt = branch.isel(step=int(index))
    p = int(pt["period"])
    lam_pd = float(pt[parameter])
    y_pd = np.array([float(pt["x"]), float(pt["v"])])
    params = {k: float(branch.attrs[k]) for k in ("a", "Omega", "eta", *_MODEL)
              if k in branch.attrs and k != parameter}
    params[parameter] = lam_pd
    m1 = Model(params, parameter, p)
    ev1 = m1.evaluate(y_pd, lam_pd)
    mu, vec = np.linalg.eig(ev1.monodromy)
    k = int(np.argmin(np.abs(mu + 1.0)))
    if abs(mu[k] + 1.0) > 1e-6:
        raise ContinuationError(f"no multiplier -1 at the period doubling ({parameter}="
                                f"{lam_pd!r}): {mu}")
    e = np.real(vec[:, k])
    e = e / np.linalg.norm(e)
    m2 = Model(params, parameter, 2 * p)
    scale = 1.0 + float(np.max(np.abs(y_pd)))
    got = None
    s = float(amplitude)
    while got is None and s >= amplitude / 64:
        for sign in (1.0, -1.0):
            r = _bordered(m2, y_pd, lam_pd, e, sign * s * scale, tol)
            if r is None:
                continue
            y, lam, ev = r
            img, _ = m1.image(y, lam)
            # the period-p orbit solves the bordered system too: refuse it
            if np.max(np.abs(img - y)) > 0.1 * s * scale:
                got = (y, lam, sign * s * scale)
                break
        s /= 2
    if got is None:
        raise ContinuationError(f"no period-{2 * p} orbit found next to the period doubling "
                                f"at {parameter}={lam_pd!r} (amplitudes {amplitude:g} ... "
                                f"{amplitude / 64:g} along the multiplier's eigenvector)")
    y, lam, s_used = got
    side = 1.0 if lam > lam_pd else -1.0
    if (stop - lam_pd) * side <= 0:
        raise ContinuationError(
            f"the period-{2 * p} orbit exists on the side {parameter} "
            f"{'>' if side > 0 else '<'} {lam_pd!r} of the period doubling; stop={stop!r} "
            f"lies on the other side")
    # stability of the period-p orbit on the doubled orbit's side: the next branch step
    k_side = int(index) + (1 if (float(branch[parameter][min(index + 1, flags.size - 1)])
                                 - lam_pd) * side > 0 else -1)
    k_side = min(max(k_side, 0), flags.size - 1)
    unstable_there = float(branch["max_multiplier"][k_side]) > 1.0
    start = dict(params)
    start[parameter] = lam
    kw = {kk: start.pop(kk) for kk in _MODEL if kk in start}
    ds = continue_orbit(start.pop("a"), start.pop("Omega"), start.pop("eta"),
                        parameter=parameter, stop=stop, x0=float(y[0]), v0=float(y[1]),
                        period=2 * p, tol=tol, **options, **kw)
    ds.attrs.update({
        "switched_from": f"period_doubling of the period-{p} orbit at {parameter}={lam_pd!r}",
        "doubling": "supercritical" if unstable_there else "subcritical",
        "doubling_coefficient": (lam - lam_pd) / (s_used * s_used),
    })
    return ds
