"""The one exception type for bad user input; the CLI turns it into a one-line message and exit code 2."""


class UserError(Exception):
    """Bad input or usage: a message fit to print as it is, with no traceback.

    >>> raise UserError("unknown team 'foo'; known: basic, brian, null")
    Traceback (most recent call last):
    ...
    soccerlog.errors.UserError: unknown team 'foo'; known: basic, brian, null
    """
