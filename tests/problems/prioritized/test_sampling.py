"""Tests for problems/prioritized/sampling.py: PrioritizedSampling and its trade-off plans."""

import numpy as np
import pytest
import shapely
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize

import problems.prioritized.sampling as sampling_module
from problems import MultiRobotPathProblem, load_arena
from problems.prioritized import PrioritizedSampling


@pytest.fixture(scope="module")
def timed_problem(rooms):
    return MultiRobotPathProblem(rooms, 4, ("length", "makespan"), timing="waits")


def test_trade_off_plans_follow_the_plan_and_span_length_against_time(crossing10):
    """crossing10: plans at higher detour costs are shorter and slower, and all collision-free."""
    problem = MultiRobotPathProblem(crossing10, 8, ("length", "makespan"), timing="waits")
    sampling = PrioritizedSampling(trade_offs=(8.0, 32.0))
    x = sampling.do(problem, 20, random_state=np.random.default_rng(0)).get("X")
    F, G = problem.evaluate(x[:3], return_values_of=["F", "G"])
    assert np.all(G <= 0)
    assert F[0, 0] > F[1, 0] > F[2, 0]  # shorter ...
    assert F[0, 1] < F[1, 1] < F[2, 1]  # ... and slower
    untimed = MultiRobotPathProblem(crossing10, 8)
    assert sampling.trade_off_plans(untimed) == []  # without waits there is nothing to trade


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
    real = sampling_module.prioritized_plan
    monkeypatch.setattr(
        sampling_module, "prioritized_plan", lambda *a, **k: calls.append(1) or real(*a, **k)
    )
    b = PrioritizedSampling().do(timed_problem, 20, random_state=np.random.default_rng(4)).get("X")
    c = sampling.do(timed_problem, 20, random_state=np.random.default_rng(5)).get("X")
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert not calls  # the plan came from the cache
    PrioritizedSampling(detour_cost=3.0, trade_offs=()).do(timed_problem, 20)
    assert calls == [1]  # another option: planned again


def test_variants_trade_time_for_length(crossing10):
    problem = MultiRobotPathProblem(crossing10, 4, ("length", "makespan"), timing="waits")
    sampling = PrioritizedSampling(fraction_exact=0.1, fraction_variants=0.5)
    plan = sampling.plan(problem)
    assert plan.alternatives
    x = sampling.do(problem, 10, random_state=np.random.default_rng(1)).get("X")
    f = problem.evaluate(x, return_as_dictionary=True)["F"]
    swapped = f[1]  # the first variant takes every alternative
    assert not np.allclose(swapped, f[0])


def test_untimed_problem_gets_paths_only(crossing):
    problem = MultiRobotPathProblem(crossing, 4, ("length", "smoothness"))
    x = PrioritizedSampling().do(problem, 8, random_state=np.random.default_rng(0)).get("X")
    assert x.shape == (8, problem.n_var)
    g = problem.evaluate(x[:1], return_as_dictionary=True)["G"]
    assert np.all(g <= 0)


def test_departure_problem_perturbs_delays_within_bounds(crossing):
    problem = MultiRobotPathProblem(crossing, 4, ("length", "makespan"), timing="departure")
    sampling = PrioritizedSampling(sigma=0.2)
    x = sampling.do(problem, 12, random_state=np.random.default_rng(2)).get("X")
    assert x.shape == (12, problem.n_var)
    assert np.all((x >= problem.xl) & (x <= problem.xu))


def test_nsga2_runs_from_the_plan(timed_problem):
    algorithm = NSGA2(pop_size=16, sampling=PrioritizedSampling())
    res = minimize(timed_problem, algorithm, ("n_gen", 3), seed=1)
    assert res.F is not None
    assert np.all(res.G <= 0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"sigma": -1}, "sigma"),
        ({"sigma": "0.1"}, "sigma"),
        ({"fraction_exact": 2}, "fraction_exact"),
        ({"fraction_variants": -0.1}, "fraction_variants"),
        ({"fraction_exact": 0.6, "fraction_variants": 0.6}, "fraction_exact"),
        ({"robots_changed": 0}, "robots_changed"),
        ({"robots_changed": 2.0}, "robots_changed"),  # an integral float is not an integer
        ({"order": "random"}, "order"),
        ({"max_restarts": -1}, "max_restarts"),
        ({"detour_cost": float("inf")}, "detour_cost"),
        ({"lanes": 1}, "lanes"),
        ({"keep_free": "no"}, "keep_free"),
        ({"trade_offs": (-1.0,)}, r"trade_offs\[0\]"),
        ({"trade_offs": (1.0, "8")}, r"trade_offs\[1\]"),
        ({"trade_offs": "abc"}, "trade_offs"),
        ({"trade_offs": 8.0}, "trade_offs"),
    ],
)
def test_bad_sampling_arguments_name_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        PrioritizedSampling(**kwargs)


def test_unknown_sampling_keyword_raises():
    with pytest.raises(TypeError):
        PrioritizedSampling(colour="red")


def test_plan_entries_sample_another_process_without_planning(timed_problem, monkeypatch):
    import pickle

    from problems.prioritized import cache

    sampling = PrioritizedSampling()
    a = sampling.do(timed_problem, 20, random_state=np.random.default_rng(4)).get("X")
    entries = pickle.loads(pickle.dumps(sampling.plan_entries(timed_problem)))  # as shipped
    assert len(entries) == 1 + len(sampling.trade_offs)
    cache.clear_plans()  # another process: nothing cached
    monkeypatch.setattr(sampling_module, "prioritized_plan", lambda *a, **k: 1 / 0)
    cache.store_plans(entries)
    b = PrioritizedSampling().do(timed_problem, 20, random_state=np.random.default_rng(4)).get("X")
    assert np.array_equal(a, b)  # the same population, and nothing planned
    cache.clear_plans()


def test_plan_entries_of_an_untimed_problem_are_the_plan_alone(crossing):
    problem = MultiRobotPathProblem(crossing, 4, ("length", "smoothness"))
    entries = PrioritizedSampling().plan_entries(problem)
    assert len(entries) == 1 and entries[0][1] is PrioritizedSampling().plan(problem)
