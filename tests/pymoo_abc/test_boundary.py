"""The boundary search: crossing pairs, false-position points, and the phase in a run."""

import numpy as np
import pytest
from pymoo.core.problem import Problem
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.algorithm import BOUNDARY
from pymoo_abc.boundary import T_CLIP, crossing_points, crossing_rows, located_rows

# ---------------------------------------------------------------- crossing_rows


def test_crossing_rows_keeps_only_feasible_to_infeasible_moves_not_made_worse():
    CV_parent = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    F_parent = np.ones((6, 2))
    F = np.array([[0.5, 2.0], [2.0, 2.0], [0.5, 0.5], [1.0, 1.0], [0.5, 0.5], [0.5, 0.5]])
    CV = np.array([1.0, 1.0, 0.0, 1.0, 2.0, np.inf])
    # 0 crossed and is not dominated; 1 and 3 are (weakly) dominated by their parent; 2 stayed
    # feasible; 4's parent was infeasible; 5 is an invalid evaluation
    assert crossing_rows(CV_parent, F_parent, F, CV).tolist() == [0]


def test_crossing_rows_of_an_empty_batch():
    assert crossing_rows(np.zeros(0), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)).size == 0


# ---------------------------------------------------------------- crossing_points


def test_crossing_points_land_on_a_linear_constraint():
    rng = np.random.default_rng(0)
    n, n_var = 200, 5
    a = rng.normal(size=n_var)
    b = -np.median(rng.random((1000, n_var)) @ a)  # the plane cuts the unit cube in two
    Xp, Xc = rng.random((n, n_var)), rng.random((n, n_var))
    Gp, Gc = (Xp @ a + b)[:, None], (Xc @ a + b)[:, None]
    crossed = (Gp[:, 0] <= 0) & (Gc[:, 0] > 0)
    M = crossing_points(Xp, Xc, Gp, Gc)
    t = -Gp[:, 0] / (Gc[:, 0] - Gp[:, 0])
    inside = crossed & (t > T_CLIP) & (t < 1 - T_CLIP)
    assert inside.sum() > 20
    np.testing.assert_allclose(M[inside] @ a + b, 0.0, atol=1e-12)
    # on the segment
    np.testing.assert_allclose(M[inside], Xp[inside] + t[inside, None] * (Xc - Xp)[inside])


def test_crossing_points_take_the_first_of_several_crossings():
    Xp, Xc = np.zeros((1, 1)), np.ones((1, 1))
    # constraint 0 crosses at t = 0.75, constraint 1 at t = 0.25, constraint 2 never
    Gp = np.array([[-3.0, -1.0, -1.0]])
    Gc = np.array([[1.0, 3.0, -0.5]])
    assert crossing_points(Xp, Xc, Gp, Gc)[0, 0] == pytest.approx(0.25)


def test_a_constraint_with_no_slack_at_the_parent_cannot_locate_the_crossing():
    # an overlap length: 0 wherever feasible, so false position would return the parent
    Gp = np.array([[0.0, -1.0], [0.0, -1.0], [-2.0, 0.0]])
    Gc = np.array([[2.0, -0.5], [2.0, 3.0], [1.0, 0.0]])
    assert located_rows(Gp, Gc).tolist() == [False, True, True]
    # row 1: only the constraint with slack places the point (t = 0.25); row 0: the midpoint
    Xp, Xc = np.zeros((3, 1)), np.ones((3, 1))
    np.testing.assert_allclose(crossing_points(Xp, Xc, Gp, Gc)[:, 0], [0.5, 0.25, 2 / 3])


