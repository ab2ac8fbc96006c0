"""Tests for problems/prioritized.py: prioritized planning and PrioritizedSampling."""

import numpy as np
import pytest
import shapely
import shapely.ops
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize

import problems.prioritized as prio
from problems import Arena, MultiRobotPathProblem, load_arena
from problems.generators import ring_swap
from problems.geometry import min_sync_distance
from problems.prioritized import PrioritizedSampling, lane_paths, prioritized_plan, tent_paths
from problems.trajectory import polyline_lengths, positions_at


def aisle_swap():
    """Two robots swap through one aisle: they pass only if neither keeps to the centre line."""
    walls = [[(2, 0), (10, 0), (10, 1), (2, 1)], [(2, 2), (10, 2), (10, 3), (2, 3)]]
    return Arena(
        bounds=(0, 0, 12, 3),
        obstacles=walls,
        robots=[((0.5, 1.5), (11, 1.5)), ((11.5, 1.5), (1, 1.5))],
        robot_radius=0.2,
    )


def crossing():
    """Four robots crossing the centre of an empty square."""
    return Arena(
        bounds=(0, 0, 10, 10),
        obstacles=[],
        robots=[
            ((1, 5), (9, 5)),
            ((5, 1), (5, 9)),
            ((8.5, 8.5), (1.5, 1.5)),
            ((1.5, 8.5), (8.5, 1.5)),
        ],
        robot_radius=0.3,
    )


def rooms():
    """Two rooms joined by one door; robots cross in both directions."""
    wall = [
        [(4.8, 0), (5.2, 0), (5.2, 2.5), (4.8, 2.5)],
        [(4.8, 3.5), (5.2, 3.5), (5.2, 6), (4.8, 6)],
    ]
    return Arena(
        bounds=(0, 0, 10, 6),
        obstacles=wall,
        robots=[((1, 1), (9, 5)), ((1, 5), (9, 1)), ((9, 3), (1, 3)), ((8.5, 5.2), (1.5, 0.8))],
        robot_radius=0.2,
    )


def trap():
    """Robot 1 starts in a side opening right next to robot 0's corridor: it must go first."""
    obstacles = [
        [(-1, -1), (12, -1), (12, -0.6), (-1, -0.6)],
        [(-1, 0.6), (0.2, 0.6), (0.2, 4), (-1, 4)],
        [(1.0, 0.6), (12, 0.6), (12, 4), (1.0, 4)],
    ]
    return Arena(
        bounds=(-1, -1, 12, 4),
        obstacles=obstacles,
        robots=[((0, 0), (10, 0)), ((0.6, 0), (0.6, 3))],
        robot_radius=0.25,
    )


def narrow_aisle(length=10.0):
    """Two robots swap head-on through one aisle just over two separations wide (no exits)."""
    r = 0.25
    width = 4 * r * 1.01  # two separations and 1 %
    y0, y1 = 1.5 - width / 2, 1.5 + width / 2
    walls = [[(2, 0), (2 + length, 0), (2 + length, y0), (2, y0)]]
    walls.append([(2, y1), (2 + length, y1), (2 + length, 3), (2, 3)])
    return Arena(
        bounds=(0, 0, 4 + length, 3),
        obstacles=walls,
        robots=[((0.5, 1.5), (3.5 + length, 1.5)), ((3.5 + length, 1.5), (0.5, 1.5))],
        robot_radius=r,
    )


ARENAS = {
    "aisle_swap": aisle_swap,
    "crossing": crossing,
    "ring6": lambda: ring_swap(6),
    "rooms": rooms,
    "crossing10": lambda: load_arena("crossing10"),
    "narrow_aisle": narrow_aisle,
}
N_WP = 6


@pytest.fixture(scope="module", params=sorted(ARENAS))
def planned(request):
    arena = ARENAS[request.param]()
    return arena, prioritized_plan(arena, N_WP)


def sampled_min_distance(plan, dt=0.002):
    """Independent check: positions from np.interp on hand-made timelines, all pairs."""
    n = len(plan.paths)
    ts, xs, ys = [], [], []
    for r in range(n):
        p = plan.paths[r]
        seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
        dwell = np.concatenate([[plan.delays[r]], plan.waits[r], [0.0]])
        t, now = [], 0.0
        for j in range(len(p)):
            t += [now, now + dwell[j]]
            now += dwell[j] + (seg[j] if j < len(seg) else 0.0)
        ts.append(np.array(t))
        xs.append(np.repeat(p[:, 0], 2))
        ys.append(np.repeat(p[:, 1], 2))
    grid = np.arange(0.0, max(t[-1] for t in ts) + dt, dt)
    pos = np.stack(
        [
            np.column_stack([np.interp(grid, ts[r], xs[r]), np.interp(grid, ts[r], ys[r])])
            for r in range(n)
        ]
    )
    best = np.inf
    for a in range(n):  # robots, not individuals
        d = np.linalg.norm(pos[a + 1 :] - pos[a], axis=2)
        if d.size:
            best = min(best, float(d.min()))
    return best


