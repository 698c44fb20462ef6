"""Per-tick rewards of each learner, from states, through ``scoring.score_ticks`` (no second metrics code).

Two credit settings:

- ``team`` (the paper's): every learner gets the team's total reward, ``immediate + delayed``.
- ``difference``: learner j gets the team's total reward minus the team's total reward computed from the
  same ticks with j *put back where it was when it took its current decision* (every other robot and
  the ball as they were). That counterfactual is "j stood still instead of acting", so the difference
  is what j's action did to the team's metrics; everything the others did cancels. Goals cannot be
  re-simulated, so the counterfactual keeps them and their +-1 cancels too; on a goal tick (the robots
  are placed for the kick-off) the counterfactual is the actual state, so the difference is 0.

``TickRewards`` scores a game batch by batch, carrying the possession history of the actual game and of
each learner's counterfactual game, so one call over a whole game (offline) gives the same numbers bit
for bit as one call per 200-tick batch (online).
"""

from __future__ import annotations

import numpy as np

from soccerlog.learn.qlearning import N_LEARNERS, Credit
from soccerlog.metrics import DEFAULT_PARAMS, MetricParams
from soccerlog.reward import Goal, Weights
from soccerlog.scoring import score_ticks


def learner_robots(side: str) -> np.ndarray:
    """Robot indices (log order) of a side's learners, players 1..4."""
    base = 0 if side == "west" else 5
    return np.arange(base + 1, base + 1 + N_LEARNERS)


def hold_positions(ticks: np.ndarray, decision_ticks: np.ndarray, decision_xy: np.ndarray) -> np.ndarray:
    """``(T, 2)`` where one learner was at its latest decision at or before each tick.

    decision_ticks ``(K,)`` ascending, decision_xy ``(K, 2)``; ticks before the first decision get NaN.
    """
    i = np.searchsorted(decision_ticks, ticks, side="right") - 1
    out = np.full((len(ticks), 2), np.nan)
    ok = i >= 0
    out[ok] = decision_xy[i[ok]]
    return out


class TickRewards:
    """Streams a game's ticks in order and returns each learner's per-tick reward ``(T, 4)``."""

    def __init__(
        self, side: str, weights: Weights, credit: Credit = "team", params: MetricParams = DEFAULT_PARAMS
    ) -> None:
        self.side, self.weights, self.credit, self.params = side, weights, credit, params
        self.robots = learner_robots(side)
        self._prev_has = (False, False)
        self._prev_has_cf = [(False, False)] * N_LEARNERS

    def add(
        self,
        robot_xy: np.ndarray,
        ball_xy: np.ndarray,
        goal_by: np.ndarray,
        hold_xy: np.ndarray | None = None,
        actions: np.ndarray | None = None,
    ) -> np.ndarray:
        """Rewards of the next T ticks: robot_xy ``(T, 10, 2)``, ball_xy ``(T, 2)``, goal_by ``(T,)`` Goal
        codes; hold_xy ``(T, 4, 2)`` each learner's position at its current decision (difference only);
        `actions` (the learners' current actions per tick) is not used: the reward reads states only."""
        scored = score_ticks(robot_xy, ball_xy, goal_by, self.weights, self.params, self._prev_has)
        self._prev_has = scored.metrics.last_has
        total = scored.total(self.side)
        if self.credit == "team":
            return np.repeat(total[:, None], N_LEARNERS, axis=1)
        if hold_xy is None:
            raise ValueError("difference credit needs each learner's decision positions (hold_xy)")
        out = np.empty((len(total), N_LEARNERS))
        goal_tick = goal_by != Goal.NONE
        for j, robot in enumerate(self.robots):
            cf = robot_xy.copy()
            held = hold_xy[:, j]
            use = ~goal_tick & ~np.isnan(held[:, 0])
            cf[use, robot] = held[use]
            cf_scored = score_ticks(cf, ball_xy, goal_by, self.weights, self.params, self._prev_has_cf[j])
            self._prev_has_cf[j] = cf_scored.metrics.last_has
            out[:, j] = total - cf_scored.total(self.side)
        return out
