"""The format definition: channels, the embedded Protobuf schema, the fixed layouts, foreign encoders."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from google.protobuf import descriptor_pb2

import recorder
from recorder import _wire, schema
from recorder._codec import ChannelCodec
from tests.recorder.synth import SIDES, synth_game, synth_run


def test_channel_table():
    topics = [c.topic for c in schema.CHANNELS]
    assert topics == [
        "/game/state",
        "/game/actions",
        "/metrics/west",
        "/metrics/east",
        "/reward/west",
        "/reward/east",
        "/game/events",
        "/learner/decisions",
        "/evolve/individuals",
        "/evolve/generations",
    ]
    assert len({c.channel_id for c in schema.CHANNELS}) == len(schema.CHANNELS)
    assert schema.metrics_topic("east") == "/metrics/east" and schema.reward_topic("west") == "/reward/west"
    with pytest.raises(ValueError, match="west"):
        schema.metrics_topic("north")


def test_names_and_codes():
    assert len(schema.METRIC_NAMES) == 12 and schema.METRIC_NAMES[-1] == "ballPossession"
    assert schema.POSSESSION_CODES == {"NONE": 0, "BOTH": 1, "OWN": 2, "GAINED": 3, "LOST": 4, "OPP": 5}
    enum = schema.descriptor("TeamMetrics").enum_types_by_name["Possession"]
    assert [(v.name, v.number) for v in enum.values] == list(schema.POSSESSION_CODES.items())
    metric_fields = [f.name for f in schema.descriptor("TeamMetrics").fields][3:15]
    assert tuple(metric_fields) == schema.METRIC_NAMES


def test_descriptor_set_is_deterministic_and_self_contained():
    for proto_file in (schema.PROTO_FILE_NAME, schema.LEARNER_PROTO_FILE_NAME, schema.EVOLVE_PROTO_FILE_NAME):
        data = schema.file_descriptor_set(proto_file)
        assert data == schema.file_descriptor_set.__wrapped__(proto_file)
        fds = descriptor_pb2.FileDescriptorSet.FromString(data)
        assert [f.name for f in fds.file] == [proto_file] and not fds.file[0].dependency
        classes = schema.message_classes_from_schema(data)
        for name in schema.MESSAGE_TYPES:
            assert (f"{schema.PACKAGE}.{name}" in classes) == (schema.MESSAGE_FILES[name] == proto_file)


def test_run_log_round_trip(tmp_path):
    individuals, generations = synth_run(4, 6, seed=1)
    with recorder.LogWriter(tmp_path / "run.mcap", config={"kind": "run"}, tick_ns=schema.RUN_TICK_NS) as w:
        for g in range(4):
            w.write_individuals(individuals.select(individuals.generation == g))
            w.write_generations(generations.select(slice(g, g + 1)))
    log = recorder.open(tmp_path / "run.mcap")
    assert log.individuals().equals(individuals) and log.generations().equals(generations)
    assert log.n_ticks == 0 and set(log.channels) == {schema.TOPIC_INDIVIDUALS, schema.TOPIC_GENERATIONS}


def test_game_log_schemas_do_not_change_with_the_learner_file():
    """The game channels' embedded schema is log.proto alone, so scripted games' logs keep their bytes."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema.file_descriptor_set())
    assert [m.name for m in fds.file[0].message_type][-1] == "GameEvent"


