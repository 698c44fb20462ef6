"""Learners' rewards over the extended metric set: the ballProgress term credited to the learner at the ball
(``progress_credit=ball``), the rest as the credit setting says; batch by batch as at once."""

from __future__ import annotations

import numpy as np
import pytest

from soccerlog.infra.errors import UserError
from soccerlog.learn.credit import TickRewards, last_toucher
from soccerlog.learn.qlearning import LearnerSettings
from soccerlog.scoring.metric_sets import EXTENDED, compute_extra_metrics
from soccerlog.scoring.reward import PAPER_WEIGHTS, Goal, Weights
from soccerlog.scoring.ticks import score_ticks
from tests.learn.test_credit import _hold, _ticks

PROGRESS = EXTENDED.names.index("ballProgress")
WEIGHTS = Weights(np.concatenate([PAPER_WEIGHTS.vector, [2.0, -0.3]]))
BALL = LearnerSettings(progress_credit="ball")


def _touching(n: int):
    """Learner 2 (robot 2) dribbles the ball east, then an east robot takes it; a goal at the end."""
    robot_xy, _, goals = _ticks(n, seed=3)
    ball = np.column_stack([np.linspace(-0.5, 0.8, n), np.zeros(n)])
    robot_xy[: n // 2, 2] = ball[: n // 2] - [0.06, 0.0]  # touching: centres 6 cm apart (TOUCH_M 9.3 cm)
    robot_xy[n // 2 :, 2] = [-1.0, 0.5]
    robot_xy[n // 2 :, 7] = ball[n // 2 :] + [0.06, 0.0]
    robot_xy[:, [1, 3, 4, 0, 5, 6, 8, 9]] = [-1.2, -0.6]  # everyone else far from the ball
    goals[:] = Goal.NONE
    goals[-1] = Goal.WEST
    return robot_xy, ball, goals


def test_the_progress_term_goes_to_the_learner_at_the_ball() -> None:
    robot_xy, ball, goals = _touching(200)
    r = TickRewards("west", WEIGHTS, settings=BALL).add(robot_xy, ball, goals)
    rest = Weights(np.where(np.arange(14) == PROGRESS, 0.0, WEIGHTS.vector))
    team = score_ticks(robot_xy, ball, goals, weights=rest).total("west")
    term = 2.0 * compute_extra_metrics(robot_xy[:, :5], robot_xy[:, 5:], ball).west[:, 0]
    who = last_toucher(robot_xy, ball, goals != Goal.NONE)
    assert (who[:100] == 2).all() and (who[100:-1] == 7).all()
    expected = np.repeat(team[:, None], 4, axis=1)
    expected[:100, 1] += term[:100]  # learner 1 is robot 2; while the east robot has the ball nobody gets it
    assert np.array_equal(r, expected)
    plain = TickRewards("west", WEIGHTS).add(robot_xy, ball, goals)
    np.testing.assert_allclose(plain[:, 0], team + term, atol=1e-12)  # team credit: every learner gets it


def test_under_a_potential_it_pays_the_balls_forward_motion() -> None:
    """F = gamma Phi(t) - Phi(t - 1): a ball moving at 0.8 m/s toward the goal pays each tick; the
    discount charges (1 - gamma) Phi for a ball that stands still, whoever has it."""
    robot_xy, ball, goals = _touching(40)  # 1.3 m in 40 ticks: 0.65 m/s
    settings = LearnerSettings(progress_credit="ball", shaping="potential", goal_weight=10.0)
    only = Weights(np.where(np.arange(14) == PROGRESS, 1.0, 0.0))
    r = TickRewards("west", only, settings=settings).add(robot_xy, ball, goals)
    phi = compute_extra_metrics(robot_xy[:, :5], robot_xy[:, 5:], ball).west[:, 0]
    shaped = settings.tick_discount * phi - np.concatenate([[0.0], phi[:-1]])
    assert np.array_equal(r[:20, 1], shaped[:20]) and (r[1:20, 1] > 0).all()
    assert (r[:20, [0, 2, 3]] == 0).all() and (r[20:-1] == 0).all()  # nobody else; nobody after east took it
    assert r[-1].tolist() == [10.0] * 4  # the goal, credited to the team (goal_credit team)
    east = TickRewards("east", only, settings=settings).add(robot_xy, ball, goals)
    assert (east[:20] == 0).all()  # west's robot 2 has it: no east learner is paid
    assert (east[20:-1, 1] < 0).all() and (east[20:-1, [0, 2, 3]] == 0).all()  # robot 7 carries it backward


def test_an_undiscounted_difference_pays_the_balls_moves_only() -> None:
    """shaping_discount=1: the term is progress(t) - progress(t - 1) (VMAS's form), with no charge on the level:
    a ball that stands still pays nothing, whoever has it."""
    robot_xy, ball, goals = _touching(40)
    ball[5:10] = ball[5]  # the ball stands still for five ticks
    settings = LearnerSettings(progress_credit="ball", shaping="potential", shaping_discount=1.0)
    only = Weights(np.where(np.arange(14) == PROGRESS, 1.0, 0.0))
    r = TickRewards("west", only, settings=settings).add(robot_xy, ball, goals)
    phi = compute_extra_metrics(robot_xy[:, :5], robot_xy[:, 5:], ball).west[:, 0]
    assert np.array_equal(r[1:20, 1], phi[1:20] - phi[:19])
    assert (r[6:10, 1] == 0).all() and (r[10:20, 1] > 0).all()
    with pytest.raises(UserError, match="shaping_discount: applies only with shaping potential"):
        LearnerSettings(shaping_discount=1.0)
    assert "shaping_discount" not in LearnerSettings(shaping="potential").to_dict()


@pytest.mark.parametrize("credit", ["team", "difference"])
def test_batches_give_what_one_call_gives_bit_for_bit(credit: str) -> None:
    robot_xy, ball, goals = _touching(300)
    hold = _hold(robot_xy, 10) if credit == "difference" else None
    settings = LearnerSettings(progress_credit="ball", credit=credit, shaping="potential")  # type: ignore[arg-type]
    whole = TickRewards("west", WEIGHTS, credit=credit, settings=settings).add(robot_xy, ball, goals, hold_xy=hold)
    stream = TickRewards("west", WEIGHTS, credit=credit, settings=settings)  # type: ignore[arg-type]
    parts = [
        stream.add(
            robot_xy[k : k + 70],
            ball[k : k + 70],
            goals[k : k + 70],
            hold_xy=None if hold is None else hold[k : k + 70],
        )
        for k in range(0, 300, 70)
    ]
    assert np.array_equal(np.concatenate(parts), whole)


def test_progress_credit_needs_the_extended_set() -> None:
    with pytest.raises(UserError, match="progress_credit 'ball': needs weights over the extended metric set"):
        TickRewards("west", PAPER_WEIGHTS, settings=BALL)
    with pytest.raises(UserError, match="learner setting progress_credit: must be one of team, ball"):
        LearnerSettings(progress_credit="kicker")  # type: ignore[arg-type]
    assert "progress_credit" not in LearnerSettings().to_dict()  # a paper learner's config is as it was
    assert BALL.to_dict()["progress_credit"] == "ball"
    assert LearnerSettings().changed(["progress_credit=ball"]) == BALL
