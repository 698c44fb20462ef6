"""soccerlog.scoring.metric_sets: the named metric sets, the two metrics past the twelve against a per-tick
reference written from docs/metrics.md, and weights and rewards over the extended set."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerlog.infra.errors import UserError
from soccerlog.scoring.metric_sets import (
    EXTENDED,
    EXTRA_METRIC_NAMES,
    GOAL_TO_GOAL_M,
    PAPER12,
    ball_progress,
    compute_extra_metrics,
    metric_set,
    metric_set_of_width,
)
from soccerlog.scoring.metrics import EAST_GOAL_XY, METRIC_NAMES, WEST_GOAL_XY
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights, immediate_reward, immediate_rewards_exact
from soccerlog.scoring.ticks import score_few_ticks, score_streams, score_ticks


def examples(n: int) -> int:
    """Hypothesis examples per property: fewer under mutation testing (mutmut sets MUTANT_UNDER_TEST)."""
    return max(10, n // 10) if os.environ.get("MUTANT_UNDER_TEST") else n


coord_x = st.floats(-1.45, 1.45, allow_nan=False)
coord_y = st.floats(-0.8, 0.8, allow_nan=False)
point = st.tuples(coord_x, coord_y)
tick = st.tuples(st.lists(point, min_size=10, max_size=10), point)  # ten robots (west 0..4, east 0..4), the ball


def reference(robots: list[tuple[float, float]], ball: tuple[float, float], side: str) -> tuple[float, float]:
    """(ballProgress, nearestOwnDistanceToBall) of one tick, straight from the definition, in plain Python."""
    goal = EAST_GOAL_XY if side == "west" else WEST_GOAL_XY
    own = robots[:5] if side == "west" else robots[5:]
    dx, dy = ball[0] - goal[0], ball[1] - goal[1]
    progress = 1.0 - math.sqrt(dx * dx + dy * dy) / 2.74
    nearest = min(math.sqrt((x - ball[0]) * (x - ball[0]) + (y - ball[1]) * (y - ball[1])) for x, y in own)
    return progress, nearest


@settings(max_examples=examples(300), deadline=None)
@given(st.lists(tick, min_size=1, max_size=8))
def test_extra_metrics_match_the_per_tick_reference_exactly(ticks: list) -> None:
    xy = np.array([robots for robots, _ in ticks], dtype=np.float64)
    ball = np.array([b for _, b in ticks], dtype=np.float64)
    extra = compute_extra_metrics(xy[:, :5], xy[:, 5:], ball)
    for side in ("west", "east"):
        got = extra.values(side)
        assert got.shape == (len(ticks), 2)
        for k, (robots, b) in enumerate(ticks):
            assert tuple(got[k].tolist()) == reference(robots, b, side)  # the same bits (correctly rounded sqrt)


@settings(max_examples=examples(200), deadline=None)
@given(tick)
def test_extra_metrics_are_mirror_images_and_in_range(one: tuple) -> None:
    robots, b = one
    xy = np.array([robots], dtype=np.float64)
    ball = np.array([b], dtype=np.float64)
    mirrored = np.concatenate([xy[:, 5:], xy[:, :5]], axis=1) * [-1.0, 1.0]  # the teams swapped, x mirrored
    a = compute_extra_metrics(xy[:, :5], xy[:, 5:], ball)
    m = compute_extra_metrics(mirrored[:, :5], mirrored[:, 5:], ball * [-1.0, 1.0])
    assert np.array_equal(a.west, m.east) and np.array_equal(a.east, m.west)
    for side in ("west", "east"):
        progress, nearest = a.values(side)[0]
        assert 1.0 - math.hypot(2.82, 1.6) / GOAL_TO_GOAL_M - 1e-12 <= progress <= 1.0
        assert 0.0 <= nearest <= math.hypot(2.9, 1.6) + 1e-12


@settings(max_examples=examples(200), deadline=None)
@given(st.floats(-1.37, 1.3, allow_nan=False), st.floats(0.001, 0.05), coord_y)
def test_progress_grows_as_the_ball_moves_toward_the_opponent_goal(x: float, step: float, y: float) -> None:
    """Straight at the goal centre from anywhere on its axis, and along x on any line: the potential pays it."""
    ball = np.array([[x, 0.0], [x + step, 0.0]])
    west = ball_progress(ball, EAST_GOAL_XY)
    east = ball_progress(ball, WEST_GOAL_XY)
    assert west[1] > west[0] and east[1] < east[0]  # forward for west is backward for east
    off_axis = ball_progress(np.array([[x, y], [x + step, y]]), EAST_GOAL_XY)
    assert off_axis[1] >= off_axis[0]


def test_progress_at_the_landmarks() -> None:
    ball = np.array([EAST_GOAL_XY, WEST_GOAL_XY, (0.0, 0.0)])
    assert ball_progress(ball, EAST_GOAL_XY).tolist() == [1.0, 0.0, 0.5]
    assert ball_progress(ball, WEST_GOAL_XY).tolist() == [0.0, 1.0, 0.5]
    team = np.zeros((1, 5, 2))
    team[0, 3] = (0.3, 0.4)
    team[0, :3] = (1.0, 0.7)
    team[0, 4] = (-1.0, 0.0)
    extra = compute_extra_metrics(team, team + 5.0, np.zeros((1, 2)))
    assert extra.west[0, 1] == 0.5  # player 3 at 0.5 m is the closest of the five


def test_extra_metrics_check_their_shapes() -> None:
    with pytest.raises(ValueError, match="teams must be"):
        compute_extra_metrics(np.zeros((3, 4, 2)), np.zeros((3, 4, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="teams must be"):
        compute_extra_metrics(np.zeros((3, 5, 2)), np.zeros((3, 5, 2)), np.zeros((2, 2)))


def test_the_sets_and_their_names() -> None:
    assert PAPER12.names == METRIC_NAMES and PAPER12.is_paper
    assert EXTENDED.names == (*METRIC_NAMES, *EXTRA_METRIC_NAMES) and EXTENDED.n == 14
    assert metric_set("extended") is EXTENDED and metric_set_of_width(12) is PAPER12
    with pytest.raises(UserError, match="unknown metric set 'extnded'; did you mean 'extended'"):
        metric_set("extnded")
    with pytest.raises(ValueError, match="no metric set has 13 metrics"):
        metric_set_of_width(13)


def extended_mapping(**changes: float) -> dict[str, float]:
    return {**{name: 1.0 for name in EXTENDED.names}, **changes}


def test_weights_over_the_extended_set() -> None:
    w = Weights.from_mapping(extended_mapping(ballProgress=10.0))
    assert w.metric_set is EXTENDED and w.n == 14 and w["ballProgress"] == 10.0
    assert list(w.to_dict()) == list(EXTENDED.names)
    assert Weights.from_mapping(w.to_dict()) == w
    assert PAPER_WEIGHTS.metric_set is PAPER12 and Weights.equal(EXTENDED).vector.tolist() == [1.0] * 14


def test_bad_extended_weights_are_named() -> None:
    partial = {name: 1.0 for name in METRIC_NAMES} | {"ballProgress": 1.0}
    with pytest.raises(UserError, match=r"w: missing key 'nearestOwnDistanceToBall' \(of the extended metric set\)"):
        Weights.from_mapping(partial, source="w")
    with pytest.raises(UserError, match="unknown key 'ballProgres'; did you mean 'ballProgress'"):
        Weights.from_mapping(extended_mapping() | {"ballProgres": 1.0}, source="w")
    with pytest.raises(UserError, match="'nearestOwnDistanceToBall' must be a finite number"):
        Weights.from_mapping(extended_mapping(nearestOwnDistanceToBall=math.inf), source="w")
    with pytest.raises(ValueError, match=r"Weights need a \(12,\) or \(14,\) vector"):
        Weights(np.ones(13))


def test_a_paper12_file_is_still_the_twelve() -> None:
    """A file of the twelve names is read as it always was: twelve weights, the paper's set."""
    w = Weights.from_mapping(PAPER_WEIGHTS.to_dict())
    assert w == PAPER_WEIGHTS and w.n == 12
    with pytest.raises(UserError, match="missing key 'ballPossession'$"):
        Weights.from_mapping({k: v for k, v in PAPER_WEIGHTS.to_dict().items() if k != "ballPossession"})


