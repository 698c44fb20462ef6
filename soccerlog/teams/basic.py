"""BasicTeam (weak): go to a spot by role, kick whenever possible, keep away from the nearest mate."""

from __future__ import annotations

from typing import Final

from soccerlog.sim.types import Command, Observation, command
from soccerlog.teams.base import Memoryless
from soccerlog.teams.geometry import add, angle, closest_rim, kickspot, norm, norm_lt, scale

BACKSPOT_M: Final = 0.30
SPOT_OFFSET_Y_M: Final = 0.70
AVOID_M: Final = 0.30


class BasicTeam(Memoryless):
    """teams.md, BasicTeam: #0 keeper, #1 back, #2/#4 north/south wings, #3 lead forward."""

    name = "basic"

    def decide(self, o: Observation) -> Command:
        b = o.ball
        dist_b = norm(b)
        backspot = kickspot(o, BACKSPOT_M)
        if o.player == 0:
            goaliepos = scale(add(o.own_goal, b), 0.5)
            target = goaliepos if dist_b > 0.5 else kickspot(o) if dist_b > 0.10 else b
        elif o.player == 3:
            target = kickspot(o) if dist_b > 0.30 else b
        else:
            spot = {1: backspot, 2: add(backspot, (0.0, SPOT_OFFSET_Y_M)), 4: add(backspot, (0.0, -SPOT_OFFSET_Y_M))}
            target = spot[o.player] if dist_b > 0.5 else kickspot(o) if dist_b > 0.30 else b
        heading = angle(target)
        if o.player != 3:
            mate = closest_rim(o.mates)
            if mate is not None and norm_lt(mate, AVOID_M):
                heading = angle(scale(mate, -1.0))
        return command(heading, 1.0, kick=o.can_kick)
