"""What the subcommands that read logs share: opening one, reporting the reader's warnings, --strict."""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

import recorder
from soccerlog.infra.errors import UserError
from soccerlog.logs.kinds import NOT_GAMES, log_kind, require_game

__all__ = ["NOT_GAMES", "add_strict_option", "is_damage", "log_kind", "open_log", "require_game", "warnings_reported"]


def add_strict_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail (exit code 2, no output written) if the log is damaged or unfinished in any way; every "
        "chunk is checked first",
    )


def open_log(path: str | os.PathLike[str], *, strict: bool = False) -> recorder.Log:
    """recorder.open, with a log that cannot be read at all as a UserError (one line, exit code 2). With
    `strict`, every chunk and attachment is checked at once (`Log.verify`), so damage is known up front."""
    try:
        log = recorder.open(path)
    except recorder.LogError as exc:
        raise UserError(str(exc)) from None
    if strict:
        log.verify()
    return log


def is_damage(w: warnings.WarningMessage) -> bool:
    return issubclass(w.category, recorder.RecoveryWarning)


@contextmanager
def warnings_reported(command: str, *, strict: bool = False) -> Iterator[list[warnings.WarningMessage]]:
    """Collect the warnings of a block (the reader warns when it reads damaged data) and print each distinct
    one on stderr at the end, as one line: "note" (absent channels) or "warning" (damage, anything else).
    With `strict`, a block that warned of damage then raises a UserError (exit code 2)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield caught
        finally:
            seen = set()
            for w in caught:
                message = " ".join(str(w.message).split())
                if message not in seen:
                    seen.add(message)
                    kind = "note" if issubclass(w.category, recorder.MissingChannelWarning) else "warning"
                    print(f"soccerlog {command}: {kind}: {message}", file=sys.stderr)
    if strict and any(is_damage(w) for w in caught):
        raise UserError("the log is damaged or unfinished (see the warnings); --strict refuses it")
