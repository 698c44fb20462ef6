"""`soccerlog train`: a recorded training game of the learning team; the log carries the learned policy."""

from __future__ import annotations

import argparse
import functools
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import recorder
from soccerlog.cli.logs import warnings_reported
from soccerlog.cli.options import (
    add_learner_options,
    add_metric_set_option,
    check_team,
    continued_settings,
    learner_settings_from,
    settings_changes,
    weights_from,
)
from soccerlog.cli.progress import Progress
from soccerlog.infra.errors import UserError
from soccerlog.infra.limits import check_count
from soccerlog.infra.outputs import PARTIAL_SUFFIX, check_output, partial_path
from soccerlog.infra.signals import StopRequest
from soccerlog.learn.credit import check_progress_credit
from soccerlog.learn.games import LEARNER_NAME, sequence_paths, train
from soccerlog.learn.policy import Policy, load_policy, policy_from_log
from soccerlog.learn.qlearning import CREDITS, LearnerSettings
from soccerlog.logs.folders import foreign, present, refuse_foreign
from soccerlog.play.game import check_game_values
from soccerlog.scoring.reward import Weights
from soccerlog.sim.config import SimConfig


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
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
    add_metric_set_option(p, weights_file=True)
    p.add_argument(
        "--opponent",
        metavar="TEAM[,TEAM...]",
        help="scripted opponent (default: the preset's, schemademo for paper); several, comma-separated, take turns "
        "over the --games",
    )
    p.add_argument("--side", choices=("west", "east"), default="west", help="the learners' side (default west)")
    p.add_argument("--seconds", type=float, default=600.0, help="simulated training length in s (default 600)")
    p.add_argument("--seed", type=int, default=0, help="game seed (default 0)")
    p.add_argument(
        "--credit",
        choices=CREDITS,
        help=f"credit assignment (default: the preset's; {d.credit} for paper): "
        "team = every learner gets the team reward (the paper's); difference = the team reward minus "
        "the team reward with that learner put back where it decided",
    )
    p.add_argument("--shared-table", action="store_true", help="one Q-table for the four learners")
    p.add_argument(
        "--decision-ticks",
        type=int,
        help=f"ticks between decisions (default {d.decision_ticks} = 0.5 s)",
    )
    add_learner_options(p)
    p.add_argument(
        "--games",
        type=int,
        metavar="N",
        help="training games in sequence (default: the preset's, 1 for paper); games 1..N-1 are logged beside "
        "the output as OUT.gKK.mcap, the last (with the policy) as OUT; rerun, the finished games are read back",
    )
    p.add_argument(
        "--continue",
        dest="start",
        metavar="LOG",
        help="continue training the policy a log carries (a further training game), under its settings changed by "
        "--learner-preset, --credit and --set if given",
    )
    p.add_argument("-o", "--output", default="train.mcap", metavar="LOG.mcap", help="output log (default train.mcap)")
    p.add_argument(
        "--force",
        action="store_true",
        help="replace files at the games' log names that are not this run's logs, and remove an older, longer "
        "sequence's OUT.gKK.mcap",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def _advance(bar: Progress, offset: int, done: int) -> None:
    bar.set(offset + done)


@dataclass(frozen=True, kw_only=True)
class _Game:
    """One training game of the sequence: its log, opponent, seed and the policy it starts from."""

    path: Path
    opponent: str
    seed: int
    start_source: str


def _own_config(
    game: _Game, args: argparse.Namespace, *, settings: LearnerSettings, weights: Weights
) -> dict[str, Any]:
    """What the config of `game`'s log holds when this command played it (dotted keys: ``refuse_foreign``)."""
    other = "east" if args.side == "west" else "west"
    return {
        f"game.{args.side}": LEARNER_NAME,
        f"game.{other}": game.opponent,
        "game.seed": game.seed,
        "game.seconds": args.seconds,
        f"learner.{args.side}.mode": "learn",
        f"learner.{args.side}.policy_source": game.start_source,
        f"learner.{args.side}.settings": settings.to_dict(),
        "weights": weights.to_dict(),
    }


def _finished(path: Path, side: str) -> tuple[Policy, int, int, int] | None:
    """(policy, west's goals, east's goals, ticks) of a finished training log at `path` (complete, whole, with
    its policy), or None: a game to play (again)."""
    if not path.is_file():
        return None
    try:
        log = recorder.open_quietly(path)
    except recorder.LogError:
        return None
    end = next((e for e in reversed(log.events) if e.kind == "game_end"), None)
    if log.recovered or end is None or end.detail.get("reason") != "complete":
        return None
    try:
        policy = policy_from_log(log, side)
    except UserError:
        return None
    return policy, int(end.detail["west"]), int(end.detail["east"]), int(end.detail["ticks"])


def _stale(out: Path, paths: list[Path], side: str) -> list[Path]:
    """The training logs ``OUT.gKK.mcap`` (and their ``.partial``) of a longer sequence than `games` beside OUT:
    an older run's, which this one would leave looking like its own (a file of that name that is no training
    log is not this command's business, and is left alone)."""
    mine = {p.name for p in paths}
    pattern = re.compile(rf"^{re.escape(out.stem)}\.g\d{{2,}}{re.escape(out.suffix)}({re.escape(PARTIAL_SUFFIX)})?$")
    if not out.parent.is_dir():
        return []
    return sorted(
        p
        for p in out.parent.iterdir()
        if pattern.match(p.name)
        and p.name.removesuffix(PARTIAL_SUFFIX) not in mine
        and p.is_file()
        and p.stat().st_size > 0
        and foreign(p, {f"learner.{side}.mode": "learn"}) is None
    )


def run(args: argparse.Namespace) -> int:
    table: dict[str, Any] = {"shared_table": True} if args.shared_table else {}
    if args.decision_ticks is not None:
        table["decision_ticks"] = args.decision_ticks
    settings, preset = learner_settings_from(args, **table)
    opponents = [o.strip() for o in (args.opponent or preset.opponent).split(",") if o.strip()]
    games = preset.train_games if args.games is None else args.games
    check_count("--games", games)
    if not opponents:
        raise UserError("--opponent: name at least one team")
    for name in opponents:
        check_team(name)
    check_game_values(args.seconds, args.seed, names=("--seconds", "--seed"))
    check_game_values(args.seconds, args.seed + games - 1, names=("--seconds", "--seed"))
    settings.check_game_ticks(SimConfig().ticks_for(args.seconds), f"--seconds {args.seconds:g}")
    inputs = [args.start] if args.start else []
    if args.weights:
        inputs.append(args.weights)
    paths = sequence_paths(args.output, games)
    weights, source = weights_from(args)
    with warnings_reported("train"):
        start = load_policy(args.start) if args.start else None
    if start is not None:  # its own settings, changed by what the options give (as learn --start does)
        settings = continued_settings(args, start.settings, **table)
        changes = settings_changes(start.settings, settings)
        if changes:
            print(f"soccerlog train: note: continuing {args.start} with {'; '.join(changes)}", file=sys.stderr)
    check_progress_credit(settings, weights)  # before the work
    plan = [
        _Game(
            path=path,
            opponent=opponents[g % len(opponents)],
            seed=args.seed + g,
            start_source=(args.start or "untrained") if g == 0 else paths[g - 1].name,
        )
        for g, path in enumerate(paths)
    ]
    # F3: the games of this run whose log is finished are read back, the others played; any other file at
    # their names is kept unless --force, and so is an older, longer sequence's OUT.gKK.mcap (M18)
    there = present(paths)  # one listing of the folder, not a stat per game
    for g, game in enumerate(plan):
        if there(game.path):
            what = f"training game {g + 1} of {games} of this command"
            refuse_foreign(
                game.path, _own_config(game, args, settings=settings, weights=weights), force=args.force, what=what
            )
    stale = _stale(Path(args.output), paths, args.side)
    if stale and not args.force:
        raise UserError(
            f"{stale[0]} is a log of a longer training sequence than --games {games} (an older run's); pass "
            "--force to remove it, or use another output"
        )
    for path in paths:  # its folder (once), its inputs, another writer: as every output
        if path == paths[-1] or there(path):
            check_output(path, force=True, inputs=inputs)
    for path in stale:
        path.unlink()
        print(f"soccerlog train: removed {path}, a log of an older, longer training sequence", file=sys.stderr)
    done = 0
    last: tuple[Policy, int, int, int] | None = None
    for g, game in enumerate(plan):
        if foreign(game.path, _own_config(game, args, settings=settings, weights=weights)) is not None:
            break  # another file, replaced (--force)
        read = _finished(game.path, args.side)
        if read is None:
            break
        last, done = read, g + 1
    if last is not None:
        start = last[0]
    if done:
        print(
            f"soccerlog train: {done} of {games} games already in their logs; training from game {done + 1}"
            if done < games
            else f"soccerlog train: all {games} game(s) already in their logs",
            file=sys.stderr,
        )
    n_ticks = SimConfig().ticks_for(args.seconds)  # the training game's ticks (it plays the default SimConfig)
    bar = Progress(
        "train",
        f"training v {','.join(opponents)}",
        total=n_ticks * games,
        initial=n_ticks * done,
        unit="tick",
        quiet=args.quiet,
    )
    stop = StopRequest.install()
    out, g, result = paths[-1], done - 1, None
    try:
        with bar:
            for g in range(done, games):
                game = plan[g]
                out = game.path
                start, result = train(
                    weights,
                    path=game.path,
                    opponent=game.opponent,
                    side=args.side,
                    seconds=args.seconds,
                    seed=game.seed,
                    settings=settings,
                    start=start,
                    start_source=game.start_source,
                    weights_source=str(source),
                    on_tick=functools.partial(_advance, bar, g * n_ticks),
                    stop=stop,
                    force=True,  # this command's own log (checked above), or --force
                )
                if stop.requested:
                    break
    except OSError as exc:
        partial = partial_path(out)
        if partial.exists():  # the writer finished what it had: say where it is (as record does)
            raise OSError(exc.errno, f"{exc.strerror or exc}; the ticks written so far are in {partial}") from None
        raise
    finally:
        stop.restore()
    policy = start
    assert policy is not None
    if result is not None:
        west, east, ticks = result.score_west, result.score_east, result.ticks
    else:
        assert last is not None
        west, east, ticks = last[1], last[2], last[3]
    own, opp = (west, east) if args.side == "west" else (east, west)
    visited = int((policy.tables.visits.sum(axis=-1) > 0).sum())
    print(
        f"{out}: learner ({args.side}) {own} - {opp} {plan[g].opponent}, {ticks} ticks, seed {plan[g].seed}; "
        f"{policy.decisions} decisions, {visited} (table, state) cells visited"
    )
    if stop.requested:
        print(
            f"soccerlog train: interrupted after {ticks} ticks of game {g + 1} of {games}; {out} holds them and the "
            "tables so far; run the same command again to resume from that game",
            file=sys.stderr,
        )
        return 130
    return 0
