"""SchemaDemo (moderate; the GA's training opponent): a weighted sum of motor schemas (Clay).

teams.md, SchemaDemo. Each robot sums a few vectors, heads along the sum at a speed of its length
(capped at 1) and kicks whenever it can. Which sum depends on one perceptual bit, "behind the ball".
"""

from __future__ import annotations

import math
from typing import Final

from soccerlog.sim.types import Command, Observation, Vec, command
from soccerlog.teams.base import Memoryless
from soccerlog.teams.geometry import add, angle, kickspot, norm, norm_gt, rotate, scale, unit, with_length, wrap_pi

BEHIND_MIN_X_M: Final = 0.03
AVOID_SAFETY_M: Final = 0.16  # RADIUS + 0.1: inside it a repulsion "infinitely" strong
AVOID_SPHERE_M: Final = 1.0  # beyond it no repulsion
AVOID_HUGE: Final = 1e14
SWIRL_RANGE_M: Final = 0.5
OWN_GOAL_DEAD_M: Final = 0.2
OWN_GOAL_ZONE_M: Final = 0.3

W_AVOID: Final = 0.8
W_SWIRL: Final = 1.2
W_HALFWAY: Final = 1.0
W_GOALIE_BALL: Final = 1.0
W_GOALIE_BACK: Final = 1.2
W_SWEET_SPOT: Final = 1.0


class SchemaDemo(Memoryless):
    """#0 falls back toward its goal when behind the ball; #1..#4 go for the ball's sweet spot."""

    name = "schemademo"

    def decide(self, o: Observation) -> Command:
        return decide(o)


def behind_ball(o: Observation) -> bool:
    """The ball lies toward the opponents' goal from me in x, by at least 3 cm."""
    bx, gx = o.ball[0], o.opp_goal[0]
    return (bx > 0.0) == (gx > 0.0) and abs(bx) >= BEHIND_MIN_X_M


def avoid_mates(o: Observation) -> Vec:
    """Repulsion from teammates; a sum longer than 1 is cut to the largest single magnitude."""
    total = (0.0, 0.0)
    largest = 0.0
    for m in o.mates:
        r = norm(m)
        if r < AVOID_SAFETY_M:
            mag = AVOID_HUGE
        elif r < AVOID_SPHERE_M:
            mag = (AVOID_SPHERE_M - r) / (AVOID_SPHERE_M - AVOID_SAFETY_M)
        else:
            continue
        total = add(total, with_length(m, -mag))
        largest = max(largest, mag)
    if norm_gt(total, 1.0):
        total = with_length(total, largest)
    return total


def attract(v: Vec) -> Vec:
    return unit(v)


def attract_own_goal(o: Observation) -> Vec:
    d = norm(o.own_goal)
    if d < OWN_GOAL_DEAD_M:
        return (0.0, 0.0)
    mag = (d - OWN_GOAL_DEAD_M) / (OWN_GOAL_ZONE_M - OWN_GOAL_DEAD_M) if d < OWN_GOAL_ZONE_M else 1.0
    return with_length(o.own_goal, mag)


def halfway(o: Observation) -> Vec:
    return scale(add(o.own_goal, o.ball), 0.5)


def swirl(o: Observation) -> Vec:
    """Circle round the ball on the side away from the reference (halfway to the own goal)."""
    b = o.ball
    dist = norm(b)
    a = -wrap_pi(angle(b) - angle(halfway(o)))
    if abs(a) >= math.pi / 2 or dist >= SWIRL_RANGE_M:
        return (0.0, 0.0)
    mag = (SWIRL_RANGE_M - dist) / SWIRL_RANGE_M
    return with_length(rotate(b, -math.pi / 2 if a < 0 else math.pi / 2), mag)


def steering(o: Observation) -> Vec:
    if not behind_ball(o):
        return add(add(scale(avoid_mates(o), W_AVOID), scale(swirl(o), W_SWIRL)), scale(attract(halfway(o)), W_HALFWAY))
    if o.player == 0:
        return add(scale(attract(o.ball), W_GOALIE_BALL), scale(attract_own_goal(o), W_GOALIE_BACK))
    return add(scale(avoid_mates(o), W_AVOID), scale(attract(kickspot(o)), W_SWEET_SPOT))


def decide(o: Observation) -> Command:
    v = steering(o)
    return command(angle(v), min(norm(v), 1.0), kick=o.can_kick)
