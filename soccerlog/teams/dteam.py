"""DTeam (moderate): a reflexive heterogeneous team by role (David H. Johnson).

teams.md, DTeam: #0 goalie, #1 backup, #2 harasses their goalie, #3 drives the ball, #4 centre.
The kick flag resets every tick; a robot kicks iff the flag is set and it can kick.

One detail teams.md leaves open, taken from the original's vector class: in get_behind, the behind
vector is made by setting a *negative* length, which flips its stored angle into [0, 2pi); the side
test `sin|angle(P) - angle(bp)|` uses that angle, and the centre point -p (also made by a negative
length) has its angle in [0, 2pi) too. The ball and the other points keep atan2's (-pi, pi].
"""

from __future__ import annotations

import math
from typing import Final

from soccerlog.sim.types import Command, Observation, Vec, command
from soccerlog.teams.base import Memoryless
from soccerlog.teams.geometry import (
    ROBOT_RADIUS_M,
    add,
    angle,
    closest_index,
    norm,
    norm_lt,
    polar,
    scale,
    sub,
    with_length,
    wrap_2pi,
)

BEHIND_RAD: Final = math.pi / 10
BEHIND_M: Final = 1.8 * ROBOT_RADIUS_M  # 0.108
AVOID_M: Final = 1.4 * ROBOT_RADIUS_M  # 0.084
DRIVE_ANGLE_LIMIT: Final = 4 * ROBOT_RADIUS_M  # 0.24, quirk: compared with an angle
KICK_RAD: Final = math.pi / 8
KICK_RANGE_M: Final = 15 * ROBOT_RADIUS_M  # 0.9
BACKUP_X_M: Final = 3 * ROBOT_RADIUS_M  # 0.18
GOALIE_BOX_X_M: Final = 1.4 * ROBOT_RADIUS_M  # 0.084
GOALIE_BOX_Y_M: Final = 4.25 * ROBOT_RADIUS_M  # 0.255
GOALIE_STILL_Y_M: Final = 0.15 * ROBOT_RADIUS_M  # 0.009
GOALIE_SLIDE_Y: Final = 7.0


class DTeam(Memoryless):
    """teams.md, DTeam; each robot's move is a heading with a speed, plus a kick flag."""

    name = "dteam"

    def decide(self, o: Observation) -> Command:
        return _Robot(o).decide()


class _Robot:
    """One tick of one robot: the original's fields (move, kickit) and its helper routines."""

    def __init__(self, o: Observation) -> None:
        self.o = o
        self.side = -1.0 if o.side == "west" else 1.0
        self.heading = 0.0
        self.speed = 0.0
        self.kick = False
        self.closest_mate = closest_index(o.mates)
        self.closest_opp = closest_index(o.opponents)
        nearest_ball = closest_index(o.mates, o.ball)
        # "closest to the ball": my distance beats the nearest mate's; a tie goes to the mate
        self.i_am_closest_to_ball = nearest_ball is None or norm(sub(o.mates[nearest_ball], o.ball)) > norm(o.ball)

    def decide(self) -> Command:
        p = self.o.player
        if p == 0:
            self.play_goalie()
        elif p == 1:
            self.play_backup()
        elif p == 2:
            self.play_offside()
        elif p == 3:
            self.drive_ball()
        else:
            self.play_center()
        return command(self.heading, self.speed, kick=self.kick and self.o.can_kick)

    def move_to(self, v: Vec, speed: float = 1.0) -> None:
        self.heading, self.speed = angle(v), speed

    # ------------------------------------------------------------------------------------- roles
    def play_goalie(self) -> None:
        o = self.o
        b, og = o.ball, o.own_goal
        if b[0] * self.side > 0.0:  # the ball is behind me: clear it
            self.move_to(b)
            self.kick = True
        elif abs(og[0]) > GOALIE_BOX_X_M or abs(og[1]) > GOALIE_BOX_Y_M:
            self.move_to(og)
        else:  # slide along the goal line toward the ball's side
            slide = (self.side, GOALIE_SLIDE_Y if b[1] > 0.0 else -GOALIE_SLIDE_Y)
            self.move_to(slide, 0.0 if abs(b[1]) < GOALIE_STILL_Y_M else 1.0)

    def play_backup(self) -> None:
        o = self.o
        if self.i_am_closest_to_ball:
            self.drive_ball()
        else:
            backup = add(o.ball, (BACKUP_X_M * self.side, 0.0))
            self.get_behind(backup, angle(backup), o.opp_goal)
            self.avoid()

    def play_offside(self) -> None:
        o = self.o
        g = o.opp_goal
        goalie = closest_index(o.opponents, g)
        if goalie is None:
            self.move_to(g)
            return
        keeper = o.opponents[goalie]
        self.move_to(add(keeper, with_length(sub(g, keeper), ROBOT_RADIUS_M)))
        if goalie != self.closest_opp:
            self.avoid()

    def play_center(self) -> None:
        o = self.o
        if self.i_am_closest_to_ball:
            self.drive_ball()
        else:
            centre = scale(o.position, -1.0)
            self.get_behind(centre, wrap_2pi(angle(o.position) + math.pi), o.opp_goal)
            self.avoid()

    def drive_ball(self) -> None:
        o = self.o
        b, g = o.ball, o.opp_goal
        if behind_point(b, g) and angle(b) < DRIVE_ANGLE_LIMIT:
            self.move_to(g)
            # quirk: the reported heading ([0, 2pi) but for the first tick after a placement) against atan2
            if abs(o.heading_rad - angle(g)) < KICK_RAD and norm_lt(g, KICK_RANGE_M):
                self.kick = True
        else:
            self.get_behind(b, angle(b), g)
            self.avoid()

    # ----------------------------------------------------------------------------------- helpers
    def get_behind(self, point: Vec, point_t: float, orient: Vec) -> None:
        """Head for the point BEHIND_M beyond `point` away from `orient`, or beside it when in front.

        `point_t` is the stored angle of `point` (see the module docstring on angle ranges).
        """
        bp_t = wrap_2pi(angle(sub(orient, point)) + math.pi)  # negative length: angle flipped into [0, 2pi)
        diff = abs(point_t - bp_t)
        if math.cos(diff) > 0.0:  # in front: make the behind point a beside point
            bp_t += math.pi / 2 if math.sin(diff) > 0.0 else -math.pi / 2
        self.move_to(add(point, polar(BEHIND_M, bp_t)))

    def avoid(self) -> None:
        o = self.o
        if self.closest_mate is not None and norm_lt(o.mates[self.closest_mate], AVOID_M):
            self.move_to(scale(o.mates[self.closest_mate], -1.0))
        elif self.closest_opp is not None and norm_lt(o.opponents[self.closest_opp], AVOID_M):
            self.move_to(scale(o.opponents[self.closest_opp], -1.0))


def behind_point(point: Vec, orient: Vec) -> bool:
    """Raw, unwrapped: the directions to `point` and to `orient` within pi/10."""
    return abs(angle(point) - angle(orient)) < BEHIND_RAD
