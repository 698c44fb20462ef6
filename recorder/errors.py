"""What reading a soccerlog log raises and warns: :class:`LogError` for a path that is no readable log,
:class:`RecoveryWarning` for damage read around, :class:`MissingChannelWarning` for a channel asked for that
the log does not have."""

from __future__ import annotations

__all__ = ["LogError", "MissingChannelWarning", "RecoveryWarning"]


class LogError(Exception):
    """The path is not a readable soccerlog log (missing, not MCAP, not soccerlog, too new)."""


class RecoveryWarning(UserWarning):
    """The log is damaged or unfinished; what could be read is returned, the rest is described."""


class MissingChannelWarning(UserWarning):
    """A channel asked for (e.g. metrics or rewards for the per-tick table) is not in the log."""
