"""`soccerlog reproduce`: the paper's experiment end to end (GA runs, Table 1 and 2 with confidence intervals)."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

from tqdm import tqdm

from soccerlog.cli.evolve import add_run_options
from soccerlog.errors import UserError
from soccerlog.evolve.backends import make_backend
from soccerlog.evolve.fitness import PRESETS
from soccerlog.evolve.reproduce import ReproduceSettings, quick, reproduce
from soccerlog.evolve.run import OPTIMIZERS, EvolveSettings
from soccerlog.signals import terminate_as_interrupt


def _describe(name: str) -> str:
    f = PRESETS[name]
    opps = "+".join(f.eval_opponents)
    return (
        f"{name}: train {f.train_seconds:g} s v {f.opponent}, credit {f.credit}; fitness = mean score rate of "
        f"{f.eval_games} x {f.eval_seconds:g}-s game(s) per side ({','.join(f.eval_sides)}) v {opps}"
    )


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "reproduce",
        help="the paper's experiment: GA runs, then Table 1 and 2 over seeds with confidence intervals",
        description=(
            "Run the paper's experiment end to end, resumable: --ga-runs independent GA runs (seeds 0..R-1) "
            "over the reward weights; then for equal weights and each run's best weights, --policies policies "
            "trained from distinct training seeds, each evaluated against null, brian, kechze and sibhetero on "
            "both sides (--eval-games per side). Writes DIR/table1.md (per opponent: mean score rate with 95%% "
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
        "--quick",
        action="store_true",
        help="a small budget (2 GA runs of 6 x 2 generations, 60-s training, 3 policies) to try it out",
    )
    add_run_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.workers < 1:
        raise UserError(f"--workers must be >= 1, got {args.workers}")
    fitness = PRESETS[args.preset]
    if args.quick:
        settings = quick(fitness, args.preset)
        settings = replace(settings, evolve=replace(settings.evolve, optimizer=args.optimizer))
    else:
        evolve = EvolveSettings(args.optimizer, args.population, args.generations, 0, fitness)
        settings = ReproduceSettings(evolve, args.ga_runs, args.policies, args.eval_games, preset=args.preset)
    backend = make_backend(args.workers, args.ray)
    bars: list[tqdm] = []

    def stage(name: str, n: int) -> None:
        if bars:
            bars[-1].close()
        bars.append(
            tqdm(
                total=n,
                desc=name,
                unit="ind",
                file=sys.stderr,
                disable=True if args.quiet else None,
                leave=not args.quiet,
            )
        )

    try:
        with terminate_as_interrupt():  # SIGTERM stops it as Ctrl-C does
            out = reproduce(args.output, settings, backend, stage, lambda r: bars[-1].update(1) if bars else None)
    finally:
        if bars:
            bars[-1].close()
        backend.close()
    print(out.table1)
    print(f"{args.output}: table1.md, table2.md, results.parquet ({out.results.height} evaluation games)")
    return 0
