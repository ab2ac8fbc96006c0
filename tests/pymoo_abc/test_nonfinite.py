"""NaN and infinite objectives or constraints never reach the archive, ``res.X`` or ``res.F``."""

import warnings

import numpy as np
import pytest
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from pymoo_abc import AMOABC
from pymoo_abc.archive import ParetoArchive, select_archive, update_archive
from pymoo_abc.fitness import pareto_rank, weighted_fitness
from pymoo_abc.selection import constraint_domination, greedy_replace
from pymoo_abc.violation import NonFiniteWarning, evaluated_arrays, mark_invalid


class Holes(Problem):
    """A ZDT1-like front with invalid evaluations where ``x[:, 2] > threshold``.

    ``bad`` is what the invalid rows get: ``"nan"``, ``"inf"``, ``"-inf"`` (in ``F``), ``"G"``
    (a NaN constraint) or ``"Ginf"`` (a ``-inf`` constraint, "too well satisfied").
    """

    def __init__(self, threshold=0.999, bad="nan", n_ieq_constr=0):
        if bad in ("G", "Ginf"):
            n_ieq_constr = 1
        super().__init__(n_var=5, n_obj=2, n_ieq_constr=n_ieq_constr, xl=0, xu=1)
        self.threshold, self.bad = threshold, bad

    def _evaluate(self, x, out, *args, **kwargs):
        F = np.column_stack([x[:, 0], 1 - np.sqrt(x[:, 0]) + x[:, 1]])
        hole = x[:, 2] > self.threshold
        if self.bad == "nan":
            F[hole] = np.nan
        elif self.bad == "inf":
            F[hole, 0] = np.inf
        elif self.bad == "-inf":
            F[hole, 1] = -np.inf  # "too good to be true"
        out["F"] = F
        if self.n_ieq_constr:
            G = (x[:, 3:4] - 0.95).copy()
            if self.bad == "G":
                G[hole] = np.nan
            elif self.bad == "Ginf":
                G[hole] = -np.inf
            out["G"] = G


