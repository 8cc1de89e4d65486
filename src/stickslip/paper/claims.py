"""The claims ledger: every claim of the paper's Sections 3-5 (and its introduction's building)
checked against the exact solution.

:func:`compute_ledger` computes, for each claim, the numbers that decide it
(simulations with the exact solver, classifications, the closed-form maps and
sliding cycle of :mod:`stickslip.paper.sliding_cycle`) and a verdict derived from
those numbers by a fixed rule -- never typed by hand -- into one CF
``xarray.Dataset``; :mod:`stickslip.paper.claims_tables` renders it as markdown and
CSV, :func:`stickslip.paper.claims_figure.plot_ledger` draws the figure that goes with
it.  ``docs/claims.md`` explains each claim and its evidence.

Settings: :data:`LEDGER_SETTINGS` holds ``"quick"`` (the test config, seconds)
and ``"full"`` (the paper's ranges, a few CPU minutes).  A dict overrides
single keys of ``"quick"``.

Verdicts
--------
``confirmed``       the numbers agree with the claim as stated;
``refined``         true in substance, but the numbers sharpen or correct it
                    (a tighter constant, a different mechanism, a caveat);
``not_reproduced``  the exact solution does not show what the claim says.
"""

from __future__ import annotations

import math
import time

import numpy as np

from stickslip.kernels import engine as eng
from ..analysis import maps

from .sliding_cycle import (floquet_max, response_transitions, simulated_contraction,
                            sliding_boundaries_along_Omega, sliding_cycle_start)

__all__ = ["LEDGER_SETTINGS", "VERDICTS", "CLAIMS", "compute_ledger"]

VERDICTS = {0: "confirmed", 1: "refined", 2: "not_reproduced"}
VERDICT_CODES = {v: k for k, v in VERDICTS.items()}

#: Settings of the ledger, every grid and horizon in one place: key -> (quick, full).
#: ``"quick"`` is the test config (seconds), ``"full"`` the archived ledger.
_LEDGER_TABLE = {
    "etas": ([1.0 / 3.0, 1.0], [1.0 / 3.0, 2.0 / 3.0, 1.0]),
    "n_transient": (300, 500),
    "n_record": (60, 200),
    # sweeps: unsettled or contracting 'quasi-periodic' points are rerun this many
    # times longer
    "settle_factor": (10, 10),
    # Sec. 2.3 / Fig. 5: (alpha, lambda) points checked against the solver
    "fig5_points": (6, 24),
    # (11) and (12): random points near the sticking boundaries
    "stick_points": (200, 2000),
    "stick_periods": (150, 300),
    # (16)-(17): grid on which the analytic cycle is started; Omega values where
    # sup|h| and sup(-h) are compared
    "cycle_n_a": (10, 40),
    "cycle_n_Omega": (12, 60),
    "cycle_periods": (40, 100),
    "h_check_n": (25, 97),
    # stability: Floquet map grid and the simulated checks
    "floquet_n_a": (24, 120),
    "floquet_n_Omega": (30, 160),
    "contraction_points": (6, 24),
    "contraction_periods": (120, 300),
    # Fig. 6 as a predictor: classified grid
    "predictor_n_a": (8, 40),
    "predictor_n_Omega": (8, 40),
    # (22): Omega values of min Omega^2 g, and columns scanned in a
    "locus_g_n": (61, 181),
    "locus_n_Omega": (3, 12),
    "locus_n_a": (10, 40),
    # Figs. 7-8: Omega sweeps at a = 10
    "omega_n": (40, 1000),
    "omega_range": ([0.05, 1.5], [0.05, 1.5]),
    "boundary_n": (150, 1500),
    # chaos below 1/5 (eta = 1/3) and near Omega = 1 (eta = 1)
    "fifth_n": (20, 300),
    "fifth_range": ([0.05, 0.2], [0.05, 0.2]),
    "near1_n": (15, 201),
    "near1_range": ([0.9, 1.1], [0.9, 1.1]),
    # Figs. 9-10 extended in a
    "a_n": (30, 600),
    "a_range": ([0.1, 200.0], [0.1, 300.0]),
    # the future work (Sec. 5): the hysteretic spring's runs (forcing periods)
    "hyst_periods": (300, 600),
    "hyst_record": (20, 40),
}
LEDGER_SETTINGS = {name: {k: v[i] for k, v in _LEDGER_TABLE.items()}
                   for i, name in enumerate(("quick", "full"))}

A_PAPER = 10.0  #: the a of Figs. 7-8 and Sec. 4
OMEGA_FIG9 = 1.0 / 3.0  #: the Omega of Figs. 9-10

#: id -> (section, figure, one-line statement, test).  The order is the ledger's.
CLAIMS = {
    "fig5_stick_end": ("2.3", "Fig. 5",
                       "A sticking phase ends by (8) in A1, by (9) in A3, by the earlier of "
                       "both in A2; it never ends in the diamond |alpha| + |lambda| <= 1.",
                       "test_fig5_durations_match_the_solvers_sticking_phases"),
    "c11_necessary": ("3.1", "Fig. 6",
                      "(11) a|1 - Omega^2| <= 1 is necessary for endless sticking.",
                      "test_ledger_stick_counts_match_independent_runs"),
    "c12_stable": ("3.1", "Fig. 6",
                   "(12) a|1 - Omega^2| <= eta makes endless sticking stable (perturbed, "
                   "the block sticks again).",
                   "test_ledger_stick_counts_match_independent_runs"),
    "c17_cycle": ("3.2", "Fig. 6",
                  "The symmetric sliding cycle (13)-(15) exists iff (17) a > eta g(Omega), "
                  "with its phase from (16); none at 1/Omega odd.",
                  "test_cycle_start_is_a_fixed_point_inside_17_only"),
    "cycle_stability": ("3.2", "claims figure, panel (a)",
                        "Eq. (21): the sliding cycle 'may not be unconditionally stable'.",
                        "test_floquet_map_matches_kernel_and_simulated_contraction"),
    "fig6_predictor": ("3.3", "Fig. 6, map_comparison",
                       "The partition by (11) and (17) predicts the long-term response.",
                       "test_ledger_predictor_matches_classify"),
    "locus_22": ("3.3", "Fig. 6, map_comparison_locus_fit",
                 "(22) a Omega^2 = c(eta), c = 9 eta/8 - 1/8, bounds the sliding region from "
                 "below for Omega <= 1.",
                 "test_ledger_locus_numbers"),
    "chaos_below_fifth": ("3.4", "Fig. 7, claims figure (b)",
                          "a = 10, eta = 1/3: the response is chaotic for Omega < 1/5.",
                          "test_ledger_sweeps_match_classify"),
    "critical_Omega": ("3.4", "Figs. 7-8, claims figure (b)",
                       "a = 10: the critical Omega separating smooth sliding from stick-slip "
                       "agree closely with the (11)/(17) boundaries of Fig. 6.",
                       "test_ledger_transitions_next_to_boundaries"),
    "irregular_near_1": ("3.4", "Fig. 8, claims figure (b)",
                         "a = 10, eta = 1: irregular stick-slip motions close to Omega = 1.",
                         "test_ledger_sweeps_match_classify"),
    "stick_slip_a": ("3.4", "Figs. 9-10, claims figure (c)",
                     "Omega = 1/3: stick-slip for a > 1, as Fig. 6 predicts.",
                     "test_ledger_sweeps_match_classify"),
    "chaos_with_a": ("3.4", "Figs. 9-10, claims figure (c)",
                     "Omega = 1/3: smooth motion turns chaotic when a exceeds an "
                     "eta-dependent threshold.",
                     "test_ledger_sweeps_match_classify"),
    "sec4_cases": ("4", "Figs. 11-16",
                   "a = 10, eta = 1/3: stick-slip at Omega = 0.09, sliding at 0.6, sticking "
                   "at 0.99, as Fig. 6 predicts.",
                   "test_ledger_sec4_cases_match_classify"),
    "future_hysteretic": ("5", "hysteretic_fig7",
                          "Future work: hysteretic models make the stick-slip dynamics 'more "
                          "complex'.",
                          "test_ledger_future_hysteretic"),
    "few_dof_building": ("1", "building_bifurcation",
                         "An actual building with energy dissipation mechanisms: 'complex "
                         "dynamic behavior even when only a few degrees of freedom are "
                         "involved'.",
                         "test_ledger_few_dof_building"),
}

