"""The claims ledger against independent runs, and Fig. 5's durations against the solver."""

import math

import numpy as np
import pytest

from stickslip import classify, simulate

from stickslip.analysis import maps
from stickslip.paper import claims, claims_figure, claims_tables, scenes, sliding_cycle

from stickslip.model import io
from stickslip.analysis.classification import RESPONSES

A, ETA = 10.0, 1.0 / 3.0


@pytest.fixture(scope="module")
def ledger():
    return claims.compute_ledger("quick")


def _value(ds, claim, quantity_start):
    rows = [(q, v) for c, q, v in zip(ds["evidence_claim"].values, ds["evidence_quantity"].values,
                                      ds["evidence_value"].values)
            if c == claim and str(q).startswith(quantity_start)]
    assert len(rows) == 1, (claim, quantity_start, rows)
    return float(rows[0][1])


def _verdict(ds, claim):
    return claims.VERDICTS[int(ds["verdict"].swap_dims(claim="claim_id").sel(claim_id=claim))]


# ---------------------------------------------------------------------------
# Fig. 5
# ---------------------------------------------------------------------------

def _first_exit_brute(alpha_, lam, n=200_000):
    """First forcing phase in (0, 2 pi] where |alpha sin(theta) + lam| > 1 (sampled)."""
    th = np.linspace(0.0, 2 * np.pi, n + 1)[1:]
    out = np.flatnonzero(np.abs(alpha_ * np.sin(th) + lam) > 1.0)
    return th[out[0]] if out.size else math.inf


def test_fig5_durations_match_the_solvers_sticking_phases():
    ds = scenes.stick_duration_map(n_alpha=25, n_lam=21)
    assert ds.attrs["start_phase"] == scenes.STICK_START_PHASE == 0.0
    dur = ds["duration"].values
    region = ds["region"].values
    rng = np.random.default_rng(3)
    checked = set()
    for code in range(8):
        ii, jj = np.nonzero(region == code)
        for k in rng.choice(ii.size, size=min(2, ii.size), replace=False):
            i, j = ii[k], jj[k]
            al, lam = float(ds["alpha"][j]), float(ds["lam"][i])
            if code == 7:  # cannot start sticking: |lambda| > 1, no duration
                assert abs(lam) > 1 and np.isnan(dur[i, j])
                continue
            om = 0.7 if al > 0 else 1.5
            a = al / (1 - om**2)
            if a == 0:
                continue
            tr = simulate(a, om, 0.5, 3 * 2 * np.pi / om, x0=lam, v0=a * om)
            ends = tr.events[tr.events["kind"] == "stick_end"]
            if code == 0:
                assert np.isnan(dur[i, j]) and tr.stuck_forever and ends.size == 0
            else:
                # the solver's first sticking phase, in forcing periods
                assert ends.size > 0
                assert abs(ends["t"][0] * om / (2 * np.pi) - dur[i, j]) < 1e-9
                # and an independent brute-force scan of the force
                assert abs(_first_exit_brute(al, lam) / (2 * np.pi) - dur[i, j]) < 1e-4
            checked.add(code)
    assert checked >= {0, 1, 2, 3, 4, 5, 6}


def test_fig05_draws_duration_beside_regions():
    from stickslip.paper import plotting

    ds = scenes.stick_duration_map(n_alpha=41, n_lam=31)
    fig = plotting.fig05(ds)
    mesh = fig.axes[0].collections[0]
    np.testing.assert_array_equal(np.ma.filled(mesh.get_array(), np.nan).ravel(),
                                  ds["duration"].values.ravel())
    assert "start" in fig.axes[0].get_title()
    assert len([a for a in fig.axes if a.get_label() != "<colorbar>"]) == 2
    plotting._plt().close(fig)


def test_stick_duration_map_rejects_bad_ranges():
    with pytest.raises(ValueError, match="alpha_range"):
        scenes.stick_duration_map(alpha_range=(1.0, -1.0))


# ---------------------------------------------------------------------------
# the symmetric sliding cycle and its multipliers
# ---------------------------------------------------------------------------

