"""Tests for problems/problem.py: MultiRobotPathProblem."""

import numpy as np
import pytest
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize

from problems import Arena, MultiRobotPathProblem, ReferencePathSampling, load_arena, shortest_path

# a 2 x 2 square obstacle in the middle of a 10 x 10 map, point robots
SQUARE = [(4, 4), (6, 4), (6, 6), (4, 6)]


def square_arena(**kw):
    kw.setdefault("robots", [((1, 5), (9, 5)), ((5, 1), (5, 9))])
    return Arena(bounds=(0, 0, 10, 10), obstacles=[SQUARE], **kw)


def evaluate(problem, paths):
    out = problem.evaluate(problem.encode(paths), return_values_of=["F", "G"])
    return out[0], out[1]


def test_sizes_bounds_and_attributes():
    problem = MultiRobotPathProblem(square_arena(), n_waypoints=3, objectives=["length"])
    assert problem.n_var == 2 * 3 * 2
    assert problem.n_obj == 1
    assert problem.n_ieq_constr == 4  # per robot: inside obstacles, separation shortfall
    assert problem.objectives == ("length",)
    assert problem.n_waypoints == 3
    np.testing.assert_array_equal(problem.xl, [0, 0] * 6)
    np.testing.assert_array_equal(problem.xu, [10, 10] * 6)


def test_decode_encode_round_trip():
    problem = MultiRobotPathProblem(load_arena("case3"), n_waypoints=4)
    rng = np.random.default_rng(0)
    X = rng.uniform(problem.xl, problem.xu, (7, problem.n_var))
    paths = problem.decode(X)
    assert paths.shape == (7, 5, 6, 2)
    np.testing.assert_array_equal(paths[:, :, 0], np.broadcast_to(problem.arena.starts, (7, 5, 2)))
    np.testing.assert_array_equal(
        paths[:, :, -1], np.broadcast_to(problem.arena.targets, (7, 5, 2))
    )
    np.testing.assert_array_equal(problem.encode(paths), X)
    one = problem.decode(X[0])
    assert one.shape == (1, 5, 6, 2)  # always 4-D
    np.testing.assert_array_equal(problem.encode(one[0]), X[:1])  # 3-D input accepted


def test_encode_and_decode_validation():
    problem = MultiRobotPathProblem(square_arena(), n_waypoints=2)
    paths = problem.decode(np.full(problem.n_var, 3.0))
    with pytest.raises(ValueError, match="paths must have shape"):
        problem.encode(paths[:, :, 1:])
    bad = paths.copy()
    bad[0, 1, 0] = (0, 0)
    with pytest.raises(ValueError, match="robot 1: polyline does not begin at its start"):
        problem.encode(bad)
    bad = paths.copy()
    bad[0, 0, -1] = (0, 0)
    with pytest.raises(ValueError, match="robot 0: polyline does not end at its target"):
        problem.encode(bad)
    with pytest.raises(ValueError, match="X must have shape"):
        problem.decode(np.zeros((2, 3)))


def test_constructor_validation():
    arena = square_arena()
    with pytest.raises(ValueError, match=r"unknown objective\(s\) \['speed', 'fun'\]"):
        MultiRobotPathProblem(arena, objectives=("length", "speed", "fun"))
    with pytest.raises(ValueError, match=r"^n_waypoints must be an integer >= 1, got 0$"):
        MultiRobotPathProblem(arena, n_waypoints=0)
    with pytest.raises(ValueError, match=r"^n_waypoints must be an integer >= 1, got 2.5$"):
        MultiRobotPathProblem(arena, n_waypoints=2.5)
    with pytest.raises(ValueError, match=r"^n_waypoints must be an integer >= 1, got 3.0$"):
        MultiRobotPathProblem(arena, n_waypoints=3.0)
    assert MultiRobotPathProblem(arena, n_waypoints=np.int64(3)).n_waypoints == 3
    with pytest.raises(ValueError, match="at least one objective"):
        MultiRobotPathProblem(arena, objectives=())
    with pytest.raises(ValueError, match="repeat"):
        MultiRobotPathProblem(arena, objectives=("length", "length"))
    with pytest.raises(ValueError, match="arena must be an Arena"):
        MultiRobotPathProblem("case3")
    with pytest.raises(TypeError, match="colour"):
        MultiRobotPathProblem(arena, colour="red")


