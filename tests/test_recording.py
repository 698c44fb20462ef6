"""The recording sink: the log format agrees with the metrics module, and batching changes nothing."""

from __future__ import annotations

from pathlib import Path

import polars as pl
import pytest
from polars.testing import assert_frame_equal

import recorder
from recorder import schema
from soccerlog.cli.main import main
from soccerlog.game import GameConfig, play_game
from soccerlog.metrics import METRIC_NAMES, Possession
from soccerlog.recording import RecordingSink
from soccerlog.reward import SIDES


def test_log_format_names_match_the_metrics_module() -> None:
    assert schema.METRIC_NAMES == METRIC_NAMES
    assert {p.name: p.value for p in Possession} == schema.POSSESSION_CODES


def test_batch_size_does_not_change_the_log(tmp_path: Path) -> None:
    logs = []
    for batch in (7, 200):
        path = tmp_path / f"b{batch}.mcap"
        play_game(
            GameConfig("sibhetero", "basic", seconds=30.0, seed=3), sinks=[RecordingSink(path, batch_ticks=batch)]
        )
        logs.append(recorder.open(path))
    a, b = logs
    assert a.states().equals(b.states()) and a.actions().equals(b.actions())
    for side in SIDES:  # possession's carry across batches, rewards, delayed goals
        assert a.metrics(side).equals(b.metrics(side)) and a.rewards(side).equals(b.rewards(side))


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_export_of_a_recorded_game_equals_the_readers_frame(tmp_path: Path, suffix: str) -> None:
    log_path = tmp_path / "g.mcap"
    play_game(GameConfig("brian", "basic", seconds=15.0, seed=1), sinks=[RecordingSink(log_path)])
    out = tmp_path / f"steps{suffix}"
    assert main(["export", str(log_path), "-o", str(out)]) == 0
    frame = recorder.open(log_path).steps_frame()
    exported = pl.read_parquet(out) if suffix == ".parquet" else pl.read_csv(out, schema=frame.schema)
    assert_frame_equal(exported, frame)
    assert exported.height == 300 and "west.ballPossessionState" in exported.columns
