"""Coefficient rules for the ABC search equation, one module per rule.

The search equation is Eq. 6 of the paper; :data:`RULES` maps the names of ``AMOABC(phi=...)``
to the rules.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pymoo_abc.phi.abc import ClassicPhi
from pymoo_abc.phi.amoabc1 import AMOABC1Phi
from pymoo_abc.phi.amoabc2 import AMOABC2Phi
from pymoo_abc.phi.amoabc3 import AMOABC3Phi
from pymoo_abc.phi.base import CallablePhi, PhiRule

RULES: dict[str, type[PhiRule]] = {
    "abc": ClassicPhi,
    "amoabc1": AMOABC1Phi,
    "amoabc2": AMOABC2Phi,
    "amoabc3": AMOABC3Phi,
}


def get_phi(phi: str | PhiRule | Callable[..., Any]) -> PhiRule:
    """Resolve ``AMOABC(phi=...)`` into a rule object.

    Parameters
    ----------
    phi : str, PhiRule or callable
        A name from :data:`RULES`, a rule object, or ``func(algorithm, shape) -> array``.

    Returns
    -------
    PhiRule
        A fresh rule for names, the object itself for rules, a :class:`CallablePhi` otherwise.
    """
    if isinstance(phi, PhiRule):
        return phi
    if isinstance(phi, str):
        try:
            return RULES[phi.lower()]()
        except KeyError:
            raise ValueError(
                f"phi: unknown rule {phi!r}; expected one of {sorted(RULES)} or a callable"
            ) from None
    if callable(phi):
        return CallablePhi(phi)
    raise ValueError(f"phi: expected a rule name, a PhiRule or a callable, got {phi!r}")


__all__ = [
    "RULES",
    "AMOABC1Phi",
    "AMOABC2Phi",
    "AMOABC3Phi",
    "CallablePhi",
    "ClassicPhi",
    "PhiRule",
    "get_phi",
]
