"""Tests for problems/prioritized/timing.py: earliest delays and waits."""

import numpy as np
import pytest

from problems.prioritized.state import Choice, PlanState
from problems.prioritized.timing import dwell_grid, quadratic_grid, refine, timed, wait_stage

N_WP = 4


@pytest.fixture
def crossed(crossing):
    """Robot 0 planned on its shortest path; robot 1 crosses it at the centre at the same time."""
    state = PlanState(crossing, N_WP, "waits", 10.0, 2.0)
    ref = state.ref[0]
    state.finish(0, Choice(ref, np.zeros(len(ref)), True, False))
    return state


def test_quadratic_grid_is_fine_near_zero_and_ends_at_the_top():
    grid = quadratic_grid(10.0, 32)
    assert len(grid) == 32 and grid[-1] == 10.0 and grid[0] > 0
    assert np.all(np.diff(grid, 2) > 0)  # steps grow


def test_dwell_grid_tries_no_dwell_then_delays_then_waits(crossed):
    path = crossed.ref[1]
    dwell, d = dwell_grid(crossed, path, np.array([0]))
    assert dwell.shape == (len(d), len(path)) and d.shape[1] == 1
    assert not dwell[0].any() and d[0, 0] < crossed.need  # they meet without waiting
    assert np.all(dwell[1:33, 1:] == 0) and np.all(dwell[1:33, 0] > 0)  # 32 delays
    assert np.any(dwell[33:, 1:-1] > 0)  # then waits at waypoints before the meeting


def test_wait_stage_finds_the_smallest_clear_delay(crossed):
    path, near = crossed.ref[1], np.array([0])
    choice, cost, fallback = wait_stage(crossed, 1, path, near, False)
    assert choice.clear and not choice.detour and cost == pytest.approx(choice.dwell.sum())
    assert choice.dwell.sum() > 0
    assert crossed.check(path[None], choice.dwell[None], near).min() >= crossed.need
    smaller = choice.dwell * (1 - 1 / 512)  # below refine's resolution of 1/1024 of the grid
    assert crossed.check(path[None], smaller[None], near).min() < crossed.need
    assert fallback[1] == 0  # the robot it misses most
    assert np.array_equal(refine(crossed, path, choice.dwell, near), choice.dwell)


def test_timed_keeps_a_clear_dwell_and_else_waits_only_when_asked(crossed):
    path = crossed.ref[1]
    zero = np.zeros(len(path))
    assert timed(crossed, 1, path, [0], zero, False) == (None, np.inf)
    choice, cost = timed(crossed, 1, path, [0], zero, True)
    assert choice.clear and cost > 0
    late = zero.copy()
    late[0] = 9.0
    choice, cost = timed(crossed, 1, path, [0], late, False)
    assert np.array_equal(choice.dwell, late) and cost == pytest.approx(9.0)
    clear, cost = timed(crossed, 1, path, [], zero, False)  # nobody planned
    assert clear.clear and cost == 0.0
