"""Tests for problems/prioritized/plan.py: the Plan record and check_plan."""

import numpy as np
import pytest

from problems import Arena
from problems.prioritized import Plan, check_plan

WALL = Arena(
    bounds=(0, 0, 10, 4),
    obstacles=[[(4, 0), (6, 0), (6, 1.5), (4, 1.5)]],
    robots=[((1, 1), (9, 1)), ((1, 3), (9, 3))],
    robot_radius=0.2,
)


def test_check_plan_finds_a_path_through_an_obstacle_and_a_conflict():
    through = np.array([[[1, 1], [5, 1], [9, 1]], [[1, 3], [5, 3], [9, 3]]], dtype=float)
    conflicts, inside = check_plan(WALL, through, np.zeros(2), np.zeros((2, 1)))
    assert conflicts.shape == (0, 2) and inside.tolist() == [0]
    # robot 1 dips to robot 0's line at the same time: 0.3 apart, below 2 x 0.2
    close = through.copy()
    close[0, 1] = (5, 2.4)
    close[1, 1] = (5, 2.7)
    conflicts, inside = check_plan(WALL, close, np.zeros(2), np.zeros((2, 1)))
    assert conflicts.tolist() == [[0, 1]] and inside.tolist() == []
    # the same paths, robot 1 leaving 5 later: robot 0 has passed by then
    late = check_plan(WALL, close, np.array([0.0, 5.0]), np.zeros((2, 1)))[0]
    assert late.shape == (0, 2)


def test_plan_length_arrivals_and_makespan():
    paths = np.array([[[0, 0], [3, 4], [3, 5]], [[0, 0], [0, 2], [0, 2]]], dtype=float)
    plan = Plan(
        paths=paths,
        delays=np.array([1.0, 0.0]),
        waits=np.array([[0.5], [4.0]]),
        order=np.array([0, 1]),
        feasible=True,
        conflicts=np.zeros((0, 2), int),
        in_obstacles=np.zeros(0, int),
    )
    assert plan.length == pytest.approx(8.0)
    assert plan.arrivals.tolist() == pytest.approx([7.5, 6.0])
    assert plan.makespan == pytest.approx(7.5)
    assert plan.over_corners == () and plan.restarts == 0 and plan.lanes == 0
    with pytest.raises(AttributeError):
        plan.restarts = 1  # frozen
