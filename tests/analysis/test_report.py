"""`soccerlog report`: each kind of PATH, what the report holds, the self-contained HTML, bad input."""

from __future__ import annotations

import base64
import json
import re
import shutil
from pathlib import Path

import numpy as np
import polars as pl
import pytest

import recorder
from analysis import figures
from analysis.report import build_report, detect, markdown_to_html
from recorder.schema import sim_time_s
from soccerlog.cli.main import main
from soccerlog.infra.errors import UserError
from soccerlog.logs.folders import records_from_logs
from soccerlog.play.tournament import rebuild


def run_report(path: Path, out: Path, *extra: str) -> int:
    return main(["report", str(path), "-o", str(out), *extra])


def check_files(out: Path) -> tuple[str, str]:
    """report.md and report.html exist; every figure the Markdown names is in OUT/figures and embedded,
    byte for byte, in the HTML, which refers to no other file."""
    md = (out / "report.md").read_text()
    page = (out / "report.html").read_text()
    names = re.findall(r"!\[[^\]]*\]\(figures/([^)]+)\)", md)
    assert names and sorted(names) == sorted(p.name for p in (out / "figures").iterdir())
    embedded = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    assert len(embedded) == len(names)
    assert sorted(base64.b64decode(e) for e in embedded) == sorted((out / "figures" / n).read_bytes() for n in names)
    assert 'src="figures' not in page and "<table>" in page
    return md, page


def tables(report) -> list[pl.DataFrame]:
    return [v[0] for k, v in report.blocks if k == "table"]


def figures_of(report) -> list[str]:
    return [v[0] for k, v in report.blocks if k == "figure"]


@pytest.mark.slow
def test_report_of_a_game_log(tmp_path, game_log, capsys):
    assert run_report(game_log, tmp_path / "out") == 0
    assert "log report with 3 figures" in capsys.readouterr().out
    md, page = check_files(tmp_path / "out")
    log = recorder.open(game_log)
    goals = [(float(sim_time_s(e.tick, log.tick_ns)), e.detail["side"]) for e in log.events if e.kind == "goal"]
    assert goals
    for t, side in goals:
        assert re.search(rf"\| {t:g} \| {side} \|", md), (t, side)
    s = log.states()
    assert f"{s.score[-1, 0]} - {s.score[-1, 1]}" in md
    assert "brian" in page and "Goals" in page


@pytest.mark.slow
def test_report_of_a_log_holds_its_metric_means(game_log):
    kind, rep = build_report(game_log)
    assert kind == "log"
    assert figures_of(rep) == ["timeline.png", "heatmaps.png", "metric_goal_correlation.png"]
    means = next(t for t in tables(rep) if "west mean" in t.columns)
    log = recorder.open(game_log)
    assert np.allclose(means["west mean"].to_numpy()[:12], log.metrics("west").values.mean(axis=0))
    assert np.isclose(means["east mean"][12], log.rewards("east").total.mean())


@pytest.mark.slow
def test_report_of_a_training_log_counts_its_decisions(tmp_path, train_log):
    kind, rep = build_report(train_log)
    assert "actions_by_region.png" in figures_of(rep)
    counts = next(t for t in tables(rep) if "decisions" in t.columns)
    d = recorder.open(train_log).decisions()
    assert counts["decisions"].to_list() == np.bincount(d.action).tolist()
    assert run_report(train_log, tmp_path / "out") == 0
    check_files(tmp_path / "out")


@pytest.mark.slow
def test_report_of_a_ga_run(tmp_path, ga_run):
    assert detect(ga_run) == "ga_run"
    kind, rep = build_report(ga_run)
    gen = recorder.open(ga_run / "run.mcap").generations()
    per_gen = next(t for t in tables(rep) if "best_so_far" in t.columns)
    assert np.allclose(per_gen["best"].to_numpy(), gen.best) and np.allclose(per_gen["mean"].to_numpy(), gen.mean)
    assert np.allclose(per_gen["best_so_far"].to_numpy(), gen.best_so_far)
    settings = next(t for t in tables(rep) if "setting" in t.columns)
    assert settings.columns == ["setting", "value"] and "population" in settings["setting"].to_list()
    best = next(t for t in tables(rep) if "weight" in t.columns)
    expect = json.loads((ga_run / "best.json").read_text())
    assert dict(zip(best["metric"], best["weight"], strict=True)) == expect
    assert figures_of(rep) == ["fitness.png", "best_weights.png"]
    assert run_report(ga_run, tmp_path / "out") == 0
    md, _ = check_files(tmp_path / "out")
    assert "population" in md


@pytest.mark.slow
def test_report_of_a_folder_of_training_and_evaluation_logs(tmp_path, ga_run):
    folder = ga_run / "g00"
    assert detect(folder) == "logs"
    kind, rep = build_report(folder)
    games = tables(rep)[0]
    assert games.height == len(list(folder.glob("*.mcap"))) == 9  # 3 x (training + 2 evaluation games)
    assert sorted(games["kind"].unique().to_list()) == ["ga-evaluation", "ga-training"]
    assert (games.filter(pl.col("kind") == "evaluation")["training_s"] == 20.0).all()
    assert "score_rate_vs_training.png" in figures_of(rep) and "actions_by_region.png" in figures_of(rep)


