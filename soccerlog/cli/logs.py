"""What the subcommands that read logs share: opening one, and reporting the reader's warnings."""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

import recorder
from soccerlog.errors import UserError


def open_log(path: str | os.PathLike[str]) -> recorder.Log:
    """recorder.open, with a log that cannot be read at all as a UserError (one line, exit code 2)."""
    try:
        return recorder.open(path)
    except recorder.LogError as exc:
        raise UserError(str(exc)) from None


@contextmanager
def warnings_reported(command: str) -> Iterator[list[warnings.WarningMessage]]:
    """Collect the warnings of a block (the reader warns when it reads damaged data) and print each distinct
    one on stderr at the end, as "note" (absent channels) or "warning" (damage)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield caught
        finally:
            seen = set()
            for w in caught:
                message = str(w.message)
                if message not in seen:
                    seen.add(message)
                    kind = "note" if issubclass(w.category, recorder.MissingChannelWarning) else "warning"
                    print(f"soccerlog {command}: {kind}: {message}", file=sys.stderr)
