"""The building under the paper's harmonic base: simulate, classify, the limits.

Independent truths: the paper's own solver and classifier (``stickslip.simulate`` /
``classify`` on :class:`stickslip.System`, kernels that share no code with the
multi-contact engine) for the rigid superstructure, the relative-coordinate identity
that maps the rigid building onto the paper's Fig. 7 model at another amplitude,
central finite differences of the runner for the exact Jacobian, and independent
``simulate`` runs for Newton's orbit.
"""

import math

import numpy as np
import pytest

import stickslip
from stickslip import Building, HarmonicBuilding, ParameterError, System
from stickslip.analysis import building_classification as BC
from stickslip.analysis.responses import RESPONSES
from stickslip.solve.building_harmonic import simulate_building

WB = 2 * math.pi / 2.0  # omega_b of base_period = 2 s


def _building(ratio=3.0, **kw):
    """The two-mass model: base slab and one storey of equal mass, omega_s = ratio omega_b."""
    m = 1e5
    return Building([m], [m * (ratio * WB) ** 2], base_period=2.0, mu=0.05, mu_static=0.15,
                    **kw)


def _paper_events(a, Omega, eta, t_end, x0, v0):
    tr = stickslip.simulate(System(a, Omega, eta, a_A=a, Omega_A=Omega), t_end, x0=x0, v0=v0)
    return tr.events


@pytest.mark.parametrize("a, Omega", [(10.0, 0.6), (10.0, 1.2), (3.0, 0.9), (40.0, 0.25)])
def test_rigid_building_is_the_papers_model_with_the_spring_on_the_ground(a, Omega):
    """Rigid superstructure: System(a, Omega, eta, a_A=a, Omega_A=Omega), u_b = x - x_B."""
    m = HarmonicBuilding(_building(), a, Omega, rigid_superstructure=True)
    t_end = 40 * m.period
    ds = simulate_building(m, t_end)
    ev = _paper_events(a, Omega, m.eta, t_end, 0.0, a * Omega)  # v_rel(0) = 0, as the building
    assert ds.sizes["event"] == ev.size > 10
    kinds = np.array([stickslip.EVENT_CODES[k] for k in ev["kind"]])
    np.testing.assert_array_equal(ds.event_kind.values, kinds)
    assert np.abs(ds.event_time.values - ev["t"]).max() < 1e-10
    u = ev["x"] - a * np.sin(Omega * ev["t"])
    assert np.abs(ds.event_displacement.values - u).max() < 1e-10


def test_rigid_building_is_fig7s_model_at_another_amplitude():
    """In z = x - x_B the paper's fixed-spring model is z'' + z = -a_p (1 - W^2) sin + f; the
    building's u'' + u = a W^2 sin + f: u = -z at a_p = a W^2 / (1 - W^2)."""
    a, Omega = 10.0, 0.6
    m = HarmonicBuilding(_building(), a, Omega, rigid_superstructure=True)
    a_p = a * Omega ** 2 / (1 - Omega ** 2)
    t_end = 40 * m.period
    ds = simulate_building(m, t_end)
    tr = stickslip.simulate(a_p, Omega, m.eta, t_end, x0=0.0, v0=a_p * Omega)
    ev = tr.events
    assert ds.sizes["event"] == ev.size > 10
    assert np.abs(ds.event_time.values - ev["t"]).max() < 1e-10
    z = ev["x"] - a_p * np.sin(Omega * ev["t"])
    assert np.abs(ds.event_displacement.values + z).max() < 1e-10


def test_stiff_storeys_converge_to_the_rigid_building():
    """The gap to the rigid building falls with the storey period (about as its square)."""
    a, Omega = 10.0, 0.6
    rigid = simulate_building(HarmonicBuilding(_building(), a, Omega,
                                               rigid_superstructure=True), 20 * 2 * math.pi / Omega)
    gaps = []
    for ratio in (10.0, 40.0):
        m = HarmonicBuilding(_building(ratio, damping=0.05), a, Omega)
        ds = simulate_building(m, 20 * m.period)
        assert ds.sizes["event"] == rigid.sizes["event"]
        gaps.append(np.abs(ds.event_time.values - rigid.event_time.values).max())
    assert gaps[1] < gaps[0] / 8  # (40 / 10)^2 = 16 for a second-order gap
    assert gaps[1] < 1e-2


@pytest.mark.parametrize("a, Omega", [(10.0, 0.6), (10.0, 0.5), (10.0, 1.2), (10.0, 0.81),
                                      (10.0, 1.23)])
