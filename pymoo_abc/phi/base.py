"""The interface shared by every coefficient rule of the search equation.

A rule draws the coefficients ``phi_ij`` of Eq. 6, ``v_ij = x_ij + phi_ij (x_ij - x_kj)``, for
one batch of moves. It is called as ``rule(algorithm, shape)`` and returns an array broadcastable to
``shape`` (``(n_moves, n_var)``); all randomness comes from ``algorithm.random_state``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np


class PhiRule:
    """Base class of the coefficient rules of the search equation.

    Subclasses implement :meth:`__call__`; :meth:`setup` is called once per run (from
    ``AMOABC._setup``) and may raise ``ValueError`` when the run cannot support the rule.
    """

    #: short name used by ``AMOABC(phi=...)``
    name: str = "rule"
    #: whether the rule reads ``algorithm.fitness`` (then it is refreshed before every batch)
    needs_fitness: bool = False

    def setup(self, algorithm: Any) -> None:
        """Prepare the rule for a run of ``algorithm`` (default: nothing to do)."""

    def __call__(self, algorithm: Any, shape: tuple[int, int]) -> np.ndarray:
        """Return the coefficients for ``shape = (n_moves, n_var)`` moves."""
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class CallablePhi(PhiRule):
    """Wrap a plain function ``func(algorithm, shape) -> array`` as a rule.

    Parameters
    ----------
    func : callable
        Called with the running algorithm and the shape ``(n_moves, n_var)``; must return finite
        values broadcastable to that shape. ``algorithm.fitness`` holds the sources' current
        fitness (:mod:`pymoo_abc.fitness`), ``algorithm.n_iter`` the cycle.
    """

    name = "callable"
    needs_fitness = True  # the function may read ``algorithm.fitness``

    def __init__(self, func: Callable[[Any, tuple[int, int]], Any]) -> None:
        self.func = func

    def __call__(self, algorithm: Any, shape: tuple[int, int]) -> np.ndarray:
        out = np.asarray(self.func(algorithm, shape), dtype=float)
        try:
            out = np.broadcast_to(out, shape)
        except ValueError as err:
            raise ValueError(
                f"phi: the callable returned shape {out.shape}, not broadcastable to {shape}"
            ) from err
        if not np.all(np.isfinite(out)):
            raise ValueError("phi: the callable returned non-finite coefficients")
        return out

    def __repr__(self) -> str:
        return f"CallablePhi({self.func!r})"