def test_cycle_start_is_a_fixed_point_inside_17_only(ledger):
    om = 0.6
    x0, v0 = sliding_cycle.sliding_cycle_start(A, om, ETA)
    tr = simulate(A, om, ETA, 20 * 2 * np.pi / om, x0=float(x0), v0=float(v0))
    ev = tr.events
    T = float(maps.tan_half_pi_over(om))
    assert np.all(ev["kind"] == "reversal")
    np.testing.assert_allclose(ev["x"], 0.0, atol=1e-9)  # (13): reversals at x = 0
    np.testing.assert_allclose(np.abs(ev["v"]), ETA * abs(T), rtol=1e-9)  # v = -+eta T
    np.testing.assert_allclose(np.diff(ev["t"]), np.pi / om, rtol=1e-9)  # half periods
    # a point where (16) has a root but (17) fails: the candidate does not repeat
    a_out, om_out = 0.6, 0.6  # eta g(0.6) = 0.98
    assert not maps.sliding_possible(a_out, om_out, ETA)
    x1, v1 = sliding_cycle.sliding_cycle_start(a_out, om_out, ETA)
    assert np.isfinite(x1)
    tr = simulate(a_out, om_out, ETA, 4 * 2 * np.pi / om_out, x0=float(x1), v0=float(v1))
    assert np.any(tr.events["kind"] == "stick_start") or \
        np.max(np.abs(tr.events["x"][tr.events["kind"] == "reversal"])) > 1e-6
    assert _value(ledger, "c17_cycle", "of these, fraction where the started cycle") == 1.0
    assert _value(ledger, "c17_cycle", "of these, started cycles that repeat") == 0.0
    assert _verdict(ledger, "c17_cycle") == "confirmed"


def test_floquet_map_matches_kernel_and_simulated_contraction(ledger):
    # closed form against the kernel's monodromy of a run from rest (independent paths)
    c = classify(A, 0.6, ETA)
    assert c.response == "slide"
    mu = sliding_cycle.sliding_cycle_multipliers(A, 0.6, ETA)
    np.testing.assert_allclose(np.sort(np.abs(mu)), np.sort(np.abs(c.multipliers)), rtol=1e-6)
    # simulated decay of a perturbation: strobe distance shrinks by max|mu| per period
    x0, v0 = sliding_cycle.sliding_cycle_start(A, 0.6, ETA)
    tr = simulate(A, 0.6, ETA, 60 * 2 * np.pi / 0.6, x0=float(x0) + 1e-6,
                  v0=float(v0), strobe_phase=0.0, as_xarray=False)
    d = np.hypot(tr.strobe["x"] - x0, tr.strobe["v"] - v0)
    n = np.arange(d.size)
    m = d > 1e-11
    slope = np.polyfit(n[m], np.log(d[m]), 1)[0]
    assert abs(slope / math.log(np.abs(mu).max()) - 1) < 0.05
    # Omega = 1/2: the half period holds one whole free oscillation, multiplier 1 exactly,
    # and an x-perturbation neither grows nor decays (the family of eq. (21))
    mu_half = np.abs(sliding_cycle.sliding_cycle_multipliers(A, 0.5, ETA))
    assert abs(mu_half.max() - 1.0) < 1e-12
    xh, vh = sliding_cycle.sliding_cycle_start(A, 0.5, ETA)
    tr = simulate(A, 0.5, ETA, 30 * 2 * np.pi / 0.5, x0=float(xh) + 1e-4, v0=float(vh),
                  strobe_phase=0.0, as_xarray=False)
    dh = np.hypot(tr.strobe["x"] - xh, tr.strobe["v"] - vh)
    assert 0.5e-4 < dh[-1] < 2e-4
    # the ledger's map and checks
    f = ledger["floquet_max"].values
    j, k = 3, 7
    e = float(ledger["floquet_eta"][0])
    want = sliding_cycle.floquet_max(float(ledger["floquet_a"][j]),
                                     float(ledger["floquet_Omega"][k]), e)
    np.testing.assert_equal(f[0, j, k], want)
    np.testing.assert_allclose(ledger["check_mu_kernel"], ledger["check_mu"], rtol=1e-6)
    assert np.nanmax(f) <= 1.0 + 1e-12
    assert _verdict(ledger, "cycle_stability") == "refined"


def test_cycle_helpers_reject_bad_input():
    with pytest.raises(ValueError, match="eta"):
        sliding_cycle.sliding_cycle_start(1.0, 0.6, 1.5)
    with pytest.raises(ValueError, match="Omega"):
        sliding_cycle.floquet_max(1.0, -0.6, 0.5)
    with pytest.raises(ValueError, match="settings"):
        claims.compute_ledger("fast")
    with pytest.raises(ValueError, match="unknown keys"):
        claims.compute_ledger({"n_periods": 3})


