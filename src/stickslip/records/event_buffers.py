"""Event buffers for a run of the records kernel, grown until they hold the whole run."""

from __future__ import annotations

import numpy as np

#: the most event rows a buffer grows to by itself (the caller's budget aside)
MAX_AUTO_EVENTS = 10**8


def run_with_event_buffers(call, max_events, npts, budget_status):
    """``call(ev_t, ev_y, ev_k) -> (status, n_ev)`` on buffers large enough for its run.

    Without a budget (``max_events=None``) the buffers start at ``4 npts + 10000`` rows,
    and a run that ends on ``budget_status`` is made again on buffers 8 times longer (up
    to :data:`MAX_AUTO_EVENTS`): the buffer was the limit, not the user's budget.

    Returns
    -------
    tuple
        ``(status, n_ev, ev_t, ev_y, ev_k)`` of the last run.
    """
    cap = int(max_events) if max_events is not None else 4 * npts + 10000
    while True:
        ev_t, ev_y = np.zeros(cap), np.zeros(cap)
        ev_k = np.zeros(cap, dtype=np.int64)
        status, n_ev = call(ev_t, ev_y, ev_k)
        if status == budget_status and max_events is None and cap < MAX_AUTO_EVENTS:
            cap *= 8
            continue
        return status, n_ev, ev_t, ev_y, ev_k
