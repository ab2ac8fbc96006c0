"""One batch per cycle (``one_batch``): employed and onlooker bees evaluated together, in order."""

import numpy as np
import pytest
from pymoo.core.evaluator import Evaluator
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.selection import occurrence_rank


@pytest.mark.parametrize("seed", range(5))
def test_occurrence_rank_counts_the_equal_entries_before(seed):
    idx = np.random.default_rng(seed).integers(0, 6, size=40)
    want = [int(np.sum(idx[:i] == v)) for i, v in enumerate(idx)]
    assert occurrence_rank(idx).tolist() == want


def test_occurrence_rank_of_nothing_and_of_distinct_entries():
    assert occurrence_rank(np.array([], dtype=int)).tolist() == []
    assert occurrence_rank(np.array([4, 0, 2])).tolist() == [0, 0, 0]


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_one_batch_must_be_a_bool(value):
    with pytest.raises(ValueError, match=f"one_batch must be True or False, got {value!r}"):
        AMOABC(one_batch=value)


class CountingEvaluator(Evaluator):
    """pymoo's evaluator, counting its calls."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.n_calls = 0

    def eval(self, problem, pop, **kwargs):
        self.n_calls += 1
        return super().eval(problem, pop, **kwargs)


@pytest.mark.parametrize("one_batch", [False, True])
def test_a_cycle_is_one_or_two_evaluator_calls(one_batch):
    evaluator = CountingEvaluator()
    algorithm = AMOABC(n_sources=10, n_scouts=0, one_batch=one_batch, evaluator=evaluator)
    res = minimize(get_problem("zdt1"), algorithm, ("n_eval", 40 + 20 * 30), seed=1)
    assert res.algorithm.evaluator.n_eval == 640
    calls_per_cycle = 1 if one_batch else 2
    assert res.algorithm.evaluator.n_calls == 1 + calls_per_cycle * 30


def test_same_seed_same_run_and_the_default_is_unchanged():
    problem = get_problem("zdt3")
    a = minimize(problem, AMOABC(one_batch=True), ("n_eval", 1500), seed=4)
    b = minimize(problem, AMOABC(one_batch=True), ("n_eval", 1500), seed=4)
    assert np.array_equal(a.F, b.F) and np.array_equal(a.X, b.X)
    c = minimize(problem, AMOABC(one_batch=False), ("n_eval", 1500), seed=4)
    assert not np.array_equal(a.F, c.F)


def test_candidates_of_one_source_meet_it_in_order():
    """The second candidate on a source faces the first one where that one replaced it."""
    problem = get_problem("zdt1")
    alg = AMOABC(n_sources=4, n_scouts=0, one_batch=True, reseed_after=None)
    alg.setup(problem, termination=("n_eval", 10_000), seed=1)
    alg.tell(infills=alg.evaluator.eval(problem, alg.ask()))  # the initial sample
    alg._F[:] = [[1.0, 1.0]] * 4
    alg._CV[:] = 0.0
    alg.trials[:] = 0
    # source 0: a better candidate, then one better than the source but not than that one;
    # source 2: a better candidate, then a better one still; source 1: one that fails
    parents = np.array([0, 2, 1, 0, 2])
    F = np.array([[0.5, 0.5], [0.5, 0.5], [2.0, 2.0], [0.7, 0.7], [0.2, 0.2]])
    X = np.random.default_rng(0).random((5, problem.n_var))
    off = alg.ask()[:5]  # any five individuals: only their slots are copied
    alg._greedy(parents, off, X, F, np.zeros(5))
    assert alg._F[:3].tolist() == [[0.5, 0.5], [1.0, 1.0], [0.2, 0.2]]
    assert np.array_equal(alg._X[0], X[0]) and np.array_equal(alg._X[2], X[4])
    assert alg.trials[:3].tolist() == [1, 1, 0]


@pytest.mark.parametrize("name", ["bnh", "tnk", "osy"])
def test_constrained_runs_stay_feasible_and_use_the_boundary_search(name):
    res = minimize(get_problem(name), AMOABC(one_batch=True), ("n_eval", 3000), seed=1)
    assert res.F is not None and len(res.F) > 0
    assert np.all(res.G <= 0)
    assert res.algorithm.n_boundary > 0
