"""Rescoring: a logged game's rewards recomputed from its logged states under any weight vectors.

The metrics are recomputed from the states (not read from the logged metric channels), once per log,
with the log's own metric parameters unless others are given; then every weight vector is applied in
one pass (`reward.immediate_rewards_exact`), which gives bit for bit what the recorder computed online.
The metrics are computed from the whole game at once, starting from tick 0, as the recorder's batches do.
Weights over the extended metric set (``scoring.metric_sets``) are applied to the twelve and the two past
them, computed from the logged states like the twelve: of any log, whichever metric set it was recorded
with (a log of the twelve rescored under extended weights gives what the game recorded with them would
have logged). A rescored copy (``rescore -o out.mcap``) keeps the source's metric channels, so it is
refused for weights of another metric set than the log's.
A damaged log is rescored over the ticks that read back, with a warning that says so (`soccerlog.logs.damage`).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import recorder
from recorder import schema
from soccerlog.infra.errors import UserError
from soccerlog.logs.damage import Damage, damage_config, describe_damage
from soccerlog.logs.recover import copy_log
from soccerlog.scoring.metric_sets import ExtraMetrics, compute_extra_metrics
from soccerlog.scoring.metrics import MetricParams, TeamMetrics, compute_metrics
from soccerlog.scoring.reward import (
    SIDES,
    RewardVariant,
    Weights,
    delayed_reward,
    immediate_rewards_exact,
    load_weights,
    score_rate,
)
from soccerlog.scoring.ticks import goal_codes


@dataclass(frozen=True)
class NamedWeights:
    """A weight vector and the name it is reported under (its file's name)."""

    name: str
    weights: Weights


def load_weight_sets(paths: Sequence[str | Path]) -> list[NamedWeights]:
    """Weight files, or folders of them (every *.json inside, sorted by name), in the order given."""
    out: list[NamedWeights] = []
    for p in map(Path, paths):
        if p.is_dir():
            files = sorted(p.glob("*.json"))
            if not files:
                raise UserError(f"{p}: folder has no *.json weights files")
            out += [NamedWeights(str(f), load_weights(f)) for f in files]
        else:
            out.append(NamedWeights(str(p), load_weights(p)))
    names = [w.name for w in out]
    if len(set(names)) != len(names):
        raise UserError("the same weights file is given twice")
    return out


def log_metric_params(log: recorder.Log) -> MetricParams:
    """The metric parameters a log was recorded with (the defaults if it does not say)."""
    stored = log.config.get("metric_params")
    return MetricParams.from_dict(stored) if stored else MetricParams()


def log_goals(log: recorder.Log) -> list[tuple[int, str]]:
    """(tick, scoring side) of every goal event of a log."""
    key = schema.GOAL_TEAM_KEY
    return [(e.tick, str(e.detail[key])) for e in log.events if e.kind == "goal" and key in e.detail]


@dataclass(frozen=True, eq=False)
class Rescored:
    """One log rescored under K weight vectors.

    The metrics are computed once; per-tick rewards (T, K) are computed on demand (`immediate`), while
    the shaped returns of all K vectors come from the metrics' column sums in one small product, so a
    summary under 1,000 vectors costs about what it costs under one.
    """

    log_path: str
    weights: list[NamedWeights]
    tick: np.ndarray
    metrics: TeamMetrics
    delayed: dict[str, np.ndarray]  # side -> (T,)
    goals: dict[str, int]
    damage: Damage | None = None
    variant: RewardVariant = RewardVariant()  # the reward's form (the paper's unless a log or the user says)
    extra: ExtraMetrics | None = None  # the metrics past the twelve, when some weights are over the extended set

    @property
    def matrix(self) -> np.ndarray:
        """(K, n) weight vectors in canonical order, n = 12 or 14 (one metric set's; a ValueError for a mix)."""
        groups = self._groups()
        if len(groups) != 1:
            raise ValueError("weights of several metric sets have no one matrix")
        return groups[0][1]

    def _groups(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """(columns of the K vectors, their (k, n) matrix) per metric-set width n, in width order."""
        widths = np.array([nw.weights.n for nw in self.weights])
        out = []
        for n in sorted(set(widths.tolist())):
            cols = np.flatnonzero(widths == n)
            out.append((cols, np.array([self.weights[k].weights.vector for k in cols], dtype=np.float64)))
        return out

    def values(self, side: str, n: int = 12) -> np.ndarray:
        """(T, n) metric values of `side`: the twelve (n = 12), or with the extended set's two (n = 14)."""
        if n == self.metrics.values(side).shape[1]:
            return self.metrics.values(side)
        if self.extra is None:
            raise ValueError("no metrics past the twelve were computed")
        return np.concatenate([self.metrics.values(side), self.extra.values(side)], axis=1)

    def immediate(self, side: str) -> np.ndarray:
        """(T, K) immediate (shaped) reward of `side` under each vector, bit for bit what the recorder
        computes (under the variant: the potential-based shaping of the weighted metrics)."""
        paper = np.empty((len(self.tick), len(self.weights)))
        for cols, matrix in self._groups():
            paper[:, cols] = immediate_rewards_exact(self.values(side, matrix.shape[1]), matrix)
        return paper if self.variant.is_paper else self.variant.apply(paper, self.delayed[side])[0]

    def goal(self, side: str) -> np.ndarray:
        """(T,) the goal part of `side`'s reward: +-1 (+-goal_weight under the variant) at goal ticks."""
        return self.variant.goal(self.delayed[side])

    def reward(self, side: str) -> np.ndarray:
        """(T, K) total reward of `side` under each weight vector."""
        total: np.ndarray[Any, np.dtype[np.float64]] = self.immediate(side) + self.goal(side)[:, None]
        return total

    def returns(self, side: str) -> np.ndarray:
        """(K,) shaped return (sum over ticks of the total reward) of `side` under each vector."""
        returns: np.ndarray[Any, np.dtype[np.float64]]  # numpy types a sum over an axis as Any
        if not self.variant.is_paper:
            returns = self.reward(side).sum(axis=0)
            return returns
        returns = np.empty(len(self.weights))
        for cols, matrix in self._groups():
            returns[cols] = matrix @ self.values(side, matrix.shape[1]).sum(axis=0) + self.delayed[side].sum()
        return returns

    def summary(self) -> list[dict[str, Any]]:
        """Per weight vector and side: shaped return, goals for and against, score rate, the ticks the
        return covers and how many of the game's were lost (damage)."""
        rows = []
        lost = self.damage.ticks_lost if self.damage is not None else 0
        returns = {side: self.returns(side) for side in SIDES}
        for k, nw in enumerate(self.weights):
            for side, other in (("west", "east"), ("east", "west")):
                rows.append(
                    {
                        "log": self.log_path,
                        "weights": nw.name,
                        "team": side,
                        "return": float(returns[side][k]),
                        "goals_for": self.goals[side],
                        "goals_against": self.goals[other],
                        "score_rate": score_rate(self.goals[side], self.goals[other]),
                        "ticks": int(len(self.tick)),
                        "ticks_lost": lost,
                    }
                )
        return rows


def log_variant(log: recorder.Log) -> RewardVariant:
    """The reward variant a log was recorded with (the paper's when its config names none)."""
    entry = log.config.get("reward_variant")
    return RewardVariant() if entry is None else RewardVariant.from_dict(entry)


def rescore_log(
    log: recorder.Log,
    weights: Sequence[NamedWeights],
    *,
    params: MetricParams | None = None,
    variant: RewardVariant | None = None,
) -> Rescored:
    """Recompute the metrics of `log` from its states, ready to give its rewards under every vector (and
    `variant`, by default the one the log was recorded with)."""
    if not weights:
        raise UserError("no weights to rescore with")
    states = log.states()
    goals = log_goals(log)
    codes = goal_codes(states.tick, goals)
    params = params if params is not None else log_metric_params(log)
    metrics = compute_metrics(states.robot_xy[:, :5], states.robot_xy[:, 5:], states.ball_xy, params=params)
    extended = any(not nw.weights.metric_set.is_paper for nw in weights)
    extra = compute_extra_metrics(states.robot_xy[:, :5], states.robot_xy[:, 5:], states.ball_xy) if extended else None
    delayed = {side: delayed_reward(codes, side) for side in SIDES}
    counted = {side: sum(1 for _, s in goals if s == side) for side in SIDES}
    _check_no_overflow(metrics, weights, len(states.tick), extra=extra)
    damage = describe_damage(log, states.tick)
    if damage.damaged:
        warnings.warn(
            f"{damage.note()}; the returns cover only the {damage.ticks_read} ticks read",
            recorder.RecoveryWarning,
            stacklevel=2,
        )
    variant = variant if variant is not None else log_variant(log)
    return Rescored(str(log.path), list(weights), states.tick, metrics, delayed, counted, damage, variant, extra)


def _check_no_overflow(
    metrics: TeamMetrics, weights: Sequence[NamedWeights], n_ticks: int, *, extra: ExtraMetrics | None = None
) -> None:
    """A UserError, before any reward is computed, if a reward or a return could overflow to inf (weights
    within `MAX_WEIGHT_SUM` with metrics far beyond 1, e.g. under a tiny field_area parameter)."""
    width = max(nw.weights.n for nw in weights)
    matrix = np.zeros((len(weights), width))
    for k, nw in enumerate(weights):
        matrix[k, : nw.weights.n] = np.abs(nw.weights.vector)
    with np.errstate(over="ignore", invalid="ignore"):
        for side in SIDES:
            values = metrics.values(side)
            if extra is not None:
                values = np.concatenate([values, extra.values(side)], axis=1)
            bound = np.abs(values).max(axis=0) if len(values) else np.zeros(matrix.shape[1])
            worst = (matrix @ bound + 1.0) * max(n_ticks, 1)
            if not np.isfinite(worst).all() or not np.isfinite(values).all():
                k = int(np.argmax(~np.isfinite(worst))) if len(worst) else 0
                raise UserError(f"{weights[k].name}: the rewards of {side} would overflow (too large for a double)")


def check_copy_metric_set(log: recorder.Log, nw: NamedWeights) -> None:
    """A UserError if `nw` is over another metric set than `log`'s: a rescored copy keeps the log's metric
    channels, so its weights must be over the metrics it holds."""
    if nw.weights.metric_set.name != log.metric_set:
        raise UserError(
            f"{nw.name}: weights over the {nw.weights.metric_set.name} metric set, but {Path(log.path).name} holds "
            f"the {log.metric_set} metrics; a rescored copy keeps the log's metric channels: rescore it "
            "without -o, or to a .parquet or .csv table"
        )


def write_rescored_log(log: recorder.Log, rescored: Rescored, out: str | Path) -> None:
    """A copy of `log` at `out` whose reward channels (and config weights) are the rescored ones.

    Everything else (states, actions, metric channels, events, attachments) is copied as logged.
    """
    if len(rescored.weights) != 1:
        raise UserError("a rescored log takes exactly one weight vector")
    nw = rescored.weights[0]
    check_copy_metric_set(log, nw)
    config = damage_config(log, rescored.damage or describe_damage(log, rescored.tick))
    config["weights"] = nw.weights.to_dict()
    config["weights_source"] = nw.name
    config["rescored_from"] = Path(log.path).name
    config.pop("reward_variant", None)
    if not rescored.variant.is_paper:
        config["reward_variant"] = rescored.variant.to_dict()
    rewards = {}
    for side in SIDES:
        immediate = rescored.immediate(side)[:, 0]
        delayed = rescored.goal(side)
        rewards[side] = recorder.RewardArrays(rescored.tick, immediate, delayed, immediate + delayed)
    copy_log(log, out, config, rewards=rewards)
