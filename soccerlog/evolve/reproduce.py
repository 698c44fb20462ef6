"""The paper's experiment end to end, over seeds: GA runs, then policies trained under equal and under each
run's best weights, each evaluated against the paper's four opponents on both sides; Table 1 and 2.

Layout of DIR (its names: ``soccerlog.logs.folders``)::

    settings.json              what defines the reproduction (checked on resume, like a run directory)
    ga-0/, ga-1/, ...          one GA run directory per GA run (run seed = r)
    policies/equal/p03-*.mcap  policy 3 trained under equal weights, and its evaluation games
    policies/ga-1/p03-*.mcap   policy 3 trained under GA run 1's best weights
    results.parquet            one row per evaluation game
    table1.md, table2.md       the paper's tables with confidence intervals

The steps, in the order ``_reproduce`` takes them (each reads back what is already complete):

1. GA runs 0..R-1 (``evolve``), run r in ``ga-r/`` from run seed r.
2. The weight sets: equal weights, then each GA run's best (its ``best.json``).
3. Table 1's policies (``table_policies``): for each weight set, ``policies`` individuals trained under
   it and evaluated against each opponent on both sides (``play_in_order``).
4. results.parquet (``game_rows``: one row per evaluation game), then Table 1 (``table1``) and Table 2
   (``table2``).

Every policy k of every weight set trains from the same training seed (so equal and learned meet the
same training games) and plays the same evaluation games. Statistics (Table 1): a policy's score rate
against an opponent is the mean over its evaluation games (both sides x eval games); a cell is the mean
over policies with a 95% Student-t interval over policies; learned pools the policies of all GA runs;
"learned beats equal" is Welch's t test on the per-policy means, per opponent and for the total (the
sum over opponents of a policy's means).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import polars as pl

from soccerlog.evolve.backends import Backend
from soccerlog.evolve.fitness import FitnessSettings, Individual, IndividualResult, refuse_foreign_files
from soccerlog.evolve.run import EvolveSettings, RunResult, check_settings_dir, evolve
from soccerlog.infra.errors import UserError
from soccerlog.infra.limits import MAX_GAMES, check_count, check_unique
from soccerlog.infra.outputs import atomic_file, atomic_write_text, locked_dir, write_frame
from soccerlog.learn.evaluate import DEFAULT_OPPONENTS
from soccerlog.logs.folders import (
    BEST_JSON,
    POLICIES_DIR,
    RESULTS_PARQUET,
    TABLE1_MD,
    TABLE2_MD,
    ga_run_dir,
    generation_dir,
)
from soccerlog.scoring.metric_sets import metric_set as metric_set_named
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights, load_weights
from soccerlog.stats import mean_ci, welch

#: The paper's Table 1 (one draw per cell).
PAPER_TABLE1: dict[str, tuple[float, float]] = {
    "null": (19.444, 28.245),
    "brian": (6.376, 17.796),
    "kechze": (8.75, 12.666),
    "sibhetero": (-52.5, -4.900),
}
PAPER_TOTAL = (-17.93, 53.807)
POLICY_SEED0 = 50_000


@dataclass(frozen=True, kw_only=True)
class ReproduceSettings:
    """The experiment: `ga_runs` GA runs of `evolve` (seed r each), then `policies` policies per weight set,
    each with `eval_games` games per opponent and side of `eval_seconds`."""

    evolve: EvolveSettings
    ga_runs: int = 3
    policies: int = 10
    eval_games: int = 2
    eval_seconds: float = 200.0
    opponents: tuple[str, ...] = DEFAULT_OPPONENTS
    preset: str = "paper"

    def __post_init__(self) -> None:
        if self.ga_runs < 1 or self.policies < 2 or self.eval_games < 1:
            raise UserError("--ga-runs must be >= 1, --policies >= 2 (a confidence interval), --eval-games >= 1")
        check_unique("--opponents", self.opponents)
        check_count("--ga-runs", self.ga_runs, cap=MAX_GAMES // 2, what="GA runs")
        # Table 1's policies, of every weight set (equal and each run's), are scheduled at once
        per_policy = (self.ga_runs + 1) * self.policy_fitness().games_per_individual
        check_count("--policies", self.policies, low=2, per=per_policy)

    def policy_fitness(self) -> FitnessSettings:
        """How each Table 1 policy is trained (as the GA's individuals) and evaluated (the four opponents)."""
        f = self.evolve.fitness
        return replace(
            f,
            eval_games=self.eval_games,
            eval_seconds=self.eval_seconds,
            eval_opponents=self.opponents,
            eval_sides=("west", "east"),
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "evolve": self.evolve.to_dict(),
            "ga_runs": self.ga_runs,
            "policies": self.policies,
            "eval_games": self.eval_games,
            "eval_seconds": self.eval_seconds,
            "opponents": list(self.opponents),
            "preset": self.preset,
        }


def quick(preset_fitness: FitnessSettings, preset: str) -> ReproduceSettings:
    """A small budget for trying it out and for tests: a few minutes on a 2-core machine."""
    f = replace(preset_fitness, train_seconds=60.0, eval_seconds=min(preset_fitness.eval_seconds, 30.0), eval_games=1)
    return ReproduceSettings(
        evolve=EvolveSettings(population=6, generations=2, fitness=f),
        ga_runs=2,
        policies=3,
        eval_games=1,
        eval_seconds=60.0,
        preset=preset,
    )


#: The columns of results.parquet, one row per evaluation game.
RESULTS_SCHEMA: dict[str, Any] = {
    "weights": pl.String,
    "run": pl.Int64,
    "policy": pl.Int64,
    "train_seed": pl.Int64,
    "opponent": pl.String,
    "side": pl.String,
    "seed": pl.Int64,
    "goals_for": pl.Int64,
    "goals_against": pl.Int64,
    "score_rate": pl.Float64,
    "log": pl.String,
}


def results_frame(rows: list[dict[str, Any]]) -> pl.DataFrame:
    """results.parquet's frame of per-game rows (the schema given, not inferred: ``run`` is null for the
    equal-weights rows, which come first and may be more than polars infers a type from)."""
    return pl.DataFrame(rows, schema=RESULTS_SCHEMA)


@dataclass(kw_only=True)
class Reproduction:
    settings: ReproduceSettings
    runs: list[RunResult]
    results: pl.DataFrame  # one row per evaluation game
    table1: str
    table2: str


@dataclass(frozen=True)
class GARun:
    """GA run `index` of the reproduction: its folder and its settings (the run seed is the index)."""

    index: int
    folder: Path
    settings: EvolveSettings


@dataclass(frozen=True)
class WeightSet:
    """Weights that Table 1's policies train under: equal (``run`` None) or GA run `run`'s best. `label`
    names the policies' folder under ``policies/`` and their rows' ``weights`` in results.parquet."""

    label: str
    run: int | None
    weights: Weights


@dataclass(frozen=True)
class TablePolicy:
    """Policy `individual.index` of a weight set: the individual that trains and evaluates it."""

    weight_set: WeightSet
    individual: Individual


@dataclass(frozen=True)
class AnnounceGeneration:
    """A GA run's ``on_generation_start``: each of its generations as a stage of `on_stage`."""

    on_stage: Callable[[str, int], None]
    run: GARun

    def __call__(self, generation: int, to_play: int) -> None:
        run, g = self.run, generation
        self.on_stage(
            f"GA run {run.index} ({run.folder.name}/), generation {g} ({generation_dir(g)}/)", run.settings.population
        )


def reproduce(
    out_dir: str | os.PathLike[str],
    settings: ReproduceSettings,
    backend: Backend,
    *,
    on_stage: Callable[[str, int], None] | None = None,
    on_result: Callable[[IndividualResult], None] | None = None,
) -> Reproduction:
    """Run (or resume) the experiment in `out_dir`. `on_stage(name, n)` announces each stage of n items."""
    out = Path(out_dir)
    check_settings_dir(out, settings.to_dict(), "reproduction folder")
    with locked_dir(out):
        return _reproduce(out, settings, backend, on_stage=on_stage, on_result=on_result)


def _reproduce(
    out: Path,
    settings: ReproduceSettings,
    backend: Backend,
    *,
    on_stage: Callable[[str, int], None] | None,
    on_result: Callable[[IndividualResult], None] | None,
) -> Reproduction:
    """The experiment in its steps (each resumes from the logs already there)."""
    # 1. The GA runs: run r evolves in ga-r/ from run seed r.
    ga_runs = [
        GARun(index=r, folder=out / ga_run_dir(r), settings=replace(settings.evolve, seed=r))
        for r in range(settings.ga_runs)
    ]
    runs = []
    for run in ga_runs:
        start = AnnounceGeneration(on_stage, run) if on_stage is not None else None
        runs.append(evolve(run.folder, run.settings, backend, on_generation_start=start, on_result=on_result))
    # 2. The weight sets: equal weights, then each GA run's best.
    equal = Weights.equal(metric_set_named(settings.evolve.fitness.metric_set))  # over the GA's metric set
    weight_sets = [WeightSet(label="equal", run=None, weights=equal)]
    for run in ga_runs:
        weights = load_weights(run.folder / BEST_JSON)
        weight_sets.append(WeightSet(label=run.folder.name, run=run.index, weights=weights))
    # 3. Table 1's policies, each trained and then evaluated against the opponents on both sides.
    policies = table_policies(out, settings, weight_sets)
    if on_stage:
        on_stage("Table 1 policies", len(policies))
    played = play_in_order(backend, [p.individual for p in policies], on_result)
    # 4. One row per evaluation game, and the tables.
    results = results_frame([row for p, r in zip(policies, played, strict=True) for row in game_rows(p, r, out)])
    with atomic_file(out / RESULTS_PARQUET) as tmp:
        write_frame(results, tmp, "parquet")
    t1 = table1(results, settings)
    t2 = table2({ws.label: ws.weights for ws in weight_sets if ws.run is not None})
    for name, text in ((TABLE1_MD, t1), (TABLE2_MD, t2)):
        atomic_write_text(out / name, text)
    return Reproduction(settings=settings, runs=runs, results=results, table1=t1, table2=t2)


def table_policies(out: Path, settings: ReproduceSettings, weight_sets: list[WeightSet]) -> list[TablePolicy]:
    """`settings.policies` policies per weight set, in ``out/policies/<label>/``; policy k of every weight set
    trains from the same seed, so equal and learned weights meet the same training games."""
    fitness = settings.policy_fitness()
    return [
        TablePolicy(
            weight_set=ws,
            individual=Individual(
                run_dir=str(out / POLICIES_DIR),
                generation=0,
                index=k,
                weights=tuple(float(x) for x in ws.weights.vector),
                seed=POLICY_SEED0 + 100 * k,
                fitness=fitness,
                run_name=out.name,
                folder_name=ws.label,
            ),
        )
        for ws in weight_sets
        for k in range(settings.policies)
    ]


def play_in_order(
    backend: Backend,
    individuals: list[Individual],
    on_result: Callable[[IndividualResult], None] | None,
) -> list[IndividualResult]:
    """Each individual's result, in the order of `individuals` (the backend hands them back as they finish;
    each is matched by its first evaluation log, a path its individual chose)."""
    refuse_foreign_files(individuals)
    done = backend.map(individuals, on_result or (lambda r: None))
    by_log = {r.games[0].path: r for r in done}
    return [by_log[ind.eval_games()[0].path] for ind in individuals]


def game_rows(policy: TablePolicy, result: IndividualResult, out: Path) -> list[dict[str, Any]]:
    """results.parquet's rows of one policy's evaluation games (log paths relative to `out`)."""
    ind = policy.individual
    return [
        {
            "weights": policy.weight_set.label,
            "run": policy.weight_set.run,
            "policy": ind.index,
            "train_seed": ind.seed,
            "opponent": game.opponent,
            "side": game.side,
            "seed": game.seed,
            "goals_for": game.goals_for,
            "goals_against": game.goals_against,
            "score_rate": game.score_rate,
            "log": str(Path(game.path).relative_to(out)),
        }
        for game in result.games
    ]


def per_policy(results: pl.DataFrame) -> pl.DataFrame:
    """Each policy's mean score rate and goals per game against each opponent (learned pools GA runs)."""
    return (
        results.with_columns(
            group=pl.when(pl.col("weights") == "equal").then(pl.lit("equal")).otherwise(pl.lit("learned"))
        )
        .group_by(["group", "weights", "policy", "opponent"], maintain_order=True)
        .agg(pl.col("score_rate").mean(), pl.col("goals_for").mean(), pl.col("goals_against").mean())
    )


def _cell(values: list[float]) -> str:
    lo, hi = mean_ci(values)
    return f"{np.mean(values):.2f} [{lo:.2f}, {hi:.2f}]"


def _training_games(games: int, seconds: float) -> str:
    """How a Table 1 policy was trained, in words.

    >>> _training_games(1, 600.0), _training_games(10, 600.0)
    ('one 600-s game', '10 600-s games in sequence')
    """
    return f"one {seconds:g}-s game" if games == 1 else f"{games} {seconds:g}-s games in sequence"


def table1(results: pl.DataFrame, settings: ReproduceSettings) -> str:
    """Table 1 with 95% confidence intervals over policies, the difference and Welch's test."""
    pp = per_policy(results)
    lines = [
        "| opponent | equal weights | learned weights | learned - equal [95% CI] | Welch p | goals/game equal | "
        "goals/game learned | paper: equal | paper: learned |",
        "|---|---|---|---|---|---|---|---|---|",
    ]

    def vals(group: str, opponent: str | None) -> list[float]:
        sel = pp.filter(pl.col("group") == group)
        if opponent is not None:
            return sel.filter(pl.col("opponent") == opponent)["score_rate"].to_list()
        return (
            sel.group_by(["weights", "policy"], maintain_order=True)
            .agg(pl.col("score_rate").sum())["score_rate"]
            .to_list()
        )

    for opp in settings.opponents:
        e, lv = vals("equal", opp), vals("learned", opp)
        w = welch(lv, e)
        ge = pp.filter((pl.col("group") == "equal") & (pl.col("opponent") == opp))
        gl = pp.filter((pl.col("group") == "learned") & (pl.col("opponent") == opp))
        paper = PAPER_TABLE1.get(opp, (math.nan, math.nan))
        lines.append(
            f"| {opp} | {_cell(e)} | {_cell(lv)} | {w.diff:+.2f} [{w.ci95[0]:.2f}, {w.ci95[1]:.2f}] | {w.p:.3f} | "
            f"{ge['goals_for'].mean():.1f}-{ge['goals_against'].mean():.1f} | "  # type: ignore[str-bytes-safe]  # mean of an int column: a float
            f"{gl['goals_for'].mean():.1f}-{gl['goals_against'].mean():.1f} | {paper[0]:g} | {paper[1]:g} |"  # type: ignore[str-bytes-safe]  # mean of an int column: a float
        )
    e, lv = vals("equal", None), vals("learned", None)
    w = welch(lv, e)
    lines.append(
        f"| **total** | {_cell(e)} | {_cell(lv)} | {w.diff:+.2f} [{w.ci95[0]:.2f}, {w.ci95[1]:.2f}] | "
        f"{w.p:.3f} | | | {PAPER_TOTAL[0]:g} | {PAPER_TOTAL[1]:g} |"
    )
    n_eq, n_le = len(vals("equal", settings.opponents[0])), len(vals("learned", settings.opponents[0]))
    f = settings.evolve.fitness
    head = [
        "# Table 1: score rates of policies trained under equal and under learned weights",
        "",
        f"{n_eq} policies under equal weights, {n_le} under learned weights ({settings.ga_runs} GA runs x "
        f"{settings.policies}); each trained {_training_games(f.train_games, f.train_seconds)} against {f.opponent} "
        f"(credit {f.credit}), then {2 * settings.eval_games} evaluation games of {settings.eval_seconds:g} s "
        f"per opponent ({settings.eval_games} per side). Cells: mean over policies of each policy's mean score "
        "rate, 95% Student-t interval over policies; learned - equal: Welch's unequal-variance t test on the "
        "per-policy means (two-sided p). Total: the sum over opponents of a policy's means. The paper's "
        "single-draw numbers are beside (its games' lengths are not known; compare signs and ratios).",
        "",
    ]
    return "\n".join(head + lines) + "\n"


def table2(runs: dict[str, Weights]) -> str:
    """Each GA run's best weights sorted by absolute value (the paper's Table 2), with the spread over runs
    (over the extended metric set, the paper's column is empty for the two past the twelve)."""
    labels = list(runs)
    w = np.array([runs[k].vector for k in labels])
    names = runs[labels[0]].metric_set.names
    lines = ["# Table 2: the learned weights", ""]
    for label, vec in zip(labels, w, strict=True):
        order = np.argsort(-np.abs(vec), kind="stable")
        lines += [f"## {label}", "", "| metric | weight |", "|---|---|"]
        lines += [f"| {names[i]} | {vec[i]:.3f} |" for i in order]
        lines.append("")
    mean, sd = w.mean(axis=0), (w.std(axis=0, ddof=1) if len(w) > 1 else np.zeros(len(names)))
    paper = np.full(len(names), np.nan)
    paper[: PAPER_WEIGHTS.n] = PAPER_WEIGHTS.vector
    order = np.argsort(-np.abs(mean), kind="stable")
    lines += [
        f"## Spread over the {len(labels)} runs",
        "",
        "| metric | mean | s.d. | same sign in runs | paper's Table 2 |",
        "|---|---|---|---|---|",
    ]
    for i in order:
        agree = max((w[:, i] > 0).sum(), (w[:, i] < 0).sum())
        theirs = "" if np.isnan(paper[i]) else f"{paper[i]:.3f}"
        lines.append(f"| {names[i]} | {mean[i]:.3f} | {sd[i]:.3f} | {agree}/{len(labels)} | {theirs} |")
    if len(labels) > 1:
        corr = np.corrcoef(w)
        pairs = corr[np.triu_indices(len(labels), 1)]
        lines += [
            "",
            f"Agreement between runs: mean pairwise correlation of the weight vectors {pairs.mean():.2f} "
            f"(range {pairs.min():.2f} to {pairs.max():.2f}); correlation of the mean with the paper's "
            f"Table 2: {np.corrcoef(mean[: PAPER_WEIGHTS.n], PAPER_WEIGHTS.vector)[0, 1]:.2f}.",
        ]
    return "\n".join(lines) + "\n"
