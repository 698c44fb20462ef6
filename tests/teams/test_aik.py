"""AIKHomoG: who attacks, the potential field of the others, the free-direction search, the kick."""

from __future__ import annotations

import math

import numpy as np

from soccerlog.teams.aik import AIKHomoG, _add_obstacle, _Obstacle, free_direction, kick_position
from tests.teams.obs import heading_to, make_obs, same_angle

FAR = ((-1.25, 0.5), (-0.6, 0.6), (0.6, 0.6), (-0.6, -0.6))


def team(side="west"):
    t = AIKHomoG()
    t.reset(side, np.random.default_rng(0))
    return t


def test_the_robot_nearest_the_ball_attacks_and_the_others_do_not():
    t = team()
    me = (0.0, 0.0)
    assert t.is_attacker(make_obs(me, (0.4, 0.0), mates=FAR))
    # a mate more than 0.02 nearer a ball at least 0.3 away takes the attack
    assert not t.is_attacker(make_obs(me, (0.4, 0.0), mates=((0.45, 0.2),) + FAR[1:]))


def test_a_mate_behind_the_ball_takes_it_from_me_when_i_am_in_front_of_it():
    t = team()
    me, ball = (0.2, 0.0), (0.1, 0.0)  # I am goalward of the ball (ahead of it), 0.1 away
    mate_behind = (-0.05, 0.1)  # behind the ball, within 0.3 of it, but further than me
    assert not t.is_attacker(make_obs(me, ball, mates=(mate_behind,) + FAR[1:]))
    assert t.is_attacker(make_obs((-0.2, 0.0), ball, mates=((0.5, 0.2),) + FAR[1:]))


def test_a_robot_on_a_role_point_stops_facing_the_ball():
    t = team()
    me = (1.096, 0.31)  # offensive post, west team
    o = make_obs(me, (-0.5, 0.0), mates=((-0.6, -0.4),) + FAR[1:])
    assert t.force(o) == (0.0, 0.0)
    cmd = t.decide(o)
    assert cmd.speed == 0.0
    assert same_angle(cmd.heading_rad, heading_to(me, (-0.5, 0.0)))


def test_a_field_player_is_drawn_toward_a_free_role_point_at_half_speed():
    t = team()
    me = (0.9, 0.45)  # near the north offensive post, away from the ball
    mates = ((-1.31, 0.0), (0.0, -0.6), (-0.6, 0.6), (1.096, -0.31))  # goalie point and south post taken
    o = make_obs(me, (-0.5, 0.0), mates=mates)
    f = t.force(o)
    assert math.hypot(*f) >= 1.0
    cmd = t.decide(o)
    assert cmd.speed == 0.5
    # toward the north post (1.096, 0.31): east-south-east
    assert -math.pi / 2 < cmd.heading_rad < 0.0


def test_goalie_point_follows_the_ball_angle_seen_from_the_goal_line():
    t = team()
    me = (-1.31, 0.0)
    # a mate-free field near my own goal: the goalie point is at y = 0.25 sin(angle of the ball from (-1.31, 0))
    o = make_obs(me, (-1.0, 0.31), mates=FAR)
    f = t.force(o)
    # the target y is 0.25 * sin(45 deg) ~ 0.177 > 0: the field pulls north
    assert f[1] > 0.0


def test_free_direction_is_the_goal_when_nothing_is_in_the_way():
    o = make_obs((0.0, 0.0), (0.1, 0.0), mates=FAR)
    assert same_angle(free_direction(o, o.opp_goal, 1.37), 0.0)


BEHIND = ((-1.25, 0.5), (-0.6, 0.6), (-0.9, -0.6), (-0.6, -0.6))  # no mate between me and their goal


def test_free_direction_turns_past_an_opponent_in_the_way():
    o = make_obs((0.0, 0.0), (0.1, 0.0), mates=BEHIND, opponents=[(0.2, 0.01)])
    d = free_direction(o, o.opp_goal, 1.37)
    # the opponent just north of my line to the goal: pass it on its nearer (north) edge
    assert 0.1 < d < 0.3


def test_free_direction_only_ever_tests_the_first_obstacle_of_its_list():
    # a mate further up the field makes the first obstacle; the opponent in the way is then never looked at
    o = make_obs((0.0, 0.0), (0.1, 0.0), mates=((0.6, 0.6),) + BEHIND[1:], opponents=[(0.2, 0.01)])
    assert same_angle(free_direction(o, o.opp_goal, 1.37), 0.0)


def test_the_obstacle_list_keeps_its_quirks():
    # two disjoint obstacles added right to left: the second lands in front and the first is duplicated
    a, b = _Obstacle(0.5, 0.3), _Obstacle(-0.3, -0.5)
    obstacles: list[_Obstacle] = []
    _add_obstacle(obstacles, a)
    _add_obstacle(obstacles, b)
    _add_obstacle(obstacles, _Obstacle(1.2, 1.0))
    assert len(obstacles) >= 3
    assert obstacles.count(a) >= 1


def test_kick_position_is_behind_the_ball_from_the_target():
    # ball straight ahead, target straight beyond: the point R/sqrt(2) behind the ball, turned tangentially
    p = kick_position((0.2, 0.0), (1.0, 0.0))
    assert math.isclose(math.hypot(p[0] - 0.2, p[1]), 0.06 / math.sqrt(2))
    # robot in front of the ball (target behind me): the point is turned to the side to pass round
    q = kick_position((0.2, 0.0), (-1.0, 0.0))
    assert abs(q[1]) > 1e-6


def test_attacker_kicks_when_the_ball_lines_up_with_the_free_goal_direction():
    t = team()
    me = (0.5, 0.0)
    cmd = t.decide(make_obs(me, (0.56, 0.0), mates=FAR, can_kick=True))
    assert cmd.kick and cmd.speed == 1.0


def test_attacker_that_can_kick_but_is_not_lined_up_steers_at_minus_the_goal_angle():
    t = team()
    me = (0.5, 0.3)
    o = make_obs(me, (0.5, 0.36), mates=FAR, can_kick=True)  # ball north of me, goal to the south-east
    cmd = t.decide(o)
    goal_angle = math.atan2(o.opp_goal[1], o.opp_goal[0])
    assert not cmd.kick
    assert same_angle(cmd.heading_rad, -goal_angle)


def test_east_team_attacks_west():
    t = team("east")
    me = (-0.5, 0.0)
    east_mates = tuple((-x, y) for x, y in FAR)
    cmd = t.decide(make_obs(me, (-0.56, 0.0), side="east", mates=east_mates, heading=math.pi, can_kick=True))
    assert cmd.kick