#: The two-mass building of the few-degrees-of-freedom claim (a = 10, eta = 1/3): its
#: storey at omega_s = 3 omega_b, and the frequencies where the rigid building has
#: period-1 orbits (``building_bifurcation``'s band of stick-slip).
BUILDING_RATIO = 3.0
BUILDING_OMEGAS = (0.43, 0.45)


def _few_dof_building(L, s):
    """The two-mass building against the rigid one where the rigid one is period 1."""
    from stickslip.analysis.building_classification import classify_building
    from stickslip.solve.building_harmonic import HarmonicBuilding

    from .building_bifurcation import two_mass_building

    lyap_tol = 0.02  # the classifiers' default
    b = two_mass_building(BUILDING_RATIO)
    rigid_simple, chaotic, longer = True, False, False
    for om in BUILDING_OMEGAS:
        kw = dict(n_transient=int(s["n_transient"]), n_record=int(s["n_record"]))
        r = classify_building(HarmonicBuilding(b, A_PAPER, om, rigid_superstructure=True), **kw)
        c = classify_building(HarmonicBuilding(b, A_PAPER, om), **kw)
        L.add("few_dof_building", f"Omega = {om:g}, rigid building: period", r.period)
        L.add("few_dof_building", f"Omega = {om:g}, rigid building: largest exponent",
              r.lyapunov)
        L.add("few_dof_building", f"Omega = {om:g}, two-mass building (omega_s = "
              f"{BUILDING_RATIO:g} omega_b): period (0: not periodic)", c.period)
        L.add("few_dof_building", f"Omega = {om:g}, two-mass building: largest exponent",
              c.lyapunov)
        rigid_simple &= r.period == 1 and r.converged
        chaotic |= c.response == "chaotic" and c.converged and c.lyapunov > lyap_tol
        longer |= c.period > 1 and c.converged
    L.decide("few_dof_building",
             "confirmed" if rigid_simple and chaotic and longer else "not_reproduced")


#: The hysteretic spring of the future-work claim and the frequencies it is run at
#: (a = 10, eta = 1/3): an elastic cycle at 0.6, a yielding one at 0.9.
HYSTERETIC_SPRING = {"alpha": 0.1, "u_y": 1.0}
HYSTERETIC_OMEGAS = (0.6, 0.9)
HYSTERETIC_Z0 = (-0.5, 0.0, 0.5)


def _resolve(settings):
    if isinstance(settings, str):
        if settings not in LEDGER_SETTINGS:
            raise ValueError(f"settings must be one of {sorted(LEDGER_SETTINGS)} or a dict, "
                             f"got {settings!r}")
        return dict(LEDGER_SETTINGS[settings])
    if not isinstance(settings, dict):
        raise ValueError(f"settings must be a name or a dict, got {type(settings).__name__}")
    unknown = set(settings) - set(LEDGER_SETTINGS["quick"])
    if unknown:
        raise ValueError(f"settings: unknown keys {sorted(unknown)}; allowed: "
                         f"{sorted(LEDGER_SETTINGS['quick'])}")
    out = dict(LEDGER_SETTINGS["quick"])
    out.update(settings)
    for e in out["etas"]:
        if not 0.0 < float(e) <= 1.0:
            raise ValueError(f"settings etas: each eta must lie in (0, 1], got {e}")
    return out


# ---------------------------------------------------------------------------
# the ledger
# ---------------------------------------------------------------------------

class _Ledger:
    """Collects (claim, quantity, value) rows and one verdict per claim."""

    def __init__(self):
        self.rows = []
        self.verdict = {}

    def add(self, claim, quantity, value):
        self.rows.append((claim, quantity, float(value)))
        return float(value)

    def decide(self, claim, verdict):
        self.verdict[claim] = VERDICT_CODES[verdict]

    def value(self, claim, quantity):
        for c, q, v in self.rows:
            if c == claim and q == quantity:
                return v
        raise KeyError(f"{claim}/{quantity}")


def _classify(a, Omega, eta, s, *, n_record=None):
    from stickslip.analysis.classification import classify_batch

    return classify_batch(a, Omega, eta, n_transient=int(s["n_transient"]),
                          n_record=int(n_record or s["n_record"]), threads=1)


def _classify_settled(a, Omega, eta, s):
    """Classify, then rerun with ``settle_factor`` times the transient the points whose
    record had not settled (``converged = 0``) or that look quasi-periodic while
    contracting (exponent < 0): slow transients, not irregular motion, until shown
    otherwise.  ``rerun`` marks them (their numbers are the rerun's)."""
    from stickslip.analysis.classification import classify_batch

    ds = _classify(a, Omega, eta, s)
    R = _codes()
    redo = (ds["converged"].values == 0) | ((ds["response"].values == R["quasi-periodic"])
                                            & (ds["lyapunov"].values < 0))
    ds["rerun"] = ("point", redo.astype(np.int8), {"long_name": "rerun with a longer transient",
                                                   "units": "1"})
    if redo.any():
        idx = np.flatnonzero(redo)
        a_, om_, eta_ = (np.broadcast_to(np.asarray(v, dtype=float), redo.shape)[idx]
                         for v in (a, Omega, eta))
        again = classify_batch(a_, om_, eta_, threads=1, n_record=int(s["n_record"]),
                               n_transient=int(s["n_transient"]) * int(s["settle_factor"]))
        for name in ("response", "lyapunov", "converged", "period"):
            vals = ds[name].values.copy()
            vals[idx] = again[name].values
            ds[name] = ("point", vals, ds[name].attrs)
    return ds


