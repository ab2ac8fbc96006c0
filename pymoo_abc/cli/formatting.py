"""Numbers in the command's tables: one formatter, one word for "no value"."""

from __future__ import annotations

import math

#: What the benchmark tables show for an undefined value (no analytic front, no run, ...).
NA = "n/a"
#: What the reproduce report shows for an undefined value.
DASH = "—"


def fmt(value: float | None, spec: str | None = None, na: str = NA) -> str:
    """``format(value, spec)``, or ``na`` for None, NaN and infinities.

    Without ``spec``: 4 decimals, in exponent notation below ``1e-3`` and from ``1e5``.

    Examples
    --------
    >>> fmt(0.5), fmt(123456.0), fmt(float("nan")), fmt(2.0, ".1f"), fmt(None, ".3f", na="-")
    ('0.5000', '1.2346e+05', 'n/a', '2.0', '-')
    """
    if value is None or not math.isfinite(value):
        return na
    if spec is None:
        small_or_large = value != 0 and (abs(value) >= 1e5 or abs(value) < 1e-3)
        spec = ".4e" if small_or_large else ".4f"
    return format(value, spec)
