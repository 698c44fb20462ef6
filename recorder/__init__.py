"""The MCAP log layer of soccerlog. Knows nothing of the simulator.

- :class:`LogWriter` writes a game (array batches, events, config, attachments) as a soccerlog MCAP log.
- :func:`open` reads one back: config, events, per-tick arrays and the per-tick table, recovering
  unfinished or damaged files.
- ``recorder.schema`` defines the format: channels, message types, metric and possession names.
"""

from typing import TYPE_CHECKING

from recorder import schema
from recorder.arrays import (
    ActionArrays,
    DecisionArrays,
    Event,
    GenerationArrays,
    IndividualArrays,
    MetricArrays,
    RewardArrays,
    StateArrays,
)
from recorder.errors import LogError, MissingChannelWarning, RecoveryWarning
from recorder.reader import ChannelHealth, ChannelInfo, Log, open, open_quietly

if TYPE_CHECKING:
    from recorder.writer import LogWriter

__all__ = [
    "ActionArrays",
    "ChannelHealth",
    "ChannelInfo",
    "DecisionArrays",
    "Event",
    "GenerationArrays",
    "IndividualArrays",
    "Log",
    "LogError",
    "LogWriter",
    "MetricArrays",
    "MissingChannelWarning",
    "RecoveryWarning",
    "RewardArrays",
    "StateArrays",
    "open",
    "open_quietly",
    "schema",
]


def __getattr__(name: str) -> object:
    """``LogWriter`` is imported when first asked for: a command that only reads logs does not load the writer."""
    if name == "LogWriter":
        from recorder.writer import LogWriter

        return LogWriter
    raise AttributeError(f"module 'recorder' has no attribute {name!r}")
