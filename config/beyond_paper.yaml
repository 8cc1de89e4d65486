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
