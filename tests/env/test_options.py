"""The options for standard learners (docs/env.md): normalised observations, symmetric motor actions and the
reward options (scale, goal weight, potential shaping); each checked, recorded, and off by default."""

from __future__ import annotations

import json
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import recorder
from soccerlog.cli.main import main
from soccerlog.env import ENV_ID, FEATURE_NAMES, EnvSettings, SoccerBotsEnv, SoccerBotsParallelEnv
from soccerlog.env.settings import LEARNER_OPTION_DEFAULTS
from soccerlog.env.spaces import GOAL_SCALE, MARGIN_M
from soccerlog.infra.errors import UserError
from soccerlog.learn.offline import log_settings
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights
from soccerlog.sim.config import SimConfig

NAMES = list(FEATURE_NAMES)
ZERO = Weights(np.zeros(12))


def play(actions_of, steps: int | None = None, seed: int = 1, **settings) -> tuple[list, list, list]:
    """(observations, rewards, infos) of player_1 over an episode (or its first `steps` steps); actions_of(k)
    gives every agent's action at step k."""
    env = SoccerBotsParallelEnv(**settings)
    obs, _ = env.reset(seed=seed)
    observations, rewards, infos = [obs["player_1"]], [], []
    k = 0
    while env.agents and (steps is None or k < steps):
        obs, r, _, _, info = env.step(dict.fromkeys(env.agents, actions_of(k)))
        observations.append(obs["player_1"])
        rewards.append(r["player_1"])
        infos.append(info["player_1"])
        k += 1
    env.close()
    return observations, rewards, infos


def attack(k: int) -> int:
    return 0


# --------------------------------------------------------------------------------------------- defaults
def test_defaults_leave_settings_and_log_config_as_they_were():
    d = EnvSettings().to_dict()
    assert set(d) == {
        "opponent",
        "side",
        "seconds",
        "decision_ticks",
        "weights",
        "seed",
        "action_kind",
        "observation_kind",
        "players",
    }
    assert EnvSettings().paper_reward and set(LEARNER_OPTION_DEFAULTS) <= set(EnvSettings.__dataclass_fields__)
    explicit = EnvSettings(**LEARNER_OPTION_DEFAULTS)
    assert explicit == EnvSettings() and explicit.to_dict() == d


def test_explicit_defaults_play_the_same_episode_bit_for_bit():
    base = play(attack, opponent="null", seconds=8.0)
    same = play(attack, opponent="null", seconds=8.0, **LEARNER_OPTION_DEFAULTS)
    assert base[1] == same[1] and all(np.array_equal(a, b) for a, b in zip(base[0], same[0], strict=True))
    assert sum(i["scored"] for i in base[2]) > 0  # the episode has goals (the goal terms are exercised)


# --------------------------------------------------------------------------------------- observations
def test_normalized_observations_are_the_features_scaled_into_their_bounds():
    raw_obs, _, raw_infos = play(attack, opponent="null", seconds=30.0)
    norm_obs, _, _ = play(attack, opponent="null", seconds=30.0, normalize_observations=True)
    env = SoccerBotsParallelEnv(normalize_observations=True, seconds=30.0)
    space = env.observation_space("player_1")
    assert (space.low[:26] == -1).all() and (space.low[26:] == 0).all() and (space.high == 1).all()
    c = SimConfig()
    hx, hy = c.half_length_m + MARGIN_M, c.half_width_m + MARGIN_M
    for raw, norm in zip(raw_obs, norm_obs, strict=True):
        assert space.contains(norm)
        raw = raw.astype(np.float64)
        assert norm[NAMES.index("x")] == pytest.approx(raw[NAMES.index("x")] / hx, abs=1e-6)
        assert norm[NAMES.index("opp4_y")] == pytest.approx(raw[NAMES.index("opp4_y")] / hy, abs=1e-6)
        assert norm[NAMES.index("ball_vx")] == pytest.approx(raw[NAMES.index("ball_vx")], abs=1e-6)  # bound 1 m/s
        assert norm[NAMES.index("heading_sin")] == raw[NAMES.index("heading_sin")]
        g = raw[NAMES.index("goals_for")]
        assert norm[NAMES.index("goals_for")] == pytest.approx(g / (g + GOAL_SCALE), abs=1e-6)
        assert norm[NAMES.index("time_left_s")] == pytest.approx(raw[NAMES.index("time_left_s")] / 30.0, abs=1e-6)
    assert norm_obs[0][NAMES.index("time_left_s")] == 1.0 and norm_obs[-1][NAMES.index("time_left_s")] == 0.0
    assert raw_infos[-1]["goals_for"] > 0 and 0 < norm_obs[-1][NAMES.index("goals_for")] < 1