@pytest.mark.parametrize("spec", [c for c in schema.CHANNELS if c.kind != "events"], ids=lambda c: c.topic)
def test_fixed_layout_is_plain_protobuf(spec):
    """A batch encoded by the writer decodes with the standard Protobuf library, field by field."""
    game = synth_game(5, seed=3)
    batch = {
        "state": game.states,
        "actions": game.actions,
        "metrics": game.metrics.get(spec.side or "west"),
        "reward": game.rewards.get(spec.side or "west"),
        "decisions": synth_game(20, seed=3).decisions.select(slice(2, 7)),  # rounds of ticks 0 and 10
        "individuals": synth_run(3, 2, seed=3)[0].select(slice(0, 5)),
        "generations": synth_run(5, 2, seed=3)[1],
    }[spec.kind]
    codec = ChannelCodec(spec)
    data, times = codec.encode(batch, sequence0=0, start_time_ns=0, tick_ns=50_000_000)
    rows = np.frombuffer(data, np.uint8).reshape(5, codec.record_size)
    cls = schema.message_class(spec.message_type)
    for k in range(5):
        msg = cls.FromString(bytes(rows[k, _wire.MESSAGE_HEADER_SIZE :]))
        tick = int(batch.tick[k])
        assert msg.tick == tick and msg.t == (tick + 1) * 50_000_000 / 1e9
        if spec.kind == "individuals":
            assert (msg.index, msg.fitness, msg.train_seed) == (batch.index[k], batch.fitness[k], batch.train_seed[k])
            assert [getattr(msg.weights, n) for n in schema.METRIC_NAMES] == batch.weights[k].tolist()
        elif spec.kind == "generations":
            assert (msg.best, msg.mean, msg.std, msg.best_so_far) == (
                batch.best[k],
                batch.mean[k],
                batch.std[k],
                batch.best_so_far[k],
            )
            assert [getattr(msg.best_weights, n) for n in schema.METRIC_NAMES] == batch.best_weights[k].tolist()
            assert (msg.best_generation, msg.best_index) == (batch.best_generation[k], batch.best_index[k])
        elif spec.kind == "decisions":
            assert (msg.robot, msg.state, msg.action) == (batch.robot[k], batch.state[k], batch.action[k])
            expected = (batch.reward[k], batch.epsilon[k], batch.x[k], batch.y[k])
            assert (msg.reward, msg.epsilon, msg.x, msg.y) == expected
        elif spec.kind == "state":
            assert [r.team for r in msg.robots] == [0] * 5 + [1] * 5
            assert [r.player for r in msg.robots] == list(range(5)) * 2
            assert msg.robots[7].heading_rad == batch.robot_heading_rad[k, 7]
            assert msg.robots[2].vy == batch.robot_vxy[k, 2, 1]
            assert (msg.score.west, msg.score.east) == tuple(batch.score[k])
        elif spec.kind == "actions":
            assert msg.commands[3].kick == batch.kick[k, 3] and msg.commands[9].state == batch.state[k, 9]
            assert msg.commands[6].action == batch.action[k, 6]
        elif spec.kind == "metrics":
            assert msg.team == schema.TEAM_CODES[spec.side]
            assert [getattr(msg, n) for n in schema.METRIC_NAMES] == batch.values[k].tolist()
            assert msg.possession_state == batch.possession[k]
        else:
            assert (msg.immediate, msg.delayed, msg.total) == (batch.immediate[k], batch.delayed[k], batch.total[k])
    assert codec.decode_records(rows)[0].equals(batch)
    np.testing.assert_array_equal(times, (batch.tick + 1) * 50_000_000)


def test_log_written_by_a_standard_encoder_is_read(tmp_path):
    """Messages serialized by the Protobuf library (zero fields omitted, so no fixed layout), schema
    and channels inside the chunks (the mcap package's writer): the reader's generic path."""
    from mcap.well_known import MessageEncoding
    from mcap.writer import Writer

    game = synth_game(250, seed=5)
    path = tmp_path / "foreign.mcap"
    codecs = {c.topic: ChannelCodec(c) for c in schema.CHANNELS if c.kind != "events"}
    with path.open("wb") as f:
        w = Writer(f, chunk_size=20_000)
        w.start(profile="", library="someone-else")
        w.add_metadata(schema.METADATA_FORMAT, {"format": "soccerlog", "format_version": "1", "tick_ns": "50000000"})
        w.add_metadata(schema.METADATA_CONFIG, {"seed": "5"})
        ids = {}
        for spec in schema.CHANNELS:
            sid = w.register_schema(spec.full_type, "protobuf", schema.file_descriptor_set(spec.proto_file))
            ids[spec.topic] = w.register_channel(spec.topic, MessageEncoding.Protobuf, sid)
        batches = {"/game/state": game.states, "/game/actions": game.actions}
        for side in SIDES:
            batches[schema.metrics_topic(side)] = game.metrics[side]
            batches[schema.reward_topic(side)] = game.rewards[side]
        for k in range(game.n):
            for topic, batch in batches.items():
                codec = codecs[topic]
                one = batch.select(slice(k, k + 1))
                raw, times = codec.encode(one, sequence0=k, start_time_ns=0, tick_ns=50_000_000)
                cls = schema.message_class(codec.spec.message_type)
                payload = cls.FromString(raw[_wire.MESSAGE_HEADER_SIZE :]).SerializeToString()
                w.add_message(ids[topic], int(times[0]), payload, int(times[0]), k)
        codec = codecs[schema.TOPIC_DECISIONS]
        cls = schema.message_class(codec.spec.message_type)
        for i in range(len(game.decisions)):
            one = game.decisions.select(slice(i, i + 1))
            raw, times = codec.encode(one, sequence0=i, start_time_ns=0, tick_ns=50_000_000)
            payload = cls.FromString(raw[_wire.MESSAGE_HEADER_SIZE :]).SerializeToString()
            w.add_message(ids[schema.TOPIC_DECISIONS], int(times[0]), payload, int(times[0]), i)
        w.finish()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
        assert log.config == {"seed": 5}
        assert log.states().equals(game.states)
        s, a = log.states(), log.actions()  # the generic path gives the same dtypes as the fast one
        assert (s.robot_xy.dtype, s.robot_vxy.dtype, s.robot_heading_rad.dtype) == (np.float64,) * 3
        assert (a.heading_rad.dtype, a.speed.dtype) == (np.float64, np.float64)
        assert log.actions().equals(game.actions)
        for side in SIDES:
            assert log.metrics(side).equals(game.metrics[side])
            assert log.rewards(side).equals(game.rewards[side])
        t = log.t_range_of_ticks(100, 120)
        assert log.states(t).equals(game.states.select(slice(100, 120)))
        assert log.n_ticks == 250
        assert log.decisions().equals(game.decisions)

    # the same file cut in half: no summary, channels declared only inside chunks
    cut = tmp_path / "foreign_cut.mcap"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.warns(recorder.RecoveryWarning, match="recovered"):
        log = recorder.open(cut)
    n = log.n_ticks
    assert 0 < n < 250 and log.recovered
    assert log.states().equals(game.states.select(slice(0, n)))


