"""The benchmarks' one way of naming the machine and of timing repeated calls."""

import platform
import time


def cpu_name():
    """The CPU's model name (``/proc/cpuinfo``), else ``platform.processor()``."""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def interleaved_times(calls, repeats, clock=time.thread_time, warm_up=True):
    """``{name: [s, ...]}``: ``repeats`` rounds, each timing every one of ``calls`` once.

    ``calls`` maps names to functions of no argument; ``clock`` reads the time (s).  With
    ``warm_up`` each call runs once first, untimed (the JIT's compile or cache load).
    Interleaving spreads a shared machine's slow spells over every call alike.
    """
    if warm_up:
        for f in calls.values():
            f()
    times = {k: [] for k in calls}
    for _ in range(repeats):
        for k, f in calls.items():
            t = clock()
            f()
            times[k].append(clock() - t)
    return times


def repeat_times(fn, repeats, clock=time.perf_counter):
    """The times (s, read by ``clock``) of ``repeats`` calls of ``fn``, no warm-up."""
    return interleaved_times({None: fn}, repeats, clock, warm_up=False)[None]
