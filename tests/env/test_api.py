"""The environments pass PettingZoo's and Gymnasium's own API checks, in every action and observation kind."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test

import soccerlog.env
from soccerlog.env import ENV_ID, FEATURE_NAMES, N_FEATURES, SoccerBotsEnv, SoccerBotsParallelEnv

KINDS = [("discrete", "box"), ("discrete", "discrete"), ("box", "box"), ("box", "discrete")]


@pytest.mark.parametrize(("action_kind", "observation_kind"), KINDS)
def test_parallel_api_test_passes(action_kind, observation_kind):
    env = soccerlog.env.parallel_env(
        opponent="brian", seconds=15.0, action_kind=action_kind, observation_kind=observation_kind
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the test warns where it finds a fault it does not assert
        parallel_api_test(env, num_cycles=200)  # 15 s = 150 steps: every cycle until the end, twice


def test_aec_form_passes_pettingzoo_api_test():
    env = soccerlog.env.env(opponent="null", seconds=3.0)
    api_test(env, num_cycles=100)


@pytest.mark.parametrize(("action_kind", "observation_kind"), KINDS)
def test_gymnasium_check_env_passes_on_the_registered_env(action_kind, observation_kind):
    env = gymnasium.make(
        ENV_ID, opponent="brian", seconds=5.0, action_kind=action_kind, observation_kind=observation_kind
    )
    assert isinstance(env.unwrapped, SoccerBotsEnv) and env.spec is not None and env.spec.id == ENV_ID
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_spaces_by_kind():
    par = SoccerBotsParallelEnv()
    assert par.possible_agents == ["player_1", "player_2", "player_3", "player_4"]
    assert par.action_space("player_1") == gymnasium.spaces.Discrete(5)
    assert par.observation_space("player_1").shape == (N_FEATURES,) == (len(FEATURE_NAMES),) == (29,)
    assert par.observation_space("player_2") is par.observation_space("player_2")
    everyone = SoccerBotsParallelEnv(players=(0, 1, 2, 3, 4), observation_kind="discrete", action_kind="box")
    assert everyone.possible_agents[0] == "player_0"
    assert everyone.observation_space("player_0") == gymnasium.spaces.Discrete(1296)
    assert everyone.action_space("player_0").shape == (3,)
    gym = SoccerBotsEnv(players=(0, 1, 2, 3, 4))
    assert gym.action_space == gymnasium.spaces.MultiDiscrete([5] * 5)
    assert gym.observation_space.shape == (5, 29)
    with pytest.raises(KeyError, match="unknown agent 'player_0'"):
        par.action_space("player_0")


def test_box_observations_read_the_world_in_the_attacking_frame():
    """At kick-off both sides see the same picture (the field turned half round for east)."""
    west = SoccerBotsParallelEnv(opponent="null", side="west", seconds=2.0)
    east = SoccerBotsParallelEnv(opponent="null", side="east", seconds=2.0)
    ow, _ = west.reset(seed=1)
    oe, _ = east.reset(seed=1)
    names = list(FEATURE_NAMES)
    w1, e1 = ow["player_1"], oe["player_1"]
    assert w1[names.index("x")] == pytest.approx(-0.5) and e1[names.index("x")] == pytest.approx(-0.5)
    # west kicks off, east receives: player 1's kick-off spot (-0.5, 0) and receive spot (-0.5, 0.25),
    # which east sees mirrored; everyone faces the opponent goal (1.37, 0)
    assert w1[names.index("y")] == 0.0 and e1[names.index("y")] == pytest.approx(-0.25)
    assert w1[names.index("heading_cos")] == pytest.approx(1.0)
    toward_goal = np.array([1.37 + 0.5, 0.25]) / np.hypot(1.87, 0.25)
    assert e1[names.index("heading_cos")] == pytest.approx(toward_goal[0], abs=1e-6)
    assert e1[names.index("heading_sin")] == pytest.approx(toward_goal[1], abs=1e-6)
    assert e1[names.index("ball_x")] == 0.0 and w1[names.index("opp0_x")] == pytest.approx(1.2)
    assert w1[names.index("time_left_s")] == pytest.approx(2.0)
    obs, *_ = west.step(dict.fromkeys(west.agents, 0))
    assert obs["player_1"][names.index("time_left_s")] == pytest.approx(1.5)
    assert np.all(west.observation_space("player_1").contains(obs["player_1"]))
    state = west.state()
    assert state.shape == (54,) and state[4 + 5 * 1] == pytest.approx(obs["player_1"][names.index("x")])