def test_edge_touching_is_feasible_and_crossing_is_not():
    arena = square_arena(robots=[((1, 5), (9, 5))])
    problem = MultiRobotPathProblem(arena, n_waypoints=3, objectives=("length", "smoothness"))
    hugging = [[[1, 5], [4, 4], [5, 4], [6, 4], [9, 5]]]  # corner, along the bottom edge, corner
    crossing = [[[1, 5], [3, 5], [5, 5], [7, 5], [9, 5]]]  # straight through the square
    corner = [[[1, 5], [4, 6], [4, 6], [6, 6], [9, 5]]]  # zero-length segment at a corner
    F, G = evaluate(problem, np.array([hugging, crossing, corner], float))
    assert G.shape == (3, 1)  # one robot: no separation column
    assert G[0, 0] == 0.0
    assert G[1, 0] == pytest.approx(2.0)
    assert G[2, 0] == 0.0
    assert F[1, 0] == pytest.approx(8.0)
    assert F[1, 1] == pytest.approx(0.0)


def test_separation_constraint_fires_when_robots_meet():
    arena = Arena(
        bounds=(0, 0, 10, 10),
        obstacles=[[(8, 8), (9, 8), (9, 9)]],
        robots=[((1, 5), (9, 5)), ((9, 4.9), (1, 4.9))],
        robot_radius=0.1,
    )
    problem = MultiRobotPathProblem(arena, n_waypoints=1, objectives=("length",))
    head_on = [[[1, 5], [5, 5], [9, 5]], [[9, 4.9], [5, 4.9], [1, 4.9]]]
    detour = [[[1, 5], [5, 8], [9, 5]], [[9, 4.9], [5, 1], [1, 4.9]]]
    _, G = evaluate(problem, np.array([head_on, detour], float))
    assert G[0, -1] == pytest.approx(0.2 - 0.1)  # centres pass 0.1 apart, need 0.2
    assert G[1, -1] == 0.0


def test_separation_constraint_sees_a_robot_waiting_at_its_target():
    arena = Arena(
        bounds=(0, 0, 10, 10),
        obstacles=[[(8, 8), (9, 8), (9, 9)]],
        robots=[((1, 5), (9, 5)), ((5, 4), (5, 5))],
        robot_radius=0.1,
    )
    problem = MultiRobotPathProblem(arena, n_waypoints=1, objectives=("length",))
    paths = np.array([[[[1, 5], [5, 5], [9, 5]], [[5, 4], [5, 4.5], [5, 5]]]], float)
    _, G = evaluate(problem, paths)
    assert G[0, -1] == pytest.approx(0.2)  # robot 0 runs through robot 1, parked at (5, 5)


def test_exact_reference_paths_are_feasible():
    arena = load_arena("case2_three")
    problem = MultiRobotPathProblem(arena, n_waypoints=6)
    X = ReferencePathSampling(fraction_exact=1.0)._do(
        problem, 1, random_state=np.random.default_rng(0)
    )
    G = problem.evaluate(X, return_values_of=["G"])
    assert np.all(G[0, :-1] == 0.0)  # hugging the inflated corners is no collision
    lengths = problem.reference_lengths()
    assert lengths.shape == (3,)
    assert lengths[1] == pytest.approx(shortest_path(arena, 1)[0])
    F = problem.evaluate(X, return_values_of=["F"])
    # a feasible path is never shorter than the exact optimum; the resampled one is close
    assert lengths.sum() - 1e-9 <= F[0, 0] <= 1.01 * lengths.sum()


def test_objective_columns_follow_the_requested_order():
    arena = load_arena("case3")
    a = MultiRobotPathProblem(arena, n_waypoints=3, objectives=("makespan", "length"))
    b = MultiRobotPathProblem(arena, n_waypoints=3, objectives=("length", "makespan"))
    X = np.random.default_rng(1).uniform(a.xl, a.xu, (5, a.n_var))
    Fa = a.evaluate(X, return_values_of=["F"])
    Fb = b.evaluate(X, return_values_of=["F"])
    np.testing.assert_allclose(Fa, Fb[:, ::-1])
    assert np.all(Fa[:, 0] <= Fa[:, 1])  # the longest robot path is at most the total


