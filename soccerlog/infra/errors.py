"""The one exception type for bad user input; the CLI turns it into a one-line message and exit code 2."""

#: How much of a bad value an error message echoes (a long array would make a megabyte "line").
ECHO_CHARS = 40


def cut(text: str, limit: int = ECHO_CHARS) -> str:
    """``text`` cut to ``limit`` characters, ``...`` marking a cut, for error messages.

    >>> cut("[" + "1, " * 30 + "1]")
    '[1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, ...'
    """
    return text if len(text) <= limit else text[:limit] + "..."


class UserError(Exception):
    """Bad input or usage: a message fit to print as it is, with no traceback.

    >>> raise UserError("unknown team 'foo'; known: basic, brian, null")
    Traceback (most recent call last):
    ...
    soccerlog.infra.errors.UserError: unknown team 'foo'; known: basic, brian, null
    """