def test_plan_is_collision_free_exactly_and_sampled(planned):
    arena, plan = planned
    assert plan.feasible
    assert plan.conflicts.shape == (0, 2) and len(plan.in_obstacles) == 0
    times, points = prio.schedule(plan.paths, plan.delays, plan.waits)
    exact = float(min_sync_distance(points[None], times[None])[0])
    assert exact >= arena.min_separation
    sampled = sampled_min_distance(plan)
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


def test_aisle_swap_without_lanes_needs_a_detour_and_a_wait():
    arena = aisle_swap()
    plan = prioritized_plan(arena, N_WP, lanes=False)
    reference = MultiRobotPathProblem(arena, N_WP).reference_lengths()
    assert plan.feasible
    assert np.any(polyline_lengths(plan.paths) > reference + 1e-6)  # someone steps aside
    assert plan.delays.sum() + plan.waits.sum() > 0  # and someone waits


def test_head_on_swap_in_a_narrow_aisle_keeps_right():
    arena = narrow_aisle()
    plan = prioritized_plan(arena, N_WP)
    assert plan.feasible and plan.lanes >= 1
    dwell = np.concatenate([plan.delays, plan.waits.ravel()])
    assert dwell.max() <= 0.1 * arena.min_separation  # nobody waits for the other to pass
    assert sampled_min_distance(plan) >= arena.min_separation  # independent dense check
    core = arena.blocked.buffer(-1e-7)
    assert np.all(shapely.length(shapely.intersection(shapely.linestrings(plan.paths), core)) == 0)
    # in the aisle they are side by side, each right of its direction of travel
    times, points = prio.schedule(plan.paths, plan.delays, plan.waits)
    t = np.linspace(0.0, plan.makespan, 2001)
    pos = positions_at(times, points, t)
    inside = np.all((pos[..., 0] > 2) & (pos[..., 0] < 12), axis=0)
    assert inside.any()
    assert np.all(pos[0, inside, 1] < 1.5) and np.all(pos[1, inside, 1] > 1.5)
    extra = plan.length / MultiRobotPathProblem(arena, N_WP).reference_lengths().sum() - 1
    assert extra < 0.01


def test_without_lanes_one_robot_waits_for_the_other():
    arena = narrow_aisle()
    plan = prioritized_plan(arena, N_WP, lanes=False)
    assert plan.feasible and plan.lanes == 0
    # one robot lets the other through the whole 10-long aisle first
    assert plan.delays.sum() + plan.waits.sum() > 5.0
    assert plan.makespan > prioritized_plan(arena, N_WP).makespan + 5.0


def test_lanes_do_not_change_a_plan_that_needs_no_waiting():
    arena = crossing()
    a = prioritized_plan(arena, N_WP, timing="none")
    b = prioritized_plan(arena, N_WP, timing="none", lanes=False)
    assert a.lanes == 0 and np.array_equal(a.paths, b.paths)


def test_lane_paths_shift_right_and_keep_the_ends():
    base = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    lanes = lane_paths(base, 0.3, [1.0])
    assert len(lanes) == 3  # whole path, and each long segment alone
    for lane in lanes:
        assert np.allclose(lane[0], base[0]) and np.allclose(lane[-1], base[-1])
        assert polyline_lengths(lane) > polyline_lengths(base) - 1e-12
    whole = shapely.LineString(lanes[0])
    # right of eastward travel is -y, right of northward travel is +x
    assert whole.distance(shapely.Point(5.0, -0.3)) < 1e-9
    assert whole.distance(shapely.Point(10.3, 5.0)) < 1e-9
    back = lane_paths(base[::-1], 0.3, [1.0])[0]  # the same path driven back keeps its right
    assert shapely.LineString(back).distance(shapely.Point(5.0, 0.3)) < 1e-9
    middle = [
        shapely.ops.substring(g, 2.0, g.length - 2.0) for g in (whole, shapely.LineString(back))
    ]
    assert middle[0].distance(middle[1]) == pytest.approx(0.6, abs=1e-9)  # they pass 2 x 0.3 apart


