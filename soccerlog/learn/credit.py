"""Per-tick rewards of each learner, from states, through ``scoring.score_ticks`` (no second metrics code).

Two credit settings:

- ``team`` (the paper's): every learner gets the team's total reward, ``immediate + delayed``.
- ``difference``: learner j gets the team's shaped reward minus the team's shaped reward computed from
  the same ticks with j *put back where it was when it took its current decision* (every other robot and
  the ball as they were). That counterfactual is "j stood still instead of acting", so the difference
  is what j's action did to the team's metrics; everything the others did cancels. Goals cannot be
  re-simulated, so the counterfactual keeps them and their +-1 cancels too; on a goal tick (the robots
  are placed for the kick-off) the counterfactual is the actual state.

The reward variants of ``LearnerSettings`` (docs/learning.md, "A reward the learner can learn from"), all
functions of the logged states and goal events:

- ``goal_weight``: a goal is worth +-goal_weight instead of the paper's +-1.
- ``goal_credit="scorer"``: a goal *for* the team goes, +goal_weight, to the last learner of the team to
  touch the ball before it (robot centre within ``TOUCH_M`` of the ball's; nobody if none touched it in
  the game so far); a goal against costs every learner -goal_weight. Under difference credit the goal is
  then kept rather than cancelled.
- ``progress_credit="ball"`` (weights over the extended metric set, ``scoring.metric_sets``): the
  ``ballProgress`` term of the reward (its weight times the metric, shaped as the rest: under a potential
  its per-tick difference) goes only to the learner at the ball: the last of the ten robots to touch it
  (``last_toucher``; goal ticks touch nothing), when that robot is one of the team's learners; while an
  opponent or the goalie touched it last the term pays nobody. So a learner's shot or pass is paid for
  the ball's travel toward the goal until someone else touches it. The rest of the reward is credited as
  the ``credit`` setting says; under difference credit the progress term is not differenced.
- ``shaping="potential"``: the weighted metrics are a potential Phi and the shaped reward is
  ``gamma Phi(t) - Phi(t - 1)`` (``reward.potential_shaping``, gamma the learner's discount per tick)
  instead of the paper's ``Phi(t)``.

The goal weight and the shaping are ``reward.RewardVariant``'s (``LearnerSettings.variant``), the same
arithmetic ``record``, ``rescore`` and the environment use.

``TickRewards`` scores a game batch by batch, carrying the possession history, the last potential and
the last toucher of the actual game and of each learner's counterfactual game, so one call over a whole
game (offline) gives the same numbers bit for bit as one call per 200-tick batch (online).
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np

from soccerlog.infra.errors import UserError
from soccerlog.learn.qlearning import N_LEARNERS, Credit, LearnerSettings
from soccerlog.scoring.metric_sets import EXTRA_METRIC_NAMES
from soccerlog.scoring.metrics import DEFAULT_PARAMS, N_METRICS, MetricParams
from soccerlog.scoring.reward import Goal, Weights
from soccerlog.scoring.ticks import ScoredTicks, score_streams, score_ticks
from soccerlog.sim.config import SimConfig

_SIM: Final = SimConfig()
#: A robot touches the ball when its centre is within this of the ball's (rims 1 cm apart or closer).
TOUCH_M: Final = _SIM.robot_radius_m + _SIM.ball_radius_m + 0.01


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


def last_toucher(robot_xy: np.ndarray, ball_xy: np.ndarray, skip: np.ndarray, *, before: int = -1) -> np.ndarray:
    """``(T,)`` index (0..K-1) of the last of K robots ``(T, K, 2)`` to touch the ball at or before each
    tick (the closest when several touch at once), ``before`` where none has yet; ticks where `skip` is
    true (goal ticks: the kick-off placement) touch nothing.

    >>> xy = np.array([[[0.0, 0.0], [1.0, 0.0]], [[0.0, 0.0], [1.0, 0.0]], [[0.0, 0.0], [1.0, 0.0]]])
    >>> last_toucher(xy, np.array([[0.5, 0.0], [0.95, 0.0], [0.5, 0.0]]), np.zeros(3, bool)).tolist()
    [-1, 1, 1]
    """
    n = robot_xy.shape[0]
    d2 = ((robot_xy - ball_xy[:, None, :]) ** 2).sum(axis=-1)
    touch = (d2 <= TOUCH_M * TOUCH_M) & ~np.asarray(skip)[:, None]
    closest = np.where(touch, d2, np.inf).argmin(axis=1)
    who = np.where(touch.any(axis=1), closest, -1)
    at = np.maximum.accumulate(np.where(who >= 0, np.arange(n), -1))
    return np.where(at >= 0, who[np.maximum(at, 0)], before)


def check_progress_credit(settings: LearnerSettings, weights: Weights) -> None:
    """A UserError when `settings` credit the ballProgress term to the ball's learner but `weights` are not
    over the extended metric set (there is no such term)."""
    if settings.progress_credit == "ball" and weights.metric_set.is_paper:
        raise UserError(
            "learner setting progress_credit 'ball': needs weights over the extended metric set "
            "(a weights file with ballProgress; --metric-set extended)"
        )


class TickRewards:
    """Streams a game's ticks in order and returns each learner's per-tick reward ``(T, 4)``."""

    def __init__(
        self,
        side: str,
        weights: Weights,
        *,
        credit: Credit = "team",
        params: MetricParams = DEFAULT_PARAMS,
        settings: LearnerSettings | None = None,
    ) -> None:
        """`settings` gives the reward variant (goal weight, goal credit, shaping) and the discount; its
        credit is `credit`'s (the default settings: the paper's reward)."""
        self.side, self.weights, self.credit, self.params = side, weights, credit, params
        self.settings = settings or LearnerSettings()
        self.variant = self.settings.variant
        self.robots = learner_robots(side)
        self._progress_weight = 0.0
        check_progress_credit(self.settings, weights)
        if self.settings.progress_credit == "ball":
            # the team part is scored without the progress term; the term is paid to the ball's learner
            column = N_METRICS + EXTRA_METRIC_NAMES.index("ballProgress")
            self._progress_weight = float(weights.vector[column])
            rest = weights.vector.copy()
            rest[column] = 0.0
            self.weights = Weights(rest)
        self._phi_progress = 0.0
        self._ball_toucher = -1
        self._prev_has = (False, False)
        self._prev_has_cf = [(False, False)] * N_LEARNERS
        self._phi = 0.0
        self._phi_cf = [0.0] * N_LEARNERS
        self._toucher = -1

    def _shaped(self, immediate: np.ndarray, stream: int) -> np.ndarray:
        """The shaped part of one stream (-1 the actual game, j learner j's counterfactual), carrying its
        last potential to the next batch."""
        out = self.variant.shaped(immediate, self._phi if stream < 0 else self._phi_cf[stream])
        if immediate.shape[0]:
            if stream < 0:
                self._phi = float(immediate[-1])
            else:
                self._phi_cf[stream] = float(immediate[-1])
        return out

    def add(
        self,
        robot_xy: np.ndarray,
        ball_xy: np.ndarray,
        goal_by: np.ndarray,
        *,
        hold_xy: np.ndarray | None = None,
        actions: np.ndarray | None = None,
    ) -> np.ndarray:
        """Rewards of the next T ticks: robot_xy ``(T, 10, 2)``, ball_xy ``(T, 2)``, goal_by ``(T,)`` Goal
        codes; hold_xy ``(T, 4, 2)`` each learner's position at its current decision (difference only);
        `actions` (the learners' current actions per tick) is not used: the reward reads states only."""
        s = self.settings
        goal_tick = goal_by != Goal.NONE
        cf_streams: list[ScoredTicks] = []
        if self.credit == "team":
            scored = score_ticks(
                robot_xy, ball_xy, goal_by, weights=self.weights, params=self.params, prev_has=self._prev_has
            )
        else:  # the game and each learner's counterfactual, scored in one call
            if hold_xy is None:
                raise ValueError("difference credit needs each learner's decision positions (hold_xy)")
            streams = np.repeat(np.asarray(robot_xy, dtype=np.float64)[None], 1 + N_LEARNERS, axis=0)
            for j, robot in enumerate(self.robots):
                held = hold_xy[:, j]
                use = ~goal_tick & ~np.isnan(held[:, 0])
                streams[1 + j, use, robot] = held[use]
            prev = [self._prev_has, *self._prev_has_cf]
            scored, *cf_streams = score_streams(
                streams, ball_xy, goal_by, weights=self.weights, params=self.params, prev_has=prev
            )
        self._prev_has = scored.metrics.last_has
        shaped: np.ndarray[Any, np.dtype[np.float64]] = self._shaped(scored.immediate[self.side], -1)
        delayed = scored.delayed[self.side]
        goal = self.variant.goal(delayed)
        if s.goal_credit == "scorer":
            toucher = last_toucher(robot_xy[:, self.robots], ball_xy, goal_tick, before=self._toucher)
            if toucher.shape[0]:
                self._toucher = int(toucher[-1])
            conceded = np.minimum(goal, 0.0)
            scored_for = np.maximum(goal, 0.0)
            goal_part: np.ndarray[Any, np.dtype[np.float64]] = np.repeat(conceded[:, None], N_LEARNERS, axis=1)
            for j in range(N_LEARNERS):
                goal_part[:, j] += np.where(toucher == j, scored_for, 0.0)
        if self.credit == "team":
            if s.goal_credit == "scorer":
                team = shaped[:, None] + goal_part
            else:
                team = np.repeat((shaped + goal)[:, None], N_LEARNERS, axis=1)
            if s.progress_credit == "ball":
                team += self._progress_part(scored, robot_xy, ball_xy=ball_xy, goal_tick=goal_tick)
            return team
        out = np.empty((len(shaped), N_LEARNERS))
        paper = s.shaping == "immediate" and s.goal_credit == "team"  # the goal cancels, whatever its weight
        total = scored.total(self.side) if paper else None
        for j, cf_scored in enumerate(cf_streams):
            self._prev_has_cf[j] = cf_scored.metrics.last_has
            if total is not None:
                out[:, j] = total - cf_scored.total(self.side)  # the paper's arithmetic, bit for bit
            else:
                out[:, j] = shaped - self._shaped(cf_scored.immediate[self.side], j)
        if s.goal_credit == "scorer":
            out += goal_part
        if s.progress_credit == "ball":
            out += self._progress_part(scored, robot_xy, ball_xy=ball_xy, goal_tick=goal_tick)
        return out

    def _progress_part(
        self, scored: ScoredTicks, robot_xy: np.ndarray, *, ball_xy: np.ndarray, goal_tick: np.ndarray
    ) -> np.ndarray:
        """``(T, 4)`` the ballProgress term of each tick, shaped as the rest, in the column of the learner that
        last touched the ball (of all ten robots), zero elsewhere; carries the potential and the toucher."""
        extra = scored.extra
        if extra is None:
            raise ValueError("progress credit needs the metrics past the twelve")
        phi = self._progress_weight * extra.values(self.side)[:, EXTRA_METRIC_NAMES.index("ballProgress")]
        term = self.variant.shaped(phi, self._phi_progress)
        toucher = last_toucher(np.asarray(robot_xy), np.asarray(ball_xy), goal_tick, before=self._ball_toucher)
        if phi.shape[0]:
            self._phi_progress = float(phi[-1])
            self._ball_toucher = int(toucher[-1])
        part = np.zeros((phi.shape[0], N_LEARNERS))
        for j, robot in enumerate(self.robots):
            part[:, j] = np.where(toucher == robot, term, 0.0)
        return part
