"""Tests for problems/prioritized/planner.py: prioritized_plan, the order and its restarts."""

import numpy as np
import pytest
import shapely

from problems import MultiRobotPathProblem
from problems.geometry import min_sync_distance
from problems.prioritized import prioritized_plan
from problems.prioritized.planner import default_order
from problems.prioritized.state import PlanState
from problems.trajectory import schedule

N_WP = 6
ARENAS = ["aisle_swap", "crossing", "crossing10", "narrow_aisle", "ring6", "rooms"]


@pytest.fixture(scope="module", params=ARENAS)
def planned(request):
    arena = request.getfixturevalue(request.param)
    return arena, prioritized_plan(arena, N_WP)


def test_plan_is_collision_free_exactly_and_sampled(planned, dense_min_distance):
    arena, plan = planned
    assert plan.feasible
    assert plan.conflicts.shape == (0, 2) and len(plan.in_obstacles) == 0
    times, points = schedule(plan.paths, plan.delays, plan.waits)
    exact = float(min_sync_distance(points[None], times[None])[0])
    assert exact >= arena.min_separation
    sampled = dense_min_distance(plan)
    assert sampled >= arena.min_separation
    assert sampled - exact <= 2 * 0.002 + 1e-9  # sampling can only overestimate, by <= 2 dt


def test_plan_avoids_obstacles_independently(planned):
    arena, plan = planned
    core = arena.blocked.buffer(-1e-7)
    lines = shapely.linestrings(plan.paths)
    assert np.all(shapely.length(shapely.intersection(lines, core)) <= 1e-9)
    assert np.allclose(plan.paths[:, 0], arena.starts)
    assert np.allclose(plan.paths[:, -1], arena.targets)


def test_plan_encodes_to_a_feasible_timed_problem(planned):
    arena, plan = planned
    problem = MultiRobotPathProblem(arena, N_WP, ("length", "makespan"), timing="waits")
    x = problem.encode(plan.paths, plan.delays[None], plan.waits[None])
    out = problem.evaluate(x, return_as_dictionary=True)
    assert np.all(out["G"] <= 0)
    assert out["F"][0, 0] == pytest.approx(plan.length, rel=1e-12)
    assert out["F"][0, 1] == pytest.approx(plan.makespan, rel=1e-12)
    assert plan.length >= problem.reference_lengths().sum() - 1e-9


@pytest.mark.parametrize("timing", ["none", "departure"])
def test_timing_models_restrict_the_plan(crossing, timing):
    plan = prioritized_plan(crossing, N_WP, timing=timing)
    assert plan.feasible
    assert np.all(plan.waits == 0)
    if timing == "none":
        assert np.all(plan.delays == 0)


def test_a_blocked_robot_moves_earlier_in_the_order(trap):
    plan = prioritized_plan(trap, 4)
    assert plan.feasible and plan.restarts >= 1
    assert list(plan.order) == [1, 0]
    stuck = prioritized_plan(trap, 4, max_restarts=0)
    assert not stuck.feasible
    assert stuck.conflicts.tolist() == [[0, 1]]


def test_given_order_is_used_and_random_order_is_seeded(crossing):
    assert list(prioritized_plan(crossing, 4, order=[3, 2, 1, 0]).order) == [3, 2, 1, 0]
    a = prioritized_plan(crossing, 4, order="random", rng=np.random.default_rng(5))
    b = prioritized_plan(crossing, 4, order="random", rng=np.random.default_rng(5))
    assert np.array_equal(a.order, b.order) and np.array_equal(a.paths, b.paths)


def test_default_order_is_longest_first_with_ties_by_index(crossing):
    state = PlanState(crossing, 4, "waits", 10.0, 2.0)
    order = default_order(state)
    assert sorted(order.tolist()) == [0, 1, 2, 3]
    assert np.all(np.diff(state.ref_len[order]) <= 0)
    assert order.tolist()[2:] == [0, 1]  # the two diagonals (longer) first; 0 and 1 tie
    assert list(prioritized_plan(crossing, 4).order) == order.tolist()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"n_waypoints": 0}, "n_waypoints"),
        ({"n_waypoints": 4.0}, "n_waypoints"),  # an integral float is not an integer
        ({"timing": "sometimes"}, "timing"),
        ({"order": [0, 0, 1, 2]}, "order"),
        ({"order": "first"}, "order"),
        ({"order": "random"}, "rng"),
        ({"max_wait": -1.0}, "max_wait"),
        ({"max_restarts": -1}, "max_restarts"),
        ({"max_restarts": 2.0}, "max_restarts"),
        ({"detour_cost": float("nan")}, "detour_cost"),
        ({"detour_cost": True}, "detour_cost"),
        ({"lanes": "yes"}, "lanes"),
        ({"rng": 3}, "rng"),
    ],
)
def test_bad_plan_arguments_name_the_parameter(crossing, kwargs, name):
    args = {"n_waypoints": 4, **kwargs}
    with pytest.raises(ValueError, match=name):
        prioritized_plan(crossing, args.pop("n_waypoints"), **args)


def test_bad_arena_and_unknown_keywords_raise(crossing):
    with pytest.raises(ValueError, match="arena"):
        prioritized_plan("crossing", 4)
    with pytest.raises(TypeError):
        prioritized_plan(crossing, 4, colour="red")
