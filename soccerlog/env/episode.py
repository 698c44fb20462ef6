"""One episode: a game driven a decision at a time, scored step by step, optionally recorded.

The game is ``soccerlog.play.game.Game``, the loop ``play_game`` runs: the same decision order and the same
generators (``game.game_rngs`` of the episode's seed), so an episode equals the game ``play_game`` plays
with a learning team taking the same actions. The controlled team is ``ExternalTeam``: each tick it plays
the agents' current actions through ``soccerlog.learn.control.LearnerControl`` (the per-tick control the
learning team uses). A step plays ``decision_ticks`` ticks, or fewer when a goal is scored in it: the
step ends with the goal's tick, so the next decision is taken at the kick-off placement, as the learning
team decides (``LearnerTeam``).

Rewards come from the step's ticks through ``scoring.score_few_ticks`` (bit for bit
``scoring.score_ticks``, what recording and rescoring use), the possession history carried from step to
step: a step's reward is the sum of the team's total reward (immediate + delayed) over its ticks.

The reward options of ``EnvSettings`` change that sum (``step_reward``): ``goal_weight`` scales the
delayed part, ``shaping="potential"`` makes the immediate part a potential (``reward.potential_shaping``,
the last potential carried from step to step) and discounts the step's ticks to its decision with the
per-tick discount, so the step rewards telescope; ``reward_scale`` multiplies the result.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from recorder.arrays import DecisionArrays
from soccerlog.learn.actions import ACTION_NAMES
from soccerlog.learn.control import LearnerControl
from soccerlog.learn.games import LEARNER_NAME
from soccerlog.learn.qlearning import LearnerSettings
from soccerlog.learn.state import state_of
from soccerlog.logs.recording import RecordingSink
from soccerlog.play.game import Game, GameConfig, GameResult
from soccerlog.scoring.metrics import DEFAULT_PARAMS
from soccerlog.scoring.reward import Goal
from soccerlog.scoring.ticks import score_few_ticks
from soccerlog.sim.types import Command, Observation, Side
from soccerlog.teams import make_team

from .settings import EnvSettings
from .spaces import features

EXTERNAL = "external"  # the learner mode of an environment's team in a log's config
_WEST, _EAST = int(Goal.WEST), int(Goal.EAST)
_EPISODE_NAME = re.compile(r"^episode-(\d+)-seed-\d+\.mcap(\.partial)?$")


class ExternalTeam:
    """The controlled team: each tick it plays the actions last set (``set_actions`` / ``set_motors``)."""

    name = LEARNER_NAME

    def __init__(self, players: tuple[int, ...]) -> None:
        self.control = LearnerControl(players)
        n = len(players)
        self.actions: list[int] = [0] * n
        self.motors: list[Command] | None = None
        self.states: list[int] = [-1] * n

    def reset(self, side: Side, rng: np.random.Generator) -> None:
        self.control.reset(rng)

    def act(self, observations: Sequence[Observation]) -> list[Command]:
        if self.motors is not None:
            return self.control.motor_commands(observations, self.motors, self.states)
        return self.control.commands(observations, self.actions, self.states)


@dataclass(frozen=True)
class StepResult:
    """What one step did: the team's reward over its ticks and what the infos report."""

    tick: int  # the decision's tick (the step's first)
    ticks: int  # ticks played
    reward: float  # the step's reward (``step_reward``): by default the sum of immediate + delayed over the ticks
    immediate: float  # the paper's two parts over the step's ticks, before the reward options
    delayed: float
    metrics: dict[str, float]  # the twelve metrics of the team's perspective, mean over the step's ticks
    scored: int  # goals for and against in this step
    conceded: int


def step_reward(
    settings: EnvSettings, *, immediate: np.ndarray, delayed: np.ndarray, prev_phi: float
) -> tuple[float, float]:
    """(the step's reward, the last potential) from the step's per-tick immediate and delayed rewards;
    `prev_phi` is the last potential of the step before (0 at the start of a game).

    By default the sum of immediate + delayed (the paper's reward). Otherwise each tick's reward is
    ``shaped + goal_weight * delayed``, shaped the immediate reward (``immediate``) or its potential-based
    shaping ``g phi(t) - phi(t - 1)`` (``potential``, g = ``tick_discount``); under ``potential`` the
    step's ticks are discounted to its decision, ``sum_j g**j r(k + j)`` (as the tabular learner's
    decision reward), so that the shaping telescopes over the step to ``g**n phi(k + n - 1) - phi(k - 1)``.
    The result is multiplied by ``reward_scale``.
    """
    last_phi = float(immediate[-1]) if immediate.shape[0] else prev_phi
    if settings.paper_reward:
        return float((immediate + delayed).sum()), last_phi
    shaped, goal = settings.variant.apply(immediate, delayed, prev_phi)  # what the log's reward channel holds
    per_tick = shaped + goal
    if settings.shaping == "potential":
        reward = float((per_tick * settings.tick_discount ** np.arange(len(per_tick))).sum())
    else:
        reward = float(per_tick.sum())
    return reward * settings.reward_scale, last_phi


