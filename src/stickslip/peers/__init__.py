"""Layer 5, the peers: reference integrators (:mod:`.baselines`), the third-party simulators
a user would otherwise pick (:mod:`.simulators`) and the speed/accuracy trade study.

``stickslip.peers`` was one module before the layers became folders; its public names
(``diffrax_sweep``, ``PEERS``, ...) are still reachable here, forwarded lazily.
"""


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    import importlib

    simulators = importlib.import_module("stickslip.peers.simulators")

    try:
        return getattr(simulators, name)
    except AttributeError:
        raise AttributeError(f"module 'stickslip.peers' has no attribute {name!r}") from None
