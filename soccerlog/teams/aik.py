"""AIKHomoG (strongest; homogeneous): Hakan L. Younes's team of one attacker and a potential field.

teams.md, AIKHomoG. Every robot runs the same code. The one that counts as closest to the ball attacks:
it looks for a direction to the opponents' goal free of robots and steers round the ball to a kick
position behind it. The others follow a potential field (repelled by mates and walls, drawn to a goalie
point and two offensive posts not yet taken) and stop, facing the ball, where the field is weak.

The free-direction search follows the original's obstacle list literally, including its quirks: the
list's insertion keeps duplicates, and the search only ever tests the list's first obstacle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

import numpy as np

from soccerlog.sim.types import Command, Observation, Side, Vec, command
from soccerlog.teams.geometry import (
    ROBOT_RADIUS_M,
    add,
    angle,
    angle_between,
    cross,
    dot,
    extend,
    norm,
    norm_lt,
    polar,
    sub,
    with_length,
)

FIELD_WIDTH_M: Final = 1.525
FIELD_LENGTH_M: Final = 2.74
GOAL_WIDTH_M: Final = 0.5
MARGIN_M: Final = 0.02
RANGE_M: Final = 0.3
TEAMMATE_G: Final = 1.0
WALL_G: Final = 1.0
GOALIE_G: Final = 2.0
FORCE_LIMIT: Final = 1.0
R: Final = ROBOT_RADIUS_M
GOALIE_X_M: Final = FIELD_LENGTH_M / 2 - R  # 1.31 (west: -1.31)
OFFENSIVE_X_M: Final = 4.0 * FIELD_LENGTH_M / 10.0  # 1.096 (west attacks east: +1.096)
OFFENSIVE_Y_M: Final = GOAL_WIDTH_M / 2 + R  # 0.31
FIELD_SPEED: Final = 0.5
AIM_LIMIT_RAD: Final = math.pi / 6
KICK_ALIGN_RAD: Final = math.pi / 12
KICK_BEHIND_M: Final = R / math.sqrt(2.0)


def _vec_angle(v: Vec, u: Vec) -> float:
    """The angle between two vectors in [0, pi]; NaN if either is zero (as the original's acos)."""
    n = norm(v) * norm(u)
    if n == 0.0:
        return math.nan
    return math.acos(max(-1.0, min(1.0, dot(v, u) / n)))


class _Obstacle:
    """An obstacle as a left and a right angle (identity matters: the list removes by identity)."""

    __slots__ = ("left", "right")

    def __init__(self, left: float, right: float) -> None:
        self.left, self.right = left, right

    @classmethod
    def around(cls, g: Vec, p: Vec, *, r: float, own_r: float) -> _Obstacle:
        """The angular interval robot `p` (centre, relative) blocks on the way toward `g`."""
        cp = cross(g, p)
        d = own_r + r + MARGIN_M
        pr, pt, gt = norm(p), angle(p), angle(g)
        near = pr <= d
        if cp >= 0.0:
            t = pt - 1.1 * math.pi / 2.0 if near else gt - math.pi / 2.0
        else:
            t = pt + 1.1 * math.pi / 2.0 if near else gt + math.pi / 2.0
        v1 = polar(d, t)
        if not near:
            v1 = add(v1, p)
        t = (pt + 1.1 * math.pi / 2.0 if cp >= 0 else pt - 1.1 * math.pi / 2.0) if near else gt + math.pi
        v2 = polar(d, t)
        if not near:
            v2 = add(v2, p)
        if cp >= 0.0:
            return cls(angle(v2), angle(v1))
        return cls(angle(v1), angle(v2))

    def obscures(self, alpha: float) -> bool:
        left, right = self.left, self.right
        if left * right < 0.0:
            if left > 0.0:
                return left > alpha > right
            return left > alpha or alpha > right
        if left > right:
            return left > alpha > right
        return left > alpha or alpha > right

    def compare(self, o: _Obstacle) -> int:
        if self.obscures(o.left) or self.obscures(o.right) or o.obscures(self.left) or o.obscures(self.right):
            return 0
        return 1 if angle_between(self.left, o.right) < angle_between(self.right, o.left) else -1

    def merge(self, o: _Obstacle) -> None:
        if o.obscures(self.left):
            self.left = o.left
        if o.obscures(self.right):
            self.right = o.right


def _add_obstacle(obstacles: list[_Obstacle], o: _Obstacle) -> None:
    """The original ObstacleList.add, literally (it may leave duplicates in the list)."""
    if not obstacles:
        obstacles.append(o)
        return
    for i in range(len(obstacles) - 1, -1, -1):
        tmp = obstacles[i]
        c = o.compare(tmp)
        if c < 0:
            obstacles.insert(i + 1, tmp)
            if i == 0:
                obstacles[0] = o
        elif c > 0:
            obstacles.insert(i + 1, o)
            break
        else:
            tmp.merge(o)
            if i > 0:
                obstacles.remove(tmp)  # the first occurrence, by identity
                o = tmp


def free_direction(o: Observation, goal: Vec, range_m: float) -> float:
    """A heading toward `goal` (relative) that no robot blocks, as the original searched for one."""
    obstacles: list[_Obstacle] = []
    goal_r = norm(goal)
    for group in (o.opponents, o.mates):
        for rim in group:
            c = extend(rim, R)  # the other robot's centre
            cr = norm(c)
            if cr < 2 * R + MARGIN_M or (cr < range_m and cr < goal_r + R and norm_lt(sub(goal, c), goal_r)):
                _add_obstacle(obstacles, _Obstacle.around(goal, c, r=R, own_r=R))
    direction = angle(goal)
    if obstacles and _Obstacle(obstacles[0].left, obstacles[-1].right).obscures(direction):
        first = obstacles[0]  # quirk: the loop over the list only ever looks at its first element
        if first.obscures(direction):
            if angle_between(direction, first.left) < angle_between(first.right, direction):
                direction = first.left
            else:
                direction = first.right
    return direction


class AIKHomoG:
    """teams.md, AIKHomoG; the role points are fixed by side at reset."""

    name = "aik"

    def reset(self, side: Side, rng: np.random.Generator) -> None:
        west = side == "west"
        self._behind_sign = -1.0 if west else 1.0  # the original's `side`
        self._forward = 0.0 if west else math.pi
        self._goalie_x = -GOALIE_X_M if west else GOALIE_X_M
        off_x = OFFENSIVE_X_M if west else -OFFENSIVE_X_M
        self._offensive = ((off_x, OFFENSIVE_Y_M), (off_x, -OFFENSIVE_Y_M))

    def act(self, observations: Sequence[Observation]) -> list[Command]:
        return [self.decide(o) for o in observations]

    # ----------------------------------------------------------------------------------- roles
    def is_behind(self, x1: float, x2: float) -> bool:
        """x1 lies on my own side of x2 (toward my goal)."""
        return x1 < x2 if self._behind_sign < 0 else x2 < x1

    def is_attacker(self, o: Observation) -> bool:
        b = o.ball
        dist_b = norm(b)
        for rim in o.mates:
            m = extend(rim, R)
            diff = norm(sub(b, m))
            if self.is_behind(m[0], b[0]) and self.is_behind(b[0], 0.0) and diff < RANGE_M:
                return False
            if dist_b >= RANGE_M and diff + MARGIN_M < dist_b:
                return False
        return True

    def decide(self, o: Observation) -> Command:
        if not self.is_attacker(o):
            f = self.force(o)
            if norm_lt(f, FORCE_LIMIT):
                return command(angle(o.ball), 0.0, kick=False)
            return command(free_direction(o, f, RANGE_M), FIELD_SPEED, kick=False)
        return self.attack(o)

    def attack(self, o: Observation) -> Command:
        b, g = o.ball, o.opp_goal
        free_goal = polar(norm(g), free_direction(o, g, norm(g)))
        aim = g if angle_between(angle(free_goal), self._forward) > AIM_LIMIT_RAD else free_goal
        if not o.can_kick:
            target = kick_position(b, aim)
            return command(free_direction(o, target, RANGE_M), 1.0, kick=False)
        if angle_between(angle(free_goal), angle(b)) > KICK_ALIGN_RAD:
            return command(-angle(free_goal), 1.0, kick=False)  # quirk: minus the free-goal angle
        return command(angle(kick_position(b, free_goal)), 1.0, kick=True)

    def force(self, o: Observation) -> Vec:
        """The potential field at my position; the zero vector when I hold a role point."""
        px, py = o.position
        f = (0.0, 0.0)
        for rim in o.mates:
            c = extend(rim, R)
            f = add(f, with_length(c, -TEAMMATE_G / dot(c, c)))
        r1, r2 = FIELD_WIDTH_M / 2 - py, FIELD_WIDTH_M / 2 + py
        f = add(f, (0.0, WALL_G / (r2 * r2) - WALL_G / (r1 * r1)))
        r1, r2 = FIELD_LENGTH_M / 2 - px, FIELD_LENGTH_M / 2 + px
        f = add(f, (WALL_G / (r2 * r2) - WALL_G / (r1 * r1), 0.0))
        gp = (self._goalie_x - px, -py)
        gpb = sub(o.ball, gp)  # the ball seen from the goalie line's centre
        k = (-1.0 if gpb[1] < 0.0 else 1.0) if self.is_behind(gpb[0], 0.0) else math.sin(angle(gpb))
        gp = (self._goalie_x - px, k * GOAL_WIDTH_M / 2 - py)
        if norm_lt(gp, MARGIN_M):
            return (0.0, 0.0)
        if not any(norm_lt(sub(extend(rim, R), gp), MARGIN_M) for rim in o.mates):
            f = add(f, with_length(gp, GOALIE_G / dot(gp, gp)))
        for role in self._offensive:
            rp = (role[0] - px, role[1] - py)
            if norm_lt(rp, MARGIN_M):
                return (0.0, 0.0)
            if not any(norm_lt(sub(extend(rim, R), rp), MARGIN_M) for rim in o.mates):
                f = add(f, with_length(rp, GOALIE_G / dot(rp, rp)))
        return f


def kick_position(ball: Vec, target: Vec) -> Vec:
    """The point R/sqrt(2) behind the ball as seen from `target`, turned tangentially so that I pass
    round the ball rather than through it."""
    v = sub(target, ball)
    alpha = angle(v) + math.pi
    v = polar(KICK_BEHIND_M, alpha)
    between = _vec_angle(ball, v)
    if between < math.pi / 2.0:
        turn = math.pi / 2.0 - between
        v = polar(KICK_BEHIND_M, angle(v) + (turn if cross(ball, v) > 0.0 else -turn))
    return add(v, ball)
