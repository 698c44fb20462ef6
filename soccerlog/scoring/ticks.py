"""Metrics and rewards of a run of ticks, from states: the one function the recorder and `rescore` share.

States are in the log's robot order (index 0..4 west players, 5..9 east players); `goal_by` holds one
`reward.Goal` code per tick (who scored in that tick).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from soccerlog.scoring.metric_sets import ExtraMetrics, compute_extra_metrics
from soccerlog.scoring.metrics import (
    DEFAULT_PARAMS,
    MetricParams,
    TeamMetrics,
    compute_metrics,
    compute_metrics_streams,
)
from soccerlog.scoring.metrics_few_ticks import compute_metrics_few_ticks
from soccerlog.scoring.reward import SIDES, Goal, Weights, delayed_reward, immediate_reward


@dataclass(frozen=True, eq=False)
class ScoredTicks:
    """Metrics of both perspectives and each side's immediate, delayed and total reward, per tick.

    ``extra``: the metrics past the twelve (``metric_sets``), computed when the weights are over the
    extended set, else None; ``values(side)`` is the values of the weights' set, twelve or fourteen columns.
    """

    metrics: TeamMetrics
    immediate: dict[str, np.ndarray]
    delayed: dict[str, np.ndarray]
    extra: ExtraMetrics | None = None

    def values(self, side: str) -> np.ndarray:
        """``(T, 12)`` the twelve, or ``(T, 14)`` with the extended set's two appended."""
        if self.extra is None:
            return self.metrics.values(side)
        return np.concatenate([self.metrics.values(side), self.extra.values(side)], axis=1)

    def total(self, side: str) -> np.ndarray:
        total: np.ndarray[Any, np.dtype[np.float64]] = self.immediate[side] + self.delayed[side]
        return total


def goal_codes(ticks: np.ndarray, goals: Iterable[tuple[int, str]]) -> np.ndarray:
    """(T,) int8 `Goal` codes for `ticks` from (tick, scoring side) pairs.

    >>> goal_codes(np.arange(4), [(2, "east")]).tolist()
    [0, 0, 2, 0]
    """
    ticks = np.asarray(ticks)
    codes = np.zeros(ticks.shape[0], dtype=np.int8)
    if ticks.size:
        first = int(ticks[0])
        for tick, side in goals:
            k = tick - first
            if 0 <= k < codes.shape[0] and ticks[k] == tick:
                codes[k] = Goal.WEST if side == "west" else Goal.EAST
    return codes


def score_ticks(
    robot_xy: np.ndarray,
    ball_xy: np.ndarray,
    goal_by: np.ndarray,
    *,
    weights: Weights,
    params: MetricParams = DEFAULT_PARAMS,
    prev_has: tuple[bool, bool] = (False, False),
) -> ScoredTicks:
    """Metrics and rewards of T ticks: robot_xy (T, 10, 2), ball_xy (T, 2), goal_by (T,).

    Pass the previous batch's `metrics.last_has` as `prev_has` to continue a game batch by batch.
    """
    metrics = compute_metrics(robot_xy[:, :5], robot_xy[:, 5:], ball_xy, params=params, prev_has=prev_has)
    extra = _extra(robot_xy, ball_xy, weights)
    scored = ScoredTicks(metrics, {}, {side: delayed_reward(goal_by, side) for side in SIDES}, extra)
    scored.immediate.update({side: immediate_reward(scored.values(side), weights) for side in SIDES})
    return scored


def _extra(robot_xy: np.ndarray, ball_xy: np.ndarray, weights: Weights) -> ExtraMetrics | None:
    """The metrics past the twelve when `weights` read them (any leading axes), else None."""
    if weights.metric_set.is_paper:
        return None
    xy = np.asarray(robot_xy, dtype=np.float64)
    ball = np.broadcast_to(np.asarray(ball_xy, dtype=np.float64), (*xy.shape[:-2], 2))
    return compute_extra_metrics(xy[..., :5, :], xy[..., 5:, :], ball)


def score_streams(
    robot_xy: np.ndarray,
    ball_xy: np.ndarray,
    goal_by: np.ndarray,
    *,
    weights: Weights,
    params: MetricParams = DEFAULT_PARAMS,
    prev_has: Sequence[tuple[bool, bool]] | None = None,
) -> list[ScoredTicks]:
    """``score_ticks`` of S streams of the same T ticks (robot_xy ``(S, T, 10, 2)``; one ball ``(T, 2)`` and one
    goal_by ``(T,)``), each bit for bit its own ``score_ticks``, with the metrics of all of them in one
    ``metrics.compute_metrics_streams`` call: a game and its counterfactuals (difference credit)."""
    xy = np.asarray(robot_xy, dtype=np.float64)
    ball = np.broadcast_to(np.asarray(ball_xy, dtype=np.float64), (xy.shape[0], *np.shape(ball_xy)))
    delayed = {side: delayed_reward(goal_by, side) for side in SIDES}
    extra = _extra(xy, ball, weights)
    scored = []
    streams = compute_metrics_streams(xy[:, :, :5], xy[:, :, 5:], ball, params=params, prev_has=prev_has)
    for k, metrics in enumerate(streams):
        mine = None if extra is None else ExtraMetrics(west=extra.west[k], east=extra.east[k])
        one = ScoredTicks(metrics, {}, dict(delayed), mine)
        one.immediate.update({side: immediate_reward(one.values(side), weights) for side in SIDES})
        scored.append(one)
    return scored


_WEST, _EAST = int(Goal.WEST), int(Goal.EAST)


def score_few_ticks(
    robot_xy: np.ndarray,
    ball_xy: np.ndarray,
    goal_by: np.ndarray,
    *,
    weights: Weights,
    params: MetricParams = DEFAULT_PARAMS,
    prev_has: tuple[bool, bool] = (False, False),
    sides: Sequence[str] = SIDES,
) -> ScoredTicks:
    """``score_ticks`` bit for bit, at a fraction of its fixed cost for a few ticks (an environment step):
    the metrics through ``metrics_few_ticks.compute_metrics_few_ticks``, the rewards with the same operations in
    the same order as ``reward.immediate_reward`` and ``reward.delayed_reward``; rewards of `sides` only
    (both by default)."""
    metrics = compute_metrics_few_ticks(robot_xy, ball_xy, params=params, prev_has=prev_has)
    codes = np.asarray(goal_by)
    if codes.shape != (metrics.west.shape[0],):
        raise ValueError(f"goal_by must have shape (T,) with T = len(ball_xy), got {codes.shape}")
    w = weights.vector
    scored = ScoredTicks(metrics, {}, {}, _extra(robot_xy, ball_xy, weights))
    for side in sides:
        own, opp = (_WEST, _EAST) if side == "west" else (_EAST, _WEST)
        terms = np.concatenate([np.zeros((len(codes), 1)), scored.values(side) * w], axis=1)  # 0.0, w_i * m_i
        scored.immediate[side] = np.add.accumulate(terms, axis=1)[:, -1]  # summed left to right (serial)
        scored.delayed[side] = (codes == own).astype(np.float64) - (codes == opp)
    return scored
