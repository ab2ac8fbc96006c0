"""Tests for problems/shortest_path.py."""

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import LineString, box

from problems.arena import Arena
from problems.catalogue import load_arena
from problems.shortest_path import corner_vertices, shortest_path

PAPER = ["case1", "case2_three", "case2_four", "case3"]


def interior_length_shapely(arena, path):
    """Length of a polyline inside the open interior of arena.blocked, via shapely."""
    line = LineString(path)
    inside = line.intersection(arena.blocked).length
    along = line.intersection(arena.blocked.boundary).length
    return inside - along


def brute_force(arena, i):
    """All-vertex visibility graph: no corner selection, no tangent pruning, dense Dijkstra.

    Visibility uses the DE-9IM predicate directly (checked independently of shapely by the
    random-rectangle test below, and by the intersection-length feasibility test above).
    """
    pts = [arena.starts[i], arena.targets[i]]
    for part in getattr(arena.blocked, "geoms", [arena.blocked]):
        for ring in (part.exterior, *part.interiors):
            pts += list(np.asarray(ring.coords)[:-1])
    pts = np.unique(np.array(pts), axis=0)
    pts = pts[shapely.covers(box(*arena.bounds), shapely.points(pts))]
    s = np.flatnonzero(np.all(pts == arena.starts[i], axis=1))[0]
    t = np.flatnonzero(np.all(pts == arena.targets[i], axis=1))[0]
    iu, ju = np.triu_indices(len(pts), k=1)
    lines = shapely.linestrings(np.stack([pts[iu], pts[ju]], axis=1))
    ok = shapely.relate_pattern(arena.blocked, lines, "FF*******")
    w = np.zeros((len(pts), len(pts)))
    w[iu[ok], ju[ok]] = np.linalg.norm(pts[iu[ok]] - pts[ju[ok]], axis=1)
    return dijkstra(w, directed=False, indices=s)[t]


@pytest.mark.parametrize("name", PAPER)
@pytest.mark.parametrize("radius", [0.0, 0.1])
def test_paper_paths_feasible_and_consistent(name, radius):
    a = load_arena(name).with_(robot_radius=radius)
    for i in range(a.n_robots):
        length, path = shortest_path(a, i)
        np.testing.assert_array_equal(path[0], a.starts[i])
        np.testing.assert_array_equal(path[-1], a.targets[i])
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
        assert length == pytest.approx(seg.sum(), rel=1e-12)
        assert np.all(seg > 0)
        assert length >= np.linalg.norm(a.targets[i] - a.starts[i]) - 1e-12
        assert box(*a.bounds).covers(LineString(path))
        assert abs(interior_length_shapely(a, path)) < 1e-9
        # interior waypoints are corners of the blocked region
        corners = corner_vertices(a)
        for p in path[1:-1]:
            assert np.any(np.all(corners == p, axis=1))


def test_paths_feasible_for_the_evaluator_kernel():
    geometry = pytest.importorskip("problems.geometry")
    for name in PAPER + ["crossing10"]:
        a = load_arena(name)
        for i in range(a.n_robots):
            _, path = shortest_path(a, i)
            inside = geometry.interior_length(path[:-1], path[1:], a.edges)
            assert inside.sum() <= 1e-9, (name, i)


def test_case1_straight_lines():
    # at radius 0 both straight lines are free (the paper's easy case) ...
    a = load_arena("case1").with_(robot_radius=0.0)
    for i in range(2):
        length, path = shortest_path(a, i)
        assert len(path) == 2
        assert length == pytest.approx(np.linalg.norm(a.targets[i] - a.starts[i]))
    # ... with the shipped radius 0.1 robot 1 passes 0.039 from obstacle 1's corner (3.5, 4.75)
    b = load_arena("case1")
    assert len(shortest_path(b, 0)[1]) == 2
    length, path = shortest_path(b, 1)
    assert len(path) > 2
    assert 0 < length - np.linalg.norm(b.targets[1] - b.starts[1]) < 0.01


def test_case3_robot2_straight():
    a = load_arena("case3")
    length, path = shortest_path(a, 2)
    assert len(path) == 2 and length == pytest.approx(np.hypot(2.5, 10))


@pytest.mark.parametrize("name", PAPER)
@pytest.mark.parametrize("radius", [0.0, 0.1])
def test_matches_brute_force_on_paper_arenas(name, radius):
    a = load_arena(name).with_(robot_radius=radius)
    for i in range(a.n_robots):
        assert shortest_path(a, i)[0] == pytest.approx(brute_force(a, i), abs=1e-9)


# --- an independent, shapely-free reference on random axis-aligned rectangles ------------------
def crosses_open_rect(p, q, r):
    """Does segment p-q have positive length inside the open rectangle r = (x0, y0, x1, y1)?"""
    t0, t1 = 0.0, 1.0
    d = q - p
    for k, (lo, hi) in enumerate(((r[0], r[2]), (r[1], r[3]))):
        if d[k] == 0:
            if not lo <= p[k] <= hi:
                return False
        else:
            a, b = (lo - p[k]) / d[k], (hi - p[k]) / d[k]
            t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
    if t1 - t0 <= 1e-12:
        return False
    m = p + 0.5 * (t0 + t1) * d
    return r[0] < m[0] < r[2] and r[1] < m[1] < r[3]


