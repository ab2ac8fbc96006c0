"""Objectives and constraint violations of an evaluated population, as arrays, in one pass.

``Population.get("CV")`` computes each individual's violation lazily, one Python call per
individual (pymoo's :func:`pymoo.core.individual.calc_cv`); over a run that is a large share of
the bookkeeping. :func:`violation` computes the same numbers for the whole batch with numpy,
from ``G`` and ``H``, with pymoo's default rule (``Individual.default_config()``):

.. math:: CV = \\sum_j \\max(0, g_j) + \\sum_k \\max(0, |h_k| - 10^{-4})

and an unconstrained problem costs nothing (``CV = 0``). The result is clipped at 0, as the
algorithm only needs "how infeasible" (``0`` is feasible).

**Invalid evaluations.** A row with a NaN or infinite objective or constraint value (``-inf``
included: an objective that is "too good to be true" is not a result) is *invalid*: its
violation is ``+inf``, the worst possible, and its objective row is NaN in the arrays the
algorithm works on (:func:`mark_invalid`). Greedy selection, fitness and the archive then treat
it as worse than every valid solution, and the archive never holds it. ``AMOABC`` counts these
evaluations and warns once per run with a :class:`NonFiniteWarning`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.individual import Individual
from pymoo.core.population import Population

_CONFIG = Individual.default_config()
_EPS_IEQ = float(_CONFIG["cv_ieq"]["eps"])
_EPS_EQ = float(_CONFIG["cv_eq"]["eps"])


class NonFiniteWarning(RuntimeWarning):
    """Evaluations gave NaN or infinite objectives or constraints (treated as invalid)."""


def _nonfinite_rows(C: Any, n: int) -> np.ndarray:
    if C is None or n == 0:
        return np.zeros(n, dtype=bool)
    C = np.asarray(C, dtype=float).reshape(n, -1)
    return ~np.isfinite(C).all(axis=1)


def mark_invalid(F: Any, CV: Any) -> tuple[np.ndarray, np.ndarray]:
    """Objectives and violations with every invalid row marked (see the module docstring).

    Parameters
    ----------
    F : array_like, shape (n, n_obj)
        Objective vectors.
    CV : array_like, shape (n,)
        Constraint violations (``<= 0`` is feasible); NaN counts as invalid.

    Returns
    -------
    F, CV : ndarray
        Copies (only when something is invalid) in which each row with a non-finite objective
        or violation has ``CV = inf`` and an all-NaN objective row. Valid rows are unchanged.

    Examples
    --------
    >>> F, CV = mark_invalid([[1.0, 2.0], [np.nan, 0.0], [-np.inf, 1.0]], [0.0, 0.0, 0.5])
    >>> CV.tolist()
    [0.0, inf, inf]
    >>> bool(np.isnan(F[1:]).all()), F[0].tolist()
    (True, [1.0, 2.0])
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    CV = np.ravel(np.asarray(CV, dtype=float))
    if np.isfinite(F).all() and np.isfinite(CV).all():  # the usual case, in two passes
        return F, CV
    bad = ~np.isfinite(F).all(axis=1) | ~np.isfinite(CV)
    F, CV = F.copy(), CV.copy()
    F[bad] = np.nan
    CV[bad] = np.inf
    return F, CV


def n_invalid(CV: np.ndarray) -> int:
    """How many rows :func:`mark_invalid` marked (``CV = +inf``)."""
    return int(np.count_nonzero(np.isposinf(CV)))


def _part(C: Any, n: int, eps: float, absolute: bool) -> np.ndarray | float:
    if C is None or n == 0:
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


def population_arrays(pop: Population) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``X``, ``F`` and the 1-D violation of ``pop`` from pymoo's own ``CV``, invalid rows marked.

    For callers without a problem at hand (the functional archive); a row whose ``F``, ``CV``,
    ``G`` or ``H`` is not all finite gets ``CV = inf`` and a NaN objective row.
    """
    X, F, CV, feas, G, H = pop.get("X", "F", "CV", "feas", "G", "H")
    n = len(pop)
    CV = np.where(np.ravel(feas), 0.0, np.asarray(CV, dtype=float).reshape(n, -1)[:, 0])
    CV[_nonfinite_rows(G, n) | _nonfinite_rows(H, n)] = np.inf
    F, CV = mark_invalid(np.asarray(F, dtype=float).reshape(n, -1), CV)
    return np.asarray(X).reshape(n, -1), F, CV


def evaluated_arrays(
    problem: Any, pop: Population, X: np.ndarray | None = None, with_G: bool = False
) -> tuple[np.ndarray, ...]:
    """``X``, ``F`` and the 1-D violation of the evaluated ``pop``, invalid rows marked.

    A row whose objectives or constraint values (``G``, ``H``) are not all finite gets
    ``CV = inf`` and a NaN objective row (:func:`mark_invalid`).

    Parameters
    ----------
    problem : pymoo Problem
        Tells whether there are constraints to read (``n_ieq_constr``, ``n_eq_constr``).
    pop : Population
        Evaluated individuals.
    X : ndarray, optional
        The variables of ``pop`` when the caller built it from them (saves reading them back).
    with_G : bool
        Also return the inequality constraint values, shape ``(n, n_ieq)`` as evaluated (read
        in the same pass over the individuals: pymoo's ``Population.get`` loops over them).
    """
    constrained = problem.n_ieq_constr + problem.n_eq_constr > 0
    keys = ("F", "G", "H") if constrained else ("F",)
    if X is None:
        keys = ("X", *keys)
    values = pop.get(*keys)
    values = values if isinstance(values, tuple) else (values,)
    if X is None:
        X, values = values[0], values[1:]
    n = len(pop)
    F = np.asarray(values[0], dtype=float).reshape(n, -1 if n else problem.n_obj)
    if constrained:
        G, H = values[1], values[2]
        with np.errstate(invalid="ignore"):
            CV = violation(G, H, n)
        CV[_nonfinite_rows(G, n) | _nonfinite_rows(H, n)] = np.inf
    else:
        CV = np.zeros(n)
    F, CV = mark_invalid(F, CV)
    if with_G:
        G = values[1] if constrained else np.zeros((n, 0))
        return X, F, CV, np.asarray(G, dtype=float).reshape(n, problem.n_ieq_constr)
    return X, F, CV
