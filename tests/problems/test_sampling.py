"""Tests for problems/sampling.py."""

import numpy as np
import pytest
from pymoo.core.population import Population
from shapely.geometry import LineString

from problems.catalogue import load_arena
from problems.sampling import ReferencePathSampling, merge_corners, reference_waypoints
from problems.shortest_path import shortest_path, visible


class StubProblem:
    """The minimal interface ReferencePathSampling needs (no dependency on problem.py)."""

    def __init__(self, arena, n_waypoints):
        self.arena = arena
        self.n_waypoints = n_waypoints
        self.n_var = arena.n_robots * n_waypoints * 2

    def encode(self, paths):
        return np.asarray(paths)[:, :, 1:-1].reshape(len(paths), -1)

    def decode(self, X):
        X = np.asarray(X).reshape(len(X), self.arena.n_robots, self.n_waypoints, 2)
        s = np.broadcast_to(self.arena.starts[None, :, None], (len(X), self.arena.n_robots, 1, 2))
        t = np.broadcast_to(self.arena.targets[None, :, None], s.shape)
        return np.concatenate([s, X, t], axis=2)


def polyline_length(p):
    return np.linalg.norm(np.diff(p, axis=-2), axis=-1).sum(axis=-1)


PATH = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 1.0], [12.0, 1.0]])  # segments 10, 1, 2


def test_every_corner_kept_and_extras_on_longest_segments():
    w = reference_waypoints(PATH, 5)  # 2 corners + 3 extras
    assert w.shape == (5, 2)
    full = np.vstack([PATH[0], w, PATH[-1]])
    assert polyline_length(full) == pytest.approx(polyline_length(PATH))
    for corner in PATH[1:-1]:
        assert np.any(np.all(w == corner, axis=1))
    # the 10-long segment gets extras until its pieces are shorter than 2: 3 extras -> 2.5 each
    np.testing.assert_allclose(w[:3], [[2.5, 0], [5, 0], [7.5, 0]])
    np.testing.assert_array_equal(w[3:], [[10, 0], [10, 1]])
    w = reference_waypoints(PATH, 7)  # 5 extras: 10 -> 4 pieces of 2.5 ... then ties
    assert np.all(np.linalg.norm(np.diff(np.vstack([PATH[0], w, PATH[-1]]), axis=0), axis=1) > 0)


def test_exact_number_of_corners():
    np.testing.assert_array_equal(reference_waypoints(PATH, 2), PATH[1:-1])
    assert reference_waypoints(PATH[[0, -1]], 0).shape == (0, 2)


def test_fewer_waypoints_than_corners_resamples_by_arc_length():
    w = reference_waypoints(PATH, 1)  # total length 13: the point at arc length 6.5
    np.testing.assert_allclose(w, [[6.5, 0.0]])
    line = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0]])
    np.testing.assert_allclose(reference_waypoints(line, 2), [[4 / 3, 4 / 3], [8 / 3, 8 / 3]])


def test_reference_waypoints_errors():
    with pytest.raises(ValueError, match="path must have shape"):
        reference_waypoints(np.zeros((1, 2)), 3)
    with pytest.raises(ValueError, match=r"^n_waypoints must be an integer >= 0, got -1$"):
        reference_waypoints(PATH, -1)
    with pytest.raises(ValueError, match=r"^n_waypoints must be an integer >= 0, got 2.5$"):
        reference_waypoints(PATH, 2.5)
    # an integral float is not an integer (as for MultiRobotPathProblem's n_waypoints)
    with pytest.raises(ValueError, match=r"^n_waypoints must be an integer >= 0, got 3.0$"):
        reference_waypoints(PATH, 3.0)


def test_sampling_exact_and_perturbed():
    arena = load_arena("case3")
    problem = StubProblem(arena, 8)
    sampling = ReferencePathSampling(sigma=0.05, fraction_exact=0.2)
    pop = sampling.do(problem, 20, random_state=np.random.default_rng(1))
    assert isinstance(pop, Population)
    X = pop.get("X")
    assert X.shape == (20, problem.n_var)
    paths = problem.decode(X)
    ref_len = np.array([shortest_path(arena, i)[0] for i in range(arena.n_robots)])
    # 8 waypoints >= corners of every case3 shortest path: exact individuals are the optimum
    for k in range(4):
        np.testing.assert_allclose(polyline_length(paths[k]), ref_len, rtol=1e-12)
        np.testing.assert_array_equal(X[k], X[0])
    assert not np.any(np.all(X[4:] == X[0], axis=1))
    xmin, ymin, xmax, ymax = arena.bounds
    assert X[:, 0::2].min() >= xmin and X[:, 0::2].max() <= xmax
    assert X[:, 1::2].min() >= ymin and X[:, 1::2].max() <= ymax
    # noise has the requested scale (sigma * map size = 0.5), up to clipping
    noise = (X[4:] - X[0]).ravel()
    assert 0.35 < noise.std() < 0.6


