"""Segment moves (contiguous runs moved as one piece) and the larger initial sample."""

import numpy as np
import pytest
from pymoo.core.problem import Problem
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.search import neighbour_move, segment_mask
from pymoo_abc.selection import best_sources


def runs(mask):
    """(start, end, number of runs) of each row of a boolean mask."""
    edges = np.diff(np.pad(mask.astype(int), ((0, 0), (1, 1))), axis=1)
    n_runs = (edges == 1).sum(axis=1)
    return edges.argmax(axis=1), edges.argmin(axis=1), n_runs


# ---------------------------------------------------------------- the mask


@pytest.mark.parametrize("n_var", [2, 3, 24, 280])
def test_segment_mask_is_one_proper_run(n_var):
    m = segment_mask(4000, n_var, np.random.default_rng(0))
    start, end, n_runs = runs(m)
    assert m.shape == (4000, n_var) and np.all(n_runs == 1)
    length = m.sum(axis=1)
    assert np.all(length >= 1) and np.all(length < n_var)  # never empty, never the whole vector
    assert np.array_equal(length, end - start)


def test_segment_mask_covers_every_start_and_end_with_mean_length_a_third():
    n_var = 12
    m = segment_mask(60000, n_var, np.random.default_rng(1))
    start, end, _ = runs(m)
    assert set(start) == set(range(n_var)) and set(end) == set(range(1, n_var + 1))
    # (s, e) uniform over the pairs 0 <= s < e <= n_var: mean length (n_var + 2) / 3
    assert m.sum(axis=1).mean() == pytest.approx((n_var + 2) / 3, rel=0.02)


def test_segment_mask_single_variable_and_bad_size():
    assert segment_mask(5, 1, np.random.default_rng(0)).all()
    with pytest.raises(ValueError, match="n_var"):
        segment_mask(5, 0, np.random.default_rng(0))


def test_segment_mask_is_reproducible():
    a = segment_mask(50, 9, np.random.default_rng(7))
    b = segment_mask(50, 9, np.random.default_rng(7))
    assert np.array_equal(a, b)


def test_row_coefficients_move_the_run_as_one_piece():
    X = np.array([[1.0, 2.0, 3.0, 4.0]])
    Xk = np.array([[0.0, 1.0, 1.0, 0.0]])
    A = np.array([[5.0, 6.0, 7.0, 8.0]])
    mask = np.array([[False, True, True, False]])
    # phi = 0, psi = 1: the guide's run copied into the source (a two-point crossover)
    v = neighbour_move(X, Xk, np.zeros((1, 1)), mask, A, np.ones((1, 1)))
    assert np.array_equal(v, [[1.0, 6.0, 7.0, 4.0]])
    # one phi for the run: x + phi (x - x_k) on the run only
    v = neighbour_move(X, Xk, np.full((1, 1), 0.5), mask)
    assert np.allclose(v, [[1.0, 2.5, 4.0, 4.0]])


# ---------------------------------------------------------------- the algorithm


class Box(Problem):
    """Two objectives over a box so wide that no move is ever clipped."""

    def __init__(self, n_var=20):
        super().__init__(n_var=n_var, n_obj=2, xl=-1e6, xu=1e6)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([np.sum(x**2, axis=1), np.sum((x - 1) ** 2, axis=1)])


def changed_rows(**kw):
    """Each employed candidate's changed variables, after the initial colony (ask/tell)."""
    problem = Box()
    algo = AMOABC(n_sources=30, one_batch=False, **kw)
    algo.setup(problem, termination=("n_eval", 10000), seed=3)
    pop = algo.ask()
    algo.evaluator.eval(problem, pop)
    algo.tell(infills=pop)
    cand = algo.ask()
    return cand.get("X") != algo._X[algo._parents]


def test_segment_rate_one_moves_only_contiguous_runs():
    changed = changed_rows(segment_rate=1.0)
    _, _, n_runs = runs(changed)
    assert np.all(n_runs == 1)
    assert changed.sum(axis=1).mean() > 3  # runs, not the single dimensions of dim_rate 0.1


def test_segment_rate_zero_is_the_per_dimension_move():
    changed = changed_rows(segment_rate=0.0, dim_rate=0.3)
    _, _, n_runs = runs(changed)
    assert np.any(n_runs > 1)  # scattered dimensions, as Eq. 6's mask draws them


def test_segment_rate_share_of_moves():
    changed = changed_rows(segment_rate=0.5, dim_rate=0.0)  # per-dimension move: one variable
    segment_like = changed.sum(axis=1) > 1
    assert 0 < segment_like.sum() < len(changed)