@pytest.mark.slow
def test_report_of_a_reproduction(tmp_path, reproduction):
    assert detect(reproduction) == "reproduction"
    kind, rep = build_report(reproduction)
    assert figures_of(rep) == ["table1.png", "table2.png", "fitness.png"]
    cells = next(t for t in tables(rep) if "ci_lo" in t.columns)
    assert cells.select("group", "opponent", "n").rows() == [
        ("equal", "null", 2),
        ("equal", "brian", 2),
        ("equal", "total", 2),
        ("learned", "null", 4),
        ("learned", "brian", 4),
        ("learned", "total", 4),
    ]
    results = pl.read_parquet(reproduction / "results.parquet")
    equal_null = results.filter((pl.col("weights") == "equal") & (pl.col("opponent") == "null"))
    per_policy = equal_null.group_by("policy").agg(pl.col("score_rate").mean())["score_rate"]
    assert np.isclose(cells["mean"][0], per_policy.mean())
    assert run_report(reproduction, tmp_path / "out") == 0
    md, page = check_files(tmp_path / "out")
    assert "## Table 1: score rates of policies" in md  # the written table, one heading level down
    assert "<td><strong>total</strong></td>" in page and "## Spread over the 2 runs" in md


@pytest.mark.slow
def test_report_of_a_tournament_from_its_logs(tmp_path, game_log):
    t = tmp_path / "tour"
    (t / "logs").mkdir(parents=True)
    (t / "logs" / "notes.txt").write_text("not a log")
    assert detect(t) == "tournament"  # its folder of logs marks it
    with pytest.raises(UserError, match="the tournament has no finished game yet"):
        build_report(t)
    shutil.copy(game_log, t / "logs" / "brian__basic__1.mcap")
    rebuild(t)  # table.md from the logs
    _, rep = build_report(t)
    assert figures_of(rep) == ["cross_table.png", "heatmaps.png", "metric_goal_correlation.png"]
    cells = next(x for x in tables(rep) if "goal_diff_mean" in x.columns)
    record = records_from_logs(t)[0]
    assert cells.filter(pl.col("team") == "brian").select("games", "goal_diff").row(0) == (
        1,
        record.goals_west - record.goals_east,
    )
    assert run_report(t, tmp_path / "out") == 0
    md, _ = check_files(tmp_path / "out")
    assert "Tournament cross table" in md and "The cross table recomputed from the 1 game logs." in md


