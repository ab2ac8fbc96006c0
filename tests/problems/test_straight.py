"""Tests for problems/straight.py: the straight-line start with seeded noise."""

from __future__ import annotations

import numpy as np
import pytest

from problems import MultiRobotPathProblem, load_arena
from problems.straight import StraightLineSampling, straight_paths


@pytest.fixture(scope="module")
def case3_problem():
    return MultiRobotPathProblem(load_arena("case3"), n_waypoints=3)


def test_straight_line_start_is_on_the_lines_plus_seeded_noise(case3_problem):
    problem, arena = case3_problem, case3_problem.arena
    X = StraightLineSampling(0.0).do(problem, 4, random_state=np.random.default_rng(1)).get("X")
    paths = problem.decode(X)
    np.testing.assert_allclose(paths[0], straight_paths(arena.starts, arena.targets, 3))
    assert np.all(paths == paths[0])
    noisy = [
        StraightLineSampling(2.0).do(problem, 50, random_state=np.random.default_rng(7)).get("X")
        for _ in range(2)
    ]
    assert np.array_equal(*noisy)  # all randomness from the random state
    inner = problem.decode(noisy[0])[:, :, 1:-1] - paths[0][None, :, 1:-1]
    assert 1.5 < inner.std() < 2.5
    xmin, ymin, xmax, ymax = arena.bounds
    assert np.all((noisy[0] >= problem.xl) & (noisy[0] <= problem.xu))  # clipped to the bounds
    with pytest.raises(ValueError, match="sigma must be a finite number >= 0, got -1.0"):
        StraightLineSampling(-1.0)
