"""Synthetic games (seeded numpy) and helpers to write them as logs: the recorder tests need no simulator."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import recorder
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

SIDES = ("west", "east")


@dataclass
class Game:
    states: StateArrays
    actions: ActionArrays
    metrics: dict[str, MetricArrays]
    rewards: dict[str, RewardArrays]
    events: list[Event]
    config: dict[str, Any]
    decisions: DecisionArrays

    @property
    def n(self) -> int:
        return len(self.states)


def synth_game(n_ticks: int = 1000, seed: int = 0) -> Game:
    rng = np.random.default_rng(seed)
    tick = np.arange(n_ticks, dtype=np.int64)
    goals = np.zeros((n_ticks, 2), dtype=np.int64)
    goal_ticks = sorted(rng.choice(np.arange(1, n_ticks), size=min(3, n_ticks - 1), replace=False).tolist())
    events = [Event(0, "kickoff", {"reason": "start"})]
    for i, k in enumerate(goal_ticks):
        side = SIDES[i % 2]
        goals[k, i % 2] = 1
        events.append(Event(k, "goal", {"side": side, "shooter": int(rng.integers(0, 5))}))
        events.append(Event(k, "kickoff", {"reason": "goal"}))
    if n_ticks > 10:
        events.append(Event(n_ticks // 2, "stuck_reset", {"seconds": 5.5}))
    score = np.cumsum(goals, axis=0)
    events.append(Event(n_ticks - 1, "game_end", {"west": int(score[-1, 0]), "east": int(score[-1, 1])}))
    events.sort(key=lambda e: e.tick)
    zeros = rng.random((n_ticks, 10)) < 0.2  # exact zeros exercise encoders that omit default values
    states = StateArrays(
        tick=tick,
        ball_xy=rng.uniform(-1.3, 1.3, (n_ticks, 2)),
        ball_vxy=rng.normal(0, 0.3, (n_ticks, 2)),
        robot_xy=rng.uniform(-1.3, 1.3, (n_ticks, 10, 2)),
        robot_heading_rad=np.where(zeros, 0.0, rng.uniform(-np.pi, np.pi, (n_ticks, 10))),
        robot_vxy=rng.normal(0, 0.2, (n_ticks, 10, 2)),
        score=score,
    )
    learner = np.zeros(10, dtype=bool)
    learner[:5] = True
    actions = ActionArrays(
        tick=tick,
        heading_rad=rng.uniform(-np.pi, np.pi, (n_ticks, 10)),
        speed=np.where(zeros, 0.0, rng.random((n_ticks, 10))),
        kick=rng.random((n_ticks, 10)) < 0.1,
        action=np.where(learner, rng.integers(0, 6, (n_ticks, 10)), -1).astype(np.int32),
        state=np.where(learner, rng.integers(0, 2**40, (n_ticks, 10)), -1),
    )
    metrics = {
        side: MetricArrays(
            tick=tick,
            values=np.where(rng.random((n_ticks, 12)) < 0.1, 0.0, rng.uniform(-1, 1, (n_ticks, 12))),
            possession=rng.integers(0, 6, n_ticks).astype(np.int8),
        )
        for side in SIDES
    }
    rewards = {}
    for j, side in enumerate(SIDES):
        immediate = rng.normal(0, 1, n_ticks)
        delayed = (goals[:, j] - goals[:, 1 - j]).astype(np.float64)
        rewards[side] = RewardArrays(tick=tick, immediate=immediate, delayed=delayed, total=immediate + delayed)
    config = {
        "teams": {"west": "brian", "east": "basic"},
        "seed": seed,
        "seconds": n_ticks * 0.05,
        "weights": {"ballPossession": 1.0},
        "versions": {"numpy": np.__version__},
    }
    rounds = np.arange(0, n_ticks, 10)
    k = len(rounds) * 4
    decisions = DecisionArrays(
        tick=np.repeat(rounds, 4),
        robot=np.tile(np.arange(1, 5), len(rounds)),
        state=rng.integers(0, 1296, k),
        action=rng.integers(0, 5, k).astype(np.int32),
        reward=np.where(rng.random(k) < 0.1, 0.0, rng.normal(0, 5, k)),
        epsilon=np.full(k, 0.1),
        x=rng.uniform(-1.3, 1.3, k),
        y=rng.uniform(-0.7, 0.7, k),
    )
    return Game(states, actions, metrics, rewards, events, config, decisions)


def write_game(
    path: Path, game: Game, *, batch: int = 100, close: bool = True, attachments: bool = True, **kwargs: Any
) -> recorder.LogWriter:
    """Write a game the way the recording sink does: per batch of ticks, every channel, then events."""
    w = recorder.LogWriter(path, config=game.config, **kwargs)
    for k in range(0, game.n, batch):
        sl = slice(k, min(k + batch, game.n))
        w.write_states(game.states.select(sl))
        w.write_actions(game.actions.select(sl))
        for side in SIDES:
            w.write_metrics(side, game.metrics[side].select(sl))
            w.write_rewards(side, game.rewards[side].select(sl))
        for e in game.events:
            if sl.start <= e.tick < sl.stop:
                w.write_event(e)
        w.write_decisions(game.decisions.select((game.decisions.tick >= sl.start) & (game.decisions.tick < sl.stop)))
    if attachments:
        w.attach("qtable.bin", bytes(range(256)) * 4, "application/octet-stream")
        w.attach("config.json", b'{"seed": 0}', "application/json")
    if close:
        w.close()
    return w


#: The kinds of channel a game log has (a GA run log has the others).
GAME_KINDS = ("state", "actions", "metrics", "reward", "events", "decisions")


def synth_run(generations: int = 3, population: int = 4, seed: int = 0) -> tuple[IndividualArrays, GenerationArrays]:
    """A GA run log's channels: seeded random individuals and per-generation summaries."""
    rng = np.random.default_rng(seed)
    n = generations * population
    fitness = np.where(rng.random(n) < 0.1, 0.0, rng.normal(0, 3, n))
    individuals = IndividualArrays(
        tick=np.repeat(np.arange(generations), population),
        index=np.tile(np.arange(population), generations),
        weights=rng.uniform(-2, 2, (n, 12)),
        fitness=fitness,
        train_seed=rng.integers(0, 2**31, n),
    )
    f = fitness.reshape(generations, population)
    best = np.maximum.accumulate(f.max(axis=1))
    generations_ = GenerationArrays(
        tick=np.arange(generations),
        best=f.max(axis=1),
        mean=f.mean(axis=1),
        std=f.std(axis=1),
        best_so_far=best,
        best_weights=rng.uniform(-2, 2, (generations, 12)),
        best_generation=np.arange(generations),
        best_index=f.argmax(axis=1),
    )
    return individuals, generations_
