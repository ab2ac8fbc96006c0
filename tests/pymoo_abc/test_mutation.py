"""The mutation of stuck sources' candidates (``mutation``, ``mutate_after``)."""

import numpy as np
import pytest
from pymoo.core.population import Population
from pymoo.indicators.hv import HV
from pymoo.operators.mutation.pm import PM
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.mutation import (
    COARSE_MUTATION,
    DEFAULT_MUTATIONS,
    FINE_MUTATION,
    check_mutations,
    mutate_array,
    mutate_rows,
)


def final_F(problem="zdt1", n_eval=3000, seed=1, **kw):
    problem = get_problem(problem) if isinstance(problem, str) else problem
    return minimize(problem, AMOABC(**kw), ("n_eval", n_eval), seed=seed).F


# ---------------------------------------------------------------- options


def test_default_is_fine_and_coarse_polynomial_mutation_after_five_failures():
    algo = AMOABC()
    assert algo.mutation == DEFAULT_MUTATIONS == (FINE_MUTATION, COARSE_MUTATION)
    assert all(isinstance(m, PM) for m in algo.mutation)
    assert [m.eta.value for m in algo.mutation] == [20, 1]
    assert algo.mutate_after == 5


def test_mutation_is_normalised_to_a_tuple():
    pm = PM(eta=5)
    assert check_mutations(None) == () and AMOABC(mutation=None).mutation == ()
    assert check_mutations(pm) == (pm,) and check_mutations([pm, pm]) == (pm, pm)


@pytest.mark.parametrize("value", ["pm", PM, 0.5, []])
def test_mutation_must_be_a_pymoo_mutation(value):
    with pytest.raises(ValueError, match="mutation must be a pymoo Mutation, a sequence of them"):
        AMOABC(mutation=value)


def test_a_sequence_names_its_first_non_mutation():
    with pytest.raises(ValueError, match="mutation must hold pymoo Mutation operators only, got 3"):
        AMOABC(mutation=[PM(), 3])


@pytest.mark.parametrize("value", [-1, 2.0, "5", None])
def test_mutate_after_must_be_a_non_negative_integer(value):
    with pytest.raises(ValueError, match="mutate_after must be an integer >= 0"):
        AMOABC(mutate_after=value)


@pytest.mark.parametrize("value", [-1, 2.0, "3"])
def test_infeasible_mutate_after_must_be_a_non_negative_integer_or_none(value):
    with pytest.raises(ValueError, match="infeasible_mutate_after must be an integer >= 0"):
        AMOABC(infeasible_mutate_after=value)


def test_infeasible_mutate_after_defaults_to_three():
    assert AMOABC().infeasible_mutate_after == 3
    assert AMOABC().stuck_after() == 5  # nothing evaluated yet: mutate_after
    assert AMOABC(infeasible_mutate_after=None).infeasible_mutate_after is None


# ---------------------------------------------------------------- which candidates


def asks(problem, mutation, n_eval=2000, seed=1, **kw):
    """Run by ask/tell; yield (phase, the parents' trial counters, asked X) after each ask.

    Without hops unless ``hop_rate`` is given: they take some of the stuck rows.
    """
    algo = AMOABC(mutation=mutation, **{"hop_rate": 0, **kw})
    algo.setup(problem, termination=("n_eval", n_eval), seed=seed)
    first = True
    while algo.has_next():
        pop = algo.ask()
        if not first:
            yield algo.phase, algo.trials[algo._parents].copy(), pop.get("X").copy()
        first = False
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)


@pytest.mark.parametrize("name, after", [("zdt1", 5), ("tnk", 2), ("zdt1", 0)])
def test_only_the_candidates_of_stuck_sources_are_mutated(name, after, recording_mutation):
    spy = recording_mutation()
    mutated = 0
    for phase, trials, X in asks(get_problem(name), spy, mutate_after=after):
        moved = phase not in ("scout", "boundary")  # scouts and boundary candidates: no move
        stuck = trials >= after if moved else np.zeros(len(trials), dtype=bool)
        if not stuck.any():
            continue
        given = spy.calls.pop(0)
        assert np.array_equal(given, X[stuck])  # exactly the stuck rows, in order
        mutated += stuck.sum()
    assert not spy.calls and mutated > 50
    if after == 0:  # every employed and onlooker candidate
        assert mutated == sum(len(t) for p, t, _ in asks(get_problem(name), recording_mutation(),
                                                          mutate_after=0) if p != "scout")