def test_segment_moves_run_reproducibly_and_stay_good_on_zdt3():
    from pymoo.indicators.hv import HV

    kw = {"segment_rate": 0.5, "segment_guidance": 3.0}
    a = minimize(get_problem("zdt3"), AMOABC(**kw), ("n_eval", 4000), seed=2)
    b = minimize(get_problem("zdt3"), AMOABC(**kw), ("n_eval", 4000), seed=2)
    assert np.array_equal(a.F, b.F)
    assert HV(ref_point=np.full(2, 1.1))(a.F) > 1.2  # measured 1.32-1.33 at 10,000 evaluations


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"segment_rate": 1.5}, "segment_rate"),
        ({"segment_rate": -0.1}, "segment_rate"),
        ({"segment_rate": "often"}, "segment_rate"),
        ({"segment_guidance": -1}, "segment_guidance"),
        ({"segment_guidance": float("nan")}, "segment_guidance"),
        ({"n_initial": 0}, "n_initial"),
        ({"n_initial": 2.5}, "n_initial"),
        ({"n_sources": 10, "n_initial": 9}, "n_initial"),
    ],
)
def test_bad_values(kwargs, name):
    with pytest.raises(ValueError, match=name):
        AMOABC(**kwargs)


# ---------------------------------------------------------------- the initial sample


def test_initial_sample_is_evaluated_and_its_best_become_sources():
    problem = get_problem("zdt1")
    algo = AMOABC(n_sources=10, n_initial=40)
    algo.setup(problem, termination=("n_eval", 1000), seed=5)
    pop = algo.ask()
    assert len(pop) == 40
    algo.evaluator.eval(problem, pop)
    algo.tell(infills=pop)
    F = pop.get("F")
    assert algo.evaluator.n_eval == 40 and len(algo.pop) == 10
    assert np.array_equal(algo._F, F[np.sort(best_sources(F, np.zeros(40), 10))])


def test_default_initial_sample_is_four_per_source_and_arrays_are_used_whole():
    problem = get_problem("zdt1")
    algo = AMOABC(n_sources=6)
    algo.setup(problem, termination=("n_eval", 1000), seed=5)
    assert len(algo.ask()) == 24
    X = np.random.default_rng(0).random((6, 30))
    res = minimize(problem, AMOABC(n_sources=6, sampling=X), ("n_eval", 6), seed=1)
    assert res.algorithm.evaluator.n_eval == 6


def test_budget_smaller_than_the_initial_sample():
    res = minimize(get_problem("zdt1"), AMOABC(n_sources=10), ("n_eval", 30), seed=1)
    assert res.algorithm.evaluator.n_eval == 30 and len(res.algorithm.pop) == 10


# ---------------------------------------------------------------- best_sources


def test_best_sources_ranks_feasible_fronts_then_violation():
    F = np.array(
        [
            [3.0, 3.0],  # 0: front 2
            [1.0, 4.0],  # 1: front 1, boundary
            [2.0, 2.0],  # 2: front 1, interior
            [4.0, 1.0],  # 3: front 1, boundary
            [0.0, 0.0],  # 4: infeasible, 0.5
            [0.0, 0.0],  # 5: infeasible, 0.1
            [np.nan, 0.0],  # 6: invalid
            [2.5, 2.5],  # 7: front 2... dominated by 2 only, dominates 0
        ]
    )
    CV = np.array([0, 0, 0, 0, 0.5, 0.1, 0, 0])
    order = best_sources(F, CV, 8)
    assert set(order[:2]) == {1, 3} and order[2] == 2  # boundary points first
    assert list(order[3:]) == [7, 0, 5, 4, 6]
    assert list(best_sources(F, CV, 3)) == list(order[:3])


def test_segment_mask_slides_onto_a_live_dimension():
    rng = np.random.default_rng(2)
    live = np.zeros((400, 30), bool)
    live[:, 25] = True
    m = segment_mask(400, 30, rng, live)
    assert np.all((m & live).any(axis=1))
    # still one contiguous run per row, of the length first drawn (never all 30)
    d = np.diff(np.pad(m.astype(int), ((0, 0), (1, 1))), axis=1)
    assert np.all((d == 1).sum(axis=1) == 1) and np.all(m.sum(axis=1) < 30)
    same = segment_mask(400, 30, np.random.default_rng(2), np.ones((400, 30), bool))
    assert np.array_equal(same, segment_mask(400, 30, np.random.default_rng(2)))


def test_no_null_moves_when_sources_are_copies():
    """Sources that agree in most variables still give moves that change something."""

    class TwoSpheres(Problem):
        def __init__(self):
            super().__init__(n_var=50, n_obj=2, xl=-1.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = np.column_stack([(x**2).sum(axis=1), ((x - 0.5) ** 2).sum(axis=1)])

    X = np.zeros((20, 50))
    X[:, :2] = np.linspace(0.1, 0.5, 20)[:, None]  # the sources differ in 2 variables only
    nulls = []
    for seed in range(1, 6):
        algo = AMOABC(n_sources=20, sampling=X, n_initial=20, dim_rate=0.0, guidance=0.0,
                      min_step=0)  # the moves themselves, not their recombination
        algo.setup(TwoSpheres(), seed=seed)
        algo.next()  # the initial sample becomes the sources
        V = algo._neighbours(np.arange(20))
        nulls.append(np.all(V == algo._X, axis=1).mean())
    # a random dimension misses both live ones 96 % of the time (0.9-1.0 of the moves were
    # null before); now every move changes one of them
    assert np.mean(nulls) == 0.0
