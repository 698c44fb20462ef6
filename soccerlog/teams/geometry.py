"""Geometry shared by the scripted teams: vectors as (x, y) tuples, the common targets of teams.md."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

from soccerlog.sim.exact import hypot, hypot_gt, hypot_le, hypot_lt
from soccerlog.sim.types import Observation, Vec
from soccerlog.sim.world import wrap_2pi, wrap_pi

ROBOT_RADIUS_M: Final = 0.06

__all__ = [
    "ROBOT_RADIUS_M",
    "add",
    "angle",
    "angle_between",
    "closest_index",
    "closest_rim",
    "cross",
    "dot",
    "extend",
    "i_am_closest_to",
    "kickspot",
    "norm",
    "norm_gt",
    "norm_le",
    "norm_lt",
    "polar",
    "rotate",
    "scale",
    "sub",
    "unit",
    "with_length",
    "wrap_2pi",
    "wrap_pi",
]


def add(a: Vec, b: Vec) -> Vec:
    return (a[0] + b[0], a[1] + b[1])


def sub(a: Vec, b: Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1])


def scale(a: Vec, k: float) -> Vec:
    return (a[0] * k, a[1] * k)


def norm(a: Vec) -> float:
    return hypot(a[0], a[1])


def norm_lt(a: Vec, r: float) -> bool:
    """`norm(a) < r`, the same answer, mostly without the exact hypot (`exact.hypot_order`)."""
    return hypot_lt(a[0], a[1], r)


def norm_le(a: Vec, r: float) -> bool:
    """`norm(a) <= r`, the same answer, mostly without the exact hypot."""
    return hypot_le(a[0], a[1], r)


def norm_gt(a: Vec, r: float) -> bool:
    """`norm(a) > r`, the same answer, mostly without the exact hypot."""
    return hypot_gt(a[0], a[1], r)


def unit(a: Vec) -> Vec:
    """a / |a|; the zero vector stays zero."""
    n = hypot(a[0], a[1])
    return (a[0] / n, a[1] / n) if n > 0.0 else (0.0, 0.0)


def angle(a: Vec) -> float:
    """atan2 of a vector, in (-pi, pi]."""
    return math.atan2(a[1], a[0])


def dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1]


def cross(a: Vec, b: Vec) -> float:
    """The z component of a x b (positive when b is counter-clockwise of a)."""
    return a[0] * b[1] - a[1] * b[0]


def polar(r: float, theta_rad: float) -> Vec:
    """The vector of length `r` at angle `theta_rad`."""
    return (r * math.cos(theta_rad), r * math.sin(theta_rad))


def rotate(a: Vec, rad: float) -> Vec:
    """`a` rotated counter-clockwise by `rad`.

    >>> tuple(round(v, 6) for v in rotate((1.0, 0.0), math.pi / 2))
    (0.0, 1.0)
    """
    c, s = math.cos(rad), math.sin(rad)
    return (a[0] * c - a[1] * s, a[0] * s + a[1] * c)


def with_length(a: Vec, r: float) -> Vec:
    """`a` scaled to length `r` (negative `r` points the other way); the zero vector stays zero."""
    return scale(unit(a), r)


def extend(a: Vec, d: float) -> Vec:
    """`a` made longer by `d` along itself: a mate's rim vector extended by R points at its centre."""
    n = hypot(a[0], a[1])
    return (a[0] * (n + d) / n, a[1] * (n + d) / n) if n > 0.0 else (0.0, 0.0)


def angle_between(a_rad: float, b_rad: float) -> float:
    """The unsigned angle between two directions, in [0, pi], whatever ranges they come in.

    >>> round(angle_between(0.1, 2 * math.pi - 0.1), 6)
    0.2
    """
    return abs(wrap_pi(a_rad - b_rad))


def kickspot(obs: Observation, distance_m: float = ROBOT_RADIUS_M) -> Vec:
    """The point `distance_m` behind the ball on the goal-to-ball line (relative to the robot).

    >>> from soccerlog.sim.types import Observation
    >>> o = Observation(player=0, side="west", time_s=0.0, position=(0.0, 0.0), heading_rad=0.0, ball=(0.5, 0.0),
    ...                 own_goal=(-1.37, 0.0), opp_goal=(1.37, 0.0), mates=(), opponents=(), just_scored=0,
    ...                 can_kick=False)
    >>> tuple(round(v, 3) for v in kickspot(o))
    (0.44, 0.0)
    """
    b, g = obs.ball, obs.opp_goal
    return add(b, scale(unit(sub(b, g)), distance_m))


def closest_rim(vectors: Sequence[Vec]) -> Vec | None:
    """The shortest of a list of rim vectors, or None for an empty list (the first one on a tie)."""
    best, best_d2 = None, math.inf
    for v in vectors:
        x, y = v
        d2 = x * x + y * y
        if d2 < best_d2:
            best, best_d2 = v, d2
    return best


def closest_index(vectors: Sequence[Vec], point: Vec = (0.0, 0.0)) -> int | None:
    """Index of the vector nearest to `point` (both relative to me); the first wins a tie; None if empty.

    >>> closest_index([(1.0, 0.0), (0.2, 0.0), (0.2, 0.0)])
    1
    """
    px, py = point
    best, best_d2 = None, math.inf
    for i, (x, y) in enumerate(vectors):
        d2 = (x - px) * (x - px) + (y - py) * (y - py)
        if d2 < best_d2:
            best, best_d2 = i, d2
    return best


def i_am_closest_to(obs: Observation, target: Vec, *, margin_m: float = 0.0, tie_is_mine: bool = True) -> bool:
    """Whether this robot is closest to `target` (relative) among its team.

    A mate's point is its rim vector (p + mate_rim). With `margin_m`, a mate must be closer than
    (my distance - margin_m) to take it from me; a tie goes to me unless `tie_is_mine` is false.
    """
    tx, ty = target
    mine = hypot(tx, ty) - margin_m
    for mx, my in obs.mates:  # d < mine, or d <= mine when a tie is not mine (d = hypot(tx - mx, ty - my))
        if hypot_lt(tx - mx, ty - my, mine) if tie_is_mine else hypot_le(tx - mx, ty - my, mine):
            return False
    return True
