"""Tests for problems/trajectory.py: a step-by-step simulation, and the resamplers it replaced."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from problems.trajectory import (
    SPREADS,
    arc_lengths,
    arrival_times,
    polyline_lengths,
    positions_at,
    resample_polyline,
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


# --- resample_polyline against the two resamplers it replaces -------------------------------
def old_reference_waypoints(path, n_waypoints):
    """``problems.sampling.reference_waypoints`` before it was built on resample_polyline."""
    path = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    n_corners = len(path) - 2
    if n_waypoints >= n_corners:
        extra = np.zeros(len(seg), dtype=int)
        for _ in range(n_waypoints - n_corners):
            extra[np.argmax(seg / (extra + 1))] += 1
        out = []
        for j, m in enumerate(extra):
            f = np.arange(1, m + 1)[:, None] / (m + 1)
            out.append(path[j] + f * (path[j + 1] - path[j]))
            if j < n_corners:
                out.append(path[j + 1][None])
        return np.concatenate(out, axis=0) if out else np.zeros((0, 2))
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = cum[-1] * np.arange(1, n_waypoints + 1) / (n_waypoints + 1)
    return np.column_stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])])


def old_resample_keep_corners(path, n_points):
    """``pymoo_abc.cli.reference.resample_keep_corners`` as it was."""
    path = np.asarray(path, dtype=float)
    seg = np.diff(path, axis=0)
    seglen = np.hypot(seg[:, 0], seg[:, 1])
    spare = n_points - len(path)
    if spare < 0:
        cum = np.concatenate([[0.0], np.cumsum(seglen)])
        s = np.linspace(0.0, cum[-1], n_points)
        return np.column_stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])])
    total = seglen.sum()
    share = seglen / total * spare if total > 0 else np.full(len(seglen), spare / len(seglen))
    extra = np.floor(share).astype(int)
    left = spare - extra.sum()
    if left > 0:
        extra[np.argsort(-(share - extra), kind="stable")[:left]] += 1
    pieces = []
    for a, d, m in zip(path[:-1], seg, extra, strict=True):
        t = np.arange(m + 1) / (m + 1)
        pieces.append(a + t[:, None] * d)
    pieces.append(path[-1:])
    return np.vstack(pieces)


POLYLINES = st.lists(
    st.tuples(st.floats(-50, 50, width=32), st.floats(-50, 50, width=32)), min_size=2, max_size=7
)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(pts=POLYLINES, n_points=st.integers(2, 16))
def test_resample_longest_is_the_old_reference_waypoints_bit_for_bit(pts, n_points):
    path = np.array(pts, float)
    out = resample_polyline(path, n_points)
    assert out.shape == (n_points, 2)
    np.testing.assert_array_equal(out[[0, -1]], path[[0, -1]])
    np.testing.assert_array_equal(out[1:-1], old_reference_waypoints(path, n_points - 2))


@settings(max_examples=150, deadline=None, derandomize=True)
@given(pts=POLYLINES, n_points=st.integers(2, 16))
def test_resample_proportional_matches_the_old_cli_resampler(pts, n_points):
    path = np.array(pts, float)
    out = resample_polyline(path, n_points, spread="proportional")
    old = old_resample_keep_corners(path, n_points)
    # lengths in the last bit apart (sqrt of squares against hypot): arc-length positions agree
    # to rounding; the counts per segment agree except on exact ties of the shares
    np.testing.assert_allclose(out, old, rtol=1e-12, atol=1e-9)


def test_resample_proportional_is_the_old_cli_resampler_on_the_catalogue():
    from problems import load_arena, shortest_path

    for name in ("case1", "case2_four", "case3", "crossing10", "warehouse20"):
        arena = load_arena(name)
        for i in range(arena.n_robots):
            path = shortest_path(arena, i)[1]
            for n in range(2, 16):
                out = resample_polyline(path, n, spread="proportional")
                old = old_resample_keep_corners(path, n)
                if n >= len(path):  # corners kept: the very same points
                    np.testing.assert_array_equal(out, old)
                else:  # arc-length resampling: equal to rounding
                    np.testing.assert_allclose(out, old, rtol=0, atol=1e-12)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(pts=POLYLINES, n_points=st.integers(2, 16), spread=st.sampled_from(SPREADS))
def test_resample_keeps_vertices_and_length(pts, n_points, spread):
    path = np.array(pts, float)
    out = resample_polyline(path, n_points, spread=spread)
    if n_points >= len(path):
        at = 0  # every corner, in order (a repeated vertex matches a later row)
        for v in path[1:-1]:
            hits = np.flatnonzero((out[at:] == v).all(axis=1))
            assert len(hits), f"corner {v} missing or out of order"
            at += int(hits[0])
        assert polyline_lengths(out) == pytest.approx(polyline_lengths(path), rel=1e-9, abs=1e-9)
    else:
        assert polyline_lengths(out) <= polyline_lengths(path) * (1 + 1e-9) + 1e-9


def test_resample_hand_cases_and_errors():
    path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0]])
    # longest: 4 spares over lengths 3 and 1 -> 3 (pieces 0.75) and 1 (pieces 0.5)
    np.testing.assert_allclose(
        resample_polyline(path, 7)[:, 0], [0.0, 0.75, 1.5, 2.25, 3.0, 3.0, 3.0]
    )
    # proportional: 4 * (3/4, 1/4) -> 3 and 1, the same here
    np.testing.assert_array_equal(
        resample_polyline(path, 7, spread="proportional"), resample_polyline(path, 7)
    )
    np.testing.assert_allclose(resample_polyline(path, 2), path[[0, -1]])
    square = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [0.0, 1.0]])  # length 7
    np.testing.assert_allclose(resample_polyline(square, 3)[1], [3.0, 0.5])  # 3.5 along
    with pytest.raises(ValueError, match=r"path must have shape \(k >= 2, 2\)"):
        resample_polyline(np.zeros((1, 2)), 3)
    for bad in (np.nan, np.inf):
        with pytest.raises(ValueError, match=r"path holds NaN or inf \(point 1"):
            resample_polyline(np.array([[0.0, 0.0], [bad, 1.0], [2.0, 2.0]]), 5)
    with pytest.raises(ValueError, match=r"^n_points must be an integer >= 2, got 3.0$"):
        resample_polyline(path, 3.0)
    with pytest.raises(ValueError, match=r"^n_points must be an integer >= 2, got 1$"):
        resample_polyline(path, 1)
    with pytest.raises(ValueError, match="spread must be one of 'longest', 'proportional'"):
        resample_polyline(path, 4, spread="even")
