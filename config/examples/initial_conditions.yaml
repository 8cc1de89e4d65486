# Which start (x0, v0) leads where, at one point of the chaotic window of Fig. 7
# (a = 10, Omega = 0.118, eta = 1/3): `make study CONFIG=config/examples/initial_conditions.yaml`
# Result: results/examples/initial_conditions/data/sweeps/initial_conditions.nc with dims
# (x0, v0) and the stroboscopic samples of every start (relabel them with
# stickslip.classify_dataset).
results: results/examples/initial_conditions
chunk_size: 250
threads: 2

scenes:
  initial_conditions:
    kind: sweep
    grid:
      a: 10.0
      Omega: 0.118
      eta: 0.3333333333333333
      x0: {lin: [-3.0, 3.0], n: 21}
      v0: {lin: [-3.0, 3.0], n: 21}
    outputs: [response, period, lyapunov, poincare]
    n_transient: 300
    n_record: 64
