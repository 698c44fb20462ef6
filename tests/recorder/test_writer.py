"""LogWriter: argument checks, tick order, chunking and flushing, file layout."""

from __future__ import annotations

import pytest
from mcap.reader import make_reader

import recorder
from recorder import schema
from tests.recorder.synth import GAME_KINDS, synth_game, write_game


def test_ticks_must_increase(tmp_path):
    g = synth_game(100, seed=0)
    with recorder.LogWriter(tmp_path / "a.mcap", config={}) as w:
        w.write_states(g.states.select(slice(0, 50)))
        with pytest.raises(ValueError, match="ticks must increase"):
            w.write_states(g.states.select(slice(40, 60)))
        with pytest.raises(ValueError, match="ticks must increase"):
            w.write_actions(g.actions.select([3, 2]))
        w.write_states(g.states.select(slice(50, 100)))  # the writer is still usable
    assert recorder.open(tmp_path / "a.mcap").states().equals(g.states)


def test_wrong_batch_type_and_closed_writer(tmp_path):
    g = synth_game(10, seed=0)
    w = recorder.LogWriter(tmp_path / "a.mcap", config={})
    with pytest.raises(TypeError, match="expected StateArrays"):
        w.write_states(g.actions)
    with pytest.raises(ValueError, match="side must be"):
        w.write_metrics("north", g.metrics["west"])
    w.close()
    w.close()  # idempotent
    assert w.closed
    with pytest.raises(ValueError, match="closed"):
        w.write_states(g.states)


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"config": {"x": object()}}, TypeError),
        ({"config": {1: "x"}}, TypeError),
        ({"config": {}, "compression": "bz2"}, ValueError),
        ({"config": {}, "tick_ns": 0}, ValueError),
    ],
)
def test_bad_arguments(tmp_path, kwargs, error):
    with pytest.raises(error):
        recorder.LogWriter(tmp_path / "a.mcap", **kwargs)


def test_chunks_hold_one_channel_and_at_most_the_flush_interval(tmp_path):
    g = synth_game(1000, seed=0)  # 50 s
    path = tmp_path / "a.mcap"
    write_game(path, g, batch=100)  # 5-s batches
    with path.open("rb") as f:
        summary = make_reader(f, validate_crcs=True).get_summary()
        f.seek(0)
        n = sum(1 for _ in make_reader(f, validate_crcs=True).iter_messages())  # CRCs checked by mcap
    assert n == 6 * 1000 + len(g.events) + len(g.decisions)
    assert summary.statistics.channel_message_counts[1] == 1000
    for ci in summary.chunk_indexes:
        assert len(ci.message_index_offsets) == 1 and ci.compression == "zstd"
        assert ci.message_end_time - ci.message_start_time < 10_000_000_000
    state_chunks = [ci for ci in summary.chunk_indexes if 1 in ci.message_index_offsets]
    assert len(state_chunks) == 5
    game_types = {c.full_type for c in schema.CHANNELS if c.kind in GAME_KINDS}
    assert {s.name for s in summary.schemas.values()} == game_types


def test_mcap_stream_reader_validates_the_whole_file(tmp_path):
    """The reference reader, reading front to back with every CRC (data section, chunks) checked."""
    from mcap.stream_reader import StreamReader

    path = tmp_path / "a.mcap"
    write_game(path, synth_game(300, seed=1))
    with path.open("rb") as f:
        records = list(StreamReader(f, validate_crcs=True).records)
    assert type(records[-1]).__name__ == "Footer"


def test_the_library_string_names_the_mcap_version():
    from importlib.metadata import version

    from recorder import writer

    assert f"soccerlog-recorder/1 (mcap-python {version('mcap')})" == writer.LIBRARY
