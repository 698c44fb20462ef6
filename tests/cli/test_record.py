"""`soccerlog record`: logs that read back, deterministic contents, and what a crash or Ctrl-C leaves."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import recorder
from soccerlog.cli.main import main
from soccerlog.infra.outputs import partial_path
from soccerlog.logs.recording import background_writing_available
from soccerlog.play.game import GameConfig, TickRecord, play_game
from soccerlog.scoring.reward import PAPER_WEIGHTS, SIDES, Weights

ROOT = Path(__file__).parent.parent.parent


def record(tmp_path: Path, name: str, *extra: str) -> Path:
    out = tmp_path / name
    assert (
        main(["record", "--west", "brian", "--east", "basic", "--seconds", "20", "--quiet", "-o", str(out), *extra])
        == 0
    )
    return out


def test_round_trip_states_equal_the_simulator(tmp_path: Path) -> None:
    rows: list[tuple[float, ...]] = []

    class Collect:
        def start(self, config, world) -> None: ...
        def tick(self, record: TickRecord) -> None:
            rows.append(record.state)

        def end(self, result) -> None: ...

    play_game(GameConfig("brian", "basic", seconds=20.0, seed=0), sinks=[Collect()])
    log = recorder.open(record(tmp_path, "g.mcap"))
    s = log.states()
    sim = np.array(rows)
    robots = sim[:, 4:].reshape(len(sim), 10, 5)
    assert np.array_equal(s.tick, np.arange(400))
    assert np.array_equal(s.ball_xy, sim[:, 0:2]) and np.array_equal(s.ball_vxy, sim[:, 2:4])
    assert np.array_equal(s.robot_xy, robots[:, :, :2])
    assert np.array_equal(s.robot_heading_rad, robots[:, :, 2])
    assert np.array_equal(s.robot_vxy, robots[:, :, 3:])
    assert log.config["game"] == {
        "west": "brian",
        "east": "basic",
        "seed": 0,
        "seconds": 20.0,
        "ticks": 400,
        "tick_s": 0.05,
    }
    assert log.events[0].kind == "kickoff" and log.events[-1].kind == "game_end"
    assert log.events[-1].detail["reason"] == "complete"


def test_same_seed_same_decoded_log(tmp_path: Path) -> None:
    a, b = recorder.open(record(tmp_path, "a.mcap")), recorder.open(record(tmp_path, "b.mcap"))
    assert a.config == b.config
    assert a.states().equals(b.states()) and a.actions().equals(b.actions())
    for side in SIDES:
        assert a.metrics(side).equals(b.metrics(side)) and a.rewards(side).equals(b.rewards(side))
    assert a.events == b.events
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()


def test_weights_file_and_no_overwrite(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = record(tmp_path, "g.mcap", "--weights", str(ROOT / "sample_logs" / "weights" / "paper.json"))
    assert Weights.from_mapping(recorder.open(out).config["weights"]) == PAPER_WEIGHTS
    capsys.readouterr()
    assert main(["record", "--seconds", "1", "--quiet", "-o", str(out)]) == 2
    assert "exists" in capsys.readouterr().err


def _start_recording(out: Path, *, session: bool = False) -> subprocess.Popen[bytes]:
    """A 10-minute recording in a subprocess (its own process group with `session`, as a shell job has),
    returned once some chunks (10 s of game each) are on disk in OUT.partial."""
    cmd = [sys.executable, "-m", "soccerlog.cli.main", "record", "--west", "brian", "--east", "basic", "--quiet"]
    proc = subprocess.Popen(
        [*cmd, "-o", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=session
    )
    partial = partial_path(out)
    deadline = time.monotonic() + 60
    while (not partial.exists() or partial.stat().st_size < 400_000) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert partial.exists() and not out.exists()
    return proc


def _children(pid: int) -> list[int]:
    """The child processes of `pid` (Linux /proc), e.g. the recording's writer process."""
    path = Path(f"/proc/{pid}/task/{pid}/children")
    return [int(p) for p in path.read_text().split()] if path.exists() else []


def _ended(pid: int) -> bool:
    status = Path(f"/proc/{pid}/status")
    try:
        return "\nState:\tZ" in status.read_text()
    except FileNotFoundError:
        return True


# The game process kills itself (SIGKILL) right after handing tick KILL_AT to the recording sink: it has
# played exactly KILL_AT + 1 ticks. 2398 is the worst case: 199 ticks of the 12th batch are still in the
# game process, so the log keeps 2200 ticks and loses 9.95 s of game.
KILL_AT = 2398
_KILL_ITSELF = """
import os, signal, sys
import soccerlog.cli.record as record

real_play = record.play_game

class KillAt:
    def start(self, config, world): pass
    def tick(self, rec):
        if rec.tick == {kill_at}:
            os.kill(os.getpid(), signal.SIGKILL)
    def end(self, result): pass

def play(config, sinks=(), **kw):
    return real_play(config, sinks=[*sinks, KillAt()], **kw)

record.play_game = play
from soccerlog.cli.main import main
main(["record", "--west", "brian", "--east", "basic", "--quiet", "-o", sys.argv[1]])
"""


def _read_when_settled(path: Path, at_least: int) -> recorder.Log:
    """The log at `path` once the writer process (which outlives a killed game briefly) wrote `at_least`."""
    deadline = time.monotonic() + 20
    while True:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            n = recorder.open(path).n_ticks
        if n >= at_least or time.monotonic() > deadline:
            return recorder.open(path)
        time.sleep(0.1)


