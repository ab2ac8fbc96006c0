"""The one exception type the command turns into a clean error message."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


class CliError(Exception):
    """A user error: printed as one line on stderr, exit status 2, never a traceback."""


def checked(check: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``check(*args, **kwargs)`` (a :mod:`pymoo_abc.validation` check) with its
    ``ValueError`` turned into a :class:`CliError`."""
    try:
        return check(*args, **kwargs)
    except ValueError as exc:
        raise CliError(str(exc)) from None
