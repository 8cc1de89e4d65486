"""Checks against truths computed here, sharing no code path with the thing checked.

* stroboscopic samples inside a sticking phase against the kinematics of sticking,
  with the sticking intervals from the independent reference solver;
* the tangent map restarted inside a sticking phase against finite differences;
* the end of sticking against a root search on f_req;
* M, g (eq. 18-20) against the printed h evaluated in high precision over all of (0, 1);
* the Fig. 6 partition against the pointwise conditions (11), (12), (17);
* the ``undetermined`` label for runs that could not finish.
"""

import math
from functools import lru_cache

import mpmath
import numpy as np
import pytest
from reference import reference_events, stick_end_by_root

from stickslip.analysis import maps

from stickslip import simulate
from stickslip.kernels import engine as eng
from stickslip.analysis.classification import DEFAULTS, RESPONSES, analyse_records
from stickslip.solve.sweep import run_sweep

A = 10.0


# ---------------------------------------------------------------------------
# Stroboscopic samples taken while sticking
# ---------------------------------------------------------------------------

def _stick_intervals(a, Om, eta, t_end):
    """(t_start, x_start, t_end) of every sticking phase, from the reference solver."""
    ev, stuck = reference_events(a, Om, eta, t_end)
    out = []
    for i, (t, x, _, kind) in enumerate(ev):
        if kind == "stick_start":
            out.append((t, x, ev[i + 1][0] if i + 1 < len(ev) else t_end))
    return out


@pytest.mark.parametrize("Om,eta", [(0.09, 1 / 3), (0.2, 1.0)])
def test_strobe_samples_inside_sticking_phases(Om, eta):
    """While sticking the block moves with the support: x - a sin(Omega tau) keeps the value
    it had when sticking began, and v = a Omega cos(Omega tau) (v_rel = 0)."""
    T = 2 * math.pi / Om
    t_end = 3 * T
    intervals = _stick_intervals(A, Om, eta, t_end)
    checked = 0
    for phi in np.linspace(0.0, 2 * math.pi, 24, endpoint=False):
        tr = simulate(A, Om, eta, t_end, strobe_phase=float(phi), outputs=("strobe",),
                      as_xarray=False)
        for t, x, v in zip(tr.strobe["t"], tr.strobe["x"], tr.strobe["v"]):
            for t0, x0, t1 in intervals:
                if t0 + 1e-6 < t < t1 - 1e-6:
                    offset = x0 - A * math.sin(Om * t0)
                    assert x == pytest.approx(A * math.sin(Om * t) + offset, abs=1e-9)
                    assert v == pytest.approx(A * Om * math.cos(Om * t), abs=1e-12)
                    checked += 1
    assert checked >= 10


# ---------------------------------------------------------------------------
# Tangent map with section points inside sticking phases
# ---------------------------------------------------------------------------

def _one_period(Om, eta, y, phase):
    tr = simulate(A, Om, eta, 2 * math.pi / Om, x0=y[0], v0=y[1], phase0=phase, outputs=())
    return np.array([tr.final_state["x"], tr.final_state["v"]])


@pytest.mark.parametrize("Om,eta", [(0.09, 1 / 3), (0.2, 1.0)])
def test_tangent_map_restarted_inside_sticking(Om, eta):
    """Section phases that fall in sticking phases: the exact one-period Jacobian = central
    differences, both columns.  With |f_req| < eta at the section, a velocity kick makes the
    block slide for a time O(dv) and stick again, shifting the offset by O(dv^2): the true
    dv column is zero."""
    checked = {0: 0, 1: 0}
    for phi in np.linspace(0.0, 2 * math.pi, 32, endpoint=False):
        r = run_sweep(A, Om, eta, n_transient=40, n_record=3, outputs=("tangent",),
                      strobe_phase=float(phi))
        P = np.stack([r["strobe_x"][0], r["strobe_v"][0]], axis=-1)
        J = r["jacobian"][0]
        y = P[1]
        if y[1] != A * Om * math.cos(phi):
            continue  # sliding there (a sticking sample is the support's velocity exactly)
        f_req = y[0] - A * Om**2 * math.sin(phi)
        assert abs(f_req) <= 1
        np.testing.assert_allclose(_one_period(Om, eta, y, float(phi)), P[2], atol=1e-9)
        h = 1e-6
        # the dv column only where a kick re-sticks (|f_req| < eta, away from the bound)
        for j in (0, 1) if abs(f_req) < eta - 1e-3 else (0,):
            e = np.zeros(2)
            e[j] = h
            fd = (_one_period(Om, eta, y + e, float(phi))
                  - _one_period(Om, eta, y - e, float(phi))) / (2 * h)
            scale = 1 + np.abs(J[2][:, j]).max()
            np.testing.assert_allclose(J[2][:, j], fd, atol=2e-5 * scale)
            checked[j] += 1
    assert checked[0] >= 6 and checked[1] >= 2


# ---------------------------------------------------------------------------
# End of sticking: root search on f_req
# ---------------------------------------------------------------------------

