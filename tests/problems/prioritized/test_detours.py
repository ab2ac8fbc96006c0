"""Tests for problems/prioritized/detours.py: tent detours and the corridor path."""

import numpy as np
import shapely

from problems import Arena, MultiRobotPathProblem
from problems.prioritized import prioritized_plan, tent_paths
from problems.prioritized.detours import corridor_path, robot_tents
from problems.prioritized.state import Choice, PlanState
from problems.trajectory import polyline_lengths

N_WP = 6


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


def test_robot_tents_stay_out_of_obstacles_and_inside_the_bounds(rooms):
    state = PlanState(rooms, N_WP, "waits", 10.0, 2.0)
    paths, apex, _ = robot_tents(state, 0)
    assert len(paths) > 0
    core = rooms.blocked.buffer(-1e-7)
    lines = shapely.linestrings(paths)
    assert np.all(shapely.length(shapely.intersection(lines, core)) <= 1e-9)
    xmin, ymin, xmax, ymax = rooms.bounds
    top = paths[np.arange(len(paths)), apex]
    assert np.all((top >= (xmin, ymin)) & (top <= (xmax, ymax)))


def test_aisle_swap_without_lanes_needs_a_detour_and_a_wait(aisle_swap):
    plan = prioritized_plan(aisle_swap, N_WP, lanes=False)
    reference = MultiRobotPathProblem(aisle_swap, N_WP).reference_lengths()
    assert plan.feasible
    assert np.any(polyline_lengths(plan.paths) > reference + 1e-6)  # someone steps aside
    assert plan.delays.sum() + plan.waits.sum() > 0  # and someone waits


def test_corridor_path_goes_around_the_corridor_of_a_robot():
    arena = Arena(
        bounds=(0, 0, 10, 10),
        obstacles=[],
        robots=[((4, 5), (6, 5)), ((5, 1), (5, 9))],  # robot 1 crosses robot 0's short track
        robot_radius=0.3,
    )
    state = PlanState(arena, N_WP, "waits", 10.0, 2.0)
    ref = state.ref[0]
    state.finish(0, Choice(ref, np.zeros(len(ref)), True, False))
    assert corridor_path(state, 1, np.array([], dtype=int)) is None
    around = corridor_path(state, 1, np.array([0]))
    assert around.shape == (N_WP + 2, 2)
    assert np.allclose(around[0], arena.starts[1]) and np.allclose(around[-1], arena.targets[1])
    # it keeps about min_separation from robot 0's whole track (the corridor is a coarse buffer)
    gap = shapely.LineString(around).distance(shapely.LineString(ref))
    assert 0.9 * arena.min_separation < gap < arena.min_separation + 0.01
    assert polyline_lengths(around) > 8.5
