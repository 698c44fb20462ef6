"""`soccerlog play` and the CLI's conventions (help, exit codes, one-line errors)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from soccerlog.cli.main import main


def test_play_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", "--west", "brian", "--east", "null", "--seconds", "30", "--seed", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["west"] == "brian" and out["east"] == "null" and out["seed"] == 4 and out["ticks"] == 600
    assert set(out["score"]) == {"west", "east"}


def test_play_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", "--west", "null", "--east", "null", "--seconds", "5"]) == 0
    assert capsys.readouterr().out.startswith("null (west) 0 - 0 null (east)")


def test_unknown_team_lists_known_names(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", "--west", "nosuchteam"]) == 2
    err = capsys.readouterr().err
    assert "unknown team 'nosuchteam'" in err and "brian" in err and "null" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_bad_seconds_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["play", "--seconds", "-3"]) == 2
    with pytest.raises(SystemExit) as exc:
        main(["play", "--seconds", "abc"])
    assert exc.value.code == 2


@pytest.mark.slow
def test_help_of_entry_point_and_subcommand() -> None:
    top = subprocess.run([sys.executable, "-m", "soccerlog.cli.main", "--help"], capture_output=True, text=True)
    assert top.returncode == 0 and "play" in top.stdout
    sub = subprocess.run([sys.executable, "-m", "soccerlog.cli.main", "play", "--help"], capture_output=True, text=True)
    assert sub.returncode == 0 and "--west" in sub.stdout and "--seed" in sub.stdout
