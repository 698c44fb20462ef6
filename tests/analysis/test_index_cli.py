"""`soccerlog index DIR`: the catalog written, bad input as one line each."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import polars as pl
import pytest

from analysis.dataset import CATALOG_NAME, CATALOG_SCHEMA
from soccerlog.cli.main import main

SAMPLES = Path(__file__).resolve().parents[2] / "sample_logs"
NAMES = ("brian-null-30s.mcap", "sibhetero-kechze-30s-paper.mcap", "basic-brian-20s-wide.mcap")


def soccerlog(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "soccerlog.cli.main", *args], capture_output=True, text=True)


@pytest.fixture
def mixed(tmp_path: Path) -> Path:
    """The sample logs (one in a subfolder), a truncated copy, a text file and a .mcap that is no log."""
    (tmp_path / "sub").mkdir()
    for name in NAMES[:2]:
        shutil.copy(SAMPLES / name, tmp_path / name)
    shutil.copy(SAMPLES / NAMES[2], tmp_path / "sub" / NAMES[2])
    data = (SAMPLES / NAMES[0]).read_bytes()
    (tmp_path / "cut.mcap").write_bytes(data[: len(data) // 2])
    (tmp_path / "README.txt").write_text("notes\n")
    (tmp_path / "fake.mcap").write_text("not a log\n")
    return tmp_path


def test_index_writes_the_catalog_and_reports_each_bad_file_on_one_line(mixed: Path) -> None:
    done = soccerlog("index", str(mixed))
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 3, lines
    assert any(line.startswith("soccerlog index: warning: cut.mcap: damaged log, included") for line in lines)
    fake = [line for line in lines if "fake.mcap" in line]
    assert len(fake) == 1 and fake[0].startswith("soccerlog index: warning: ") and "left out" in fake[0]
    assert "soccerlog index: note: 1 files that are not logs ignored" in lines
    assert "4 logs (4 read, 0 unchanged since the last index, 0 gone or changed); 1 damaged" in done.stdout
    cat = pl.read_parquet(mixed / CATALOG_NAME)
    assert cat.schema == pl.Schema(CATALOG_SCHEMA)
    assert cat["game"].to_list() == [NAMES[0], "cut.mcap", NAMES[1], f"sub/{NAMES[2]}"]
    assert cat.filter(pl.col("damaged"))["game"].to_list() == ["cut.mcap"]
    assert not (mixed / f"{CATALOG_NAME}.partial").exists()


def test_index_again_reopens_only_new_and_changed_logs(mixed: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["index", str(mixed)]) == 0
    first = pl.read_parquet(mixed / CATALOG_NAME)
    capsys.readouterr()
    assert main(["index", str(mixed)]) == 0
    assert "4 logs (0 read, 4 unchanged since the last index, 0 gone or changed)" in capsys.readouterr().out
    shutil.copy(SAMPLES / NAMES[0], mixed / "sub" / "again.mcap")
    (mixed / "cut.mcap").unlink()
    assert main(["index", str(mixed)]) == 0
    assert "4 logs (1 read, 3 unchanged since the last index, 1 gone or changed); 0 damaged" in capsys.readouterr().out
    now = pl.read_parquet(mixed / CATALOG_NAME)
    assert now.filter(pl.col("game") != "sub/again.mcap").equals(first.filter(pl.col("game") != "cut.mcap"))


@pytest.mark.parametrize(
    ("setup", "message"),
    [
        ("empty", "error: {d}: no soccerlog logs (*.mcap) in this folder or below it"),
        ("others", "error: {d}: no soccerlog logs (*.mcap) in this folder or below it (1 other files)"),
        ("fakes", "error: {d}: none of the 1 .mcap files is a readable soccerlog log"),
        ("missing", "error: {d}: no such folder"),
        ("file", "error: {d}: not a folder"),
    ],
)
def test_index_of_nothing_to_index_exits_2_with_one_line(tmp_path: Path, setup: str, message: str) -> None:
    d = tmp_path / "d"
    if setup == "file":
        d.write_text("x")
    elif setup != "missing":
        d.mkdir()
    if setup == "others":
        (d / "a.txt").write_text("x")
    if setup == "fakes":
        (d / "a.mcap").write_text("x")
    done = soccerlog("index", str(d))
    assert done.returncode == 2
    assert done.stderr.strip().splitlines()[-1] == f"soccerlog index: {message.format(d=d)}"
    assert "Traceback" not in done.stderr
    assert not (d / CATALOG_NAME).exists()


def test_a_second_index_of_the_same_folder_while_one_runs_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """One writer per output: a second `index DIR` started while the first reads the logs gets exit 2."""
    import analysis.dataset
    import soccerlog.cli.index as index_cli

    shutil.copy(SAMPLES / "brian-null-30s.mcap", tmp_path / "a.mcap")
    real = analysis.dataset.update_catalog
    second: list[int] = []

    def update_and_meanwhile_index_again(*args, **kwargs):
        second.append(main(["index", str(tmp_path)]))  # another index of DIR while this one works
        return real(*args, **kwargs)

    monkeypatch.setattr(index_cli, "update_catalog", update_and_meanwhile_index_again)
    assert main(["index", str(tmp_path)]) == 0
    assert second == [2]
    assert "another process is writing it" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.mcap", CATALOG_NAME]