@pytest.mark.slow
def test_killed_recording_loses_at_most_10_s(tmp_path: Path) -> None:
    out = tmp_path / "killed.mcap"
    script = _KILL_ITSELF.replace("{kill_at}", str(KILL_AT))
    proc = subprocess.run([sys.executable, "-c", script, str(out)], capture_output=True, timeout=120)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()[-2000:]
    partial = partial_path(out)
    assert not out.exists() and partial.exists()  # an unfinished log keeps the name that says so
    played = KILL_AT + 1
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = _read_when_settled(partial, played // 200 * 200)
        states = log.states()
    assert log.recovered and any(issubclass(w.category, recorder.RecoveryWarning) for w in caught)
    lost_s = (played - len(states)) * 0.05
    assert len(states) == 2200 and 0 < lost_s <= 10.0, (len(states), lost_s)
    assert np.array_equal(states.tick, np.arange(len(states)))
    # What was recovered is exactly the start of the same game played in full.
    full = tmp_path / "full.mcap"
    assert main(["record", "--west", "brian", "--east", "basic", "--seconds", "110", "--quiet", "-o", str(full)]) == 0
    assert recorder.open(full).states().equals(states)


@pytest.mark.slow
def test_killed_recording_leaves_no_writer_and_a_partial_log_info_reads(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "killed.mcap"
    proc = _start_recording(out)
    writers = _children(proc.pid)
    assert len(writers) == (1 if background_writing_available() else 0)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    for pipe in (proc.stdout, proc.stderr):  # not communicate(): the writer, if alive, still holds them
        if pipe is not None:
            pipe.close()
    # A writer process, if any, sees the game process gone and ends too (no orphan left writing).
    deadline = time.monotonic() + 20
    while not all(_ended(pid) for pid in writers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert all(_ended(pid) for pid in writers)
    partial = partial_path(out)
    assert not out.exists() and partial.exists()
    assert main(["info", str(partial), "--json"]) == 0
    captured = capsys.readouterr()
    info = json.loads(captured.out)
    assert info["recovered"] and 0 < info["ticks"] < 12000 and info["ticks"] % 200 == 0
    assert f"recovered {info['ticks']} ticks" in captured.err
    assert info["damage"]["ticks_expected"] == 12000 and "the file ends before the game's end" in info["damage"]["note"]
    # The lock died with the process, but the unfinished log is kept: replacing it takes --force.
    assert main(["record", "--seconds", "1", "--quiet", "-o", str(out)]) == 2
    assert "unfinished output of an earlier run" in capsys.readouterr().err
    assert main(["recover", str(partial), "-o", str(tmp_path / "clean.mcap")]) == 0
    clean = recorder.open(tmp_path / "clean.mcap")
    assert not clean.recovered and clean.n_ticks == info["ticks"]
    assert clean.config["damaged_source"]["ticks_read"] == info["ticks"]


@pytest.mark.parametrize(
    ("sig", "group"),
    [(signal.SIGINT, True), (signal.SIGINT, False), (signal.SIGTERM, True), (signal.SIGTERM, False)],
    ids=["ctrl-c-to-the-process-group", "sigint-to-the-game-process", "sigterm-to-the-group", "sigterm"],
)
def test_interrupt_finishes_the_log_cleanly(*, tmp_path: Path, sig: signal.Signals, group: bool) -> None:
    out = tmp_path / "interrupted.mcap"
    proc = _start_recording(out, session=True)
    writers = _children(proc.pid)
    if group:  # as Ctrl-C in a terminal does: every process of the job, the writer process too
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and b"Traceback" not in err, err.decode()[-2000:]
    assert all(_ended(pid) for pid in writers)
    assert out.exists() and not partial_path(out).exists()  # finished: renamed into place
    log = recorder.open(out)
    assert not log.recovered and log.warnings == []
    end = log.events[-1]
    assert end.kind == "game_end" and end.detail["reason"] == "interrupted"
    assert end.detail["ticks"] == log.n_ticks > 0


@pytest.mark.slow
def test_two_recordings_to_the_same_output_second_fails_clearly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "same.mcap"
    first = _start_recording(out)
    try:
        for extra in ([], ["--force"]):
            assert main(["record", "--seconds", "1", "--quiet", "-o", str(out), *extra]) == 2
            err = capsys.readouterr().err.strip()
            assert err == f"soccerlog record: error: {out}: another process is writing it (same.mcap.partial is locked)"
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=60)
    assert first.returncode == 130
    log = recorder.open(out)  # the first recording's log, whole
    assert not log.recovered and log.events[-1].kind == "game_end"


def test_a_failing_disk_is_a_one_line_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from soccerlog.logs.recording import _BatchWriter

    def full_disk(self: _BatchWriter, batches: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_BatchWriter, "write_all", full_disk)
    out = tmp_path / "g.mcap"
    assert main(["record", "--seconds", "30", "--quiet", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    partial = partial_path(out)
    assert err.strip() == (
        f"soccerlog record: error: [Errno 28] No space left on device; the ticks written so far are in {partial}"
    )
    assert not out.exists()  # not a finished recording: it keeps the unfinished name
    log = recorder.open(partial)  # the writer finished the file it had begun
    assert log.n_ticks == 0 and not log.recovered
