"""`soccerlog rescore` end to end: tables, JSON, outputs, and one-line errors with exit code 2."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import polars as pl
import pytest
from mcap.writer import Writer

import recorder
from soccerlog.cli.main import main
from soccerlog.reward import PAPER_WEIGHTS, SIDES, Weights

ROOT = Path(__file__).parent.parent.parent
SAMPLE = ROOT / "sample_logs" / "brian-null-30s.mcap"
EQUAL = ROOT / "sample_logs" / "weights" / "equal.json"
PAPER = ROOT / "sample_logs" / "weights" / "paper.json"


def test_text_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rescore", "--weights", str(EQUAL), str(SAMPLE)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:3] == ["log", "weights", "team"]
    assert len(lines) == 3 and "west" in lines[1] and "east" in lines[2]


def test_json_matches_logged_rewards(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["rescore", "--weights", str(EQUAL), "--weights", str(PAPER), str(SAMPLE), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [(Path(r["weights"]).name, r["team"]) for r in rows] == [
        ("equal.json", "west"),
        ("equal.json", "east"),
        ("paper.json", "west"),
        ("paper.json", "east"),
    ]
    log = recorder.open(SAMPLE)
    for r in rows[:2]:
        assert r["return"] == pytest.approx(log.rewards(r["team"]).total.sum(), rel=1e-12)
        assert r["score_rate"] == -next(x["score_rate"] for x in rows[:2] if x["team"] != r["team"])


def test_parquet_and_csv_outputs(tmp_path: Path) -> None:
    out = tmp_path / "rewards.parquet"
    assert main(["rescore", "--weights", str(EQUAL), str(SAMPLE), "-o", str(out)]) == 0
    frame = pl.read_parquet(out)
    assert frame.columns == [
        "tick",
        "west.immediate",
        "west.delayed",
        "west.reward",
        "east.immediate",
        "east.delayed",
        "east.reward",
    ]
    log = recorder.open(SAMPLE)
    for side in SIDES:
        assert np.array_equal(frame[f"{side}.reward"].to_numpy(), log.rewards(side).total)
    csv = tmp_path / "rewards.csv"
    assert main(["rescore", "--weights", str(ROOT / "sample_logs" / "weights"), str(SAMPLE), "-o", str(csv)]) == 0
    both = pl.read_csv(csv)
    assert "weights" in both.columns and both.height == 2 * log.n_ticks
    assert sorted(Path(w).name for w in both["weights"].unique()) == ["equal.json", "paper.json"]


def test_mcap_output_has_rescored_rewards(tmp_path: Path) -> None:
    out = tmp_path / "rescored.mcap"
    assert main(["rescore", "--weights", str(PAPER), str(SAMPLE), "-o", str(out)]) == 0
    old, new = recorder.open(SAMPLE), recorder.open(out)
    assert Weights.from_mapping(new.config["weights"]) == PAPER_WEIGHTS
    assert old.states().equals(new.states()) and old.actions().equals(new.actions())
    assert [e.kind for e in old.events] == [e.kind for e in new.events]
    for side in SIDES:
        assert old.metrics(side).equals(new.metrics(side))
        assert not np.array_equal(old.rewards(side).immediate, new.rewards(side).immediate)
    # Rescoring the copy under its own weights reproduces it.
    assert main(["rescore", "--weights", str(PAPER), str(out), "-o", str(tmp_path / "again.parquet")]) == 0
    again = pl.read_parquet(tmp_path / "again.parquet")
    assert np.array_equal(again["west.reward"].to_numpy(), new.rewards("west").total)


def _weights_file(tmp_path: Path, text: str) -> str:
    p = tmp_path / "w.json"
    p.write_text(text)
    return str(p)


GOOD = Weights.equal().to_dict()


@pytest.mark.parametrize(
    ("text", "named"),
    [
        (json.dumps({k: v for k, v in GOOD.items() if k != "ballPossession"}), "ballPossession"),
        (json.dumps(GOOD | {"shotsOnGoal": 1.0}), "shotsOnGoal"),
        (json.dumps(GOOD | {"ballSeparationOwn": "high"}), "ballSeparationOwn"),
        (json.dumps(GOOD | {"ownAreaOfConvexHull": math.nan}), "ownAreaOfConvexHull"),
        ("{not json", "w.json"),
    ],
    ids=["missing", "extra", "string", "nan", "not-json"],
)
def test_bad_weights_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, named: str) -> None:
    assert main(["rescore", "--weights", _weights_file(tmp_path, text), str(SAMPLE)]) == 2
    err = capsys.readouterr().err
    assert named in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_bad_logs_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = tmp_path / "notes.mcap"
    text.write_text("hello")
    plain = tmp_path / "plain.mcap"
    with plain.open("wb") as f:
        w = Writer(f)
        w.start(profile="", library="test")
        sid = w.register_schema("x", "jsonschema", b"{}")
        cid = w.register_channel("/x", "json", sid)
        w.add_message(cid, log_time=0, data=b"{}", publish_time=0)
        w.finish()
    for path in (tmp_path / "missing.mcap", text, plain):
        assert main(["rescore", "--weights", str(EQUAL), str(path)]) == 2
        err = capsys.readouterr().err
        assert path.name in err and len(err.strip().splitlines()) == 1, err
