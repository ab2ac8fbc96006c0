"""AMOABC refuses problems whose bounds it cannot sample: a clear ValueError at setup."""

import numpy as np
import pytest
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from pymoo_abc import AMOABC


class Box(Problem):
    def __init__(self, xl, xu, n_var=4):
        super().__init__(n_var=n_var, n_obj=2, xl=xl, xu=xu)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = x[:, :2]


def setup(problem, **kw):
    AMOABC(**kw).setup(problem, termination=("n_eval", 200), seed=1)


def test_lower_above_upper_names_the_variable():
    problem = Box(np.array([0.0, 0.0, 2.0, 0.0]), 1.0)
    msg = r"problem: lower bound above upper bound \(xl > xu\) at variable 2 \(xl=2, xu=1\)"
    with pytest.raises(ValueError, match=msg):
        setup(problem)
    with pytest.raises(ValueError, match=msg):  # before pymoo's sampling asserts
        minimize(problem, AMOABC(), ("n_eval", 200), seed=1)


def test_many_crossed_bounds_are_summarised():
    problem = Box(np.full(9, 1.0), np.zeros(9), n_var=9)
    with pytest.raises(ValueError, match=r"at variable 0 \(xl=1, xu=0\), 1 .* and 4 more"):
        setup(problem)


@pytest.mark.parametrize(
    "xl, xu, shown",
    [
        (0.0, np.array([1.0, np.inf, 1.0, 1.0]), r"variable 1 \(xl=0, xu=inf\)"),
        (np.array([0.0, 0.0, 0.0, -np.inf]), 1.0, r"variable 3 \(xl=-inf, xu=1\)"),
        (np.array([0.0, np.nan, 0.0, 0.0]), 1.0, r"variable 1 \(xl=nan, xu=1\)"),
    ],
)
def test_nonfinite_bounds_name_the_variable(xl, xu, shown):
    with pytest.raises(ValueError, match=r"problem: AMOABC needs finite lower and upper bounds"):
        setup(Box(xl, xu))
    with pytest.raises(ValueError, match=shown):
        minimize(Box(xl, xu), AMOABC(), ("n_eval", 200), seed=1)


def test_no_bounds():
    with pytest.raises(ValueError, match="problem: AMOABC needs lower and upper bounds"):
        setup(Box(None, None))


def test_equal_bounds_are_allowed():
    res = minimize(Box(np.array([0.0, 0.0, 0.5, 0.0]), np.array([1.0, 1.0, 0.5, 1.0])),
                   AMOABC(), ("n_eval", 200), seed=1)
    assert np.all(res.X[:, 2] == 0.5)
