"""BrianTeam (weak, homogeneous, no goalie): dribble and shoot when lined up, go round the ball, get open."""

from __future__ import annotations

import math
from typing import Final

from soccerlog.sim.types import Command, Observation, Vec, command
from soccerlog.teams.base import Memoryless
from soccerlog.teams.geometry import (
    add,
    angle,
    closest_rim,
    i_am_closest_to,
    norm_le,
    norm_lt,
    scale,
    sub,
    wrap_pi,
)

POST_Y_M: Final = 0.21
CLOSE_M: Final = 0.12
CLOSEST_MARGIN_M: Final = 0.05
BEHIND_X_M: Final = 0.08
ROUND_RAD: Final = math.pi / 3.0


def _in_sector(direction: Vec, a: Vec, b: Vec) -> bool:
    """Whether the angle of `direction` lies between the angles of `a` and `b` (relative, wrapped)."""
    ref = angle(direction)
    da, db = wrap_pi(angle(a) - ref), wrap_pi(angle(b) - ref)
    return min(da, db) <= 0.0 <= max(da, db)


class BrianTeam(Memoryless):
    """teams.md, BrianTeam; every robot runs the same decision."""

    name = "brian"

    def decide(self, o: Observation) -> Command:
        b, g, (px, py) = o.ball, o.opp_goal, o.position
        east = o.side == "east"
        close = norm_le(b, CLOSE_M)
        ahead = b[0] < 0.0 if east else b[0] > 0.0
        # behind_ball = ahead and in the post sector; the sector test only where have_ball can hold
        have_ball = close and ahead and _in_sector(b, add(g, (0.0, POST_Y_M)), add(g, (0.0, -POST_Y_M)))
        if have_ball:
            to_ball = angle(b)
            clear_shot = have_ball  # the same post-sector test as behind_ball, already passed
            # quirk: the egocentric goal vector minus twice... |G - 2p| mixes frames, as the original.
            if clear_shot and norm_lt(sub(g, (2.0 * px, 2.0 * py)), 0.3):
                return command(to_ball, 1.0, kick=o.can_kick)
            deep = px > 1.0 if east else px < -1.0
            return command(to_ball, 1.0, kick=deep and o.can_kick)
        if i_am_closest_to(o, b, margin_m=CLOSEST_MARGIN_M):
            target = add(b, (BEHIND_X_M if east else -BEHIND_X_M, 0.0))
            heading = angle(target)
            if close:
                heading += ROUND_RAD if (py > 0.1) != east else -ROUND_RAD
            return command(heading, 1.0, kick=False)
        in_their_half = px < 0.0 if east else px > 0.0
        if in_their_half and i_am_closest_to(o, o.own_goal, margin_m=CLOSEST_MARGIN_M):
            return command(angle((-px, -py)), 1.0, kick=False)
        opp = closest_rim(o.opponents)
        if opp is not None and norm_lt(opp, CLOSE_M):
            return command(angle(scale(opp, -1.0)), 1.0, kick=False)
        mate = closest_rim(o.mates)
        if mate is not None and norm_lt(mate, 2.0 * CLOSE_M):
            return command(angle(scale(mate, -1.0)), 1.0, kick=False)
        return command(angle(b), 1.0, kick=False)  # head to the ball
