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


def check_team(name: str) -> None:
    """An unknown team name is a UserError listing the known ones."""
    make_team(name)


def check_game_length(seconds: float, option: str = "--seconds") -> None:
    if not math.isfinite(seconds) or seconds <= 0:
        raise UserError(f"{option} must be a positive number, got {seconds}")


def check_seed(seed: int, option: str = "--seed") -> None:
    if seed < 0:
        raise UserError(f"{option} must be >= 0, got {seed}")


def game_config_from(args: argparse.Namespace) -> GameConfig:
    """A GameConfig from the shared options, checked (unknown teams, bad lengths are UserErrors)."""
    for name in (args.west, args.east):
        check_team(name)
    check_game_length(args.seconds)
    check_seed(args.seed)
    return GameConfig(west=args.west, east=args.east, seconds=args.seconds, seed=args.seed)
