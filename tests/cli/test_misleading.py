"""Messages that say what is wrong (issue 19, "Misleading messages"): each case a message once got wrong."""

from __future__ import annotations

import json
import os
import re
import shutil
import socket
from pathlib import Path

import pytest

import recorder
from soccerlog.cli.main import main
from soccerlog.infra.outputs import LOCK_NAME, partial_path
from soccerlog.scoring.reward import METRIC_NAMES

ROOT = Path(__file__).parent.parent.parent
SAMPLES = ROOT / "sample_logs"
PAPER = SAMPLES / "weights" / "paper.json"
LOG = SAMPLES / "brian-null-30s.mcap"


def _error(capsys: pytest.CaptureFixture[str], argv: list[str], code: int = 2) -> str:
    assert main(argv) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_recover_of_the_partial_log_onto_its_final_name_works(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The README's own `recover game.mcap.partial -o game.mcap`: the partial is the input, read and kept."""
    game = tmp_path / "game.mcap"
    partial = partial_path(game)
    shutil.copy(LOG, partial)
    before = partial.read_bytes()
    assert main(["recover", str(partial), "-o", str(game)]) == 0
    assert f"{game}: " in capsys.readouterr().out
    assert recorder.open(game).n_ticks == recorder.open(partial).n_ticks > 0
    assert partial.read_bytes() == before  # the source is not changed
    assert sorted(p.name for p in tmp_path.iterdir()) == ["game.mcap", "game.mcap.partial"]
    # the output itself as the input is still refused
    assert "is the input" in _error(capsys, ["recover", str(game), "-o", str(game), "--force"])


def test_a_recording_over_its_own_partial_input_is_still_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """train writes OUT.partial itself: a policy read from OUT.partial cannot be written aside, so it is refused."""
    game = tmp_path / "t.mcap"
    shutil.copy(SAMPLES / "learning" / "train-paper-schemademo-60s.mcap", partial_path(game))
    before = partial_path(game).read_bytes()
    line = _error(capsys, ["train", "--continue", str(partial_path(game)), "-o", str(game), "--force", "--quiet"])
    assert "is the input" in line
    assert partial_path(game).read_bytes() == before


def test_a_bad_weights_value_is_cut_in_the_message(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    w = {name: 1.0 for name in METRIC_NAMES}
    w[METRIC_NAMES[0]] = list(range(100_000))
    bad = tmp_path / "w.json"
    bad.write_text(json.dumps(w))
    line = _error(capsys, ["rescore", "--weights", str(bad), str(LOG)])
    assert line.endswith("must be a number, got [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 1...")
    assert len(line) < len(str(bad)) + 150  # the path, the key, 40 characters of the value
    w = {name: 1.0 for name in METRIC_NAMES} | {"x" * 10_000: 1.0}
    bad.write_text(json.dumps(w))
    assert (
        len(_error(capsys, ["rescore", "--weights", str(bad), str(LOG)])) < len(str(bad)) + 500
    )  # the known names are listed


def test_a_length_past_a_day_is_echoed_as_given(capsys: pytest.CaptureFixture[str]) -> None:
    line = _error(capsys, ["play", "--seconds", "86400.01"])
    assert line.endswith("got 86400.01")


def test_a_bind_address_that_is_no_address_is_not_a_busy_port(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    line = _error(capsys, ["view", str(LOG), "--web", "--bind", "999.1.1.1"])
    assert "999.1.1.1 is not an IP address or a known host name" in line and "in use" not in line
    line = _error(capsys, ["view", str(LOG), "--web", "--bind", "192.0.2.1"])  # TEST-NET: not this machine's
    assert "is not an address of this machine" in line
    with socket.socket() as s:  # a port really in use is still said so
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        line = _error(capsys, ["view", str(LOG), "--web", "--web-port", str(port)])
    assert "the port is in use on 127.0.0.1" in line


def test_report_into_its_own_input_says_so_first(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "logs"
    folder.mkdir()
    shutil.copy(LOG, folder / "a.mcap")
    for extra in ([], ["--force"]):
        line = _error(capsys, ["report", str(folder), "-o", str(folder), *extra])
        assert "is the input itself" in line and "--force" not in line


@pytest.mark.parametrize("kind", ["fifo", "device"])
def test_a_file_read_by_path_that_is_a_pipe_or_a_device_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str
) -> None:
    """Reading a FIFO or /dev/zero would block (or read) for ever: weights, policies and logs alike."""
    if kind == "fifo":
        path = tmp_path / "pipe.json"
        os.mkfifo(path)
    else:
        path = Path("/dev/zero")
    line = _error(capsys, ["rescore", "--weights", str(path), str(LOG)])
    assert "is not a regular file" in line
    line = _error(capsys, ["record", "--seconds", "0.1", "--weights", str(path), "-o", str(tmp_path / "g.mcap")])
    assert "is not a regular file" in line
    for argv in (["info", str(path)], ["evaluate", "--policy", str(path), "--games", "1", "--quiet"]):
        assert "is not a regular file" in _error(capsys, argv)
    line = _error(capsys, ["learn", "--from", str(path), "--weights", str(PAPER), "-o", str(tmp_path / "p.mcap")])
    assert "is not a regular file" in line


def test_report_leaves_no_lock_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["report", str(LOG), "-o", str(out)]) == 0
    assert not (out / LOCK_NAME).exists()
    assert (out / "report.md").exists()


def test_help_shows_percent_signs_once(capsys: pytest.CaptureFixture[str]) -> None:
    for command in ("evaluate", "reproduce"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        text = capsys.readouterr().out
        assert "95%" in text and "%%" not in text


def test_rescore_says_what_it_wrote(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.parquet"
    assert main(["rescore", "--weights", str(PAPER), str(LOG), "-o", str(out)]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert last.startswith("wrote ") and last.endswith(f" to {out}")
    out2 = tmp_path / "r.mcap"
    assert main(["rescore", "--weights", str(PAPER), str(LOG), "-o", str(out2), "--json"]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)  # stdout stays one JSON document
    assert captured.err.strip() == f"wrote {LOG} rescored under {PAPER} to {out2}"
    out3 = tmp_path / "r.csv"
    assert main(["rescore", "--weights", str(PAPER), str(LOG), "-o", str(out3)]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert last.startswith("wrote ") and last.endswith(f" to {out3}")


def test_train_says_where_the_ticks_are_after_a_failed_write(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from soccerlog.logs.recording import _BatchWriter

    def full_disk(self: _BatchWriter, batches: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_BatchWriter, "write_all", full_disk)
    out = tmp_path / "t.mcap"
    line = _error(capsys, ["train", "--seconds", "30", "--quiet", "-o", str(out)], code=1)
    assert line == (
        f"soccerlog train: error: [Errno 28] No space left on device; the ticks written so far are in "
        f"{partial_path(out)}"
    )


def test_learn_refuses_logs_of_different_learner_setups(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    logs = {}
    for name, extra in (("plain", []), ("shared", ["--shared-table"]), ("ticks5", ["--decision-ticks", "5"])):
        logs[name] = tmp_path / f"{name}.mcap"
        argv = ["train", "--seconds", "3", "--quiet", "-o", str(logs[name]), *extra]
        assert main(argv) == 0
    capsys.readouterr()
    out = str(tmp_path / "p.mcap")
    for other, setting in (("shared", "shared_table = True"), ("ticks5", "decision_ticks = 5")):
        argv = ["learn", "--from", str(logs["plain"]), str(logs[other]), "--weights", str(PAPER), "-o", out]
        line = _error(capsys, argv)
        assert f"{other}.mcap was played with learner setting {setting}" in line
    # one setup, two logs: learned from both
    assert main(["learn", "--from", str(logs["plain"]), str(logs["plain"]), "--weights", str(PAPER), "-o", out]) == 0


def test_reproduce_into_a_ga_run_folder_says_what_the_folder_is(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "ga"
    shutil.copytree(SAMPLES / "ga-run", run)
    line = _error(capsys, ["reproduce", "-o", str(run), "--quick", "--quiet"])
    assert line.endswith(f"{run} holds a GA run (`soccerlog evolve`), not a reproduction folder; use another folder")


@pytest.mark.parametrize("command", ["rescore", "export", "view"])
def test_a_ga_runs_record_is_not_read_as_a_game(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    run_log = SAMPLES / "ga-run" / "run.mcap"
    argv = {
        "rescore": ["rescore", "--weights", str(PAPER), str(run_log)],
        "export": ["export", str(run_log), "-o", str(tmp_path / "s.csv")],
        "view": ["view", str(run_log), "--save", str(tmp_path / "r.rrd")],
    }[command]
    line = _error(capsys, argv)
    assert f"{run_log} is a GA run's record" in line and "not a game log" in line
    assert list(tmp_path.iterdir()) == []


def test_info_of_a_ga_runs_record_says_what_it_is(capsys: pytest.CaptureFixture[str]) -> None:
    run_log = SAMPLES / "ga-run" / "run.mcap"
    assert main(["info", str(run_log)]) == 0
    text = capsys.readouterr().out
    assert "a GA run's record" in text and "teams" not in text and "None" not in text
    assert main(["info", str(run_log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["kind"] == "run"


def test_an_env_left_unclosed_does_not_block_the_next_one(tmp_path: Path) -> None:
    from soccerlog.env import SoccerBotsParallelEnv

    first = SoccerBotsParallelEnv(opponent="null", seconds=5.0, record_dir=str(tmp_path))
    first.reset(seed=3)
    first.step({a: 0 for a in first.agents})  # never closed: its log is still episode-...mcap.partial
    second = SoccerBotsParallelEnv(opponent="null", seconds=5.0, record_dir=str(tmp_path))
    _, infos = second.reset(seed=3)  # the same seed: once the same name, refused with "pass --force"
    assert Path(infos["player_1"]["log"]).name == "episode-000001-seed-3.mcap"
    second.close()
    first.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["episode-000000-seed-3.mcap", "episode-000001-seed-3.mcap"]


def test_evolve_numbers_generations_and_individuals_from_0_as_its_folders(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "ga"
    argv = ["evolve", "-o", str(run), "--population", "2", "--generations", "1", "--quiet"]
    assert main([*argv, "--train-seconds", "1", "--eval-seconds", "1", "--workers", "1"]) == 0
    line = capsys.readouterr().out.strip()
    m = re.search(r"\(generation (\d+), individual (\d+): (\S+)/g(\d\d)/i(\d\d)-\*\)", line)
    assert m is not None, line
    generation, index, folder, g, i = m.groups()
    assert generation == "0" and int(g) == 0 and int(i) == int(index) and folder == str(run)
    assert list(run.glob(f"g{g}/i{i}-*.mcap"))


@pytest.mark.parametrize("policy, played", [("random", "random actions"), ("fixed:attack", "always played attack")])
def test_a_log_of_a_team_without_a_policy_is_not_called_damaged(
    *, policy: str, played: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """M13: a log of `random` (or `fixed:`) play carries no policy, and never did: evaluate, train --continue
    and learn --start called its "policy attachment lost (the log is damaged or unfinished)"."""
    out = tmp_path / "e"
    argv = ["evaluate", "--policy", policy, "--opponents", "null", "--games", "1", "--seconds", "0.5"]
    assert main([*argv, "--quiet", "--workers", "1", "-o", str(out)]) == 0
    capsys.readouterr()
    log = next(out.glob("*-west-*.mcap"))
    for use in (
        ["evaluate", "--policy", str(log), "-o", str(tmp_path / "again"), "--quiet"],
        ["train", "--continue", str(log), "--seconds", "0.5", "-o", str(tmp_path / "t.mcap"), "--quiet"],
        ["learn", "--from", str(LOG), "--start", str(log), "--weights", str(PAPER), "-o", str(tmp_path / "p.mcap")],
    ):
        line = _error(capsys, use)
        assert "carries no policy" in line and played in line, line
        assert "lost" not in line and "damaged" not in line, line
