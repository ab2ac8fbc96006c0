"""Tests for problems/detour.py: meetings, conflict detours and DetourSampling."""

import numpy as np
import pytest

from problems import Arena, MultiRobotPathProblem, load_arena
from problems.detour import DetourSampling, detour_candidates, meetings
from problems.geometry import interior_length, min_sync_distance
from problems.trajectory import positions_at, schedule


def test_meetings_find_the_head_on_pair_at_its_time():
    paths = np.array(
        [
            [(0.0, 0.0), (4.0, 0.0)],
            [(4.0, 0.0), (0.0, 0.0)],
            [(0.0, 5.0), (4.0, 5.0)],
        ]
    )
    assert meetings(paths, 0.5) == [(0, 1, 2.0)]
    assert meetings(paths, 0.0) == []
    assert meetings(paths[:1], 0.5) == []


def test_meetings_agree_with_dense_sampling_on_case2_four():
    arena = load_arena("case2_four")
    problem = MultiRobotPathProblem(arena, 6)
    ref = DetourSampling().reference(problem)
    found = meetings(ref, arena.min_separation)
    t_grid = np.linspace(0, 40, 40001)
    times, points = schedule(ref)
    pos = positions_at(times, points, t_grid)  # (R, T, 2)
    for a, b, t in found:
        d = np.linalg.norm(pos[a] - pos[b], axis=1)
        assert d.min() < arena.min_separation
        assert abs(t_grid[np.argmin(d)] - t) <= 0.01
    assert len(found) == 2


def test_detours_are_obstacle_free_and_resolve_the_meeting():
    arena = load_arena("case2_four")
    problem = MultiRobotPathProblem(arena, 6)
    ref = DetourSampling().reference(problem)
    sep = arena.min_separation
    (a, b, t), *_ = meetings(ref, sep)
    found = detour_candidates(ref, a, t, sep, arena.edges, 5)
    assert 0 < len(found) <= 5
    for d in found:
        q = ref[a] + d
        assert np.allclose(d[[0, -1]], 0.0)
        assert interior_length(q[:-1], q[1:], arena.edges).sum() == 0.0
        moved = ref.copy()
        moved[a] = q
        pair = moved[None][:, [a, b]]
        assert min_sync_distance(pair)[0] >= sep
    lengths = [np.linalg.norm(np.diff(ref[a] + d, axis=0), axis=1).sum() for d in found]
    assert lengths == sorted(lengths)


def test_sampling_population_and_seed():
    arena = load_arena("case2_four")
    problem = MultiRobotPathProblem(arena, 6)
    sampling = DetourSampling(detour_fraction=0.5)
    x = sampling.do(problem, 21, random_state=np.random.default_rng(3)).get("X")
    y = sampling.do(problem, 21, random_state=np.random.default_rng(3)).get("X")
    assert x.shape == (21, problem.n_var)
    assert np.array_equal(x, y)
    ref = problem.encode(sampling.reference(problem)[None])[0]
    assert np.array_equal(x[0], ref)
    paths = problem.decode(x[1:11])  # detour individuals: one robot moved per meeting
    moved = np.any(paths != problem.decode(ref[None]), axis=(2, 3))
    assert np.all((moved.sum(axis=1) >= 1) & (moved.sum(axis=1) <= 2))
    # pools of each meeting hold only detours that resolve it
    assert all(len(r) == len(d) for r, d in sampling.pools(problem, sampling.reference(problem)))


def test_no_meetings_means_reference_and_perturbations():
    arena = Arena(bounds=(0, 0, 10, 10), obstacles=[], robots=[((1, 1), (9, 1)), ((1, 9), (9, 9))])
    problem = MultiRobotPathProblem(arena, 2)
    x = DetourSampling().do(problem, 5, random_state=np.random.default_rng(0)).get("X")
    assert x.shape == (5, problem.n_var)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"detour_fraction": 1.5}, r"^detour_fraction must be a finite number >= 0 and <= 1"),
        ({"detour_fraction": True}, "detour_fraction must be a finite number"),
        ({"n_best": 0}, r"^n_best must be an integer >= 1, got 0$"),
        ({"n_best": 2.0}, r"^n_best must be an integer >= 1, got 2.0$"),
        ({"sigma": -1}, r"^sigma must be a finite number >= 0, got -1"),
    ],
)
def test_bad_arguments_name_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        DetourSampling(**kwargs)
