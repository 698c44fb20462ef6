"""Recording a game: a game sink that buffers ticks, scores each batch and writes it through the log layer.

Every batch of ticks (10 s of simulated time by default) is turned into arrays, scored with
`scoring.score_ticks` (the same function `rescore` calls on logged states), written and flushed to the
file as chunks, so a crash loses at most the batch being collected (10 s of game).
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass, field
from itertools import chain
from pathlib import Path
from typing import Any

import numpy as np

import recorder
from recorder.arrays import ActionArrays, Event, MetricArrays, RewardArrays, StateArrays
from soccerlog import __version__
from soccerlog.game import GameConfig, GameResult, TickRecord
from soccerlog.metrics import DEFAULT_PARAMS, MetricParams
from soccerlog.reward import SIDES, Weights
from soccerlog.scoring import goal_codes, score_ticks
from soccerlog.sim.world import World

PACKAGES = ("soccerlog", "numpy", "pymunk", "mcap", "protobuf", "rerun-sdk", "polars")


def package_versions() -> dict[str, str]:
    """Versions of the packages that shape a log, for its metadata."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "unknown"
    return out


def game_log_config(
    config: GameConfig, weights: Weights, weights_source: str, params: MetricParams, extra: dict[str, Any]
) -> dict[str, Any]:
    """The config stored in a game log's metadata (JSON-ready)."""
    return {
        "soccerlog_version": __version__,
        "game": {
            "west": config.west,
            "east": config.east,
            "seed": config.seed,
            "seconds": config.seconds,
            "ticks": config.ticks,
            "tick_s": config.sim.tick_s,
        },
        "sim": config.sim.to_dict(),
        "metric_params": params.to_dict(),
        "weights": weights.to_dict(),
        "weights_source": weights_source,
        "packages": package_versions(),
        **extra,
    }


@dataclass
class RecordingSink:
    """A `game.Sink` that writes the game to an MCAP log at `path`.

    >>> from soccerlog.game import play_game
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "g.mcap")
    >>> _ = play_game(GameConfig("brian", "null", seconds=2.0), sinks=[RecordingSink(path)])
    >>> recorder.open(path).n_ticks
    40
    """

    path: str | Path
    weights: Weights = field(default_factory=Weights.equal)
    weights_source: str = "equal"
    params: MetricParams = DEFAULT_PARAMS
    batch_ticks: int = 200
    extra_config: dict[str, Any] = field(default_factory=dict)
    _writer: Any = None
    _rows: list[tuple[float, ...]] = field(default_factory=list)
    _commands: list[tuple[Any, ...]] = field(default_factory=list)
    _ticks: list[int] = field(default_factory=list)
    _scores: list[tuple[int, int]] = field(default_factory=list)
    _goals: list[tuple[int, str]] = field(default_factory=list)
    _prev_has: tuple[bool, bool] = (False, False)

    def start(self, config: GameConfig, world: World) -> None:
        self._config = config
        log_config = game_log_config(config, self.weights, self.weights_source, self.params, self.extra_config)
        self._writer = recorder.LogWriter(
            self.path, config=log_config, tick_ns=round(config.sim.tick_s * 1e9)
        ).__enter__()

    def tick(self, record: TickRecord) -> None:
        self._ticks.append(record.tick)
        self._rows.append(record.state)
        self._commands.append(record.commands)
        self._scores.append(record.score)
        for e in record.events:
            self._writer.write_event(Event(e.tick, e.kind, dict(e.detail)))
            if e.kind == "goal":
                self._goals.append((e.tick, str(e.detail["side"])))
        if len(self._ticks) >= self.batch_ticks:
            self._flush()

    def end(self, result: GameResult) -> None:
        if self._writer is None:
            return
        try:
            self._flush()
            complete = result.ticks == self._config.ticks
            self._writer.write_event(
                Event(
                    max(result.ticks - 1, 0),
                    "game_end",
                    {
                        "reason": "complete" if complete else "interrupted",
                        "ticks": result.ticks,
                        "west": result.score_west,
                        "east": result.score_east,
                    },
                )
            )
        finally:
            self._writer.close()
            self._writer = None

    def _flush(self) -> None:
        if not self._ticks:
            return
        # Take the buffers first: a flush cut short (an exception, Ctrl-C) loses its own batch only.
        rows, commands, scores, tick_list = self._rows, self._commands, self._scores, self._ticks
        self._ticks, self._rows, self._commands, self._scores = [], [], [], []
        ticks = np.array(tick_list, dtype=np.int64)
        n = len(tick_list)
        state = np.fromiter(chain.from_iterable(rows), dtype=np.float64, count=n * len(rows[0])).reshape(n, -1)
        robots = state[:, 4:].reshape(n, 10, 5)
        self._writer.write_states(
            StateArrays(
                tick=ticks,
                ball_xy=state[:, 0:2],
                ball_vxy=state[:, 2:4],
                robot_xy=robots[:, :, 0:2],
                robot_heading_rad=robots[:, :, 2],
                robot_vxy=robots[:, :, 3:5],
                score=np.array(scores, dtype=np.int64),
            )
        )
        # (N, 10, 5): heading, speed, kick, action, state (fromiter: 5x faster than np.array on nested tuples)
        flat = chain.from_iterable(chain.from_iterable(commands))
        cmds = np.fromiter(flat, dtype=np.float64, count=n * 10 * 5).reshape(n, 10, 5)
        self._writer.write_actions(
            ActionArrays(
                tick=ticks,
                heading_rad=cmds[:, :, 0],
                speed=cmds[:, :, 1],
                kick=cmds[:, :, 2] != 0.0,
                action=cmds[:, :, 3].astype(np.int32),
                state=cmds[:, :, 4].astype(np.int64),
            )
        )
        scored = score_ticks(
            robots[:, :, 0:2], state[:, 0:2], goal_codes(ticks, self._goals), self.weights, self.params, self._prev_has
        )
        self._prev_has = scored.metrics.last_has
        for side in SIDES:
            self._writer.write_metrics(
                side,
                MetricArrays(
                    tick=ticks, values=scored.metrics.values(side), possession=scored.metrics.possession(side)
                ),
            )
            self._writer.write_rewards(
                side,
                RewardArrays(
                    tick=ticks, immediate=scored.immediate[side], delayed=scored.delayed[side], total=scored.total(side)
                ),
            )
        self._writer.flush()
