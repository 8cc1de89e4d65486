"""Elements of a piecewise-linear system: one file each (phases, rows, events, rules)."""
