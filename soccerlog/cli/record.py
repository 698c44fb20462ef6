"""`soccerlog record`: play a game and record it as an MCAP log."""

from __future__ import annotations

import argparse
import sys

from soccerlog.cli.options import (
    add_game_options,
    add_metric_set_option,
    add_variant_options,
    game_config_from,
    variant_from,
    weights_from,
)
from soccerlog.cli.progress import Progress
from soccerlog.infra.outputs import check_output, partial_path
from soccerlog.infra.signals import StopRequest
from soccerlog.logs.recording import RecordingSink
from soccerlog.play.game import play_game


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "record",
        help="play a game and record it as an MCAP log",
        description="Play one game and record everything (states, actions, the twelve metrics of both teams, "
        "rewards, events, config) as an MCAP log. With no arguments: a full 10-minute game of sibhetero vs "
        "kechze, seed 0, under equal weights, to game.mcap. The log is written as LOG.mcap.partial and takes "
        "its name when the game ends (also on Ctrl-C or SIGTERM); a killed recording leaves the .partial "
        "file, which `soccerlog info` reads and `soccerlog recover` saves as a finished log.",
    )
    add_game_options(p, west="sibhetero", east="kechze")
    p.add_argument("--weights", metavar="W.json", help="reward weights file (default: equal weights, all 1.0)")
    add_metric_set_option(p, weights_file=True)
    add_variant_options(p, default_note="default: the paper's reward")
    p.add_argument("-o", "--output", default="game.mcap", metavar="LOG.mcap", help="output log (default game.mcap)")
    p.add_argument("--force", action="store_true", help="overwrite the output if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    config = game_config_from(args)
    weights, source = weights_from(args)
    inputs = [args.weights] if args.weights else []
    out = check_output(args.output, force=args.force, inputs=inputs)
    variant = variant_from(args)
    sink = RecordingSink(out, weights=weights, weights_source=str(source), force=args.force, variant=variant)
    bar = Progress("record", f"{config.west} v {config.east}", total=config.ticks, unit="tick", quiet=args.quiet)
    stop = StopRequest.install()
    try:
        with bar:
            result = play_game(config, sinks=[sink], on_tick=bar.set, stop=stop)
    except OSError as exc:
        partial = partial_path(out)
        if partial.exists():  # the writer finished what it had: say where it is
            raise OSError(exc.errno, f"{exc.strerror or exc}; the ticks written so far are in {partial}") from None
        raise
    finally:
        stop.restore()
    if stop.requested:
        print(
            f"soccerlog record: interrupted after {result.ticks} ticks; {out} holds them, finished cleanly",
            file=sys.stderr,
        )
        return 130
    print(
        f"{out}: {config.west} (west) {result.score_west} - {result.score_east} {config.east} (east), "
        f"{result.ticks} ticks, seed {config.seed}"
    )
    return 0
