"""Tests for problems/objectives.py (hand-computed values)."""

import numpy as np
import pytest

from problems.objectives import OBJECTIVES, evaluate, length, makespan, separation, smoothness

# robot 0: (0,0) -> (3,0) -> (3,4): length 7, one right-angle turn
# robot 1: (0,1) -> (1,1) -> (1,1) -> (2,1): length 2, straight with a zero-length segment
PATHS = np.array(
    [
        [[[0, 0], [3, 0], [3, 4], [3, 4]], [[0, 1], [1, 1], [1, 1], [2, 1]]],
    ],
    float,
)


def test_length_and_makespan():
    assert length(PATHS)[0] == pytest.approx(9.0)
    assert makespan(PATHS)[0] == pytest.approx(7.0)


def test_smoothness_right_angle_and_zero_length_segments():
    # robot 0: pi/2 at (3, 0); the trailing zero-length segment adds nothing;
    # robot 1: the zero-length segment is skipped, the path is straight
    assert smoothness(PATHS)[0] == pytest.approx(np.pi / 2)


def test_smoothness_turn_measured_across_a_zero_length_segment():
    p = np.array([[[[0, 0], [1, 0], [1, 0], [1, 0], [1, 1], [0, 1]]]], float)
    assert smoothness(p)[0] == pytest.approx(np.pi)  # two left turns of pi/2
    u_turn = np.array([[[[0, 0], [2, 0], [2, 0], [1, 0]]]], float)
    assert smoothness(u_turn)[0] == pytest.approx(np.pi)
    still = np.zeros((1, 1, 4, 2))
    assert smoothness(still)[0] == 0.0


def test_smoothness_sign_independent():
    zigzag = np.array([[[[0, 0], [1, 0], [2, 1], [3, 0]]]], float)
    assert smoothness(zigzag)[0] == pytest.approx(np.pi / 4 + np.pi / 2)


def test_separation_hand_computed():
    a = [[0, 0], [1, 0]]
    b = [[0, 3], [1, 3]]
    # |a1 - b0| + |b1 - a0| = sqrt(1 + 9) * 2
    p = np.array([[a, b]], float)
    assert separation(p)[0] == pytest.approx(1 / (2 * np.sqrt(10)))
    # further apart scores lower
    far = np.array([[a, [[0, 6], [1, 6]]]], float)
    assert separation(far)[0] < separation(p)[0]


def test_separation_three_robots_sums_all_pairs():
    a, b, c = [[0, 0], [0, 0]], [[3, 0], [3, 0]], [[0, 4], [0, 4]]
    p = np.array([[a, b, c]], float)
    total = 2 * 3 + 2 * 4 + 2 * 5  # pairs (a,b), (a,c), (b,c), two terms each
    assert separation(p)[0] == pytest.approx(1 / total)
    assert separation(p[:, :1])[0] == 0.0  # one robot: nothing to separate


def test_vectorised_over_population():
    rng = np.random.default_rng(0)
    paths = rng.uniform(0, 10, (6, 3, 5, 2))
    for name, fn in OBJECTIVES.items():
        together = fn(paths)
        alone = np.array([fn(paths[i : i + 1])[0] for i in range(6)])
        np.testing.assert_allclose(together, alone, err_msg=name)
        assert together.shape == (6,)


def test_names_and_bad_shape():
    assert set(OBJECTIVES) == {"length", "smoothness", "separation", "makespan", "flowtime"}
    with pytest.raises(ValueError, match="paths must have shape"):
        length(np.zeros((2, 3, 2)))


def test_evaluate_shares_work_but_matches_each_function():
    rng = np.random.default_rng(1)
    paths = rng.uniform(0, 10, (5, 3, 6, 2))
    paths[:, 1, 3] = paths[:, 1, 2]  # a zero-length segment takes the skipping branch
    names = ("makespan", "smoothness", "separation", "length")
    got = evaluate(paths, names)
    assert got.shape == (5, 4)
    for j, name in enumerate(names):
        np.testing.assert_array_equal(got[:, j], OBJECTIVES[name](paths), err_msg=name)
    with pytest.raises(ValueError, match="unknown objective"):
        evaluate(paths, ("length", "speed"))


def test_time_objectives_use_the_arrival_times():
    paths = np.array([[[[0, 0], [3, 4]], [[0, 0], [0, 2]]]], float)
    np.testing.assert_allclose(evaluate(paths, ["makespan", "flowtime"]), [[5.0, 7.0]])
    arrival = np.array([[5.0, 9.5]])  # robot 1 waited 7.5
    np.testing.assert_allclose(
        evaluate(paths, ["length", "makespan", "flowtime"], arrival=arrival), [[7.0, 9.5, 14.5]]
    )
    with pytest.raises(ValueError, match="arrival must have shape"):
        evaluate(paths, ["makespan"], arrival=np.zeros(2))
