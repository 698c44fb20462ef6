"""Bad input gives clear errors: unknown opponent and other bad settings, actions outside the space,
stepping before a reset or after the end."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import soccerlog.env
from soccerlog.env import ENV_ID, EnvSettings, SoccerBotsEnv, SoccerBotsParallelEnv
from soccerlog.infra.errors import UserError


def test_unknown_opponent_lists_the_known_teams():
    with pytest.raises(UserError, match=r"unknown team 'messi'; known teams: aik, basic, brian, dteam"):
        soccerlog.env.parallel_env(opponent="messi")
    with pytest.raises(UserError, match="unknown team 'messi'"):
        gymnasium.make(ENV_ID, opponent="messi")


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"side": "north"}, "env side: must be 'west' or 'east'"),
        ({"seconds": 0.0}, "env seconds"),
        ({"seconds": float("nan")}, "env seconds"),
        ({"decision_ticks": 0}, "env decision_ticks: must be an integer >= 1"),
        ({"decision_ticks": 2.5}, "env decision_ticks"),
        ({"seed": -1}, "env seed"),
        ({"action_kind": "joystick"}, "env action_kind: must be one of discrete, box"),
        ({"observation_kind": "pixels"}, "env observation_kind"),
        ({"players": (4, 1)}, "env players: distinct player numbers 0..4 in ascending order"),
        ({"players": (1, 5)}, "env players"),
        ({"players": ()}, "env players"),
        ({"weights": {"ballPossession": 1.0}}, "env weights: missing keys"),
        ({"weights": "no/such/weights.json"}, "weights file no/such/weights.json not found"),
        ({"weights": 3}, "env weights"),
    ],
)
def test_bad_settings(settings, message):
    with pytest.raises(UserError, match=message):
        EnvSettings(**settings)


def test_unknown_setting_is_a_type_error():
    with pytest.raises(TypeError, match="opponnent"):
        SoccerBotsParallelEnv(opponnent="brian")


@pytest.mark.parametrize("bad", [5, -1, 2.0, "attack", None, True, np.array([1, 2])])
def test_discrete_actions_outside_the_space(bad):
    env = SoccerBotsParallelEnv(opponent="null", seconds=1.0)
    env.reset(seed=0)
    actions = dict.fromkeys(env.agents, 0)
    actions["player_3"] = bad
    with pytest.raises(ValueError, match=r"action of player_3: .* is outside Discrete\(5\)"):
        env.step(actions)
    env.step(dict.fromkeys(env.agents, np.int64(4)))  # numpy integers are fine; the episode goes on


@pytest.mark.parametrize("bad", [[0.0, 1.5, 0.0], [-1.1, 0.5, 0.0], [0.0, 0.5], [np.nan, 0.5, 0.5], "fast"])
def test_motor_actions_outside_the_space(bad):
    env = SoccerBotsParallelEnv(opponent="null", seconds=1.0, action_kind="box")
    env.reset(seed=0)
    actions = {a: np.array([0.0, 1.0, 0.0]) for a in env.agents}
    actions["player_2"] = bad
    with pytest.raises(ValueError, match="action of player_2: .* is outside the motor Box"):
        env.step(actions)


def test_missing_or_unknown_agents():
    env = SoccerBotsParallelEnv(opponent="null", seconds=1.0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"one action for each agent .* got \['player_1'\]"):
        env.step({"player_1": 0})
    with pytest.raises(ValueError, match="one action for each agent"):
        env.step({**dict.fromkeys(env.agents, 0), "player_0": 0})


def test_stepping_before_reset_and_after_the_end():
    env = SoccerBotsParallelEnv(opponent="null", seconds=1.0)
    with pytest.raises(RuntimeError, match="reset the environment before stepping it"):
        env.step({})
    env.reset(seed=0)
    for _ in range(2):
        _, _, terminated, truncated, _ = env.step(dict.fromkeys(env.agents, 0))
    assert all(terminated.values()) and not any(truncated.values()) and env.agents == []
    with pytest.raises(RuntimeError, match=r"the episode is over \(the game ended after 20 ticks\)"):
        env.step(dict.fromkeys(env.possible_agents, 0))
    env.reset()  # and a reset starts the next one
    assert env.agents == env.possible_agents


def test_gymnasium_env_bad_actions_and_the_end():
    env = SoccerBotsEnv(opponent="null", seconds=0.5)
    with pytest.raises(RuntimeError, match="reset the environment"):
        env.step(np.zeros(4, dtype=np.int64))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"outside MultiDiscrete\(\[5 5 5 5\]\)"):
        env.step(np.zeros(3, dtype=np.int64))
    with pytest.raises(ValueError, match="outside Discrete"):
        env.step(np.array([0, 0, 7, 0]))
    *_, terminated, truncated, info = env.step(np.zeros(4, dtype=np.int64))
    assert terminated and not truncated and info["ticks"] == 10
    with pytest.raises(RuntimeError, match="the episode is over"):
        env.step(np.zeros(4, dtype=np.int64))