def test_a_signed_constraint_at_zero_is_on_the_boundary_so_the_step_is_the_smallest():
    # BNH's g1 is 0 at its extreme point x = (0, 0) and negative elsewhere: signed
    Gp, Gc = np.array([[0.0, -1.0]]), np.array([[2.0, -0.5]])
    Xp, Xc = np.zeros((1, 1)), np.ones((1, 1))
    assert not located_rows(Gp, Gc)[0]
    assert located_rows(Gp, Gc, np.array([True, True]))[0]
    assert crossing_points(Xp, Xc, Gp, Gc, np.array([True, True]))[0, 0] == T_CLIP
    # signed or not, the second constraint never crossed
    assert not located_rows(Gp, Gc, np.array([False, True]))[0]


def test_path_problems_have_no_located_crossing_so_their_runs_are_unchanged():
    from pymoo_abc.cli.registry import get_problem_spec

    problem = get_problem_spec("case1").build()

    def run(b):
        res = minimize(problem, _Phases(boundary_search=b), ("n_eval", 600), seed=2)
        return res.F, res.algorithm

    (F_on, algo), (F_off, _) = run(1.0), run(0.0)
    np.testing.assert_array_equal(F_on, F_off)
    assert algo.n_boundary == 0 and all(p != BOUNDARY for p, _ in algo.batches)


def test_crossing_points_fall_back_to_the_midpoint_and_stay_off_the_ends():
    Xp, Xc = np.zeros((3, 2)), np.full((3, 2), 2.0)
    Gp = np.array([[0.5], [-1e-9], [-10.0]])  # row 0 was not feasible: nothing crossed
    Gc = np.array([[1.0], [10.0], [1e-9]])
    M = crossing_points(Xp, Xc, Gp, Gc)
    np.testing.assert_allclose(M[:, 0], [1.0, 2 * T_CLIP, 2 * (1 - T_CLIP)])
    np.testing.assert_allclose(crossing_points(Xp, Xc), 1.0)  # equality constraints only
    G0 = np.zeros((3, 0))
    np.testing.assert_allclose(crossing_points(Xp, Xc, G0, G0), 1.0)


# ---------------------------------------------------------------- in a run


class _Phases(AMOABC):
    """Records every batch's phase and size (read them on ``res.algorithm``)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.batches = []

    def _infill(self):
        pop = super()._infill()
        self.batches.append((self.phase, len(pop)))
        return pop


@pytest.mark.parametrize("one_batch", [True, False])
def test_boundary_phase_runs_between_onlookers_and_scouts_on_tnk(one_batch):
    algo = _Phases(n_sources=20, one_batch=one_batch)
    algo = minimize(get_problem("tnk"), algo, ("n_eval", 3000), seed=1).algorithm
    phases = [p for p, _ in algo.batches]
    sizes = [n for p, n in algo.batches if p == BOUNDARY]
    assert len(sizes) > 20
    assert max(sizes) <= 20  # boundary_search=1.0: at most n_sources per cycle
    for i, p in enumerate(phases):
        if p == BOUNDARY:  # after the onlookers, which are in the employed batch or not
            assert phases[i - 1] == ("employed" if one_batch else "onlooker")


class _Carried(AMOABC):
    """Records, after each boundary batch, how many crossings wait for the next cycle."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.carried = []

    def _advance(self, infills=None, **kwargs):
        boundary = self.phase == BOUNDARY
        out = super()._advance(infills=infills, **kwargs)
        if boundary:
            self.carried.append(sum(len(c[0]) for c in self._crossings))
        return out


def test_boundary_candidates_that_crossed_again_pair_in_the_next_cycle():
    algo = minimize(get_problem("tnk"), _Carried(), ("n_eval", 3000), seed=1).algorithm
    assert sum(n > 0 for n in algo.carried) > 10  # false position iterates over cycles


def test_boundary_search_brings_tnks_archive_onto_the_boundary():
    problem = get_problem("tnk")

    def closeness(b):
        res = minimize(problem, AMOABC(boundary_search=b), ("n_eval", 3000), seed=1)
        G = problem.evaluate(res.X, return_values_of=["G"])
        return np.median(np.abs(G).min(axis=1)), len(res.F)

    (on, n_on), (off, n_off) = closeness(1.0), closeness(0.0)
    # measured at seeds 1-3: median |g| 4e-5 to 8e-5 on, 0.0080-0.0153 off; 69-76 points
    # archived against 23-25
    assert on < off / 2
    assert n_on > n_off


