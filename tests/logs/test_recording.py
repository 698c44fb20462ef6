"""The recording sink: the log format agrees with the metrics module; batching and the writer process
change nothing; a failing writer is an error, not a hang."""

from __future__ import annotations

import dataclasses
import multiprocessing
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import polars as pl
import pytest
from polars.testing import assert_frame_equal

import recorder
from recorder import schema
from soccerlog.cli.main import main
from soccerlog.infra.errors import UserError
from soccerlog.infra.outputs import partial_path
from soccerlog.logs.recording import RecordingSink, _Batch, _BatchWriter, _WriterSetup, background_writing_available
from soccerlog.play.game import GameConfig, play_game
from soccerlog.scoring.metrics import METRIC_NAMES, Possession
from soccerlog.scoring.reward import SIDES, RewardVariant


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


needs_fork = pytest.mark.skipif(not background_writing_available(), reason="no fork on this platform")


@needs_fork
def test_writer_process_writes_the_same_bytes(tmp_path: Path) -> None:
    config = GameConfig("kechze", "aik", seconds=25.0, seed=5)
    paths = [tmp_path / "in-process.mcap", tmp_path / "background.mcap"]
    for path, background in zip(paths, (False, True), strict=True):
        play_game(config, sinks=[RecordingSink(path, background=background)])
    assert paths[0].read_bytes() == paths[1].read_bytes()
    assert multiprocessing.active_children() == []  # the writer process was joined


@pytest.mark.parametrize(
    "variant", [None, RewardVariant(goal_weight=5.0, shaping="potential")], ids=["paper", "potential"]
)
def test_batches_written_at_once_give_the_bytes_of_batches_written_one_by_one(
    *, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, variant: RewardVariant | None
) -> None:
    """A writer process that has fallen behind writes the batches waiting for it in one `write_all` (their ticks
    scored in one call): possession's carry, the goals, and the potential's carry across batches as one by one."""
    batches: list[_Batch] = []
    setups: list[_WriterSetup] = []
    real_init, real_write_all = _BatchWriter.__init__, _BatchWriter.write_all

    def keep_setup(self: _BatchWriter, setup: _WriterSetup) -> None:
        setups.append(setup)
        real_init(self, setup)

    def keep_batches(self: _BatchWriter, given: Sequence[_Batch]) -> None:
        batches.extend(given)
        real_write_all(self, given)

    monkeypatch.setattr(_BatchWriter, "__init__", keep_setup)
    monkeypatch.setattr(_BatchWriter, "write_all", keep_batches)
    config = GameConfig("sibhetero", "basic", seconds=60.0, seed=4)
    result = play_game(config, sinks=[RecordingSink(tmp_path / "g.mcap", background=False, variant=variant)])
    monkeypatch.undo()
    assert result.score_west + result.score_east >= 2 and len(batches) == 6  # goals in more than one batch
    logs = []
    for name, groups in (("one-by-one", [[b] for b in batches]), ("at-once", [batches[:1], batches[1:4], batches[4:]])):
        writer = _BatchWriter(dataclasses.replace(setups[0], path=tmp_path / f"{name}.mcap"))
        for group in groups:
            writer.write_all(group)
        writer.close(None)
        logs.append((tmp_path / f"{name}.mcap").read_bytes())
    assert logs[0] == logs[1]
    reread = recorder.open(tmp_path / "at-once.mcap")
    assert reread.n_ticks == 1200 and reread.rewards("west").equals(recorder.open(tmp_path / "g.mcap").rewards("west"))


def test_a_missing_output_folder_is_refused_before_the_game(tmp_path: Path) -> None:
    sink = RecordingSink(tmp_path / "missing-folder" / "g.mcap")
    with pytest.raises(UserError, match="does not exist"):
        play_game(GameConfig("brian", "null", seconds=2.0), sinks=[sink])
    assert multiprocessing.active_children() == []


@needs_fork
def test_writer_process_that_cannot_open_the_file_fails_at_start(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def cannot_open(self: _BatchWriter, setup: _WriterSetup) -> None:
        raise OSError(13, "Permission denied", str(setup.path))

    monkeypatch.setattr(_BatchWriter, "__init__", cannot_open)  # the forked writer inherits the patch
    out = tmp_path / "g.mcap"
    with pytest.raises(PermissionError):
        play_game(GameConfig("brian", "null", seconds=2.0), sinks=[RecordingSink(out)])
    assert multiprocessing.active_children() == []
    assert list(tmp_path.iterdir()) == []  # neither the log nor an empty partial file is left


def test_a_finished_log_takes_its_name_and_an_existing_one_is_kept(tmp_path: Path) -> None:
    out = tmp_path / "g.mcap"
    play_game(GameConfig("brian", "null", seconds=2.0), sinks=[RecordingSink(out)])
    assert out.exists() and not partial_path(out).exists()
    before = out.read_bytes()
    with pytest.raises(UserError, match="exists; pass --force"):
        play_game(GameConfig("brian", "null", seconds=3.0), sinks=[RecordingSink(out)])
    assert out.read_bytes() == before
    play_game(GameConfig("brian", "null", seconds=3.0), sinks=[RecordingSink(out, force=True)])
    assert recorder.open(out).n_ticks == 60


@needs_fork
def test_writer_process_error_reaches_the_game(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(self: _BatchWriter, batches: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_BatchWriter, "write_all", broken)  # the forked writer inherits the patch
    with pytest.raises(OSError, match="No space left"):
        play_game(GameConfig("brian", "null", seconds=30.0), sinks=[RecordingSink(tmp_path / "g.mcap")])
    assert multiprocessing.active_children() == []


ABANDON = """
import sys
from soccerlog.play.game import GameConfig, play_game
from soccerlog.logs.recording import RecordingSink

records = []
class Keep:
    def start(self, config, world): self.world = world
    def tick(self, record): records.append(record)
    def end(self, result): pass

config = GameConfig("brian", "basic", seconds=15.0, seed=2)
keep = Keep()
play_game(config, sinks=[keep])
sink = RecordingSink(sys.argv[1], background=sys.argv[2] == "1")
sink.start(config, keep.world)
for record in records[:250]:
    sink.tick(record)
# no sink.end: the interpreter exits with the game never ended
"""


@pytest.mark.parametrize("background", [False, True], ids=["in-process", "writer-process"])
def test_a_game_never_ended_is_written_and_finished_at_exit(*, tmp_path: Path, background: bool) -> None:
    if background and not background_writing_available():
        pytest.skip("no fork on this platform")
    path = tmp_path / "abandoned.mcap"
    subprocess.run([sys.executable, "-c", ABANDON, str(path), "1" if background else "0"], check=True, timeout=120)
    log = recorder.open(path)
    assert not log.recovered and log.warnings == []
    assert log.n_ticks == 250 and log.events[-1].kind != "game_end"
