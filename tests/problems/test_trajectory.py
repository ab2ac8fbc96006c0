"""Tests for problems/trajectory.py against an independent step-by-step simulation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from problems.trajectory import (
    arc_lengths,
    arrival_times,
    polyline_lengths,
    positions_at,
    schedule,
    segment_lengths,
)


def simulate(path, delay, waits, t):
    """Where a unit-speed robot is at time t: plain Python, one event after the other."""
    path = [np.asarray(p, float) for p in path]
    dwell = [delay, *waits, 0.0]
    clock = 0.0
    for j in range(len(path)):
        if t <= clock + dwell[j]:
            return path[j]
        clock += dwell[j]
        if j == len(path) - 1:
            return path[j]
        seg = float(np.linalg.norm(path[j + 1] - path[j]))
        if t <= clock + seg:
            return path[j] + (t - clock) / seg * (path[j + 1] - path[j]) if seg else path[j]
        clock += seg
    return path[-1]


def test_lengths():
    p = np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 4.0], [3.0, 0.0]])
    np.testing.assert_allclose(segment_lengths(p), [5.0, 0.0, 4.0])
    np.testing.assert_allclose(arc_lengths(p), [0.0, 5.0, 5.0, 9.0])
    assert polyline_lengths(np.stack([p, p]))[1] == pytest.approx(9.0)


def test_untimed_schedule_is_arc_length():
    p = np.random.default_rng(0).uniform(0, 5, (3, 2, 4, 2))
    t, x = schedule(p)
    np.testing.assert_array_equal(x, p)
    np.testing.assert_allclose(t, arc_lengths(p))
    np.testing.assert_allclose(arrival_times(t), polyline_lengths(p))


def test_schedule_hand_case():
    t, x = schedule(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]), delays=0.5, waits=[1.0])
    np.testing.assert_allclose(t, [0.0, 0.5, 1.5, 2.5, 4.5, 4.5])
    np.testing.assert_allclose(x[::2], [[0, 0], [1, 0], [1, 2]])
    assert arrival_times(t) == pytest.approx(4.5)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    pts=st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=2, max_size=6),
    delay=st.floats(0, 4),
    wait=st.lists(st.floats(0, 3), min_size=4, max_size=4),
)
def test_positions_match_simulation(pts, delay, wait):
    path = np.array(pts, float)
    waits = wait[: len(path) - 2]
    t, x = schedule(path[None], np.array([delay]), np.array([waits]).reshape(1, len(path) - 2))
    horizon = delay + sum(waits) + float(polyline_lengths(path)) + 1.0
    ts = np.linspace(0.0, horizon, 97)
    got = positions_at(t, x, ts)[0]
    want = np.array([simulate(path, delay, waits, s) for s in ts])
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_bad_input():
    with pytest.raises(ValueError, match="paths must have shape"):
        schedule(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="delays must be finite and >= 0"):
        schedule(np.zeros((1, 3, 2)), delays=[-1.0])
    with pytest.raises(ValueError, match="waits must have shape"):
        schedule(np.zeros((1, 3, 2)), waits=np.zeros((1, 2)))
    with pytest.raises(ValueError, match="waits must be finite"):
        schedule(np.zeros((1, 3, 2)), waits=[[np.nan]])
