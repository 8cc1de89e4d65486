"""The workflow's error for a bad config (below the registry and the kind families)."""

from __future__ import annotations

from stickslip.model.params import ParameterError

__all__ = ["ConfigError"]


class ConfigError(ParameterError):
    """A config value is outside what the model or the pipeline allows (names the key).

    A :class:`~stickslip.model.params.ParameterError` (so a ``ValueError``): the command
    line reports it in one line.
    """