# ---------------------------------------------------------------------------
# the ledger's numbers against independent runs
# ---------------------------------------------------------------------------

def test_ledger_stick_counts_match_independent_runs(ledger):
    assert _value(ledger, "c11_necessary", "endless sticking where (11) fails") == 0
    assert _value(ledger, "c12_stable", "(12) holds, kick 1e-3") == 1.0
    assert _value(ledger, "c12_stable", "(11) holds, (12) fails") < 1.0
    # independent: outside (11) no start sticks for ever; a kicked endless stick inside
    # (12) sticks for ever again
    rng = np.random.default_rng(7)
    for _ in range(4):
        om = rng.uniform(0.5, 1.5)
        a = rng.uniform(1.2, 3.0) / abs(1 - om**2)
        tr = simulate(a, om, ETA, 100 * 2 * np.pi / om, x0=rng.uniform(-2, 2), v0=0.0,
                      outputs=())
        assert not tr.stuck_forever
        a12 = 0.9 * ETA / abs(1 - om**2)
        lam = rng.uniform(-1, 1) * (1 - 0.9 * ETA)
        tr = simulate(a12, om, ETA, 100 * 2 * np.pi / om, x0=lam, v0=a12 * om + 0.1,
                      outputs=())
        assert tr.stuck_forever


def test_finite_kick_at_eta_1_leaves_endless_sticking_for_stick_slip():
    """The refinement of (12): at eta = 1 a kick of 0.1 can end in a stick-slip cycle."""
    a, om, lam = 5.143689909377219, 0.9, 0.01863203733220027  # |alpha| = 0.977 <= eta = 1
    assert maps.sticking_stable(a, om, 1.0) and abs(maps.alpha(a, om)) + abs(lam) <= 1
    tr = simulate(a, om, 1.0, 3000 * 2 * np.pi / om, x0=lam, v0=a * om + 0.1, outputs=())
    assert not tr.stuck_forever
    assert tr.n_events > 5000  # one stick start and one stick end per period, to the end
    tr = simulate(a, om, 1.0, 300 * 2 * np.pi / om, x0=lam, v0=a * om + 1e-3, outputs=())
    assert tr.stuck_forever  # the small kick sticks for ever again