def learner_entry(settings: EnvSettings) -> dict[str, Any]:
    """The ``learner`` entry of an episode log's config, shaped as ``learn.games.learner_config`` writes it.
    Its settings carry the env's reward options the tabular learner shares (goal weight, and the shaping
    with the env's discount), so ``learn --from`` relearns under the reward the episode was played with."""
    variant: dict[str, Any] = {}
    if settings.goal_weight != 1.0:
        variant["goal_weight"] = settings.goal_weight
    if settings.shaping != "immediate":
        variant["shaping"] = settings.shaping
        variant["discount"] = settings.discount
    return {
        settings.side: {
            "mode": EXTERNAL,
            "fixed_action": None,
            "policy_source": EXTERNAL,
            "policy_sha256": None,
            # what `soccerlog learn --from` replays the decisions with (the env's decision interval)
            "settings": LearnerSettings(decision_ticks=settings.decision_ticks, **variant).to_dict(),
            "credit": "team",
            "action_names": list(ACTION_NAMES) if settings.action_kind == "discrete" else [],
            "weights": settings.weights.to_dict(),
            "players": list(settings.players),
            "action_kind": settings.action_kind,
            "observation_kind": settings.observation_kind,
        }
    }


def next_episode_index(record_dir: Path) -> int:
    """The index after the highest ``episode-<n>-seed-<s>.mcap`` in `record_dir` (0 when none), counting
    the ``.mcap.partial`` an environment that was never closed leaves: an environment never overwrites an
    episode log, finished or not."""
    found = [int(m.group(1)) for p in record_dir.glob("episode-*") if (m := _EPISODE_NAME.match(p.name))]
    return max(found, default=-1) + 1


def free_episode_index(record_dir: Path, index: int) -> int:
    """``index``, or the next one no log in `record_dir` uses yet (another environment may write there too)."""
    while any(_EPISODE_NAME.match(p.name) for p in record_dir.glob(f"episode-{index:06d}-seed-*")):
        index += 1
    return index


def episode_path(record_dir: Path, index: int, seed: int) -> Path:
    return record_dir / f"episode-{index:06d}-seed-{seed}.mcap"


