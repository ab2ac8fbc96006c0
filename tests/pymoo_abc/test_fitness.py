"""Eq. 5 fitness, Eq. 7 roulette, the Pareto-mode rank fitness and the weighted-mode fitness."""

import numpy as np
import pytest

from pymoo_abc.fitness import (
    abc_fitness,
    pareto_fitness,
    pareto_rank,
    roulette,
    weighted_fitness,
)


def test_eq5():
    assert np.allclose(abc_fitness([0.0, 1.0, 3.0, -2.0]), [1.0, 0.5, 0.25, 3.0])


def test_roulette_matches_eq7():
    fit = np.array([1.0, 2.0, 0.0, 7.0])
    draws = roulette(fit, 100_000, np.random.default_rng(1))
    freq = np.bincount(draws, minlength=4) / len(draws)
    assert np.allclose(freq, fit / fit.sum(), atol=0.01)
    assert freq[2] == 0


def test_roulette_rejects_bad_fitness():
    with pytest.raises(ValueError, match="fitness"):
        roulette(np.array([1.0, -1.0]), 3, np.random.default_rng(0))


def test_pareto_rank_constraint_domination():
    F = np.array([[0, 1], [1, 0], [1, 1], [2, 2], [0, 0], [5, 5]], dtype=float)
    CV = np.array([0, 0, 0, 0, 0.5, 0.1])
    assert pareto_rank(F, CV).tolist() == [0, 0, 1, 2, 4, 3]
    fit = pareto_fitness(F, CV)
    assert np.allclose(fit, 1 / (1 + np.array([0, 0, 1, 2, 4, 3])))


def test_weighted_fitness_infeasible_below_feasible():
    cost = np.array([0.0, 3.0, -1.0, 0.0])
    CV = np.array([0.0, 0.0, 1.0, 2.0])
    fit = weighted_fitness(cost, CV)
    assert np.allclose(fit[:2], [1.0, 0.25])  # Eq. 5
    assert fit[2] < fit[1] and fit[3] < fit[2]
    assert np.all(weighted_fitness(np.zeros(2), np.array([1.0, 2.0])) > 0)


@pytest.mark.parametrize("seed", range(20))
def test_pareto_rank_is_the_front_index_of_pymoos_sorting(seed):
    # a coarse grid: duplicates and ties; infeasible rows ranked after every front
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(1, 40)), int(rng.integers(1, 4))
    F = rng.integers(0, 4, size=(n, m)).astype(float)
    CV = np.where(rng.random(n) < 0.3, rng.integers(1, 3, size=n), 0).astype(float)
    feas = np.flatnonzero(CV <= 0)
    want = np.empty(n, dtype=int)
    fronts = NonDominatedSorting().do(F[feas]) if len(feas) else []
    for k, front in enumerate(fronts):
        want[feas[front]] = k
    infeas = np.flatnonzero(CV > 0)
    want[infeas] = len(fronts) + np.unique(CV[infeas], return_inverse=True)[1]
    assert np.array_equal(pareto_rank(F, CV), want)