def test_rigid_classification_is_the_papers(a, Omega):
    """Response, period and multipliers; the exponent map for map (the same record)."""
    m = HarmonicBuilding(_building(), a, Omega, rigid_superstructure=True)
    kw = dict(n_transient=300, n_record=60)
    c = stickslip.classify(m, **kw)
    p = stickslip.classify(System(a, Omega, m.eta, a_A=a, Omega_A=Omega), v0=a * Omega, **kw)
    assert (c.response, c.period) == (p.response, p.period)
    assert c.response in ("slide", "stick-slip")
    assert c.n_stick_per_period == p.n_stick_per_period
    assert c.n_reversals_per_period == p.n_reversals_per_period
    mc = np.sort_complex(np.round(c.multipliers, 12))
    mp = np.sort_complex(np.round(p.multipliers, 12))
    assert np.abs(mc - mp).max() < 1e-8
    if c.settled_by == p.settled_by == "recurrence":
        assert abs(c.lyapunov - p.lyapunov) < 1e-9


def test_rigid_chaotic_point_has_the_papers_positive_exponent():
    """Fig. 7's chaotic window (a_p = 10, Omega = 0.118) is the rigid building at
    a = a_p (1 - W^2) / W^2: positive exponents, both settled by them, and close (two
    records of one chaotic attractor from different starts)."""
    Omega = 0.118
    a = 10.0 * (1 - Omega ** 2) / Omega ** 2
    m = HarmonicBuilding(_building(), a, Omega, rigid_superstructure=True)
    c = stickslip.classify(m, n_transient=200, n_record=200, max_periods=400)
    p = stickslip.classify(10.0, Omega, m.eta, n_transient=200, n_record=200, max_periods=400)
    assert c.response == p.response == "chaotic"
    assert c.lyapunov > 0.1 and abs(c.lyapunov - p.lyapunov) < 0.25 * p.lyapunov


def test_unbounded_resonance_is_undetermined():
    """The rigid building at Omega = 1 with eta < pi a / 4 slides further every period
    (Den Hartog); the flexible one's coupled modes are detuned and it settles."""
    b = _building()
    c = stickslip.classify(HarmonicBuilding(b, 10.0, 1.0, rigid_superstructure=True),
                           n_transient=100, n_record=20)
    assert c.response == "undetermined" and not c.converged
    pts = c.strobe.q.sel(dof=-1).values
    assert np.all(np.diff(np.abs(pts)) != 0) and abs(pts[-1]) > abs(pts[0])
    c = stickslip.classify(HarmonicBuilding(b, 10.0, 1.0), n_transient=100, n_record=20)
    assert c.response == "slide" and c.converged


def test_exact_jacobian_against_central_differences():
    """A period of the flexible building with stick starts and stick ends, and one sliding."""
    opts = BC._options({})
    for Omega, kinds in ((0.4, {0, 1}), (0.7, {2})):
        m = HarmonicBuilding(_building(), 10.0, Omega)
        rec = BC._Record(m, np.zeros(4), 30, opts)
        k = 25
        assert kinds <= set(rec.period_events(k)["kind"].tolist())
        assert rec.ph[k, 0] != 0  # the section point slides: the map is smooth there
        x = rec.P[k]

        def one(y):
            return BC._Record(m, y, 1, opts, tangent=False).P[1]

        h = 1e-6
        Jfd = np.column_stack([(one(x + h * e) - one(x - h * e)) / (2 * h) for e in np.eye(4)])
        assert np.abs(rec.jac[k] - Jfd).max() < 1e-6 * np.abs(Jfd).max()


def test_exact_jacobian_at_a_stuck_section_point():
    """The base stuck at the section (Omega = 0.33): the columns of q and of the storey's
    velocity against central differences (the base stays stuck under them); the base's
    velocity column is projected out, as the run's start sets it."""
    opts = BC._options({})
    m = HarmonicBuilding(_building(), 10.0, 0.33)
    rec = BC._Record(m, np.zeros(4), 30, opts)
    k = next(k for k in range(20, 29) if rec.ph[k, 0] == 0)
    x = rec.P[k]
    assert abs(x[2]) < 1e-12  # v_b: stuck to the ground

    def one(y):
        return BC._Record(m, y, 1, opts, tangent=False).P[1]

    h = 1e-6
    cols = [0, 1, 3]
    Jfd = np.column_stack([(one(x + h * e) - one(x - h * e)) / (2 * h)
                           for e in np.eye(4)[cols]])
    assert np.abs(rec.jac[k][:, cols] - Jfd).max() < 1e-6 * np.abs(Jfd).max()
    assert np.all(rec.jac[k][:, 2] == 0.0)