def _fig5_check(L, s, rng):
    """Durations of (8)/(9) against the solver's sticking phases started at theta0 = 0."""
    from stickslip.solve.trajectory import simulate

    n = int(s["fig5_points"])
    al = rng.uniform(-3.0, 3.0, 40 * n)
    lam = rng.uniform(-1.0, 1.0, 40 * n)
    region = maps.stick_region(al, lam)
    per = max(1, n // 7)
    pick = np.concatenate([np.flatnonzero(region == c)[:per] for c in range(7)])
    # the equation that must end the phase: -1 is (8), +1 is (9), 0 either, None endless
    want = {0: None, 1: -1.0, 2: 0.0, 3: 1.0, 4: -1.0, 5: 0.0, 6: 1.0}
    err, eq_ok = 0.0, 0
    for k in pick:
        om = 0.7 if al[k] > 0 else 1.5  # alpha < 0 needs Omega > 1
        a = al[k] / (1.0 - om**2)
        t_exp = float(maps.stick_end_time(al[k], lam[k], om, 0.0))
        # v_rel(0) = 0 and |f_req(0)| = |lambda| <= 1: the run starts sticking at offset lambda
        tr = simulate(a, om, 0.5, 4 * 2 * np.pi / om, x0=lam[k], v0=a * om)
        ends = tr.events[tr.events["kind"] == "stick_end"]
        w = want[int(region[k])]
        if w is None:
            eq_ok += int(tr.stuck_forever and ends.size == 0 and math.isinf(t_exp))
            continue
        if not ends.size:
            err = math.inf
            continue
        t_sim = float(ends["t"][0])
        err = max(err, abs(t_sim - t_exp))
        f = float(ends["x"][0]) - a * om**2 * math.sin(om * t_sim)
        eq_ok += int(abs(abs(f) - 1.0) < 1e-9 and (w == 0.0 or abs(f - w) < 1e-9))
    L.add("fig5_stick_end", "points checked (all seven regions)", pick.size)
    L.add("fig5_stick_end", "points ended by the region's equation (or never, in the diamond)",
          eq_ok)
    L.add("fig5_stick_end", "max |duration - solver's sticking phase| (tau)", err)
    L.decide("fig5_stick_end", "confirmed" if (eq_ok == pick.size and err < 1e-9)
             else "not_reproduced")


def _stick_checks(L, s, rng):
    """(11) necessary and (12) sufficient for stable endless sticking, by simulation."""
    from stickslip.solve.sweep import run_sweep

    n = int(s["stick_points"])
    etas = np.asarray(s["etas"], dtype=float)
    periods = int(s["stick_periods"])

    def stuck(a, om, eta, x0, v0):
        r = run_sweep(a, om, eta, x0=x0, v0=v0, n_transient=periods, n_record=1, outputs=())
        return r["status"] == eng.RUN_STUCK_FOREVER

    # (11): |alpha| log-uniform in [0.3, 3], from rest and from random states
    eta = rng.choice(etas, n)
    om = rng.uniform(0.3, 1.7, n)
    al = np.exp(rng.uniform(math.log(0.3), math.log(3.0), n))
    a = al / np.abs(1.0 - om**2)
    x0 = np.where(np.arange(n) % 2 == 0, 0.0, rng.uniform(-3, 3, n))
    v0 = np.where(np.arange(n) % 2 == 0, 0.0, rng.uniform(-3, 3, n))
    st = stuck(a, om, eta, x0, v0)
    inside = np.asarray(maps.sticking_possible(a, om))
    L.add("c11_necessary", "runs (random a, Omega, eta; rest and random starts)", n)
    bad = L.add("c11_necessary", "endless sticking where (11) fails (must be 0)",
                np.sum(st & ~inside))
    L.add("c11_necessary", "fraction of runs inside (11) ending in endless sticking",
          st[inside].mean() if inside.any() else math.nan)
    L.decide("c11_necessary", "confirmed" if bad == 0 else "not_reproduced")

    # (12): endless sticking at offset lambda (diamond), kicked by +-1e-3 or +-1e-1
    def kicked(lo, hi):
        e = rng.choice(etas, n)
        o = rng.choice([0.5, 0.9, 1.1, 1.5, 3.0], n)
        alpha_abs = rng.uniform(lo, hi, n) * e
        alpha_abs = np.minimum(alpha_abs, 0.99)
        aa = alpha_abs / np.abs(1.0 - o**2)
        lam = rng.uniform(-1.0, 1.0, n) * (1.0 - alpha_abs)
        kick = rng.choice([1e-3, -1e-3, 1e-1, -1e-1], n)
        keep = alpha_abs > lo * e  # (11) but not (12) needs |alpha| > eta
        return stuck(aa, o, e, lam, aa * o + kick), keep, np.abs(kick), e

    in12, _, kick12, eta12 = kicked(0.05, 0.999)
    out12, keep, _, _ = kicked(1.001, 1.0 / min(etas.min(), 0.999))
    small = kick12 < 1e-2
    L.add("c12_stable", "kicked endless-sticking states per region", n)
    f_small = L.add("c12_stable", "(12) holds, kick 1e-3: fraction sticking for ever again",
                    in12[small].mean() if small.any() else math.nan)
    f_big = L.add("c12_stable", "(12) holds, kick 0.1: fraction sticking for ever again",
                  in12[~small].mean() if (~small).any() else math.nan)
    lt1 = eta12 < 1.0
    L.add("c12_stable", "(12) holds, eta < 1, any kick: fraction sticking for ever again",
          in12[lt1].mean() if lt1.any() else math.nan)
    L.add("c12_stable", "(11) holds, (12) fails, any kick: fraction sticking for ever again",
          out12[keep].mean() if keep.any() else math.nan)
    if f_small == 1.0 and f_big == 1.0:
        L.decide("c12_stable", "confirmed")
    elif f_small == 1.0:
        L.decide("c12_stable", "refined")  # stable to small kicks, not to finite ones
    else:
        L.decide("c12_stable", "not_reproduced")


def _grid(range_, n):
    return np.geomspace(float(range_[0]), float(range_[1]), int(n))


def _cycle_checks(L, s):
    """(16)-(17): the analytic cycle start is a fixed point exactly where (17) holds."""
    from stickslip.solve.sweep import run_sweep

    a1 = _grid((0.5, 100.0), s["cycle_n_a"])
    om1 = _grid((0.1, 3.0), s["cycle_n_Omega"])
    n_in = n_in_ok = n_out = n_out_ok = 0
    for eta in s["etas"]:
        AA, OM = (v.ravel() for v in np.meshgrid(a1, om1))
        x0, v0 = sliding_cycle_start(AA, OM, eta)
        cand = np.isfinite(x0)
        if not cand.any():
            continue
        r = run_sweep(AA[cand], OM[cand], eta, x0=x0[cand], v0=v0[cand], n_transient=0,
                      n_record=int(s["cycle_periods"]), outputs=("counts",))
        P = np.stack([r["strobe_x"], r["strobe_v"]], axis=-1)
        ref = np.stack([x0[cand], v0[cand]], axis=-1)[:, None, :]
        drift = np.max(np.abs(P - ref), axis=(1, 2)) / (1.0 + np.max(np.abs(ref), axis=(1, 2)))
        on = ((drift <= 1e-7) & (r["stick_starts"].sum(axis=1) == 0)
              & np.all(r["reversals"][:, 1:] == 2, axis=1))  # entry 0: part-period
        inside = np.asarray(maps.sliding_possible(AA[cand], OM[cand], eta))
        n_in += int(inside.sum())
        n_in_ok += int((on & inside).sum())
        n_out += int((~inside).sum())
        n_out_ok += int((on & ~inside).sum())
    L.add("c17_cycle", "grid points where (16) has a root and (17) holds", n_in)
    f_in = L.add("c17_cycle", "of these, fraction where the started cycle repeats exactly "
                 "(1e-7, no stick, 2 reversals/period)", n_in_ok / max(n_in, 1))
    L.add("c17_cycle", "grid points where (16) has a root but (17) fails", n_out)
    bad = L.add("c17_cycle", "of these, started cycles that repeat (must be 0)", n_out_ok)
    om = np.linspace(0.1, 3.0, int(s["h_check_n"]))
    dM = L.add("c17_cycle", "max |sup|h| - sup(-h)| over Omega in [0.1, 3] (paper's M vs "
               "Den Hartog's)", np.nanmax(np.abs(np.where(np.isfinite(maps.M(om)),
                                                            maps.M(om) - maps.M_signed(om),
                                                            0.0))))
    L.add("c17_cycle", "g at Omega = 1/3 and 1/5 (no cycle: +inf)",
          min(float(maps.g(1 / 3)), float(maps.g(1 / 5))))
    ok = n_in > 0 and f_in == 1.0 and bad == 0 and dM < 1e-10
    L.decide("c17_cycle", "confirmed" if ok else "not_reproduced")


def _floquet(L, s, rng):
    """Stability of the cycle: Floquet map, checked against the kernel and simulations."""
    from stickslip.analysis.classification import classify_batch

    fa = _grid((0.3, 300.0), s["floquet_n_a"])
    fo = _grid((0.1, 3.0), s["floquet_n_Omega"])
    etas = np.asarray(s["etas"], dtype=float)
    fmap = np.stack([floquet_max(fa[:, None], fo[None, :], e) for e in etas])
    inside = np.isfinite(fmap)
    # Omega = 1/(2n): the half period holds whole free oscillations, R(P) = I, and the
    # multiplier 1 is exact (a family of shifted cycles); elsewhere |mu| < 1 is the test
    inv = 1.0 / fo
    even = (np.abs(inv - np.rint(inv)) < 1e-9) & (np.mod(np.rint(inv), 2) == 0)
    off = inside & ~even[None, None, :]
    L.add("cycle_stability", "grid points inside (17)", inside.sum())
    top = L.add("cycle_stability", "largest max|mu| over the (17) region, Omega != 1/(2n)",
                np.nanmax(np.where(off, fmap, np.nan)) if off.any() else math.nan)
    L.add("cycle_stability", "median max|mu| over the (17) region",
          np.nanmedian(fmap) if inside.any() else math.nan)
    at_even = inside & even[None, None, :]
    L.add("cycle_stability", "grid points at Omega = 1/(2n) inside (17)", at_even.sum())
    L.add("cycle_stability", "min max|mu| there (1: neutral, a family of cycles)",
          np.min(fmap[at_even]) if at_even.any() else math.nan)
    # checks at sample points inside the region: kernel monodromy and simulated decay
    # (|mu| >= 0.1: a 1e-5 perturbation stays above the 1e-11 floor for >= 6 periods)
    ie, ia, io = np.nonzero(inside & (fmap > 0.1) & (fmap < 0.9995))
    pick = rng.choice(ie.size, size=min(int(s["contraction_points"]), ie.size), replace=False)
    pa, po, pe = fa[ia[pick]], fo[io[pick]], etas[ie[pick]]
    mu = fmap[ie[pick], ia[pick], io[pick]]
    if pick.size:
        x0, v0 = sliding_cycle_start(pa, po, pe)
        ker = classify_batch(pa, po, pe, x0=x0, v0=v0, n_transient=0, n_record=40,
                             threads=1)["max_multiplier"].values
        kerr = float(np.max(np.abs(ker - mu) / mu))  # NaN (no period found) fails below
        rate, stayed = simulated_contraction(pa, po, pe,
                                             n_periods=int(s["contraction_periods"]))
        rerr = float(np.max(np.abs(np.log(rate) / np.log(mu) - 1.0)))
    else:  # no sample point: nothing checked, which the verdict reports
        ker, rate, stayed = np.zeros(0), np.zeros(0), np.zeros(0, dtype=bool)
        kerr = rerr = math.nan
    L.add("cycle_stability", "sample points checked", pick.size)
    k = L.add("cycle_stability", "max relative difference, closed form vs kernel monodromy",
              kerr)
    e = L.add("cycle_stability", "max relative difference of log max|mu|, closed form vs "
              "simulated contraction", rerr)
    L.add("cycle_stability", "sample runs that stayed on the sliding cycle", stayed.sum())
    checked = pick.size > 0 and k < 1e-6 and e < 0.05 and stayed.all()
    if not checked:
        L.decide("cycle_stability", "not_reproduced")
    else:
        # all inside the unit circle off Omega = 1/(2n): linearly stable wherever it exists
        L.decide("cycle_stability", "refined" if top < 1.0 else "confirmed")
    samples = {"check_a": pa, "check_Omega": po, "check_eta": pe, "check_mu": mu,
               "check_mu_kernel": ker, "check_rate": rate}
    return fa, fo, fmap, samples


def _codes():
    from stickslip.analysis.classification import RESPONSE_CODES

    return RESPONSE_CODES


def _predictor(L, s):
    """Fig. 6 as a predictor: classified grid from rest against the analytic regions."""
    R = _codes()
    a1 = _grid((0.1, 100.0), s["predictor_n_a"])
    om1 = _grid((0.05, 10.0), s["predictor_n_Omega"])
    AA, OM = (v.ravel() for v in np.meshgrid(a1, om1))
    agree2 = agree3 = n2 = n3 = n0 = slide0 = out11 = sym_out17 = 0
    for eta in s["etas"]:
        ds = _classify(AA, OM, eta, s)
        resp = ds["response"].values
        region = maps.response_regions(AA, OM, eta)
        n2 += int(np.sum(region == 2))
        agree2 += int(np.sum((region == 2) & (resp == R["stick"])))
        n3 += int(np.sum(region == 3))
        agree3 += int(np.sum((region == 3) & (resp == R["slide"])))
        n0 += int(np.sum(region == 0))
        slide0 += int(np.sum((region == 0) & (resp == R["slide"])))
        out11 += int(np.sum((resp == R["stick"]) & ~np.asarray(maps.sticking_possible(AA, OM))))
        sym = ((resp == R["slide"]) & (ds["period"].values == 1)
               & (ds["n_reversals_per_period"].values == 2)
               & (ds["max_abs_slide_end_x"].values <= 1e-6))
        sym_out17 += int(np.sum(sym & ~np.asarray(maps.sliding_possible(AA, OM, eta))))
    L.add("fig6_predictor", "grid points (all eta)", AA.size * len(s["etas"]))
    f2 = L.add("fig6_predictor", "(12) region, no (17): fraction simulated 'stick'",
               agree2 / max(n2, 1))
    f3 = L.add("fig6_predictor", "(17) region, no (11): fraction simulated 'slide'",
               agree3 / max(n3, 1))
    f0 = L.add("fig6_predictor", "neither (11) nor (17): fraction simulated 'slide' "
               "(other sliding cycles)", slide0 / max(n0, 1))
    hard = L.add("fig6_predictor", "endless stick outside (11) + symmetric cycles outside "
                 "(17) (must be 0)", out11 + sym_out17)
    if hard > 0 or min(f2, f3) < 0.9:
        L.decide("fig6_predictor", "not_reproduced")
    else:
        L.decide("fig6_predictor", "refined" if f0 > 0.0 else "confirmed")


def _locus(L, s):
    """(22): exact bound aOmega^2 = eta of (17), and the simulated lower edge of sliding."""
    R = _codes()
    om = np.linspace(0.1, 1.0, int(s["locus_g_n"]))
    gmin = L.add("locus_22", "min over Omega in [0.1, 1] of Omega^2 g(Omega) ((17) implies "
                 "a Omega^2 > eta times this)", np.nanmin(om**2 * maps.g(om)))
    cols = np.linspace(0.15, 0.95, int(s["locus_n_Omega"]))
    ratios, worst_paper = [], []
    n_a = int(s["locus_n_a"])
    for eta in s["etas"]:
        for o in cols:
            a = np.geomspace(0.5 * eta / o**2, 4.0 * eta / o**2, n_a)
            resp = _classify(a, o, eta, s)["response"].values
            slide = resp == R["slide"]
            if not slide[-1]:
                continue
            non = np.flatnonzero(~slide)
            k = non[-1] + 1 if non.size else 0
            ratios.append(a[k] * o**2 / eta)
        worst_paper.append(float(maps.c_eta(eta)) / eta)
    rmin = L.add("locus_22", "min over eta and Omega columns of a_min Omega^2 / eta "
                 "(simulated lower edge of sliding)", min(ratios) if ratios else math.nan)
    L.add("locus_22", "grid resolution of a_min (ratio between neighbours)",
          8.0 ** (1.0 / (n_a - 1)))
    cp = L.add("locus_22", "min over eta of the paper's c(eta)/eta", min(worst_paper))
    L.add("locus_22", "eta below which the paper's c(eta) <= 0", 1.0 / 9.0)
    res = 8.0 ** (1.0 / (n_a - 1))
    if gmin >= 1.0 - 1e-9 and (not ratios or rmin >= 1.0 / res):
        L.decide("locus_22", "refined" if cp < 1.0 - 1e-9 else "confirmed")
    else:
        L.decide("locus_22", "not_reproduced")


def _irregular(ds):
    """Chaotic or quasi-periodic labels whose record had settled (``converged``)."""
    R = _codes()
    resp = ds["response"].values
    settled = ds["converged"].values == 1
    return ((resp == R["chaotic"]) | (resp == R["quasi-periodic"])) & settled


def _max_moving(ds):
    """Largest exponent among the points that do not stick for ever (their exponent is 0)."""
    lam = ds["lyapunov"].values
    m = (ds["response"].values != _codes()["stick"]) & np.isfinite(lam)
    return float(lam[m].max()) if m.any() else -math.inf


def _omega_sweeps(L, s):
    """Figs. 7-8 at a = 10: responses along Omega, transitions next to (11)/(12)/(17)."""
    R = _codes()
    om = np.linspace(*s["omega_range"], int(s["omega_n"]))
    etas = [1.0 / 3.0, 1.0]  # those of Figs. 7 and 8
    resp, lyap, rerun, bounds, trans = [], [], [], [], []
    step = om[1] - om[0]
    for eta in etas:
        ds = _classify_settled(A_PAPER, om, eta, s)
        resp.append(ds["response"].values)
        lyap.append(ds["lyapunov"].values)
        rerun.append(ds["rerun"].values)
        b17 = sliding_boundaries_along_Omega(A_PAPER, eta, s["omega_range"],
                                             int(s["boundary_n"]))
        b11 = np.sqrt([1.0 - 1.0 / A_PAPER, 1.0 + 1.0 / A_PAPER])
        b12 = np.sqrt([1.0 - eta / A_PAPER, 1.0 + eta / A_PAPER])
        for cond, vals in (("(11)", b11), ("(12)", b12), ("(17)", b17)):
            bounds += [(eta, cond, float(v)) for v in vals]
        where, before, after = response_transitions(om, ds["response"].values)
        trans += [(eta, float(w), int(b), int(c)) for w, b, c in zip(where, before, after)]
    # every slide <-> other transition next to a (17) or (11) boundary, and vice versa
    slide_t = [(e, w) for e, w, b, c in trans if (b == R["slide"]) != (c == R["slide"])]
    stick_t = [(e, w) for e, w, b, c in trans if (b == R["stick"]) != (c == R["stick"])]
    bnd = {(e, c): [v for ee, cc, v in bounds if ee == e and cc == c] for e in etas
           for c in ("(11)", "(12)", "(17)")}

    def nearest(e, w, conds):
        cand = [v for c in conds for v in bnd[(e, c)]]
        return min((abs(w - v) for v in cand), default=math.inf)

    d_slide = [nearest(e, w, ("(17)", "(11)")) for e, w in slide_t]
    d_stick = [nearest(e, w, ("(11)", "(12)")) for e, w in stick_t]
    d_b17 = [min((abs(v - w) for ee, w in slide_t if ee == e), default=math.inf)
             for e, c, v in bounds if c == "(17)"]
    tol = 2.0 * step
    L.add("critical_Omega", "Omega grid step", step)
    L.add("critical_Omega", "slide <-> other transitions (eta = 1/3 and 1)", len(slide_t))
    far = L.add("critical_Omega", "of these, farther than 2 grid steps from a (17)/(11) "
                "boundary", sum(d > tol for d in d_slide))
    L.add("critical_Omega", "(17) boundaries along Omega", len(d_b17))
    miss = L.add("critical_Omega", "of these, with no slide transition within 2 grid steps",
                 sum(d > tol for d in d_b17))
    L.add("critical_Omega", "max distance of a slide transition from the nearest (17)/(11) "
          "boundary", max(d_slide, default=math.nan))
    L.add("critical_Omega", "max distance of a (17) boundary from the nearest slide "
          "transition", max(d_b17, default=math.nan))
    slow = sum(int(np.sum((r == R["quasi-periodic"]) & (lam < 0))) for r, lam in zip(resp, lyap))
    L.add("critical_Omega", "sweep points rerun with a longer transient", np.sum(rerun))
    L.add("critical_Omega", "sweep points still 'quasi-periodic' with exponent < 0 after it",
          slow)
    L.add("critical_Omega", "max distance of a stick transition from a (11)/(12) boundary",
          max(d_stick, default=math.nan))
    if far == 0 and miss == 0:
        L.decide("critical_Omega", "confirmed")
    elif len(slide_t) - far >= 0.5 * len(slide_t):
        L.decide("critical_Omega", "refined")
    else:
        L.decide("critical_Omega", "not_reproduced")

    return om, etas, np.array(resp), np.array(lyap), np.array(rerun), bounds, trans


def _chaos_below_fifth(L, s):
    """Fig. 7: how much of Omega in [0.05, 0.2] (a = 10, eta = 1/3) is chaotic."""
    R = _codes()
    of = np.linspace(*s["fifth_range"], int(s["fifth_n"]))
    ds = _classify_settled(A_PAPER, of, 1.0 / 3.0, s)
    r5 = ds["response"].values
    chaotic = r5 == R["chaotic"]
    fc = L.add("chaos_below_fifth", "fraction of Omega in [0.05, 0.2] classified chaotic",
               chaotic.mean())
    L.add("chaos_below_fifth", "fraction classified periodic stick-slip",
          np.mean(r5 == R["stick-slip"]))
    L.add("chaos_below_fifth", "largest Lyapunov exponent (per forcing period)",
          _max_moving(ds))
    L.add("chaos_below_fifth", "smallest chaotic Omega", of[chaotic].min() if chaotic.any()
          else math.nan)
    L.add("chaos_below_fifth", "largest chaotic Omega", of[chaotic].max() if chaotic.any()
          else math.nan)
    L.add("chaos_below_fifth", "Omega values scanned", of.size)
    L.add("chaos_below_fifth", "separate chaotic windows on the grid",
          int(np.sum(np.diff(np.concatenate(([0], chaotic.astype(int)))) == 1)))
    slow = (r5 == R["quasi-periodic"]) & (ds["lyapunov"].values < 0)
    L.add("chaos_below_fifth", "points rerun with a longer transient", ds["rerun"].values.sum())
    L.add("chaos_below_fifth", "fraction still 'quasi-periodic' with exponent < 0 after it",
          slow.mean())
    L.decide("chaos_below_fifth", "confirmed" if fc >= 0.5 else
             ("refined" if fc > 0 else "not_reproduced"))
    return of, r5, ds["lyapunov"].values, ds["rerun"].values



def _irregular_near_1(L, s):
    """Fig. 8: irregular motion near Omega = 1 at a = 10, eta = 1?"""
    R = _codes()
    o1 = np.linspace(*s["near1_range"], int(s["near1_n"]))
    ds = _classify_settled(A_PAPER, o1, 1.0, s)
    r1 = ds["response"].values
    irr = _irregular(ds)
    fi = L.add("irregular_near_1", "fraction of Omega in [0.9, 1.1] chaotic or "
               "quasi-periodic (settled records)", irr.mean())
    L.add("irregular_near_1", "points rerun with a longer transient", ds["rerun"].values.sum())
    L.add("irregular_near_1", "fraction whose record had not settled after it",
          np.mean(ds["converged"].values == 0))
    L.add("irregular_near_1", "fraction endless stick", np.mean(r1 == R["stick"]))
    L.add("irregular_near_1", "fraction periodic stick-slip", np.mean(r1 == R["stick-slip"]))
    L.add("irregular_near_1", "fraction periodic sliding", np.mean(r1 == R["slide"]))
    L.add("irregular_near_1", "largest Lyapunov exponent of the runs that do not stick for "
          "ever (per forcing period)", _max_moving(ds))
    st = r1 == R["stick"]
    L.add("irregular_near_1", "smallest Omega with endless stick", o1[st].min() if st.any()
          else math.nan)
    L.add("irregular_near_1", "largest Omega with endless stick", o1[st].max() if st.any()
          else math.nan)
    L.decide("irregular_near_1", "confirmed" if fi >= 0.1 else
             ("refined" if fi > 0 else "not_reproduced"))
    return o1, r1, ds["lyapunov"].values, ds["rerun"].values


def _a_sweeps(L, s):
    """Figs. 9-10 at Omega = 1/3, extended in a: responses and the largest exponent."""
    from stickslip.analysis.classification import DEFAULTS

    R = _codes()
    a = _grid(s["a_range"], s["a_n"])
    etas = [1.0 / 3.0, 1.0]
    a11 = 1.0 / (1.0 - OMEGA_FIG9**2)
    resp, lyap, rerun = [], [], []
    frac_paper, onsets, n_chaos, lmax, unconv = [], [], 0, -math.inf, 0
    for eta in etas:
        ds = _classify_settled(a, OMEGA_FIG9, eta, s)
        r = ds["response"].values
        lam = ds["lyapunov"].values
        resp.append(r)
        lyap.append(lam)
        rerun.append(ds["rerun"].values)
        m = (a > a11) & (a <= 20.0)
        frac_paper.append(np.mean(r[m] == R["stick-slip"]) if m.any() else math.nan)
        slide = r == R["slide"]
        non = np.flatnonzero(~slide)
        onsets.append(a[non[-1] + 1] if slide[-1] and non.size and non[-1] + 1 < a.size
                      else math.nan)
        n_chaos += int(np.sum(r == R["chaotic"]))
        lmax = max(lmax, _max_moving(ds))
        unconv += int(np.sum(ds["converged"].values == 0))
    L.add("stick_slip_a", "a > 1/(1 - Omega^2) = 1.125 and a <= 20: fraction stick-slip, "
          "eta = 1/3", frac_paper[0])
    L.add("stick_slip_a", "same, eta = 1", frac_paper[1])
    L.add("stick_slip_a", "a from which the block slides for ever, eta = 1/3", onsets[0])
    L.add("stick_slip_a", "a from which the block slides for ever, eta = 1", onsets[1])
    ok = min(frac_paper) >= 0.9
    beyond = any(np.isfinite(onsets))
    L.decide("stick_slip_a", ("refined" if beyond else "confirmed") if ok else "not_reproduced")
    L.add("chaos_with_a", "largest a scanned", a.max())
    L.add("chaos_with_a", "values of a scanned per eta", a.size)
    nc = L.add("chaos_with_a", "points classified chaotic (eta = 1/3 and 1)", n_chaos)
    lm = L.add("chaos_with_a", "largest Lyapunov exponent along a of the runs that do not "
               "stick for ever (per forcing period)", lmax)
    L.add("chaos_with_a", "points rerun with a longer transient", np.sum(rerun))
    L.add("chaos_with_a", "points whose label was still settling after it", unconv)
    if nc == 0 and lm <= DEFAULTS["lyap_tol"]:
        L.decide("chaos_with_a", "not_reproduced")
    else:
        L.decide("chaos_with_a", "confirmed" if nc >= 0.2 * a.size else "refined")
    return a, etas, np.array(resp), np.array(lyap), np.array(rerun)


SEC4_CASES = ((0.09, "stick-slip"), (0.6, "slide"), (0.99, "stick"))


def _sec4(L, s):
    from stickslip.analysis.classification import RESPONSES

    om = np.array([o for o, _ in SEC4_CASES])
    ds = _classify(A_PAPER, om, 1.0 / 3.0, s)
    got = [RESPONSES[int(r)] for r in ds["response"].values]
    match = 0
    for (o, want), g in zip(SEC4_CASES, got):
        L.add("sec4_cases", f"Omega = {o:g}: simulated response is '{want}' (1 yes, 0 no)",
              float(g == want))
        match += g == want
    region = maps.response_regions(A_PAPER, om, 1.0 / 3.0)
    pred = [int(r) for r in region]
    # 0.09: neither (stick-slip expected); 0.6: (17); 0.99: (12)
    agrees = pred == [0, 3, 2] or (pred[2] in (2, 4) and pred[1] in (3, 4) and pred[0] == 0)
    L.add("sec4_cases", "the Fig. 6 regions predict these three (1 yes, 0 no)", float(agrees))
    L.decide("sec4_cases", "confirmed" if match == 3 and agrees else "not_reproduced")


def _settled_reversals(Omega, s, **spring):
    """The reversal positions and the yield starts of the recorded periods from rest."""
    from stickslip.solve.trajectory import simulate

    T = 2 * math.pi / Omega
    n, rec = int(s["hyst_periods"]), int(s["hyst_record"])
    ev = simulate(A_PAPER, Omega, 1.0 / 3.0, n * T, transient=(n - rec) * T, **spring).events
    return ev["x"][ev["kind"] == "reversal"], int(np.count_nonzero(ev["kind"] == "yield_start"))


def _future_hysteretic(L, s):
    """What the yielding spring does to Fig. 7: memory where the cycle stays elastic."""
    rec = int(s["hyst_record"])
    spread = {}
    for om in HYSTERETIC_OMEGAS:
        ends, yields = [], 0
        for z0 in HYSTERETIC_Z0:
            x, n_y = _settled_reversals(om, s, z0=z0, **HYSTERETIC_SPRING)
            ends.append(np.sort(np.unique(np.round(x, 9))))
            yields = max(yields, n_y)
        flat = np.concatenate(ends)
        # spread of the settled reversal positions over the starts (0: one cycle)
        spread[om] = L.add("future_hysteretic",
                           f"Omega = {om:g}: spread of the settled reversal positions over "
                           f"z0 = {', '.join(f'{z:g}' for z in HYSTERETIC_Z0)}",
                           max(np.ptp(flat[k::len(ends[0])]) for k in range(len(ends[0])))
                           if all(e.size == ends[0].size for e in ends) else math.inf)
        L.add("future_hysteretic", f"Omega = {om:g}: yield starts per period (most of the "
              f"starts)", yields / rec)
        L.add("future_hysteretic", f"Omega = {om:g}: largest |reversal position|",
              float(np.max(np.abs(flat))))
    lin, _ = _settled_reversals(HYSTERETIC_OMEGAS[0], s)
    L.add("future_hysteretic", f"linear spring, Omega = {HYSTERETIC_OMEGAS[0]:g}: largest "
          f"|reversal position|", float(np.max(np.abs(lin))))
    memory = spread[HYSTERETIC_OMEGAS[0]] > 1e-3
    erased = spread[HYSTERETIC_OMEGAS[1]] < 1e-8
    # more complex, in a precise sense: history-dependent responses (a continuum of
    # cycles) where the cycle stays elastic; one cycle where it yields
    L.decide("future_hysteretic", "refined" if memory and erased else "not_reproduced")


def _fmt(v):
    if not math.isfinite(v):
        return "inf" if v > 0 else ("-inf" if v < 0 else "nan")
    if v == int(v) and abs(v) < 1e9:
        return str(int(v))
    return f"{v:.4g}"


_RERUN_ATTRS = {"long_name": "classified again with settle_factor times the transient",
                "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "no yes"}


def compute_ledger(settings="quick", *, seed=20240503, log=None):
    """Compute every claim's evidence and verdict into one CF ``xarray.Dataset``.

    Parameters
    ----------
    settings : {"quick", "full"} or dict
        A name in :data:`LEDGER_SETTINGS`, or a dict overriding keys of ``"quick"``.
    seed : int
        Seed of the random sample points (fixed: a rerun gives the same numbers).
    log : callable, optional
        Called with one line per finished group of claims.

    Returns
    -------
    xarray.Dataset
        Along ``claim``: ``section``, ``figure``, ``statement``, ``test``,
        ``verdict`` (CF flags) and ``evidence`` (the numbers as text); along
        ``evidence_row``: ``evidence_claim``, ``evidence_quantity``,
        ``evidence_value``; the arrays of the ledger figure (Floquet map,
        Omega sweeps at a = 10, a sweeps at Omega = 1/3, boundaries,
        transitions).

    Raises
    ------
    ValueError
        If ``settings`` is not a known name or has unknown keys or bad values.
    """
    import xarray as xr

    from stickslip.model.metadata import PARAM_ATTRS

    s = _resolve(settings)
    rng = np.random.default_rng(int(seed))
    L = _Ledger()
    t0 = time.time()

    def done(what):
        if log:
            log(f"claims: {what} done after {time.time() - t0:.1f}s")

    _fig5_check(L, s, rng)
    _stick_checks(L, s, rng)
    done("(8)-(12)")
    _cycle_checks(L, s)
    fa, fo, fmap, samples = _floquet(L, s, rng)
    done("(16)-(21)")
    _predictor(L, s)
    _locus(L, s)
    done("Fig. 6, (22)")
    om, etas_o, resp_o, lyap_o, rerun_o, bounds, trans = _omega_sweeps(L, s)
    fifth = _chaos_below_fifth(L, s)
    near1 = _irregular_near_1(L, s)
    done("Figs. 7-8")
    a, etas_a, resp_a, lyap_a, rerun_a = _a_sweeps(L, s)
    _sec4(L, s)
    done("Figs. 9-16")
    _future_hysteretic(L, s)
    done("Sec. 5 (future work)")
    _few_dof_building(L, s)
    done("Sec. 1 (a building: a few degrees of freedom)")

    ids = list(CLAIMS)
    missing = [c for c in ids if c not in L.verdict]
    if missing:  # a programming error, never a user error
        raise RuntimeError(f"claims without a verdict: {missing}")
    ds = xr.Dataset(
        {**_claim_variables(L, ids),
         **_sweep_variables(fmap, samples, (resp_o, lyap_o, rerun_o), (resp_a, lyap_a, rerun_a),
                            fifth, near1),
         **_boundary_variables(bounds, trans)},
        coords={
            # the identifiers label the claim dimension as an auxiliary coordinate (CF:
            # a coordinate variable must be numeric and monotonic)
            "claim_id": ("claim", ids, {"long_name": "claim identifier"}),
            "floquet_eta": ("floquet_eta", np.asarray(s["etas"], dtype=float),
                            PARAM_ATTRS["eta"]),
            "floquet_a": ("floquet_a", fa, PARAM_ATTRS["a"]),
            "floquet_Omega": ("floquet_Omega", fo, PARAM_ATTRS["Omega"]),
            "sweep_eta": ("sweep_eta", np.asarray(etas_o, dtype=float), PARAM_ATTRS["eta"]),
            "omega_sweep": ("omega_sweep", om, PARAM_ATTRS["Omega"]),
            "a_sweep": ("a_sweep", a, PARAM_ATTRS["a"]),
            "fifth_sweep": ("fifth_sweep", fifth[0], PARAM_ATTRS["Omega"]),
            "near1_sweep": ("near1_sweep", near1[0], PARAM_ATTRS["Omega"]),
        },
        # no timings in the dataset: it must be identical whatever machine or executor made
        # it (the log says how long each part took)
        attrs={"ledger_settings": repr(s), "seed": int(seed)})
    return ds


def _claim_variables(L, ids):
    """The ledger's variables along ``claim`` and ``evidence_row``."""
    from stickslip.model.metadata import flag_attrs

    text = {c: "; ".join(f"{q} = {_fmt(v)}" for cc, q, v in L.rows if cc == c) for c in ids}
    one = {"units": "1"}
    return {
        "section": ("claim", [CLAIMS[c][0] for c in ids],
                    {"long_name": "section of the paper"}),
        "figure": ("claim", [CLAIMS[c][1] for c in ids],
                   {"long_name": "figure showing the claim"}),
        "statement": ("claim", [CLAIMS[c][3 - 1] for c in ids],
                      {"long_name": "the claim in one line"}),
        "test": ("claim", [CLAIMS[c][3] for c in ids],
                 {"long_name": "test in tests/test_claims.py checking the numbers"}),
        "verdict": ("claim", np.array([L.verdict[c] for c in ids], dtype=np.int8),
                    flag_attrs(VERDICTS, "verdict derived from the evidence")),
        "evidence": ("claim", [text[c] for c in ids],
                     {"long_name": "the evidence: computed quantities and values"}),
        "evidence_claim": ("evidence_row", [r[0] for r in L.rows],
                           {"long_name": "claim the row belongs to"}),
        "evidence_quantity": ("evidence_row", [r[1] for r in L.rows],
                              {"long_name": "quantity computed"}),
        "evidence_value": ("evidence_row", np.array([r[2] for r in L.rows]),
                           {"long_name": "value of the quantity", **one}),
    }


def _sweep_variables(fmap, samples, omega_sweeps, a_sweeps, fifth, near1):
    """The Floquet map, its check points and the sweeps' responses and exponents."""
    from stickslip.analysis.classification import RESPONSES
    from stickslip.model.metadata import flag_attrs

    resp_o, lyap_o, rerun_o = omega_sweeps
    resp_a, lyap_a, rerun_a = a_sweeps
    resp_attrs = flag_attrs(RESPONSES, "long-term response (classify)")
    one = {"units": "1"}
    return {
        "floquet_max": (("floquet_eta", "floquet_a", "floquet_Omega"), fmap,
                        {"long_name": "largest |Floquet multiplier| of the symmetric "
                                      "sliding cycle (NaN outside (17))", **one}),
        **{k: ("check_point", np.asarray(v, dtype=float),
               {"long_name": f"Floquet check point: {k[6:]}", **one})
           for k, v in samples.items()},
        "omega_sweep_response": (("sweep_eta", "omega_sweep"), resp_o.astype(np.int8),
                                 resp_attrs),
        "omega_sweep_lyapunov": (("sweep_eta", "omega_sweep"), lyap_o,
                                 {"long_name": "largest Lyapunov exponent at a = 10 "
                                               "(per forcing period)", **one}),
        "a_sweep_response": (("sweep_eta", "a_sweep"), resp_a.astype(np.int8), resp_attrs),
        "a_sweep_lyapunov": (("sweep_eta", "a_sweep"), lyap_a,
                             {"long_name": "largest Lyapunov exponent at Omega = 1/3 "
                                           "(per forcing period)", **one}),
        "omega_sweep_rerun": (("sweep_eta", "omega_sweep"), rerun_o.astype(np.int8),
                              _RERUN_ATTRS),
        "a_sweep_rerun": (("sweep_eta", "a_sweep"), rerun_a.astype(np.int8), _RERUN_ATTRS),
        "fifth_rerun": ("fifth_sweep", fifth[3].astype(np.int8), _RERUN_ATTRS),
        "near1_rerun": ("near1_sweep", near1[3].astype(np.int8), _RERUN_ATTRS),
        "fifth_response": ("fifth_sweep", fifth[1].astype(np.int8),
                           flag_attrs(RESPONSES, "long-term response at a = 10, eta = 1/3")),
        "fifth_lyapunov": ("fifth_sweep", fifth[2],
                           {"long_name": "largest Lyapunov exponent at a = 10, eta = 1/3 "
                                         "(per forcing period)", **one}),
        "near1_response": ("near1_sweep", near1[1].astype(np.int8),
                           flag_attrs(RESPONSES, "long-term response at a = 10, eta = 1")),
        "near1_lyapunov": ("near1_sweep", near1[2],
                           {"long_name": "largest Lyapunov exponent at a = 10, eta = 1 "
                                         "(per forcing period)", **one}),
    }


def _boundary_variables(bounds, trans):
    """The analytic boundaries at a = 10 and the simulated transitions."""
    from stickslip.analysis.classification import RESPONSES
    from stickslip.model.metadata import flag_attrs

    one = {"units": "1"}
    return {
        "boundary_eta": ("boundary", np.array([b[0] for b in bounds]),
                         {"long_name": "eta of the analytic boundary", **one}),
        "boundary_condition": ("boundary", [b[1] for b in bounds],
                               {"long_name": "condition changing truth: (11), (12), (17)"}),
        "boundary_Omega": ("boundary", np.array([b[2] for b in bounds]),
                           {"long_name": "Omega of the analytic boundary at a = 10",
                            **one}),
        "transition_eta": ("transition", np.array([t[0] for t in trans], dtype=float),
                           {"long_name": "eta of the simulated transition", **one}),
        "transition_Omega": ("transition", np.array([t[1] for t in trans], dtype=float),
                             {"long_name": "Omega where the simulated response changes "
                                           "type at a = 10 (grid midpoint)", **one}),
        "transition_before": ("transition", np.array([t[2] for t in trans], dtype=np.int8),
                              flag_attrs(RESPONSES, "response below the transition")),
        "transition_after": ("transition", np.array([t[3] for t in trans], dtype=np.int8),
                             flag_attrs(RESPONSES, "response above the transition")),
    }
