# Beyond the paper: the paper's future work (eq. 1: a dashpot and a moving spring support)
# and the coexisting attractors of Sec. 3's overlap regions.  Not part of `make paper`:
#   make study CONFIG=config/beyond_paper.yaml
# All parameters are dimensionless (a = A/x_s, Omega = omega_b/omega, eta = F_k/F_s).

results: results
chunk_size: 2500
threads: 2
numba_cache_dir: .numba_cache
dask:
  scheduler: threads
  workers: 2

scenes:
  # coexisting attractors and their basins at one bistable point (issue: Sec. 3, near Omega = 1)
  basins_bistable:
    kind: basins
    a: 5.0
    Omega: 0.9
    eta: 1.0
    starts: 41
  # number of coexisting attractors over the Fig. 6 plane, against the analytic overlap
  attractor_map:
    kind: attractor_map
    n_a: 40
    n_Omega: 40
    eta: [0.3333333333333333, 1.0]
    starts: 4
  # beyond the paper (eq. 1): the dashpot, with Den Hartog's combined Coulomb + viscous
  # non-stop boundary, and the moving spring support (docs/physics.md)
  den_hartog_viscous:
    kind: den_hartog_viscous
    a: [0.3, 30.0]
    Omega: [0.1, 2.0]
    n_a: 60
    n_Omega: 60
    eta: 0.3333333333333333
    zeta: [0.0, 0.05, 0.2]
    n_transient: 500
    n_record: 200
  spring_support:
    kind: spring_support
    a: 10.0
    Omega: 0.6
    eta: 0.3333333333333333
    zeta: 0.0
    a_A: [0.0, 8.0]
    n_a_A: 33
    Omega_A: [0.1, 2.0]
    n_Omega_A: 39
    n_transient: 300
    n_record: 100
  spring_support_bifurcation:
    kind: spring_support_bifurcation
    a: 10.0
    Omega: 0.6
    eta: 0.3333333333333333
    zeta: 0.0
    Omega_A: 0.85
    a_A: [0.0, 6.0]
    n: 241
    n_transient: 300
    n_record: 60
  # the paper's future work, a bilinear hysteretic spring (docs/engine.md, docs/physics.md):
  # Fig. 7's diagram with the spring yielding, and against the yield displacement at the
  # paper's two sample frequencies
  hysteretic_fig7:
    kind: hysteretic_bifurcation
    a: 10.0
    eta: 0.3333333333333333
    alpha: 0.1
    u_y: 1.0
    swept: Omega
    range: [0.05, 1.0]
    n: 191
    n_transient: 150
    n_record: 30
  hysteretic_u_y_Omega06:
    kind: hysteretic_bifurcation
    a: 10.0
    Omega: 0.6
    eta: 0.3333333333333333
    alpha: 0.1
    swept: u_y
    range: [0.1, 3.0]
    n: 146
    n_transient: 150
    n_record: 30
  hysteretic_u_y_Omega009:
    kind: hysteretic_bifurcation
    a: 10.0
    Omega: 0.09
    eta: 0.3333333333333333
    alpha: 0.1
    swept: u_y
    range: [0.1, 3.0]
    n: 146
    n_transient: 100
    n_record: 20
  # the plastic state the run starts with, at Omega = 0.6 (the settled cycle stays elastic
  # and remembers it) and the map of settled responses over (u_y, Omega) with the largest
  # exponent: 60 x 96 points (three chunks; 296 s wall, 120 s CPU, in-process on the shared
  # 2-core development VM at load 5-8)
  hysteretic_z0_Omega06:
    kind: hysteretic_bifurcation
    a: 10.0
    Omega: 0.6
    eta: 0.3333333333333333
    alpha: 0.1
    u_y: 1.0
    swept: z0
    range: [-1.0, 1.0]
    n: 81
    n_transient: 150
    n_record: 30
  hysteretic_map:
    kind: hysteretic_response_map
    a: 10.0
    eta: 0.3333333333333333
    alpha: 0.1
    u_y: [0.2, 5.0]
    Omega: [0.05, 1.0]
    n_u_y: 60
    n_Omega: 96
    n_transient: 200
    n_record: 32
    p_max: 8
    exponents: true
  # the hysteretic spring on a record: a hybrid isolator (a lead-rubber bearing, elastic
  # period 1 s, post-yield ratio 0.1, yield at 1 cm, beside a flat slider, mu = 0.03) on
  # El Centro, with the bearing's force-displacement loops (needs the [records] extra)
  hybrid_isolator_el_centro:
    kind: hybrid_isolator_response
    record: el_centro
    period: 1.0
    mu: 0.03
    alpha: 0.1
    u_y: 0.01
    dt: 0.005
  # continuation (issue 26, docs/continuation.md): orbits followed, not sampled.
  # the classified map at eta = 1/3 that the boundary curves are drawn over (the default
  # map_comparison grid of config/config.yaml, one eta: ~25 600 points)
  map_eta13:
    kind: map_comparison
    a: [0.1, 100.0]
    Omega: [0.05, 10.0]
    n_a: 160
    n_Omega: 160
    eta: [0.3333333333333333]
  # the symmetric sliding cycle from Omega = 0.6 down: neutral at Omega = 1/2, ends where
  # a sliding phase grazes v_rel = 0, exactly where (17) a = eta g(Omega) stops holding
  sliding_cycle_branch:
    kind: orbit_branch
    a: 10.0
    Omega: 0.6
    eta: 0.3333333333333333
    parameter: Omega
    stop: 0.3
  # the period-1 stick-slip orbit SESER from Omega = 0.125 down through its period doubling
  # at 0.1223247, and the doubled (period-2) orbit switched to there; x0, v0: the orbit at
  # forcing phase 0 (800 periods from rest at Omega = 0.125)
  seser_period_doubling:
    kind: orbit_branch
    a: 10.0
    Omega: 0.125
    eta: 0.3333333333333333
    parameter: Omega
    stop: 0.118
    x0: 0.05193308254918988
    v0: 0.1010879826911531
    step: 0.002
    max_step: 0.01
    double_at_period_doubling: true
  # existence boundaries in (a, Omega) at eta = 1/3 over Fig. 6 and the classified map:
  # where the sliding cycle ends (both sides of the pole at Omega = 1), the fold bounding
  # the chaotic window at Omega = 0.1166 and the period-doubling tongue of SESER
  existence_boundaries:
    kind: boundary_curves
    eta: 0.3333333333333333
    curves:
      - {a: 10.0, Omega: 0.6, parameter: a, toward: 0.1, stop: 0.345,
         label: "sliding cycle ends (17)"}
      - {a: 10.0, Omega: 0.6, parameter: a, toward: 0.1, stop: 0.95,
         label: "sliding cycle ends (17)"}
      - {a: 10.0, Omega: 2.0, parameter: a, toward: 0.01, stop: 1.1, step2: 0.05,
         max_step2: 0.5, label: "sliding cycle ends (17)"}
      - {a: 10.0, Omega: 2.0, parameter: a, toward: 0.01, stop: 9.5, step2: 0.05,
         max_step2: 0.5, label: "sliding cycle ends (17)"}
      - {a: 10.0, Omega: 0.116, parameter: Omega, toward: 0.125, stop: 9.0, kind: fold,
         x0: 0.4706917131315765, v0: -0.2203026836851769, step2: 0.05, max_step2: 0.2,
         label: "fold of the SESER orbit (lower edge of the chaotic window)"}
      - {a: 10.0, Omega: 0.116, parameter: Omega, toward: 0.125, stop: 10.6, kind: fold,
         x0: 0.4706917131315765, v0: -0.2203026836851769, step2: 0.05, max_step2: 0.2,
         label: "fold of the SESER orbit (lower edge of the chaotic window)"}
      - {a: 10.0, Omega: 0.125, parameter: Omega, toward: 0.118, stop: 14.5,
         kind: period_doubling, x0: 0.05193308254918988, v0: 0.1010879826911531,
         step2: 0.25, max_step2: 0.5, label: "period doubling of the SESER orbit"}
    classified_map: map_eta13
    zoom: {a: [8.5, 15.0], Omega: [0.112, 0.126]}
  # the period-1 stick-slip orbit with one stick phase per period (SER, settled at a = 10,
  # Omega = 0.15; it exists for Omega in [0.1404, 0.1827] there): its grazing edge and its
  # stick-start edge continued up in a (the two-stick SESER orbit's are in
  # existence_boundaries; downward both turn near a = 7-8, where the curve's steps after
  # the turn grow to 0.06 in Omega: left out until that is resolved)
  stick_slip_boundaries:
    kind: boundary_curves
    eta: 0.3333333333333333
    curves:
      - {a: 10.0, Omega: 0.15, parameter: Omega, toward: 0.12, stop: 20.0, step: 0.002,
         step2: 0.05, max_step2: 0.1, label: "one-stick orbit SER: grazing edge"}
      - {a: 10.0, Omega: 0.15, parameter: Omega, toward: 0.2, stop: 20.0, step: 0.002,
         step2: 0.05, max_step2: 0.1, label: "one-stick orbit SER: stick-start edge"}
    classified_map: map_eta13
    zoom: {a: [9.0, 20.0], Omega: [0.13, 0.19]}
  # the period-3, -5 and -7 windows at a = 10 (each 2e-5 ... 1.4e-4 wide in Omega, found
  # by a fine classify sweep): both edges of each, continued in a until the window closes
  # (the edges meet or turn); the period-3 orbit sticks to the support at phase 0
  window_boundaries:
    kind: boundary_curves
    eta: 0.3333333333333333
    curves:
      - {a: 10.0, Omega: 0.08881, parameter: Omega, toward: 0.0887, stop: 9.5,
         period: 3, x0: 0.48646847599701093, v0: 0.8881, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-3 window: grazing edge"}
      - {a: 10.0, Omega: 0.08881, parameter: Omega, toward: 0.0887, stop: 10.25,
         period: 3, x0: 0.48646847599701093, v0: 0.8881, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-3 window: grazing edge"}
      - {a: 10.0, Omega: 0.08881, parameter: Omega, toward: 0.0889, stop: 9.5,
         period: 3, x0: 0.48646847599701093, v0: 0.8881, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-3 window: stick-start edge"}
      - {a: 10.0, Omega: 0.08881, parameter: Omega, toward: 0.0889, stop: 10.25,
         period: 3, x0: 0.48646847599701093, v0: 0.8881, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-3 window: stick-start edge"}
      - {a: 10.0, Omega: 0.09244, parameter: Omega, toward: 0.0922, stop: 9.5,
         period: 5, x0: 0.47473568414047, v0: 0.714349189150129, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-5 window: grazing edge"}
      - {a: 10.0, Omega: 0.09244, parameter: Omega, toward: 0.0922, stop: 10.25,
         period: 5, x0: 0.47473568414047, v0: 0.714349189150129, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-5 window: grazing edge"}
      - {a: 10.0, Omega: 0.09244, parameter: Omega, toward: 0.0927, stop: 9.5, kind: period_doubling,
         period: 5, x0: 0.47473568414047, v0: 0.714349189150129, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-5 window: period doubling"}
      - {a: 10.0, Omega: 0.09244, parameter: Omega, toward: 0.0927, stop: 10.25, kind: period_doubling,
         period: 5, x0: 0.47473568414047, v0: 0.714349189150129, step: 1.0e-5, step2: 0.02,
         max_step2: 0.2, label: "period-5 window: period doubling"}
      - {a: 10.0, Omega: 0.09264, parameter: Omega, toward: 0.0925, stop: 9.5,
         period: 7, x0: 0.5221944143272834, v0: 0.6992559705135609, step: 1.0e-6, step2: 0.02,
         max_step2: 0.2, label: "period-7 window: grazing edge"}
      - {a: 10.0, Omega: 0.09264, parameter: Omega, toward: 0.0925, stop: 10.25,
         period: 7, x0: 0.5221944143272834, v0: 0.6992559705135609, step: 1.0e-6, step2: 0.02,
         max_step2: 0.2, label: "period-7 window: grazing edge"}
      - {a: 10.0, Omega: 0.09264, parameter: Omega, toward: 0.0928, stop: 9.5, kind: period_doubling,
         period: 7, x0: 0.5221944143272834, v0: 0.6992559705135609, step: 1.0e-6, step2: 0.02,
         max_step2: 0.2, label: "period-7 window: period doubling"}
      - {a: 10.0, Omega: 0.09264, parameter: Omega, toward: 0.0928, stop: 10.25, kind: period_doubling,
         period: 7, x0: 0.5221944143272834, v0: 0.6992559705135609, step: 1.0e-6, step2: 0.02,
         max_step2: 0.2, label: "period-7 window: period doubling"}
    classified_map: map_eta13
    zoom: {a: [9.5, 10.25], Omega: [0.0878, 0.0930]}
  # a 3-storey shear building on a flat slider (mu = 0.06) on El Centro, against the same
  # building on a fixed base (docs/building.md; the building of
  # benchmarks/REPORT-building-opensees.md: storey dashpots beta k_i, i.e. these modal
  # ratios of the fixed-base building; needs the [records] extra)
  building_el_centro:
    kind: building_record_response
    record: el_centro
    masses: [200000.0, 200000.0, 200000.0]
    stiffnesses: [260000000.0, 220000000.0, 160000000.0]
    damping: [0.02, 0.05130255063931749, 0.07722861960838426]
    mu: 0.06
    dt: 0.01
  # the same building on a friction pendulum (restoring spring of period T_b with the total
  # mass): peak drift and isolator displacement over T_b x mu for the four named records
  building_spectrum:
    kind: building_spectrum
    records: [el_centro, loma_prieta, northridge, san_fernando]
    masses: [200000.0, 200000.0, 200000.0]
    stiffnesses: [260000000.0, 220000000.0, 160000000.0]
    damping: [0.02, 0.05130255063931749, 0.07722861960838426]
    period: [1.5, 4.0]
    n_period: 11
    mu: [0.02, 0.12]
    n_mu: 11
  # OpenSees (zeroLength storeys, ElasticPP slider, Newmark; the [peers] extra) against the
  # exact building_response for the building above on El Centro: the error of the peak base
  # displacement and of the worst peak drift over pre-slide x steps per sample against CPU
  # time, and the cheapest run within 1e-4 on both against the engine
  # (benchmarks/REPORT-building-opensees.md; without openseespy the engine only, said in
  # one log line)
  building_trade_study:
    kind: building_trade_study
    record: el_centro
    masses: [200000.0, 200000.0, 200000.0]
    stiffnesses: [260000000.0, 220000000.0, 160000000.0]
    zeta_1: 0.02
    mu: 0.06
    pre_slides: [1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9]
    steps_per_sample: [4, 16, 64]
    target: 1.0e-4
    extra_time: 10.0
    repeats: 5
  # the two-mass building (base slab + one storey of equal mass, storey damping 2 %) on the
  # paper's friction base under its harmonic ground, at the paper's (a, eta): Fig. 7's
  # diagram per storey-to-base frequency ratio, with the rigid building and the paper's own
  # Fig. 7 model (spring on a fixed support) as rows (docs/building.md; 62 s of CPU on the
  # 2-core VM), and its stick-slip band resolved (59 s of CPU)
  building_bifurcation:
    kind: building_bifurcation
    a: 10.0
    eta: 0.3333333333333333
    ratios: [3.0, 10.0]
    range: [0.05, 1.5]
    n: 146
    n_transient: 300
    n_record: 60
  building_bifurcation_band:
    kind: building_bifurcation
    a: 10.0
    eta: 0.3333333333333333
    ratios: [3.0, 10.0]
    range: [0.3, 0.55]
    n: 126
    n_transient: 300
    n_record: 60
