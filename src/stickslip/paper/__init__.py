"""Layer 5, the paper: its analytic maps (:mod:`.maps`), the comparison with the classified
map, the scene builders, the claims ledger, the studies beyond it and the figures.
"""