def test_stick_end_against_root_search_on_f_req():
    """Fig. 5 durations and the solver's sticking phases = a grid scan + brentq on
    f_req = alpha sin(theta) + lam leaving [-1, 1] (no arcsin)."""
    rng = np.random.default_rng(5)
    n_finite = n_endless = 0
    for _ in range(60):
        Om = rng.uniform(0.1, 2.0)
        a = rng.uniform(0.2, 6.0)
        lam = rng.uniform(-1, 1)
        th0 = rng.uniform(0, 2 * np.pi)
        al = a * (1 - Om**2)
        truth = stick_end_by_root(al, lam, Om, th0)
        if math.isnan(truth):
            assert np.isnan(maps.stick_end_time(al, lam, Om, th0))
            continue
        tr = simulate(a, Om, 0.5, 4 * math.pi / Om + 1, x0=a * math.sin(th0) + lam,
                      v0=a * Om * math.cos(th0), phase0=th0)
        if math.isinf(truth):
            assert maps.stick_end_time(al, lam, Om, th0) == math.inf
            assert tr.stuck_forever and len(tr.events) == 0
            assert maps.stick_region(al, lam) == 0
            n_endless += 1
        else:
            assert maps.stick_end_time(al, lam, Om, th0) == pytest.approx(truth, abs=1e-11)
            assert tr.events["kind"][0] == "stick_end"
            assert tr.events["t"][0] == pytest.approx(truth, abs=1e-11)
            assert maps.stick_region(al, lam) in (1, 2, 3, 4, 5, 6)
            n_finite += 1
    assert n_finite > 15 and n_endless > 2


# ---------------------------------------------------------------------------
# M, g: the printed eq. (20) in 40-digit arithmetic over the whole interval
# ---------------------------------------------------------------------------



def _h_printed_mp(Om, z):
    """Eq. (20) as printed; the cancellation near z = 1 costs ~10 of the 40 digits."""
    pi = mpmath.pi
    T = mpmath.tan(pi / (2 * Om))
    return Om / mpmath.sin(pi * z) * (T * (mpmath.cos(pi * z / Om) - mpmath.cos(pi * z))
                                      - mpmath.sin(pi * z / Om))


def _local_max_mp(f, lo, hi):
    """Largest value of ``f`` near its local maximum in (lo, hi): the zero of f' (mpmath's
    numerical derivative) by the bracketing Anderson-Bjorck solver, not the golden-section
    search of the code under test; the bracket ends where f' does not change sign."""
    df = lambda zz: mpmath.diff(f, zz)  # noqa: E731
    if df(lo) * df(hi) > 0:
        return max(f(lo), f(hi))
    return f(mpmath.findroot(df, (lo, hi), solver="anderson"))


@lru_cache(maxsize=None)
def _sups_mp(Om_float):
    """(sup |h|, sup -h) over (0, 1), each by a scan of the printed formula over the whole
    interval (no reflection) and root-finding refinement of the leading local maxima."""
    with mpmath.workdps(40):
        Om = mpmath.mpf(Om_float)
        n = int(max(1000, 100 / Om_float))
        z = [(mpmath.mpf(i) + mpmath.mpf(1) / 2) / n for i in range(n)]
        hz = [_h_printed_mp(Om, zz) for zz in z]
        out = []
        for fun in (abs, lambda v: -v):
            f = [fun(v) for v in hz]
            best = max(f)
            for i in range(1, n - 1):
                if f[i] >= f[i - 1] and f[i] >= f[i + 1] and f[i] > best - 0.05 * abs(best):
                    val = _local_max_mp(lambda zz: fun(_h_printed_mp(Om, zz)),
                                        z[i - 1], z[i + 1])
                    best = max(best, val)
            out.append(float(best))
        return tuple(out)


def _g_mp(Om):
    sup_abs, _ = _sups_mp(Om)
    with mpmath.workdps(40):
        T = mpmath.tan(mpmath.pi / (2 * mpmath.mpf(Om)))
        M = max(mpmath.mpf(1), mpmath.mpf(sup_abs))
        return float(mpmath.sqrt(M**2 / mpmath.mpf(Om)**4 + T**2 / mpmath.mpf(Om)**2))


M_OMEGAS = np.array([0.137, 0.21, 0.29, 0.45, 0.55, 0.62, 0.83, 1.3, 2.7])


def test_M_and_g_against_printed_h_in_high_precision():
    """maps.M, maps.M_signed and maps.g, called on an array, = max(1, sup) of the printed
    eq. (20) found independently in 40-digit arithmetic (both suprema over all of (0, 1))."""
    sups = np.array([_sups_mp(float(o)) for o in M_OMEGAS])
    M_true = np.maximum(1.0, sups[:, 0])
    Ms_true = np.maximum(1.0, sups[:, 1])
    assert np.any(M_true > 1.01)  # the supremum matters somewhere
    np.testing.assert_allclose(maps.M(M_OMEGAS), M_true, rtol=1e-12)
    np.testing.assert_allclose(maps.M_signed(M_OMEGAS), Ms_true, rtol=1e-12)
    np.testing.assert_allclose(maps.g(M_OMEGAS), [_g_mp(float(o)) for o in M_OMEGAS],
                               rtol=1e-12)
    # the paper's sup|h| and Den Hartog's sup(-h) coincide (antisymmetry of h), here found
    # without assuming it
    np.testing.assert_allclose(M_true, Ms_true, rtol=1e-12)


