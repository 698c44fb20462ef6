"""The SoccerBots simulator: rules and constants, the world (pymunk bodies and the tick), observations, and one
game as data (``game``: its config, each tick's record, its result, the sink protocol).

Knows nothing of teams' internals, metrics or logging. The names below are imported from their modules when
first asked for, so that reading ``soccerlog.sim.config`` (the field's sizes) does not load pymunk.
"""

from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from soccerlog.sim.config import SimConfig
    from soccerlog.sim.types import Command, Observation, Side
    from soccerlog.sim.world import TickEvent, World

_HOMES = {
    "SimConfig": "config",
    "Command": "types",
    "Observation": "types",
    "Side": "types",
    "TickEvent": "world",
    "World": "world",
}

__all__ = ["Command", "Observation", "Side", "SimConfig", "TickEvent", "World"]


def __getattr__(name: str) -> object:
    if name in _HOMES:
        return getattr(import_module(f"soccerlog.sim.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'soccerlog.sim' has no attribute {name!r}")
