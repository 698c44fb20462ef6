"""SchemaDemo: the behind-the-ball switch, the goalie's fall-back, swirling round the ball, mate avoidance."""

from __future__ import annotations

import math

from soccerlog.teams.schemademo import avoid_mates, behind_ball, decide, swirl
from tests.teams.obs import heading_to, make_obs, same_angle

FAR = ((-1.2, 0.7), (1.2, 0.7), (1.2, -0.7), (-1.2, -0.7))  # mates far away (beyond 1.0 from the centre area)


def test_behind_the_ball_means_the_ball_is_goalward_by_3_cm():
    assert behind_ball(make_obs((0.0, 0.0), (0.05, 0.3), mates=FAR))
    assert not behind_ball(make_obs((0.0, 0.0), (0.02, 0.3), mates=FAR))
    assert not behind_ball(make_obs((0.0, 0.0), (-0.05, 0.0), mates=FAR))
    assert behind_ball(make_obs((0.0, 0.0), (-0.05, 0.0), side="east", mates=FAR))


def test_forward_behind_the_ball_heads_for_the_sweet_spot_at_full_speed():
    me, ball = (0.0, 0.0), (0.4, 0.2)
    cmd = decide(make_obs(me, ball, player=2, mates=FAR))
    gx = 1.37
    d = math.hypot(ball[0] - gx, ball[1])
    spot = (ball[0] + 0.06 * (ball[0] - gx) / d, ball[1] + 0.06 * ball[1] / d)
    assert same_angle(cmd.heading_rad, heading_to(me, spot))
    assert cmd.speed == 1.0


def test_goalie_behind_the_ball_is_drawn_to_the_ball_and_back_to_its_goal():
    me, ball = (-0.8, 0.0), (-0.4, 0.0)
    cmd = decide(make_obs(me, ball, player=0, mates=FAR))
    # attract(B) = (1, 0); attract_own_goal = 1.2 * (-1, 0): the sum points home with length 0.2
    assert same_angle(cmd.heading_rad, math.pi)
    assert math.isclose(cmd.speed, 0.2)


def test_goalie_within_0_2_of_its_goal_only_follows_the_ball():
    me, ball = (-1.25, 0.0), (-0.9, 0.3)
    cmd = decide(make_obs(me, ball, player=0, mates=FAR))
    assert same_angle(cmd.heading_rad, heading_to(me, ball))


def test_in_front_of_the_ball_it_swirls_round_it_toward_the_halfway_point():
    me, ball = (0.3, 0.02), (0.2, 0.0)  # not behind the ball (it is west of me), close to it
    o = make_obs(me, ball, player=3, mates=FAR)
    s = swirl(o)
    assert math.hypot(*s) > 0.0
    # the swirl is perpendicular to the ball direction
    assert abs(s[0] * o.ball[0] + s[1] * o.ball[1]) < 1e-9
    cmd = decide(o)
    half = ((-1.37 + 0.2) / 2, 0.0)
    # the sum turns the robot round the ball: neither straight to the ball nor straight to the halfway point
    assert not same_angle(cmd.heading_rad, heading_to(me, ball), 0.05)
    assert not same_angle(cmd.heading_rad, heading_to(me, half), 0.05)


def test_no_swirl_far_from_the_ball():
    assert swirl(make_obs((0.9, 0.0), (0.2, 0.0), mates=FAR)) == (0.0, 0.0)


def test_a_mate_closer_than_0_16_repels_without_limit():
    me = (0.0, 0.0)
    mates = ((0.0, 0.2), (1.2, 0.7), (1.2, -0.7), (-1.2, -0.7))  # rim 0.14 north
    v = avoid_mates(make_obs(me, (0.5, 0.0), mates=mates))
    assert v[1] < -1e13
    cmd = decide(make_obs(me, (0.5, 0.0), player=1, mates=mates))
    assert same_angle(cmd.heading_rad, -math.pi / 2, 1e-6)


def test_moderate_repulsion_is_linear_in_rim_distance():
    me = (0.0, 0.0)
    mates = ((0.0, 0.64), (1.6, 0.7), (1.6, -0.7), (-1.6, -0.7))  # rim 0.58: (1 - 0.58) / 0.84 = 0.5
    v = avoid_mates(make_obs(me, (0.5, 0.0), mates=mates))
    assert math.isclose(v[1], -0.5, abs_tol=1e-9)


def test_kicks_whenever_it_can():
    assert decide(make_obs((0.0, 0.0), (-0.06, 0.0), player=1, mates=FAR, can_kick=True)).kick
    assert not decide(make_obs((0.0, 0.0), (0.06, 0.0), player=1, mates=FAR, can_kick=False)).kick
