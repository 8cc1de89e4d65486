# Tiny configuration for the test suite: every scene end to end in seconds.
results: results-test
chunk_size: 60
threads: 1
numba_cache_dir: .numba_cache
dask:
  scheduler: threads
  workers: 2

scenes:
  fig05: {kind: stick_map, alpha: [-3.0, 3.0], lam: [-1.5, 1.5], n_alpha: 61, n_lam: 31}
  fig06: {kind: reference_maps, a: [0.1, 100.0], Omega: [0.05, 10.0], n_a: 24, n_Omega: 30, eta: [0.3333333333333333, 1.0]}
  fig07: {kind: bifurcation, swept: Omega, range: [0.05, 1.5], n: 20, a: 10.0, eta: 0.3333333333333333, n_transient: 40, n_record: 10}
  fig09: {kind: bifurcation, swept: a, range: [0.5, 20.0], n: 12, Omega: 0.3333333333333333, eta: 1.0, n_transient: 40, n_record: 10}
  fig11: {kind: time_history, a: 10.0, Omega: 0.09, eta: 0.3333333333333333, t_end: 200.0, dt: 0.1, last: 60.0}
  fig12: {kind: phase_portrait, a: 10.0, Omega: 0.09, eta: 0.3333333333333333, t_end: 200.0, dt: 0.1, last: 60.0}
  map_comparison:
    kind: map_comparison
    a: [0.1, 100.0]
    Omega: [0.05, 10.0]
    n_a: 10
    n_Omega: 10
    eta: [0.3333333333333333, 1.0]
    n_transient: 60
    n_record: 20
    max_periods: 400
    locus_eta: [0.3333333333333333, 1.0]
    locus_n_a: 10
    locus_n_Omega: 4
    locus_Omega: [0.2, 1.0]
  trade_study: {kind: trade_study, quick: true, repeats: 1}
  den_hartog_viscous: {kind: den_hartog_viscous, a: [0.5, 20.0], Omega: [0.3, 1.5], n_a: 4, n_Omega: 3, eta: 0.3333333333333333, zeta: [0.0, 0.2], n_transient: 40, n_record: 16}
  claims: {kind: claims_ledger, level: quick}
  branch: {kind: orbit_branch, a: 10.0, Omega: 0.6, eta: 0.3333333333333333, parameter: Omega, stop: 0.57}
  curves: {kind: boundary_curves, eta: 0.3333333333333333, n_a: 24, n_Omega: 30, classified_map: map_comparison, curves: [{a: 10.0, Omega: 0.6, parameter: a, toward: 0.1, stop: 0.58, step2: 0.01, label: "(17)"}]}
