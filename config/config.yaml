# stickslip pipeline configuration: `make paper` runs every scene below.
# All parameters are dimensionless (a = A/x_s, Omega = omega_b/omega, eta = F_k/F_s).
# Validated by workflow/schemas/config.schema.yaml before any job runs.

results: results            # output root
chunk_size: 20000           # parameter points per chunk job (the batching knob on clusters); each
                            # job pays ~3 s of start-up (imports, numba target, kernel loads)
threads: 1                  # threads per compute job (numba); one job per core is fastest here
numba_cache_dir: .numba_cache
# figure_formats: [png]     # the default draws PNG and PDF; PNG only halves a figure job
dask:
  scheduler: threads        # "threads", "synchronous", "local_cluster" or a scheduler address
  workers: 1                # the paper's reduces are one pass each (CPU time = wall time at 2
                            # workers): a second worker would only hold a core a plot could use

scenes:
  fig05:
    kind: stick_map
    alpha: [-3.0, 3.0]
    lam: [-1.5, 1.5]
    n_alpha: 601
    n_lam: 301
  fig06:
    kind: reference_maps
    a: [0.1, 100.0]
    Omega: [0.05, 10.0]
    n_a: 300
    n_Omega: 400
    eta: [0.3333333333333333, 0.6666666666666666, 1.0]
  fig07:
    kind: bifurcation
    swept: Omega
    range: [0.05, 1.5]
    n: 1000
    a: 10.0
    eta: 0.3333333333333333
    n_transient: 500
    n_record: 100
  fig08:
    kind: bifurcation
    swept: Omega
    range: [0.05, 1.5]
    n: 1000
    a: 10.0
    eta: 1.0
    n_transient: 500
    n_record: 100
  fig09:
    kind: bifurcation
    swept: a
    range: [0.1, 20.0]
    n: 1000
    Omega: 0.3333333333333333
    eta: 0.3333333333333333
    n_transient: 500
    n_record: 100
  fig10:
    kind: bifurcation
    swept: a
    range: [0.1, 20.0]
    n: 1000
    Omega: 0.3333333333333333
    eta: 1.0
    n_transient: 500
    n_record: 100
  fig11: {kind: time_history, a: 10.0, Omega: 0.09, eta: 0.3333333333333333, t_end: 1000.0, dt: 0.02, last: 60.0}
  fig12: {kind: phase_portrait, a: 10.0, Omega: 0.09, eta: 0.3333333333333333, t_end: 1000.0, dt: 0.02, last: 60.0}
  fig13: {kind: time_history, a: 10.0, Omega: 0.6, eta: 0.3333333333333333, t_end: 1000.0, dt: 0.02, last: 60.0}
  fig14: {kind: phase_portrait, a: 10.0, Omega: 0.6, eta: 0.3333333333333333, t_end: 1000.0, dt: 0.02, last: 60.0}
  fig15: {kind: time_history, a: 10.0, Omega: 0.99, eta: 0.3333333333333333, t_end: 1000.0, dt: 0.02, last: 60.0}
  fig16: {kind: phase_portrait, a: 10.0, Omega: 0.99, eta: 0.3333333333333333, t_end: 1000.0, dt: 0.02, last: 60.0}
  map_comparison:
    kind: map_comparison
    a: [0.1, 100.0]
    Omega: [0.05, 10.0]
    n_a: 160
    n_Omega: 160
    eta: [0.3333333333333333, 0.6666666666666666, 1.0]
    # adaptive settling: at least n_transient + n_record periods, then blocks (and
    # Newton on the stroboscopic map) up to max_periods / max_events per point
    n_transient: 100
    n_record: 100
    max_periods: 10000
    max_events: 5000000
    # the locus study: finer eta values, Omega <= 1, lower boundary of simulated sliding
    locus_eta: [0.2, 0.3333333333333333, 0.45, 0.5555555555555556, 0.6666666666666666, 0.7777777777777778, 0.8888888888888888, 1.0]
    locus_n_a: 120
    locus_n_Omega: 60
    locus_Omega: [0.1, 1.0]
  # every claim of Sec. 3-5 with its computed evidence and verdict (docs/claims.md);
  # "full" takes ~2.5 min on 2 cores
  claims:
    kind: claims_ledger
    level: full