def rect_reference(rects, s, t):
    corners = [(x, y) for r in rects for x in (r[0], r[2]) for y in (r[1], r[3])]
    pts = np.unique(np.array([s, t, *corners], dtype=float), axis=0)
    si = np.flatnonzero(np.all(pts == s, axis=1))[0]
    ti = np.flatnonzero(np.all(pts == t, axis=1))[0]
    n = len(pts)
    dist = np.full((n, n), np.inf)
    np.fill_diagonal(dist, 0.0)
    for u in range(n):
        for v in range(u + 1, n):
            if not any(crosses_open_rect(pts[u], pts[v], r) for r in rects):
                dist[u, v] = dist[v, u] = np.linalg.norm(pts[u] - pts[v])
    for k in range(n):  # Floyd-Warshall
        dist = np.minimum(dist, dist[:, k : k + 1] + dist[k : k + 1, :])
    return dist[si, ti]


rect = st.tuples(st.integers(0, 10), st.integers(0, 10), st.integers(1, 5), st.integers(1, 5)).map(
    lambda r: (r[0], r[1], min(r[0] + r[2], 12), min(r[1] + r[3], 12))
)
point = st.tuples(st.integers(0, 24), st.integers(0, 24)).map(lambda p: (p[0] / 2, p[1] / 2))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(rects=st.lists(rect, min_size=1, max_size=4), s=point, t=point)
def test_random_rectangles_against_independent_reference(rects, s, t):
    boxes = [box(*r) for r in rects]
    for j, b in enumerate(boxes):
        for c in boxes[j + 1 :]:
            assume(b.distance(c) > 0)
    assume(s != t)
    for p in (s, t):
        assume(not any(r[0] < p[0] < r[2] and r[1] < p[1] < r[3] for r in rects))
    rings = [[(r[0], r[1]), (r[2], r[1]), (r[2], r[3]), (r[0], r[3])] for r in rects]
    arena = Arena((0, 0, 12, 12), rings, [(s, t)])
    expected = rect_reference(rects, np.array(s), np.array(t))
    if np.isinf(expected):
        with pytest.raises(ValueError, match="robot 0: no collision-free path"):
            shortest_path(arena, 0)
    else:
        assert shortest_path(arena, 0)[0] == pytest.approx(expected, abs=1e-9)


# --- special cases ---------------------------------------------------------------------------
def test_unreachable_raises_naming_robot():
    wall_left = [(0, 4.8), (4.85, 4.8), (4.85, 5.2), (0, 5.2)]
    wall_right = [(5.15, 4.8), (10, 4.8), (10, 5.2), (5.15, 5.2)]  # a 0.3 gap at x = 5
    robots = [((1, 1), (2, 2)), ((1, 1), (9, 9))]
    open_arena = Arena((0, 0, 10, 10), [wall_left, wall_right], robots, robot_radius=0.1)
    assert shortest_path(open_arena, 1)[0] > 0  # 0.3 > 2 * 0.1: passes through the gap
    closed = open_arena.with_(robot_radius=0.2)
    assert shortest_path(closed, 0)[0] == pytest.approx(np.sqrt(2))
    with pytest.raises(ValueError, match=r"robot 1: no collision-free path from start \(1, 1\)"):
        shortest_path(closed, 1)


def test_zero_width_corridor_on_the_map_edge():
    # the obstacle's left edge lies on the map edge: moving along it never enters the interior
    a = Arena((0, 0, 12, 12), [[(0, 0), (1, 0), (1, 1), (0, 1)]], [((0, 0), (0, 0.5))])
    length, path = shortest_path(a, 0)
    assert length == 0.5 and len(path) == 2


def test_pinch_vertex():
    # two squares touching at (1, 1); the shortest path squeezes through the contact point
    a = Arena(
        (-1, -1, 3, 3),
        [[(0, 0), (1, 0), (1, 1), (0, 1)], [(1, 1), (2, 1), (2, 2), (1, 2)]],
        [((1.9, 0.5), (0.5, 1.9))],
    )
    length, path = shortest_path(a, 0)
    np.testing.assert_array_equal(path[1], (1, 1))
    assert length == pytest.approx(2 * np.hypot(0.9, 0.5))


def test_start_on_a_corner_and_along_edges():
    square = [(4, 4), (6, 4), (6, 6), (4, 6)]
    a = Arena((0, 0, 10, 10), [square], [((4, 4), (6, 6)), ((4, 5), (6, 5))])
    length, path = shortest_path(a, 0)
    assert length == pytest.approx(4.0)  # along two edges
    assert len(path) == 3
    assert shortest_path(a, 1)[0] == pytest.approx(4.0)  # 1 + 2 + 1 along the boundary


def test_no_obstacles_and_bad_index():
    a = Arena((0, 0, 1, 1), [], [((0, 0), (1, 1))])
    assert shortest_path(a, 0)[0] == pytest.approx(np.sqrt(2))
    with pytest.raises(ValueError, match="robot 1 does not exist"):
        shortest_path(a, 1)
    with pytest.raises(ValueError, match="robot index must be an integer"):
        shortest_path(a, 0.5)
    with pytest.raises(ValueError, match="arena must be an Arena"):
        shortest_path("case1", 0)


def test_obstacle_leaving_the_bounds():
    # the obstacle extends past the top edge: the path must go below it, inside the box
    a = Arena((0, 0, 10, 10), [[(4, 2), (6, 2), (6, 12), (4, 12)]], [((1, 5), (9, 5))])
    length, path = shortest_path(a, 0)
    assert length == pytest.approx(2 * np.hypot(3, 3) + 2)
    assert np.all(path[:, 1] <= 10)


def test_cached_results_are_copies():
    a = load_arena("case3")
    l1, p1 = shortest_path(a, 3)
    p1[:] = 0
    l2, p2 = shortest_path(a, 3)
    assert l1 == l2 and not np.all(p2 == 0)
    # an equal arena (e.g. loaded again) reuses the cache and gives the same answer
    assert shortest_path(load_arena("case3"), 3)[0] == l1
