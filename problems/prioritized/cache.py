"""The last few prioritized plans, so that sampling again does not plan again."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterable

from .plan import Plan

__all__ = ["PLANS_KEPT", "cached_plan", "clear_plans", "store_plans"]

#: Plans kept, least recently used dropped first.
PLANS_KEPT = 8
_PLANS: OrderedDict[Hashable, Plan] = OrderedDict()


def cached_plan(key: Hashable, make: Callable[[], Plan]) -> Plan:
    """The plan stored under ``key``, else ``make()`` stored under it.

    :class:`~problems.prioritized.PrioritizedSampling` keys its plans by the arena and the
    planning options.

    Examples
    --------
    >>> calls = []
    >>> def make():
    ...     calls.append(1)
    ...     return "a plan"
    >>> cached_plan(("doctest", 1), make), cached_plan(("doctest", 1), make), len(calls)
    ('a plan', 'a plan', 1)
    >>> clear_plans()
    """
    plan = _PLANS.get(key)
    if plan is None:
        plan = make()
        _PLANS[key] = plan
        while len(_PLANS) > PLANS_KEPT:
            _PLANS.popitem(last=False)
    _PLANS.move_to_end(key)
    return plan


def clear_plans() -> None:
    """Forget every stored plan."""
    _PLANS.clear()


def store_plans(entries: Iterable[tuple[Hashable, Plan]]) -> None:
    """Keep plans made elsewhere (another process) under their keys, as :func:`cached_plan` does.

    The entries come from :meth:`problems.PrioritizedSampling.plan_entries`; a key already
    stored keeps its plan.
    """
    for key, plan in entries:
        cached_plan(key, lambda plan=plan: plan)
