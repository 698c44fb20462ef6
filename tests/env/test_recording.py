"""Every episode as a soccerlog log: ``info``, ``rescore``, ``export --table decisions``, ``view`` and ``learn``
work on it; an unfinished episode is logged as interrupted; logs are never overwritten."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import polars as pl
import pytest

import recorder
from soccerlog.cli.main import main
from soccerlog.env import SoccerBotsParallelEnv
from soccerlog.learn.actions import ACTION_NAMES
from tests.analysis.conftest import Rrd

ROOT = Path(__file__).parent.parent.parent
EQUAL = str(ROOT / "sample_logs" / "weights" / "equal.json")


@pytest.fixture(scope="module")
def episode(tmp_path_factory) -> tuple[Path, list[float], list[dict[str, int]]]:
    """A 40-s episode of random actions against brian under equal weights; its log, step rewards and actions."""
    folder = tmp_path_factory.mktemp("episodes")
    env = SoccerBotsParallelEnv(opponent="brian", seconds=40.0, record_dir=str(folder), weights=EQUAL)
    rng = np.random.default_rng(0)
    env.reset(seed=3)
    rewards, actions = [], []
    while env.agents:
        taken = {a: int(rng.integers(5)) for a in env.agents}
        _, r, _, _, _ = env.step(taken)
        rewards.append(r["player_1"])
        actions.append(taken)
    (path,) = folder.glob("*.mcap")
    return path, rewards, actions


def test_the_episode_log_holds_every_tick_and_every_decision_taken(episode):
    path, rewards, actions = episode
    log = recorder.open(path)
    assert log.verify() == [] and not log.recovered
    per_tick = ["/game/state", "/game/actions", "/metrics/west", "/metrics/east", "/reward/west", "/reward/east"]
    assert sorted(log.channels) == sorted([*per_tick, "/game/events", "/learner/decisions"])
    ticks = 40 * 20  # 40 s at 20 ticks a second
    assert log.n_ticks == ticks and all(log.message_counts[c] == ticks for c in per_tick)
    np.testing.assert_array_equal(log.states().tick, np.arange(ticks))
    np.testing.assert_array_equal(log.rewards("west").tick, np.arange(ticks))
    # one decision per learner every 10 ticks (a step), each the action the caller gave, in (tick, robot) order
    assert len(actions) == ticks // 10 == len(rewards)
    d = log.decisions()
    assert log.message_counts["/learner/decisions"] == len(d) == 4 * len(actions)
    np.testing.assert_array_equal(d.tick, np.repeat(np.arange(0, ticks, 10), 4))
    np.testing.assert_array_equal(d.robot, np.tile([1, 2, 3, 4], len(actions)))
    given = [step[f"player_{k}"] for step in actions for k in (1, 2, 3, 4)]
    np.testing.assert_array_equal(d.action, given)
    assert np.isnan(d.epsilon).all() and np.isfinite(d.reward).all()
    kinds = [e.kind for e in log.events]
    assert kinds[-1] == "game_end" and log.events[-1].detail["ticks"] == ticks


def test_log_config_names_the_external_learner(episode):
    path, _, _ = episode
    log = recorder.open(path)
    entry = log.config["learner"]["west"]
    assert entry["mode"] == "external" and entry["action_names"] == list(ACTION_NAMES)
    assert entry["players"] == [1, 2, 3, 4] and entry["settings"]["decision_ticks"] == 10
    assert log.config["env"]["opponent"] == "brian" and "record_dir" not in log.config["env"]
    assert log.config["game"] == {**log.config["game"], "west": "learner", "east": "brian", "seed": 3}
    assert next(e for e in log.events if e.kind == "game_end").detail["reason"] == "complete"


def test_info_rescore_export_on_an_episode(episode, tmp_path, capsys):
    path, rewards, _ = episode
    assert main(["info", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["learners"]["west"]["mode"] == "external"
    assert main(["rescore", "--weights", EQUAL, str(path), "--json"]) == 0
    rescored = json.loads(capsys.readouterr().out)
    west = next(r for r in rescored if r["team"] == "west")
    assert west["return"] == pytest.approx(sum(rewards), rel=1e-12)  # the env's rewards are the log's
    out = tmp_path / "decisions.parquet"
    assert main(["export", str(path), "--table", "decisions", "-o", str(out)]) == 0
    frame = pl.read_parquet(out)
    assert frame.height == 4 * len(rewards) and set(frame["action_name"].unique()) == set(ACTION_NAMES)
    assert frame["epsilon"].is_nan().all()


def test_view_saves_an_rrd_of_an_episode(episode, tmp_path):
    path, _, _ = episode
    out = tmp_path / "episode.rrd"
    assert main(["view", str(path), "--save", str(out)]) == 0
    rrd = Rrd.read(out)  # read back with rerun's reader: every tick of the robots and the ball
    for entity in ("/field/robots/west", "/field/robots/east", "/field/ball"):
        ticks, _ = rrd.column(entity, "Points2D:positions")
        np.testing.assert_array_equal(ticks, np.arange(recorder.open(path).n_ticks), err_msg=entity)


def test_offline_learning_from_env_episodes(episode, tmp_path, capsys):
    path, _, _ = episode
    policy = tmp_path / "policy.mcap"
    assert main(["learn", "--from", str(path), "--weights", EQUAL, "-o", str(policy)]) == 0
    assert "decisions" in capsys.readouterr().out
    env = SoccerBotsParallelEnv(opponent="null", seconds=1.0, action_kind="box", record_dir=str(tmp_path / "box"))
    env.reset(seed=0)
    while env.agents:
        env.step({a: np.array([0.0, 1.0, 0.0]) for a in env.agents})
    (box,) = (tmp_path / "box").glob("*.mcap")
    assert (recorder.open(box).decisions().action == -1).all() and recorder.open(box).config["learner"]
    assert main(["learn", "--from", str(box), "--weights", EQUAL, "-o", str(tmp_path / "p2.mcap")]) == 2
    assert "commanded their motors" in capsys.readouterr().err


def test_interrupted_episode_and_numbering(tmp_path):
    env = SoccerBotsParallelEnv(opponent="null", seconds=5.0, record_dir=str(tmp_path))
    env.reset(seed=1)
    for _ in range(3):
        env.step(dict.fromkeys(env.agents, 0))
    env.reset(seed=2)  # ends the first episode early
    env.close()
    names = sorted(p.name for p in tmp_path.glob("*.mcap"))
    assert names == ["episode-000000-seed-1.mcap", "episode-000001-seed-2.mcap"]
    first, second = (recorder.open(tmp_path / n) for n in names)
    end = next(e for e in first.events if e.kind == "game_end").detail
    assert end["reason"] == "interrupted" and end["ticks"] == 30 == first.n_ticks
    assert len(first.decisions()) == 12 and second.n_ticks == 0
    again = SoccerBotsParallelEnv(opponent="null", seconds=1.0, record_dir=str(tmp_path))
    assert again.reset(seed=1)[1]["player_1"]["log"].endswith("episode-000002-seed-1.mcap")  # never overwrites
    again.close()