def test_the_schema_built_from_code_is_the_one_in_the_golden_logs():
    """The FileDescriptorSet built afresh (not the cached one, built at import) is byte for byte the one the
    sample logs carry: the format's one definition has not drifted from the logs written with it."""
    from pathlib import Path

    from mcap.reader import make_reader

    fds = descriptor_pb2.FileDescriptorSet()
    fds.file.append(schema.file_descriptor_proto.__wrapped__())
    fresh = fds.SerializeToString(deterministic=True)
    sample = Path(__file__).resolve().parents[2] / "sample_logs" / "brian-null-30s.mcap"
    with sample.open("rb") as f:
        schemas = make_reader(f).get_summary().schemas
    assert {s.name for s in schemas.values()} == {
        f"{schema.PACKAGE}.{m}" for m in ("GameState", "Actions", "TeamMetrics", "TeamReward", "GameEvent")
    }
    for s in schemas.values():
        assert s.encoding == "protobuf" and s.data == fresh


def test_our_fixed_layout_messages_in_mixed_chunks_are_read(tmp_path):
    """Messages in our fixed layout but in chunks that mix channels (the mcap package's writer, a foreign
    channel among ours): decoded by layout from the payloads; the foreign channel is counted, not decoded."""
    from mcap.well_known import MessageEncoding
    from mcap.writer import Writer

    game = synth_game(120, seed=2)
    path = tmp_path / "mixed.mcap"
    codecs = {c.topic: ChannelCodec(c) for c in schema.CHANNELS if c.kind != "events"}
    with path.open("wb") as f:
        w = Writer(f, chunk_size=50_000)
        w.start(profile="", library="someone-else")
        w.add_metadata(schema.METADATA_FORMAT, {"format": "soccerlog", "format_version": "1", "tick_ns": "50000000"})
        w.add_metadata(schema.METADATA_CONFIG, {})
        ids = {}
        for spec in schema.CHANNELS:
            sid = w.register_schema(spec.full_type, "protobuf", schema.file_descriptor_set())
            ids[spec.topic] = w.register_channel(spec.topic, MessageEncoding.Protobuf, sid)
        debug = w.register_channel("/debug", "json", w.register_schema("debug", "jsonschema", b"{}"))
        batches = {"/game/state": game.states, "/game/actions": game.actions}
        for side in SIDES:
            batches[schema.metrics_topic(side)] = game.metrics[side]
        for k in range(game.n):
            for topic, batch in batches.items():
                raw, times = codecs[topic].encode(
                    batch.select(slice(k, k + 1)), sequence0=k, start_time_ns=0, tick_ns=50_000_000
                )
                w.add_message(ids[topic], int(times[0]), raw[_wire.MESSAGE_HEADER_SIZE :], int(times[0]), k)
            if k % 40 == 0:
                w.add_message(debug, (k + 1) * 50_000_000, b"{}", (k + 1) * 50_000_000, k)
        w.finish()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
        assert log.states().equals(game.states) and log.actions().equals(game.actions)
        assert log.metrics("east").equals(game.metrics["east"])
        health = log.channel_health()
    assert health["/debug"] == recorder.ChannelHealth("/debug", 3, 3, ())
    assert health["/game/state"] == recorder.ChannelHealth("/game/state", 120, 120, ())
    assert set(health) == {spec.topic for spec in schema.CHANNELS} | {"/debug"}
    assert health["/reward/west"] == recorder.ChannelHealth("/reward/west", 0, 0, ())  # registered, no messages
