"""The learner's five actions: Braitenberg vector behaviours built from "aggression" and "fear".

Each action sums an *aggression* vector (attraction toward a target point, full strength beyond
``ARRIVE_M`` and fading to zero at the point, so a robot settles there) and a *fear* vector (repulsion
from robots within ``FEAR_M`` of my rim and from walls within ``FEAR_WALL_M``); the robot heads along the
sum at a speed of its length (capped at 1). All vectors are relative to the robot, in global axes, as
the observation gives them. Every action plays the mirror image (x -> -x, same player numbers) of its
play on the other side, as the simulator places the teams; all but holding off also play the half-turned
image (x, y -> -x, -y), the symmetry of the simulator's counter-clockwise noise.

- attack: the ball player heads for the point behind the ball on the line from the opponent goal
  (then for the ball itself) and kicks when lined up on the goal mouth; the others hold off.
- support: behind and beside the teammate nearest the ball (``SUPPORT_BACK_M`` toward my own goal,
  ``SUPPORT_SIDE_M`` toward the middle of the field); never kicks.
- defend: between the ball and my own goal, ``DEFEND_M`` from the ball (half way when the ball is
  closer to the goal than that); kicks to clear, when heading away from my own goal.
- pass_closest: the ball player gets behind the ball on the line from the closest field teammate and
  kicks when lined up on it; the others hold off.
- pass_forward: as pass_closest, to the field teammate closest to the opponent goal.

Two rules keep the team from gridlock (a feasibility prototype needed both):

- Only one robot goes for the ball: among the field players whose current action is a ball action
  (attack or a pass), the one closest to the ball is the *ball player* (the team decides, see
  ``team.py``). Every other robot on a ball action *holds off*: it waits ``HOLD_BACK_M`` behind the ball
  toward its own goal, spread across the field by player number (in global y, as the simulator's
  mirrored kick-off places the players: see ``hold_off``).
- The ball player feels no fear of opponents (it has to reach the ball past them), only of teammates.

Unstick (a robot commanding speed that has not moved for a while drives off in a random direction) is
a team rule too, in ``team.py``: it needs memory and the team's generator.
"""

from __future__ import annotations

import math
from enum import IntEnum
from typing import Final

from soccerlog.sim.exact import hypot, hypot_lt
from soccerlog.sim.types import Command, Observation, Vec, command
from soccerlog.teams.geometry import add, angle, angle_between, extend, norm, norm_le, scale, sub, unit, with_length

ROBOT_RADIUS_M: Final = 0.06
HALF_LENGTH_M, HALF_WIDTH_M = 1.37, 0.7625
GOAL_HALF_WIDTH_M: Final = 0.25

ARRIVE_M: Final = 0.10  # aggression fades to zero inside this distance of the target
FEAR_M: Final = 0.15  # rim distance below which another robot repels
FEAR_WALL_M: Final = 0.08  # distance of my rim from a wall below which the wall repels
W_FEAR: Final = 1.0
KICK_DIST_M: Final = 0.066  # closer than this to the ball, head for the ball itself (as SibHeteroG)
SPOT_M: Final = 0.06  # the approach point this far behind the ball on the aim line (geometry.kickspot)
SHOT_MARGIN_M: Final = 0.05  # a shot is lined up when the heading ray passes this far inside a post
MIN_SHOT_TOLERANCE_RAD: Final = 0.12  # ... or within this angle of the goal centre, whichever is wider
PASS_TOLERANCE_RAD: Final = 0.25
CLEAR_MIN_COS: Final = 0.3  # a clearance heads at least this much (cosine) toward the opponents' end
SUPPORT_BACK_M: Final = 0.25
SUPPORT_SIDE_M: Final = 0.30
DEFEND_M: Final = 0.35
HOLD_BACK_M: Final = 0.30
HOLD_SPREAD_M: Final = (0.0, 0.30, -0.30, 0.15, -0.15)  # by player number, global y: the same wing on both sides
FIELD_MARGIN_M: Final = 0.10  # targets are kept this far inside the walls


class Action(IntEnum):
    """The five actions, in table-column order."""

    ATTACK = 0
    SUPPORT = 1
    DEFEND = 2
    PASS_CLOSEST = 3
    PASS_FORWARD = 4


N_ACTIONS: Final = len(Action)
ACTION_NAMES: tuple[str, ...] = tuple(a.name.lower() for a in Action)
BALL_ACTIONS: Final = frozenset({Action.ATTACK, Action.PASS_CLOSEST, Action.PASS_FORWARD})


