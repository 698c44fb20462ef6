"""Options shared by the subcommands that play games (play, record, ...)."""

from __future__ import annotations

import argparse

from soccerlog.game import MAX_GAME_SECONDS, GameConfig, check_game_values
from soccerlog.teams import make_team, team_names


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
