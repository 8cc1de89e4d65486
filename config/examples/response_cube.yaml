# A coarse 3-D response cube over (a, Omega, eta): `make study CONFIG=config/examples/response_cube.yaml`
# Result: results/examples/response_cube/data/sweeps/response_cube.nc with dims (eta, a, Omega),
# and figures/response_cube.png (one map per eta).  ~2 000 points, about a minute on two cores.
results: results/examples/response_cube
chunk_size: 500
threads: 2

scenes:
  response_cube:
    kind: sweep
    grid:
      a: {log: [0.1, 100.0], n: 24}
      Omega: {log: [0.05, 10.0], n: 28}
      eta: [0.3333333333333333, 0.6666666666666666, 1.0]
    outputs: [response, period, lyapunov, analytic]
    n_transient: 300
    n_record: 64
