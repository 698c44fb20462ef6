"""The per-tick control the learning team and the environment share."""

from __future__ import annotations

import numpy as np
import pytest

from soccerlog.learn.actions import Action
from soccerlog.learn.control import LearnerControl, ball_player_of
from soccerlog.sim import SimConfig, World
from soccerlog.sim.types import Command
from soccerlog.teams import sibhetero


def test_goalie_and_learners():
    world = World(SimConfig(), np.random.default_rng(0))
    obs = world.observations("west")
    control = LearnerControl()
    control.reset(np.random.default_rng(1))
    out = control.commands(obs, [int(Action.ATTACK)] * 4, [7, 8, 9, 10])
    assert out[0] == sibhetero.decide(obs[0])  # player 0 is SibHeteroG's goalie, logged as no action
    assert [c.action for c in out] == [-1, 0, 0, 0, 0] and [c.state for c in out] == [-1, 7, 8, 9, 10]
    # one ball player: the attacker closest to the ball heads for it at full speed, the others hold off
    ball_player = ball_player_of(obs[1:], [0] * 4)
    assert ball_player == 2  # player 3 at (-0.15, 0) is closest to the centre
    everyone = LearnerControl((0, 1, 2, 3, 4))
    out = everyone.commands(obs, [int(Action.DEFEND)] * 5, [-1] * 5)
    assert [c.action for c in out] == [2] * 5
    motors = everyone.motor_commands(obs, [out[0]._replace(kick=True)] * 5, [1, 2, 3, 4, 5])
    assert all(c.kick and c.action == -1 for c in motors) and motors[4].state == 5


@pytest.mark.parametrize("players", [(), (2, 1), (1, 1), (1, 5)])
def test_bad_players(players):
    with pytest.raises(ValueError, match="learning players"):
        LearnerControl(players)


def test_motor_commands_play_the_learners_motors_as_given_and_the_goalie_as_sibhetero():
    world = World(SimConfig(), np.random.default_rng(0))
    obs = world.observations("east")
    control = LearnerControl((1, 3))
    motors = [Command(0.5, 0.25, True), Command(-1.0, 1.0, False)]
    out = control.motor_commands(obs, motors, [11, 33])
    assert out[1] == Command(0.5, 0.25, True, -1, 11) and out[3] == Command(-1.0, 1.0, False, -1, 33)
    for p in (0, 2, 4):  # the players that do not learn play SibHeteroG's goalie
        assert out[p] == sibhetero.decide(obs[p])
