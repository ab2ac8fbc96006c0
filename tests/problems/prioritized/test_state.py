"""Tests for problems/prioritized/state.py: one planning run's state and storing a choice."""

import numpy as np

from problems.prioritized.state import Choice, PlanState
from problems.trajectory import schedule

N_WP = 4


def test_references_are_the_shortest_paths_as_waypoints(crossing):
    state = PlanState(crossing, N_WP, "waits", 10.0, 2.0)
    assert state.ref.shape == (4, N_WP + 2, 2)
    assert np.allclose(state.ref[:, 0], crossing.starts)
    assert np.allclose(state.ref[:, -1], crossing.targets)
    assert np.allclose(state.ref_len, np.linalg.norm(crossing.targets - crossing.starts, axis=1))
    assert state.need > state.sep == crossing.min_separation
    assert state.lane_offset > state.sep / 2
    assert PlanState(crossing, N_WP, "waits", 10.0, 2.0, lanes=False).lane_offset == 0.0


def test_waypoints_merge_repeats_and_put_each_wait_on_its_corner(crossing):
    state = PlanState(crossing, N_WP, "waits", 10.0, 2.0)
    path = np.array([[1, 5], [3, 5], [3, 5], [5, 7], [9, 5]], dtype=float)  # a repeated corner
    dwell = np.array([0.5, 1.0, 2.0, 0.25, 0.0])
    full, delay, waits, over = state.waypoints(Choice(path, dwell, True, True))
    assert full.shape == (N_WP + 2, 2) and not over
    assert delay == 0.5
    corners = [int(np.flatnonzero(np.all(full == c, axis=1))[0]) for c in ([3, 5], [5, 7])]
    assert waits[corners[0] - 1] == 3.0 and waits[corners[1] - 1] == 0.25
    assert waits.sum() == 3.25


def test_waypoints_simplify_a_path_with_too_many_corners(crossing):
    state = PlanState(crossing, 1, "waits", 10.0, 2.0)
    path = np.array([[1, 5], [3, 6], [5, 6.5], [7, 6], [9, 5]], dtype=float)
    full, _, _, over = state.waypoints(Choice(path, np.zeros(5), True, True))
    assert over and full.shape == (3, 2)


def test_finish_stores_the_trajectory_and_restore_undoes_it(crossing):
    state = PlanState(crossing, N_WP, "waits", 10.0, 2.0)
    ref = state.ref[0]
    first = Choice(ref, np.zeros(len(ref)), True, False)
    state.finish(0, first)
    times, points = schedule(ref, 0.0, np.zeros(N_WP))
    assert np.array_equal(state.times[0], times) and np.array_equal(state.points[0], points)
    assert state.near([0], state.ref[1], state.need).tolist() == [0]
    saved = state.snapshot(0)
    late = np.zeros(len(ref))
    late[0] = 3.0
    state.finish(0, Choice(ref, late, True, False))
    assert state.times[0, 1] == 3.0 and state.chosen[0] is not first
    state.restore(0, saved)
    assert np.array_equal(state.times[0], times) and state.chosen[0] is first
    assert state.packed[0][0][0, -1] == times[-1]
