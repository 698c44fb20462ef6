"""A GA (or CMA-ES) run over reward weights: a directory of logs that resumes from itself.

A run directory (its names: ``soccerlog.logs.folders``) holds ``settings.json`` (what defines the run), one
folder per generation with every individual's training and evaluation logs (``evolve/fitness.py``), the run
log ``run.mcap`` (each generation's individuals with their fitness, and the best weights so far, on the
``/evolve/*`` channels of ``recorder/schema.py``) and ``best.json`` (the best weights so far, a weights file
that ``record``, ``train`` and ``rescore`` take).

Resuming: the optimiser is deterministic given the run seed, so a rerun replays ask/tell from the first
generation, reading the fitness of every individual whose logs are complete and playing only the rest.
It reaches the same populations and the same ``best.json`` as an uninterrupted run. ``run.mcap`` and
``best.json`` are written anew (temporary name, then rename) after every generation. Different settings
on an existing run directory are an error that names the difference.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import recorder
from recorder import schema
from recorder.arrays import GenerationArrays, IndividualArrays
from soccerlog import __version__
from soccerlog.evolve.backends import Backend
from soccerlog.evolve.cmaes import CMAES, CMASettings
from soccerlog.evolve.fitness import (
    FitnessSettings,
    Individual,
    IndividualResult,
    individual_seed,
    read_individual,
    refuse_foreign_files,
)
from soccerlog.evolve.ga import GASettings, GeneticAlgorithm
from soccerlog.infra.errors import UserError
from soccerlog.infra.limits import MAX_GENERATIONS, check_count
from soccerlog.infra.outputs import LOCK_NAME, atomic_file, atomic_write_text, check_output_dir, locked_dir
from soccerlog.logs.folders import BEST_JSON, RUN_LOG, SETTINGS_JSON, read_settings, settings_kind
from soccerlog.play.game import MAX_SEED
from soccerlog.scoring.metric_sets import metric_set as metric_set_named
from soccerlog.scoring.reward import Weights

OPTIMIZERS = ("ga", "cma")


@dataclass(frozen=True, kw_only=True)
class EvolveSettings:
    """What defines a run: the same settings give the same run, wherever its fitness is evaluated."""

    optimizer: str = "ga"
    population: int = 30
    generations: int = 10
    seed: int = 0
    fitness: FitnessSettings = field(default_factory=FitnessSettings)

    def __post_init__(self) -> None:
        if self.optimizer not in OPTIMIZERS:
            raise UserError(f"--optimizer must be one of {', '.join(OPTIMIZERS)}, got {self.optimizer!r}")
        # a generation's individuals (and their games) are scheduled at once; the run log grows per generation
        check_count("--population", self.population, low=2, per=self.fitness.games_per_individual)
        check_count("--generations", self.generations, cap=MAX_GENERATIONS, what="generations")
        if not 0 <= self.seed <= MAX_SEED:
            raise UserError(f"--seed must be in 0..{MAX_SEED} (2**63 - 1), got {self.seed}")

    def optimizer_settings(self) -> GASettings | CMASettings:
        dims = metric_set_named(self.fitness.metric_set).n  # one gene per weight of the fitness's metric set
        if self.optimizer == "ga":
            return GASettings(population=self.population, dims=dims)
        return CMASettings(self.population, dims=dims)

    def to_dict(self) -> dict[str, Any]:
        return {
            "optimizer": self.optimizer,
            "population": self.population,
            "generations": self.generations,
            "seed": self.seed,
            "fitness": self.fitness.to_dict(),
            "optimizer_settings": self.optimizer_settings().to_dict(),
        }


def make_optimizer(settings: EvolveSettings) -> GeneticAlgorithm | CMAES:
    rng = np.random.default_rng(np.random.SeedSequence([settings.seed, 0x6A]))
    opt = settings.optimizer_settings()
    return GeneticAlgorithm(opt, rng) if isinstance(opt, GASettings) else CMAES(opt, rng)


@dataclass
class Generation:
    """One generation's individuals, in index order, with their fitness."""

    number: int
    results: list[IndividualResult]

    @property
    def fitness(self) -> np.ndarray:
        return np.array([r.fitness for r in self.results])

    @property
    def weights(self) -> np.ndarray:
        return np.array([r.weights for r in self.results])


@dataclass
class RunResult:
    settings: EvolveSettings
    generations: list[Generation]
    played: int  # individuals played in this call (the rest were read back)

    def best(self) -> IndividualResult:
        """The best individual seen (highest fitness; the earliest on a tie)."""
        return max((r for g in self.generations for r in g.results), key=lambda r: (r.fitness, -r.generation, -r.index))

    @property
    def best_weights(self) -> Weights:
        return Weights(np.array(self.best().weights))


