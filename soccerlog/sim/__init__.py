"""The SoccerBots simulator: rules and constants, the world (pymunk bodies and the tick), observations, and one
game as data (``game``: its config, each tick's record, its result, the sink protocol).

Knows nothing of teams' internals, metrics or logging.
"""

from soccerlog.sim.config import SimConfig
from soccerlog.sim.types import Command, Observation, Side
from soccerlog.sim.world import TickEvent, World

__all__ = ["Command", "Observation", "Side", "SimConfig", "TickEvent", "World"]