def action_by_name(name: str) -> Action:
    """The action called `name` (``attack``, ``support``, ...); ValueError for an unknown one."""
    try:
        return Action[name.upper()]
    except KeyError:
        raise ValueError(f"unknown action {name!r}; actions: {', '.join(ACTION_NAMES)}") from None


# ------------------------------------------------------------------------------------------- vectors
def aggression(target: Vec) -> Vec:
    """Attraction toward `target` (relative): length 1 beyond ARRIVE_M, fading linearly to 0 at it."""
    d = norm(target)
    return with_length(target, min(1.0, d / ARRIVE_M))


def fear(o: Observation, *, opponents: bool = True) -> Vec:
    """Repulsion from robots whose rim is within FEAR_M (teammates always, opponents if asked) and from
    walls within FEAR_WALL_M of my rim; each grows linearly from 0 at the edge to 1 at contact."""
    fx = fy = 0.0
    for vx, vy in o.mates + o.opponents if opponents else o.mates:
        if not hypot_lt(vx, vy, FEAR_M):  # most robots are farther: no exact length needed for them
            continue
        r = hypot(vx, vy)
        if r > 0.0:
            k = (FEAR_M - r) / (FEAR_M * r)
            fx -= vx * k
            fy -= vy * k
    x, y = o.position
    lim_x, lim_y = HALF_LENGTH_M - ROBOT_RADIUS_M, HALF_WIDTH_M - ROBOT_RADIUS_M
    if lim_x - x < FEAR_WALL_M:
        fx -= (FEAR_WALL_M - max(lim_x - x, 0.0)) / FEAR_WALL_M
    if lim_x + x < FEAR_WALL_M:
        fx += (FEAR_WALL_M - max(lim_x + x, 0.0)) / FEAR_WALL_M
    if lim_y - y < FEAR_WALL_M:
        fy -= (FEAR_WALL_M - max(lim_y - y, 0.0)) / FEAR_WALL_M
    if lim_y + y < FEAR_WALL_M:
        fy += (FEAR_WALL_M - max(lim_y + y, 0.0)) / FEAR_WALL_M
    return (fx, fy)


def steer(v: Vec, *, kick: bool = False) -> Command:
    """Head along `v` at a speed of its length (capped at 1)."""
    return command(angle(v), min(norm(v), 1.0), kick=kick)


# ------------------------------------------------------------------------------------------- targets
def _frame(o: Observation) -> float:
    return 1.0 if o.side == "west" else -1.0


def _inside(o: Observation, target: Vec) -> Vec:
    """`target` (relative) moved inside the field by FIELD_MARGIN_M where it lies beyond."""
    x, y = target[0] + o.position[0], target[1] + o.position[1]
    lim_x, lim_y = HALF_LENGTH_M - FIELD_MARGIN_M, HALF_WIDTH_M - FIELD_MARGIN_M
    x, y = max(-lim_x, min(lim_x, x)), max(-lim_y, min(lim_y, y))
    return (x - o.position[0], y - o.position[1])


def field_mates(o: Observation) -> list[Vec]:
    """The centres of my field teammates (players 1..4 but me), in player order."""
    mates = o.mates if o.player == 0 else o.mates[1:]  # the goalie, player 0, comes first unless I am it
    return [extend(m, ROBOT_RADIUS_M) for m in mates]


def closest_mate(o: Observation) -> Vec | None:
    """The centre of the field teammate closest to me."""
    return min(field_mates(o), key=norm, default=None)


def forward_mate(o: Observation) -> Vec | None:
    """The centre of the field teammate closest to the opponent goal."""
    g = o.opp_goal
    return min(field_mates(o), key=lambda c: hypot(g[0] - c[0], g[1] - c[1]), default=None)


def hold_off(o: Observation) -> Vec:
    """Where a robot on a ball action waits while another plays the ball: behind the ball, spread across
    the field by player number in *global* y, not the attacking frame's: the simulator places the east team
    as the west team's mirror image (x -> -x, player 2 on the north wing on both sides), so each player
    waits on the same wing it starts on, whichever side it plays (a spread turned with the attacking frame
    sent the east team's holders to the other wing: always-attack scored 15.4 goals a game against Null
    Team playing east, 4.9 west; experiments/side_cause.py)."""
    a = _frame(o)
    spot = add(o.ball, (-a * HOLD_BACK_M, HOLD_SPREAD_M[o.player]))
    return _inside(o, spot)


