"""Damaged logs: truncated, unfinished (killed writer), corrupt chunks, not-a-log files.

Every damaged read must warn (RecoveryWarning, also kept in Log.warnings), return only data that is
intact, and never raise a traceback; files that are not soccerlog logs raise LogError."""

from __future__ import annotations

import re
import shutil
import signal
import socket
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import recorder
from recorder import schema
from recorder.arrays import Event
from tests.recorder.synth import GAME_KINDS, SIDES, synth_game, write_game

N = 1200  # 60 s: six 10-s chunks per channel


@pytest.fixture(scope="module")
def game():
    return synth_game(N, seed=4)


@pytest.fixture(scope="module")
def good(tmp_path_factory, game):
    path = tmp_path_factory.mktemp("damage") / "good.mcap"
    write_game(path, game, batch=100)
    return path


def _chunks(path: Path):
    """(topic, offset, length) of every chunk, from the summary, via the mcap package."""
    from mcap.reader import make_reader

    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    topics = {cid: ch.topic for cid, ch in summary.channels.items()}
    return [
        (topics[next(iter(ci.message_index_offsets))], ci.chunk_start_offset, ci.chunk_length)
        for ci in summary.chunk_indexes
    ]


def _open_damaged(path: Path) -> tuple[recorder.Log, list[str]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = recorder.open(path)
        states = log.states()
        log.actions()
        for side in SIDES:
            log.metrics(side)
            log.rewards(side)
        log.steps_frame()
    messages = [str(w.message) for w in caught if issubclass(w.category, recorder.RecoveryWarning)]
    assert messages == log.warnings
    assert len(states) == log.n_ticks
    return log, messages


def _assert_prefix(log: recorder.Log, game) -> None:
    """What was recovered is exactly the first ticks of the game, channel by channel."""
    s = log.states()
    assert s.equals(game.states.select(slice(0, len(s))))
    a = log.actions()
    assert a.equals(game.actions.select(slice(0, len(a))))
    for side in SIDES:
        m = log.metrics(side)
        assert m.equals(game.metrics[side].select(slice(0, len(m))))
        r = log.rewards(side)
        assert r.equals(game.rewards[side].select(slice(0, len(r))))
    d = log.decisions()
    assert d.equals(game.decisions.select(slice(0, len(d))))


def _truncation_points(path: Path) -> dict[str, int]:
    size = path.stat().st_size
    chunks = _chunks(path)
    state_chunks = [c for c in chunks if c[0] == schema.TOPIC_STATE]
    second = state_chunks[1]
    last = max(chunks, key=lambda c: c[1])
    last_events = max((c for c in chunks if c[0] == schema.TOPIC_EVENTS), key=lambda c: c[1])
    data_end = last[1] + last[2]  # (message index follows, then DataEnd)
    return {
        "after_metadata": chunks[0][1] - 1,
        "inside_first_state_chunk": state_chunks[0][1] + state_chunks[0][2] // 2,
        "at_a_chunk_boundary": second[1],
        "inside_second_state_chunk": second[1] + 100,
        "inside_last_state_chunk": state_chunks[-1][1] + state_chunks[-1][2] // 3,
        "inside_last_chunk": last_events[1] + last_events[2] // 3,
        "inside_summary": data_end + (size - data_end) // 2,
        "inside_footer": size - 20,
        "closing_magic_cut": size - 3,
    }


@pytest.mark.parametrize(
    "where",
    [
        "after_metadata",
        "inside_first_state_chunk",
        "at_a_chunk_boundary",
        "inside_second_state_chunk",
        "inside_last_state_chunk",
        "inside_last_chunk",
        "inside_summary",
        "inside_footer",
        "closing_magic_cut",
    ],
)
def test_truncated_log_reads_up_to_the_damage(*, tmp_path, good, game, where):
    cut = _truncation_points(good)[where]
    path = tmp_path / f"cut_{where}.mcap"
    path.write_bytes(good.read_bytes()[:cut])
    log, messages = _open_damaged(path)
    assert log.recovered
    assert messages and f"recovered {log.n_ticks} ticks" in messages[0]
    _assert_prefix(log, game)
    assert log.config == game.config
    expected_ticks = {
        "after_metadata": 0,
        "inside_first_state_chunk": 0,
        "at_a_chunk_boundary": 200,  # whole 10-s chunks
        "inside_second_state_chunk": 200,
        "inside_last_state_chunk": N - 200,
        "inside_last_chunk": N,  # the last events chunk (then the decisions'), written at close
    }
    assert log.n_ticks == expected_ticks.get(where, N)  # a cut summary loses no data
    if where in ("inside_summary", "inside_footer", "closing_magic_cut"):
        assert log.events == game.events
    if where == "inside_last_chunk":
        assert log.events == [e for e in game.events if e.tick < 1000]  # events of the last 10 s are lost
        assert len(log.decisions()) == (game.decisions.tick < 1000).sum()


def test_unfinished_file_of_a_live_writer(tmp_path, game):
    """A writer that is never closed: what it flushed is readable, and at most ~10 s is missing."""
    path = tmp_path / "live.mcap"
    w = write_game(path, game, batch=20, close=False, attachments=False)  # 1-s batches
    snapshot = tmp_path / "snapshot.mcap"
    shutil.copyfile(path, snapshot)
    w.close()
    log, messages = _open_damaged(snapshot)
    assert log.recovered and "without a summary" in messages[0]
    missing_s = (N - log.n_ticks) * 0.05
    assert 0 < missing_s <= 10.0 + 1.0  # flush interval plus the batch being handed over
    _assert_prefix(log, game)
    assert recorder.open(path).n_ticks == N  # and the closed file is complete


def test_flush_interval_bounds_what_is_unwritten(tmp_path, game):
    path = tmp_path / "flush.mcap"
    w = recorder.LogWriter(path, config={}, flush_interval_ns=2_000_000_000)
    worst = 0
    for k in range(0, 600, 10):  # 0.5-s batches
        w.write_states(game.states.select(slice(k, k + 10)))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            on_disk = recorder.open(path).n_ticks
        worst = max(worst, k + 10 - on_disk)
    w.close()
    assert worst * 0.05 <= 2.0 + 0.5


_KILLED_WRITER = textwrap.dedent(
    """
    import sys, time
    sys.path.insert(0, {root!r})
    from tests.recorder.synth import synth_game
    import recorder
    game = synth_game(20000, seed=9)
    w = recorder.LogWriter({path!r}, config=game.config)
    for k in range(0, 20000, 20):
        w.write_states(game.states.select(slice(k, k + 20)))
        w.write_actions(game.actions.select(slice(k, k + 20)))
        if k == 600:
            print("flushed", flush=True)
        time.sleep(0.002)
    """
)


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL")
def test_killed_writer_process_leaves_a_recoverable_file(tmp_path):
    path = tmp_path / "killed.mcap"
    root = str(Path(__file__).resolve().parents[2])
    proc = subprocess.Popen(
        [sys.executable, "-c", _KILLED_WRITER.format(root=root, path=str(path))], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "flushed"
        time.sleep(0.3)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate()  # waits, and closes its pipe
    log, messages = _open_damaged(path)
    assert log.recovered and "without a summary" in messages[0]
    assert log.n_ticks >= 400 and log.n_ticks % 200 == 0
    game = synth_game(20000, seed=9)
    assert log.states().equals(game.states.select(slice(0, log.n_ticks)))
    assert log.config == game.config


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_flipped_byte_in_a_chunk_is_detected_not_returned(tmp_path, game, compression):
    path = tmp_path / f"flip_{compression}.mcap"
    write_game(path, game, compression=compression)
    topic, offset, length = [c for c in _chunks(path) if c[0] == schema.TOPIC_STATE][2]  # ticks 400..599
    data = bytearray(path.read_bytes())
    data[offset + length - length // 3] ^= 0x10
    path.write_bytes(bytes(data))

    log = recorder.open(path)  # the summary is intact: opening reads no chunk
    assert not log.recovered
    with pytest.warns(recorder.RecoveryWarning) as caught:
        states = log.states()
    text = " ".join(str(w.message) for w in caught)
    assert "corrupt chunk" in text and "/game/state" in text and "ticks 400..599" in text
    assert log.recovered and log.warnings
    keep = np.r_[0:400, 600:N]
    assert states.equals(game.states.select(keep))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # other channels are intact and are read without complaint
        assert log.actions().equals(game.actions)
        assert log.metrics("west").equals(game.metrics["west"])
    assert log.n_ticks == N - 200
    frame = log.steps_frame()
    assert frame.height == N - 200 and frame["west.reward"].null_count() == 0


def test_corrupt_chunk_of_other_channel_is_not_read(tmp_path, game):
    """Reading one channel decodes only its own chunks: damage elsewhere goes unnoticed."""
    path = tmp_path / "flip_actions.mcap"
    write_game(path, game)
    _, offset, length = [c for c in _chunks(path) if c[0] == schema.TOPIC_ACTIONS][0]
    data = bytearray(path.read_bytes())
    data[offset + length // 2] ^= 0xFF
    path.write_bytes(bytes(data))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
        assert log.states().equals(game.states)
    with pytest.warns(recorder.RecoveryWarning):
        problems = log.verify()
    assert len(problems) == 1 and "/game/actions" in problems[0] and "ticks 0..199" in problems[0]


def test_flipped_byte_in_summary_falls_back_to_a_scan(tmp_path, good, game):
    data = bytearray(good.read_bytes())
    data[-60] ^= 0x01  # inside the summary section
    path = tmp_path / "summary_flip.mcap"
    path.write_bytes(bytes(data))
    log, messages = _open_damaged(path)
    assert log.recovered and log.n_ticks == N
    assert log.states().equals(game.states) and log.events == game.events


def test_damaged_attachment_is_reported(tmp_path, game):
    path = tmp_path / "att.mcap"
    write_game(path, game)
    raw = path.read_bytes()
    i = raw.index(bytes(range(256)))
    path.write_bytes(raw[:i] + b"\xff" + raw[i + 1 :])
    log = recorder.open(path)
    with pytest.warns(recorder.RecoveryWarning, match="qtable.bin"):
        atts = log.attachments
    assert set(atts) == {"config.json"}


def test_interrupted_with_block_finishes_the_file(tmp_path, game):
    path = tmp_path / "ctrl_c.mcap"
    with pytest.raises(KeyboardInterrupt), recorder.LogWriter(path, config={"seed": 1}) as w:
        w.write_states(game.states.select(slice(0, 300)))
        w.write_event(Event(10, "goal", {"side": "west"}))
        raise KeyboardInterrupt
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
    assert not log.recovered and log.n_ticks == 300 and len(log.events) == 1


def test_exception_in_with_block_finishes_the_file(tmp_path, game):
    path = tmp_path / "boom.mcap"
    with pytest.raises(RuntimeError), recorder.LogWriter(path, config={}) as w:
        w.write_states(game.states.select(slice(0, 50)))
        raise RuntimeError("team crashed")
    log = recorder.open(path)
    assert not log.recovered and log.n_ticks == 50


def test_partial_write_is_dropped_on_close(tmp_path, game):
    """A write cut short (e.g. Ctrl-C inside file.write) leaves a partial record; close() removes it."""
    path = tmp_path / "partial.mcap"
    w = recorder.LogWriter(path, config={})
    w.write_states(game.states.select(slice(0, 300)))
    w.flush()
    w._file.write(b"\x06garbage")  # what an interrupted write of the next chunk could leave behind
    w.write_states(game.states.select(slice(300, 400)))
    w.close()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
        assert log.states().equals(game.states.select(slice(0, 400)))


# -- not a log --------------------------------------------------------------------------------------


def test_missing_file(tmp_path):
    with pytest.raises(recorder.LogError, match="no such file"):
        recorder.open(tmp_path / "nope.mcap")


def test_directory(tmp_path):
    with pytest.raises(recorder.LogError, match="directory"):
        recorder.open(tmp_path)


@pytest.mark.parametrize("content", [b"", b"hello, world\n" * 10, b"\x89PNG\r\n\x1a\n" + bytes(100)])
def test_not_an_mcap(tmp_path, content):
    path = tmp_path / "x.mcap"
    path.write_bytes(content)
    with pytest.raises(recorder.LogError, match="not an MCAP file"):
        recorder.open(path)


def test_truncated_inside_magic(tmp_path, good):
    path = tmp_path / "x.mcap"
    path.write_bytes(good.read_bytes()[:5])
    with pytest.raises(recorder.LogError, match="cut off after 5 bytes"):
        recorder.open(path)


def test_mcap_that_is_not_soccerlog(tmp_path):
    from mcap.writer import Writer

    path = tmp_path / "other.mcap"
    with path.open("wb") as f:
        w = Writer(f)
        w.start(profile="", library="someone-else")
        sid = w.register_schema("pose", "jsonschema", b"{}")
        cid = w.register_channel("/pose", "json", sid)
        w.add_message(cid, 1, b"{}", 1)
        w.finish()
    with pytest.raises(recorder.LogError, match="not a soccerlog log"):
        recorder.open(path)


def test_newer_format_is_refused(tmp_path, monkeypatch):
    path = tmp_path / "future.mcap"
    monkeypatch.setitem(schema.FORMAT_VERSIONS, "paper12", 99)
    with recorder.LogWriter(path, config={}):
        pass
    monkeypatch.setitem(schema.FORMAT_VERSIONS, "paper12", 1)
    with pytest.raises(recorder.LogError, match="format 99; this reader knows up to 2"):
        recorder.open(path)


def test_errors_are_one_line(tmp_path):
    path = tmp_path / "x.mcap"
    path.write_bytes(b"nope")
    with pytest.raises(recorder.LogError) as err:
        recorder.open(path)
    assert "\n" not in str(err.value)


@pytest.mark.skipif(not hasattr(socket, "AF_UNIX"), reason="needs a Unix socket")
def test_os_error_is_a_log_error_also_as_root(tmp_path):
    """A path that exists but is no file to read, by root too (CI runs as root, which reads any file whatever
    its mode): a Unix socket (whose open() fails with ENXIO) is refused before it is opened, as a FIFO is."""
    path = tmp_path / "unreadable.mcap"
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(path))
        with pytest.raises(recorder.LogError, match=r"unreadable\.mcap: is not a regular file \(a pipe, a socket"):
            recorder.open(path)


_UNCLOSED_WRITER = textwrap.dedent(
    """
    import sys
    sys.path.insert(0, {root!r})
    from tests.recorder.synth import synth_game
    import recorder
    game = synth_game(300, seed=9)
    w = recorder.LogWriter({path!r}, config=game.config)
    w.write_states(game.states)
    {ending}
    """
)


@pytest.mark.slow
@pytest.mark.parametrize("ending", ["pass", "raise KeyboardInterrupt", "sys.exit(3)"])
def test_writer_never_closed_is_finished_at_exit(tmp_path, ending):
    path = tmp_path / "unclosed.mcap"
    root = str(Path(__file__).resolve().parents[2])
    code = _UNCLOSED_WRITER.format(root=root, path=str(path), ending=ending)
    subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
    assert not log.recovered and log.n_ticks == 300


def test_flush_interrupted_mid_write_leaves_a_consistent_file(tmp_path, game):
    """Ctrl-C inside the write of a flush: that flush's ticks are lost, the file is still finished cleanly."""
    path = tmp_path / "interrupted_flush.mcap"
    w = recorder.LogWriter(path, config={})
    w.write_states(game.states.select(slice(0, 200)))
    w.flush()
    real_write = w._file.write

    def half_then_interrupt(data):
        real_write(bytes(data)[: len(data) // 2])
        raise KeyboardInterrupt

    w.write_states(game.states.select(slice(200, 400)))
    w._file.write = half_then_interrupt
    with pytest.raises(KeyboardInterrupt):
        w.flush()
    w._file.write = real_write
    w.write_states(game.states.select(slice(400, 500)))
    w.close()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        log = recorder.open(path)
        assert not log.recovered
        with pytest.warns(recorder.RecoveryWarning, match="ticks 200..399 are missing"):
            s = log.states()
    assert s.equals(game.states.select(np.r_[0:200, 400:500]))


def test_channel_health_of_a_whole_log(good, game):
    log = recorder.open(good)
    health = log.channel_health()
    assert list(health) == [spec.topic for spec in schema.CHANNELS if spec.kind in GAME_KINDS]
    for topic, h in health.items():
        expected = {schema.TOPIC_EVENTS: len(game.events), schema.TOPIC_DECISIONS: len(game.decisions)}.get(topic, N)
        assert h == recorder.ChannelHealth(topic, expected, expected, ()) and h.lost == 0


def test_channel_health_counts_what_a_corrupt_chunk_lost(tmp_path, game):
    path = tmp_path / "flip.mcap"
    write_game(path, game)
    _, offset, length = [c for c in _chunks(path) if c[0] == schema.TOPIC_STATE][2]  # ticks 400..599
    data = bytearray(path.read_bytes())
    data[offset + length // 2] ^= 0x10
    path.write_bytes(bytes(data))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        health = recorder.open(path).channel_health()
    state = health[schema.TOPIC_STATE]
    assert state == recorder.ChannelHealth(schema.TOPIC_STATE, N - 200, N, ((400, 599),)) and state.lost == 200
    assert health[schema.TOPIC_ACTIONS] == recorder.ChannelHealth(schema.TOPIC_ACTIONS, N, N, ())


def test_channel_health_of_an_unfinished_file_counts_gaps_only(tmp_path, good):
    path = tmp_path / "cut.mcap"
    data = good.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        log = recorder.open(path)
        health = log.channel_health()
    state = health[schema.TOPIC_STATE]
    assert state.recorded is None and state.readable == log.n_ticks and state.missing_ticks == ()
    assert state.lost == 0  # the lost tail cannot be counted without a summary
    gappy = recorder.ChannelHealth("/x", 5, None, ((0, 1), (7, 9)))
    assert gappy.lost == 5
    assert recorder.ChannelHealth("/x", 5, 8, ((0, 1),)).lost == 3


def test_log_repr_and_a_missing_attachment(good, tmp_path):
    log = recorder.open(good)
    assert repr(log) == "<recorder.Log good.mcap: 8 channels>"  # the seven game channels and the decisions
    with pytest.raises(KeyError) as err:
        log.attachment("nope.bin")
    assert err.value.args == ("nope.bin",)
    assert log.attachment("qtable.bin") == bytes(range(256)) * 4
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(good.read_bytes()[:-100])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert repr(recorder.open(cut)) == "<recorder.Log cut.mcap: 8 channels, recovered>"


def _flip_state_chunk(path: Path, index: int) -> int:
    """Flip a byte inside the index-th /game/state chunk; returns the chunk's offset."""
    _, offset, length = [c for c in _chunks(path) if c[0] == schema.TOPIC_STATE][index]
    data = bytearray(path.read_bytes())
    data[offset + length // 2] ^= 0x10
    path.write_bytes(bytes(data))
    return offset


def test_a_corrupt_chunk_is_described_exactly(tmp_path, game):
    """The warning names the file, the chunk's byte, its channel, its ticks (from a log time that does not
    start at 0) and the reason; with the summary intact the count per chunk is not known."""
    path = tmp_path / "late.mcap"
    write_game(path, game, start_time_ns=7_000_000_000)
    offset = _flip_state_chunk(path, 2)  # ticks 400..599
    log = recorder.open(path)
    with pytest.warns(recorder.RecoveryWarning) as caught:
        log.states()
    (message,) = {str(w.message) for w in caught if "corrupt chunk" in str(w.message)}
    assert re.fullmatch(
        rf"late\.mcap: corrupt chunk at byte {offset} \(/game/state, ticks 400\.\.599\): CRC mismatch "
        r"\(stored [0-9a-f]{8}, computed [0-9a-f]{8}\); its messages were skipped",
        message,
    ), message


def test_a_corrupt_chunk_of_a_scanned_file_counts_its_lost_messages(tmp_path, game):
    """Without a summary (cut off) the chunks are indexed by scanning: a corrupt one's messages are counted
    as skipped and left out of the channel's message count."""
    path = tmp_path / "scanned.mcap"
    write_game(path, game)
    offset = _flip_state_chunk(path, 1)  # ticks 200..399
    path.write_bytes(path.read_bytes()[:-200])  # the summary's end: the file is scanned
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = recorder.open(path)
        problems = log.verify()
    assert log.recovered
    assert f"scanned.mcap: corrupt chunk at byte {offset} (/game/state, ticks 200..399): CRC mismatch (stored " in (
        " ".join(problems)
    )
    assert any(m.endswith("its 200 messages were skipped") for m in problems)
    assert log.message_counts["/game/state"] == N - 200 and log.message_counts["/game/actions"] == N
    assert len({str(w.message) for w in caught}) == len(problems)


def test_verify_checks_attachments_too_and_names_their_damage(tmp_path, game):
    path = tmp_path / "att.mcap"
    write_game(path, game)
    raw = path.read_bytes()
    i = raw.index(bytes(range(256)))
    path.write_bytes(raw[:i] + b"\xff" + raw[i + 1 :])
    log = recorder.open(path)
    with pytest.warns(recorder.RecoveryWarning):
        problems = log.verify()
    assert problems == ["att.mcap: attachment 'qtable.bin' is damaged (CRC mismatch); skipped"]
    assert log.recovered


def test_a_misplaced_attachment_is_damage_not_data(tmp_path, game):
    """The summary points at an attachment whose record is not one (its opcode byte changed)."""
    from mcap.reader import make_reader

    path = tmp_path / "moved.mcap"
    write_game(path, game)
    with path.open("rb") as f:
        index = next(a for a in make_reader(f).get_summary().attachment_indexes if a.name == "config.json")
    data = bytearray(path.read_bytes())
    data[index.offset] = 0x0F  # no longer an Attachment record (0x09)
    path.write_bytes(bytes(data))
    log = recorder.open(path)
    with pytest.warns(recorder.RecoveryWarning):
        atts = log.attachments
    assert set(atts) == {"qtable.bin"}
    assert log.warnings == ["moved.mcap: attachment 'config.json' is damaged (cut off or misplaced); skipped"]
