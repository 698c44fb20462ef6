"""Every figure: the file is written (PNG, SVG), non-empty, and the data it returns equals what the test
computes on its own from the input (the log's arrays, brute-force loops, tournament/reproduce code)."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np
import polars as pl
import pytest

import recorder
from analysis import figures
from recorder.schema import METRIC_NAMES, sim_time_s
from soccerlog.evolve.reproduce import per_policy
from soccerlog.play.tournament import GameRecord, cross_stats, standings
from soccerlog.sim.config import SimConfig


def written(path: Path) -> bool:
    return path.is_file() and path.stat().st_size > 1000


@pytest.fixture(scope="module")
def game(game_log: Path) -> recorder.Log:
    return recorder.open(game_log)


@pytest.fixture(scope="module")
def ticks(game: recorder.Log) -> pl.DataFrame:
    return game.steps_frame()


def goal_times(log: recorder.Log) -> list[tuple[float, str]]:
    return [(float(sim_time_s(e.tick, log.tick_ns)), e.detail["side"]) for e in log.events if e.kind == "goal"]


# ----------------------------------------------------------------------------------------------- (a)
@pytest.mark.slow
def test_timeline_raw_values_and_goals(tmp_path, game, ticks):
    out = figures.game_timeline(ticks, tmp_path / "t.png", smooth_s=0.0)
    assert written(tmp_path / "t.png")
    s, rw = game.states(), game.rewards("east")
    assert np.array_equal(out["t"].to_numpy(), sim_time_s(s.tick, game.tick_ns))
    assert np.array_equal(out["score_east"].to_numpy(), s.score[:, 1])
    assert np.array_equal(out["east.reward"].to_numpy(), rw.total)
    m = game.metrics("west").values
    for i, name in enumerate(METRIC_NAMES):
        assert np.array_equal(out[f"west.{name}"].to_numpy(), m[:, i]), name
    marked = [(t, g) for t, g in zip(out["t"].to_list(), out["goal"].to_list(), strict=True) if g]
    assert marked == goal_times(game) and len(marked) >= 2


@pytest.mark.slow
def test_timeline_smoothing_is_a_centred_moving_average(tmp_path, game, ticks):
    out = figures.game_timeline(ticks, tmp_path / "t.svg", side="east", smooth_s=1.0)
    assert written(tmp_path / "t.svg") and (tmp_path / "t.svg").read_text().lstrip().startswith("<?xml")
    v = game.metrics("east").values[:, 0]
    w = 20  # 1 s of 50-ms ticks
    expect = [v[max(0, i - w // 2) : i - w // 2 + w].mean() for i in range(v.size)]
    assert np.allclose(out["east.ballVicinityOccupancy"].to_numpy(), expect, rtol=0, atol=1e-12)
    assert "west.ballVicinityOccupancy" not in out.columns


@pytest.mark.slow
def test_timeline_takes_goal_events(tmp_path, game, ticks):
    goals = pl.DataFrame({"t": [10.0], "side": ["west"]})
    out = figures.game_timeline(ticks, tmp_path / "t.png", goals=goals, smooth_s=0.0)
    assert out.filter(pl.col("goal").is_not_null())["t"].to_list() == [10.0]


def test_figure_path_must_be_png_or_svg(tmp_path, ticks):
    with pytest.raises(ValueError, match="png or .svg"):
        figures.position_heatmaps(ticks, tmp_path / "h.pdf")


# ----------------------------------------------------------------------------------------------- (b)
@pytest.mark.slow
def test_heatmaps_count_every_position(tmp_path, game, ticks):
    out = figures.position_heatmaps(ticks, tmp_path / "h.png", bins=(10, 6))
    assert written(tmp_path / "h.png")
    cfg = SimConfig()
    s = game.states()
    xe = np.linspace(-cfg.half_length_m, cfg.half_length_m, 11)
    ye = np.linspace(-cfg.half_width_m, cfg.half_width_m, 7)
    for entity, xy in (
        ("ball", s.ball_xy),
        ("west", s.robot_xy[:, :5].reshape(-1, 2)),
        ("east", s.robot_xy[:, 5:].reshape(-1, 2)),
    ):
        x = np.clip(xy[:, 0], xe[0], xe[-1])
        y = np.clip(xy[:, 1], ye[0], ye[-1])
        expect = np.zeros((10, 6), dtype=np.int64)
        for xi, yi in zip(x, y, strict=True):  # the cell by hand: right edge in the last cell
            i = min(int(np.searchsorted(xe, xi, side="right")) - 1, 9)
            j = min(int(np.searchsorted(ye, yi, side="right")) - 1, 5)
            expect[i, j] += 1
        got = out.filter(pl.col("entity") == entity).sort("ix", "iy")
        assert np.array_equal(got["count"].to_numpy().reshape(10, 6), expect), entity
        assert got["count"].sum() == len(xy)
        assert math.isclose(got["share"].sum(), 1.0)
    assert out["x_lo"].min() == -cfg.half_length_m and out["y_hi"].max() == cfg.half_width_m


# ----------------------------------------------------------------------------------------------- (c)
@pytest.mark.slow
def test_metric_goal_correlation_against_a_brute_force_count(tmp_path, game_log, train_log):
    logs = [recorder.open(game_log), recorder.open(train_log)]
    ticks = pl.concat([lg.steps_frame().with_columns(game=pl.lit(g)) for g, lg in enumerate(logs)])
    horizon = 4.0
    out = figures.metric_goal_correlation(ticks, tmp_path / "c.png", horizon_s=horizon)
    assert written(tmp_path / "c.png")
    cols: dict[str, list[float]] = {m: [] for m in METRIC_NAMES}
    scored, conceded = [], []
    for lg in logs:
        t = sim_time_s(lg.states().tick, lg.tick_ns)
        goals = goal_times(lg)
        for side, other in (("west", "east"), ("east", "west")):
            m = lg.metrics(side).values
            for k, tk in enumerate(t):
                if tk + horizon > t[-1] + 1e-9:
                    continue
                scored.append(sum(1 for g, s in goals if s == side and tk < g <= tk + horizon))
                conceded.append(sum(1 for g, s in goals if s == other and tk < g <= tk + horizon))
                for i, name in enumerate(METRIC_NAMES):
                    cols[name].append(m[k, i])
    assert sum(scored) > 0 and sum(conceded) > 0
    assert out["n"].to_list() == [len(scored)] * 12
    for row in out.iter_rows(named=True):
        a = np.array(cols[row["metric"]])
        assert math.isclose(row["r_scored"], np.corrcoef(a, scored)[0, 1], abs_tol=1e-12)
        assert math.isclose(row["r_conceded"], np.corrcoef(a, conceded)[0, 1], abs_tol=1e-12)


# ----------------------------------------------------------------------------------------------- (d)
def test_cross_table_matches_the_tournament_table(tmp_path):
    rng = np.random.default_rng(4)
    teams = ["basic", "brian", "kechze", "null"]
    records = [
        GameRecord(w, e, s, 30.0, int(rng.integers(0, 5)), int(rng.integers(0, 5)), 600)
        for s in range(3)
        for w in teams
        for e in teams
        if w != e
    ]
    games = pl.DataFrame([r.__dict__ for r in records])
    out = figures.cross_table_heatmap(games, tmp_path / "d.png")
    assert written(tmp_path / "d.png")
    stats = cross_stats(records)
    order = [t for t, _, _ in standings(stats)]
    assert list(dict.fromkeys(out["team"].to_list())) == order
    assert out.height == len(teams) * (len(teams) - 1)
    for r in out.iter_rows(named=True):
        s = stats[r["team"]][r["opponent"]]
        assert (r["games"], r["wins"], r["draws"], r["losses"]) == (s.games, s.wins, s.draws, s.losses)
        assert math.isclose(r["goal_diff"], s.goal_diff / s.games)


# ----------------------------------------------------------------------------------------------- (e)
T975 = {2: 4.302652729749464, 4: 2.7764451051977987, 5: 2.5705818356363146}  # Student t quantiles


def ci(values: list[float]) -> tuple[float, float, float]:
    v = np.array(values)
    half = T975[v.size - 1] * v.std(ddof=1) / math.sqrt(v.size)
    return v.mean(), v.mean() - half, v.mean() + half


def test_score_rate_vs_training_means_and_intervals(tmp_path):
    rng = np.random.default_rng(1)
    frame = pl.DataFrame({"training_s": np.repeat([600.0, 60.0, 120.0], 5), "score_rate": rng.normal(0, 2, 15)})
    out = figures.score_rate_vs_training(frame, tmp_path / "e.png")
    assert written(tmp_path / "e.png")
    assert out["training_s"].to_list() == [60.0, 120.0, 600.0]
    for r in out.iter_rows(named=True):
        vals = frame.filter(pl.col("training_s") == r["training_s"])["score_rate"].to_list()
        m, lo, hi = ci(vals)
        assert r["n"] == 5
        assert math.isclose(r["mean"], m) and math.isclose(r["ci_lo"], lo) and math.isclose(r["ci_hi"], hi)


def test_score_rate_vs_training_by_group(tmp_path):
    frame = pl.DataFrame({"training_s": [60.0] * 6, "score_rate": [1.0, 2, 3, 0, 0, 3], "g": ["a"] * 3 + ["b"] * 3})
    out = figures.score_rate_vs_training(frame, tmp_path / "e.svg", group="g")
    assert written(tmp_path / "e.svg")
    assert out.select("g", "mean").rows() == [("a", 2.0), ("b", 1.0)]


@pytest.mark.slow
def test_action_frequencies_by_region(tmp_path, train_log):
    decisions = recorder.open(train_log).decisions_frame()
    out = figures.action_frequencies(decisions, tmp_path / "a.png")
    assert written(tmp_path / "a.png")
    per_region = 3 * 3 * 3 * 8  # the state's lower components: three vicinities and the closest bits
    counts = Counter((s // per_region, a) for s, a in zip(decisions["state"], decisions["action"], strict=True))
    assert out["count"].sum() == decisions.height > 0
    names = dict(zip(decisions["action"], decisions["action_name"], strict=True))
    for r in out.iter_rows(named=True):
        assert r["count"] == counts.get((r["region"], r["action"]), 0)
        total = sum(n for (reg, _), n in counts.items() if reg == r["region"])
        assert math.isclose(r["share"], r["count"] / total if total else 0.0)
        if r["action"] in names:
            assert r["action_name"] == names[r["action"]]
    assert out.filter(pl.col("region") == 0)["region_name"][0] == "defence-left"


# ----------------------------------------------------------------------------------------------- (f)
@pytest.mark.slow
def test_fitness_per_generation_equals_the_run_log(tmp_path, ga_run):
    log = recorder.open(ga_run / "run.mcap")
    ind, gen = log.individuals(), log.generations()
    frame = pl.DataFrame({"generation": ind.tick, "index": ind.index, "fitness": ind.fitness})
    out = figures.fitness_per_generation(frame, tmp_path / "f.png")
    assert written(tmp_path / "f.png")
    assert out["generation"].to_list() == gen.tick.tolist()
    assert np.allclose(out["best"].to_numpy(), gen.best)
    assert np.allclose(out["mean"].to_numpy(), gen.mean)
    assert np.allclose(out["std"].to_numpy(), gen.std)
    assert out["n"].to_list() == [3, 3]
    assert (out["std"] > 0).all()  # the fixture's individuals differ, so the s.d.'s definition matters


def test_fitness_per_generation_by_run(tmp_path):
    frame = pl.DataFrame(
        {"run": ["a"] * 4 + ["b"] * 2, "generation": [0, 0, 1, 1, 0, 0], "fitness": [1.0, 3.0, 2.0, 2.0, -1.0, 1.0]}
    )
    out = figures.fitness_per_generation(frame, tmp_path / "f.png", run="run")
    assert out.select("run", "generation", "best", "mean", "std", "worst").rows() == [
        ("a", 0, 3.0, 2.0, 1.0, 1.0),
        ("a", 1, 2.0, 2.0, 0.0, 2.0),
        ("b", 0, 1.0, 0.0, 1.0, -1.0),
    ]


def test_weights_bars_sorted_by_magnitude_with_spread(tmp_path):
    rng = np.random.default_rng(2)
    w = rng.normal(0, 2, (3, 12))
    frame = pl.DataFrame({"run": ["ga-0", "ga-1", "ga-2"]} | {m: w[:, i] for i, m in enumerate(METRIC_NAMES)})
    out = figures.weights_bars(frame, tmp_path / "w.png")
    assert written(tmp_path / "w.png")
    by_size = sorted(range(12), key=lambda i: -abs(w[:, i].mean()))
    assert out["metric"].to_list() == [METRIC_NAMES[i] for i in by_size]
    assert np.allclose(out["mean"].to_numpy(), [w[:, i].mean() for i in by_size])
    assert np.allclose(out["sd"].to_numpy(), [w[:, i].std(ddof=1) for i in by_size])
    one = figures.weights_bars(frame.head(1), tmp_path / "w1.png")
    assert one["sd"].to_list() == [0.0] * 12


def test_table1_bars_cells(tmp_path):
    rng = np.random.default_rng(3)
    rows = [
        {
            "weights": w,
            "run": None if w == "equal" else int(w[-1]),
            "policy": p,
            "opponent": o,
            "side": side,
            "goals_for": 1,
            "goals_against": 0,
            "score_rate": float(rng.normal(0.5 if w != "equal" else 0, 1)),
        }
        for w in ("equal", "ga-0", "ga-1")
        for p in range(3)
        for o in ("null", "brian")
        for side in ("west", "east")
    ]
    results = pl.DataFrame(rows)
    out = figures.table1_bars(results, tmp_path / "t1.png")
    assert written(tmp_path / "t1.png")
    pp = per_policy(results)
    assert out.select("group", "opponent").rows() == [
        ("equal", "null"),
        ("equal", "brian"),
        ("equal", "total"),
        ("learned", "null"),
        ("learned", "brian"),
        ("learned", "total"),
    ]
    for r in out.iter_rows(named=True):
        sel = pp.filter(pl.col("group") == r["group"])
        if r["opponent"] == "total":
            vals = sel.group_by("weights", "policy").agg(pl.col("score_rate").sum())["score_rate"].to_list()
        else:
            vals = sel.filter(pl.col("opponent") == r["opponent"])["score_rate"].to_list()
        m, lo, hi = ci(vals)
        assert r["n"] == (3 if r["group"] == "equal" else 6)
        assert math.isclose(r["mean"], m) and math.isclose(r["ci_lo"], lo) and math.isclose(r["ci_hi"], hi)


def test_figures_module_imports_no_soccerlog_domain_beyond_its_allowance():
    src = Path(figures.__file__).read_text()
    imported = {line.split()[1] for line in src.splitlines() if line.startswith(("from soccerlog", "import soccerlog"))}
    assert imported <= {"soccerlog.learn.state", "soccerlog.sim.config", "soccerlog.stats"}, imported


def test_metric_goal_correlation_needs_the_metric_columns(tmp_path, ticks):
    with pytest.raises(ValueError, match="lack 1 metric columns"):
        figures.metric_goal_correlation(ticks.drop("east.ballPossession"), tmp_path / "c.png")
    assert not (tmp_path / "c.png").exists()