def test_runs_with_pymoo_nsga2():
    problem = MultiRobotPathProblem(
        load_arena("case1"), n_waypoints=2, objectives=("length", "separation")
    )
    res = minimize(problem, NSGA2(pop_size=12), ("n_gen", 4), seed=1, verbose=False)
    assert res.algorithm.evaluator.n_eval == 48
    assert res.F is not None and res.F.shape[1] == 2
    assert problem.decode(res.X).shape[1:] == (2, 4, 2)


# --- the timed model ----------------------------------------------------------------------------


def crossing_arena():
    """Robot 0 goes right along y = 5, robot 1 up along x = 5: they meet at (5, 5) at t = 4."""
    return Arena(
        bounds=(0, 0, 10, 10),
        obstacles=[[(8, 8), (9, 8), (9, 9)]],
        robots=[((1, 5), (9, 5)), ((5, 1), (5, 9))],
        robot_radius=0.25,
    )


def test_timed_layout_and_bounds():
    arena = crossing_arena()
    p = MultiRobotPathProblem(arena, n_waypoints=3, timing="waits", max_wait=7.5)
    assert p.n_var == 2 * 3 * 2 + 2 + 2 * 3
    np.testing.assert_array_equal(p.xl[12:], 0.0)
    np.testing.assert_array_equal(p.xu[12:], 7.5)
    d = MultiRobotPathProblem(arena, n_waypoints=3, timing="departure")
    assert d.n_var == 14 and d.max_wait == 10.0  # default: the time to cross the map
    rng = np.random.default_rng(0)
    X = rng.uniform(p.xl, p.xu, (4, p.n_var))
    delays, waits = p.decode_timing(X)
    np.testing.assert_array_equal(p.encode(p.decode(X), delays, waits), X)
    times, points = p.trajectories(X)
    assert times.shape == (4, 2, 10) and points.shape == (4, 2, 10, 2)


def test_a_delay_makes_a_crossing_feasible_and_costs_time_not_length():
    arena = crossing_arena()
    p = MultiRobotPathProblem(
        arena, n_waypoints=1, objectives=("length", "makespan", "flowtime"), timing="waits"
    )
    paths = np.array([[[1, 5], [5, 5], [9, 5]], [[5, 1], [5, 5], [5, 9]]], float)
    X = p.encode(np.stack([paths, paths]), delays=[[0.0, 0.0], [0.0, 1.0]])
    F, G = p.evaluate(X, return_values_of=["F", "G"])
    np.testing.assert_allclose(G[0, 2:], [0.5, 0.5])  # they meet: each robot 0.5 short
    # robot 1 one unit later: closest approach 1 / sqrt(2) > 0.5
    np.testing.assert_array_equal(G[1], 0.0)
    np.testing.assert_allclose(F[:, 0], [16.0, 16.0])  # same length
    np.testing.assert_allclose(F[:, 1], [8.0, 9.0])  # makespan: latest arrival
    np.testing.assert_allclose(F[:, 2], [16.0, 17.0])  # flowtime: sum of arrivals
    # a wait at the waypoint is a wait too: robot 0 stops at (5, 5) ... and is hit there
    X = p.encode(paths[None], waits=[[[2.0], [0.0]]])
    F, G = p.evaluate(X, return_values_of=["F", "G"])
    assert G[0, 2] > 0 and F[0, 1] == pytest.approx(10.0)


def test_untimed_model_is_the_paper_model():
    arena = load_arena("case2_four")
    a = MultiRobotPathProblem(arena, n_waypoints=4, objectives=("length", "makespan"))
    b = MultiRobotPathProblem(
        arena, n_waypoints=4, objectives=("length", "makespan"), timing="waits"
    )
    X = np.random.default_rng(2).uniform(a.xl, a.xu, (6, a.n_var))
    Xb = b.encode(a.decode(X))  # all delays and waits 0
    Fa, Ga = a.evaluate(X, return_values_of=["F", "G"])
    Fb, Gb = b.evaluate(Xb, return_values_of=["F", "G"])
    np.testing.assert_allclose(Fa, Fb)
    np.testing.assert_allclose(Ga, Gb, atol=1e-12)


