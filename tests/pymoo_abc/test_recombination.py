"""The recombination of vanishing moves (``min_step``, ``vanish_rate``, ``guide_crossover``,
``vanish_mutation``)."""

import numpy as np
import pytest
from pymoo.core.problem import Problem
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.credit import DECAY, P_MIN, OperatorCredit
from pymoo_abc.mutation import FINE_MUTATION
from pymoo_abc.recombination import AUTO_VANISH_VARS, auto_vanish_rate, recombine, vanishing_rows


def wide_zdt1():
    return get_problem("zdt1", n_var=150)


def asks(problem, n_eval=4000, seed=1, **kw):
    """Run by ask/tell; yield (phase, parents' X, archive X, asked X) after each ask."""
    algo = AMOABC(mutation=None, partner_crossover=0, **kw)
    algo.setup(problem, termination=("n_eval", n_eval), seed=seed)
    first = True
    while algo.has_next():
        pop = algo.ask()
        if not first:
            yield (algo.phase, algo._X[algo._parents].copy(), algo.pareto_archive.X.copy(),
                   pop.get("X").copy())
        first = False
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)


# ---------------------------------------------------------------- functions


def test_auto_vanish_rate_adapts_up_to_300_variables():
    assert auto_vanish_rate(1) == auto_vanish_rate(300) == "adaptive"
    assert auto_vanish_rate(301) == auto_vanish_rate(5000) == 1.0
    assert AUTO_VANISH_VARS == 300
    with pytest.raises(ValueError, match="n_var: expected a positive integer, got 0"):
        auto_vanish_rate(0)


def test_vanishing_rows_measure_each_step_against_its_own_range():
    X = np.zeros((4, 3))
    xl, xu = np.zeros(3), np.array([1.0, 100.0, 0.0])  # the last variable is fixed
    V = np.array([
        [0.0, 0.5, 0.0],   # 0.5 of a range of 100: vanishes
        [0.0, 1.0, 0.0],   # exactly 1 %: moved
        [0.02, 0.0, 0.0],  # 2 % of a range of 1: moved
        [0.0, 0.0, 0.0],   # did not move at all
    ])
    assert vanishing_rows(V, X, xl, xu, 0.01).tolist() == [0, 3]
    assert vanishing_rows(V, X, xl, xu, 0.0).tolist() == [3]


def test_recombine_takes_each_entry_from_the_guide_or_the_candidate():
    rng = np.random.default_rng(0)
    V, G = rng.random((50, 40)), rng.random((50, 40)) + 2.0
    assert np.array_equal(recombine(V, G, 0.0, rng), V)
    assert np.array_equal(recombine(V, G, 1.0, rng), G)
    out = recombine(V, G, 0.8, np.random.default_rng(1))
    assert np.all((out == V) | (out == G))
    assert 0.75 < np.mean(out == G) < 0.85  # 2,000 entries: about 9 standard deviations wide
    assert np.array_equal(out, recombine(V, G, 0.8, np.random.default_rng(1)))


# ---------------------------------------------------------------- options


def test_defaults():
    algo = AMOABC()
    assert algo.min_step == 0.02 and algo.guide_crossover == 0.8
    assert algo.vanish_rate == "auto" and algo.vanish_mutation is FINE_MUTATION
    algo.setup(get_problem("zdt1"), termination=("n_eval", 200), seed=1)
    assert algo.vanish_rate_ == "adaptive" and isinstance(algo.vanish_credit, OperatorCredit)
    algo = AMOABC()
    algo.setup(get_problem("zdt1", n_var=301), termination=("n_eval", 200), seed=1)
    assert algo.vanish_rate_ == 1.0 and algo.vanish_credit is None


@pytest.mark.parametrize("kw, match", [
    ({"min_step": "auto"}, "min_step must be a finite number >= 0 and <= 1"),
    ({"min_step": -0.1}, "min_step must be"),
    ({"min_step": float("nan")}, "min_step must be"),
    ({"guide_crossover": 1.5}, "guide_crossover must be"),
    ({"vanish_rate": "always"},
     "vanish_rate must be a finite number >= 0 and <= 1 or 'adaptive' or 'auto', got 'always'"),
    ({"vanish_rate": 1.5}, "vanish_rate must be .* or 'adaptive' or 'auto', got 1.5"),
    ({"vanish_rate": None}, "vanish_rate must be .* got None"),
    ({"vanish_rate": True}, "vanish_rate must be .* got True"),
    ({"vanish_rate": float("nan")}, "vanish_rate must be"),
    ({"vanish_mutation": "pm"}, "vanish_mutation must be a pymoo Mutation or None"),
])
def test_bad_values_name_the_parameter(kw, match):
    with pytest.raises(ValueError, match=match):
        AMOABC(**kw)


def test_rate_0_or_min_step_0_is_the_algorithm_without_it_draw_for_draw():
    def F(**kw):
        # without hops, whose step memory keeps the steps of at least min_step
        return minimize(get_problem("zdt1"), AMOABC(hop_rate=0, **kw), ("n_eval", 2000), seed=3).F

    off = F(min_step=0)
    assert np.array_equal(F(vanish_rate=0), off)
    assert not np.array_equal(F(), off)


