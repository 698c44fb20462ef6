"""Geometry shared by the scripted teams: vectors as (x, y) tuples, the common targets of teams.md."""

from __future__ import annotations

import math
from collections.abc import Sequence

from soccerlog.sim.types import Observation, Vec
from soccerlog.sim.world import wrap_2pi, wrap_pi

ROBOT_RADIUS_M = 0.06

__all__ = [
    "ROBOT_RADIUS_M",
    "add",
    "angle",
    "closest_rim",
    "i_am_closest_to",
    "kickspot",
    "norm",
    "scale",
    "sub",
    "unit",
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
    return math.hypot(a[0], a[1])


def unit(a: Vec) -> Vec:
    """a / |a|; the zero vector stays zero."""
    n = math.hypot(a[0], a[1])
    return (a[0] / n, a[1] / n) if n > 0.0 else (0.0, 0.0)


def angle(a: Vec) -> float:
    """atan2 of a vector, in (-pi, pi]."""
    return math.atan2(a[1], a[0])


def kickspot(obs: Observation, distance_m: float = ROBOT_RADIUS_M) -> Vec:
    """The point `distance_m` behind the ball on the goal-to-ball line (relative to the robot).

    >>> from soccerlog.sim.types import Observation
    >>> o = Observation(0, "west", 0.0, (0.0, 0.0), 0.0, (0.5, 0.0), (-1.37, 0.0), (1.37, 0.0), (), (), 0, False)
    >>> tuple(round(v, 3) for v in kickspot(o))
    (0.44, 0.0)
    """
    b, g = obs.ball, obs.opp_goal
    return add(b, scale(unit(sub(b, g)), distance_m))


def closest_rim(vectors: Sequence[Vec]) -> Vec | None:
    """The shortest of a list of rim vectors, or None for an empty list."""
    return min(vectors, key=norm, default=None)


def i_am_closest_to(obs: Observation, target: Vec, margin_m: float = 0.0, tie_is_mine: bool = True) -> bool:
    """Whether this robot is closest to `target` (relative) among its team.

    A mate's point is its rim vector (p + mate_rim). With `margin_m`, a mate must be closer than
    (my distance - margin_m) to take it from me; a tie goes to me unless `tie_is_mine` is false.
    """
    mine = norm(target) - margin_m
    for m in obs.mates:
        d = norm(sub(target, m))
        if d < mine or (d == mine and not tie_is_mine):
            return False
    return True
