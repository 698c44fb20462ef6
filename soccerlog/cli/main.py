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
import os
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
    """argparse with usage errors on one line (no usage block: it points to --help) and exit code 2, for
    the main parser and every subcommand's."""

    def error(self, message: str) -> None:  # type: ignore[override]
        text = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {text} (see `{self.prog} --help`)\n")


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
    args, extra = parser.parse_known_args(argv)
    if extra:  # named by the subcommand they were given to (argparse names the main parser)
        prog = f"soccerlog {args.command}" if getattr(args, "command", None) else "soccerlog"
        parser.exit(2, f"{prog}: error: unrecognized arguments: {' '.join(extra)} (see `{prog} --help`)\n")
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    with warnings.catch_warnings():
        warnings.showwarning = one_line_warnings(args.command)
        return _run(args)


def _stdout_closed() -> bool:
    """Whether standard output is a pipe or socket whose reader has gone (``soccerlog info | head -1``)."""
    try:
        import select

        poll = select.poll()
        poll.register(sys.stdout.fileno(), select.POLLOUT)
        return any(ev & (select.POLLERR | select.POLLHUP) for _, ev in poll.poll(0))
    except (AttributeError, OSError, ValueError):  # no poll (Windows), no real stdout (a test's capture)
        return False


def _quiet_stdout() -> None:
    """Point standard output at /dev/null, so that the interpreter's flush at exit does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (AttributeError, OSError, ValueError):
        pass


def _run(args: argparse.Namespace) -> int:
    try:
        code = int(args.func(args) or 0)
        sys.stdout.flush()  # here, so that a reader that went away is seen here and not at exit
        return code
    except BrokenPipeError as exc:
        if _stdout_closed():
            _quiet_stdout()  # the reader of our output has all it wanted (`| head`): not an error
            return 0
        print(f"soccerlog {args.command}: error: {exc}", file=sys.stderr)  # another pipe: a machine failure
        return 1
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
