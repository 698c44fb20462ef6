"""Kechze (strong; "based on BrianTeam"): Kent, Chris and Zellyn's team with a dedicated goalie and a
goalie blocker.

teams.md, Kechze. Each robot keeps, between ticks, the last global ball position (to extrapolate the
ball), a step count capped at 100 and a running estimate `ratio` that the opponents field a goalie.
The main decision gives a heading, a speed and a kick flag; #0 always replaces the move by the goalie's,
#4 by the goalie block once `ratio` > 0.7; the kick flag of the main decision stays in force for both.

Left open by teams.md and chosen here: on the very first tick there is no previous ball position (the
original divides 0 by 0 there); the port treats it as a ball that did not move, so the prediction is the
centre spot.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np

from soccerlog.sim.types import Command, Observation, Side, Vec, command
from soccerlog.teams.geometry import (
    ROBOT_RADIUS_M,
    add,
    angle,
    closest_rim,
    i_am_closest_to,
    norm,
    norm_gt,
    norm_le,
    norm_lt,
    rotate,
    scale,
    sub,
    unit,
    wrap_2pi,
    wrap_pi,
)

POST_Y_M: Final = 0.2  # GOAL_WIDTH 0.4 / 2: "a little smaller to be safe"
BALL_RADIUS_M: Final = 0.02
CLOSE_TO_BALL_M: Final = ROBOT_RADIUS_M + BALL_RADIUS_M + 0.02  # 0.10
SHOOT_RANGE_M: Final = 0.35
CLOSE_TO_SPOT_M: Final = 0.01
GOALIE_CLOSE_M: Final = 0.4
GOALIE_ELLIPSE_Y: Final = 0.8
GOALIE_LOOK_AHEAD_S: Final = 0.2
DEFAULT_LOOK_AHEAD_S: Final = 0.6
CENTER_OFFSET_M: Final = 0.1
CENTER_RADIUS_M: Final = 1.3
AVOID_OPP_M: Final = 2 * ROBOT_RADIUS_M  # 0.12
AVOID_MATE_M: Final = 4 * ROBOT_RADIUS_M  # 0.24
STEPS_CAP: Final = 100
GOALIE_SEEN_X_M: Final = 3 * ROBOT_RADIUS_M  # 0.18
BLOCK_RATIO: Final = 0.7
BLOCK_BELOW_M: Final = POST_Y_M + 3 * ROBOT_RADIUS_M  # 0.38 south of their goal centre
BLOCK_SWEEP_X_M: Final = ROBOT_RADIUS_M + BALL_RADIUS_M  # 0.08


@dataclass
class _Memory:
    """What one robot remembers between ticks."""

    last_ball: Vec | None = None  # global
    last_time_s: float = 0.0
    steps: int = 0
    ratio: float = 0.0


def _normalize_zero(a: float) -> float:
    """The original's NormalizeZero: into [-pi, pi] (wrap_pi up to the endpoint)."""
    return wrap_pi(a)


def _normalize_pi(a: float) -> float:
    """The original's NormalizePI: into [0, 2pi]."""
    return wrap_2pi(a)


def _between(a: float, b: float, c: float) -> bool:
    return min(b, c) <= a <= max(b, c)


class Kechze:
    """teams.md, Kechze."""

    name = "kechze"

    def reset(self, side: Side, rng: np.random.Generator) -> None:
        self._memory = [_Memory() for _ in range(5)]

    def act(self, observations: Sequence[Observation]) -> list[Command]:
        return [_Robot(o, self._memory[o.player]).decide() for o in observations]


