"""Tests for problems/prioritized/distances.py: the batched exact check and compression."""

import numpy as np

from problems._pairs import Legs, pair_closest
from problems.prioritized.distances import closest_approaches, compress, pad
from problems.trajectory import positions_at, schedule


def test_fast_checks_match_the_plain_exact_kernel():
    rng = np.random.default_rng(7)
    n, k = 40, 8
    paths = rng.uniform(0, 10, size=(n, k, 2))
    paths[:, 3] = 0.5 * (paths[:, 2] + paths[:, 4])  # a point passed straight through
    dwell = np.where(rng.random((n, k)) < 0.3, rng.uniform(0, 3, (n, k)), 0.0)
    times, points = schedule(paths, dwell[:, 0], dwell[:, 1:-1])
    t_c, p_c = compress(times, points)
    assert t_c.shape[1] < times.shape[1]
    grid = np.linspace(0.0, times[:, -1].max() + 1.0, 997)
    assert np.allclose(positions_at(t_c, p_c, grid), positions_at(times, points, grid), atol=1e-9)
    cand, near = slice(0, 25), slice(25, n)
    reach = 1.5
    d, _ = closest_approaches(times[cand], points[cand], t_c[near], p_c[near], reach)
    legs = Legs(times, points)
    ra, rb = np.repeat(np.arange(25), n - 25), np.tile(np.arange(25, n), 25)
    exact = pair_closest(legs, ra, rb)[0].reshape(25, n - 25)
    close = exact < reach
    assert close.any() and (~close).any()
    assert np.allclose(d[close], exact[close], rtol=0, atol=1e-9)  # exact within reach
    assert np.all(d[~close] >= reach)  # beyond it: exact or skipped (inf)


def test_no_candidates_or_no_near_robots_give_empty_or_inf():
    t = np.array([[0.0, 1.0]])
    p = np.array([[[0.0, 0.0], [1.0, 0.0]]])
    d, when = closest_approaches(t, p, np.zeros((0, 2)), np.zeros((0, 2, 2)), 1.0)
    assert d.shape == (1, 0) and when.shape == (1, 0)
    d, _ = closest_approaches(np.zeros((0, 2)), np.zeros((0, 2, 2)), t, p, 1.0)
    assert d.shape == (0, 1)


def test_pad_leaves_long_enough_rows_alone():
    t = np.array([[0.0, 1.0, 2.0]])
    p = np.zeros((1, 3, 2))
    assert pad(t, p, 2)[0] is t
    assert pad(t, p, 5)[0].tolist() == [[0.0, 1.0, 2.0, 2.0, 2.0]]