def test_gymnasium_env_with_normalized_observations_has_matching_bounds():
    gym = SoccerBotsEnv(opponent="brian", seconds=2.0, normalize_observations=True)
    assert gym.observation_space.shape == (4, 29)
    assert gym.observation_space.low.min() == -1 and gym.observation_space.high.max() == 1
    obs, _ = gym.reset(seed=0)
    assert gym.observation_space.contains(obs)


# -------------------------------------------------------------------------------------------- actions
def test_symmetric_actions_are_the_native_motor_commands_rescaled():
    env = SoccerBotsParallelEnv(action_kind="box", symmetric_actions=True)
    space = env.action_space("player_1")
    assert (space.low == -1).all() and (space.high == 1).all() and space.shape == (3,)
    native = [np.array([0.3, 1.0, 1.0]), np.array([-0.6, 0.5, 0.0]), np.array([0.9, 0.25, 0.7])]
    symmetric = [np.array([0.3, 1.0, 1.0]), np.array([-0.6, 0.0, -1.0]), np.array([0.9, -0.5, 0.4])]
    a = play(lambda k: native[k % 3], seconds=6.0, opponent="brian", action_kind="box")
    b = play(lambda k: symmetric[k % 3], seconds=6.0, opponent="brian", action_kind="box", symmetric_actions=True)
    assert a[1] == b[1] and all(np.array_equal(x, y) for x, y in zip(a[0], b[0], strict=True))
    gym = SoccerBotsEnv(action_kind="box", symmetric_actions=True, seconds=1.0)
    assert (gym.action_space.low == -1).all() and gym.action_space.shape == (4, 3)


def test_symmetric_actions_reject_a_value_outside_minus_one_one():
    env = SoccerBotsParallelEnv(action_kind="box", symmetric_actions=True, seconds=1.0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"each in \[-1, 1\] \(symmetric_actions\)"):
        env.step(dict.fromkeys(env.agents, np.array([0.0, -1.5, 0.0])))


def test_flat_spaces_make_the_gymnasium_boxes_one_dimensional_player_after_player():
    stacked = SoccerBotsEnv(opponent="brian", seconds=3.0, action_kind="box")
    flat = SoccerBotsEnv(opponent="brian", seconds=3.0, action_kind="box", flat_spaces=True)
    assert flat.observation_space.shape == (4 * 29,) and flat.action_space.shape == (4 * 3,)
    assert np.array_equal(flat.observation_space.high, stacked.observation_space.high.reshape(-1))
    assert np.array_equal(flat.action_space.low, stacked.action_space.low.reshape(-1))
    a, _ = stacked.reset(seed=2)
    b, _ = flat.reset(seed=2)
    motors = np.array([[0.1, 1.0, 0.0], [0.5, 0.5, 1.0], [-0.9, 1.0, 1.0], [0.0, 0.2, 0.0]], np.float32)
    for _ in range(5):
        assert np.array_equal(a.reshape(-1), b) and flat.observation_space.contains(b)
        a, ra, *_ = stacked.step(motors)
        b, rb, *_ = flat.step(motors.reshape(-1))
        assert ra == rb
    with pytest.raises(ValueError, match="one motor row per player"):
        flat.step(motors)  # the stacked shape is not the flat space's
    discrete = SoccerBotsEnv(seconds=1.0, flat_spaces=True, observation_kind="discrete")
    assert discrete.observation_space == gymnasium.spaces.MultiDiscrete([1296] * 4)


