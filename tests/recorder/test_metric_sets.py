"""Logs of the extended metric set (format 2): the fourteen metrics on /metrics/<side> and fourteen GA
weights round-trip by both decoding paths, the version names the set, and a log of the twelve is written
as it always was."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

import recorder
from recorder import schema
from recorder.arrays import GenerationArrays, IndividualArrays, MetricArrays
from tests.recorder.synth import SIDES, synth_game, synth_run, write_game

EXTENDED_NAMES = schema.METRIC_SETS["extended"]


def extended_game(n: int = 300, seed: int = 4):
    game = synth_game(n, seed=seed)
    rng = np.random.default_rng(seed)
    for side in SIDES:
        m = game.metrics[side]
        extra = np.column_stack([rng.uniform(-0.04, 1.0, n), rng.uniform(0.0, 3.1, n)])
        game.metrics[side] = MetricArrays(tick=m.tick, values=np.hstack([m.values, extra]), possession=m.possession)
    return game


def test_an_extended_log_round_trips_its_fourteen_metrics(tmp_path: Path) -> None:
    game = extended_game()
    path = tmp_path / "x.mcap"
    write_game(path, game, batch=64, metric_set="extended")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
        assert log.metric_set == "extended" and log.format["format_version"] == "2"
        assert json.loads(log.format["metric_names"]) == list(EXTENDED_NAMES)
        assert log.format["metric_set"] == "extended"
        for side in SIDES:
            got = log.metrics(side)
            assert got.values.shape == (game.n, 14) and got.equals(game.metrics[side])
            assert log.rewards(side).equals(game.rewards[side])
        assert log.states().equals(game.states)
        info = log.channels["/metrics/west"]
        assert info.message_type == "soccerlog.v1.TeamMetricsExtended" and info.id == 3
        frame = log.steps_frame()
    for side in SIDES:
        for i, name in enumerate(EXTENDED_NAMES):
            assert frame[f"{side}.{name}"].to_numpy().tolist() == game.metrics[side].values[:, i].tolist()
    assert log.steps_frame(columns=["tick", "east.ballProgress"]).columns == ["tick", "east.ballProgress"]


def test_any_protobuf_reader_sees_the_extended_fields_by_name(tmp_path: Path) -> None:
    """The schema is embedded: mcap's reader with a class built from the file alone decodes every field."""
    game = extended_game(20)
    path = tmp_path / "x.mcap"
    write_game(path, game, metric_set="extended")
    with path.open("rb") as f:
        reader = make_reader(f)
        for sch, channel, message in reader.iter_messages(topics=["/metrics/east"]):
            cls = schema.message_classes_from_schema(sch.data)[sch.name]
            msg = cls.FromString(message.data)
            k = int(msg.tick)
            values = game.metrics["east"].values[k]
            assert [getattr(msg, name) for name in EXTENDED_NAMES] == values.tolist()
            assert channel.topic == "/metrics/east" and msg.team == 1


def test_the_generic_decoding_path_reads_the_fourteen(tmp_path: Path) -> None:
    """Messages another encoder wrote (standard protobuf, defaults omitted) decode through the schema."""
    from recorder._codec import decode_generic

    cls = schema.message_class("TeamMetricsExtended")
    values = [0.0] * 12 + [0.25, 1.5]
    payload = cls(tick=3, t=0.2, team=0, possession_state=2, **dict(zip(EXTENDED_NAMES, values, strict=True)))
    batch = decode_generic("metrics", cls, [payload.SerializeToString()], metric_names=EXTENDED_NAMES)
    assert batch.values.tolist() == [values] and batch.possession.tolist() == [2]


def test_a_paper12_log_is_written_as_before(tmp_path: Path) -> None:
    """Format 1, no metric_set key, the twelve: the same bytes whether the set is named or left out."""
    game = synth_game(100, seed=2)
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    write_game(a, game)
    write_game(b, game, metric_set="paper12")
    assert a.read_bytes() == b.read_bytes()
    log = recorder.open(a)
    assert log.metric_set == "paper12" and log.format["format_version"] == "1" and "metric_set" not in log.format
    assert log.channels["/metrics/west"].message_type == "soccerlog.v1.TeamMetrics"
    assert "west.ballProgress" not in log.steps_frame().columns


def test_a_batch_of_the_other_set_is_refused(tmp_path: Path) -> None:
    game = extended_game(10)
    with (
        recorder.LogWriter(tmp_path / "x.mcap", config={}) as w,
        pytest.raises(ValueError, match=r"a batch of 14 metrics on a channel of 12"),
    ):
        w.write_metrics("west", game.metrics["west"])
    with pytest.raises(ValueError, match="metric set must be one of paper12, extended"):
        recorder.LogWriter(tmp_path / "y.mcap", config={}, metric_set="extnded")


def test_metadata_that_contradicts_its_version_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "x.mcap"
    monkeypatch.setitem(schema.FORMAT_VERSIONS, "extended", 1)  # an extended log that claims format 1
    with recorder.LogWriter(path, config={}, metric_set="extended"):
        pass
    monkeypatch.undo()
    with pytest.raises(recorder.LogError, match="format 1 holds the paper12 metric set, the metadata names 'extended'"):
        recorder.open(path)


def test_an_extended_ga_run_log_round_trips_fourteen_weights(tmp_path: Path) -> None:
    individuals, generations = synth_run()
    rng = np.random.default_rng(0)
    ind = IndividualArrays(
        tick=individuals.tick,
        index=individuals.index,
        weights=np.hstack([individuals.weights, rng.uniform(-2, 2, (len(individuals), 2))]),
        fitness=individuals.fitness,
        train_seed=individuals.train_seed,
    )
    gen = GenerationArrays(
        **{f: getattr(generations, f) for f in ("tick", "best", "mean", "std", "best_so_far")},
        best_weights=np.hstack([generations.best_weights, np.ones((len(generations), 2))]),
        best_generation=generations.best_generation,
        best_index=generations.best_index,
    )
    path = tmp_path / "run.mcap"
    with recorder.LogWriter(path, config={"kind": "run"}, tick_ns=schema.RUN_TICK_NS, metric_set="extended") as w:
        w.write_individuals(ind)
        w.write_generations(gen)
    log = recorder.open(path)
    assert log.individuals().equals(ind) and log.generations().equals(gen)
    assert log.channels[schema.TOPIC_INDIVIDUALS].message_type == "soccerlog.v1.EvolveIndividualExtended"
