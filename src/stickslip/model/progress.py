"""Progress bars of long calls (tqdm), shown on a terminal or when asked, silent otherwise.

Every long API call (:func:`stickslip.classify_batch`, ``isolator_spectrum``,
``continue_boundary``) and the workflow's in-process runs take ``progress``:
``None`` (default) shows a bar only when standard error is a terminal, ``True``
always, ``False`` never.  Tests, pipes and batch jobs stay silent by default, and
tqdm is imported only when a bar is shown.
"""

from __future__ import annotations

import sys

__all__ = ["progress_bar", "wants_progress"]


class _Silent:
    """The bar of a silent call: every method does nothing."""

    n = 0

    def update(self, n=1):
        self.n += n

    def set_postfix_str(self, s="", refresh=True):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def wants_progress(progress):
    """Whether a call given ``progress`` (None, True or False) shows a bar.

    Raises
    ------
    ParameterError
        ``progress`` is not None, True or False.
    """
    if progress is None:
        stream = sys.stderr
        return bool(stream is not None and hasattr(stream, "isatty") and stream.isatty())
    if progress is True or progress is False:
        return progress
    from .params import ParameterError

    raise ParameterError(f"progress must be None (on a terminal), True or False, got "
                         f"{progress!r}")


def progress_bar(total, desc, progress=None, unit="it"):
    """A tqdm bar over ``total`` steps on stderr, or a silent stand-in (see the module docs).

    Use it as a context manager and call ``update(n)``; the silent one costs nothing.

    Raises
    ------
    ParameterError
        ``progress`` is not None, True or False.
    """
    if not wants_progress(progress):
        return _Silent()
    from tqdm import tqdm

    return tqdm(total=int(total), desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True,
                leave=True)
