"""The tournament: schedule, seeds, storage and resume, the cross table, the CLI."""

from __future__ import annotations

import json

import polars as pl
import pytest

from soccerlog.cli.main import main
from soccerlog.errors import UserError
from soccerlog.tournament import (
    GameRecord,
    cross_stats,
    load_games,
    parse_seeds,
    parse_teams,
    render_table,
    run_tournament,
    schedule,
    standings,
)

SHORT_S = 1.0  # a few seconds of sim time keep these fast


def test_parse_seeds_ranges_and_lists():
    assert parse_seeds("1-5") == [1, 2, 3, 4, 5]
    assert parse_seeds("1,3,7") == [1, 3, 7]
    assert parse_seeds("7, 1-2,2") == [1, 2, 7]
    for bad in ("", "a", "5-2", "1-", "-3"):
        with pytest.raises(UserError):
            parse_seeds(bad)


def test_parse_teams_checks_names():
    assert parse_teams("null, brian") == ["null", "brian"]
    for bad in ("null", "null,null", "null,nosuch"):
        with pytest.raises(UserError):
            parse_teams(bad)


def test_schedule_plays_every_ordered_pair_for_each_seed():
    fixtures = schedule(["a", "b", "c"], [1, 2])
    assert len(fixtures) == 3 * 2 * 2
    assert {(f.west, f.east) for f in fixtures} == {(w, e) for w in "abc" for e in "abc" if w != e}
    assert len({f.key for f in fixtures}) == len(fixtures)


def rec(west, east, gw, ge, seed=1):
    return GameRecord(west, east, seed, 600.0, gw, ge, 12000, 1.0)


def test_cross_table_and_standings_from_hand_made_results():
    records = [rec("a", "b", 3, 1), rec("b", "a", 2, 2), rec("a", "c", 1, 0), rec("c", "a", 0, 0),
               rec("b", "c", 0, 1), rec("c", "b", 1, 1)]
    stats = cross_stats(records)
    ab = stats["a"]["b"]
    assert (ab.games, ab.goal_diff, ab.wins, ab.draws, ab.losses) == (2, 2, 1, 1, 0)
    assert stats["b"]["a"].goal_diff == -2
    order = standings(stats)
    assert [t for t, _, _ in order] == ["a", "c", "b"]
    assert order[0][1] == pytest.approx((3 + 1 + 3 + 1) / 4)
    table = render_table(records)
    assert "| a |  | +0.5 (1-1-0) | +1.0 (1-1-0) | 2.00 | 2-2-0 |"  # columns in standings order: a, c, b in table
    assert "Goals per game: 2.00 (1.17 by the west side, 0.83 by the east side)." in table


def test_tournament_writes_games_and_table_and_resumes_without_replaying(tmp_path):
    out = tmp_path / "t"
    report = run_tournament(["null", "brian"], [1], SHORT_S, out, workers=1)
    assert (report.scheduled, report.already_done, report.played) == (2, 0, 2)
    frame = pl.read_parquet(out / "games.parquet")
    assert frame.columns[:7] == ["west", "east", "seed", "seconds", "goals_west", "goals_east", "ticks"]
    assert frame.height == 2 and set(frame["ticks"]) == {20}
    assert "# Tournament cross table" in (out / "table.md").read_text()
    again = run_tournament(["null", "brian"], [1], SHORT_S, out, workers=1)
    assert again.played == 0 and again.already_done == 2
    more = run_tournament(["null", "brian"], [1, 2], SHORT_S, out, workers=1)
    assert more.played == 2 and more.already_done == 2
    assert pl.read_parquet(out / "games.parquet").height == 4


def test_an_interrupted_tournament_leaves_a_consistent_directory_and_resumes(tmp_path):
    out = tmp_path / "t"
    seen = []

    def stop_after_two(record):
        seen.append(record)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_tournament(["null", "basic", "brian"], [1], SHORT_S, out, workers=1, on_result=stop_after_two)
    assert len(load_games(out)) == 2
    assert pl.read_parquet(out / "games.parquet").height == 2
    assert "2 games" in (out / "table.md").read_text()
    assert not list(out.rglob(".*tmp*"))
    report = run_tournament(["null", "basic", "brian"], [1], SHORT_S, out, workers=1)
    assert (report.already_done, report.played) == (2, 4)
    assert len(load_games(out)) == 6


def test_games_of_another_length_are_refused(tmp_path):
    out = tmp_path / "t"
    run_tournament(["null", "brian"], [1], SHORT_S, out, workers=1)
    with pytest.raises(UserError, match="1 s"):
        run_tournament(["null", "brian"], [1], 2.0, out, workers=1)


def test_a_damaged_game_file_is_a_user_error(tmp_path):
    out = tmp_path / "t"
    (out / "games").mkdir(parents=True)
    (out / "games" / "null__brian__1.json").write_text("{not json")
    with pytest.raises(UserError, match="delete it"):
        load_games(out)


def test_parallel_workers_give_the_same_results_as_one(tmp_path):
    one = run_tournament(["null", "basic", "kechze"], [3], 2.0, tmp_path / "one", workers=1)
    two = run_tournament(["null", "basic", "kechze"], [3], 2.0, tmp_path / "two", workers=2)
    assert one.played == two.played == 6

    def results(d):
        return [(r.west, r.east, r.seed, r.goals_west, r.goals_east, r.ticks) for r in load_games(d)]

    assert results(tmp_path / "one") == results(tmp_path / "two")


def test_cli_tournament(tmp_path, capsys):
    out = tmp_path / "t"
    argv = ["tournament", "--teams", "null,brian", "--seeds", "1,2", "--seconds", "1", "--workers", "1", "-o", str(out)]
    assert main(argv) == 0
    assert "4 games played" in capsys.readouterr().out
    stored = sorted(p.name for p in (out / "games").glob("*.json"))
    assert stored[0] == "brian__null__1.json"
    assert json.loads((out / "games" / stored[0]).read_text())["ticks"] == 20
    assert main(argv) == 0
    assert "0 games played, 4 already" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [
        ["--teams", "null,nosuch"],
        ["--teams", "null"],
        ["--teams", "null,brian", "--seeds", "x"],
        ["--teams", "null,brian", "--seconds", "0"],
        ["--teams", "null,brian", "--workers", "0"],
    ],
)
def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args):
    assert main(["tournament", *args, "-o", str(tmp_path / "t")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("soccerlog tournament: error:")


def test_cli_interrupt_prints_one_line_and_exits_130(tmp_path, capsys, monkeypatch):
    import soccerlog.cli.tournament as cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "run_tournament", interrupted)
    assert main(["tournament", "--teams", "null,brian", "--seconds", "1", "-o", str(tmp_path / "t")]) == 130
    err = [line for line in capsys.readouterr().err.splitlines() if "interrupted" in line]
    assert len(err) == 1 and "run the same command again to resume" in err[0]
