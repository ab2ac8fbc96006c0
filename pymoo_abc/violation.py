"""Objectives and constraint violations of an evaluated population, as arrays, in one pass.

``Population.get("CV")`` computes each individual's violation lazily, one Python call per
individual (pymoo's :func:`pymoo.core.individual.calc_cv`); over a run that is a large share of
the bookkeeping. :func:`violation` computes the same numbers for the whole batch with numpy,
from ``G`` and ``H``, with pymoo's default rule (``Individual.default_config()``):

.. math:: CV = \\sum_j \\max(0, g_j) + \\sum_k \\max(0, |h_k| - 10^{-4})

and an unconstrained problem costs nothing (``CV = 0``). The result is clipped at 0, as the
algorithm only needs "how infeasible" (``0`` is feasible).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.individual import Individual
from pymoo.core.population import Population

_CONFIG = Individual.default_config()
_EPS_IEQ = float(_CONFIG["cv_ieq"]["eps"])
_EPS_EQ = float(_CONFIG["cv_eq"]["eps"])


def _part(C: Any, n: int, eps: float, absolute: bool) -> np.ndarray | float:
    if C is None:
        return 0.0
    C = np.asarray(C, dtype=float).reshape(n, -1)
    if C.shape[1] == 0:
        return 0.0
    if absolute:
        C = np.abs(C)
    return np.maximum(0.0, C - eps).sum(axis=1)


def violation(G: Any, H: Any, n: int) -> np.ndarray:
    """Constraint violation per row, pymoo's default rule (see the module docstring).

    Parameters
    ----------
    G, H : array_like or None, shape (n, n_ieq) / (n, n_eq)
        Inequality (``g <= 0``) and equality (``h = 0``) constraint values.
    n : int
        Number of rows.

    Returns
    -------
    ndarray, shape (n,)
        Non-negative violations, ``0`` where feasible.
    """
    cv = np.zeros(n) + _part(G, n, _EPS_IEQ, False) + _part(H, n, _EPS_EQ, True)
    return np.maximum(cv, 0.0)


def evaluated_arrays(
    problem: Any, pop: Population, X: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``X``, ``F`` and the 1-D violation of the evaluated ``pop``.

    Parameters
    ----------
    problem : pymoo Problem
        Tells whether there are constraints to read (``n_ieq_constr``, ``n_eq_constr``).
    pop : Population
        Evaluated individuals.
    X : ndarray, optional
        The variables of ``pop`` when the caller built it from them (saves reading them back).
    """
    constrained = problem.n_ieq_constr + problem.n_eq_constr > 0
    keys = ("F", "G", "H") if constrained else ("F",)
    if X is None:
        keys = ("X", *keys)
    values = pop.get(*keys)
    values = values if isinstance(values, tuple) else (values,)
    if X is None:
        X, values = values[0], values[1:]
    F = values[0]
    CV = violation(values[1], values[2], len(pop)) if constrained else np.zeros(len(pop))
    return X, F, CV
