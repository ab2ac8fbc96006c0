"""The epsilon-constraint schedule (``epsilon_until``)."""

import numpy as np
import pytest
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.epsilon import (
    AUTO_EPSILON_UNTIL,
    AUTO_EPSILON_VARS,
    POWER,
    THETA,
    auto_epsilon_until,
    initial_level,
    level,
    relax,
)

# ---------------------------------------------------------------- functions


def test_initial_level_is_the_theta_share_violation():
    CV = np.arange(10, 0, -1, dtype=float)  # 10 ... 1
    assert initial_level(CV) == 2.0  # THETA = 0.2: the 2nd smallest of 10
    assert initial_level(CV, theta=1.0) == 10.0
    assert initial_level(CV, theta=1e-9) == 1.0
    assert THETA == 0.2


def test_initial_level_ignores_invalid_rows_and_is_zero_when_feasible_enough():
    assert initial_level(np.array([np.nan, np.inf, 4.0, 3.0, 5.0]), theta=0.5) == 4.0
    assert initial_level(np.array([np.nan, np.inf])) == 0.0
    assert initial_level(np.zeros(0)) == 0.0
    assert initial_level(np.array([0.0, 0.0, 7.0, 9.0, 9.0])) == 0.0


def test_level_decays_to_zero_at_the_end_of_its_share():
    assert level(8.0, 0, 100) == 8.0
    assert level(8.0, 50, 100) == pytest.approx(8.0 * 0.5**POWER)
    assert level(8.0, 100, 100) == level(8.0, 150, 100) == 0.0
    assert level(8.0, 0, 0) == 0.0
    assert level(0.0, 10, 100) == 0.0
    values = [level(3.0, t, 1000) for t in range(0, 1001, 50)]
    assert all(a > b for a, b in zip(values[:-1], values[1:], strict=True))


def test_relax_zeroes_small_violations_only():
    CV = np.array([0.0, 0.5, 1.0, 2.0, np.inf, np.nan])
    out = relax(CV, 1.0)
    assert np.array_equal(out[:5], [0.0, 0.0, 0.0, 2.0, np.inf]) and np.isnan(out[5])
    assert relax(CV, 0.0) is not None and np.array_equal(relax(CV, 0.0)[:5], CV[:5])
    assert np.array_equal(CV[:5], [0.0, 0.5, 1.0, 2.0, np.inf])  # input unchanged


# ---------------------------------------------------------------- the algorithm


@pytest.mark.parametrize("value", [-0.1, 1.5, float("nan"), "0.5", None])
def test_epsilon_until_must_be_a_share(value):
    with pytest.raises(ValueError, match="epsilon_until"):
        AMOABC(epsilon_until=value)


def test_unconstrained_runs_are_unchanged_draw_for_draw():
    problem = get_problem("zdt1")
    a = minimize(problem, AMOABC(), ("n_eval", 2000), seed=3)
    b = minimize(problem, AMOABC(epsilon_until=0.8), ("n_eval", 2000), seed=3)
    c = minimize(problem, AMOABC(epsilon_until=0.0), ("n_eval", 2000), seed=3)
    assert a.algorithm.eps0 == b.algorithm.eps0 == 0.0
    assert np.array_equal(a.F, c.F)
    assert np.array_equal(a.F, b.F)


def test_no_level_without_an_evaluation_budget():
    res = minimize(get_problem("mw1"), AMOABC(epsilon_until=0.5), ("n_gen", 20), seed=1)
    assert res.algorithm.eps0 == 0.0


def test_the_level_shrinks_and_the_archive_stays_feasible():
    # MW2: its sources stay infeasible below the level for a while (301-524 source-cycles in
    # seeds 1-4; on MW1 the guides from the least infeasible fifth leave none)
    problem = get_problem("mw2")
    algo = AMOABC(epsilon_until=0.5)
    algo.setup(problem, termination=("n_eval", 4000), seed=2)
    levels, relaxed = [], 0
    while algo.has_next():
        pop = algo.ask()
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
        levels.append(algo.epsilon())
        if algo._CV is not None:
            relaxed += int(np.sum((algo._CV > 0) & (algo._CV <= levels[-1])))
        arch = algo.pareto_archive
        if arch.feasible:  # only truly feasible solutions are archived
            G = problem.evaluate(arch.X, return_values_of=["G"])
            assert np.all(G <= 0)
    assert algo.eps0 > 0 and levels[0] > 0 and levels[-1] == 0.0
    assert all(a >= b for a, b in zip(levels[:-1], levels[1:], strict=True))
    assert relaxed > 0  # infeasible sources were judged as feasible while the level was up


# ---------------------------------------------------------------- epsilon_until="auto"


def test_auto_rule_runs_the_schedule_up_to_100_variables():
    assert AUTO_EPSILON_UNTIL == 0.7 and AUTO_EPSILON_VARS == 100
    assert auto_epsilon_until(1) == auto_epsilon_until(100) == AUTO_EPSILON_UNTIL
    assert auto_epsilon_until(101) == 0.0


@pytest.mark.parametrize(("n_var", "expected"), [(15, 0.7), (120, 0.0)])
def test_auto_is_the_default_and_resolves_by_the_number_of_variables(n_var, expected):
    algo = AMOABC()
    assert algo.epsilon_until == "auto"
    algo.setup(get_problem("mw1", n_var=n_var), termination=("n_eval", 500), seed=1)
    assert algo.epsilon_until_ == expected
    algo.tell(infills=algo.evaluator.eval(algo.problem, algo.ask()))  # the initial sample
    assert (algo.eps0 > 0) == (expected > 0)  # MW1's initial sample is all infeasible


def test_auto_is_an_explicit_share_of_07_draw_for_draw():
    problem = get_problem("mw1")
    a = minimize(problem, AMOABC(), ("n_eval", 1500), seed=4)
    b = minimize(problem, AMOABC(epsilon_until=AUTO_EPSILON_UNTIL), ("n_eval", 1500), seed=4)
    c = minimize(problem, AMOABC(epsilon_until=0.0), ("n_eval", 1500), seed=4)
    assert np.array_equal(a.algorithm.pareto_archive.F, b.algorithm.pareto_archive.F)
    assert a.algorithm.eps0 > 0 and c.algorithm.eps0 == 0.0


def test_unknown_label_names_the_parameter():
    with pytest.raises(ValueError, match="epsilon_until.*'auto'"):
        AMOABC(epsilon_until="adaptive")
