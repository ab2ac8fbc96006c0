"""The batch violation equals pymoo's per-individual ``CV`` (default rule)."""

import numpy as np
import pytest
from pymoo.core.evaluator import Evaluator
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.problems import get_problem

from pymoo_abc.violation import evaluated_arrays, violation


class Mixed(Problem):
    """Inequality and equality constraints, many of them, some satisfied exactly."""

    def __init__(self):
        super().__init__(n_var=3, n_obj=2, n_ieq_constr=11, n_eq_constr=2, xl=-1.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x.sum(axis=1), (x**2).sum(axis=1)])
        g = np.repeat(x, 4, axis=1)[:, :11] * np.linspace(-1, 1, 11)
        out["G"] = np.round(g, 1)  # exact zeros and ties
        out["H"] = np.column_stack([x[:, 0] - x[:, 1], np.round(x[:, 2], 1) * 1e-4])


@pytest.mark.parametrize("name", ["zdt1", "bnh", "tnk", "mixed"])
def test_matches_pymoo_cv(name):
    problem = Mixed() if name == "mixed" else get_problem(name)
    X = np.random.default_rng(1).uniform(problem.xl, problem.xu, (300, problem.n_var))
    pop = Evaluator().eval(problem, Population.new(X=X))
    X_got, F, CV = evaluated_arrays(problem, pop)
    assert np.array_equal(X_got, X)
    assert np.array_equal(F, pop.get("F"))
    assert np.array_equal(CV, np.maximum(pop.get("CV")[:, 0], 0.0))
    _, _, CV2 = evaluated_arrays(problem, pop, X)
    assert np.array_equal(CV2, CV)
    *same, G = evaluated_arrays(problem, pop, X, with_G=True)
    assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(same, (X, F, CV), strict=True))
    expected = pop.get("G") if problem.n_ieq_constr else np.zeros((300, 0))
    assert G.shape == (300, problem.n_ieq_constr) and np.array_equal(G, expected)


def test_violation_without_constraints_is_zero():
    assert np.array_equal(violation(None, np.empty((4, 0)), 4), np.zeros(4))
