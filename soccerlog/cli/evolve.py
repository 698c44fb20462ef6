"""`soccerlog evolve`: search reward weights with the paper's GA (or CMA-ES); a resumable run directory of logs."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import replace

from soccerlog.cli.options import add_learner_options, add_metric_set_option, learner_settings_from
from soccerlog.cli.progress import Phases
from soccerlog.evolve.backends import make_backend
from soccerlog.evolve.fitness import FitnessSettings
from soccerlog.evolve.run import OPTIMIZERS, EvolveSettings, evolve
from soccerlog.infra.limits import check_workers
from soccerlog.infra.pool import default_workers
from soccerlog.infra.signals import terminate_as_interrupt
from soccerlog.scoring.metric_sets import metric_set


def add_fitness_options(p: argparse.ArgumentParser) -> None:
    d = FitnessSettings()
    p.add_argument(
        "--train-seconds",
        type=float,
        default=d.train_seconds,
        help=f"simulated length of each individual's training game in s (default {d.train_seconds:g})",
    )
    p.add_argument(
        "--opponent", metavar="TEAM", help=f"training opponent (default: the preset's, {d.opponent} for paper)"
    )
    p.add_argument(
        "--train-games",
        type=int,
        metavar="N",
        help="training games in sequence per individual (default: the learner preset's, 1 for paper)",
    )
    p.add_argument(
        "--eval-games",
        type=int,
        default=d.eval_games,
        help=f"evaluation games per opponent and side (default {d.eval_games})",
    )
    p.add_argument(
        "--eval-seconds",
        type=float,
        default=d.eval_seconds,
        help=f"simulated length of each evaluation game in s (default {d.eval_seconds:g})",
    )
    p.add_argument(
        "--eval-opponents",
        default=",".join(d.eval_opponents),
        metavar="A,B",
        help=f"evaluation opponents (default {','.join(d.eval_opponents)})",
    )
    p.add_argument(
        "--eval-sides",
        default=",".join(d.eval_sides),
        metavar="west,east",
        help=f"the learners' sides in evaluation (default {','.join(d.eval_sides)})",
    )
    p.add_argument(
        "--credit",
        choices=("team", "difference"),
        help=f"the learners' credit assignment (default: the preset's, {d.credit} for paper)",
    )
    add_metric_set_option(p, weights_file=False)
    add_learner_options(p)


def with_learner(args: argparse.Namespace, fitness: FitnessSettings) -> FitnessSettings:
    """`fitness` with the learner options applied: --learner-preset, --credit, --set, --train-games, --opponent."""
    settings, preset = learner_settings_from(args, fitness.credit)
    if getattr(args, "metric_set", None) is not None:
        fitness = replace(fitness, metric_set=metric_set(args.metric_set).name)
    return fitness.trained_as(
        settings, preset, train_games=getattr(args, "train_games", None), opponent=getattr(args, "opponent", None)
    )


def fitness_from(args: argparse.Namespace) -> FitnessSettings:
    fitness = FitnessSettings(
        train_seconds=args.train_seconds,
        eval_games=args.eval_games,
        eval_seconds=args.eval_seconds,
        eval_opponents=tuple(o.strip() for o in args.eval_opponents.split(",") if o.strip()),
        eval_sides=tuple(s.strip() for s in args.eval_sides.split(",") if s.strip()),
    )
    return with_learner(args, fitness)


def add_run_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--workers",
        type=int,
        default=default_workers(),
        help="fitness evaluations at once in local processes (default: one per core)",
    )
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="evaluate on a Ray cluster at ADDRESS (host:port), or 'local' to start one in this process "
        "(needs pip install 'soccerlog[ray]')",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bars")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "evolve",
        help="search reward weights with the paper's GA (or CMA-ES); resumable run directory",
        description=(
            "Search the twelve reward weights (the fourteen of the extended metric set with --metric-set "
            "extended): each individual trains a fresh learning team for one game under "
            "its weights, then plays evaluation games with the policy read back from its training log; its "
            "fitness is the mean score rate of those games, read from their logs (the paper's Equation 3: a "
            "win s_own > s_opp scores s_own*(s_own-s_opp)/(s_own+s_opp), a loss s_opp*(s_own-s_opp)/"
            "(s_own+s_opp), a draw 0). RUN_DIR holds every log, settings.json, run.mcap (each generation's "
            "individuals and fitness, the best weights so far) and best.json. Run it again on the same RUN_DIR "
            "to resume: complete individuals are read back, unfinished ones are played again."
        ),
    )
    p.add_argument("-o", "--output", required=True, metavar="RUN_DIR", help="the run directory")
    p.add_argument("--population", type=int, default=30, help="individuals per generation (default 30)")
    p.add_argument("--generations", type=int, default=10, help="generations (default 10)")
    p.add_argument("--optimizer", choices=OPTIMIZERS, default="ga", help="ga (the paper's) or cma (CMA-ES)")
    p.add_argument("--seed", type=int, default=0, help="run seed (default 0)")
    add_fitness_options(p)
    add_run_options(p)
    p.set_defaults(func=run)


def progress(
    settings: EvolveSettings, *, quiet: bool
) -> tuple[Callable[[int, int], None], Callable[[object], None], Callable[[], None]]:
    """Callbacks reporting each generation's progress (``Progress``: a bar on a terminal, lines elsewhere);
    generations are numbered from 0, as their folders (g00/) and the reports number them."""
    phases = Phases("evolve", "individual", quiet=quiet)

    def start(g: int, to_play: int) -> None:
        phases.start(f"generation {g} (0..{settings.generations - 1})", settings.population)

    def result(r: object) -> None:
        phases.update(1)

    return start, result, phases.close


def run(args: argparse.Namespace) -> int:
    check_workers("--workers", args.workers)
    settings = EvolveSettings(
        optimizer=args.optimizer,
        population=args.population,
        generations=args.generations,
        seed=args.seed,
        fitness=fitness_from(args),
    )
    backend = make_backend(args.workers, args.ray)
    start, result, close = progress(settings, quiet=args.quiet)
    try:
        with terminate_as_interrupt():  # SIGTERM stops a run as Ctrl-C does; finished individuals are kept
            out = evolve(args.output, settings, backend, on_generation_start=start, on_result=result)
    finally:
        close()
        backend.close()
    best = out.best()
    print(
        f"{args.output}: {len(out.generations)} generations of {settings.population} ({out.played} played now); "
        f"best fitness {best.fitness:.3f} (generation {best.generation}, individual {best.index}: "
        f"{args.output}/g{best.generation:02d}/i{best.index:02d}-*); "
        f"weights in {args.output}/best.json"
    )
    return 0
