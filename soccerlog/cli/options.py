"""Options shared by the subcommands that play games (play, record, ...)."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from soccerlog.infra.errors import UserError
from soccerlog.play.game import MAX_GAME_SECONDS, GameConfig, check_game_values
from soccerlog.teams import make_team, team_names

if TYPE_CHECKING:
    from soccerlog.learn.presets import LearnerPreset
    from soccerlog.learn.qlearning import LearnerSettings
    from soccerlog.scoring.reward import RewardVariant, Weights


def add_game_options(p: argparse.ArgumentParser, west: str, east: str) -> None:
    names = ", ".join(team_names())
    p.add_argument("--west", default=west, metavar="TEAM", help=f"west team (default {west}; one of {names})")
    p.add_argument("--east", default=east, metavar="TEAM", help=f"east team (default {east})")
    p.add_argument(
        "--seconds",
        type=float,
        default=600.0,
        help=f"simulated game length in s, one tick (0.05) to {MAX_GAME_SECONDS:g} (default 600)",
    )
    p.add_argument(
        "--seed", type=int, default=0, help="game seed, 0..2**63-1: the same seed gives the same game (default 0)"
    )


def check_team(name: str) -> None:
    """An unknown team name is a UserError listing the known ones."""
    make_team(name)


def game_config_from(args: argparse.Namespace) -> GameConfig:
    """A GameConfig from the shared options, checked (unknown teams, bad lengths are UserErrors)."""
    for name in (args.west, args.east):
        check_team(name)
    check_game_values(args.seconds, args.seed, names=("--seconds", "--seed"))
    return GameConfig(west=args.west, east=args.east, seconds=args.seconds, seed=args.seed)


def add_learner_options(
    p: argparse.ArgumentParser, *, preset: bool = True, base: str = "the --learner-preset's"
) -> None:
    """``--set NAME=VALUE`` (repeatable) and, with `preset`, ``--learner-preset NAME``; `base` names the
    settings ``--set`` changes (a command without presets says what it starts from)."""
    if preset:
        from soccerlog.learn.presets import LEARNER_PRESETS

        p.add_argument(
            "--learner-preset",
            choices=tuple(LEARNER_PRESETS),
            default=None,  # paper; None says it was not given (train --continue applies only what is given)
            help="the learner's configuration: "
            + "; ".join(f"{n}: {q.description}" for n, q in LEARNER_PRESETS.items())
            + " (default paper)",
        )
    p.add_argument(
        "--set",
        dest="learner_set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=f"change one learner setting (repeatable), over {base}: e.g. learning_rate=0.05, discount=0.99, "
        "goal_weight=100, goal_credit=scorer, shaping=potential, state_encoding=region, n_step=4, "
        "decision_timing=events, ball_cap_ticks=60 (docs/learning.md)",
    )


def learner_settings_from(
    args: argparse.Namespace, credit: str | None = None, **changes: Any
) -> tuple[LearnerSettings, LearnerPreset]:
    """The learner settings of the options: `--learner-preset`'s over the defaults (with `credit`, e.g. a
    fitness preset's), then ``--credit`` if given, then a command's own options (`changes`, e.g. train's
    ``--shared-table``), then each ``--set``."""
    from dataclasses import replace

    from soccerlog.learn.presets import learner_preset
    from soccerlog.learn.qlearning import LearnerSettings

    preset = learner_preset(getattr(args, "learner_preset", None) or "paper")
    base = LearnerSettings() if credit is None else LearnerSettings(credit=credit)  # type: ignore[arg-type]
    settings = preset.settings(base)
    if getattr(args, "credit", None) is not None:
        settings = replace(settings, credit=args.credit)
    return replace(settings, **changes).changed(args.learner_set), preset


def continued_settings(args: argparse.Namespace, start: LearnerSettings, **changes: Any) -> LearnerSettings:
    """The settings a policy trained further gets: its own (`start`), then what the options give explicitly,
    in the order ``learner_settings_from`` applies them: ``--learner-preset``'s assignments (if given),
    ``--credit``, the command's own options (`changes`), each ``--set``. A change of the tables' layout
    (``shared_table``, ``state_encoding``) is a UserError: the tables could not hold it."""
    from dataclasses import replace

    from soccerlog.learn.presets import learner_preset

    settings = start
    if getattr(args, "learner_preset", None) is not None:
        settings = learner_preset(args.learner_preset).settings(settings)
    if getattr(args, "credit", None) is not None:
        settings = replace(settings, credit=args.credit)
    settings = replace(settings, **changes).changed(args.learner_set)
    settings.check_continues(start)
    return settings


def settings_changes(old: LearnerSettings, new: LearnerSettings) -> list[str]:
    """``NAME OLD -> NEW`` for every setting that differs.

    >>> from soccerlog.learn.qlearning import LearnerSettings
    >>> settings_changes(LearnerSettings(), LearnerSettings(credit="difference"))
    ['credit team -> difference']
    """
    a, b = old.to_dict(), new.to_dict()
    return [f"{k} {a.get(k)} -> {b.get(k)}" for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]


def add_variant_options(p: argparse.ArgumentParser, *, default_note: str) -> None:
    """The team reward's variant (docs/learning.md): --goal-weight, --shaping, --shaping-discount."""
    p.add_argument(
        "--goal-weight", type=float, metavar="G", help=f"a goal is worth +-G instead of +-1 ({default_note})"
    )
    p.add_argument(
        "--shaping",
        choices=("immediate", "potential"),
        help="immediate: the weighted metrics are the reward (the paper's); potential: they are a potential "
        f"Phi and the shaped reward is g*Phi(t) - Phi(t-1) ({default_note})",
    )
    p.add_argument(
        "--shaping-discount",
        type=float,
        metavar="g",
        help="the potential's discount per tick, in (0, 1]; only with potential shaping (default 0.9**0.1, the "
        "learner's 0.9 per 0.5-s decision)",
    )