class _Robot:
    """One tick of one robot."""

    def __init__(self, o: Observation, memory: _Memory) -> None:
        self.o = o
        self.mem = memory
        self.east = o.side == "east"
        self.me = o.position
        self.ball_g = add(o.position, o.ball)  # global ball position
        g = o.opp_goal
        self.top_post = (g[0], g[1] + POST_Y_M)  # egocentric
        self.bottom_post = (g[0], g[1] - POST_Y_M)

    # ------------------------------------------------------------------------------------ tests
    def close_to_ball(self) -> bool:
        return norm_le(sub(self.me, self.ball_g), CLOSE_TO_BALL_M)

    def behind_ball(self) -> bool:
        bx, px = self.ball_g[0], self.me[0]
        if (bx >= px) if self.east else (bx <= px):
            return False
        # quirk: the global ball position's angle against the egocentric post angles
        ball_t = angle(self.ball_g)
        return _between(
            0.0, _normalize_zero(angle(self.top_post) - ball_t), _normalize_zero(angle(self.bottom_post) - ball_t)
        )

    def have_ball(self) -> bool:
        return self.close_to_ball() and self.behind_ball()

    def clear_shot(self) -> bool:
        if not self.have_ball():
            return False
        norm_angle = _normalize_pi if self.east else _normalize_zero
        # quirk: the egocentric posts minus my global position
        ball_dir = norm_angle(angle(self.o.ball))
        top_dir = norm_angle(angle(sub(self.top_post, self.me)))
        bottom_dir = norm_angle(angle(sub(self.bottom_post, self.me)))
        return _between(ball_dir, top_dir, bottom_dir)

    def closest_to(self, point_g: Vec) -> bool:
        """No mate's rim point is strictly closer to the global point than I am (a tie is mine)."""
        return i_am_closest_to(self.o, sub(point_g, self.me))

    # ------------------------------------------------------------------------------- behaviours
    def predict_ego(self, ahead_s: float) -> Vec:
        """The ball `ahead_s` from now, extrapolated from the last tick, relative to me."""
        last = self.mem.last_ball
        moved = (0.0, 0.0) if last is None else sub(self.ball_g, last)
        dt = self.o.time_s - self.mem.last_time_s
        if norm(moved) == 0.0 or dt <= 0.0:
            return sub((0.0, 0.0), self.me)  # sitting still: it is about to be put back in the centre
        return sub(add(self.ball_g, scale(moved, ahead_s / dt)), self.me)

    def go_behind_ball(self) -> float:
        """A heading that gets behind the ball and turns it toward their goal."""
        b, g = self.o.ball, self.o.opp_goal
        k = sub(b, g)
        k = unit((k[0], k[1] + 2 * ROBOT_RADIUS_M))  # quirk: the y shift before normalising
        kick_pt = add(b, scale(k, ROBOT_RADIUS_M))
        d = add(b, scale(k, 1.5 * ROBOT_RADIUS_M))
        bp = add(b, rotate(scale(k, 2 * ROBOT_RADIUS_M), -math.pi / 2))
        cp = add(b, rotate(scale(k, 2 * ROBOT_RADIUS_M), math.pi / 2))
        raw = angle(b) - angle(g)
        q = _normalize_pi(raw)
        if 0.0 < q < math.pi / 2 or q >= 3 * math.pi / 2 or q == 0.0:
            result = kick_pt if abs(raw) < math.pi / 6 else d
        elif q >= math.pi:
            result = bp
        else:
            result = cp
        return angle(result)

    def ease_to(self, spot: Vec, final_heading: float) -> tuple[float, float]:
        """Run to `spot` (relative), slower when close or facing away; there, stop and face `final_heading`."""
        r = norm(spot)
        if r < CLOSE_TO_SPOT_M:
            return final_heading, 0.0
        a = abs(wrap_pi(self.o.heading_rad - angle(spot)))
        factor = (math.pi - a) / math.pi
        return angle(spot), min(1.0, factor * r * 10.0 + 0.2)

    def face_their_goal(self) -> float:
        return math.pi if self.east else 0.0

    def goalie(self) -> tuple[float, float]:
        o = self.o
        p = self.predict_ego(GOALIE_LOOK_AHEAD_S)
        og = o.own_goal
        d = sub(og, p)
        d = (d[0], d[1] / GOALIE_ELLIPSE_Y)
        if norm_lt(d, GOALIE_CLOSE_M):  # close: the spot in front of the ball, toward my goal
            shift = ROBOT_RADIUS_M + BALL_RADIUS_M
            spot = (p[0] + (shift if self.east else -shift), p[1])
        else:  # far: on my goal line, level with half the ball's y, within the posts
            x = og[0] + (-0.9 if self.east else 0.9) * ROBOT_RADIUS_M
            y = (og[1] + p[1]) / 2
            top, bottom = og[1] + POST_Y_M + ROBOT_RADIUS_M, og[1] - POST_Y_M - ROBOT_RADIUS_M
            spot = (x, top if y > top else bottom if y < bottom else y)
        return self.ease_to(spot, self.face_their_goal())

    def have_goalie(self) -> bool:
        gx = self.o.opp_goal[0]
        return any(abs(opp[0] - gx) < GOALIE_SEEN_X_M for opp in self.o.opponents)

    def block(self) -> float:
        """Run to just south of their goal on their goal line, then sweep north along the mouth."""
        g = self.o.opp_goal
        spot = (g[0], g[1] - BLOCK_BELOW_M)
        if abs(g[0]) < BLOCK_SWEEP_X_M:
            spot = self.top_post
        return angle(spot)

    # ---------------------------------------------------------------------------------- decision
    def decide(self) -> Command:
        o, mem = self.o, self.mem
        kick = False
        speed = 1.0
        if self.have_ball():
            if self.clear_shot() and norm_lt(o.opp_goal, SHOOT_RANGE_M):
                kick, heading = True, angle(o.ball)  # shoot
            elif self.closest_to(add(self.me, o.own_goal)):
                kick, heading = True, angle(o.ball)  # clear
            else:
                heading = self.go_behind_ball()
        elif self.closest_to(self.ball_g):
            heading = self.go_behind_ball()
        elif self.closest_to((0.0, 0.0)) and norm_gt(self.ball_g, CENTER_RADIUS_M):
            wait = (CENTER_OFFSET_M if self.east else -CENTER_OFFSET_M, 0.0)
            heading, speed = self.ease_to(sub(wait, self.me), self.face_their_goal())
        else:
            opp = closest_rim(o.opponents)
            mate = closest_rim(o.mates)
            if opp is not None and norm_lt(opp, AVOID_OPP_M):
                heading = angle(scale(opp, -1.0))
            elif mate is not None and norm_lt(mate, AVOID_MATE_M):
                heading = angle(scale(mate, -1.0))
            else:
                heading = angle(self.predict_ego(DEFAULT_LOOK_AHEAD_S))
        if o.player == 0:
            heading, speed = self.goalie()
        mem.steps = min(mem.steps + 1, STEPS_CAP)
        mem.ratio = mem.ratio * (1.0 - 1.0 / mem.steps) + (1.0 / mem.steps) * (1.0 if self.have_goalie() else 0.0)
        if o.player == 4 and mem.ratio > BLOCK_RATIO:
            heading, speed = self.block(), 1.0
        mem.last_ball, mem.last_time_s = self.ball_g, o.time_s
        return command(heading, speed, kick=kick and o.can_kick)
