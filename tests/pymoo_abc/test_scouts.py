"""The scout phase: the classic uniform scouts and, while nothing feasible has been found, the
restarts from the least infeasible solution (``infeasible_limit``)."""

import numpy as np
import pytest
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC


def _scout_batches(problem, n_eval, **kw):
    """Run ask/tell; for each scout batch: (X asked, archive X before, feasible, trials)."""
    algo = AMOABC(n_sources=10, **kw)
    algo.setup(problem, termination=("n_eval", n_eval), seed=1)
    batches = []
    while algo.has_next():
        pop = algo.ask()
        if algo.phase == "scout":
            arch = algo.pareto_archive
            batches.append(
                (pop.get("X"), arch.X.copy(), arch.feasible, algo.trials[algo._parents].copy())
            )
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    return batches


def test_while_nothing_is_feasible_scouts_restart_from_the_least_infeasible_solution():
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)  # infeasible for thousands of evaluations
    batches = _scout_batches(problem, 1500, limit=10**6)
    assert batches, "no scout fired: the restarts did not replace the classic limit"
    for X, A, feasible, trials in batches:
        assert not feasible and len(A) == 1
        assert (trials >= 10).all()  # the default infeasible_limit, not limit
        redrawn = (X != A[0]).sum(axis=1)
        assert (redrawn >= 1).all()  # one variable at least, the others the archived point's
        assert ((X >= problem.xl) & (X <= problem.xu)).all()
    share = np.mean(np.concatenate([(X != A[0]).sum(axis=1) for X, A, *_ in batches]))
    assert share < 3  # dim_rate 0.1 of 7 variables: about 1.6 redrawn


def test_infeasible_limit_none_keeps_the_classic_limit():
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)
    assert _scout_batches(problem, 1500, limit=10**6, infeasible_limit=None) == []
    batches = _scout_batches(problem, 1500, limit=12, infeasible_limit=None)
    assert batches and all((trials > 12).all() for *_, trials in batches)
    for X, A, _, _ in batches:  # uniform points: every variable differs from the archive's
        assert (X != A[0]).all()


def test_once_feasible_the_scouts_are_uniform_points():
    batches = _scout_batches(get_problem("zdt1"), 600, limit=5)
    assert batches
    for X, A, feasible, trials in batches:
        assert feasible and (trials > 5).all()
        assert not (X[:, None, :] == A[None, :, :]).any()


@pytest.mark.parametrize("name", ["zdt1", "bnh"])
def test_problems_feasible_from_the_start_are_not_affected(name):
    """Draw for draw: ZDT1 is unconstrained, BNH's first sample already holds feasible points."""
    runs = [
        minimize(get_problem(name), AMOABC(limit=5, infeasible_limit=v), ("n_eval", 1500), seed=3)
        for v in (None, 10, 1)
    ]
    for res in runs[1:]:
        np.testing.assert_array_equal(res.F, runs[0].F)


def test_restarts_are_reproducible():
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)
    a, b = (
        minimize(problem, AMOABC(infeasible_limit=5), ("n_eval", 2000), seed=7) for _ in range(2)
    )
    np.testing.assert_array_equal(a.algorithm.pareto_archive.F, b.algorithm.pareto_archive.F)


@pytest.mark.parametrize("value", [0, -3, 2.5, True, "10", float("nan")])
def test_bad_infeasible_limit_is_named(value):
    with pytest.raises(ValueError, match="infeasible_limit must be an integer >= 1"):
        AMOABC(infeasible_limit=value)
