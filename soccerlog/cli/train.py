"""`soccerlog train`: a recorded training game of the learning team; the log carries the learned policy."""

from __future__ import annotations

import argparse
import sys

from tqdm import tqdm

from soccerlog.cli.logs import warnings_reported
from soccerlog.cli.options import check_team
from soccerlog.game import check_game_values
from soccerlog.learn.games import train
from soccerlog.learn.policy import load_policy
from soccerlog.learn.qlearning import CREDITS, LearnerSettings
from soccerlog.outputs import check_output
from soccerlog.reward import Weights, load_weights
from soccerlog.signals import StopRequest


def register(sub: argparse._SubParsersAction) -> None:
    d = LearnerSettings()
    p = sub.add_parser(
        "train",
        help="train the learning team in one recorded game; the log carries its Q-tables",
        description=(
            "Play one recorded training game of the learning team (a hand-coded goalie and four Q-learners "
            "choosing among five Braitenberg actions) against a scripted opponent, with rewards shaped by "
            "the given weights. The log carries every decision (/learner/decisions), the Q-tables every "
            "simulated minute and at the end, and the learner settings in its config; `evaluate --policy LOG` "
            "plays the learned policy, `learn --from LOG` relearns it offline under other weights."
        ),
    )
    p.add_argument("--weights", metavar="W.json", help="reward weights file (default: equal weights, all 1.0)")
    p.add_argument("--opponent", default="schemademo", metavar="TEAM", help="scripted opponent (default schemademo)")
    p.add_argument("--side", choices=("west", "east"), default="west", help="the learners' side (default west)")
    p.add_argument("--seconds", type=float, default=600.0, help="simulated training length in s (default 600)")
    p.add_argument("--seed", type=int, default=0, help="game seed (default 0)")
    p.add_argument(
        "--credit",
        choices=CREDITS,
        default=d.credit,
        help=f"credit assignment (default {d.credit}): "
        "team = every learner gets the team reward (the paper's); difference = the team reward minus "
        "the team reward with that learner put back where it decided",
    )
    p.add_argument("--shared-table", action="store_true", help="one Q-table for the four learners")
    p.add_argument(
        "--decision-ticks",
        type=int,
        default=d.decision_ticks,
        help=f"ticks between decisions (default {d.decision_ticks} = 0.5 s)",
    )
    p.add_argument(
        "--continue",
        dest="start",
        metavar="LOG",
        help="continue training the policy a log carries (a further training game)",
    )
    p.add_argument("-o", "--output", default="train.mcap", metavar="LOG.mcap", help="output log (default train.mcap)")
    p.add_argument("--force", action="store_true", help="overwrite the output if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    check_team(args.opponent)
    check_game_values(args.seconds, args.seed, names=("--seconds", "--seed"))
    weights, source = (load_weights(args.weights), args.weights) if args.weights else (Weights.equal(), "equal")
    inputs = [p for p in (args.weights, args.start) if p]  # every file this command reads
    out = check_output(args.output, force=args.force, inputs=inputs)
    with warnings_reported("train"):
        start = load_policy(args.start) if args.start else None
    settings = LearnerSettings(credit=args.credit, shared_table=args.shared_table, decision_ticks=args.decision_ticks)
    if start is not None and (start.settings.credit, start.settings.shared_table) != (args.credit, args.shared_table):
        settings = start.settings
        print(f"soccerlog train: note: continuing {args.start} with its own learner settings", file=sys.stderr)
    n_ticks = round(args.seconds / 0.05)
    bar = tqdm(
        total=n_ticks,
        unit="tick",
        desc=f"training v {args.opponent}",
        file=sys.stderr,
        disable=True if args.quiet else None,
        leave=False,
    )
    stop = StopRequest.install()
    try:
        with bar:
            policy, result = train(
                weights,
                path=out,
                opponent=args.opponent,
                side=args.side,
                seconds=args.seconds,
                seed=args.seed,
                settings=settings,
                start=start,
                start_source=args.start or "untrained",
                weights_source=str(source),
                on_tick=lambda done: bar.update(done - bar.n),
                stop=stop,
                force=args.force,
            )
    finally:
        stop.restore()
    own, opp = (result.score_west, result.score_east) if args.side == "west" else (result.score_east, result.score_west)
    visited = int((policy.tables.visits.sum(axis=-1) > 0).sum())
    print(
        f"{out}: learner ({args.side}) {own} - {opp} {args.opponent}, {result.ticks} ticks, seed {args.seed}; "
        f"{policy.decisions} decisions, {visited} (table, state) cells visited"
    )
    if stop.requested:
        print(
            f"soccerlog train: interrupted after {result.ticks} ticks; {out} holds them and the tables so far",
            file=sys.stderr,
        )
        return 130
    return 0