def test_newtons_orbit_is_a_fixed_point_of_an_independent_run():
    m = HarmonicBuilding(_building(), 10.0, 1.2)
    c = stickslip.classify(m, n_transient=100, n_record=40)
    assert c.settled_by == "newton" and c.response == "slide" and c.period == 1
    q, v = c.strobe.orbit_q.values, c.strobe.orbit_v.values
    ds = stickslip.simulate(m, 5 * m.period, x0=q, v0=v, strobe_phase=0.0)
    scale = 1 + max(np.abs(q).max(), np.abs(v).max())
    assert np.abs(ds.strobe_q.values - q).max() < 1e-7 * scale
    assert np.abs(ds.strobe_v.values - v).max() < 1e-7 * scale
    assert np.abs(c.multipliers).max() < 1


def test_simulate_dataset():
    m = HarmonicBuilding(_building(), 10.0, 0.45)
    ds = stickslip.simulate(m, 30 * m.period, dt=0.05, strobe_phase=0.0, transient=10 * m.period)
    assert set(ds.dof.values) == {-1, 0}
    assert ds.q.dims == ("time", "dof") and ds.time.values[0] == pytest.approx(10 * m.period)
    assert (ds.event_time >= 10 * m.period).all()
    assert ds.sizes["n"] == 21
    # a Poincare sample is the dense output's state at the same instant
    dense = stickslip.simulate(m, 30 * m.period, sample_times=ds.strobe_time.values)
    np.testing.assert_allclose(dense.q.values, ds.strobe_q.values, rtol=0, atol=1e-12)
    # sticking: the base's relative velocity is zero and its force within F_s = 1
    st = ds.sticking.sel(contact=0).values == 1
    assert st.any() and (~st).any()
    assert np.abs(ds.v.sel(dof=-1).values[st]).max() < 1e-12
    assert np.abs(ds.contact_force.sel(contact=0).values[st]).max() <= 1 + 1e-12
    assert np.abs(np.abs(ds.contact_force.sel(contact=0).values[~st]) - m.eta).max() < 1e-12


def test_model_pickles_and_is_immutable():
    import copy
    import pickle

    m = HarmonicBuilding(_building(), 10.0, 0.6, rigid_superstructure=True)
    assert pickle.loads(pickle.dumps(m)) == m == copy.deepcopy(m)
    assert hash(m) == hash(copy.copy(m))
    assert m != HarmonicBuilding(_building(), 10.0, 0.6)
    with pytest.raises(AttributeError, match="immutable"):
        m.a = 3.0


def test_stuck_base_is_stick():
    """a Omega^2 < 1 from rest: the ground never breaks the base loose."""
    m = HarmonicBuilding(_building(), 10.0, 0.3)
    c = stickslip.classify(m, n_transient=100, n_record=20)
    assert c.response == "stick" and c.period == 1 and c.lyapunov == 0.0


@pytest.mark.parametrize("make, match", [
    (lambda: HarmonicBuilding(Building([1e5], [1e8], mu=0.05), 10.0, 0.6), "base_period"),
    (lambda: HarmonicBuilding(_building(), -1.0, 0.6), "^a must be"),
    (lambda: HarmonicBuilding(_building(), 10.0, 0.0), "^Omega must be"),
    (lambda: HarmonicBuilding(_building(), 10.0, -0.5), "^Omega must be"),
    (lambda: HarmonicBuilding(_building(), math.nan, 0.5), "^a must be"),
    (lambda: HarmonicBuilding(Building([1e5], [1e8], base_period=2.0, mu=0.0, mu_static=0.0),
                              10.0, 0.6), "mu_static"),
    (lambda: HarmonicBuilding("building", 10.0, 0.6), "stickslip.Building"),
    (lambda: stickslip.classify(HarmonicBuilding(_building(), 10.0, 0.6), n_record=2),
     "n_record"),
    (lambda: stickslip.classify(HarmonicBuilding(_building(), 10.0, 0.6), strobe_phase=1.0),
     "strobe_phase"),
    (lambda: stickslip.classify(HarmonicBuilding(_building(), 10.0, 0.6), 0.6), "Omega"),
    (lambda: stickslip.simulate(HarmonicBuilding(_building(), 10.0, 0.6), -1.0), "t_end"),
    (lambda: stickslip.simulate(HarmonicBuilding(_building(), 10.0, 0.6), 10.0,
                                x0=[0.0, 0.0, 0.0]), "q0"),
])
def test_bad_input_is_one_line(make, match):
    with pytest.raises(ParameterError, match=match) as exc:
        make()
    assert "\n" not in str(exc.value)


