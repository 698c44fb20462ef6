"""`soccerlog record`: logs that read back, deterministic contents, and what a crash or Ctrl-C leaves."""

from __future__ import annotations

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
from soccerlog.game import GameConfig, TickRecord, play_game
from soccerlog.recording import background_writing_available
from soccerlog.reward import PAPER_WEIGHTS, SIDES, Weights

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


def _start_recording(out: Path) -> subprocess.Popen[bytes]:
    cmd = [
        sys.executable,
        "-m",
        "soccerlog.cli.main",
        "record",
        "--west",
        "brian",
        "--east",
        "basic",
        "--quiet",
        "-o",
        str(out),
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    # Wait until some chunks (10 s of game each) are on disk.
    while (not out.exists() or out.stat().st_size < 400_000) and time.monotonic() < deadline:
        time.sleep(0.05)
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


def test_killed_recording_is_read_up_to_the_damage(tmp_path: Path) -> None:
    out = tmp_path / "killed.mcap"
    proc = _start_recording(out)
    writers = _children(proc.pid)
    assert len(writers) == (1 if background_writing_available() else 0)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    # A writer process, if any, sees the game process gone and ends too (no orphan left writing).
    deadline = time.monotonic() + 20
    while not all(_ended(pid) for pid in writers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert all(_ended(pid) for pid in writers)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = recorder.open(out)
        states = log.states()
    assert log.recovered and any(issubclass(w.category, recorder.RecoveryWarning) for w in caught)
    assert "recovered" in log.warnings[0]
    n = len(states)
    assert 0 < n < 12000 and np.array_equal(states.tick, np.arange(n))
    # What was recovered is exactly the start of the same game played in full.
    full = tmp_path / "full.mcap"
    sink_log = recorder.open(record_full_prefix(full, seconds=n * 0.05))
    assert sink_log.states().equals(states)


def record_full_prefix(out: Path, seconds: float) -> Path:
    assert (
        main(["record", "--west", "brian", "--east", "basic", "--seconds", f"{seconds}", "--quiet", "-o", str(out)])
        == 0
    )
    return out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_interrupt_finishes_the_log_cleanly(tmp_path: Path, sig: signal.Signals) -> None:
    out = tmp_path / "interrupted.mcap"
    proc = _start_recording(out)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and b"Traceback" not in err, err.decode()[-2000:]
    log = recorder.open(out)
    assert not log.recovered and log.warnings == []
    end = log.events[-1]
    assert end.kind == "game_end" and end.detail["reason"] == "interrupted"
    assert end.detail["ticks"] == log.n_ticks > 0


def test_a_failing_disk_is_a_one_line_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from soccerlog.recording import _BatchWriter

    def full_disk(self: _BatchWriter, batch: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_BatchWriter, "write", full_disk)
    out = tmp_path / "g.mcap"
    assert main(["record", "--seconds", "30", "--quiet", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.strip() == "soccerlog record: error: [Errno 28] No space left on device"
    log = recorder.open(out)  # the writer finished the file it had begun
    assert log.n_ticks == 0 and not log.recovered
