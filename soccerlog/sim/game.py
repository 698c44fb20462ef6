"""One game as data: what defines it (``GameConfig``), each tick as the game loop hands it on (``TickRecord``),
its result (``GameResult``), and what receives a game as it is played (``Sink``).

The contract between the game loop (``soccerlog.play.game``) and whatever watches a game (the recording sink in
``soccerlog.logs``, a learning team): it lives here, below both, so that neither imports the other.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

from soccerlog.sim.config import SimConfig
from soccerlog.sim.types import Command
from soccerlog.sim.world import TickEvent, World


@dataclass(frozen=True)
class GameConfig:
    """What defines a game: the same config gives the same game, tick for tick.

    >>> GameConfig("brian", "null", seconds=1.0).ticks
    20
    """

    west: str
    east: str
    seconds: float = 600.0
    seed: int = 0
    sim: SimConfig = field(default_factory=SimConfig)

    @property
    def ticks(self) -> int:
        return self.sim.ticks_for(self.seconds)


class TickRecord(NamedTuple):
    """Everything of one tick: the commands decided in it and the state after it (see World.snapshot)."""

    tick: int
    commands: tuple[Command, ...]  # robot index order: west 0..4, east 0..4
    state: tuple[float, ...]
    score: tuple[int, int]
    events: list[TickEvent]


@dataclass(frozen=True)
class GameResult:
    config: GameConfig
    ticks: int
    score_west: int
    score_east: int
    events: tuple[TickEvent, ...]

    def to_dict(self) -> dict[str, object]:
        c = self.config
        return {
            "west": c.west,
            "east": c.east,
            "seed": c.seed,
            "ticks": self.ticks,
            "score": {"west": self.score_west, "east": self.score_east},
        }


class Sink(Protocol):
    """Receives a game as it is played; `end` is called also when the game stops early."""

    def start(self, config: GameConfig, world: World) -> None: ...

    def tick(self, record: TickRecord) -> None: ...

    def end(self, result: GameResult) -> None: ...