class Episode:
    """One game of the controlled team of `settings` against its opponent, from game seed `seed`.

    `log_path` records it (a ``RecordingSink`` with the ``/learner/decisions`` channel and the
    config's ``learner`` and ``env`` entries); `index` is the episode's number in its environment.
    """

    def __init__(self, settings: EnvSettings, seed: int, *, log_path: Path | None = None, index: int = 0) -> None:
        self.observations: list[Observation] = []
        self.states: list[int] = []
        self.settings = settings
        self.seed = seed
        self.side: Side = settings.side
        self.players = settings.players
        side, opp = (LEARNER_NAME, settings.opponent) if self.side == "west" else (settings.opponent, LEARNER_NAME)
        config = GameConfig(side, opp, seconds=settings.seconds, seed=seed)
        self.team = ExternalTeam(self.players)
        opponent = make_team(settings.opponent)
        teams = (self.team, opponent) if self.side == "west" else (opponent, self.team)
        self.log_path = log_path
        self.sink: RecordingSink | None = None
        sinks = []
        if log_path is not None:
            extra = {"learner": learner_entry(settings), "env": {**settings.to_dict(), "episode": index}}
            self.sink = RecordingSink(
                log_path,
                weights=settings.weights,
                weights_source="env",
                params=DEFAULT_PARAMS,
                extra_config=extra,
                variant=settings.variant,  # the log's rewards per tick are the env's, before the step's discount
            )
            sinks.append(self.sink)
        self.game = Game(config, sinks, teams)
        self.world = self.game.world
        self._base = 0 if self.side == "west" else config.sim.players_per_team
        self._prev_has = (False, False)
        self._phi = 0.0  # the last tick's potential (shaping="potential")
        self._need_states = settings.observation_kind == "discrete" or self.sink is not None
        self._pending: list[tuple[Any, ...]] = []  # decision rows not yet handed to the sink
        self._written_batches = 0
        self._look()

    # ------------------------------------------------------------------------------------------- state
    @property
    def over(self) -> bool:
        return self.game.over

    @property
    def ticks_left(self) -> int:
        return self.game.n_ticks - self.game.ticks_done

    @property
    def score(self) -> tuple[int, int]:
        """(goals for, goals against) of the controlled team."""
        w = self.world
        return (w.score_west, w.score_east) if self.side == "west" else (w.score_east, w.score_west)

    def _look(self) -> None:
        """The controlled players' observations and states at the start of the next tick (only when the
        observations are states or the decisions are recorded: box features read the world directly)."""
        if self._need_states:
            observations = self.world.observations(self.side)
            self.observations = [observations[p] for p in self.players]
            self.states = [state_of(o) for o in self.observations]
        else:
            self.observations = []
            self.states = [-1] * len(self.players)

    def observe(self) -> list[Any]:
        """Each agent's observation now: a float32 feature row (``box``) or its state (``discrete``)."""
        s = self.settings
        if s.observation_kind == "discrete":
            return list(self.states)
        total = self.game.n_ticks if s.normalize_observations else None
        return list(features(self.world, self.side, self.players, ticks_left=self.ticks_left, total_ticks=total))

    # -------------------------------------------------------------------------------------------- step
    def step(self, actions: list[int] | list[Command]) -> StepResult:
        """Play one step with one action per controlled player (ints, or motor ``Command``s)."""
        if self.over:
            raise RuntimeError("the episode is over; reset the environment to start a new one")
        team, game, world = self.team, self.game, self.world
        discrete = self.settings.action_kind == "discrete"
        if discrete:
            team.actions, team.motors = list(actions), None  # type: ignore[arg-type]  # discrete: ints
        else:
            team.motors = list(actions)  # type: ignore[arg-type]  # box: Commands
        team.states = self.states
        decided = game.ticks_done
        decision_obs = self.observations
        rows = []
        goals: list[tuple[int, str]] = []
        robots = world.robots
        for _ in range(self.settings.decision_ticks):
            events = game.step()
            rows.append([world.ball_x, world.ball_y, *[c for r in robots for c in (r.x, r.y)]])
            if events and any(e.kind == "goal" for e in events):
                goals = [(e.tick, str(e.detail["side"])) for e in events if e.kind == "goal"]
                break  # the next decision is taken at the kick-off placement
            if game.over:
                break
        n = len(rows)
        table = np.array(rows)
        codes = np.zeros(n, dtype=np.int8)
        for tick, side in goals:
            codes[tick - decided] = _WEST if side == "west" else _EAST
        side = self.side
        scored = score_few_ticks(
            table[:, 2:].reshape(n, 10, 2),
            table[:, :2],
            codes,
            weights=self.settings.weights,
            params=DEFAULT_PARAMS,
            prev_has=self._prev_has,
            sides=(side,),
        )
        self._prev_has = scored.metrics.last_has
        immediate, delayed = scored.immediate[side], scored.delayed[side]
        reward, self._phi = step_reward(self.settings, immediate=immediate, delayed=delayed, prev_phi=self._phi)
        means = scored.values(side).mean(axis=0).tolist()  # the weights' metric set: the twelve, or fourteen
        scored_for = sum(1 for _, by in goals if by == side)
        result = StepResult(
            tick=decided,
            ticks=n,
            reward=reward,
            immediate=float(immediate.sum()),
            delayed=float(delayed.sum()),
            metrics=dict(zip(self.settings.weights.metric_set.names, means, strict=True)),
            scored=scored_for,
            conceded=len(goals) - scored_for,
        )
        if self.sink is not None:
            for j, p in enumerate(self.players):
                action = int(actions[j]) if discrete else -1  # type: ignore[arg-type]  # discrete: ints
                x, y = decision_obs[j].position
                self._pending.append((decided, self._base + p, self.states[j], action, reward, x, y))
            batch = game.ticks_done // self.sink.batch_ticks
            if batch > self._written_batches or game.over:
                self._write_decisions()
                self._written_batches = batch
        self._look()
        return result

    def _write_decisions(self) -> None:
        if self.sink is None or not self._pending:
            return
        tick, robot, state, action, reward, x, y = (np.array(c) for c in zip(*self._pending, strict=True))
        self._pending = []
        self.sink.write_decisions(
            DecisionArrays(
                tick=tick.astype(np.int64),
                robot=robot.astype(np.int64),
                state=state.astype(np.int64),
                action=action.astype(np.int32),
                reward=reward.astype(np.float64),
                epsilon=np.full(len(tick), np.nan),  # the env cannot know an external learner's exploration
                x=x.astype(np.float64),
                y=y.astype(np.float64),
            )
        )

    def close(self) -> GameResult:
        """End the game (an unfinished one is logged as interrupted); idempotent."""
        if self.game.result is None:
            self._write_decisions()
        return self.game.end()
