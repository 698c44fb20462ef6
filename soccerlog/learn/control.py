"""The per-tick control of a team's learners: what ``LearnerTeam`` and the environment (``soccerlog.env``) share.

Each tick, every learner plays its current action (``learn/actions.py``) as a command, under the two team
rules that keep the actions from gridlock:

- only one robot plays the ball: among the learners whose current action is a ball action (attack or a
  pass), the one closest to the ball (the lowest player on a tie) is the *ball player*; the others hold off;
- unstick: a learner that commands at least ``STUCK_SPEED`` of top speed but has moved less than
  ``STUCK_MOVE_M`` a tick for ``STUCK_TICKS`` ticks drives off in a random direction (drawn from the
  team's generator) for ``ESCAPE_TICKS`` ticks, without kicking.

Each tick's ball player and whether it kicked (its command carries a kick: the actions kick only when the
ball is in the kick zone, so the ball is struck) stay on the object (``ball_player``, ``ball_player_kicked``)
until the next tick: the learning team's event decisions read them (``learn/team.py``), as they read
``opponents_hold_ball``.

Players that do not learn (by default player 0) are SibHeteroG's goalie (``teams.sibhetero.decide``).
Motor control (``motor_commands``: heading, speed and kick given directly, as the environment's ``Box``
actions) plays the commands as given: neither rule applies, they belong to the discrete actions.

>>> control = LearnerControl()
>>> control.players
(1, 2, 3, 4)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

import numpy as np

from soccerlog.learn.actions import BALL_ACTIONS, ROBOT_RADIUS_M, act
from soccerlog.sim.exact import hypot_lt
from soccerlog.sim.types import Command, Observation, command
from soccerlog.teams import sibhetero
from soccerlog.teams.geometry import extend

STUCK_SPEED: Final = 0.2  # commanding at least this fraction of top speed ...
STUCK_MOVE_M: Final = 0.001  # ... while moving less than this per tick ...
STUCK_TICKS: Final = 10  # ... for this many ticks: stuck
ESCAPE_TICKS: Final = 5  # then drive off in a random direction for this many ticks

LEARNER_PLAYERS: tuple[int, ...] = (1, 2, 3, 4)  # the default learners; player 0 is the hand-coded goalie
ALL_PLAYERS: tuple[int, ...] = (0, 1, 2, 3, 4)


class LearnerControl:
    """Commands of one team's five robots each tick, from the learners' current actions.

    `players`: the learning players in ascending order (the rest play SibHeteroG's goalie). Learner j is
    ``players[j]``; `actions` and `states` are given per learner, in that order. The unstick memory is the
    object's: call `reset` with the team's generator before each game.
    """

    def __init__(self, players: Sequence[int] = LEARNER_PLAYERS) -> None:
        players = tuple(int(p) for p in players)
        if not players or list(players) != sorted(set(players)) or not set(players) <= set(ALL_PLAYERS):
            raise ValueError(f"learning players must be distinct player numbers 0..4 in ascending order, got {players}")
        self.players = players
        self._slot = [players.index(p) if p in players else -1 for p in ALL_PLAYERS]
        self.rng = np.random.default_rng(0)
        self.ball_player = -1  # the learner (index into `players`) that played the ball in the last tick, or -1
        self.ball_player_kicked = False  # ... and whether its command in that tick kicked
        self.reset(self.rng)

    def reset(self, rng: np.random.Generator) -> None:
        """Forget the unstick memory; escapes draw their headings from `rng` (the team's generator)."""
        n = len(self.players)
        self.rng = rng
        self._last_xy: list[tuple[float, float] | None] = [None] * n
        self._stuck = [0] * n
        self._escape_left = [0] * n
        self._escape_heading = [0.0] * n
        self._last_speed = [0.0] * n
        self.ball_player = -1
        self.ball_player_kicked = False

    def commands(
        self, observations: Sequence[Observation], actions: Sequence[int], states: Sequence[int]
    ) -> list[Command]:
        """The five commands (by player number) of one tick: each learner plays its action (logged with its
        action and state), under the one-ball-player and unstick rules; the others are goalies."""
        field = [observations[p] for p in self.players]
        ball_player = ball_player_of(field, actions)
        kicked = False
        out: list[Command] = []
        for p, o in enumerate(observations):
            j = self._slot[p]
            if j < 0:
                out.append(sibhetero.decide(o))
                continue
            heading, speed, kick, _, _ = self._unstick(j, o, act(actions[j], o, ball_player=ball_player == j))
            if j == ball_player:
                kicked = kick
            out.append(command(heading, speed, kick=kick, action=actions[j], state=states[j]))
        self.ball_player, self.ball_player_kicked = ball_player, kicked
        return out

    def motor_commands(
        self, observations: Sequence[Observation], motors: Sequence[Command], states: Sequence[int]
    ) -> list[Command]:
        """The five commands of one tick when the learners command their motors directly (`motors`, per
        learner; logged with action -1 and their `states`); the others are goalies."""
        out: list[Command] = []
        for p, o in enumerate(observations):
            j = self._slot[p]
            if j < 0:
                out.append(sibhetero.decide(o))
            else:
                heading, speed, kick, _, _ = motors[j]
                out.append(command(heading, speed, kick=kick, action=-1, state=states[j]))
        return out

    def _unstick(self, j: int, o: Observation, cmd: Command) -> Command:
        """The command after the unstick rule (see the module docs): an escaping robot does not kick."""
        last = self._last_xy[j]
        self._last_xy[j] = o.position
        if last is not None and self._last_speed[j] >= STUCK_SPEED and self._escape_left[j] == 0:
            moved_little = hypot_lt(o.position[0] - last[0], o.position[1] - last[1], STUCK_MOVE_M)
            self._stuck[j] = self._stuck[j] + 1 if moved_little else 0
        else:
            self._stuck[j] = 0
        if self._stuck[j] >= STUCK_TICKS:
            self._stuck[j] = 0
            self._escape_left[j] = ESCAPE_TICKS
            self._escape_heading[j] = float(self.rng.uniform(0.0, 2.0 * math.pi))
        if self._escape_left[j] > 0:
            self._escape_left[j] -= 1
            self._last_speed[j] = 1.0
            return command(self._escape_heading[j], 1.0, kick=False)
        self._last_speed[j] = cmd.speed
        return cmd


def ball_player_of(field: Sequence[Observation], actions: Sequence[int]) -> int:
    """The learner (index into `field`) on a ball action closest to the ball (the lowest on a tie), or -1."""
    best, best_d2 = -1, math.inf
    for j, (o, a) in enumerate(zip(field, actions, strict=True)):
        if a in BALL_ACTIONS:
            d2 = o.ball[0] * o.ball[0] + o.ball[1] * o.ball[1]
            if d2 < best_d2:
                best, best_d2 = j, d2
    return best


def opponents_hold_ball(o: Observation, radius_m: float) -> bool:
    """Seen from observation `o`: an opponent's centre is within `radius_m` of the ball's and no robot of
    `o`'s team is (the metrics' possession rule, ``dx*dx + dy*dy <= r*r``: their states lost and opp)."""
    bx, by = o.ball
    r2 = radius_m * radius_m
    if bx * bx + by * by <= r2:
        return False
    for rim in o.mates:
        cx, cy = extend(rim, ROBOT_RADIUS_M)
        if (bx - cx) * (bx - cx) + (by - cy) * (by - cy) <= r2:
            return False
    for rim in o.opponents:
        cx, cy = extend(rim, ROBOT_RADIUS_M)
        if (bx - cx) * (bx - cx) + (by - cy) * (by - cy) <= r2:
            return True
    return False