@settings(max_examples=examples(50), deadline=None)
@given(st.lists(tick, min_size=1, max_size=30), st.lists(st.floats(-3, 3), min_size=14, max_size=14))
def test_scored_ticks_of_the_extended_set(ticks: list, w: list[float]) -> None:
    """The reward over the extended set is the twelve's weighted sum with the two terms added, the same in
    ``score_ticks``, ``score_few_ticks``, ``score_streams`` and ``immediate_rewards_exact``; the twelve are
    unchanged by the set."""
    xy = np.array([robots for robots, _ in ticks])
    ball = np.array([b for _, b in ticks])
    goals = np.zeros(len(ticks), dtype=np.int8)
    weights = Weights(np.array(w))
    scored = score_ticks(xy, ball, goals, weights=weights)
    paper = score_ticks(xy, ball, goals, weights=Weights(np.array(w[:12])))
    few = score_few_ticks(xy, ball, goals, weights=weights)
    (stream,) = score_streams(xy[None], ball, goals, weights=weights)
    for side in ("west", "east"):
        values = scored.values(side)
        assert values.shape == (len(ticks), 14)
        assert np.array_equal(values[:, :12], paper.values(side))
        assert np.array_equal(values[:, 12:], compute_extra_metrics(xy[:, :5], xy[:, 5:], ball).values(side))
        assert np.array_equal(scored.immediate[side], immediate_reward(values, weights))
        assert np.array_equal(few.immediate[side], scored.immediate[side])
        assert np.array_equal(stream.immediate[side], scored.immediate[side])
        exact = immediate_rewards_exact(values, weights.vector[None])[:, 0]
        assert np.array_equal(exact, scored.immediate[side])
        extra_terms = w[12] * values[:, 12] + w[13] * values[:, 13]
        np.testing.assert_allclose(scored.immediate[side], paper.immediate[side] + extra_terms, atol=1e-12)
    assert paper.extra is None and np.array_equal(paper.values("west"), paper.metrics.values("west"))


def test_values_and_weights_of_different_sets_do_not_mix() -> None:
    with pytest.raises(ValueError, match=r"metric values must have shape \(T, 14\)"):
        immediate_reward(np.zeros((3, 12)), Weights.equal(EXTENDED))
    with pytest.raises(ValueError, match=r"weight matrix must have shape \(K, 12\), got \(1, 14\)"):
        immediate_rewards_exact(np.zeros((3, 12)), np.ones((1, 14)))
