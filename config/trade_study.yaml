# The full speed-against-accuracy study (issue 7): `make trade-study`.
# Runs outside `make paper` because its slowest baselines (Radau on smoothed friction,
# solve_ivp at rtol 1e-12) take a few minutes on two cores.
results: results
threads: 1
scenes:
  trade_study: {kind: trade_study, repeats: 3, quick: false}
