"""`reproduce`: GA runs, then Table 1 policies under equal and learned weights, tables and results; `view RUN_DIR`."""

from __future__ import annotations

import polars as pl
import pytest

import recorder
from soccerlog.cli.main import main
from soccerlog.errors import UserError
from soccerlog.evolve.backends import LocalBackend
from soccerlog.evolve.fitness import FitnessSettings
from soccerlog.evolve.reproduce import ReproduceSettings, reproduce
from soccerlog.evolve.run import EvolveSettings
from soccerlog.metrics import METRIC_NAMES

TINY = ReproduceSettings(
    EvolveSettings(population=2, generations=1, fitness=FitnessSettings(train_seconds=20.0, eval_seconds=10.0)),
    ga_runs=1,
    policies=2,
    eval_games=1,
    eval_seconds=20.0,
)


@pytest.fixture(scope="module")
def repro(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro") / "r"
    return out, reproduce(out, TINY, LocalBackend(2))


def test_results_have_one_row_per_evaluation_game(repro):
    out, r = repro
    frame = pl.read_parquet(out / "results.parquet")
    assert frame.height == 2 * 2 * 4 * 2  # weight sets x policies x opponents x sides
    assert set(frame["weights"].unique().to_list()) == {"equal", "ga-0"}
    assert set(frame["opponent"].unique().to_list()) == {"null", "brian", "kechze", "sibhetero"}
    row = frame.row(0, named=True)
    log = recorder.open(out / row["log"])
    end = log.events[-1]
    side = row["side"]
    own = end.detail[side]
    assert own == row["goals_for"] and log.config["game"]["seed"] == row["seed"]
    equal = frame.filter(pl.col("weights") == "equal")
    learned = frame.filter(pl.col("weights") == "ga-0")
    assert equal["train_seed"].unique().sort().to_list() == learned["train_seed"].unique().sort().to_list()


def test_tables(repro):
    out, r = repro
    t1 = (out / "table1.md").read_text()
    for opp in ("null", "brian", "kechze", "sibhetero", "**total**"):
        assert f"| {opp} |" in t1
    assert "19.444" in t1 and "Welch" in t1
    t2 = (out / "table2.md").read_text()
    assert all(name in t2 for name in METRIC_NAMES) and "## ga-0" in t2


def test_resume_reads_back_and_other_settings_are_refused(repro, tmp_path):
    out, r = repro
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*.mcap") if p.name != "run.mcap"}
    again = reproduce(out, TINY, LocalBackend(1))
    assert again.results.equals(r.results)
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps
    from dataclasses import replace

    with pytest.raises(UserError, match="other settings"):
        reproduce(out, replace(TINY, policies=3), LocalBackend(1))


def test_view_of_a_run_directory(repro, tmp_path, capsys):
    out, _ = repro
    rrd = tmp_path / "run.rrd"
    assert main(["view", str(out / "ga-0"), "--save", str(rrd)]) == 0
    import rerun.chunk as rc

    reader = rc.RrdReader(rrd)
    paths = {c.entity_path for store in reader.recordings() for c in reader.stream(store=store)}
    assert {"/fitness/best", "/fitness/mean", "/fitness/individuals/i00", "/weights/best_so_far"} <= paths
    assert any(p.startswith("/field/robots") for p in paths)  # the best individual's game
    assert "GA run ga-0, 1 generations" in capsys.readouterr().out


def test_results_frame_takes_more_equal_weight_rows_than_polars_infers_from() -> None:
    from soccerlog.evolve.reproduce import results_frame

    row = {
        "weights": "equal",
        "run": None,
        "policy": 0,
        "train_seed": 1,
        "opponent": "null",
        "side": "west",
        "seed": 2,
        "goals_for": 3,
        "goals_against": 0,
        "score_rate": 3.0,
        "log": "x.mcap",
    }
    rows = [dict(row, policy=k) for k in range(160)] + [dict(row, weights="ga-0", run=0)]
    frame = results_frame(rows)
    assert frame.height == 161
    assert frame["run"].null_count() == 160 and frame["run"][-1] == 0
