# Fig. 8 near Omega = 1 (a = 10, eta = 1), finely: the "irregular" scatter the paper reports
# there is endless sticking (own marker, "sticks for ever") between two period-1 stick-slip
# bands, as the response strip and the exponent below the diagram show.
results: results/examples/fig08_near_resonance
chunk_size: 200
threads: 2

scenes:
  fig08_near_resonance:
    kind: sweep
    grid:
      a: 10.0
      Omega: {lin: [0.9, 1.1], n: 201}
      eta: 1.0
    outputs: [slide_end_x, response, lyapunov, period, stick_fraction]
    n_transient: 500
    n_record: 100
