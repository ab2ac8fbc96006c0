"""``partner_crossover``: a share of the candidates takes a run of variables from a partner."""

import numpy as np
import pytest
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.crossover import (
    AUTO_CROSSOVER_VARS,
    SHARE_MAX,
    SHARE_MIN,
    SHARE_START,
    CrossoverShare,
    auto_crossover,
    partner_crossover,
)


def test_one_contiguous_run_from_the_partner():
    rng = np.random.default_rng(3)
    V, partner = np.zeros((500, 8)), np.ones((500, 8))
    out = partner_crossover(V, partner, rng)
    taken = out == 1
    counts = taken.sum(axis=1)
    assert counts.min() >= 1 and counts.max() <= 7  # never nothing, never the whole vector
    for row in taken:
        idx = np.flatnonzero(row)
        assert np.all(np.diff(idx) == 1)  # one contiguous run
    assert np.all((out == 0) | (out == 1))  # every value is the row's own or the partner's


def test_inputs_are_not_changed():
    rng = np.random.default_rng(0)
    V, partner = np.zeros((4, 5)), np.ones((4, 5))
    partner_crossover(V, partner, rng)
    assert not V.any() and partner.all()


def test_fixed_share_does_not_adapt():
    share = CrossoverShare(0.3)
    share.update(np.array([True, False]), np.array([1.0, 0.0]))
    assert share.p == 0.3 and share.credit is None
    draws = share.choose(20000, np.random.default_rng(1))
    assert abs(draws.mean() - 0.3) < 0.02


def test_adaptive_share_follows_the_excess_credit():
    share = CrossoverShare("adaptive")
    assert share.p == SHARE_START
    # crossed candidates enter the archive no more often than the others: the least share
    share.update(np.array([True, False, True, False]), np.array([1.0, 1.0, 0.0, 0.0]))
    assert share.p == SHARE_MIN
    # only crossed candidates enter: the largest share
    share = CrossoverShare("adaptive")
    share.update(np.array([True, False]), np.array([1.0, 0.0]))
    assert share.p == SHARE_MAX


def test_adaptive_share_waits_for_both_kinds_and_some_credit():
    share = CrossoverShare("adaptive")
    share.update(np.array([False, False]), np.array([1.0, 1.0]))  # nothing crossed yet
    assert share.p == SHARE_START
    share = CrossoverShare("adaptive")
    share.update(np.array([True, False]), np.array([0.0, 0.0]))  # nothing earned credit
    assert share.p == SHARE_START


def test_decay_ages_the_sums():
    share = CrossoverShare("adaptive")
    share.update(np.array([True, False]), np.array([1.0, 0.0]))
    before = share.credit.credit.copy()
    share.decay()
    assert np.allclose(share.credit.credit, 0.9 * before)
    CrossoverShare(0.2).decay()  # a fixed share has nothing to age


def run(problem, n_eval, **kw):
    return minimize(problem, AMOABC(**kw), ("n_eval", n_eval), seed=1)


def test_zero_is_the_algorithm_without_it():
    # with 0 nothing is drawn for it: every other option's run is unchanged, draw for draw
    problem = get_problem("zdt1", n_var=10)
    a = run(problem, 2000, partner_crossover=0)
    b = run(problem, 2000, partner_crossover=0.0)
    assert np.array_equal(a.F, b.F)
    assert a.algorithm.crossover_share is None
    c = run(problem, 2000)
    assert not np.array_equal(a.F, c.F)  # the default crosses


def test_crossed_candidates_hold_partner_runs():
    problem = get_problem("dtlz2", n_var=12)  # optimum inside the box: no ties on a bound
    algorithm = AMOABC(n_sources=10, partner_crossover=1.0, mutation=None, min_step=0)
    algorithm.setup(problem, termination=("n_eval", 400), seed=2)
    checked = 0
    while algorithm.has_next():
        X_src = getattr(algorithm, "_X", None)
        X_src = None if X_src is None else X_src.copy()
        pop = algorithm.ask()
        if algorithm._crossed is not None and X_src is not None:
            assert algorithm._crossed.all()
            X = pop.get("X")
            # every candidate equals some other source on at least one variable
            inside = (X_src > problem.xl) & (X_src < problem.xu)  # no chance ties on a bound
            same = ((X[:, None, :] == X_src[None, :, :]) & inside[None]).any(axis=2)
            own = algorithm._parents
            same[np.arange(len(X)), own] = False
            assert same.any(axis=1).all()
            checked += 1
        algorithm.evaluator.eval(problem, pop, algorithm=algorithm)
        algorithm.tell(infills=pop)
    assert checked > 0


def test_not_while_nothing_feasible_is_archived():
    # C1-DTLZ1 starts with nothing feasible: no candidate is crossed before the first feasible
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)
    algorithm = AMOABC()
    algorithm.setup(problem, termination=("n_eval", 1500), seed=1)
    seen_infeasible = False
    while algorithm.has_next():
        pop = algorithm.ask()
        if algorithm.pareto_archive is not None and not algorithm.pareto_archive.feasible:
            seen_infeasible = True
            assert algorithm._crossed is None
        algorithm.evaluator.eval(problem, pop, algorithm=algorithm)
        algorithm.tell(infills=pop)
    assert seen_infeasible


def test_share_adapts_during_a_run():
    res = run(get_problem("zdt1", n_var=10), 3000)
    share = res.algorithm.crossover_share
    assert share.adaptive and SHARE_MIN <= share.p <= SHARE_MAX
    assert share.credit.count[1] > 0  # crossed candidates were measured


def test_same_seed_same_result():
    problem = get_problem("zdt2", n_var=10)
    assert np.array_equal(run(problem, 1500).F, run(problem, 1500).F)


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan"), "always", None, True])
def test_bad_values_name_the_parameter(bad):
    with pytest.raises(ValueError, match="partner_crossover"):
        AMOABC(partner_crossover=bad)


def test_auto_adapts_up_to_100_variables_and_is_off_beyond():
    assert auto_crossover(AUTO_CROSSOVER_VARS) == "adaptive"
    assert auto_crossover(AUTO_CROSSOVER_VARS + 1) == 0.0
    with pytest.raises(ValueError, match="n_var"):
        auto_crossover(0)
    small, large = get_problem("zdt1", n_var=100), get_problem("zdt1", n_var=101)
    assert AMOABC().partner_crossover == "auto"
    assert run(small, 200).algorithm.crossover_share.adaptive
    assert run(large, 200).algorithm.crossover_share is None
    # beyond 100 variables the default is the algorithm without it, draw for draw
    np.testing.assert_array_equal(run(large, 400).F, run(large, 400, partner_crossover=0).F)


def test_off_with_one_variable():
    # the only run of one variable is the whole vector: a crossed candidate would be the partner
    from pymoo.core.problem import Problem

    class OneVar(Problem):
        def __init__(self):
            super().__init__(n_var=1, n_obj=2, xl=0.0, xu=1.0)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = np.column_stack([X[:, 0] ** 2, (X[:, 0] - 1) ** 2])

    res = run(OneVar(), 300, partner_crossover=0.5)
    assert res.algorithm.crossover_share is None and len(res.F) > 1