def _flatten(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        out |= _flatten(v, key + ".") if isinstance(v, dict) else {key: v}
    return out


def check_run_dir(run_dir: Path, settings: EvolveSettings) -> None:
    """Create the run directory or check that it holds a run of the same settings (UserError otherwise)."""
    check_settings_dir(run_dir, settings.to_dict(), "GA run directory")


def check_settings_dir(folder: Path, mine: dict[str, Any], what: str) -> None:
    """A resumable output folder identified by its ``settings.json``: new or empty (then the settings are
    written), or holding the same settings; anything else is a UserError naming the difference."""
    if folder.exists() and not folder.is_dir():
        raise UserError(f"{folder} exists and is not a folder")
    path = folder / SETTINGS_JSON
    if path.exists():
        theirs = read_settings(folder)
        kind, asked = settings_kind(theirs), settings_kind(mine)
        if kind != asked:
            raise UserError(f"{folder} holds {kind}, not a {what}; use another folder")
        a, b = _flatten(theirs), _flatten(mine)
        keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        diffs = [f"{k}: {a.get(k)!r} there, {b.get(k)!r} asked" for k in keys]
        if diffs:
            raise UserError(f"{folder} holds a run of other settings ({'; '.join(diffs[:3])}); use another folder")
    elif folder.exists() and any(p.name != LOCK_NAME for p in folder.iterdir()):
        raise UserError(f"{folder} is not empty and holds no {SETTINGS_JSON}: it is not a {what}")
    check_output_dir(folder, force=False, marker=SETTINGS_JSON)  # writable (also as root), not being written
    if not path.exists():
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, json.dumps(mine, indent=2, sort_keys=True) + "\n")


def write_run_log(run_dir: Path, result: RunResult) -> None:
    """``run.mcap``: every generation's individuals and summary (written whole, then renamed into place)."""
    config = {"kind": "run", "evolve": result.settings.to_dict(), "soccerlog_version": __version__}
    metric_set = result.settings.fitness.metric_set
    best_f, best_w, best_g, best_i = -np.inf, np.zeros(metric_set_named(metric_set).n), 0, 0
    with (
        atomic_file(run_dir / RUN_LOG) as tmp,
        recorder.LogWriter(tmp, config=config, tick_ns=schema.RUN_TICK_NS, metric_set=metric_set) as w,
    ):
        for g in result.generations:
            f = g.fitness
            w.write_individuals(
                IndividualArrays(
                    tick=np.full(len(f), g.number, dtype=np.int64),
                    index=np.array([r.index for r in g.results], dtype=np.int64),
                    weights=g.weights,
                    fitness=f,
                    train_seed=np.array([r.seed for r in g.results], dtype=np.int64),
                )
            )
            i = int(np.argmax(f))
            if f[i] > best_f:
                best_f, best_w, best_g, best_i = float(f[i]), g.weights[i], g.number, int(g.results[i].index)
            w.write_generations(
                GenerationArrays(
                    tick=np.array([g.number]),
                    best=np.array([f.max()]),
                    mean=np.array([f.mean()]),
                    std=np.array([f.std()]),
                    best_so_far=np.array([best_f]),
                    best_weights=best_w[None, :],
                    best_generation=np.array([best_g]),
                    best_index=np.array([best_i]),
                )
            )


def evolve(
    run_dir: str | os.PathLike[str],
    settings: EvolveSettings,
    backend: Backend,
    *,
    on_generation_start: Callable[[int, int], None] | None = None,
    on_result: Callable[[IndividualResult], None] | None = None,
) -> RunResult:
    """Run (or resume) the search in `run_dir`; returns every generation's results.

    `on_generation_start(g, n_to_play)` and `on_result(result)` report progress.
    """
    run_dir = Path(run_dir)
    check_run_dir(run_dir, settings)
    with locked_dir(run_dir):
        return _evolve(run_dir, settings, backend, on_generation_start=on_generation_start, on_result=on_result)


def _evolve(
    run_dir: Path,
    settings: EvolveSettings,
    backend: Backend,
    *,
    on_generation_start: Callable[[int, int], None] | None,
    on_result: Callable[[IndividualResult], None] | None,
) -> RunResult:
    opt = make_optimizer(settings)
    result = RunResult(settings, [], 0)
    for g in range(settings.generations):
        population = opt.ask()
        inds = [
            Individual(
                run_dir=str(run_dir),
                generation=g,
                index=i,
                weights=tuple(float(x) for x in population[i]),
                seed=individual_seed(settings.seed, g, i),
                fitness=settings.fitness,
                run_name=run_dir.name,
            )
            for i in range(len(population))
        ]
        done = {i.index: r for i in inds if (r := read_individual(i)) is not None}
        todo = [i for i in inds if i.index not in done]
        refuse_foreign_files(todo)
        if on_generation_start is not None:
            on_generation_start(g, len(todo))
        if on_result is not None:
            for r in done.values():
                on_result(r)
        for r in backend.map(todo, on_result or (lambda r: None)):
            done[r.index] = r
        result.played += len(todo)
        gen = Generation(g, [done[i] for i in range(len(inds))])
        result.generations.append(gen)
        opt.tell(gen.fitness)
        write_run_log(run_dir, result)
        atomic_write_text(run_dir / BEST_JSON, json.dumps(result.best_weights.to_dict(), indent=2) + "\n")
    return result


def load_run(run_dir: str | os.PathLike[str]) -> tuple[dict[str, Any], IndividualArrays, GenerationArrays]:
    """A run directory's settings and its run log's individuals and generations (for reports and views)."""
    run_dir = Path(run_dir)
    path = run_dir / SETTINGS_JSON
    if not path.exists():
        raise UserError(f"{run_dir} is not a GA run directory (no {SETTINGS_JSON})")
    try:
        log = recorder.open(run_dir / RUN_LOG)
    except recorder.LogError as exc:
        raise UserError(str(exc)) from None
    return read_settings(run_dir), log.individuals(), log.generations()
