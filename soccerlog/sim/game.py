"""One game as data: what defines it (``GameConfig``), each tick as the game loop hands it on (``TickRecord``),
its result (``GameResult``), and what receives a game as it is played (``Sink``; a sink that records the game
takes its ticks as ``TickRows``, filled by the game loop).

The contract between the game loop (``soccerlog.play.game``) and whatever watches a game (the recording sink in
``soccerlog.logs``, a learning team): it lives here, below both, so that neither imports the other.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

from librt.strings import BytesWriter, write_f64_le, write_i64_le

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


class TickRows:
    """Ticks as packed numbers: what a recording keeps of each tick until it writes a batch.

    Per tick, as little-endian 8-byte numbers (`numpy.frombuffer` reads them): its number in `ticks` (int64);
    `World.snapshot`'s numbers in `state` (float64); each command's five fields (heading, speed, kick,
    action, state) in `commands` (float64), robot index order; the score (west, east) in `scores` (int64);
    and the tick's events in `events`. A sink with a `rows` attribute of this type gets each tick here from
    the game loop, with no `TickRecord` made for it (`add`: compiled, nothing boxed), and its `batch_full`
    is called once `batch_ticks` ticks are in; `take` hands the rows over and starts empty ones.

    >>> import numpy as np
    >>> from soccerlog.sim.types import Command
    >>> rows = TickRows(batch_ticks=2)
    >>> rows.add_record(TickRecord(7, (Command(0.5, 1.0),) * 10, (0.25,) * 54, (1, 0), []))
    False
    >>> batch = rows.take()
    >>> len(batch), np.frombuffer(batch.commands.getvalue(), "<f8")[:5].tolist(), len(rows)
    (1, [0.5, 1.0, 0.0, -1.0, -1.0], 0)
    """

    def __init__(self, *, batch_ticks: int) -> None:
        self.batch_ticks = batch_ticks
        self.n_ticks = 0
        self.ticks = BytesWriter()
        self.state = BytesWriter()
        self.commands = BytesWriter()
        self.scores = BytesWriter()
        self.events: list[TickEvent] = []

    def __len__(self) -> int:
        return self.n_ticks

    def add(self, tick: int, *, world: World, commands: Sequence[Command], events: list[TickEvent]) -> bool:
        """Append a tick as the game loop has it (the world after the tick); whether the batch is full."""
        world.write_snapshot(self.state)
        return self._add_rest(tick, commands=commands, score=(world.score_west, world.score_east), events=events)

    def add_record(self, record: TickRecord) -> bool:
        """Append a tick from its record; whether the batch is full."""
        for x in record.state:
            write_f64_le(self.state, x)
        return self._add_rest(record.tick, commands=record.commands, score=record.score, events=record.events)

    def _add_rest(
        self, tick: int, *, commands: Sequence[Command], score: tuple[int, int], events: list[TickEvent]
    ) -> bool:
        write_i64_le(self.ticks, tick)
        out = self.commands
        for c in commands:
            write_f64_le(out, c.heading_rad)
            write_f64_le(out, c.speed)
            write_f64_le(out, 1.0 if c.kick else 0.0)
            write_f64_le(out, float(c.action))
            write_f64_le(out, float(c.state))
        write_i64_le(self.scores, score[0])
        write_i64_le(self.scores, score[1])
        if events:
            self.events.extend(events)
        self.n_ticks += 1
        return self.n_ticks >= self.batch_ticks

    def take(self) -> TickRows:
        """The rows so far, handed over; these start empty."""
        out = TickRows(batch_ticks=self.batch_ticks)
        out.n_ticks, self.n_ticks = self.n_ticks, 0
        out.ticks, self.ticks = self.ticks, out.ticks
        out.state, self.state = self.state, out.state
        out.commands, self.commands = self.commands, out.commands
        out.scores, self.scores = self.scores, out.scores
        out.events, self.events = self.events, out.events
        return out


class Sink(Protocol):
    """Receives a game as it is played; `end` is called also when the game stops early."""

    def start(self, config: GameConfig, world: World) -> None: ...

    def tick(self, record: TickRecord) -> None: ...

    def end(self, result: GameResult) -> None: ...


class RowSink(Sink, Protocol):
    """A sink that takes its ticks as `rows`, filled by the game loop; `batch_full` is called when they hold
    `rows.batch_ticks` ticks (its `tick` takes a record, for callers that replay ticks by hand)."""

    rows: TickRows

    def batch_full(self) -> None: ...