def run(problem, n_eval=5000, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = minimize(problem, AMOABC(**kw), ("n_eval", n_eval), seed=1)
    ours = [w for w in caught if issubclass(w.category, NonFiniteWarning)]
    others = [w for w in caught if not issubclass(w.category, NonFiniteWarning)]
    assert not others, [str(w.message) for w in others]  # no numpy noise from NaN arithmetic
    return res, ours


def assert_clean(res):
    assert res.F is not None and res.X is not None
    assert np.isfinite(res.F).all() and np.isfinite(res.X).all()
    arch = res.algorithm.pareto_archive
    assert np.isfinite(arch.F).all() and np.isfinite(arch.CV).all() and np.isfinite(arch.X).all()
    # every archived point really is what the problem gives (not a placeholder)
    F = res.problem.evaluate(res.X, return_values_of=["F"])
    np.testing.assert_array_equal(F, res.F)


def assert_one_warning(res, ours):
    assert len(ours) == 1
    n = res.algorithm.n_invalid
    assert n > 0
    assert f"{n} of {res.algorithm.evaluator.n_eval} evaluations" in str(ours[0].message)


@pytest.mark.parametrize("threshold", [0.999, 0.7])
def test_nan_objectives_stay_out_of_the_front(threshold):
    res, ours = run(Holes(threshold))
    assert_clean(res)
    assert_one_warning(res, ours)
    assert len(res.F) >= 20  # NaN rows no longer push finite points out


@pytest.mark.parametrize("bad", ["inf", "-inf", "G", "Ginf"])
def test_infinite_objectives_and_nan_constraints_are_invalid(bad):
    res, ours = run(Holes(0.7, bad))
    assert_clean(res)
    assert_one_warning(res, ours)
    if bad in ("G", "Ginf"):
        G = res.problem.evaluate(res.X, return_values_of=["G"])
        assert np.all(G <= 0) and np.isfinite(G).all()


@pytest.mark.parametrize("kw", [{"weights": [0.5, 0.5]}, {"on_tie": "crowding"}])
def test_other_modes_keep_nan_out(kw):
    res, ours = run(Holes(0.7), n_eval=2000, **kw)
    assert_clean(res)
    assert_one_warning(res, ours)


def test_clean_problem_gives_no_warning():
    res, ours = run(Holes(2.0), n_eval=1000)
    assert ours == [] and res.algorithm.n_invalid == 0
    assert_clean(res)


def test_invalid_rows_in_a_given_population():
    rng = np.random.default_rng(3)
    X = rng.random((30, 5))
    F = np.column_stack([X[:, 0], 1 - np.sqrt(X[:, 0]) + X[:, 1]])
    F[:4] = np.nan
    F[4:8, 0] = -np.inf
    F[8:10, 1] = np.inf
    pop = Population.new(X=X, F=F)
    pop.apply(lambda ind: ind.evaluated.update({"F", "G", "H"}))  # pre-evaluated: kept as is
    res, ours = run(Holes(2.0), n_eval=2000, sampling=pop)
    assert_clean(res)
    assert_one_warning(res, ours)
    assert res.algorithm.n_invalid == 10


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_nonfinite_variables_in_a_given_sampling_are_refused(value):
    X = np.random.default_rng(0).random((25, 5))
    X[[3, 11], 1] = value
    with pytest.raises(ValueError, match=r"sampling: NaN or infinite variables in 2 of the 25 "
                       r"initial sources \(rows 3, 11\)"):
        minimize(Holes(2.0), AMOABC(sampling=X), ("n_eval", 500), seed=1)
    with pytest.raises(ValueError, match="rows 3, 11"):
        minimize(Holes(2.0), AMOABC(sampling=Population.new(X=X)), ("n_eval", 500), seed=1)


class AllInvalid(Problem):
    def __init__(self, n_ieq_constr=0, value=np.nan):
        super().__init__(n_var=4, n_obj=2, n_ieq_constr=n_ieq_constr, xl=0, xu=1)
        self.value = value

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.full((len(x), 2), self.value)
        if self.n_ieq_constr:
            out["G"] = x[:, :1] - 0.5


@pytest.mark.parametrize("n_ieq_constr", [0, 1])
@pytest.mark.parametrize("least_infeasible", [False, True])
@pytest.mark.parametrize("termination", [("n_eval", 600), None])
def test_all_invalid_gives_no_result_and_no_crash(n_ieq_constr, least_infeasible, termination):
    algorithm = AMOABC(return_least_infeasible=least_infeasible)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # the default termination and the verbose display read ``opt``: they must cope with
        # an empty front
        res = minimize(AllInvalid(n_ieq_constr), algorithm, termination, seed=1, verbose=True)
    assert res.X is None and res.F is None
    assert len(res.algorithm.pareto_archive) == 0
    assert [w.category for w in caught] == [NonFiniteWarning]
    assert res.algorithm.n_invalid == res.algorithm.evaluator.n_eval


def test_all_invalid_weighted_mode():
    res, ours = run(AllInvalid(value=-np.inf), n_eval=600, weights=[0.5, 0.5])
    assert res.X is None and res.F is None
    assert len(ours) == 1


# ------------------------------------------------------------------ the building blocks


def test_mark_invalid_marks_rows_not_entries():
    F = np.array([[1.0, 2.0], [np.nan, 0.0], [0.0, -np.inf], [3.0, 1.0]])
    CV = np.array([0.0, 0.0, 0.0, np.nan])
    F2, CV2 = mark_invalid(F, CV)
    assert CV2.tolist() == [0.0, np.inf, np.inf, np.inf]
    assert np.isnan(F2[1:]).all() and F2[0].tolist() == [1.0, 2.0]
    assert np.isnan(F[1, 0]) and F[2, 0] == 0.0  # the input is not modified


def test_evaluated_arrays_marks_constraints():
    problem = Holes(0.5, "G")
    X = np.array([[0.1, 0.1, 0.9, 0.1, 0.0], [0.1, 0.1, 0.1, 0.99, 0.0], [0.1] * 5])
    pop = Population.new(X=X)
    out = problem.evaluate(X, return_as_dictionary=True)
    pop.set("F", out["F"], "G", out["G"])
    _, F, CV = evaluated_arrays(problem, pop)
    assert np.isposinf(CV[0]) and np.isnan(F[0]).all()
    np.testing.assert_allclose(CV[1:], [0.04, 0.0], atol=1e-12)


def test_greedy_never_takes_an_invalid_candidate():
    F_parent = np.array([[1.0, 1.0], [1.0, 1.0], [np.nan, np.nan], [5.0, 5.0]])
    CV_parent = np.array([0.0, 3.0, np.inf, 0.0])
    F_cand = np.array([[np.nan, 0.0], [-np.inf, -np.inf], [9.0, 9.0], [np.nan, np.nan]])
    CV_cand = np.array([0.0, 0.0, 7.0, np.inf])
    for on_tie in ("keep", "replace", "random"):
        take = greedy_replace(
            F_parent, CV_parent, F_cand, CV_cand, on_tie, np.random.default_rng(0)
        )
        assert take.tolist() == [False, False, True, False]


def test_constraint_domination_with_invalid_rows():
    F = np.array([[1.0, 1.0], [np.nan, 1.0], [1.0, 1.0]])
    CV = np.array([0.0, 0.0, np.inf])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rel = constraint_domination(F, CV, F[[1, 0, 1]], CV[[1, 0, 1]])
    assert rel.tolist() == [1, -1, 0]


def test_fitness_puts_invalid_rows_last():
    F = np.array([[1.0, 1.0], [np.nan, 0.0], [0.0, 0.0], [2.0, 2.0]])
    CV = np.array([0.0, 0.0, 0.0, 5.0])
    assert pareto_rank(F, CV).tolist() == [1, 3, 0, 2]
    fit = weighted_fitness(np.array([1.0, -np.inf, 0.5, 1.0]), CV)
    assert fit[1] < fit[3] < fit[0] < fit[2]


def test_archive_keeps_invalid_rows_out():
    F = np.array([[np.nan, 0.0], [0.0, -np.inf], [0.5, 0.5], [0.2, 0.9], [np.inf, 0.0]])
    CV = np.zeros(5)
    assert select_archive(F, CV, 10).tolist() == [2, 3]
    # nothing feasible: the least infeasible *valid* row, never an invalid one
    assert select_archive(F, [0.0, 0.0, 2.0, 1.0, np.nan], 10).tolist() == [3]
    assert select_archive(F[[0, 1, 4]], np.zeros(3), 10).tolist() == []

    pop = Population.new(X=np.arange(10.0).reshape(5, 2), F=F)
    arch = ParetoArchive(10).add(pop[[0, 1]])
    assert len(arch) == 0 and not arch.feasible
    arch.add(pop)
    assert sorted(arch.F.tolist()) == [[0.2, 0.9], [0.5, 0.5]]
    better = Population.new(X=np.zeros((2, 2)), F=np.array([[-np.inf, -np.inf], [0.1, 0.1]]))
    arch.add(better)
    assert arch.F.tolist() == [[0.1, 0.1]]
    assert update_archive(None, pop[[0, 1, 4]], 10).size == 0
    assert update_archive(None, pop, 10).get("F").tolist() == [[0.5, 0.5], [0.2, 0.9]]
