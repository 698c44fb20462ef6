"""Writing arrays and reading them back: equality, selection, determinism, the per-tick table."""

from __future__ import annotations

import json
import warnings

import numpy as np
import polars as pl
import pytest

import recorder
from recorder import schema
from recorder.arrays import Event, StateArrays
from tests.recorder.synth import GAME_KINDS, SIDES, synth_game, write_game


@pytest.fixture(scope="module")
def game():
    return synth_game(1000, seed=1)


@pytest.fixture(scope="module")
def log_path(tmp_path_factory, game):
    path = tmp_path_factory.mktemp("rt") / "game.mcap"
    write_game(path, game, batch=73)
    return path


def test_round_trip_every_channel(log_path, game):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(log_path)
        assert not log.recovered and log.warnings == []
        assert log.n_ticks == game.n
        assert log.states().equals(game.states)
        assert log.actions().equals(game.actions)
        for side in SIDES:
            assert log.metrics(side).equals(game.metrics[side])
            assert log.rewards(side).equals(game.rewards[side])
    assert log.events == game.events
    assert log.decisions().equals(game.decisions)
    assert log.config == game.config
    assert log.attachments == {"qtable.bin": bytes(range(256)) * 4, "config.json": b'{"seed": 0}'}
    assert log.attachment("config.json") == b'{"seed": 0}'
    assert log.tick_ns == schema.DEFAULT_TICK_NS and log.start_time_ns == 0


def test_channels_and_counts(log_path, game):
    log = recorder.open(log_path)
    assert set(log.channels) == {c.topic for c in schema.CHANNELS if c.kind in GAME_KINDS}
    for topic, info in log.channels.items():
        spec = schema.CHANNELS_BY_TOPIC[topic]
        assert info.message_type == spec.full_type and info.schema_version == 1
        expected = {schema.TOPIC_EVENTS: len(game.events), schema.TOPIC_DECISIONS: len(game.decisions)}
        assert info.message_count == expected.get(topic, game.n)


def test_log_times_follow_the_contract(tmp_path, game):
    path = tmp_path / "g.mcap"
    write_game(path, game, start_time_ns=7_000, tick_ns=20_000_000)
    from mcap.reader import make_reader

    with path.open("rb") as f:
        reader = make_reader(f)
        for _, _channel, msg in reader.iter_messages(topics=[schema.TOPIC_STATE, "/reward/east"]):
            assert msg.publish_time == msg.log_time
            k = (msg.log_time - 7_000) // 20_000_000 - 1
            assert msg.log_time == 7_000 + (k + 1) * 20_000_000
            assert msg.sequence == k  # one message per tick from tick 0: sequence = tick
    log = recorder.open(path)
    assert log.tick_ns == 20_000_000 and log.start_time_ns == 7_000
    assert log.states().equals(game.states)
    frame = log.steps_frame()
    assert frame["t"][0] == pytest.approx(0.02) and frame["t"][-1] == pytest.approx(game.n * 0.02)


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_compressions(tmp_path, compression):
    game = synth_game(300, seed=2)
    path = tmp_path / "g.mcap"
    write_game(path, game, compression=compression)
    log = recorder.open(path)
    assert log.states().equals(game.states) and log.actions().equals(game.actions)


def test_time_range_selection(log_path, game):
    log = recorder.open(log_path)
    t_range = log.t_range_of_ticks(250, 731)
    s = log.states(t_range)
    assert s.equals(game.states.select(slice(250, 731)))
    assert log.metrics("east", t_range).equals(game.metrics["east"].select(slice(250, 731)))
    assert len(log.rewards("west", (0, 1))) == 0
    assert len(log.states(log.t_range_of_ticks(999, 5000))) == 1


def test_determinism_byte_identical(tmp_path, game):
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    write_game(a, game, batch=100)
    write_game(b, game, batch=100)
    assert a.read_bytes() == b.read_bytes()


def test_batching_does_not_change_contents(tmp_path, game):
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    write_game(a, game, batch=1000)
    write_game(b, game, batch=7)
    la, lb = recorder.open(a), recorder.open(b)
    assert la.states().equals(lb.states()) and la.actions().equals(lb.actions())
    assert la.events == lb.events and la.config == lb.config
    assert la.steps_frame().equals(lb.steps_frame())


def test_no_wall_clock_in_file(tmp_path, game):
    path = tmp_path / "g.mcap"
    write_game(path, game)
    log = recorder.open(path)
    assert log.library.startswith("soccerlog-recorder/1")
    with path.open("rb") as f:
        from mcap.reader import make_reader

        for att in make_reader(f).iter_attachments():
            assert att.create_time == 0