@pytest.mark.parametrize("Om", [0.13, 0.4, 0.77, 1.9])
def test_h_against_printed_h_in_high_precision(Om):
    """maps.h on the whole of (0, 1) (it reflects z > 1/2) = the printed formula at 40 digits;
    and the removable limits -1 at z -> 0+ and +1 at z -> 1-."""
    z = np.concatenate([np.linspace(1e-6, 1 - 1e-6, 97), [1e-9, 1 - 1e-9]])
    with mpmath.workdps(40):
        truth = [float(_h_printed_mp(mpmath.mpf(Om), mpmath.mpf(float(zz)))) for zz in z]
    np.testing.assert_allclose(maps.h(Om, z), truth, rtol=0, atol=1e-12)
    assert truth[-2] == pytest.approx(-1.0, abs=1e-7)
    assert truth[-1] == pytest.approx(1.0, abs=1e-7)


# ---------------------------------------------------------------------------
# Fig. 6: the partition against the pointwise conditions
# ---------------------------------------------------------------------------

PARTITION_OMEGAS = [0.15, 0.25, 0.45, 0.7, 0.85, 0.95, 1.05, 1.3, 2.0]


@pytest.mark.parametrize("eta", [1 / 3, 0.8])
def test_fig6_partition_against_conditions_11_12_17(eta):
    names = set(maps.ANALYTIC_REGIONS.values())
    assert names == {"none", "sticking_possible", "sticking_stable", "sliding_possible",
                     "sticking_and_sliding_possible"}
    a_grid = np.geomspace(0.05, 300.0, 60)
    seen = set()
    for Om in PARTITION_OMEGAS:
        g = _g_mp(Om)
        codes = maps.response_regions(a_grid, Om, eta)
        for a, code in zip(a_grid, codes):
            alpha = abs(a * (1 - Om**2))
            if min(abs(alpha - 1), abs(alpha - eta), abs(a - eta * g)) < 1e-9 * (1 + a):
                continue  # on a boundary: either side is right
            c11 = alpha <= 1  # endless sticking possible
            c12 = alpha <= eta  # endless sticking stable
            c17 = a > eta * g  # the symmetric sliding cycle exists
            if c17:
                want = "sticking_and_sliding_possible" if c11 else "sliding_possible"
            elif c12:
                want = "sticking_stable"
            elif c11:
                want = "sticking_possible"
            else:
                want = "none"
            assert maps.ANALYTIC_REGIONS[int(code)] == want, (a, Om, eta)
            seen.add(want)
    assert seen == names  # every region is exercised


# ---------------------------------------------------------------------------
# Runs that could not finish are `undetermined`, whatever their record looks like
# ---------------------------------------------------------------------------

def _analyse(r, Om):
    P = np.stack([r["strobe_x"], r["strobe_v"]], axis=-1)
    counts = np.stack([r["stick_starts"], r["reversals"], r["stick_time"]], axis=-1)
    om = np.broadcast_to(np.asarray(Om, dtype=float), r["status"].shape)
    return analyse_records(P, r["jacobian"], counts, r["status"], Omega=om, tol=DEFAULTS["tol"],
                           p_max=20, lyap_tol=DEFAULTS["lyap_tol"])


def test_event_budget_run_is_undetermined():
    # Omega = 0.09 needs ~10 events per period: a budget of 4 per period runs out
    # (Omega = 0.6 slides with 2 reversals per period and finishes)
    r = run_sweep(A, [0.09, 0.6], 1 / 3, n_transient=50, n_record=40,
                  outputs=("tangent", "counts"), max_events_per_period=4)
    assert r["status"][0] == eng.RUN_EVENT_BUDGET and r["status"][1] == eng.RUN_OK
    out = _analyse(r, [0.09, 0.6])
    assert [RESPONSES[int(c)] for c in out["response"]] == ["undetermined", "slide"]


def test_failed_status_overrides_a_periodic_looking_record():
    """A record that looks like a clean cycle still says `undetermined` when the run failed."""
    r = run_sweep(A, [0.6, 0.6, 0.6], 1 / 3, n_transient=50, n_record=40,
                  outputs=("tangent", "counts"))
    assert RESPONSES[int(_analyse(r, 0.6)["response"][0])] == "slide"
    r["status"] = np.array([eng.RUN_ROOT_BUDGET, eng.RUN_DEGENERATE, eng.RUN_EVENT_BUDGET])
    out = _analyse(r, 0.6)
    assert [RESPONSES[int(c)] for c in out["response"]] == ["undetermined"] * 3
