"""Options shared by the subcommands that play games (play, record, ...)."""

from __future__ import annotations

import argparse
import math

from soccerlog.errors import UserError
from soccerlog.game import GameConfig
from soccerlog.teams import make_team, team_names


def add_game_options(p: argparse.ArgumentParser, west: str, east: str) -> None:
    names = ", ".join(team_names())
    p.add_argument("--west", default=west, metavar="TEAM", help=f"west team (default {west}; one of {names})")
    p.add_argument("--east", default=east, metavar="TEAM", help=f"east team (default {east})")
    p.add_argument("--seconds", type=float, default=600.0, help="simulated game length in s (default 600)")
    p.add_argument("--seed", type=int, default=0, help="game seed: the same seed gives the same game (default 0)")


def game_config_from(args: argparse.Namespace) -> GameConfig:
    """A GameConfig from the shared options, checked (unknown teams, bad lengths are UserErrors)."""
    for name in (args.west, args.east):
        make_team(name)
    if not math.isfinite(args.seconds) or args.seconds <= 0:
        raise UserError(f"--seconds must be a positive number, got {args.seconds}")
    if args.seed < 0:
        raise UserError(f"--seed must be >= 0, got {args.seed}")
    return GameConfig(west=args.west, east=args.east, seconds=args.seconds, seed=args.seed)
