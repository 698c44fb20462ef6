"""The SoccerBots world: pymunk bodies and shapes, and the fixed 50 ms tick of the original's rules.

SoccerBots' rules are kinematic (cancelled moves, pushes that place the ball, reflections), so the
world applies them around pymunk rather than leaving them to pymunk's impulse solver: pymunk holds the
bodies and shapes (walls, corner discs, robots, ball) and defines the contact questions; the world
never calls `Space.step`.

What pymunk decides, what arithmetic decides, and why they agree:

- The two contact questions are pymunk's circle point queries: is a robot's attempted centre blocked
  (`space.point_query(attempted, 0.06, move_filter)` reports an other robot or a corner disc closer
  than 0.06), and which robot or corner disc does the ball's new centre lie in
  (`space.point_query(new, 0.0, ...)`, the deepest hit). pymunk is the authority for both; the world
  answers them with the arithmetic of `contact.py`, which computes pymunk's distance
  `sqrt(dx*dx + dy*dy) - r` with the same IEEE operations, so the same bits, and applies pymunk's
  strict `distance < max_distance` (`contact.py` says why its index never changes the answer, and
  `tests/sim/test_contact.py` checks it against pymunk's own queries, with points one ulp either side
  of every threshold). The move loop runs `any_within`'s loop over the other robots inline (the same
  operations in the same order); `_blocked` is that test for one robot, and the tests check it against
  pymunk too. pymunk itself still answers one case: the ball's new centre exactly as deep in two discs,
  where only pymunk's hit order says which normal it gives (never seen in a game: the rules keep discs
  from overlapping, so it takes a rounding tie at a tangent point). That order
  follows pymunk's index history, which differs from the pre-issue-11 code (its bodies were moved
  every tick); only such a tie could notice.
- So that the arithmetic costs nothing extra, pymunk's bodies are moved to the world's state only when
  something reads them: `World.space`, a robot's `body` or `shape`, and that tie. Read `World.space`
  again after a step (a body kept from before it is where it was).
- Everything else is arithmetic, as before: walls, turns and steps, pushes, the kick zone, bounces.

Where pymunk's contacts differ from the original's rules, and what the port does:

- pymunk's shapes collide as discs with radii; the original treats the ball as a *point* against robots
  and corner discs, and as a disc of radius 0.02 against straight walls. The ball's pymunk shape is only
  drawn and queried as a point (segment queries of radius 0); straight-wall bounces are computed from
  the wall coordinates with the ball radius (and the west-wall quirk), not from pymunk's wall segments.
- pymunk resolves overlaps by impulses; the original cancels a robot's whole move when its attempted
  centre is closer than 0.12 to another robot (or 1.06 to a corner disc's centre): no sliding, no
  pushing. The port cancels when `point_query(attempted, 0.06)` of robot and corner shapes (answered
  as above) reports one closer than 0.06.
- A wall never stops a pymunk body by halves; the original drops the whole x or y component of a step
  that would put the rim past a wall. The port does that with plain arithmetic before the query.
- The ball's contact with robots and corner discs is the original's test at the ball's *new* position:
  if the point the ball would move to lies inside a disc (`Space.point_query` at that point reports a
  negative distance; a point exactly on the rim is outside), the ball does not move that tick and its
  velocity is reflected about the normal through that point (from the disc's centre), whichever way it
  was moving. A ball resting on a robot's rim and moving away is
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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from operator import itemgetter
from typing import Final, NamedTuple

import numpy as np
import pymunk
from librt.strings import BytesWriter, write_f64_le

from soccerlog.sim.config import SimConfig
from soccerlog.sim.contact import TIE, Centre, any_within, deepest_inside, reach2
from soccerlog.sim.exact import TWO_PI, fmod_2pi, hypot
from soccerlog.sim.types import SIDES, Command, Observation, Side, Vec

_CAT_ROBOT: Final = 0b0001
_CAT_CORNER: Final = 0b0010
_CAT_WALL: Final = 0b0100
_CAT_BALL: Final = 0b1000
_FILTER_OBSTACLES: Final = pymunk.ShapeFilter(categories=_CAT_BALL, mask=_CAT_ROBOT | _CAT_CORNER)

# Decision and move order: west players 1, 2, 3, 4, 0, then east players 1, 2, 3, 4, 0 (robot indices).
ROBOT_ORDER: Final[tuple[int, ...]] = (1, 2, 3, 4, 0, 6, 7, 8, 9, 5)


def wrap_pi(angle_rad: float) -> float:
    """Wrap an angle into (-pi, pi].

    >>> round(wrap_pi(3 * math.pi / 2), 6)
    -1.570796
    """
    a = fmod_2pi(angle_rad)
    if a > math.pi:
        a -= TWO_PI
    elif a <= -math.pi:
        a += TWO_PI
    return a


def wrap_2pi(angle_rad: float) -> float:
    """Wrap an angle into [0, 2pi)."""
    a = fmod_2pi(angle_rad)
    if a < 0.0:
        a += TWO_PI
    return 0.0 if a >= TWO_PI else a


def _picker(indices: list[int]) -> Callable[[list[Vec]], tuple[Vec, ...]]:
    """`row -> tuple(row[j] for j in indices)`, fast (itemgetter returns a bare item for one index)."""
    if len(indices) >= 2:
        return itemgetter(*indices)
    return lambda row: tuple([row[j] for j in indices])


class TickEvent(NamedTuple):
    """Something that happened in a tick: kind is kickoff, goal, shot_clock_reset or stuck_reset."""

    tick: int
    kind: str
    detail: dict[str, str | int | float]


class _Robot:
    """One robot's state, with its pymunk body and shape (moved to the robot's position when read)."""

    __slots__ = (
        "index",
        "side",
        "player",
        "x",
        "y",
        "heading_rad",
        "vx",
        "vy",
        "just_placed",
        "move_filter",
        "_body",
        "_shape",
        "_space",
    )

    def __init__(
        self, index: int, *, side: Side, player: int, shape: pymunk.Circle, move_filter: pymunk.ShapeFilter
    ) -> None:
        self.index, self.side, self.player = index, side, player
        self.x = self.y = self.heading_rad = self.vx = self.vy = 0.0
        self.just_placed = True
        self.move_filter = move_filter
        self._shape = shape
        body, space = shape.body, shape.space
        if body is None or space is None:
            raise ValueError("a robot's disc must be on a body in a space")
        self._body: pymunk.Body = body
        self._space: pymunk.Space = space

    def __repr__(self) -> str:
        return f"_Robot({self.index}, {self.side}, x={self.x!r}, y={self.y!r}, heading_rad={self.heading_rad!r})"

    @property
    def body(self) -> pymunk.Body:
        """The robot's pymunk body, at the robot's position."""
        self.sync()
        return self._body

    @property
    def shape(self) -> pymunk.Circle:
        """The robot's pymunk disc, at the robot's position."""
        self.sync()
        return self._shape

    def sync(self) -> None:
        """Put the pymunk body at the robot's position and reindex its shape."""
        self._body.position = (self.x, self.y)
        self._space.reindex_shapes_for_body(self._body)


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
    _space: pymunk.Space = field(default_factory=pymunk.Space, repr=False)
    _pending: list[TickEvent] = field(default_factory=list, repr=False)
    # Both sides' observations of the current state; None after anything changed it (step, placements).
    _observed: tuple[list[Observation], list[Observation]] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        c = self.config
        self._build_static()
        self._ball_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._ball_shape = pymunk.Circle(self._ball_body, c.ball_radius_m)
        self._ball_shape.filter = pymunk.ShapeFilter(categories=_CAT_BALL, mask=0)
        self._space.add(self._ball_body, self._ball_shape)
        for index in range(2 * c.players_per_team):
            side: Side = SIDES[index // c.players_per_team]
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            shape = pymunk.Circle(body, c.robot_radius_m)
            # Its own group, so that the robot's own shape never answers the robot's move query.
            shape.filter = pymunk.ShapeFilter(group=index + 1, categories=_CAT_ROBOT)
            self._space.add(body, shape)
            query = pymunk.ShapeFilter(group=index + 1, mask=_CAT_ROBOT | _CAT_CORNER)
            self.robots.append(
                _Robot(index, side=side, player=index % c.players_per_team, shape=shape, move_filter=query)
            )
        # The contact tests' constants (contact.py): robot moves query at distance R, the ball at 0.
        rr, rc = c.robot_radius_m, c.corner_disc_radius_m
        self._move_reach2 = (reach2(rr, rr), reach2(rc, rr))
        self._ball_discs = ((self.robots, rr, reach2(rr, 0.0)), (self._corners, rc, reach2(rc, 0.0)))
        # The corner discs sit at (+-cx, +-cy): a move can reach one only from abs(x) > cx - (R + 1.0) and
        # abs(y) > cy - (R + 1.0) (widened by 0.1%, far beyond rounding); elsewhere they need no test.
        cx, cy = c.corner_disc_centre_m
        self._corner_zone_m = (abs(cx) - 1.001 * (rc + rr), abs(cy) - 1.001 * (rc + rr))
        # The rim vectors are kept in one flat list, rims[i * count + j] (see _rim_vectors): the robot pairs
        # i < j with both places, and pickers of each robot's vectors to its mates (self left out) and opponents.
        n = c.players_per_team
        count = 2 * n
        robots = self.robots
        self._rim_pairs = [
            (robots[i], robots[j], i * count + j, j * count + i) for i in range(count) for j in range(i + 1, count)
        ]
        teams = (range(n), range(n, count))
        self._others = [[o for o in robots if o is not r] for r in robots]  # each robot's other robots, in order
        self._pick_mates = [_picker([i * count + j for j in teams[i // n] if j != i]) for i in range(count)]
        self._pick_opponents = [_picker([i * count + j for j in teams[1 - i // n]]) for i in range(count)]
        self._pending.append(self._place_all(kickoff_side="west"))
        self._sync_bodies()

    # ----------------------------------------------------------------------------------------- setup
    def _build_static(self) -> None:
        c = self.config
        static = self._space.static_body
        hx, hy = c.half_length_m, c.half_width_m
        corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
            wall = pymunk.Segment(static, a, b, 0.0)
            wall.filter = pymunk.ShapeFilter(categories=_CAT_WALL)
            self._space.add(wall)
        cx, cy = c.corner_disc_centre_m
        self.corner_centres_m = [(sx * cx, sy * cy) for sx in (-1, 1) for sy in (-1, 1)]
        self._corners = [Centre(x, y) for x, y in self.corner_centres_m]
        for centre in self.corner_centres_m:
            disc = pymunk.Circle(static, c.corner_disc_radius_m, centre)
            disc.filter = pymunk.ShapeFilter(categories=_CAT_CORNER)
            self._space.add(disc)
        self._space.reindex_static()

    @property
    def space(self) -> pymunk.Space:
        """The pymunk space, every body first moved to the current state.

        The world moves pymunk's bodies only when something reads them (here, or a robot's `body` or
        `shape`): keep the space, not a body, across steps, and read `space` again after a step.
        """
        self._sync_bodies()
        return self._space

    def _sync_bodies(self) -> None:
        for r in self.robots:
            r.sync()
        self._ball_body.position = (self.ball_x, self.ball_y)
        self._space.reindex_shapes_for_body(self._ball_body)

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
        self._restart_ball()
        return TickEvent(self.tick, "kickoff", {"side": kickoff_side})

    def _restart_ball(self) -> None:
        self.ball_x = self.ball_y = self.ball_vx = self.ball_vy = 0.0
        self.shot_clock_ticks = 0

    def place_robot(self, index: int, x_m: float, y_m: float, *, heading_rad: float) -> None:
        """Put robot `index` at a pose, at rest (for tests and scenario set-ups; no rule is checked)."""
        r = self.robots[index]
        r.x, r.y, r.heading_rad, r.vx, r.vy = x_m, y_m, heading_rad, 0.0, 0.0
        self._observed = None

    def place_ball(
        self, x_m: float, y_m: float, *, vx_m_per_s: float = 0.0, vy_m_per_s: float = 0.0, stuck_m: float = 1.0
    ) -> None:
        """Put the ball at a position and velocity (for tests and scenario set-ups), with a stuck measure
        of a ball that has been rolling (1.0: about 2 s before the stuck rule can fire) unless told."""
        self.ball_x, self.ball_y, self.ball_vx, self.ball_vy = x_m, y_m, vx_m_per_s, vy_m_per_s
        self.stuck_m = stuck_m
        self._observed = None

    # ------------------------------------------------------------------------------------ sensing
    def can_kick(self, index: int) -> bool:
        """Whether the ball centre is within the kick zone ahead of robot `index`."""
        c = self.config
        r = self.robots[index]
        dx = self.ball_x - (r.x + c.kick_point_ahead_m * math.cos(r.heading_rad))
        dy = self.ball_y - (r.y + c.kick_point_ahead_m * math.sin(r.heading_rad))
        return dx * dx + dy * dy <= c.kick_zone_radius_m * c.kick_zone_radius_m

    def observations(self, side: Side) -> list[Observation]:
        """The five observations of `side`, by player number, from the current state.

        Both sides' are built together, once per state (both teams decide from the same world), and
        served from that cache until a step or a placement changes the state.
        """
        if self._observed is None:
            self._observed = self._observe()
        return list(self._observed[0 if side == "west" else 1])

    def _observe(self) -> tuple[list[Observation], list[Observation]]:
        """West's and east's observations of the current state."""
        c = self.config
        n = c.players_per_team
        rims = self._rim_vectors()
        time_s = self.tick * c.tick_s
        bx, by = self.ball_x, self.ball_y
        ahead, zone2 = c.kick_point_ahead_m, c.kick_zone_radius_m * c.kick_zone_radius_m
        robots, pick_mates, pick_opponents = self.robots, self._pick_mates, self._pick_opponents
        sides: list[list[Observation]] = []
        for side in SIDES:
            own = range(n) if side == "west" else range(n, 2 * n)
            gx = -c.half_length_m if side == "west" else c.half_length_m  # own goal x
            just_scored = 0 if self.just_scored_by is None else 1 if self.just_scored_by == side else -1
            out: list[Observation] = []
            for i in own:
                me = robots[i]
                x, y, h = me.x, me.y, me.heading_rad
                reported = h
                if not me.just_placed:  # wrap_2pi(h), inlined
                    reported = fmod_2pi(h)
                    if reported < 0.0:
                        reported += TWO_PI
                    if reported >= TWO_PI:
                        reported = 0.0
                kx, ky = bx - (x + ahead * math.cos(h)), by - (y + ahead * math.sin(h))  # ball from the kick point
                out.append(
                    Observation(
                        player=me.player,
                        side=side,
                        time_s=time_s,
                        position=(x, y),
                        heading_rad=reported,
                        ball=(bx - x, by - y),
                        own_goal=(gx - x, -y),
                        opp_goal=(-gx - x, -y),
                        mates=pick_mates[i](rims),
                        opponents=pick_opponents[i](rims),
                        just_scored=just_scored,
                        can_kick=kx * kx + ky * ky <= zone2,
                    )
                )
            sides.append(out)
        return sides[0], sides[1]

    def _rim_vectors(self) -> list[tuple[float, float]]:
        """rims[i * count + j] (count robots): the vector from robot i's centre to the nearest point of robot
        j's rim (the diagonal, robot to itself, is (0, 0) and unused)."""
        rr = self.config.robot_radius_m
        count = len(self.robots)
        rims: list[tuple[float, float]] = [(0.0, 0.0)] * (count * count)
        for a, b, ij, ji in self._rim_pairs:  # robots i < j, their places i * count + j and j * count + i
            dx, dy = b.x - a.x, b.y - a.y
            d = hypot(dx, dy)
            s = (d - rr) / d if d > 0.0 else 0.0
            u, v = dx * s, dy * s
            rims[ij] = (u, v)
            rims[ji] = (-u, -v)  # = (-dx * s, -dy * s): negation is exact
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
        self._observed = None
        self.just_scored_by = None
        robots = self.robots
        for i in ROBOT_ORDER:
            robots[i].just_placed = False
            if commands[i].kick and (self.can_kick(i) or not c.kick_requires_can_kick):
                self._kick(i)
        scorer = self._move_ball(events)
        self._move_robots(commands)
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
            vx, vy = self._wall_bounce(x0 + vx * dt, y0 + vy * dt, vx=vx, vy=vy)
            x1, y1 = x0 + vx * dt, y0 + vy * dt
            contact = self._ball_contact(x1, y1, vx=vx, vy=vy)
            if contact is not None:
                nx, ny = contact
                dot = vx * nx + vy * ny
                vx, vy = vx - 2.0 * dot * nx, vy - 2.0 * dot * ny
                x1, y1 = x0, y0
            speed = hypot(vx, vy)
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
        self.stuck_m = c.stuck_decay * self.stuck_m + hypot(self.ball_x - x0, self.ball_y - y0)
        if scorer is None and self.stuck_m < c.stuck_threshold_m:
            if self.ball_x != 0.0 or self.ball_y != 0.0 or self.ball_vx != 0.0 or self.ball_vy != 0.0:
                events.append(TickEvent(self.tick, "stuck_reset", {"x": self.ball_x, "y": self.ball_y}))
            self._restart_ball()
        return scorer

    def _ball_contact(self, x1: float, y1: float, *, vx: float, vy: float) -> tuple[float, float] | None:
        """The normal of the robot or corner disc that the ball's new centre (x1, y1) lies in, if any.

        The original tests only the new position: a ball ending inside a disc does not move and is
        reflected, also when it started inside (pinned by a push) and was moving outward. The deepest
        disc gives the normal (contact.py; pymunk's hit order on an exact tie).
        """
        disc = deepest_inside(x1, y1, self._ball_discs)
        if disc is None:
            return None
        if disc is TIE:
            cx, cy = self._deepest_by_pymunk(x1, y1)
        else:
            cx, cy = disc.x + 0.0, disc.y + 0.0  # as pymunk's body position + shape offset (-0.0 -> 0.0)
        d = hypot(x1 - cx, y1 - cy)
        if d > 0.0:
            return ((x1 - cx) / d, (y1 - cy) / d)
        v = hypot(vx, vy)  # at the very centre: straight back
        return (-vx / v, -vy / v)

    def _deepest_by_pymunk(self, x: float, y: float) -> tuple[float, float]:
        """The centre of the first deepest disc that pymunk reports at (x, y) (there is one)."""
        best, best_depth = (0.0, 0.0), 0.0
        for hit in self.space.point_query((x, y), 0.0, _FILTER_OBSTACLES):
            if hit.distance < best_depth:
                shape = hit.shape
                # every obstacle shape is on a body (pymunk types Shape.body as optional)
                best, best_depth = shape.body.position + shape.offset, hit.distance  # type: ignore[union-attr]
        return best

    def _wall_bounce(self, x: float, y: float, *, vx: float, vy: float) -> tuple[float, float]:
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

    def _move_robots(self, commands: Sequence[Command]) -> None:
        """The robots, one at a time in decision order: turn, step (walls, cancellation), push the ball."""
        c = self.config
        dt = c.tick_s
        max_turn = c.robot_turn_rate_rad_per_s * c.tick_s
        top_speed = c.robot_max_speed_m_per_s
        rr = c.robot_radius_m
        rr2 = rr * rr
        half_length, half_width = c.half_length_m, c.half_width_m
        robots, others = self.robots, self._others
        # _blocked's test, made in the loop: the other robots, then the corner discs in their zones.
        robot_reach2, corner_reach2 = self._move_reach2
        corners, rc = self._corners, c.corner_disc_radius_m
        zone_x, zone_y = self._corner_zone_m
        bx, by = self.ball_x, self.ball_y  # the ball, as pushes leave it
        for i in ROBOT_ORDER:
            r = robots[i]
            cmd = commands[i]
            h0 = r.heading_rad
            turn = fmod_2pi(cmd.heading_rad - h0)  # wrap_pi, inlined
            if turn > math.pi:
                turn -= TWO_PI
            elif turn <= -math.pi:
                turn += TWO_PI
            if turn > max_turn:
                turn = max_turn
            elif turn < -max_turn:
                turn = -max_turn
            heading = r.heading_rad = h0 + turn
            fraction = cmd.speed
            fraction = 1.0 if fraction > 1.0 else 0.0 if not fraction > 0.0 else fraction  # NaN -> 0
            step_m = fraction * top_speed * dt
            dx = step_m * math.cos(heading)
            dy = step_m * math.sin(heading)
            x, y = r.x, r.y
            if abs(x + dx) + rr > half_length:
                dx = 0.0
            if abs(y + dy) + rr > half_width:
                dy = 0.0
            ax, ay = x + dx, y + dy
            bdx, bdy = bx - ax, by - ay
            dist2 = bdx * bdx + bdy * bdy
            if dist2 < rr2:
                self._push(ax, ay, bdx=bdx, bdy=bdy, dist2=dist2, speed=hypot(dx, dy) / dt, heading_rad=heading)
                bx, by = self.ball_x, self.ball_y
            if dx == 0.0 and dy == 0.0:
                r.vx = r.vy = 0.0
                continue
            blocked = False
            for other in others[i]:  # any_within(ax, ay, robots, ..., skip=r), inlined
                ox = ax - other.x
                ox2 = ox * ox
                if ox2 >= robot_reach2:
                    continue
                oy = ay - other.y
                d2 = ox2 + oy * oy
                if d2 < robot_reach2 and math.sqrt(d2) - rr < rr:
                    blocked = True
                    break
            if blocked or (
                abs(ax) > zone_x
                and abs(ay) > zone_y
                and any_within(ax, ay, corners, radius_m=rc, max_distance_m=rr, reach2_m2=corner_reach2)
            ):
                r.vx = r.vy = 0.0
                continue
            r.vx, r.vy = dx / dt, dy / dt
            r.x, r.y = ax, ay

    def _blocked(self, r: _Robot, ax: float, ay: float) -> bool:
        """Whether a centre at (ax, ay) is closer than 2R to another robot or R + 1.0 to a corner disc:
        pymunk's point_query((ax, ay), R, r.move_filter) reports a hit closer than R (contact.py).

        `_move_robots` makes this same test in its loop (the robots' any_within inlined, with the same
        operations); this is it for one robot, as the tests ask it."""
        rr = self.config.robot_radius_m
        robot_reach2, corner_reach2 = self._move_reach2
        if any_within(ax, ay, self.robots, radius_m=rr, max_distance_m=rr, reach2_m2=robot_reach2, skip=r):
            return True
        zone_x, zone_y = self._corner_zone_m
        if abs(ax) > zone_x and abs(ay) > zone_y:
            return any_within(
                ax,
                ay,
                self._corners,
                radius_m=self.config.corner_disc_radius_m,
                max_distance_m=rr,
                reach2_m2=corner_reach2,
            )
        return False

    def _push(
        self, ax: float, ay: float, *, bdx: float, bdy: float, dist2: float, speed: float, heading_rad: float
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
        append = out.append  # one item at a time: no tuple a robot
        for r in self.robots:
            append(r.x)
            append(r.y)
            append(wrap_2pi(r.heading_rad))
            append(r.vx)
            append(r.vy)
        return tuple(out)

    def write_snapshot(self, out: BytesWriter) -> None:
        """Write `snapshot`'s numbers to `out` as little-endian doubles (the recorder's rows, a tick at a time:
        compiled, no number is boxed)."""
        write_f64_le(out, self.ball_x)
        write_f64_le(out, self.ball_y)
        write_f64_le(out, self.ball_vx)
        write_f64_le(out, self.ball_vy)
        for r in self.robots:
            write_f64_le(out, r.x)
            write_f64_le(out, r.y)
            write_f64_le(out, wrap_2pi(r.heading_rad))
            write_f64_le(out, r.vx)
            write_f64_le(out, r.vy)