def test_fast_checks_match_the_plain_exact_kernel():
    rng = np.random.default_rng(7)
    n, k = 40, 8
    paths = rng.uniform(0, 10, size=(n, k, 2))
    paths[:, 3] = 0.5 * (paths[:, 2] + paths[:, 4])  # a point passed straight through
    dwell = np.where(rng.random((n, k)) < 0.3, rng.uniform(0, 3, (n, k)), 0.0)
    times, points = prio.schedule(paths, dwell[:, 0], dwell[:, 1:-1])
    t_c, p_c = prio._compress(times, points)
    assert t_c.shape[1] < times.shape[1]
    grid = np.linspace(0.0, times[:, -1].max() + 1.0, 997)
    assert np.allclose(positions_at(t_c, p_c, grid), positions_at(times, points, grid), atol=1e-9)
    cand, near = slice(0, 25), slice(25, n)
    reach = 1.5
    d, _ = prio._distances(times[cand], points[cand], t_c[near], p_c[near], reach)
    legs = prio.Legs(times, points)
    ra, rb = np.repeat(np.arange(25), n - 25), np.tile(np.arange(25, n), 25)
    exact = prio.pair_closest(legs, ra, rb)[0].reshape(25, n - 25)
    close = exact < reach
    assert close.any() and (~close).any()
    assert np.allclose(d[close], exact[close], rtol=0, atol=1e-9)  # exact within reach
    assert np.all(d[~close] >= reach)  # beyond it: exact or skipped (inf)


@pytest.mark.parametrize("timing", ["none", "departure"])
def test_timing_models_restrict_the_plan(timing):
    plan = prioritized_plan(crossing(), N_WP, timing=timing)
    assert plan.feasible
    assert np.all(plan.waits == 0)
    if timing == "none":
        assert np.all(plan.delays == 0)


def test_a_blocked_robot_moves_earlier_in_the_order():
    plan = prioritized_plan(trap(), 4)
    assert plan.feasible and plan.restarts >= 1
    assert list(plan.order) == [1, 0]
    stuck = prioritized_plan(trap(), 4, max_restarts=0)
    assert not stuck.feasible
    assert stuck.conflicts.tolist() == [[0, 1]]


def test_given_order_is_used_and_random_order_is_seeded():
    arena = crossing()
    assert list(prioritized_plan(arena, 4, order=[3, 2, 1, 0]).order) == [3, 2, 1, 0]
    a = prioritized_plan(arena, 4, order="random", rng=np.random.default_rng(5))
    b = prioritized_plan(arena, 4, order="random", rng=np.random.default_rng(5))
    assert np.array_equal(a.order, b.order) and np.array_equal(a.paths, b.paths)


def test_tent_paths_keep_length_and_fixed_size():
    base = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]])
    paths, apex, corners = tent_paths(
        base, np.array([2.0, 7.0, 0.5]), np.array([1.0, -0.5, 1.0]), np.array([1.0, 0.5, 1.0])
    )
    assert paths.shape == (3, 6, 2)
    assert np.allclose(paths[:, 0], base[0]) and np.allclose(paths[:, -1], base[-1])
    assert np.allclose(paths[0, apex[0]], [2.0, 1.0])
    assert np.allclose(paths[1, apex[1]], [4.5, 3.0])  # left of upward travel is -x: a < 0
    assert corners.tolist() == [4, 4, 3]  # the corner (4, 0) stays; the third starts at the start
    assert np.all(polyline_lengths(paths) > polyline_lengths(base))


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"n_waypoints": 0}, "n_waypoints"),
        ({"timing": "sometimes"}, "timing"),
        ({"order": [0, 0, 1, 2]}, "order"),
        ({"order": "random"}, "rng"),
        ({"max_wait": -1.0}, "max_wait"),
        ({"max_restarts": -1}, "max_restarts"),
        ({"detour_cost": float("nan")}, "detour_cost"),
        ({"lanes": "yes"}, "lanes"),
        ({"rng": 3}, "rng"),
    ],
)
def test_bad_plan_arguments_name_the_parameter(kwargs, name):
    args = {"n_waypoints": 4, **kwargs}
    with pytest.raises(ValueError, match=name):
        prioritized_plan(crossing(), args.pop("n_waypoints"), **args)
    with pytest.raises(ValueError, match="arena"):
        prioritized_plan("crossing", 4)
    with pytest.raises(TypeError):
        prioritized_plan(crossing(), 4, colour="red")


# --- sampling -----------------------------------------------------------------------------------
def test_trade_off_plans_follow_the_plan_and_span_length_against_time():
    """crossing10: plans at higher detour costs are shorter and slower, and all collision-free."""
    problem = MultiRobotPathProblem(
        load_arena("crossing10"), 8, ("length", "makespan"), timing="waits"
    )
    sampling = PrioritizedSampling(trade_offs=(8.0, 32.0))
    x = sampling.do(problem, 20, random_state=np.random.default_rng(0)).get("X")
    F, G = problem.evaluate(x[:3], return_values_of=["F", "G"])
    assert np.all(G <= 0)
    assert F[0, 0] > F[1, 0] > F[2, 0]  # shorter ...
    assert F[0, 1] < F[1, 1] < F[2, 1]  # ... and slower
    untimed = MultiRobotPathProblem(load_arena("crossing10"), 8)
    assert sampling.trade_off_plans(untimed) == []  # without waits there is nothing to trade
    with pytest.raises(ValueError, match="trade_offs"):
        PrioritizedSampling(trade_offs=(-1.0,))
    with pytest.raises(ValueError, match="trade_offs"):
        PrioritizedSampling(trade_offs="abc")


