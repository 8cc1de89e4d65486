"""The engine that runs a piecewise-linear system given as data (``docs/engine.md``).

``flow`` is the exact flow of one linear phase and the root isolation of its event
rows; ``elements/`` the elements (a friction contact, a hysteretic spring, a
dashpot) and the forcing, each owning its phases, rows, events and transitions;
``loop`` the one event loop that runs them.
"""