@pytest.mark.slow
def test_a_damaged_log_is_reported_with_what_reads_back(tmp_path, game_log):
    cut = tmp_path / "cut.mcap"
    data = game_log.read_bytes()
    cut.write_bytes(data[: len(data) * 2 // 3])
    assert run_report(cut, tmp_path / "out") == 0
    md, _ = check_files(tmp_path / "out")
    assert "## Notes" in md and "recovered (damaged or unfinished) | yes" in md


@pytest.mark.slow
def test_a_folder_mixing_logs_and_other_files(tmp_path, game_log):
    d = tmp_path / "mixed"
    d.mkdir()
    shutil.copy(game_log, d / "a.mcap")
    (d / "b.mcap").write_bytes(b"garbage, not a log")
    (d / "readme.txt").write_text("hello")
    _, rep = build_report(d)
    assert tables(rep)[0]["game"].to_list() == ["a.mcap"]
    assert any("b.mcap" in n and "left out" in n for n in rep.notes)


@pytest.mark.parametrize("case", ["empty", "no logs", "not a log", "missing", "only bad logs"])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, case):
    path = tmp_path / "in"
    if case == "empty":
        path.mkdir()
    elif case == "no logs":
        path.mkdir()
        (path / "x.txt").write_text("x")
    elif case == "not a log":
        path.write_text("hello")
    elif case == "only bad logs":
        path.mkdir()
        (path / "x.mcap").write_bytes(b"\x89MCAP0\r\n garbage")
    out = tmp_path / "out"
    assert run_report(path, out) == 2
    err = capsys.readouterr().err
    assert err.startswith("soccerlog report: error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


@pytest.mark.slow
def test_output_folder_is_checked_first(tmp_path, game_log, capsys):
    out = tmp_path / "out"
    assert run_report(game_log, out) == 0
    assert run_report(tmp_path / "missing.mcap", out) == 2  # refused for OUT before the input is looked at
    assert "already holds a report" in capsys.readouterr().err
    assert run_report(game_log, out, "--force") == 0
    other = tmp_path / "other"
    other.mkdir()
    (other / "keep.txt").write_text("x")
    assert run_report(game_log, other) == 2
    assert "holds other files" in capsys.readouterr().err
    assert run_report(game_log, tmp_path / "no" / "such") == 0  # a folder output is made with its parents
    assert (tmp_path / "no" / "such" / "report.md").is_file()
    (tmp_path / "a-file").write_text("x")
    assert run_report(game_log, tmp_path / "a-file" / "such") == 2  # but not under a file
    assert "is not a folder" in capsys.readouterr().err


def test_markdown_to_html_tables_and_paragraphs():
    page = markdown_to_html("# T\n\nline one\nline two\n\n| a | b |\n|---|---|\n| 1 | **2** |\n")
    assert page == (
        "<h1>T</h1>\n<p>line one line two</p>\n<table><thead><tr><th>a</th><th>b</th></tr></thead>"
        "<tbody><tr><td>1</td><td><strong>2</strong></td></tr></tbody></table>"
    )


def test_unwritable_or_busy_output_is_refused_before_the_work(*, tmp_path, game_log, capsys, make_unwritable):
    from soccerlog.infra.outputs import locked_dir

    busy = tmp_path / "busy"
    with locked_dir(busy):
        assert run_report(game_log, busy) == 2
    assert "another process is writing" in capsys.readouterr().err
    assert not (busy / "report.md").exists()
    (tmp_path / "ro").mkdir()
    ro = make_unwritable(tmp_path / "ro")
    assert run_report(game_log, ro / "out") == 2
    assert "cannot write" in capsys.readouterr().err


def test_a_figure_that_cannot_be_drawn_becomes_a_note():
    from analysis.report import Report

    rep = Report("r")

    def draw(path: Path) -> pl.DataFrame:
        raise ValueError("no ticks")

    assert rep.figure("x", draw, "caption") is None
    assert rep.notes == ["figure x left out: no ticks"] and not rep.figures
    assert "- figure x left out: no ticks" in rep.to_markdown()
    assert rep.figure("y", lambda p: figures.action_frequencies(pl.DataFrame({"x": [1]}), p), "c") is None
    assert rep.notes[1].startswith("figure y left out:") and "state" in rep.notes[1]


def test_a_second_report_to_the_same_folder_while_one_runs_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """One writer per output: a second `report ... -o OUT` started while the first builds gets exit 2."""
    import analysis.report
    from soccerlog.cli.main import main

    log = Path(__file__).resolve().parents[2] / "sample_logs" / "brian-null-30s.mcap"
    out = tmp_path / "rep"
    real = analysis.report.build_report
    second: list[int] = []

    def build_and_meanwhile_report_again(path):
        second.append(main(["report", str(log), "-o", str(out), "--force"]))
        return real(path)

    monkeypatch.setattr(analysis.report, "build_report", build_and_meanwhile_report_again)
    assert main(["report", str(log), "-o", str(out)]) == 0
    assert second == [2]
    assert "another process is writing in it" in capsys.readouterr().err


_SAMPLES = Path(__file__).parent.parent.parent / "sample_logs"


def test_a_folder_whose_logs_are_in_subfolders_is_a_folder_of_logs(tmp_path: Path) -> None:
    """M14: report did not look into the subfolders that `index` reads ("holds no .mcap file")."""
    runs = tmp_path / "runs"
    shutil.copytree(_SAMPLES / "learning", runs / "policy-eval")
    (runs / "notes.txt").write_text("")
    assert detect(runs) == "logs"
    kind, report = build_report(runs)
    assert kind == "logs" and "5 game logs." in report.to_markdown()


def test_an_unfinished_ga_run_or_reproduction_is_said_to_be_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """M14: a GA run killed in generation 0 (settings.json, logs in g00/, no run.mcap yet) was a folder that
    "holds no .mcap file"."""
    run = tmp_path / "ga"
    shutil.copytree(_SAMPLES / "ga-run", run)
    for name in ("run.mcap", "best.json"):
        (run / name).unlink()
    assert run_report(run, tmp_path / "out") == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is a GA run with no finished generation yet" in err, err
    assert f"soccerlog report {run / 'g00'}" in err
    repro = tmp_path / "repro"
    shutil.copytree(_SAMPLES / "reproduction", repro)
    (repro / "table1.md").unlink()
    with pytest.raises(UserError, match="is a reproduction not finished yet"):
        detect(repro)


def test_the_report_command_names_the_kind_in_words(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """F6: "ga_run report"."""
    assert run_report(_SAMPLES / "ga-run", tmp_path / "out") == 0
    out = capsys.readouterr().out
    assert "GA run report with" in out and "ga_run" not in out


def test_a_report_into_a_command_s_folder_is_refused_even_with_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """R10's sibling: `report -o RUN_DIR --force` wrote report.md and figures/ into a GA run's folder."""
    run = tmp_path / "ga"
    shutil.copytree(_SAMPLES / "ga-run", run)
    before = sorted(p.relative_to(run) for p in run.rglob("*"))
    assert run_report(_SAMPLES / "brian-null-30s.mcap", run, "--force") == 2
    err = capsys.readouterr().err
    assert "is the folder of a GA run" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.relative_to(run) for p in run.rglob("*")) == before
