"""Read the evaluation and generation limits out of any pymoo termination.

pymoo terminations nest (``DefaultTermination`` holds ``max_gen``/``max_evals``,
``TerminateIfAny``/``TerminationCollection`` hold lists, ``RobustTermination`` wraps one). The
limit of a tree is the one that is guaranteed to stop it: the smallest over "any" combinations,
the largest over ``TerminateIfAll``, and ``inf`` when there is none.
"""

from __future__ import annotations

import math
from typing import Any

from pymoo.core.termination import TerminateIfAll, Termination
from pymoo.termination.max_eval import MaximumFunctionCallTermination
from pymoo.termination.max_gen import MaximumGenerationTermination


def _children(term: Any) -> list[Termination]:
    kids: list[Termination] = []
    for value in vars(term).values():
        if isinstance(value, Termination):
            kids.append(value)
        elif isinstance(value, (list, tuple)):
            kids.extend(v for v in value if isinstance(v, Termination))
    # DefaultTermination lists its criteria twice (attributes and ``criteria``)
    unique: list[Termination] = []
    for kid in kids:
        if all(kid is not u for u in unique):
            unique.append(kid)
    return unique


def _limit(term: Any, leaf: type, attr: str) -> float:
    if term is None:
        return math.inf
    if isinstance(term, leaf):
        value = getattr(term, attr)
        return math.inf if value is None else float(value)
    kids = _children(term)
    if not kids:
        return math.inf
    limits = [_limit(k, leaf, attr) for k in kids]
    return max(limits) if isinstance(term, TerminateIfAll) else min(limits)


def max_evaluations(termination: Any) -> float:
    """Largest number of evaluations ``termination`` lets a run spend (``inf`` if unbounded)."""
    return _limit(termination, MaximumFunctionCallTermination, "n_max_evals")


def max_generations(termination: Any) -> float:
    """Largest generation (cycle) count ``termination`` allows (``inf`` if unbounded)."""
    return _limit(termination, MaximumGenerationTermination, "n_max_gen")