def test_steps_frame_columns_and_values(log_path, game):
    frame = recorder.open(log_path).steps_frame()
    robots = [f"{s}{i}_{c}" for s in "we" for i in range(5) for c in ("x", "y", "heading")]
    expected = (
        ["tick", "t", "ball_x", "ball_y", "ball_vx", "ball_vy"]
        + robots
        + ["score_west", "score_east", "goal"]
        + [f"{side}.{m}" for side in SIDES for m in schema.METRIC_NAMES]
        + ["west.ballPossessionState", "east.ballPossessionState", "west.reward", "east.reward"]
    )
    assert frame.columns == expected
    assert frame.height == game.n
    assert frame["tick"].to_list() == list(range(game.n))
    # t = (k + 1) * tick_ns / 1e9: the correctly rounded value (0.15, not 3 * 0.05 = 0.15000000000000002)
    np.testing.assert_array_equal(frame["t"].to_numpy(), (np.arange(game.n) + 1) * 50_000_000 / 1e9)
    assert frame["t"][2] == 0.15
    np.testing.assert_array_equal(frame["e2_heading"].to_numpy(), game.states.robot_heading_rad[:, 7])
    np.testing.assert_array_equal(frame["w4_y"].to_numpy(), game.states.robot_xy[:, 4, 1])
    np.testing.assert_array_equal(frame["east.oppGoalSeparationOwn"].to_numpy(), game.metrics["east"].values[:, 7])
    np.testing.assert_array_equal(frame["west.reward"].to_numpy(), game.rewards["west"].total)
    names = np.array(schema.POSSESSION_STATES)[game.metrics["west"].possession]
    assert frame["west.ballPossessionState"].to_list() == names.tolist()
    goals = {e.tick: e.detail["side"] for e in game.events if e.kind == "goal"}
    assert frame["goal"].to_list() == [goals.get(k) for k in range(game.n)]
    assert frame["goal"].dtype == pl.String


def test_steps_frame_without_metric_channels(tmp_path, game):
    path = tmp_path / "states_only.mcap"
    with recorder.LogWriter(path, config={"seed": 3}) as w:
        w.write_states(game.states)
        w.write_rewards("west", game.rewards["west"])
    log = recorder.open(path)
    assert not log.has("/metrics/west") and log.has("/reward/west")
    assert len(log.metrics("west")) == 0
    with pytest.warns(recorder.MissingChannelWarning) as caught:
        frame = log.steps_frame()
    notes = " ".join(str(w.message) for w in caught)
    assert "/metrics/west" in notes and "/metrics/east" in notes and "/reward/east" in notes
    assert "/reward/west" not in notes
    assert "west.reward" in frame.columns and "east.reward" not in frame.columns
    assert not any(c.startswith(("west.ball", "east.")) for c in frame.columns)
    assert log.events == []


def test_empty_log(tmp_path):
    path = tmp_path / "empty.mcap"
    with recorder.LogWriter(path, config={}):
        pass
    log = recorder.open(path)
    assert log.n_ticks == 0 and not log.recovered and log.config == {}
    assert len(log.states()) == 0 and isinstance(log.states(), StateArrays)
    with pytest.warns(recorder.MissingChannelWarning):
        assert log.steps_frame().height == 0


def test_config_metadata_is_json_per_key(tmp_path):
    path = tmp_path / "c.mcap"
    config = {"seed": 5, "teams": {"west": "a", "east": "b"}, "vector": [1.5, -2.0], "note": None}
    with recorder.LogWriter(path, config=config):
        pass
    from mcap.reader import make_reader

    with path.open("rb") as f:
        meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    assert {k: json.loads(v) for k, v in meta[schema.METADATA_CONFIG].items()} == config
    assert meta[schema.METADATA_FORMAT]["format"] == "soccerlog"
    assert json.loads(meta[schema.METADATA_FORMAT]["metric_names"]) == list(schema.METRIC_NAMES)
    assert recorder.open(path).config == config


def test_a_config_entry_that_must_be_an_object_and_is_not_is_dropped(tmp_path):
    path = tmp_path / "c.mcap"
    with recorder.LogWriter(path, config={"weights": [1.5, -2.0], "game": "brian v null", "kind": "game"}):
        pass
    with pytest.warns(recorder.RecoveryWarning, match="config entry '(weights|game)' is not a JSON object; ignored"):
        assert recorder.open(path).config == {"kind": "game"}


def test_events_in_any_order_come_back_sorted(tmp_path):
    path = tmp_path / "e.mcap"
    with recorder.LogWriter(path, config={}) as w:
        w.write_event(Event(5, "goal", {"side": "east", "x": 1.25, "n": -3, "who": "e1"}))
        w.write_event(Event(2, "kickoff", {}))
        w.write_event(Event(9, "new_kind_needs_no_schema_change", {"k": np.int64(4)}))
    events = recorder.open(path).events
    assert [e.tick for e in events] == [2, 5, 9]
    assert events[1].detail == {"side": "east", "x": 1.25, "n": -3, "who": "e1"}
    assert events[2].detail == {"k": 4} and type(events[2].detail["k"]) is int