def test_worst_pair_constraint_keeps_one_column():
    arena = crossing_arena()
    p = MultiRobotPathProblem(arena, n_waypoints=1, conflicts="worst")
    assert p.n_ieq_constr == 3
    paths = np.array([[[1, 5], [5, 5], [9, 5]], [[5, 1], [5, 5], [5, 9]]], float)
    G = p.evaluate(p.encode(paths[None]), return_values_of=["G"])
    np.testing.assert_allclose(G[0], [0.0, 0.0, 0.5])


def test_timing_validation():
    arena = crossing_arena()
    with pytest.raises(ValueError, match="^timing must be one of 'none', 'departure', 'waits'"):
        MultiRobotPathProblem(arena, timing="wait")
    with pytest.raises(ValueError, match=r"^max_wait must be a finite number > 0, got inf$"):
        MultiRobotPathProblem(arena, timing="waits", max_wait=np.inf)
    with pytest.raises(ValueError, match=r"^max_wait must be a finite number > 0, got 0.0$"):
        MultiRobotPathProblem(arena, timing="waits", max_wait=0)
    with pytest.raises(ValueError, match="^max_wait must be a finite number > 0, got '5'$"):
        MultiRobotPathProblem(arena, timing="waits", max_wait="5")
    with pytest.raises(ValueError, match="^conflicts must be one of 'per_robot', 'worst'"):
        MultiRobotPathProblem(arena, conflicts="all")
    untimed = MultiRobotPathProblem(arena, n_waypoints=1)
    paths = untimed.decode(np.full(untimed.n_var, 5.0))
    with pytest.raises(ValueError, match="delays given, but the problem has timing='none'"):
        untimed.encode(paths, delays=[[1.0, 0.0]])


@pytest.mark.parametrize("name", ["case2_three", "crossing10"])
def test_a_solution_is_evaluated_the_same_in_any_batch(name):
    # the geometry's rounding tolerance is fixed per problem, so F and G of a row never depend
    # on the other rows (pymoo_abc's archive and `solve` re-evaluate rows in other batches)
    from problems import PrioritizedSampling

    arena = load_arena(name)
    timing = arena.metadata.get("timing", "none")
    problem = MultiRobotPathProblem(arena, n_waypoints=8, timing=timing)
    rng = np.random.default_rng(2)
    X = PrioritizedSampling()._do(problem, 30, random_state=rng)
    X = np.vstack([X, problem.xl + rng.random((10, problem.n_var)) * (problem.xu - problem.xl),
                   problem.xu[None], problem.xl[None]])
    F, G = problem.evaluate(X, return_values_of=["F", "G"])
    for i in range(len(X)):
        Fi, Gi = problem.evaluate(X[i : i + 1], return_values_of=["F", "G"])
        # the same up to the last bits of a sum (numpy's order of summation follows the shape)
        assert np.allclose(Fi[0], F[i], rtol=1e-12, atol=0)
        assert np.allclose(Gi[0], G[i], rtol=1e-12, atol=1e-12)
        assert np.array_equal(Gi[0] <= 0, G[i] <= 0)  # feasibility is decided the same way


def test_a_path_along_an_obstacle_edge_is_judged_the_same_in_any_batch():
    # 5e-9 inside the top edge: within the tolerance of the bounds' scale (1e-10 * 100), not
    # of the row's own (1e-10 * 25); the tolerance must not follow the batch's coordinates
    y = 20 - 5e-9
    arena = Arena(bounds=(0, 0, 100, 100), obstacles=[[(10, 10), (20, 10), (20, 20), (10, 20)]],
                  robots=[((5, y), (25, y))])
    problem = MultiRobotPathProblem(arena, n_waypoints=1, objectives=("length",))
    along = [[[5, y], [15, y], [25, y]]]
    corner = [[[5, y], [100, 100], [25, y]]]
    X = problem.encode(np.array([along, corner], float))
    alone = problem.evaluate(X[:1], return_values_of=["G"])
    batch = problem.evaluate(X, return_values_of=["G"])
    assert alone[0, 0] == batch[0, 0] == 0.0
