"""Hand-made observations for team unit tests: give global positions, get what the robot would sense."""

from __future__ import annotations

import math
from collections.abc import Sequence

from soccerlog.sim.types import Observation, Side, Vec

R = 0.06
HALF_LENGTH = 1.37


def rim(me: Vec, other: Vec) -> Vec:
    """The vector from `me` to the nearest point of the rim of the robot centred at `other`."""
    dx, dy = other[0] - me[0], other[1] - me[1]
    d = math.hypot(dx, dy)
    return (dx * (d - R) / d, dy * (d - R) / d)


def make_obs(
    me: Vec,
    ball: Vec,
    *,
    player: int = 1,
    side: Side = "west",
    mates: Sequence[Vec] = ((-1.2, 0.0), (-0.5, 0.6), (-0.5, -0.6), (-0.9, 0.6)),
    opponents: Sequence[Vec] = (),
    heading: float = 0.0,
    can_kick: bool = False,
    time_s: float = 10.0,
) -> Observation:
    """An observation of player `player` at global `me`, with the ball and the other robots at global
    positions (mates: the other four, in player order; opponents: any number, in player order)."""
    own_x = -HALF_LENGTH if side == "west" else HALF_LENGTH
    return Observation(
        player=player,
        side=side,
        time_s=time_s,
        position=me,
        heading_rad=heading,
        ball=(ball[0] - me[0], ball[1] - me[1]),
        own_goal=(own_x - me[0], -me[1]),
        opp_goal=(-own_x - me[0], -me[1]),
        mates=tuple(rim(me, m) for m in mates),
        opponents=tuple(rim(me, o) for o in opponents),
        just_scored=0,
        can_kick=can_kick,
    )


def heading_to(me: Vec, target: Vec) -> float:
    return math.atan2(target[1] - me[1], target[0] - me[0])


def same_angle(a: float, b: float, tol: float = 1e-6) -> bool:
    d = math.fmod(a - b, 2 * math.pi)
    return min(abs(d), 2 * math.pi - abs(d)) < tol
