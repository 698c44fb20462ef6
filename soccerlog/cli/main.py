"""The `soccerlog` entry point: a thin dispatcher over one small module per subcommand.

Each subcommand module exposes ``register(subparsers)`` which adds its parser and sets
``func`` (a callable taking the parsed namespace and returning an exit code).

Exit codes, the same for every command (README, "Exit codes"):

- 0: done.
- 2: bad input or usage (``UserError``, argparse): a one-line error, found before the work starts
  (outputs are checked first too), and ``--strict`` on a damaged log.
- 1: a failure of the machine during the work (``OSError``: a full disk, a writer process that died).
- 130: interrupted (Ctrl-C, SIGTERM where the command handles it); what was finished is kept.

Every warning, ours or a library's, reaches stderr as one line: ``soccerlog CMD: warning: message``.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import TextIO

from soccerlog import __version__
from soccerlog.errors import UserError

# One entry per subcommand module in soccerlog/cli/, in the order `--help` lists them.
COMMANDS: tuple[str, ...] = (
    "play",
    "record",
    "rescore",
    "tournament",
    "train",
    "evaluate",
    "learn",
    "evolve",
    "reproduce",
    "info",
    "export",
    "index",
    "recover",
    "view",
    "report",
)


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors on one line and exit code 2 (argparse's own convention)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="soccerlog",
        description="Record, replay, rescore and analyse simulated SoccerBots games.",
    )
    parser.add_argument("--version", action="version", version=f"soccerlog {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"soccerlog.cli.{name}").register(sub)
    return parser


def one_line_warnings(command: str) -> Callable[..., None]:
    """A ``warnings.showwarning`` that prints ``soccerlog CMD: warning: message`` (no source line or path)."""

    def show(
        message: Warning | str,
        category: type[Warning],
        filename: str,
        lineno: int,
        file: TextIO | None = None,
        line: str | None = None,
    ) -> None:
        text = " ".join(str(message).split())
        print(f"soccerlog {command}: warning: {text}", file=file or sys.stderr)

    return show


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    with warnings.catch_warnings():
        warnings.showwarning = one_line_warnings(args.command)
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.func(args) or 0)
    except UserError as exc:
        print(f"soccerlog {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # the machine's side: a full disk, a vanished folder, a failed writer process
        print(f"soccerlog {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"soccerlog {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