def test_while_nothing_is_feasible_stuck_means_infeasible_mutate_after(recording_mutation):
    # C1-DTLZ1 starts infeasible and seed 1 gets feasible within the run; no hops (hop_rate=0),
    # so every stuck row goes to the mutation
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)
    spy = recording_mutation()
    algo = AMOABC(mutation=spy, hop_rate=0, mutate_after=6, infeasible_mutate_after=2)
    algo.setup(problem, termination=("n_eval", 10000), seed=1)
    mutated = {True: 0, False: 0}  # archive feasible -> rows mutated
    first = True
    while algo.has_next():
        pop = algo.ask()  # asking changes neither the archive nor the trial counters
        if not first and algo.phase in ("employed", "onlooker"):
            feasible = bool(algo.pareto_archive.feasible)
            after = 6 if feasible else 2
            assert algo.stuck_after() == after
            stuck = algo.trials[algo._parents] >= after
            if stuck.any():
                assert np.array_equal(spy.calls.pop(0), pop.get("X")[stuck])
                mutated[feasible] += int(stuck.sum())
        first = False
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    assert not spy.calls and mutated[False] > 0 and mutated[True] > 0


def test_infeasible_mutate_after_none_is_mutate_after_throughout():
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)
    algo = AMOABC(infeasible_mutate_after=None)
    algo.setup(problem, termination=("n_eval", 1000), seed=1)
    algo.next()
    algo.next()
    assert not algo.pareto_archive.feasible and algo.stuck_after() == algo.mutate_after == 5
    same = final_F(problem, seed=2, infeasible_mutate_after=None, return_least_infeasible=True)
    assert np.array_equal(same, final_F(problem, seed=2, infeasible_mutate_after=5,
                                        return_least_infeasible=True))
    assert not np.array_equal(same, final_F(problem, seed=2, return_least_infeasible=True))


@pytest.mark.parametrize("name", ["zdt1", "tnk"])
def test_problems_feasible_from_the_start_are_not_affected(name):
    # ZDT1 has no constraints; TNK's initial sample holds feasible solutions
    off = final_F(name, n_eval=2000, infeasible_mutate_after=None)
    assert np.array_equal(final_F(name, n_eval=2000, infeasible_mutate_after=0), off)


def test_mutated_candidates_stay_inside_the_bounds():
    problem = get_problem("zdt4")
    for _phase, _trials, X in asks(problem, PM(prob=1.0, eta=1), mutate_after=0):
        assert np.all(X >= problem.xl) and np.all(X <= problem.xu)


def test_no_stuck_source_draws_nothing_extra():
    # fails if the mutation path consumed a random number while no source was stuck
    off = final_F(mutation=None)
    assert np.array_equal(final_F(mutate_after=10**9), off)
    assert np.array_equal(final_F("tnk", mutate_after=10**9), final_F("tnk", mutation=None))
    assert not np.array_equal(final_F(), off)


def test_reproducible_from_the_seed():
    a = final_F("zdt4", seed=4)
    assert np.array_equal(a, final_F("zdt4", seed=4))
    assert not np.array_equal(a, final_F("zdt4", seed=5))


# ---------------------------------------------------------------- quality floors


def test_quality_floor_on_zdt4():
    # median over seeds 1-9 measured 0.858 with the hops (0.525 before them with the partner
    # crossover, 0.673 before it, 0.21 before vanish_rate="adaptive", 0.00 without mutation);
    # seeds 1-11: 0.824-0.869 (0.322-0.829 before the hops)
    ref = np.full(2, 1.1)
    hv = [HV(ref_point=ref)(final_F("zdt4", n_eval=10000, seed=s)) for s in range(1, 10)]
    assert np.median(hv) > 0.6


def test_quality_floor_on_dtlz4():
    # measured 0.7566-0.7572 over seeds 1-11 with the hops (0.7566-0.7571 before them,
    # 0.7560-0.7568 before the partner crossover,
    # 0.731-0.748 before vanish_rate="adaptive", 0.65-0.74 without mutation)
    F = final_F(get_problem("dtlz4", n_obj=3), n_eval=10000, seed=1)
    assert HV(ref_point=np.full(3, 1.1))(F) > 0.73


@pytest.mark.parametrize("make", [lambda: PM(prob=1.0, eta=20), lambda: PM(prob=0.5, eta=5),
                                  lambda: PM(prob=0.7, eta=3, prob_var=0.3)])
