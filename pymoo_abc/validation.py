"""Argument checks shared by the ``pymoo_abc`` package: one wording, raised early.

Every check names the argument, says what was expected and echoes what was given, e.g.
``n_waypoints must be an integer >= 1, got 3.0``. Booleans are never numbers here, and integral
floats (``3.0``) are not integers: an integer argument takes ``int`` or ``numpy.integer``.

``problems.validation`` holds the same checks: ``problems`` never imports ``pymoo_abc``,
and the core of ``pymoo_abc`` depends on numpy and pymoo only, so neither can use the other's.
"""

from __future__ import annotations

from collections.abc import Iterable
from numbers import Integral, Real
from typing import Any

import numpy as np

__all__ = ["check_bool", "check_choice", "check_int", "check_number"]


def _interval(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    parts = []
    if low is not None:
        parts.append(f"{'>' if low_open else '>='} {low:g}")
    if high is not None:
        parts.append(f"{'<' if high_open else '<='} {high:g}")
    return " and ".join(parts)


def check_int(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """Return ``value`` as an ``int`` in ``[low, high]``, or raise ``ValueError`` naming ``name``.

    Examples
    --------
    >>> check_int("n_waypoints", 3, low=1)
    3
    >>> check_int("n_waypoints", 3.0, low=1)
    Traceback (most recent call last):
    ...
    ValueError: n_waypoints must be an integer >= 1, got 3.0
    """
    bound = _interval(low, high, False, False)
    want = f"an integer {bound}".rstrip()
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Integral):
        raise ValueError(f"{name} must be {want}, got {value!r}")
    out = int(value)
    if (low is not None and out < low) or (high is not None and out > high):
        raise ValueError(f"{name} must be {want}, got {out}")
    return out


def check_number(
    name: str,
    value: Any,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a finite ``float`` within the bounds, or raise ``ValueError``.

    ``low_open``/``high_open`` exclude the bound itself.

    Examples
    --------
    >>> check_number("sigma", 0.5, low=0, low_open=True)
    0.5
    >>> check_number("sigma", float("nan"), low=0)
    Traceback (most recent call last):
    ...
    ValueError: sigma must be a finite number >= 0, got nan
    """
    bound = _interval(low, high, low_open, high_open)
    want = f"a finite number {bound}".rstrip()
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        raise ValueError(f"{name} must be {want}, got {value!r}")
    out = float(value)
    bad = not np.isfinite(out)
    if low is not None:
        bad |= out <= low if low_open else out < low
    if high is not None:
        bad |= out >= high if high_open else out > high
    if bad:
        raise ValueError(f"{name} must be {want}, got {out!r}")
    return out


def check_bool(name: str, value: Any) -> bool:
    """Return ``value`` as a ``bool`` (``True``/``False`` or ``numpy.bool_`` only), else raise.

    Examples
    --------
    >>> check_bool("waggle", "yes")
    Traceback (most recent call last):
    ...
    ValueError: waggle must be True or False, got 'yes'
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_choice(name: str, value: Any, choices: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``choices``, else raise ``ValueError`` listing them.

    Examples
    --------
    >>> check_choice("timing", "waits", ("none", "departure", "waits"))
    'waits'
    """
    options = tuple(choices)
    if not isinstance(value, str) or value not in options:
        listed = ", ".join(repr(c) for c in options)
        raise ValueError(f"{name} must be one of {listed}, got {value!r}")
    return value
