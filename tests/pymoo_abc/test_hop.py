"""Hops: stuck sources replay a recent successful step length (``hop_rate``, ``pymoo_abc.hop``)."""

import numpy as np
import pytest
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.hop import (
    AUTO_HOP_RATE,
    AUTO_HOP_VARS,
    HOP_MEMORY,
    HOP_WINDOW,
    StepMemory,
    auto_hop_rate,
    hop,
    range_of,
    relative_steps,
)


def run(problem="zdt4", n_eval=3000, seed=1, **kw):
    problem = get_problem(problem) if isinstance(problem, str) else problem
    return minimize(problem, AMOABC(**kw), ("n_eval", n_eval), seed=seed)


# ---------------------------------------------------------------- the memory


def test_memory_keeps_the_steps_of_at_least_the_threshold_in_row_major_order():
    m = StepMemory(threshold=0.02)
    m.record(np.array([[0.3, 0.0, 0.02], [0.019, 0.5, 0.0]]), cycle=4)
    assert m.lengths.tolist() == [0.3, 0.02, 0.5] and m.cycles.tolist() == [4, 4, 4]
    m.record(np.zeros((2, 3)), cycle=5)  # nothing large: nothing kept
    assert len(m) == 3


def test_a_zero_threshold_keeps_only_steps_that_moved():
    m = StepMemory(threshold=0.0)
    m.record(np.array([[0.0, 1e-9]]), cycle=1)
    assert m.lengths.tolist() == [1e-9]


def test_memory_keeps_the_latest_and_forgets_after_the_window():
    m = StepMemory(size=4, window=3)
    m.record(np.array([[0.1, 0.2, 0.3]]), cycle=1)
    m.record(np.array([[0.4, 0.5]]), cycle=2)
    assert m.lengths.tolist() == [0.2, 0.3, 0.4, 0.5]  # the oldest dropped
    assert m.recent(4).tolist() == [0.2, 0.3, 0.4, 0.5]
    assert m.recent(5).tolist() == [0.4, 0.5]  # cycle 1 is more than 3 cycles old
    assert m.recent(6).tolist() == []


def test_default_memory_size_and_window():
    m = StepMemory()
    assert (m.size, m.window) == (HOP_MEMORY, HOP_WINDOW) == (50, 10)


def test_relative_steps_share_of_the_range_and_zero_for_a_fixed_variable():
    xl, xu = np.array([0.0, -5.0, 2.0]), np.array([1.0, 5.0, 2.0])
    X, Y = np.array([[0.5, 0.0, 2.0]]), np.array([[0.25, 5.0, 2.0]])
    assert range_of(xl, xu).tolist() == [1.0, 10.0, 1.0]
    with np.errstate(all="raise"):
        assert relative_steps(X, Y, range_of(xl, xu)).tolist() == [[0.25, 0.5, 0.0]]


# ---------------------------------------------------------------- the hop


def test_a_hop_moves_one_variable_by_a_remembered_length_of_its_range():
    rng = np.random.default_rng(3)
    xl, xu = np.array([0.0, -5.0, 0.0, 10.0]), np.array([1.0, 5.0, 4.0, 20.0])
    X = (xl + xu) / 2 + np.zeros((200, 4))
    lengths = np.array([0.1, 0.25])
    out = hop(X, lengths, xl, xu, rng)
    moved = out != X
    assert np.all(moved.sum(axis=1) == 1)
    rel = (np.abs(out - X) / (xu - xl))[moved]
    assert np.allclose(np.sort(np.unique(np.round(rel, 12))), lengths)
    assert (out > X).any() and (out < X).any()  # both directions
    assert set(np.flatnonzero(moved.any(axis=0))) == {0, 1, 2, 3}  # every variable


def test_a_hop_stays_inside_the_bounds():
    rng = np.random.default_rng(0)
    xl, xu = np.zeros(2), np.ones(2)
    out = hop(np.array([[0.0, 1.0]] * 50), np.array([0.9]), xl, xu, rng)
    assert np.all(out >= xl) and np.all(out <= xu)


def test_a_hop_is_reproducible_from_the_generator():
    args = (np.full((5, 3), 0.5), np.array([0.1, 0.2]), np.zeros(3), np.ones(3))
    a = hop(*args, np.random.default_rng(7))
    assert np.array_equal(a, hop(*args, np.random.default_rng(7)))
    assert not np.array_equal(a, hop(*args, np.random.default_rng(8)))


