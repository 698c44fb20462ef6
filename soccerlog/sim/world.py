"""The SoccerBots world: pymunk bodies and shapes, and the fixed 50 ms tick of the original's rules.

SoccerBots' rules are kinematic (cancelled moves, pushes that place the ball, reflections), so the
world applies them around pymunk rather than leaving them to pymunk's impulse solver: pymunk holds the
bodies and shapes (walls, corner discs, robots, ball) and answers the contact questions
(`Space.point_query` for robot moves and for the ball's new position); the world never calls
`Space.step`.

Where pymunk's contacts differ from the original's rules, and what the port does:

- pymunk's shapes collide as discs with radii; the original treats the ball as a *point* against robots
  and corner discs, and as a disc of radius 0.02 against straight walls. The ball's pymunk shape is only
  drawn and queried as a point (segment queries of radius 0); straight-wall bounces are computed from
  the wall coordinates with the ball radius (and the west-wall quirk), not from pymunk's wall segments.
- pymunk resolves overlaps by impulses; the original cancels a robot's whole move when its attempted
  centre is closer than 0.12 to another robot (or 1.06 to a corner disc's centre): no sliding, no
  pushing. The port asks `point_query(attempted, 0.06)` for robot and corner shapes and cancels.
- A wall never stops a pymunk body by halves; the original drops the whole x or y component of a step
  that would put the rim past a wall. The port does that with plain arithmetic before the query.
- The ball's contact with robots and corner discs is the original's test at the ball's *new* position:
  if the point the ball would move to lies inside or on a disc (`Space.point_query` at that point), the
  ball does not move that tick and its velocity is reflected about the normal through that point (from
  the disc's centre), whichever way it was moving. A ball resting on a robot's rim and moving away is
  free; a ball a push left inside another robot's disc stays pinned there (it cannot roll out) until a
  push moves it, as in the original (the swept segment test this replaces let it roll on inward).
  When the new point lies in two discs, the deeper one gives the normal.
- The spec says a standing robot "stops a ball rolled into it"; with the point-contact reflection
  above, a ball rolled into a standing robot is reflected instead (the push rule only fires when the
  ball centre is inside a robot's attempted disc, which the reflection prevents). The port keeps the
  explicit rules and lets this follow from them.
- Straight walls are the original's (`GolfBallSim.takeStep`): when the step would end with the ball's
  disc touching or past a wall (outside the goal mouth for the end walls), the velocity component toward
  that wall is turned away and the step is taken with it from where the ball was; the robot and corner
  disc test then runs at that bounced position.
- The stuck measure is the original's running sum: it starts at 0 at the start of the game and is never
  restored. The ball's own update includes a goal's or an expired shot clock's re-centring, so that jump
  counts as movement (about 2.3 s before a resting ball can be re-centred again); a stuck reset happens
  after the measure is updated, so after one the measure stays below the threshold and a ball that is
  stopped again (pinned, or stopped by a standing robot) is re-centred at once. A ball resting at the
  centre is therefore "re-centred" every tick (its shot clock restarts); only resets that move or stop
  the ball are reported as `stuck_reset` events.
- Noise is drawn for every push, also of a standing robot (speed 0), so the draw sequence depends only
  on which contacts happen.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pymunk

from soccerlog.sim.config import SimConfig
from soccerlog.sim.types import SIDES, Command, Observation, Side

TWO_PI = 2.0 * math.pi

_CAT_ROBOT = 0b0001
_CAT_CORNER = 0b0010
_CAT_WALL = 0b0100
_CAT_BALL = 0b1000
_FILTER_OBSTACLES = pymunk.ShapeFilter(categories=_CAT_BALL, mask=_CAT_ROBOT | _CAT_CORNER)

# Decision and move order: west players 1, 2, 3, 4, 0, then east players 1, 2, 3, 4, 0 (robot indices).
ROBOT_ORDER: tuple[int, ...] = (1, 2, 3, 4, 0, 6, 7, 8, 9, 5)


def wrap_pi(angle_rad: float) -> float:
    """Wrap an angle into (-pi, pi].

    >>> round(wrap_pi(3 * math.pi / 2), 6)
    -1.570796
    """
    a = math.fmod(angle_rad, TWO_PI)
    if a > math.pi:
        a -= TWO_PI
    elif a <= -math.pi:
        a += TWO_PI
    return a


def wrap_2pi(angle_rad: float) -> float:
    """Wrap an angle into [0, 2pi)."""
    a = math.fmod(angle_rad, TWO_PI)
    if a < 0.0:
        a += TWO_PI
    return 0.0 if a >= TWO_PI else a


class TickEvent(NamedTuple):
    """Something that happened in a tick: kind is kickoff, goal, shot_clock_reset or stuck_reset."""

    tick: int
    kind: str
    detail: dict[str, str | int | float]


@dataclass
class _Robot:
    index: int
    side: Side
    player: int
    x: float
    y: float
    heading_rad: float
    body: pymunk.Body
    shape: pymunk.Circle
    move_filter: pymunk.ShapeFilter
    vx: float = 0.0
    vy: float = 0.0
    just_placed: bool = True


@dataclass
class World:
    """The world of one game. `step(commands)` advances one tick; state is read from attributes.

    Robots are indexed 0..9: west players 0..4, then east players 0..4.

    >>> w = World(SimConfig(), np.random.default_rng(0))
    >>> w.step([Command()] * 10)  # the first tick is the kick-off
    [TickEvent(tick=0, kind='kickoff', detail={'side': 'west'})]
    >>> w.step([Command()] * 10), w.tick
    ([], 2)
    """

    config: SimConfig
    rng: np.random.Generator
    tick: int = 0
    score_west: int = 0
    score_east: int = 0
    ball_x: float = 0.0
    ball_y: float = 0.0
    ball_vx: float = 0.0
    ball_vy: float = 0.0
    shot_clock_ticks: int = 0
    stuck_m: float = 0.0
    just_scored_by: Side | None = None
    robots: list[_Robot] = field(default_factory=list)
    space: pymunk.Space = field(default_factory=pymunk.Space)
    _pending: list[TickEvent] = field(default_factory=list)
    _rims: list[list[tuple[float, float]]] = field(default_factory=list)
    _rims_tick: int = -1

    def __post_init__(self) -> None:
        c = self.config
        self._build_static()
        self._ball_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        ball_shape = pymunk.Circle(self._ball_body, c.ball_radius_m)
        ball_shape.filter = pymunk.ShapeFilter(categories=_CAT_BALL, mask=0)
        self.space.add(self._ball_body, ball_shape)
        for index in range(2 * c.players_per_team):
            side: Side = SIDES[index // c.players_per_team]
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            shape = pymunk.Circle(body, c.robot_radius_m)
            # Its own group, so that the robot's own shape never answers the robot's move query.
            shape.filter = pymunk.ShapeFilter(group=index + 1, categories=_CAT_ROBOT)
            self.space.add(body, shape)
            query = pymunk.ShapeFilter(group=index + 1, mask=_CAT_ROBOT | _CAT_CORNER)
            self.robots.append(_Robot(index, side, index % c.players_per_team, 0.0, 0.0, 0.0, body, shape, query))
        self._pending.append(self._place_all(kickoff_side="west"))

    # ----------------------------------------------------------------------------------------- setup
    def _build_static(self) -> None:
        c = self.config
        static = self.space.static_body
        hx, hy = c.half_length_m, c.half_width_m
        corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
            wall = pymunk.Segment(static, a, b, 0.0)
            wall.filter = pymunk.ShapeFilter(categories=_CAT_WALL)
            self.space.add(wall)
        cx, cy = c.corner_disc_centre_m
        self.corner_centres_m = [(sx * cx, sy * cy) for sx in (-1, 1) for sy in (-1, 1)]
        for centre in self.corner_centres_m:
            disc = pymunk.Circle(static, c.corner_disc_radius_m, centre)
            disc.filter = pymunk.ShapeFilter(categories=_CAT_CORNER)
            self.space.add(disc)
        self.space.reindex_static()

    def _place_all(self, kickoff_side: Side) -> TickEvent:
        """Kick-off: ball at rest in the centre, each robot at its kick-off or receive position."""
        c = self.config
        for r in self.robots:
            table = c.kickoff_positions_west_m if r.side == kickoff_side else c.receive_positions_west_m
            x, y = table[r.player]
            if r.side == "east":
                x = -x
            goal_x = c.half_length_m if r.side == "west" else -c.half_length_m
            r.x, r.y, r.vx, r.vy = x, y, 0.0, 0.0
            r.heading_rad = math.atan2(0.0 - y, goal_x - x)  # facing the opponents' goal, in (-pi, pi]
            r.just_placed = True
            self._sync(r)
        self._restart_ball()
        return TickEvent(self.tick, "kickoff", {"side": kickoff_side})

    def _restart_ball(self) -> None:
        self.ball_x = self.ball_y = self.ball_vx = self.ball_vy = 0.0
        self.shot_clock_ticks = 0
        self._ball_body.position = (0.0, 0.0)

    def place_robot(self, index: int, x_m: float, y_m: float, heading_rad: float) -> None:
        """Put robot `index` at a pose, at rest (for tests and scenario set-ups; no rule is checked)."""
        r = self.robots[index]
        r.x, r.y, r.heading_rad, r.vx, r.vy = x_m, y_m, heading_rad, 0.0, 0.0
        self._sync(r)

    def place_ball(
        self, x_m: float, y_m: float, vx_m_per_s: float = 0.0, vy_m_per_s: float = 0.0, stuck_m: float = 1.0
    ) -> None:
        """Put the ball at a position and velocity (for tests and scenario set-ups), with a stuck measure
        of a ball that has been rolling (1.0: about 2 s before the stuck rule can fire) unless told."""
        self.ball_x, self.ball_y, self.ball_vx, self.ball_vy = x_m, y_m, vx_m_per_s, vy_m_per_s
        self.stuck_m = stuck_m
        self._ball_body.position = (x_m, y_m)

    def _sync(self, r: _Robot) -> None:
        r.body.position = (r.x, r.y)
        self.space.reindex_shapes_for_body(r.body)

    # ------------------------------------------------------------------------------------ sensing
    def can_kick(self, index: int) -> bool:
        """Whether the ball centre is within the kick zone ahead of robot `index`."""
        c = self.config
        r = self.robots[index]
        dx = self.ball_x - (r.x + c.kick_point_ahead_m * math.cos(r.heading_rad))
        dy = self.ball_y - (r.y + c.kick_point_ahead_m * math.sin(r.heading_rad))
        return dx * dx + dy * dy <= c.kick_zone_radius_m * c.kick_zone_radius_m

    def observations(self, side: Side) -> list[Observation]:
        """The five observations of `side`, by player number, from the current state."""
        c = self.config
        n = c.players_per_team
        rims = self._rim_vectors()
        own = range(n) if side == "west" else range(n, 2 * n)
        opp = range(n, 2 * n) if side == "west" else range(n)
        gx = -c.half_length_m if side == "west" else c.half_length_m  # own goal x
        time_s = self.tick * c.tick_s
        just_scored = 0 if self.just_scored_by is None else 1 if self.just_scored_by == side else -1
        bx, by = self.ball_x, self.ball_y
        ahead, zone2 = c.kick_point_ahead_m, c.kick_zone_radius_m * c.kick_zone_radius_m
        cos, sin = math.cos, math.sin
        out: list[Observation] = []
        for i in own:
            me = self.robots[i]
            x, y, h = me.x, me.y, me.heading_rad
            row = rims[i]
            kx, ky = bx - (x + ahead * cos(h)), by - (y + ahead * sin(h))  # ball from the kick point
            out.append(
                Observation(  # positional, in field order (player, side, time_s, position, heading_rad, ...)
                    me.player,
                    side,
                    time_s,
                    (x, y),
                    h if me.just_placed else wrap_2pi(h),
                    (bx - x, by - y),
                    (gx - x, -y),
                    (-gx - x, -y),
                    tuple([row[j] for j in own if j != i]),
                    tuple([row[j] for j in opp]),
                    just_scored,
                    kx * kx + ky * ky <= zone2,
                )
            )
        return out

    def _rim_vectors(self) -> list[list[tuple[float, float]]]:
        """rims[i][j]: the vector from robot i's centre to the nearest point of robot j's rim.

        Computed once per tick (both teams decide from the same world) and shared by both sides.
        """
        if self._rims_tick == self.tick:
            return self._rims
        rr = self.config.robot_radius_m
        robots = self.robots
        count = len(robots)
        rims: list[list[tuple[float, float]]] = [[(0.0, 0.0)] * count for _ in range(count)]
        for i in range(count):
            xi, yi = robots[i].x, robots[i].y
            row = rims[i]
            for j in range(i + 1, count):
                dx, dy = robots[j].x - xi, robots[j].y - yi
                d = math.hypot(dx, dy)
                s = (d - rr) / d if d > 0.0 else 0.0
                row[j] = (dx * s, dy * s)
                rims[j][i] = (-dx * s, -dy * s)
        self._rims, self._rims_tick = rims, self.tick
        return rims

    # --------------------------------------------------------------------------------------- tick
    def step(self, commands: Sequence[Command]) -> list[TickEvent]:
        """Advance one tick with one command per robot (index order); return the tick's events.

        Order (spec): kicks in decision order; the ball moves, bounces, decelerates, and runs the goal
        test, shot clock and stuck test; the robots move one at a time in decision order, each pushing
        the ball; after a goal every robot is placed at its kick-off or receive position.
        """
        c = self.config
        events, self._pending = self._pending, []
        self.just_scored_by = None
        for i in ROBOT_ORDER:
            self.robots[i].just_placed = False
            if commands[i].kick and (self.can_kick(i) or not c.kick_requires_can_kick):
                self._kick(i)
        scorer = self._move_ball(events)
        for i in ROBOT_ORDER:
            self._move_robot(self.robots[i], commands[i])
        self._ball_body.position = (self.ball_x, self.ball_y)
        if scorer is not None:
            if scorer == "west":
                self.score_west += 1
            else:
                self.score_east += 1
            events.append(
                TickEvent(self.tick, "goal", {"side": scorer, "west": self.score_west, "east": self.score_east})
            )
            self.just_scored_by = scorer
            events.append(self._place_all(kickoff_side="east" if scorer == "west" else "west"))
        self.tick += 1
        return events

    def _noisy_direction(self, angle_rad: float) -> tuple[float, float]:
        a = angle_rad + self.rng.random() * self.config.noise_max_rad
        return math.cos(a), math.sin(a)

    def _kick(self, index: int) -> None:
        ux, uy = self._noisy_direction(self.robots[index].heading_rad)
        speed = self.config.kick_speed_m_per_s
        self.ball_vx, self.ball_vy = speed * ux, speed * uy

    def _move_ball(self, events: list[TickEvent]) -> Side | None:
        """The ball's own update (the original's order); returns the side that scored, if any."""
        c = self.config
        dt = c.tick_s
        x0, y0, vx, vy = self.ball_x, self.ball_y, self.ball_vx, self.ball_vy
        if vx != 0.0 or vy != 0.0:
            vx, vy = self._wall_bounce(x0 + vx * dt, vx, y0 + vy * dt, vy)
            x1, y1 = x0 + vx * dt, y0 + vy * dt
            contact = self._ball_contact(x0, y0, x1, y1, vx, vy)
            if contact is not None:
                nx, ny = contact
                dot = vx * nx + vy * ny
                vx, vy = vx - 2.0 * dot * nx, vy - 2.0 * dot * ny
                x1, y1 = x0, y0
            speed = math.hypot(vx, vy)
            slower = max(0.0, speed - c.ball_deceleration_m_per_s2 * dt)
            scale = slower / speed if speed > 0.0 else 0.0
            self.ball_x, self.ball_y, self.ball_vx, self.ball_vy = x1, y1, vx * scale, vy * scale
        scorer: Side | None = None
        if abs(self.ball_y) < c.goal_half_width_m:
            if self.ball_x > c.half_length_m:
                scorer = "west"
            elif self.ball_x < -c.half_length_m:
                scorer = "east"
        if scorer is not None:
            self._restart_ball()  # re-centred in the ball's own update: the jump counts as movement
        else:
            self.shot_clock_ticks += 1
            if self.shot_clock_ticks >= c.shot_clock_ticks:
                events.append(TickEvent(self.tick, "shot_clock_reset", {"x": self.ball_x, "y": self.ball_y}))
                self._restart_ball()
        self.stuck_m = c.stuck_decay * self.stuck_m + math.hypot(self.ball_x - x0, self.ball_y - y0)
        if scorer is None and self.stuck_m < c.stuck_threshold_m:
            if self.ball_x != 0.0 or self.ball_y != 0.0 or self.ball_vx != 0.0 or self.ball_vy != 0.0:
                events.append(TickEvent(self.tick, "stuck_reset", {"x": self.ball_x, "y": self.ball_y}))
            self._restart_ball()
        return scorer

    def _ball_contact(
        self, x0: float, y0: float, x1: float, y1: float, vx: float, vy: float
    ) -> tuple[float, float] | None:
        """The normal of the robot or corner disc that the ball's new centre (x1, y1) lies in or on, if any.

        The original tests only the new position: a ball ending inside or on a disc does not move and is
        reflected, also when it started inside (pinned by a push) and was moving outward.
        """
        best: tuple[float, float] | None = None
        best_depth = 1.0
        for hit in self.space.point_query((x1, y1), 0.0, _FILTER_OBSTACLES):
            if hit.distance > 0.0 or hit.distance >= best_depth:
                continue
            shape = hit.shape
            cx, cy = shape.body.position + shape.offset  # type: ignore[attr-defined]
            d = math.hypot(x1 - cx, y1 - cy)
            if d > 0.0:
                best = ((x1 - cx) / d, (y1 - cy) / d)
            else:  # at the very centre: straight back
                v = math.hypot(vx, vy)
                best = (-vx / v, -vy / v)
            best_depth = hit.distance
        return best

    def _wall_bounce(self, x: float, vx: float, y: float, vy: float) -> tuple[float, float]:
        """The velocity after the straight walls, given the step's end (x, y): the original turns the
        component toward a wall the ball's disc would touch or cross away from it (the step is then
        taken from where the ball was). End walls only outside the goal mouth (abs(y) > 0.25)."""
        c = self.config
        r = c.ball_radius_m
        if abs(y) > c.goal_half_width_m:
            if x + r >= c.half_length_m:
                vx = -abs(vx)
            elif (x + r if c.quirk_west_wall_slip else x - r) <= -c.half_length_m:
                vx = abs(vx)
        if y + r >= c.half_width_m:
            vy = -abs(vy)
        elif y - r <= -c.half_width_m:
            vy = abs(vy)
        return vx, vy

    def _move_robot(self, r: _Robot, cmd: Command) -> None:
        c = self.config
        max_turn = c.robot_turn_rate_rad_per_s * c.tick_s
        turn = wrap_pi(cmd.heading_rad - r.heading_rad)
        if turn > max_turn:
            turn = max_turn
        elif turn < -max_turn:
            turn = -max_turn
        r.heading_rad = r.heading_rad + turn
        fraction = cmd.speed
        fraction = 1.0 if fraction > 1.0 else 0.0 if not fraction > 0.0 else fraction  # NaN -> 0
        speed = fraction * c.robot_max_speed_m_per_s
        step_m = speed * c.tick_s
        dx = step_m * math.cos(r.heading_rad)
        dy = step_m * math.sin(r.heading_rad)
        rr = c.robot_radius_m
        if abs(r.x + dx) + rr > c.half_length_m:
            dx = 0.0
        if abs(r.y + dy) + rr > c.half_width_m:
            dy = 0.0
        ax, ay = r.x + dx, r.y + dy
        bdx, bdy = self.ball_x - ax, self.ball_y - ay
        dist2 = bdx * bdx + bdy * bdy
        if dist2 < rr * rr:
            self._push(ax, ay, bdx, bdy, dist2, math.hypot(dx, dy) / c.tick_s, r.heading_rad)
        if dx == 0.0 and dy == 0.0:
            r.vx = r.vy = 0.0
            return
        if self._blocked(r, ax, ay):
            r.vx = r.vy = 0.0
            return
        r.vx, r.vy = dx / c.tick_s, dy / c.tick_s
        r.x, r.y = ax, ay
        self._sync(r)

    def _blocked(self, r: _Robot, ax: float, ay: float) -> bool:
        """Whether a centre at (ax, ay) is closer than 2R to another robot or R + 1.0 to a corner disc."""
        rr = self.config.robot_radius_m
        return any(hit.distance < rr for hit in self.space.point_query((ax, ay), rr, r.move_filter))

    def _push(
        self, ax: float, ay: float, bdx: float, bdy: float, dist2: float, speed: float, heading_rad: float
    ) -> None:
        """Place the ball on the rim of the attempted disc, moving away at the robot's speed (plus noise)."""
        rr = self.config.robot_radius_m
        angle = math.atan2(bdy, bdx) if dist2 > 0.0 else heading_rad
        ux, uy = math.cos(angle), math.sin(angle)
        self.ball_x, self.ball_y = ax + rr * ux, ay + rr * uy
        nx, ny = self._noisy_direction(angle)
        self.ball_vx, self.ball_vy = speed * nx, speed * ny

    # ------------------------------------------------------------------------------------ state
    def snapshot(self) -> tuple[float, ...]:
        """The state as a flat tuple: ball x, y, vx, vy; then per robot x, y, heading [0, 2pi), vx, vy."""
        out = [self.ball_x, self.ball_y, self.ball_vx, self.ball_vy]
        for r in self.robots:
            out += (r.x, r.y, wrap_2pi(r.heading_rad), r.vx, r.vy)
        return tuple(out)
