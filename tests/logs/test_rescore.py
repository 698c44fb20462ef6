"""Rescoring: golden sample logs and fresh games replayed through `rescore` reproduce the logged values."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import recorder
from soccerlog.logs.recording import RecordingSink
from soccerlog.logs.rescore import NamedWeights, log_metric_params, rescore_log
from soccerlog.play.game import GameConfig, play_game
from soccerlog.scoring.metrics import MetricParams
from soccerlog.scoring.reward import PAPER_WEIGHTS, SIDES, Weights

SAMPLES = sorted((Path(__file__).parents[2] / "sample_logs").glob("*.mcap"))


def recorded_weights(log: recorder.Log) -> NamedWeights:
    return NamedWeights("recorded", Weights.from_mapping(log.config["weights"]))


def assert_reproduces(log: recorder.Log) -> None:
    r = rescore_log(log, [recorded_weights(log)])
    for side in SIDES:
        logged_m, logged_r = log.metrics(side), log.rewards(side)
        assert np.array_equal(r.tick, logged_m.tick)
        width = logged_m.values.shape[1]  # the twelve, or the extended set's fourteen
        assert np.array_equal(r.values(side, width), logged_m.values)  # recomputed from states, exactly
        assert np.array_equal(r.metrics.possession(side), logged_m.possession)
        assert np.array_equal(r.immediate(side)[:, 0], logged_r.immediate)
        assert np.array_equal(r.delayed[side], logged_r.delayed)
        assert np.array_equal(r.reward(side)[:, 0], logged_r.total)
        assert r.returns(side)[0] == pytest.approx(logged_r.total.sum(), rel=1e-12, abs=1e-9)


def test_samples_exist() -> None:
    assert len(SAMPLES) >= 3


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name)
def test_golden_sample_logs_rescore_to_their_logged_rewards(path: Path) -> None:
    assert_reproduces(recorder.open(path))


def test_fresh_game_rescores_exactly(tmp_path: Path) -> None:
    path = tmp_path / "g.mcap"
    sink = RecordingSink(path, weights=PAPER_WEIGHTS, weights_source="paper")
    result = play_game(GameConfig("brian", "basic", seconds=40.0, seed=11), sinks=[sink])
    log = recorder.open(path)
    assert_reproduces(log)
    r = rescore_log(log, [recorded_weights(log)])
    assert r.goals == {"west": result.score_west, "east": result.score_east}


def test_log_params_are_used_unless_overridden() -> None:
    log = recorder.open(next(p for p in SAMPLES if "wide" in p.name))
    assert log_metric_params(log).ball_vicinity_radius_m == 0.45
    own = rescore_log(log, [recorded_weights(log)])
    default = rescore_log(log, [recorded_weights(log)], params=MetricParams())
    assert not np.array_equal(own.metrics.west[:, 0], default.metrics.west[:, 0])  # ball vicinity differs
    assert np.array_equal(own.metrics.west[:, 1:], default.metrics.west[:, 1:])


def test_many_weights_in_one_pass_equal_one_at_a_time() -> None:
    log = recorder.open(SAMPLES[0])
    rng = np.random.default_rng(5)
    sets = [NamedWeights(f"w{k}", Weights(rng.normal(size=12))) for k in range(5)]
    together = rescore_log(log, sets)
    for k, nw in enumerate(sets):
        alone = rescore_log(log, [nw])
        for side in SIDES:
            assert np.array_equal(together.reward(side)[:, k], alone.reward(side)[:, 0])
            assert together.returns(side)[k] == pytest.approx(alone.reward(side)[:, 0].sum(), rel=1e-12, abs=1e-9)


def test_rescore_counts_goals_and_score_rate_from_the_goal_events(tmp_path: Path) -> None:
    """A 2-1 log (synthetic: goals by west, east, west): goals for/against, the score rate of Equation 3,
    the delayed rewards at the goal ticks and the returns they enter."""
    from tests.recorder.synth import synth_game, write_game

    game = synth_game(400, seed=6)
    path = tmp_path / "two-one.mcap"
    write_game(path, game)
    goals = [(e.tick, e.detail["side"]) for e in game.events if e.kind == "goal"]
    assert [side for _, side in goals] == ["west", "east", "west"]
    r = rescore_log(recorder.open(path), [NamedWeights("equal", Weights.equal())])
    assert r.goals == {"west": 2, "east": 1}
    for side, sign in (("west", 1.0), ("east", -1.0)):
        expected = np.zeros(400)
        for tick, scorer in goals:
            expected[tick] = sign if scorer == "west" else -sign
        assert np.array_equal(r.delayed[side], expected)
        assert r.returns(side)[0] == pytest.approx(r.metrics.values(side).sum() + expected.sum(), rel=1e-12)
    rows = {row["team"]: row for row in r.summary()}
    assert (rows["west"]["goals_for"], rows["west"]["goals_against"]) == (2, 1)
    assert (rows["east"]["goals_for"], rows["east"]["goals_against"]) == (1, 2)
    assert rows["west"]["score_rate"] == 2 * (2 - 1) / 3 and rows["east"]["score_rate"] == 2 * (1 - 2) / 3
    assert rows["west"]["log"] == str(path) and rows["west"]["weights"] == "equal"
    assert rows["west"]["ticks"] == 400 and rows["west"]["ticks_lost"] == 0
    assert rows["west"]["return"] == r.returns("west")[0] and rows["east"]["return"] == r.returns("east")[0]


def test_weight_sets_from_files_and_folders_in_order(tmp_path: Path) -> None:
    from soccerlog.infra.errors import UserError
    from soccerlog.logs.rescore import load_weight_sets

    folder = tmp_path / "ws"
    folder.mkdir()
    for name, value in (("b.json", 2.0), ("a.json", 1.0), ("notes.txt", 0.0)):
        (folder / name).write_text(__import__("json").dumps(dict.fromkeys(Weights.equal().to_dict(), value)))
    single = tmp_path / "c.json"
    single.write_text((folder / "a.json").read_text())
    sets = load_weight_sets([single, folder])
    assert [Path(s.name).name for s in sets] == ["c.json", "a.json", "b.json"]  # folder: *.json, sorted
    assert [s.weights["ballPossession"] for s in sets] == [1.0, 1.0, 2.0]
    assert sets[1].name == str(folder / "a.json")
    with pytest.raises(UserError, match="the same weights file is given twice"):
        load_weight_sets([folder / "a.json", folder])
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError, match=r"empty: folder has no \*\.json weights files"):
        load_weight_sets([tmp_path / "empty"])


def test_log_params_and_goals_default_sensibly(tmp_path: Path) -> None:
    from recorder.arrays import Event
    from soccerlog.logs.rescore import log_goals

    path = tmp_path / "bare.mcap"
    log0 = recorder.open(SAMPLES[0])
    with recorder.LogWriter(path, config={}) as w:
        w.write_states(log0.states())
        w.write_event(Event(3, "goal", {"side": "east"}))
        w.write_event(Event(5, "goal", {"team": "west"}))  # no "side": not counted
        w.write_event(Event(7, "kickoff", {"side": "west"}))
    log = recorder.open(path)
    assert log_metric_params(log) == MetricParams()
    assert log_goals(log) == [(3, "east")]
    r = rescore_log(log, [NamedWeights("e", Weights.equal())])
    assert r.goals == {"west": 0, "east": 1} and r.matrix.shape == (1, 12)
    assert r.delayed["east"][3] == 1.0 and r.delayed["west"][3] == -1.0 and r.delayed["west"].sum() == -1.0


def test_rescore_needs_weights_and_a_copy_takes_one(tmp_path: Path) -> None:
    from soccerlog.infra.errors import UserError
    from soccerlog.logs.rescore import write_rescored_log

    log = recorder.open(SAMPLES[0])
    with pytest.raises(UserError, match="no weights to rescore with"):
        rescore_log(log, [])
    two = rescore_log(log, [NamedWeights("a", Weights.equal()), NamedWeights("b", PAPER_WEIGHTS)])
    with pytest.raises(UserError, match="^a rescored log takes exactly one weight vector$"):
        write_rescored_log(log, two, tmp_path / "x.mcap")
    assert not (tmp_path / "x.mcap").exists()
    one = rescore_log(log, [NamedWeights("paper.json", PAPER_WEIGHTS)])
    write_rescored_log(log, one, tmp_path / "y.mcap")
    copy = recorder.open(tmp_path / "y.mcap")
    assert copy.config["weights_source"] == "paper.json" and copy.config["rescored_from"] == SAMPLES[0].name
    assert Weights.from_mapping(copy.config["weights"]) == PAPER_WEIGHTS
    assert "damaged_source" not in copy.config
    for side in SIDES:
        assert np.array_equal(copy.rewards(side).total, one.reward(side)[:, 0])
        assert np.array_equal(copy.rewards(side).immediate, one.immediate(side)[:, 0])
        assert np.array_equal(copy.rewards(side).delayed, one.delayed[side])
    assert copy.attachments == log.attachments and copy.events == log.events
    # a Rescored made by hand, without the damage rescore_log records: described from the log
    import dataclasses

    write_rescored_log(log, dataclasses.replace(one, damage=None), tmp_path / "z.mcap")
    assert recorder.open(tmp_path / "z.mcap").config == copy.config