def test_boundary_search_changes_nothing_on_an_unconstrained_problem():
    def run(b):
        res = minimize(get_problem("zdt1"), _Phases(boundary_search=b), ("n_eval", 2000), seed=4)
        return res.F, res.algorithm.batches

    (F_on, batches), (F_off, _) = run(1.0), run(0.0)
    np.testing.assert_array_equal(F_on, F_off)
    assert all(p != BOUNDARY for p, _ in batches)


def test_the_phase_is_large_where_the_front_is_on_the_boundary_and_small_where_not():
    def spent(name):
        algo = minimize(get_problem(name), _Phases(), ("n_eval", 3000), seed=2).algorithm
        return sum(n for p, n in algo.batches if p == BOUNDARY)

    # TNK's front is the boundary: measured 697-745 of 3000 evaluations at seeds 1-3 (946-950
    # with epsilon_until=0: under the epsilon schedule fewer moves count as crossing). BNH's
    # front is mostly inside: few moves cross to where the archive would take them (10-37
    # candidates, seeds 1-3)
    assert spent("tnk") > 500
    assert spent("bnh") < 100


def test_the_cap_shrinks_by_the_boundary_candidates_credit_over_the_moves():
    problem = get_problem("tnk")
    algo = AMOABC(boundary_search=0.8)
    algo.setup(problem, termination=("n_eval", 1000), seed=1)
    for _ in range(3):
        pop = algo.ask()
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    X = np.random.default_rng(0).random((40, 2))
    for p, expected in [(0.5, 20), (0.1, 2), (0.9, 20), (0.01, 1)]:
        algo.boundary_credit.p = p
        algo._crossings = [(np.arange(40) % 25, X)]
        parents, M = algo._boundary_candidates()
        # at most boundary_search * n_sources = 20, times min(1, p / (1 - p)), at least 1
        assert len(parents) == len(M) == expected
        assert algo._crossings == []
        # a subset of the kept points, each with its own source
        rows = [int(np.flatnonzero((X == m).all(axis=1))[0]) for m in M]
        assert len(set(rows)) == expected and np.array_equal(parents, np.array(rows) % 25)


class _EqualityOnly(Problem):
    """min (x0, 1 - x0) subject to x1 = 0.5 (within pymoo's tolerance)."""

    def __init__(self):
        super().__init__(n_var=2, n_obj=2, n_eq_constr=1, xl=0.0, xu=1.0)

    def _evaluate(self, X, out, *args, **kwargs):
        out["F"] = np.column_stack([X[:, 0], 1 - X[:, 0] + (X[:, 1] - 0.5) ** 2])
        out["H"] = X[:, 1:2] - 0.5


def test_boundary_search_with_equality_constraints_only_runs_reproducibly():
    def run():
        return minimize(_EqualityOnly(), AMOABC(), ("n_eval", 1500), seed=3).F

    F = run()
    np.testing.assert_array_equal(F, run())
    assert len(F) > 0


def test_boundary_search_ask_tell_equals_minimize():
    problem = get_problem("tnk")
    res = minimize(problem, AMOABC(), ("n_eval", 1200), seed=5)
    algo = AMOABC()
    algo.setup(problem, termination=("n_eval", 1200), seed=5)
    while algo.has_next():
        pop = algo.ask()
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    np.testing.assert_array_equal(algo.result().F, res.F)


@pytest.mark.parametrize("value", [-0.1, 1.5, np.nan, "on"])
def test_boundary_search_rejects_bad_values(value):
    with pytest.raises((ValueError, TypeError), match="boundary_search"):
        AMOABC(boundary_search=value)
