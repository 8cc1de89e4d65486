# Speed against accuracy on a recorded earthquake (issue 25): OpenSees, the peer earthquake
# engineers use (zeroLength + ElasticPP, Newmark average acceleration, Newton with
# fallbacks), over its initial stiffness k_i and steps per record sample, against the
# exact isolator response of the same problem on El Centro 1940 (T = 2.5 s, mu = 0.05).
# Needs the [records] and [peers] extras (openseespy; on Debian also libblas3 liblapack3):
#   .venv/bin/python -m pip install -e '.[records,peers]'
#   make study CONFIG=config/examples/isolator_trade_study.yaml
# Results under results/examples/isolator_trade_study/. ~20 s (most of it the finest OpenSees runs, 1e6-1e8 k at 64 steps per sample).
# The full table to k_i = 1e10 k and 2048 steps is benchmarks/bench_records.py --opensees.
results: results/examples/isolator_trade_study
scenes:
  isolator_trade_study:
    kind: isolator_trade_study
    record: el_centro
    period: 2.5
    mu: 0.05
    k_init_factors: [1.0e+4, 1.0e+6, 1.0e+8]
    steps_per_sample: [1, 4, 16, 64]