def test_sampling_is_reproducible_and_seed_dependent():
    problem = StubProblem(load_arena("case1"), 4)
    s = ReferencePathSampling()
    a = s.do(problem, 10, random_state=np.random.default_rng(5)).get("X")
    b = s.do(problem, 10, random_state=np.random.default_rng(5)).get("X")
    c = s.do(problem, 10, random_state=np.random.default_rng(6)).get("X")
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    np.testing.assert_array_equal(a[0], c[0])  # the exact individual does not depend on the seed


def test_all_exact_and_zero_sigma():
    problem = StubProblem(load_arena("case1"), 3)
    X = ReferencePathSampling(fraction_exact=1.0).do(problem, 5, random_state=1).get("X")
    assert np.all(X == X[0])
    X = ReferencePathSampling(sigma=0.0, fraction_exact=0.0).do(problem, 5, random_state=1).get("X")
    assert np.all(X == X[0])


def interior_length(arena, path):
    line = LineString(path)
    return (
        line.intersection(arena.blocked).length - line.intersection(arena.blocked.boundary).length
    )


@pytest.mark.parametrize("name", ["case2_three", "case2_four", "warehouse20"])
def test_merge_corners_keeps_paths_collision_free(name):
    arena = load_arena(name)
    for i in range(arena.n_robots):
        length, path = shortest_path(arena, i)
        merged = merge_corners(arena, path, 6)
        np.testing.assert_array_equal(merged[[0, -1]], path[[0, -1]])
        assert len(merged) <= len(path)
        assert len(merged) - 2 <= 6 or len(merged) == len(path)
        assert polyline_length(merged) >= length - 1e-12
        assert polyline_length(merged) <= length + 0.5
        assert abs(interior_length(arena, merged)) < 1e-9
        assert np.all(visible(arena.blocked, merged[:-1], merged[1:]))


def test_merge_corners_reaches_the_point_robot_corner_count():
    # with radius 0.1 each obstacle corner is wrapped by several chords; merging brings the
    # count down to that of the point-robot path
    arena = load_arena("case2_three")
    for i in range(arena.n_robots):
        n_point = len(shortest_path(arena.with_(robot_radius=0.0), i)[1]) - 2
        _, path = shortest_path(arena, i)
        assert len(path) - 2 > n_point
        assert len(merge_corners(arena, path, n_point)) - 2 == n_point
    assert len(merge_corners(arena, PATH, 10)) == len(PATH)  # nothing to do


def test_fewer_waypoints_than_corners():
    arena = load_arena("case2_four")
    problem = StubProblem(arena, 6)
    X = ReferencePathSampling().do(problem, 3, random_state=1).get("X")
    assert X.shape == (3, arena.n_robots * 12)
    ref = problem.decode(X[:1])[0]
    for i in range(arena.n_robots):  # merged, still collision-free
        assert abs(interior_length(arena, ref[i])) < 1e-9
    # with too few waypoints even for the merged path: arc-length resampling
    problem = StubProblem(arena, 1)
    X = ReferencePathSampling().do(problem, 2, random_state=1).get("X")
    assert X.shape == (2, arena.n_robots * 2)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"sigma": -0.1}, r"^sigma must be a finite number >= 0, got -0.1$"),
        ({"sigma": float("nan")}, "sigma must be a finite number >= 0, got nan"),
        ({"sigma": "0.1"}, "sigma must be a finite number >= 0, got '0.1'"),
        ({"fraction_exact": 1.5}, r"^fraction_exact must be a finite number >= 0 and <= 1, got"),
        ({"fraction_exact": True}, "fraction_exact must be a finite number"),
    ],
)
def test_parameter_errors(kw, match):
    with pytest.raises(ValueError, match=match):
        ReferencePathSampling(**kw)


def test_with_the_real_problem():
    import problems.problem as problem_mod
    arena = load_arena("case2_three")
    problem = problem_mod.MultiRobotPathProblem(arena, n_waypoints=30)
    X = ReferencePathSampling().do(problem, 6, random_state=np.random.default_rng(0)).get("X")
    out = problem.evaluate(X[:1], return_as_dictionary=True)
    G = np.atleast_2d(out["G"])
    assert np.all(G[0, : arena.n_robots] <= 1e-9)  # the reference paths do not collide
    np.testing.assert_allclose(
        polyline_length(problem.decode(X[:1])[0]), problem.reference_lengths(), rtol=1e-12
    )
    # the default 6 waypoints: merged corners, still feasible, a little longer
    problem = problem_mod.MultiRobotPathProblem(load_arena("case2_four"), n_waypoints=6)
    X = ReferencePathSampling().do(problem, 1, random_state=np.random.default_rng(0)).get("X")
    G = np.atleast_2d(problem.evaluate(X, return_as_dictionary=True)["G"])
    assert np.all(G[0, :4] <= 1e-9)