@pytest.fixture(scope="module")
def timed_problem():
    return MultiRobotPathProblem(rooms(), 4, ("length", "makespan"), timing="waits")


def test_population_holds_the_plan_and_small_perturbations(timed_problem):
    sampling = PrioritizedSampling(
        fraction_exact=0.1, fraction_variants=0.1, robots_changed=1, trade_offs=()
    )
    x = sampling.do(timed_problem, 30, random_state=np.random.default_rng(0)).get("X")
    plan = sampling.plan(timed_problem)
    exact = timed_problem.encode(plan.paths, plan.delays[None], plan.waits[None])[0]
    assert x.shape == (30, timed_problem.n_var)
    assert np.array_equal(x[:3], np.repeat(exact[None], 3, axis=0))
    paths = timed_problem.decode(x)
    moved = np.any(paths != plan.paths[None], axis=(2, 3))
    assert np.all(moved[6:].sum(axis=1) <= 1)  # perturbed individuals change one robot
    assert np.all((x >= timed_problem.xl) & (x <= timed_problem.xu))
    g = timed_problem.evaluate(x, return_as_dictionary=True)["G"]
    assert np.all(g[:3] <= 0)


def test_keep_free_keeps_perturbed_paths_out_of_obstacles():
    arena = load_arena("case2_three")
    problem = MultiRobotPathProblem(arena, 8, ("length", "makespan"))
    lines = {}
    for keep_free in (False, True):
        sampling = PrioritizedSampling(robots_changed=1, keep_free=keep_free)
        x = sampling.do(problem, 30, random_state=np.random.default_rng(3)).get("X")
        lines[keep_free] = shapely.linestrings(problem.decode(x))
    core = arena.blocked.buffer(-1e-7)
    inside = {k: shapely.length(shapely.intersection(v, core)) for k, v in lines.items()}
    assert np.any(inside[False] > 1e-9)  # plain noise enters the obstacles the paths touch
    assert np.all(inside[True] <= 1e-9)


def test_same_seed_same_population_and_no_replanning(timed_problem, monkeypatch):
    sampling = PrioritizedSampling()
    a = sampling.do(timed_problem, 20, random_state=np.random.default_rng(4)).get("X")
    calls = []
    monkeypatch.setattr(prio, "prioritized_plan", lambda *a, **k: calls.append(1))
    b = PrioritizedSampling().do(timed_problem, 20, random_state=np.random.default_rng(4)).get("X")
    c = sampling.do(timed_problem, 20, random_state=np.random.default_rng(5)).get("X")
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert not calls  # the plan came from the cache


def test_variants_trade_time_for_length():
    problem = MultiRobotPathProblem(
        load_arena("crossing10"), 4, ("length", "makespan"), timing="waits"
    )
    sampling = PrioritizedSampling(fraction_exact=0.1, fraction_variants=0.5)
    plan = sampling.plan(problem)
    assert plan.alternatives
    x = sampling.do(problem, 10, random_state=np.random.default_rng(1)).get("X")
    f = problem.evaluate(x, return_as_dictionary=True)["F"]
    swapped = f[1]  # the first variant takes every alternative
    assert not np.allclose(swapped, f[0])


def test_untimed_problem_gets_paths_only():
    problem = MultiRobotPathProblem(crossing(), 4, ("length", "smoothness"))
    x = PrioritizedSampling().do(problem, 8, random_state=np.random.default_rng(0)).get("X")
    assert x.shape == (8, problem.n_var)
    g = problem.evaluate(x[:1], return_as_dictionary=True)["G"]
    assert np.all(g <= 0)


def test_nsga2_runs_from_the_plan(timed_problem):
    algorithm = NSGA2(pop_size=16, sampling=PrioritizedSampling())
    res = minimize(timed_problem, algorithm, ("n_gen", 3), seed=1)
    assert res.F is not None
    assert np.all(res.G <= 0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"sigma": -1}, "sigma"),
        ({"fraction_exact": 2}, "fraction_exact"),
        ({"fraction_variants": -0.1}, "fraction_variants"),
        ({"fraction_exact": 0.6, "fraction_variants": 0.6}, "fraction_exact"),
        ({"robots_changed": 0}, "robots_changed"),
        ({"order": "random"}, "order"),
        ({"lanes": 1}, "lanes"),
        ({"keep_free": "no"}, "keep_free"),
    ],
)
def test_bad_sampling_arguments_name_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        PrioritizedSampling(**kwargs)