# ---------------------------------------------------------------- in the colony


def test_auto_hops_a_quarter_up_to_100_variables_and_not_beyond():
    assert auto_hop_rate(AUTO_HOP_VARS) == AUTO_HOP_RATE == 0.25
    assert auto_hop_rate(AUTO_HOP_VARS + 1) == 0.0
    assert run("zdt4", n_eval=500).algorithm.hop_rate_ == 0.25
    wide = run(get_problem("zdt1", n_var=101), n_eval=500).algorithm
    assert wide.hop_rate_ == 0.0 and wide.step_memory is None and wide.n_hop == 0


@pytest.mark.parametrize("value", [-0.1, 1.5, float("nan"), "often", None])
def test_hop_rate_must_be_a_share_or_auto(value):
    expected = "hop_rate must be a finite number >= 0 and <= 1 or 'auto'"
    with pytest.raises(ValueError, match=expected):
        AMOABC(hop_rate=value)


def test_stuck_sources_hop_and_the_memory_holds_recent_large_steps():
    algo = run("zdt4", n_eval=3000, hop_rate=0.5).algorithm
    assert algo.n_hop > 0
    m = algo.step_memory
    assert 0 < len(m) <= HOP_MEMORY
    assert np.all(m.lengths >= algo.min_step) and np.all(m.lengths <= 1)


def test_while_nothing_is_feasible_every_stuck_candidate_hops():
    # C1-DTLZ1 starts infeasible: the colony minimises the violation, DTLZ1's g
    problem = get_problem("c1dtlz1", n_var=7, n_obj=3)
    algo = AMOABC()
    algo.setup(problem, termination=("n_eval", 10000), seed=1)  # seed 1 gets feasible in the run
    seen = {True: [0, 0], False: [0, 0]}  # archive feasible -> [stuck rows, hops]
    while algo.has_next():
        hops = algo.n_hop
        pop = algo.ask()  # asking changes neither the archive nor the memory
        usable = algo.n_iter is not None and len(algo.step_memory.recent(algo.n_iter)) > 0
        if algo.phase in ("employed", "onlooker") and usable:
            feasible = algo.pareto_archive.feasible
            stuck = int((algo.trials[algo._parents] >= algo.stuck_after()).sum())
            seen[feasible][0] += stuck
            seen[feasible][1] += algo.n_hop - hops
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    assert seen[False][0] > 0 and seen[False][1] == seen[False][0]  # all of them
    assert seen[True][0] > 0 and 0 < seen[True][1] < seen[True][0]  # a share


def test_no_hop_while_no_source_is_stuck_or_without_mutation():
    assert run("zdt1", n_eval=2000, mutate_after=10**9).algorithm.n_hop == 0
    assert run("zdt1", n_eval=2000, mutation=None).algorithm.n_hop == 0


def test_rate_0_is_the_algorithm_without_hops_draw_for_draw():
    # a stuck source that does not hop is mutated as before, and nothing else draws: with
    # hop_rate=0 no random number goes to the hops, and an empty memory draws none either
    off = run("zdt4", hop_rate=0).F
    assert np.array_equal(run("zdt4", hop_rate=0.0).F, off)
    assert not np.array_equal(run("zdt4").F, off)
    algo = run("zdt4", hop_rate=0).algorithm
    assert algo.step_memory is None and algo.n_hop == 0


def test_hops_are_reproducible_from_the_seed():
    a = run("dtlz1", n_eval=2000, seed=4).F
    assert np.array_equal(a, run("dtlz1", n_eval=2000, seed=4).F)


# ---------------------------------------------------------------- quality floors


def test_quality_floor_on_dtlz1():
    # median over seeds 1-5 measured 1.12 with the hops (0.0004 without them: 0.23, 0, 0,
    # 0.0004, 0.20); over seeds 1-11 HV > 0 in 11 seeds with them, in 8 without
    ref = np.full(3, 1.1)
    problem = get_problem("dtlz1", n_obj=3)
    hv = []
    for seed in range(1, 6):
        F = run(problem, n_eval=10000, seed=seed).F
        hv.append(HV(ref_point=ref)(F / 0.5))  # the front's nadir is 0.5 in every objective
    assert np.median(hv) > 0.5
