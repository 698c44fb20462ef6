"""`soccerlog reproduce`: the paper's experiment end to end (GA runs, Table 1 and 2 with confidence intervals)."""

from __future__ import annotations

import argparse
from dataclasses import replace

from soccerlog.cli.evolve import add_run_options, with_learner
from soccerlog.cli.options import add_learner_options, add_metric_set_option
from soccerlog.cli.progress import Phases
from soccerlog.evolve.backends import make_backend
from soccerlog.evolve.fitness import PRESETS
from soccerlog.evolve.reproduce import ReproduceSettings, quick, reproduce
from soccerlog.evolve.run import OPTIMIZERS, EvolveSettings
from soccerlog.infra.limits import check_workers
from soccerlog.infra.signals import terminate_as_interrupt
from soccerlog.play.game import check_game_values


def _describe(name: str) -> str:
    f = PRESETS[name]
    opps = "+".join(f.eval_opponents)
    return (
        f"{name}: train {f.train_seconds:g} s v {f.opponent}, credit {f.credit}; fitness = mean score rate of "
        f"{f.eval_games} x {f.eval_seconds:g}-s game(s) per side ({','.join(f.eval_sides)}) v {opps}"
    )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "reproduce",
        help="the paper's experiment: GA runs, then Table 1 and 2 over seeds with confidence intervals",
        description=(
            "Run the paper's experiment end to end, resumable: --ga-runs independent GA runs (seeds 0..R-1) "
            "over the reward weights; then for equal weights and each run's best weights, --policies policies "
            "trained from distinct training seeds, each evaluated against null, brian, kechze and sibhetero on "
            "both sides (--eval-games per side). Writes DIR/table1.md (per opponent: mean score rate with 95% "
            "t intervals over policies, learned - equal with Welch's test, the total, the paper's numbers "
            "beside), DIR/table2.md (each run's best weights by absolute value, the spread over runs) and "
            "DIR/results.parquet (one row per evaluation game). The score rate of a game is the paper's "
            "Equation 3 (winning: s_own*(s_own-s_opp)/(s_own+s_opp); losing: s_opp*(s_own-s_opp)/(s_own+s_opp); "
            "a draw 0). Fitness presets: " + "; ".join(_describe(n) for n in PRESETS) + "."
        ),
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="the reproduction folder")
    p.add_argument(
        "--preset",
        choices=tuple(PRESETS),
        default="paper",
        help="how a weight vector's fitness is measured (default paper; see above)",
    )
    p.add_argument("--ga-runs", type=int, default=3, help="independent GA runs (default 3)")
    p.add_argument("--policies", type=int, default=10, help="policies trained per weight set (default 10)")
    p.add_argument(
        "--eval-games", type=int, default=2, help="Table 1 evaluation games per opponent and side (default 2)"
    )
    p.add_argument("--population", type=int, default=30, help="GA population (default 30)")
    p.add_argument("--generations", type=int, default=10, help="GA generations (default 10)")
    p.add_argument("--optimizer", choices=OPTIMIZERS, default="ga", help="ga (default) or cma")
    p.add_argument(
        "--train-seconds",
        type=float,
        metavar="S",
        help="length of every training game, the GA's and Table 1's (default: the preset's, 60 with --quick)",
    )
    p.add_argument(
        "--eval-seconds",
        type=float,
        metavar="S",
        help="length of every evaluation game, the GA's fitness games and Table 1's (default: the preset's)",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="a small budget (2 GA runs of 6 x 2 generations, 60-s training, 3 policies) to try it out",
    )
    add_metric_set_option(p, weights_file=False)
    add_learner_options(p)
    add_run_options(p)
    p.set_defaults(func=run)


def with_lengths(settings: ReproduceSettings, train_s: float | None, eval_s: float | None) -> ReproduceSettings:
    """``settings`` with the training and evaluation games' lengths given on the command line (checked)."""
    for name, value in (("--train-seconds", train_s), ("--eval-seconds", eval_s)):
        if value is not None:
            check_game_values(value, 0, names=(name, "--seed"))
    fitness = settings.evolve.fitness
    if train_s is not None:
        fitness = replace(fitness, train_seconds=train_s)
    if eval_s is not None:
        fitness = replace(fitness, eval_seconds=eval_s)
        settings = replace(settings, eval_seconds=eval_s)
    return replace(settings, evolve=replace(settings.evolve, fitness=fitness))


def run(args: argparse.Namespace) -> int:
    check_workers("--workers", args.workers)
    fitness = with_learner(args, PRESETS[args.preset])
    if args.quick:
        settings = quick(fitness, args.preset)
        settings = replace(settings, evolve=replace(settings.evolve, optimizer=args.optimizer))
    else:
        evolve = EvolveSettings(
            optimizer=args.optimizer, population=args.population, generations=args.generations, fitness=fitness
        )
        settings = ReproduceSettings(
            evolve=evolve,
            ga_runs=args.ga_runs,
            policies=args.policies,
            eval_games=args.eval_games,
            preset=args.preset,
        )
    settings = with_lengths(settings, args.train_seconds, args.eval_seconds)
    backend = make_backend(args.workers, args.ray)
    phases = Phases("reproduce", "item", quiet=args.quiet)
    try:
        with terminate_as_interrupt():  # SIGTERM stops it as Ctrl-C does
            out = reproduce(args.output, settings, backend, on_stage=phases.start, on_result=lambda r: phases.update(1))
    finally:
        phases.close()
        backend.close()
    print(out.table1)
    print(f"{args.output}: table1.md, table2.md, results.parquet ({out.results.height} evaluation games)")
    return 0
