"""The extended metric set from the command line: record, info, rescore, export and train over fourteen
weights; --metric-set; bad weights and mismatched sets as one-line errors with exit code 2."""

from __future__ import annotations

import json
from pathlib import Path

import polars as pl
import pytest

import recorder
from soccerlog.cli.main import main
from soccerlog.scoring.metric_sets import EXTENDED
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights

ROOT = Path(__file__).parent.parent.parent
SAMPLE = ROOT / "sample_logs" / "brian-null-30s.mcap"
EQUAL = ROOT / "sample_logs" / "weights" / "equal.json"


def weights_file(folder: Path, name: str = "ext.json", **changes: float) -> Path:
    path = folder / name
    path.write_text(
        json.dumps({**PAPER_WEIGHTS.to_dict(), "ballProgress": 10.0, "nearestOwnDistanceToBall": -1.0} | changes)
    )
    return path


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    return err


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("cli-sets")
    w = weights_file(folder)
    log = folder / "ext.mcap"
    args = ["record", "--west", "brian", "--east", "null", "--seconds", "15", "--weights", str(w), "-o", str(log)]
    assert main([*args, "--quiet"]) == 0
    return log, w


def test_record_info_rescore_export_of_an_extended_log(
    recorded: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log_path, w = recorded
    capsys.readouterr()
    assert main(["info", str(log_path)]) == 0
    assert "soccerlog log format 2, metric set extended (" in capsys.readouterr().out
    assert main(["info", str(log_path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["format_version"] == 2 and info["metric_set"] == "extended"
    assert main(["rescore", "--weights", str(w), str(log_path), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    log = recorder.open(log_path)
    assert [r["return"] for r in rows] == pytest.approx([log.rewards(s).total.sum() for s in ("west", "east")])
    csv = tmp_path / "steps.csv"
    assert main(["export", str(log_path), "-o", str(csv)]) == 0
    steps = pl.read_csv(csv)
    assert steps["west.ballProgress"].to_list() == log.metrics("west").values[:, 12].tolist()
    assert steps["east.nearestOwnDistanceToBall"].to_list() == log.metrics("east").values[:, 13].tolist()


def test_a_paper12_log_is_described_as_before(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", str(SAMPLE), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["format_version"] == 1 and "metric_set" not in info


def test_rescore_a_log_of_the_twelve_under_extended_weights(
    recorded: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Computed from the poses; a rescored copy (-o .mcap) of another set is refused before the work."""
    _, w = recorded
    assert main(["rescore", "--weights", str(w), "--weights", str(EQUAL), str(SAMPLE), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert len(rows) == 4 and rows[2]["return"] == pytest.approx(recorder.open(SAMPLE).rewards("west").total.sum())
    out = tmp_path / "copy.mcap"
    assert main(["rescore", "--weights", str(w), str(SAMPLE), "-o", str(out)]) == 2
    assert "holds the paper12 metrics" in one_line_error(capsys) and not out.exists()


@pytest.mark.parametrize(
    ("changes", "named"),
    [
        ({"ballProgres": 1.0}, "unknown key 'ballProgres'; did you mean 'ballProgress'?"),
        ({"nearestOwnDistanceToBall": "far"}, "'nearestOwnDistanceToBall' must be a number"),
    ],
)
def test_bad_extended_weights_are_named(
    *, tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, object], named: str
) -> None:
    w = weights_file(tmp_path, **changes)  # type: ignore[arg-type]
    assert main(["rescore", "--weights", str(w), str(SAMPLE)]) == 2
    assert named in one_line_error(capsys)
    partial = tmp_path / "partial.json"
    partial.write_text(json.dumps({**PAPER_WEIGHTS.to_dict(), "ballProgress": 1.0}))
    assert main(["rescore", "--weights", str(partial), str(SAMPLE)]) == 2
    assert "missing key 'nearestOwnDistanceToBall' (of the extended metric set)" in one_line_error(capsys)


def test_metric_set_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "eq.mcap"
    assert main(["record", "--metric-set", "extended", "--seconds", "2", "-o", str(out), "--quiet"]) == 0
    log = recorder.open(out)
    assert log.metric_set == "extended" and Weights.from_mapping(log.config["weights"]) == Weights.equal(EXTENDED)
    capsys.readouterr()
    args = [
        "record",
        "--metric-set",
        "extended",
        "--weights",
        str(EQUAL),
        "--seconds",
        "2",
        "-o",
        str(tmp_path / "x.mcap"),
    ]
    assert main(args) == 2
    assert "--metric-set extended: the weights file" in one_line_error(capsys)
    assert main(["record", "--metric-set", "extnded", "--seconds", "2", "-o", str(tmp_path / "y.mcap")]) == 2
    assert "unknown metric set 'extnded'; did you mean 'extended'?" in one_line_error(capsys)
    assert main(["evolve", "--metric-set", "nope", "-o", str(tmp_path / "run")]) == 2
    assert "unknown metric set 'nope'" in one_line_error(capsys)


def test_train_credits_the_progress_term_to_the_ball(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t.mcap"
    args = ["train", "--metric-set", "extended", "--set", "progress_credit=ball", "--seconds", "10", "-o", str(out)]
    assert main([*args, "--quiet"]) == 0
    log = recorder.open(out)
    assert log.metric_set == "extended" and log.config["learner"]["west"]["settings"]["progress_credit"] == "ball"
    capsys.readouterr()
    bad = ["train", "--set", "progress_credit=ball", "--seconds", "10", "-o", str(tmp_path / "u.mcap")]
    assert main(bad) == 2
    assert "needs weights over the extended metric set" in one_line_error(capsys)
