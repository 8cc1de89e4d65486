"""The built-in scene kinds, one module per family; importing this package registers them
all in :data:`stickslip.workflow.scene_kind.KINDS`.

A new family is a new module here, listed below: the rules, the config schema, the
archive and ``verify`` then know it.
"""

from . import attractors, beyond, building, building_harmonic, claims, continuation, histories, hysteretic, paper_figures, peers, records, sweeps  # noqa: F401,E501
