"""The tick loop of one game. Each tick (commands, state, events) is handed to sinks; recording is one
sink among others, so a game without sinks pays nothing for them.

The game's data (``GameConfig``, ``TickRecord``, ``GameResult``, ``Sink``) are defined in ``soccerlog.sim.game``,
below the sinks that record a game (``soccerlog.logs``), and imported from here as before.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Final, cast

import numpy as np

from soccerlog.infra.errors import UserError

# `X as X`: the game's data are re-exported from here (strict mypy's no implicit re-export)
from soccerlog.sim.game import GameConfig as GameConfig
from soccerlog.sim.game import GameResult as GameResult
from soccerlog.sim.game import RowSink as RowSink
from soccerlog.sim.game import Sink as Sink
from soccerlog.sim.game import TickRecord as TickRecord
from soccerlog.sim.game import TickRows as TickRows
from soccerlog.sim.world import TickEvent, World
from soccerlog.teams import Team, make_team

#: Seeds are stored as int64 (game tables, parquet); numpy's SeedSequence takes any non-negative int.
MAX_SEED: Final = 2**63 - 1
_new_tuple: Final = tuple.__new__
#: The longest game played: one simulated day (1,728,000 ticks) keeps tick counts and returns well in range.
MAX_GAME_SECONDS: Final = 86_400.0


def check_game_values(
    seconds: float, seed: int, tick_s: float = 0.05, *, names: tuple[str, str] = ("seconds", "seed")
) -> None:
    """A UserError (naming the option, e.g. --seconds) for a length or seed the game cannot take.

    >>> check_game_values(0.01, 0)
    Traceback (most recent call last):
    ...
    soccerlog.infra.errors.UserError: seconds 0.01 is shorter than one tick (0.05 s)
    """
    s_name, seed_name = names
    if not math.isfinite(seconds) or seconds <= 0:
        raise UserError(f"{s_name} must be a positive number, got {seconds}")
    if seconds > MAX_GAME_SECONDS:
        raise UserError(f"{s_name} must be at most {MAX_GAME_SECONDS:g} (one simulated day), got {seconds!r}")
    if round(seconds / tick_s) < 1:
        raise UserError(f"{s_name} {seconds:g} is shorter than one tick ({tick_s:g} s)")
    if not 0 <= seed <= MAX_SEED:
        raise UserError(f"{seed_name} must be in 0..{MAX_SEED} (2**63 - 1), got {seed}")


def game_rngs(seed: int) -> tuple[np.random.Generator, np.random.Generator, np.random.Generator]:
    """The world's, west's and east's generators, all drawn from the game seed."""
    world, west, east = np.random.SeedSequence(seed).spawn(3)
    return np.random.default_rng(world), np.random.default_rng(west), np.random.default_rng(east)


def play_game(
    config: GameConfig,
    *,
    sinks: Sequence[Sink] = (),
    teams: tuple[Team, Team] | None = None,
    on_tick: Callable[[int], object] | None = None,
    stop: Callable[[], bool] | None = None,
) -> GameResult:
    """Play one headless game. `teams` overrides the registry lookup (for learners); a team that is also a
    `Sink` (it has `tick`, as a learning team) gets every tick before the other sinks; `on_tick(n)` is
    called every 100 ticks with the ticks done (for progress bars); when `stop()` turns true the game ends
    after the current tick (a clean interruption: `result.ticks` says how far it got).

    >>> play_game(GameConfig("null", "null", seconds=1.0)).to_dict()["score"]
    {'west': 0, 'east': 0}
    """
    game = Game(config, sinks, teams)
    try:
        while game.ticks_done < game.n_ticks:
            game.step()
            done = game.ticks_done
            if on_tick is not None and done % 100 == 0:
                on_tick(done)
            if stop is not None and stop():
                break
    finally:
        result = game.end()
    return result


# ------------------------------------------------------------------------------------- the steppable game
class Game:
    """One game played tick by tick: the loop of `play_game`, for callers that drive a game themselves
    (the environment, ``soccerlog.env``, steps it a decision at a time). Building it resets the teams and
    starts the sinks; `step` plays one tick (the same order and generators as `play_game`); `end` ends the
    game for the sinks (also early: an interrupted game) and gives the result.

    >>> game = Game(GameConfig("brian", "null", seconds=1.0))
    >>> while not game.over:
    ...     _ = game.step()
    >>> game.end().ticks
    20
    """

    def __init__(self, config: GameConfig, sinks: Sequence[Sink] = (), teams: tuple[Team, Team] | None = None) -> None:
        world_rng, west_rng, east_rng = game_rngs(config.seed)
        west, east = teams if teams is not None else (make_team(config.west), make_team(config.east))
        west.reset("west", west_rng)
        east.reset("east", east_rng)
        self.config = config
        self.west, self.east = west, east
        # a team with a tick method (the learning team) is a sink too: it logs and learns as the game is played
        self.sinks: list[Sink] = [cast(Sink, t) for t in (west, east) if hasattr(t, "tick")] + list(sinks)
        self.world = World(config.sim, world_rng)
        for sink in self.sinks:
            sink.start(config, self.world)
        # a sink with `rows` (the recorder) gets its ticks there, without a TickRecord, after the others' `tick`
        self._record_sinks: list[Sink] = []
        self._row_sinks: list[tuple[TickRows, Sink]] = []
        for sink in self.sinks:
            rows = getattr(sink, "rows", None)
            if isinstance(rows, TickRows):
                self._row_sinks.append((rows, sink))
            else:
                self._record_sinks.append(sink)
        self.events: list[TickEvent] = []
        self.n_ticks = config.ticks
        self.ticks_done = 0  # counted once every sink has the tick: an interrupted game reports what was kept
        self.result: GameResult | None = None

    @property
    def over(self) -> bool:
        """Whether the game has no tick left to play (all played, or ended early)."""
        return self.result is not None or self.ticks_done >= self.n_ticks

    def step(self) -> list[TickEvent]:
        """Play the next tick; return its events."""
        if self.over:
            raise RuntimeError(f"the game is over after {self.ticks_done} ticks")
        world = self.world
        tick = self.ticks_done
        commands = tuple(self.west.act(world.observations("west")) + self.east.act(world.observations("east")))
        tick_events = world.step(commands)
        self.events += tick_events
        if self._record_sinks:
            score = (world.score_west, world.score_east)
            # TickRecord's fields in order, without the named tuple's Python-level constructor (as sim.types.command)
            record = _new_tuple(TickRecord, (tick, commands, world.snapshot(), score, tick_events))
            for sink in self._record_sinks:
                sink.tick(record)
        for rows, sink in self._row_sinks:
            if rows.add(tick, world=world, commands=commands, events=tick_events):
                cast(RowSink, sink).batch_full()
        self.ticks_done = tick + 1
        return tick_events

    def end(self) -> GameResult:
        """End the game (the sinks' `end`, once) and return its result; later calls return the same result."""
        if self.result is None:
            w = self.world
            self.result = GameResult(self.config, self.ticks_done, w.score_west, w.score_east, tuple(self.events))
            for sink in self.sinks:
                sink.end(self.result)
        return self.result