def variant_from(args: argparse.Namespace, base: RewardVariant | None = None) -> RewardVariant | None:
    """The variant the options name over `base` (the paper's reward by default; rescore passes the one each
    log was recorded with), or None when they name none. A bad value is a UserError naming its option, and
    so is ``--shaping-discount`` where the shaping is not potential (it would be ignored)."""
    from dataclasses import replace

    from soccerlog.scoring.reward import RewardVariant

    changes: dict[str, Any] = {}
    if args.goal_weight is not None:
        if not (math.isfinite(args.goal_weight) and 0.0 <= args.goal_weight <= 1e6):
            raise UserError(f"--goal-weight must be a number in [0, 1e6], got {args.goal_weight:g}")
        changes["goal_weight"] = args.goal_weight
    if args.shaping is not None:
        changes["shaping"] = args.shaping
    if args.shaping_discount is not None:
        if not (math.isfinite(args.shaping_discount) and 0.0 < args.shaping_discount <= 1.0):
            raise UserError(f"--shaping-discount must be a number in (0, 1] (per tick), got {args.shaping_discount:g}")
        changes["discount_per_tick"] = args.shaping_discount
    if not changes:
        return None
    variant = replace(base or RewardVariant(), **changes)
    if args.shaping_discount is not None and variant.shaping != "potential":
        of = "" if args.shaping is not None or base is None else " (the log's reward is shaped immediate)"
        raise UserError(
            f"--shaping-discount is the potential's discount per tick: it needs --shaping potential{of}; "
            "without it the discount would be ignored"
        )
    return variant


def add_metric_set_option(p: argparse.ArgumentParser, *, weights_file: bool) -> None:
    """``--metric-set NAME``: the metrics the reward weights are over (paper12, the default, or extended)."""
    from soccerlog.scoring.metric_sets import METRIC_SETS

    note = (
        "; a --weights file's names say its set, and this must agree; without --weights, equal weights over the set"
        if weights_file
        else ""
    )
    p.add_argument(
        "--metric-set",
        metavar="NAME",
        help=f"the metrics the reward weights are over: {', '.join(METRIC_SETS)} (default paper12, the paper's "
        f"twelve; extended adds ballProgress and nearestOwnDistanceToBall){note}",
    )


def weights_from(args: argparse.Namespace) -> tuple[Weights, str]:
    """The weights of ``--weights`` (and their source), or equal weights over ``--metric-set``'s metrics; a
    UserError when the file's metric set is not the one ``--metric-set`` names."""
    from soccerlog.scoring.metric_sets import metric_set
    from soccerlog.scoring.reward import Weights, load_weights

    wanted = getattr(args, "metric_set", None)
    chosen = metric_set(wanted) if wanted is not None else None
    if args.weights:
        weights = load_weights(args.weights)
        if chosen is not None and weights.metric_set != chosen:
            raise UserError(
                f"--metric-set {chosen.name}: the weights file {args.weights} is over the "
                f"{weights.metric_set.name} metric set ({weights.n} metrics)"
            )
        return weights, str(args.weights)
    return Weights.equal(chosen) if chosen is not None else Weights.equal(), "equal"
