"""Tests for problems/prioritized/lanes.py: lanes, head-on meetings, keeping right."""

import numpy as np
import pytest
import shapely
import shapely.ops

from problems import MultiRobotPathProblem
from problems.prioritized import lane_paths, prioritized_plan
from problems.prioritized.lanes import MAX_LANES, head_on, robot_lanes
from problems.prioritized.state import Choice, PlanState
from problems.trajectory import polyline_lengths, positions_at, schedule

N_WP = 6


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


def test_lane_paths_of_a_short_or_degenerate_path():
    assert lane_paths(np.array([[1.0, 1.0], [1.0, 1.0]]), 0.3, [1.0]) == []
    assert lane_paths(np.array([[0.0, 0.0], [2.0, 0.0]]), 0.3, [1.0]) == []  # no room to ramp


def test_head_on_swap_in_a_narrow_aisle_keeps_right(narrow_aisle, dense_min_distance):
    arena = narrow_aisle
    plan = prioritized_plan(arena, N_WP)
    assert plan.feasible and plan.lanes >= 1
    dwell = np.concatenate([plan.delays, plan.waits.ravel()])
    assert dwell.max() <= 0.1 * arena.min_separation  # nobody waits for the other to pass
    assert dense_min_distance(plan) >= arena.min_separation  # independent dense check
    core = arena.blocked.buffer(-1e-7)
    assert np.all(shapely.length(shapely.intersection(shapely.linestrings(plan.paths), core)) == 0)
    # in the aisle they are side by side, each right of its direction of travel
    times, points = schedule(plan.paths, plan.delays, plan.waits)
    t = np.linspace(0.0, plan.makespan, 2001)
    pos = positions_at(times, points, t)
    inside = np.all((pos[..., 0] > 2) & (pos[..., 0] < 12), axis=0)
    assert inside.any()
    assert np.all(pos[0, inside, 1] < 1.5) and np.all(pos[1, inside, 1] > 1.5)
    extra = plan.length / MultiRobotPathProblem(arena, N_WP).reference_lengths().sum() - 1
    assert extra < 0.01


def test_without_lanes_one_robot_waits_for_the_other(narrow_aisle):
    plan = prioritized_plan(narrow_aisle, N_WP, lanes=False)
    assert plan.feasible and plan.lanes == 0
    # one robot lets the other through the whole 10-long aisle first
    assert plan.delays.sum() + plan.waits.sum() > 5.0
    assert plan.makespan > prioritized_plan(narrow_aisle, N_WP).makespan + 5.0


def test_lanes_do_not_change_a_plan_that_needs_no_waiting(crossing):
    a = prioritized_plan(crossing, N_WP, timing="none")
    b = prioritized_plan(crossing, N_WP, timing="none", lanes=False)
    assert a.lanes == 0 and np.array_equal(a.paths, b.paths)


def test_robot_lanes_stay_in_the_aisle_and_head_on_finds_the_partner(narrow_aisle):
    state = PlanState(narrow_aisle, N_WP, "waits", 14.0, 2.0)
    lanes = robot_lanes(state, 0)
    assert 1 <= len(lanes) <= MAX_LANES
    assert robot_lanes(state, 0) is lanes  # made once
    lengths = [float(polyline_lengths(p)) for p in lanes]
    assert lengths == sorted(lengths)
    core = narrow_aisle.blocked.buffer(-1e-7)
    assert np.all(shapely.length(shapely.intersection(shapely.linestrings(lanes), core)) == 0)
    ref = state.ref[1]
    state.finish(1, Choice(ref, np.zeros(len(ref)), True, False))
    assert head_on(state, state.ref[0], np.array([1])).tolist() == [1]
    # the same robot 1 leaving 30 later (after robot 0 has arrived) is no meeting
    late = np.zeros(len(ref))
    late[0] = 30.0
    state.finish(1, Choice(ref, late, True, False))
    assert head_on(state, state.ref[0], np.array([1])).tolist() == []
