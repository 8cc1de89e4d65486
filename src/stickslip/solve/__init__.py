"""Layer 3, solving: one trajectory (:mod:`.trajectory`), a batch sweep (:mod:`.sweep`)
and the stroboscopic map over the forcing's common period (:mod:`.strobe_map`).

The engine picks the kernel from the :class:`~stickslip.model.system.System`.
"""
