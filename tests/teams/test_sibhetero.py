"""SibHeteroG: the cherry picker, the goal-hugging goalie, and no kicks deep in its own half."""

from __future__ import annotations

import pytest

from soccerlog.teams.sibhetero import SibHeteroG, decide
from tests.teams.obs import heading_to, make_obs, same_angle

FAR_MATES = ((-1.2, 0.0), (-0.6, 0.6), (0.6, 0.6), (-0.6, -0.6))


@pytest.mark.parametrize(
    ("side", "me", "cherry"), [("west", (-0.6, 0.4), (-0.2, 0.0)), ("east", (0.6, -0.4), (0.2, 0.0))]
)
def test_cherry_picker_waits_at_its_point_when_the_ball_is_far(side, me, cherry):
    o = make_obs(me, (0.9 if side == "east" else -0.9, -0.5), player=1, side=side, mates=FAR_MATES)
    assert same_angle(decide(o).heading_rad, heading_to(me, cherry))


def test_cherry_picker_far_from_the_centre_goes_back_even_with_the_ball_near():
    me = (0.5, 0.0)  # |p| > 0.30
    o = make_obs(me, (0.6, 0.0), player=1, mates=FAR_MATES)
    assert same_angle(decide(o).heading_rad, heading_to(me, (-0.2, 0.0)))


def test_cherry_picker_near_the_centre_goes_for_the_kickspot_of_a_near_ball():
    me, ball = (-0.2, 0.0), (0.0, 0.1)
    o = make_obs(me, ball, player=1, mates=FAR_MATES)
    # kickspot: 0.06 behind the ball on the line from their goal through the ball
    gx, gy = 1.37, 0.0
    d = ((ball[0] - gx) ** 2 + (ball[1] - gy) ** 2) ** 0.5
    kick = (ball[0] + 0.06 * (ball[0] - gx) / d, ball[1] + 0.06 * (ball[1] - gy) / d)
    assert same_angle(decide(o).heading_rad, heading_to(me, kick))


@pytest.mark.parametrize(
    ("side", "x", "kicks"),
    [("west", -0.9, False), ("west", -0.6, True), ("east", 0.9, False), ("east", 0.6, True)],
)
def test_field_robots_never_kick_deep_in_their_own_half(side, x, kicks):
    for player in (1, 2, 3, 4):
        o = make_obs((x, 0.0), (x + 0.06, 0.0), player=player, side=side, mates=FAR_MATES, can_kick=True)
        assert decide(o).kick is kicks


def test_goalie_kicks_anywhere_and_nobody_kicks_without_can_kick():
    keeper_mates = FAR_MATES[1:] + ((0.0, 0.0),)
    assert decide(make_obs((-1.2, 0.0), (-1.14, 0.0), player=0, mates=keeper_mates, can_kick=True)).kick
    assert not decide(make_obs((0.5, 0.0), (0.56, 0.0), player=3, mates=FAR_MATES, can_kick=False)).kick


def test_goalie_hugs_the_goal_line_level_with_a_far_ball():
    me = (-1.25, 0.1)
    o = make_obs(me, (0.5, 0.15), player=0, mates=FAR_MATES[1:] + ((0.0, 0.0),))
    assert same_angle(decide(o).heading_rad, heading_to(me, (-1.37, 0.15)))


def test_goalie_beyond_0_2_on_the_ball_side_heads_straight_for_its_goal_line():
    me = (-1.25, 0.3)  # p.y > 0.2 and B.y > 0: the relative y of the target is 0
    o = make_obs(me, (0.5, 0.4), player=0, mates=FAR_MATES[1:] + ((0.0, 0.0),))
    assert same_angle(decide(o).heading_rad, heading_to(me, (-1.37, 0.3)))


def test_wings_take_their_north_and_south_spots_behind_a_far_ball():
    ball = (0.3, 0.0)
    back = (ball[0] - 0.30, 0.0)  # backspot: 0.30 behind the ball (their goal straight east)
    for player, dy in ((2, 0.38125), (4, -0.38125)):
        me = (-0.8, 0.0)
        o = make_obs(me, ball, player=player, mates=FAR_MATES)
        assert same_angle(decide(o).heading_rad, heading_to(me, (back[0], dy)))


def test_a_mate_within_0_12_sends_1_2_4_away_but_not_the_lead_forward():
    me = (0.0, 0.0)
    mates = ((-1.2, 0.0), (0.0, 0.17), (0.6, 0.6), (-0.6, -0.6))  # rim 0.11 north
    for player, away in ((1, True), (2, True), (4, True), (3, False)):
        cmd = decide(make_obs(me, (0.1, -0.02), player=player, mates=mates))
        assert same_angle(cmd.heading_rad, -1.5707963267948966) is away


def test_team_speed_is_always_full():
    team = SibHeteroG()
    obs = [make_obs((-0.3 * p, 0.1 * p), (0.2, 0.1), player=p, mates=FAR_MATES) for p in range(5)]
    assert all(c.speed == 1.0 for c in team.act(obs))