def test_scene_kind_runs_a_small_diagram(tmp_path):
    from stickslip.workflow.registry import KINDS, resolve_config

    kind = KINDS["building_bifurcation"]
    cfg = {"scenes": {"b": {"kind": "building_bifurcation", "range": [0.3, 0.6], "n": 3,
                            "ratios": [3.0], "n_transient": 40, "n_record": 10}}}
    s = resolve_config(cfg)["scenes"]["b"]
    ds = kind.compute("b", s, None, lambda msg: None)
    assert not kind.required_variables - set(ds.variables)
    assert list(ds.row.values) == [3.0, math.inf, -1.0]
    assert ds.response.dims == ("row", "Omega") and ds.sizes["Omega"] == 3
    for name in ds.data_vars:
        assert "units" in ds[name].attrs or "flag_values" in ds[name].attrs, name
    # the rigid row's slide ends are the paper's (spring on the ground) model's, in u_b
    om = float(ds.Omega[1])
    T = 2 * math.pi / om
    ev = _paper_events(10.0, om, 1 / 3, 50 * T, 0.0, 10.0 * om)
    ev = ev[(ev["t"] >= 40 * T) & (ev["kind"] != "stick_end")]
    u = ev["x"] - 10.0 * np.sin(om * ev["t"])
    got = ds.u_tilde.sel(row=math.inf).isel(Omega=1).values
    got = got[np.isfinite(got)]
    assert got.size == u.size > 0 and np.abs(got - u).max() < 1e-9
    fig = kind.figures[0].plot({"main": ds}, s)
    assert len(fig.axes) >= 9
    _written_and_read(ds, tmp_path / "scene.nc")


def _written_and_read(ds, path):
    """The project's CF check, checksum and NetCDF round trip."""
    from stickslip.model.io import cf_attrs, open_checked, verify_file, write_netcdf

    ds = ds.assign_attrs(cf_attrs("test"))
    write_netcdf(ds, path)
    verify_file(path)
    back = open_checked(path).load()
    for name in ds.data_vars:
        np.testing.assert_array_equal(back[name].values, ds[name].values)


def test_simulate_dataset_is_cf_and_round_trips(tmp_path):
    m = HarmonicBuilding(_building(), 10.0, 0.45)
    ds = stickslip.simulate(m, 10 * m.period, dt=0.5, strobe_phase=0.0)
    _written_and_read(ds, tmp_path / "run.nc")


def test_batch_is_point_by_point():
    b = _building()
    kw = dict(n_transient=100, n_record=20)
    ds = BC.classify_building_batch(b, 10.0, [0.45, 0.7, 0.3], **kw)
    for i, om in enumerate((0.45, 0.7, 0.3)):
        c = stickslip.classify(HarmonicBuilding(b, 10.0, om), **kw)
        assert RESPONSES[int(ds.response[i])] == c.response
        assert int(ds.period[i]) == c.period
        np.testing.assert_equal(float(ds.lyapunov[i]), c.lyapunov)


@pytest.mark.parametrize("scene, key", [
    ({"range": [0.0, 1.0]}, "scenes.b.range"),
    ({"ratios": [3.0, -1.0]}, "scenes.b.ratios"),
    ({"n_record": 4}, "scenes.b.n_record"),
])
def test_scene_settings_are_checked(scene, key):
    from stickslip.workflow.registry import ConfigError, resolve_config

    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        resolve_config({"scenes": {"b": {"kind": "building_bifurcation", **scene}}})


def test_chaotic_exponent_against_two_nearby_trajectories():
    """The two-mass building at Omega = 0.43 (omega_s = 3 omega_b) is chaotic; along one
    stretch of its attractor the exact tangent's stretching equals that of two runs 1e-10
    apart, renormalised every few periods along their own separation (Benettin)."""
    m = HarmonicBuilding(_building(), 10.0, 0.43)
    c = stickslip.classify(m, n_transient=300, n_record=60)
    assert c.response == "chaotic" and c.converged and c.lyapunov > 0.1
    x = np.concatenate((c.strobe.q.values[-1], c.strobe.v.values[-1]))
    n, blocks, eps = 6, 12, 1e-10
    rec = BC._Record(m, x, n * blocks, BC._options({}))
    u = np.array([0.5, -0.3, 0.7, 0.4])
    u /= np.linalg.norm(u)
    tangent, w = 0.0, u.copy()
    for J in rec.jac:
        w = J @ w
        tangent += math.log(np.linalg.norm(w))
        w /= np.linalg.norm(w)
    tangent /= n * blocks
    pair, d = 0.0, u.copy()
    for _ in range(blocks):
        runs = [stickslip.simulate(m, n * m.period, x0=y[:2], v0=y[2:], strobe_phase=0.0)
                for y in (x, x + eps * d)]
        ends = [np.concatenate((r.strobe_q.values[-1], r.strobe_v.values[-1])) for r in runs]
        sep = ends[1] - ends[0]
        pair += math.log(np.linalg.norm(sep) / eps)
        d = sep / np.linalg.norm(sep)
        x = ends[0]
    pair /= n * blocks
    assert tangent > 0.05
    assert abs(pair - tangent) < 0.02 * tangent