def test_mutate_array_is_pymoos_do_without_a_population(make):
    problem = get_problem("zdt1")
    X = np.random.default_rng(0).random((40, problem.n_var))
    fast = mutate_array(make(), problem, X.copy(), np.random.default_rng(7))
    slow = make().do(problem, Population.new(X=X.copy()), random_state=np.random.default_rng(7))
    assert np.array_equal(fast, slow.get("X")) and not np.array_equal(fast, X)


def test_mutate_rows_gives_each_row_one_operator(recording_mutation):
    problem = get_problem("zdt1")
    X = np.random.default_rng(0).random((60, problem.n_var))
    one = mutate_rows((FINE_MUTATION,), problem, X, np.random.default_rng(3))
    assert np.array_equal(one, mutate_array(FINE_MUTATION, problem, X, np.random.default_rng(3)))
    a, b = recording_mutation(), recording_mutation()
    out = mutate_rows((a, b), problem, X, np.random.default_rng(3))
    assert np.array_equal(out, X) and len(a.calls) == len(b.calls) == 1
    seen = np.vstack(a.calls + b.calls)
    assert len(seen) == len(X) and len(np.unique(seen, axis=0)) == len(X)
    assert 10 < len(a.calls[0]) < 50  # drawn uniformly: 30 expected


def test_polynomial_operators_share_one_call_with_a_per_row_index():
    problem = get_problem("zdt1")
    X = np.random.default_rng(0).random((400, problem.n_var))
    # two equal operators: the draws of one operator on every row, after the pick
    twin = mutate_rows((PM(prob=1.0, eta=20), PM(prob=1.0, eta=20)), problem, X,
                       np.random.default_rng(5))
    rng = np.random.default_rng(5)
    rng.integers(0, 2, size=len(X))
    assert np.array_equal(twin, mutate_array(PM(prob=1.0, eta=20), problem, X, rng))
    # the default pair: the rows picked for the coarse operator take the larger steps
    out = mutate_rows(DEFAULT_MUTATIONS, problem, X, np.random.default_rng(5))
    pick = np.random.default_rng(5).integers(0, 2, size=len(X))
    step = np.abs(out - X).max(axis=1)
    assert np.median(step[pick == 1]) > 3 * np.median(step[pick == 0]) > 0
    assert np.all((out >= 0) & (out <= 1))


def test_other_operators_keep_a_call_each(recording_mutation):
    problem = get_problem("zdt1")
    X = np.random.default_rng(0).random((30, problem.n_var))
    spy = recording_mutation()
    mutate_rows((FINE_MUTATION, spy), problem, X, np.random.default_rng(1))
    assert len(spy.calls) == 1  # a non-polynomial operator: no merging
    mixed = (PM(prob=1.0, eta=20), PM(prob=1.0, eta=1, prob_var=0.5))
    a = mutate_rows(mixed, problem, X, np.random.default_rng(1))
    assert np.mean(a != X) > 0.1  # prob_var 0.5 honoured on its rows (1/30 elsewhere)


@pytest.mark.parametrize("seed", range(60))
def test_polynomial_mutation_is_pymoos_mut_pm_bit_for_bit(seed):
    # random shapes, per-row eta, fixed variables (xl == xu), values on and outside the bounds
    # (NaN from pymoo's formula where it leaves them), at_least_once both ways
    from pymoo.operators.mutation.pm import mut_pm

    from pymoo_abc.mutation import polynomial_mutation

    rng = np.random.default_rng(seed)
    n, n_var = int(rng.integers(1, 30)), int(rng.integers(1, 15))
    xl = rng.normal(size=n_var)
    xu = xl + rng.random(n_var) * 3
    fixed = rng.random(n_var) < 0.2
    xu[fixed] = xl[fixed]
    X = xl + rng.random((n, n_var)) * (xu - xl)
    if seed % 3 == 0:
        X[rng.random(X.shape) < 0.3] = xl[0]
    if seed % 7 == 0:
        X = np.broadcast_to(xu, X.shape).copy()
    eta = rng.choice([1.0, 20.0, 5.5], size=n)
    prob = np.full(n, rng.choice([0.1, 0.5, 1.0]))
    at_least_once = bool(seed % 2)
    with np.errstate(invalid="ignore"):
        want = mut_pm(X.copy(), xl, xu, eta, prob, at_least_once,
                      random_state=np.random.default_rng(seed))
    before = X.copy()
    got = polynomial_mutation(X, xl, xu, eta, prob, at_least_once, np.random.default_rng(seed))
    assert np.array_equal(X, before)
    assert np.array_equal(got, want, equal_nan=True)
    assert np.array_equal(np.signbit(got), np.signbit(want))
