"""Fitness of the food sources and the onlookers' roulette.

The fitness is Eq. 5 of the paper and the roulette Eq. 7.

Weighted-sum mode: the cost of a feasible source is Eq. 9's ``f = sum_m w_m f_m``; its fitness is
Eq. 5, ``1 / (1 + f)`` for ``f >= 0`` and ``1 + |f|`` otherwise. An infeasible source gets
``0.5 * min_feasible_fitness / (1 + r)``, ``r`` its rank (0, 1, ...) by constraint violation
among the infeasible ones, so every feasible source is more attractive than every infeasible one
(``min_feasible_fitness`` is 1 when no source is feasible).

Pareto mode: the cost of a source is its constraint-domination rank inside the colony (0 for the
non-dominated feasible sources, 1 for the next front, ...; the infeasible ones come after all
feasible fronts, ordered by constraint violation), and the fitness is Eq. 5 of that rank,
``1 / (1 + rank)``. It is scale-free, cheap (one non-dominated sort of ``n_sources`` points) and
sends more onlookers to the colony's current front.

A source with a NaN or infinite objective or violation is invalid
(:func:`pymoo_abc.violation.mark_invalid`): it counts as the most infeasible of all and gets the
lowest fitness in both modes.
"""

from __future__ import annotations

import moocore
import numpy as np

from pymoo_abc.violation import mark_invalid


def abc_fitness(cost: np.ndarray) -> np.ndarray:
    """``1 / (1 + f)`` if ``f >= 0`` else ``1 + |f|``, element-wise: Eq. 5 of the paper."""
    cost = np.asarray(cost, dtype=float)
    return np.where(cost >= 0, 1.0 / (1.0 + np.abs(cost)), 1.0 + np.abs(cost))


def _cv_rank(CV: np.ndarray) -> np.ndarray:
    """Dense rank (0, 1, ...) of constraint violations, equal values sharing a rank."""
    _, inverse = np.unique(CV, return_inverse=True)
    return inverse.ravel()


def weighted_fitness(cost: np.ndarray, CV: np.ndarray) -> np.ndarray:
    """Fitness in the weighted-sum mode (see the module docstring)."""
    cost, CV = mark_invalid(np.reshape(cost, (-1, 1)), CV)
    cost = cost[:, 0]
    feas = CV <= 0
    fit = np.empty(len(cost))
    fit[feas] = abc_fitness(cost[feas])
    if np.any(~feas):
        floor = fit[feas].min() if np.any(feas) else 1.0
        fit[~feas] = 0.5 * floor / (1.0 + _cv_rank(CV[~feas]))
    return fit


def pareto_rank(F: np.ndarray, CV: np.ndarray) -> np.ndarray:
    """Constraint-domination rank of each row (feasible fronts first, then by violation)."""
    F, CV = mark_invalid(F, CV)
    rank = np.empty(len(F), dtype=int)
    feas = np.flatnonzero(CV <= 0)
    n_fronts = 0
    if len(feas):
        # moocore's Pareto ranks: the fronts of pymoo's NonDominatedSorting (which calls it),
        # without building them
        ranks = moocore.pareto_rank(F[feas])
        rank[feas] = ranks
        n_fronts = int(ranks.max()) + 1
    infeas = np.flatnonzero(CV > 0)
    if len(infeas):
        rank[infeas] = n_fronts + _cv_rank(CV[infeas])
    return rank


def pareto_fitness(F: np.ndarray, CV: np.ndarray) -> np.ndarray:
    """Fitness in the Pareto mode: Eq. 5 applied to the constraint-domination rank."""
    return abc_fitness(pareto_rank(F, CV))


def roulette(fitness: np.ndarray, n: int, random_state: np.random.Generator) -> np.ndarray:
    """Draw ``n`` source indices with probability ``p_i = fit_i / sum_j fit_j`` (Eq. 7).

    Parameters
    ----------
    fitness : ndarray, shape (n_sources,)
        Positive fitness values.
    n : int
        Number of onlookers.
    random_state : numpy.random.Generator
        Source of randomness.

    Returns
    -------
    ndarray of int, shape (n,)
    """
    fitness = np.ravel(fitness).astype(float)
    if len(fitness) == 0 or not np.isfinite(fitness).all() or (fitness < 0).any():
        raise ValueError("fitness: roulette needs finite, non-negative fitness values")
    cum = np.cumsum(fitness)
    if cum[-1] <= 0:
        return random_state.integers(0, len(fitness), size=n)
    idx = np.searchsorted(cum, random_state.random(n) * cum[-1], side="right")
    return np.minimum(idx, len(fitness) - 1)