def test_ledger_sweeps_match_classify(ledger):
    s = claims.LEDGER_SETTINGS["quick"]
    kw = {"n_transient": s["n_transient"], "n_record": s["n_record"]}
    for dim, fixed in (("omega_sweep", {"a": A}), ("a_sweep", {"Omega": 1.0 / 3.0})):
        x = ledger[dim].values
        for j, eta in enumerate(ledger["sweep_eta"].values):
            for i in (3, x.size // 2, x.size - 2):
                p = dict(fixed, eta=float(eta))
                p["Omega" if dim == "omega_sweep" else "a"] = float(x[i])
                longer = bool(ledger[f"{dim}_rerun"].values[j, i])
                c = classify(p["a"], p["Omega"], p["eta"], n_record=s["n_record"],
                             n_transient=s["n_transient"] * (s["settle_factor"] if longer
                                                             else 1))
                assert c.response == RESPONSES[int(ledger[f"{dim}_response"].values[j, i])]
                assert c.lyapunov == pytest.approx(
                    float(ledger[f"{dim}_lyapunov"].values[j, i]), abs=1e-12)
    # rerun points (if classify left any unsettled): the stored numbers are the longer run's
    for j, i in np.argwhere(ledger["a_sweep_rerun"].values == 1)[:1]:
        c = classify(float(ledger["a_sweep"][i]), 1.0 / 3.0, float(ledger["sweep_eta"][j]),
                     n_record=s["n_record"], n_transient=s["n_transient"] * s["settle_factor"])
        assert c.lyapunov == pytest.approx(float(ledger["a_sweep_lyapunov"].values[j, i]),
                                           abs=1e-12)
    # the evidence is recomputed from the stored arrays
    r = ledger["a_sweep_response"].values
    assert _value(ledger, "chaos_with_a", "points classified chaotic") == \
        np.sum(r == 4)
    a = ledger["a_sweep"].values
    m = (a > 1.125) & (a <= 20)
    assert _value(ledger, "stick_slip_a", "a > 1/(1 - Omega^2)") == np.mean(r[0, m] == 2)
    # Omega = 1/3 to a = 200: nothing chaotic, the largest exponent below zero
    assert _verdict(ledger, "chaos_with_a") == "not_reproduced"
    assert _value(ledger, "chaos_with_a", "largest Lyapunov") < 0
    # eta = 1 near Omega = 1: endless sticking and periodic orbits, nothing irregular
    c = classify(A, 1.0, 1.0, **kw)
    assert c.response == "stick"
    assert _verdict(ledger, "irregular_near_1") == "not_reproduced"


def test_verdict_follows_the_numbers():
    """The chaos-below-1/5 verdict flips when the scan lies in the chaotic window."""
    s = dict(claims.LEDGER_SETTINGS["quick"], fifth_range=[0.1168, 0.1182], fifth_n=3)
    L = claims._Ledger()
    claims._chaos_below_fifth(L, s)
    assert claims.VERDICTS[L.verdict["chaos_below_fifth"]] == "confirmed"
    assert L.value("chaos_below_fifth", "largest Lyapunov exponent (per forcing period)") > 0.1
    s = dict(s, fifth_range=[0.13, 0.15])
    L = claims._Ledger()
    claims._chaos_below_fifth(L, s)
    assert claims.VERDICTS[L.verdict["chaos_below_fifth"]] == "not_reproduced"


def test_ledger_transitions_next_to_boundaries(ledger):
    b = ledger["boundary_Omega"].values
    cond = ledger["boundary_condition"].values
    eta = ledger["boundary_eta"].values
    np.testing.assert_allclose(np.sort(b[(cond == "(11)") & (eta == 1.0)]),
                               np.sqrt([0.9, 1.1]), rtol=1e-15)
    for om, e in zip(b[cond == "(17)"], eta[cond == "(17)"]):
        # (17) changes truth across each boundary
        assert maps.sliding_possible(A, om - 1e-7, e) != maps.sliding_possible(A, om + 1e-7, e)
    # each simulated transition: classify on both neighbours gives the stored labels
    s = claims.LEDGER_SETTINGS["quick"]
    om_grid = ledger["omega_sweep"].values
    step = om_grid[1] - om_grid[0]
    for w, e, before, after in list(zip(ledger["transition_Omega"].values,
                                        ledger["transition_eta"].values,
                                        ledger["transition_before"].values,
                                        ledger["transition_after"].values))[:3]:
        lo = classify(A, w - step / 2, e, n_transient=s["n_transient"], n_record=s["n_record"])
        hi = classify(A, w + step / 2, e, n_transient=s["n_transient"], n_record=s["n_record"])
        assert (lo.response, hi.response) == (RESPONSES[int(before)], RESPONSES[int(after)])
    assert _value(ledger, "critical_Omega", "of these, farther than 2 grid steps") == 0


def test_ledger_predictor_matches_classify(ledger):
    # one point of each decisive region, classified independently
    assert maps.response_regions(A, 0.6, ETA) == 3
    assert classify(A, 0.6, ETA).response == "slide"
    assert maps.response_regions(A, 0.99, ETA) == 2
    assert classify(A, 0.99, ETA).response == "stick"
    assert _value(ledger, "fig6_predictor", "(12) region") >= 0.9
    assert _value(ledger, "fig6_predictor", "(17) region") >= 0.9
    assert _value(ledger, "fig6_predictor", "endless stick outside (11)") == 0


def test_ledger_locus_numbers(ledger):
    om = np.linspace(0.1, 1.0, claims.LEDGER_SETTINGS["quick"]["locus_g_n"])
    assert _value(ledger, "locus_22", "min over Omega in [0.1, 1]") == \
        pytest.approx(np.nanmin(om**2 * maps.g(om)))
    assert _value(ledger, "locus_22", "min over Omega in [0.1, 1]") >= 1.0 - 1e-12
    assert _value(ledger, "locus_22", "min over eta of the paper's") == \
        pytest.approx(float(maps.c_eta(1 / 3)) * 3)
    assert _verdict(ledger, "locus_22") == "refined"


def test_ledger_sec4_cases_match_classify(ledger):
    for om, want in claims.SEC4_CASES:
        assert classify(A, om, ETA).response == want
        assert _value(ledger, "sec4_cases", f"Omega = {om:g}:") == 1.0
    assert _verdict(ledger, "sec4_cases") == "confirmed"


def test_ledger_table_csv_and_netcdf(ledger, tmp_path):
    table = claims_tables.ledger_table(ledger)
    lines = table.strip().splitlines()
    assert len(lines) == 2 + len(claims.CLAIMS)
    for c, line in zip(claims.CLAIMS, lines[2:]):
        assert line.startswith(f"| {c} |")
        assert _verdict(ledger, c).replace("_", " ") in line
    csv_path, md_path, b_path = claims_tables.write_ledger_tables(ledger, tmp_path / "tables")
    rows = b_path.read_text().strip().splitlines()[1:]
    assert len(rows) == ledger.sizes["boundary"]
    for row in rows:  # the distance column is |boundary - nearest transition|
        f = row.split(",")
        assert abs(abs(float(f[2]) - float(f[3])) - float(f[5])) < 2e-6
    csv = csv_path.read_text().strip().splitlines()
    assert len(csv) == 1 + ledger.sizes["evidence_row"]
    assert md_path.read_text() == table
    ds = ledger.copy()
    ds.attrs.update(io.cf_attrs("claims ledger test"))
    io.write_netcdf(ds, tmp_path / "claims.nc")
    back = io.open_checked(tmp_path / "claims.nc").load()
    assert claims_tables.ledger_table(back) == table
    from stickslip.paper import plotting

    plotting.save(claims_figure.plot_ledger(back), tmp_path / "claims")
    assert (tmp_path / "claims.png").stat().st_size > 0


def test_ledger_future_hysteretic(ledger):
    """The yielding spring's Fig. 7: the elastic cycle at Omega = 0.6 is the paper's cycle
    translated by the plastic offset p = x - z (reversal at (1 - alpha) p, so it depends
    on the start), the yielding cycle at 0.9 is one cycle for every start."""
    from stickslip import simulate

    om_e, om_y = claims.HYSTERETIC_OMEGAS
    alpha = claims.HYSTERETIC_SPRING["alpha"]
    assert _value(ledger, "future_hysteretic", f"Omega = {om_e:g}: spread") > 0.05
    assert _value(ledger, "future_hysteretic", f"Omega = {om_y:g}: spread") < 1e-8
    assert _value(ledger, "future_hysteretic", f"Omega = {om_e:g}: yield starts") == 0
    assert _value(ledger, "future_hysteretic", f"Omega = {om_y:g}: yield starts") == 2
    assert _value(ledger, "future_hysteretic", "linear spring") < 1e-9
    assert _verdict(ledger, "future_hysteretic") == "refined"
    # the mechanism, from the events: while elastic r = x - (1 - alpha) p, so the
    # symmetric cycle reverses where x = (1 - alpha) (x - z)
    T = 2 * math.pi / om_e
    ev = simulate(A, om_e, ETA, 300 * T, transient=280 * T, z0=0.5,
                  **claims.HYSTERETIC_SPRING).events
    rev = ev[ev["kind"] == "reversal"]
    assert rev.size > 10
    np.testing.assert_allclose(rev["x"], (1 - alpha) * (rev["x"] - rev["z"]), atol=1e-9)


def test_ledger_few_dof_building(ledger):
    """One storey on the rigid building's friction base: where the rigid building has
    period-1 orbits, the two-mass building has a chaotic one (its exponent checked against
    two nearby trajectories in tests/test_building_harmonic.py) and a longer period."""
    om_c, om_p = claims.BUILDING_OMEGAS
    for om in claims.BUILDING_OMEGAS:
        assert _value(ledger, "few_dof_building", f"Omega = {om:g}, rigid building: period") == 1
        assert _value(ledger, "few_dof_building",
                      f"Omega = {om:g}, rigid building: largest exponent") < -0.5
    assert _value(ledger, "few_dof_building", f"Omega = {om_c:g}, two-mass building (") == 0
    assert _value(ledger, "few_dof_building",
                  f"Omega = {om_c:g}, two-mass building: largest exponent") > 0.1
    assert _value(ledger, "few_dof_building", f"Omega = {om_p:g}, two-mass building (") == 7
    assert _verdict(ledger, "few_dof_building") == "confirmed"
