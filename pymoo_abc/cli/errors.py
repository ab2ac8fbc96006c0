"""The one exception type the command turns into a clean error message."""

from __future__ import annotations


class CliError(Exception):
    """A user error: printed as one line on stderr, exit status 2, never a traceback."""