def test_beyond_300_variables_the_default_recombines_every_vanishing_move():
    def F(**kw):
        problem = get_problem("zdt1", n_var=301)
        return minimize(problem, AMOABC(**kw), ("n_eval", 1500), seed=3).F

    assert np.array_equal(F(), F(vanish_rate=1.0))
    assert not np.array_equal(F(), F(vanish_rate="adaptive"))


# ---------------------------------------------------------------- behaviour


def test_exactly_the_vanishing_moves_are_mutated(recording_mutation):
    spy = recording_mutation()
    seen = 0
    for phase, parents, _archive, X in asks(wide_zdt1(), min_step=0.01, guide_crossover=0.0,
                                            vanish_mutation=spy, vanish_rate=1.0):
        if phase == "scout":
            continue
        p = wide_zdt1()
        rows = vanishing_rows(X, parents, p.xl, p.xu, 0.01)
        if len(rows) == 0:
            continue
        given = spy.calls.pop(0)
        assert np.array_equal(given, X[rows])  # exactly those rows, in order
        seen += len(rows)
    assert not spy.calls and seen > 50  # 210 measured


def copies_of_archive_members(**kw):
    copied = 0
    for phase, _parents, archive, X in asks(wide_zdt1(), guide_crossover=1.0,
                                            vanish_mutation=None, **kw):
        if phase != "scout":
            same = np.abs(X[:, None, :] - archive[None]).max(axis=2) == 0
            copied += int(same.any(axis=1).sum())
    return copied


def test_a_full_crossover_copies_the_guide():
    on = copies_of_archive_members(min_step=0.01, vanish_rate=1.0)
    off = copies_of_archive_members(min_step=0)
    assert on > 100 and on > 3 * off  # 308 and 45 measured


def test_reproducible_from_the_seed():
    def F(seed):
        return minimize(wide_zdt1(), AMOABC(min_step=0.01), ("n_eval", 1500), seed=seed).F

    a = F(4)
    assert np.array_equal(a, F(4)) and not np.array_equal(a, F(5))


# ---------------------------------------------------------------- vanish_rate


def test_a_rate_recombines_that_share_of_the_vanishing_moves(recording_mutation):
    spy, vanishing, mutated = recording_mutation(), 0, 0
    for phase, parents, _archive, X in asks(wide_zdt1(), min_step=0.01, guide_crossover=0.0,
                                            vanish_mutation=spy, vanish_rate=0.3):
        if phase != "scout":
            p = wide_zdt1()
            vanishing += len(vanishing_rows(X, parents, p.xl, p.xu, 0.01))
    # with no crossover and a mutation that changes nothing, a recombined row still vanishes
    mutated = sum(len(c) for c in spy.calls)
    assert vanishing > 250 and abs(mutated / vanishing - 0.3) < 4 * (0.21 / vanishing) ** 0.5


def test_adaptive_recombines_the_drawn_arm_and_credits_every_vanishing_candidate(
    recording_mutation,
):
    problem, spy = get_problem("zdt4"), recording_mutation()
    algo = AMOABC(mutation=None, partner_crossover=0, vanish_rate="adaptive", vanish_mutation=spy)
    algo.setup(problem, termination=("n_eval", 3000), seed=2)
    checked = 0
    while algo.has_next():
        pop = algo.ask()
        vanish = algo._vanish
        algo.evaluator.eval(problem, pop)
        before = algo.vanish_credit.count.sum() if algo.vanish_credit is not None else 0.0
        algo.tell(infills=pop)
        if vanish is None or len(vanish[0]) == 0:
            continue
        rows, arm = vanish
        if arm.any():
            assert np.array_equal(spy.calls.pop(0), pop.get("X")[rows[arm]])
        checked += 1
        after = algo.vanish_credit.count.sum()
        # every vanishing row counted, then the cycle's decay if the batch ended a cycle
        counted = before + len(rows)
        assert np.isclose(after, counted) or np.isclose(after, counted * DECAY)
    assert checked > 20
    assert P_MIN <= algo.vanish_credit.p <= 1 - P_MIN and algo.vanish_credit.p != 0.5


class NeverFeasible(Problem):
    """Two objectives and a constraint no point meets (the violation is 1 everywhere)."""

    def __init__(self):
        super().__init__(n_var=8, n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x[:, 0], 1 - x[:, 0]])
        out["G"] = np.ones((len(x), 1))


def test_while_nothing_feasible_is_archived_a_vanishing_move_takes_its_partner(monkeypatch):
    import pymoo_abc.algorithm as module

    mates = []
    monkeypatch.setattr(module, "recombine", lambda V, mate, rate, rng: (
        mates.append(mate.copy()) or recombine(V, mate, rate, rng)))
    problem = NeverFeasible()
    algo = AMOABC(mutation=None, partner_crossover=0, vanish_rate=1.0, min_step=0.05)
    algo.setup(problem, termination=("n_eval", 1500), seed=3)
    checked = 0
    while algo.has_next():
        sources = None if algo.trials is None else algo._X.copy()
        pop = algo.ask()
        if mates:
            assert sources is not None and not algo.pareto_archive.feasible
            mate = mates.pop()
            # every mate is a source of the colony; were it the guide, all would be the one
            # archived (least infeasible) solution
            assert (mate[:, None, :] == sources[None]).all(axis=2).any(axis=1).all()
            checked += len(mate)
            assert not (mate == algo.pareto_archive.X[0]).all() or len(mate) == 1
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    assert checked > 100