def approach(o: Observation, aim: Vec) -> Vec:
    """The ball player's target: the point SPOT_M behind the ball on the line from `aim` through the
    ball, then the ball itself once within KICK_DIST_M (as SibHeteroG's kickspot rule)."""
    b = o.ball
    if norm_le(b, KICK_DIST_M):
        return b
    return add(b, scale(unit(sub(b, aim)), SPOT_M))


def shot_lined_up(o: Observation) -> bool:
    """My heading ray passes inside the goal mouth (SHOT_MARGIN_M inside a post), or within
    MIN_SHOT_TOLERANCE_RAD of the goal centre."""
    g = o.opp_goal
    tolerance = max(math.atan2(GOAL_HALF_WIDTH_M - SHOT_MARGIN_M, norm(g)), MIN_SHOT_TOLERANCE_RAD)
    return angle_between(o.heading_rad, angle(g)) < tolerance


def pass_lined_up(o: Observation, receiver: Vec) -> bool:
    """My heading points from the ball at the receiver within PASS_TOLERANCE_RAD."""
    return angle_between(o.heading_rad, angle(sub(receiver, o.ball))) < PASS_TOLERANCE_RAD


# ------------------------------------------------------------------------------------------- actions
def attack(o: Observation, *, ball_player: bool) -> Command:
    """Get behind the ball toward the opponent goal and push it there; shoot when lined up."""
    if not ball_player:
        return steer(add(aggression(hold_off(o)), scale(fear(o), W_FEAR)))
    v = add(aggression(approach(o, o.opp_goal)), scale(fear(o, opponents=False), W_FEAR))
    return steer(v, kick=o.can_kick and shot_lined_up(o))


def support(o: Observation, *, ball_player: bool = False) -> Command:
    """Take a place behind and beside the teammate nearest the ball."""
    mates = field_mates(o)
    if not mates:
        return steer(scale(fear(o), W_FEAR))
    b = o.ball
    lead = min(mates, key=lambda c: hypot(b[0] - c[0], b[1] - c[1]))
    a = _frame(o)
    lead_y = lead[1] + o.position[1]
    side = -1.0 if lead_y > 0.0 else 1.0  # beside it, toward the middle of the field
    spot = _inside(o, add(lead, (-a * SUPPORT_BACK_M, side * SUPPORT_SIDE_M)))
    return steer(add(aggression(spot), scale(fear(o), W_FEAR)))


def defend(o: Observation, *, ball_player: bool = False) -> Command:
    """Take a point between the ball and my own goal; clear the ball away from the goal if it comes."""
    b, goal = o.ball, o.own_goal
    gap = norm(sub(goal, b))
    spot = add(b, with_length(sub(goal, b), min(DEFEND_M, 0.5 * gap)))
    clear = o.can_kick and _frame(o) * math.cos(o.heading_rad) > CLEAR_MIN_COS
    return steer(add(aggression(spot), scale(fear(o), W_FEAR)), kick=clear)


def _pass(o: Observation, *, ball_player: bool, receiver: Vec | None) -> Command:
    if not ball_player or receiver is None:
        return steer(add(aggression(hold_off(o)), scale(fear(o), W_FEAR)))
    v = add(aggression(approach(o, receiver)), scale(fear(o, opponents=False), W_FEAR))
    return steer(v, kick=o.can_kick and pass_lined_up(o, receiver))


def pass_closest(o: Observation, *, ball_player: bool) -> Command:
    """Get behind the ball on the line from the closest field teammate; kick when lined up on it."""
    return _pass(o, ball_player=ball_player, receiver=closest_mate(o))


def pass_forward(o: Observation, *, ball_player: bool) -> Command:
    """Get behind the ball on the line from the teammate closest to the opponent goal; kick when lined up."""
    return _pass(o, ball_player=ball_player, receiver=forward_mate(o))


BEHAVIOURS = {
    Action.ATTACK: attack,
    Action.SUPPORT: support,
    Action.DEFEND: defend,
    Action.PASS_CLOSEST: pass_closest,
    Action.PASS_FORWARD: pass_forward,
}


_BY_INDEX: Final = tuple(BEHAVIOURS[a] for a in Action)  # what `act` looks up: an enum call per robot and tick costs


def act(action: int, o: Observation, *, ball_player: bool) -> Command:
    """The command of `action` for one robot this tick (its action and state fields left at -1)."""
    if not 0 <= action < N_ACTIONS:
        raise ValueError(f"{action} is not an action (0..{N_ACTIONS - 1})")
    return _BY_INDEX[action](o, ball_player=ball_player)
