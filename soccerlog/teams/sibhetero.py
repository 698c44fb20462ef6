"""SibHeteroG (strong): BasicTeam's structure with a goalie that hugs the goal line and a "cherry picker".

teams.md, SibHeteroG. Every robot runs at full speed toward one target chosen by player number; the
cherry picker (#1) waits just behind the centre spot, where shot-clock and stuck restarts put the
ball. Only the goalie may kick deep in its own half.
"""

from __future__ import annotations

from typing import Final

from soccerlog.sim.types import Command, Observation, Vec, command
from soccerlog.teams.base import Memoryless
from soccerlog.teams.geometry import (
    ROBOT_RADIUS_M,
    add,
    angle,
    closest_rim,
    kickspot,
    norm,
    norm_gt,
    norm_lt,
    scale,
    sub,
)

FAR_M: Final = 0.30  # RADIUS * 5
KICK_DIST_M: Final = 0.066  # RADIUS * 1.1
GOALIE_FAR_M: Final = 0.5
SPOT_OFFSET_Y_M: Final = 1.525 / 4  # 0.38125
BACKSPOT_M: Final = 0.30
CHERRY_X_M: Final = 0.2  # global (-0.2, 0) for west, (0.2, 0) for east
GOALIE_Y_LIMIT_M: Final = 0.2
AVOID_M: Final = 2 * ROBOT_RADIUS_M  # 0.12
NO_KICK_X_M: Final = 2.74 / 4  # 0.685: field robots never kick beyond this into their own half


class SibHeteroG(Memoryless):
    """#0 goalie, #1 cherry picker, #2/#4 north/south wings, #3 lead forward."""

    name = "sibhetero"

    def decide(self, o: Observation) -> Command:
        return decide(o)


def target(o: Observation) -> Vec:
    """The point (relative to me) robot `o.player` heads for this tick."""
    b = o.ball
    dist_b = norm(b)
    east = o.side == "east"
    chase = kickspot(o) if dist_b > KICK_DIST_M else b
    if o.player == 0:
        by, py = b[1], o.position[1]
        y = 0.0 if (by > 0.0 and py > GOALIE_Y_LIMIT_M) or (by < 0.0 and py < -GOALIE_Y_LIMIT_M) else by
        goaliepos = (o.own_goal[0], y)
        return goaliepos if dist_b > GOALIE_FAR_M else chase
    if o.player == 3:
        return chase
    if o.player == 1:
        cherry = sub((CHERRY_X_M if east else -CHERRY_X_M, 0.0), o.position)
        spot = cherry if dist_b > FAR_M or norm_gt(o.position, FAR_M) else chase
    else:
        backspot = kickspot(o, BACKSPOT_M)
        offset = SPOT_OFFSET_Y_M if o.player == 2 else -SPOT_OFFSET_Y_M
        spot = add(backspot, (0.0, offset)) if dist_b > FAR_M else chase
    mate = closest_rim(o.mates)
    if mate is not None and norm_lt(mate, AVOID_M):
        return scale(mate, -1.0)  # away from the closest teammate
    return spot


def may_kick(o: Observation) -> bool:
    """The goalie always; the others only outside the deepest quarter of their own half."""
    if o.player == 0:
        return True
    x = o.position[0]
    return x < NO_KICK_X_M if o.side == "east" else x > -NO_KICK_X_M


def decide(o: Observation) -> Command:
    return command(angle(target(o)), 1.0, kick=o.can_kick and may_kick(o))