# --------------------------------------------------------------------------------------------- reward
def test_reward_scale_multiplies_the_step_reward():
    _, base, _ = play(attack, opponent="null", seconds=10.0, weights=PAPER_WEIGHTS)
    _, scaled, infos = play(attack, opponent="null", seconds=10.0, weights=PAPER_WEIGHTS, reward_scale=0.05)
    assert scaled == pytest.approx([0.05 * r for r in base], rel=1e-12)
    assert sum(i["immediate"] for i in infos) == pytest.approx(sum(base) - sum(i["delayed"] for i in infos))


def test_goal_weight_makes_a_goal_worth_that_much():
    _, rewards, infos = play(attack, opponent="null", seconds=20.0, weights=ZERO, goal_weight=7.5)
    goals = [i["scored"] - i["conceded"] for i in infos]
    assert sum(g != 0 for g in goals) >= 2
    assert rewards == [7.5 * g for g in goals]  # zero weights: the reward is the goals alone
    _, paper, pinfos = play(attack, opponent="null", seconds=20.0, weights=PAPER_WEIGHTS, goal_weight=100.0)
    assert paper == pytest.approx([i["immediate"] + 100.0 * i["delayed"] for i in pinfos], rel=1e-12)


@pytest.mark.parametrize("discount", [0.99, 1.0])
def test_potential_shaping_step_rewards_follow_the_potential_and_telescope(tmp_path, discount):
    """Each step's reward is sum_j g**j (g phi(t) - phi(t - 1) + goal) over its ticks, phi the paper's
    immediate reward per tick (logged by the same game under the default reward); over the episode the
    discounted step rewards telescope to g**T phi(T - 1) plus the discounted goals."""
    settings = dict(opponent="null", seconds=20.0, weights=PAPER_WEIGHTS)
    play(attack, record_dir=str(tmp_path / "paper"), **settings)
    (paper,) = (tmp_path / "paper").glob("*.mcap")
    logged = recorder.open(paper).rewards("west")
    phi, goal = logged.immediate, 3.0 * logged.delayed
    assert len(phi) == 400 and (goal != 0).sum() >= 2
    shaping = dict(shaping="potential", discount=discount, goal_weight=3.0)
    _, rewards, infos = play(attack, **settings, **shaping)
    g = EnvSettings(**settings, **shaping).tick_discount
    assert g == pytest.approx(discount**0.1)
    before = np.concatenate([[0.0], phi[:-1]])
    per_tick = g * phi - before + goal
    expected, starts = [], []
    for info in infos:
        t, n = info["tick"], info["ticks"]
        starts.append(t)
        expected.append(float((per_tick[t : t + n] * g ** np.arange(n)).sum()))
    assert rewards == pytest.approx(expected, rel=1e-9, abs=1e-9)
    discounted = sum(g**t * r for t, r in zip(starts, rewards, strict=True))
    ticks = np.arange(len(phi))
    assert discounted == pytest.approx(g ** len(phi) * phi[-1] + float((g**ticks * goal).sum()), rel=1e-9)
    assert abs(sum(rewards)) < 0.1 * abs(sum(i["immediate"] for i in infos))  # the shaping pays little net


def test_a_variant_episode_logs_its_rewards_per_tick_and_rescore_gives_them_back(tmp_path, capsys):
    """The log's reward channel holds the variant's per-tick reward (shaped part, goal part), the config its
    ``reward_variant``; the step rewards are those ticks discounted to the step and scaled; ``rescore``
    (the log's own variant by default) gives the same return."""
    kw = dict(
        opponent="null", seconds=20.0, weights=PAPER_WEIGHTS, shaping="potential", goal_weight=3.0, reward_scale=0.5
    )
    settings = EnvSettings(**kw)
    _, rewards, infos = play(attack, record_dir=str(tmp_path), **kw)
    (path,) = tmp_path.glob("*.mcap")
    log = recorder.open(path)
    assert log.config["reward_variant"] == settings.variant.to_dict()
    assert log.config["reward_variant"]["discount_per_tick"] == settings.tick_discount
    total = log.rewards("west").total
    g = settings.tick_discount
    for r, info in zip(rewards, infos, strict=True):
        t, n = info["tick"], info["ticks"]
        assert r == pytest.approx(0.5 * float((total[t : t + n] * g ** np.arange(n)).sum()), rel=1e-12, abs=1e-12)
    weights = tmp_path / "paper.json"
    weights.write_text(json.dumps(PAPER_WEIGHTS.to_dict()))
    assert main(["rescore", "--weights", str(weights), str(path), "--json"]) == 0
    west = next(r for r in json.loads(capsys.readouterr().out) if r["team"] == "west")
    assert west["return"] == pytest.approx(float(total.sum()), rel=1e-12)


def test_reward_options_are_recorded_in_the_log_and_relearned_with(tmp_path):
    env = SoccerBotsParallelEnv(
        opponent="null",
        seconds=2.0,
        record_dir=str(tmp_path),
        reward_scale=0.1,
        goal_weight=10.0,
        shaping="potential",
        normalize_observations=True,
    )
    env.reset(seed=0)
    while env.agents:
        env.step(dict.fromkeys(env.agents, 0))
    (path,) = tmp_path.glob("*.mcap")
    log = recorder.open(path)
    entry = log.config["env"]
    assert entry["reward_scale"] == 0.1 and entry["goal_weight"] == 10.0 and entry["shaping"] == "potential"
    assert entry["discount"] == 0.99 and entry["normalize_observations"] is True
    assert "symmetric_actions" not in entry
    learner = log_settings(log, "west")
    assert learner.shaping == "potential" and learner.goal_weight == 10.0 and learner.discount == 0.99
    assert learner.tick_discount == pytest.approx(EnvSettings(shaping="potential").tick_discount)
    assert log_settings(recorder.open(path), "west").decision_ticks == 10
    assert EnvSettings(shaping="potential").to_dict()["discount"] == 0.99  # the discount defines the shaping


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"reward_scale": 0.0}, "env reward_scale: must be a finite number > 0"),
        ({"reward_scale": float("inf")}, "env reward_scale"),
        ({"reward_scale": "big"}, "env reward_scale"),
        ({"goal_weight": -1.0}, r"env goal_weight: must be a number in \[0, 1e6\]"),
        ({"goal_weight": True}, "env goal_weight"),
        ({"shaping": "difference"}, "env shaping: must be one of immediate, potential"),
        ({"discount": 0.0}, r"env discount: must be a number in \(0, 1\]"),
        ({"discount": 1.5}, "env discount"),
        ({"normalize_observations": 1}, "env normalize_observations: must be true or false"),
        ({"symmetric_actions": "yes"}, "env symmetric_actions: must be true or false"),
        ({"flat_spaces": None}, "env flat_spaces: must be true or false"),
    ],
)
def test_bad_option_values_name_the_setting(settings, message):
    with pytest.raises(UserError, match=message):
        EnvSettings(**settings)


# ------------------------------------------------------------------------------------ library checks
@pytest.mark.parametrize("action_kind", ["discrete", "box"])
def test_gymnasium_check_env_passes_with_the_options(action_kind):
    env = gymnasium.make(
        ENV_ID,
        opponent="brian",
        seconds=5.0,
        action_kind=action_kind,
        symmetric_actions=True,
        flat_spaces=True,
        normalize_observations=True,
        reward_scale=0.05,
        shaping="potential",
        goal_weight=2.0,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


@pytest.mark.parametrize("action_kind", ["discrete", "box"])
def test_stable_baselines3_check_env_has_no_warning_with_the_options(action_kind):
    """Only where Stable-Baselines3 is installed (the `sb3` extra; never in `make test`)."""
    sb3_env_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    env = SoccerBotsEnv(
        opponent="brian",
        seconds=5.0,
        action_kind=action_kind,
        symmetric_actions=True,
        flat_spaces=True,
        normalize_observations=True,
        reward_scale=0.05,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_env_checker.check_env(env, warn=True)
    env.close()
