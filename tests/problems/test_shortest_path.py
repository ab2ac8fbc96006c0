"""Tests for problems/shortest_path.py."""

import importlib

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import LineString, box

from problems import geometry
from problems.arena import Arena
from problems.catalogue import load_arena
from problems.generators import warehouse
from problems.shortest_path import corner_vertices, shortest_path, visible

sp_module = importlib.import_module("problems.shortest_path")  # the module, not the function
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
    robots = [((1, 2), (2, 3)), ((1, 1), (9, 9))]  # distinct starts: a feasible arena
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


# --- scaling: chunked, culled and windowed graph construction gives the same graph ------------
def reference_edges(arena):
    """The corner graph built the direct way: every pair at once, whole-``blocked`` DE-9IM."""
    e = sp_module._entry(arena)
    V, A, B, pinch = e["V"], e["A"], e["B"], e["pinch"]
    iu, ju = np.triu_indices(len(V), k=1)
    ok = (pinch[iu] | sp_module._tangent(V[iu], A[iu], B[iu], V[ju])) & (
        pinch[ju] | sp_module._tangent(V[ju], A[ju], B[ju], V[iu])
    )
    iu, ju = iu[ok], ju[ok]
    vis = visible(arena.blocked, V[iu], V[ju])
    return iu[vis], ju[vis]


def fresh(arena):
    """An equal arena object with an empty shortest-path cache."""
    sp_module._CACHE.pop(arena, None)
    return arena


SCALING_ARENAS = [
    lambda: load_arena("warehouse20"),
    lambda: load_arena("case2_four").with_(robot_radius=0.0),  # axis-aligned, collinear corners
    lambda: load_arena("crossing10"),
    lambda: warehouse(9, pattern="cross", robot_radius=0.2, n_shelf_columns=2, seed=4),
]


@pytest.mark.parametrize("make", SCALING_ARENAS)
def test_corner_graph_matches_direct_construction(make, monkeypatch):
    arena = fresh(make())
    expected = reference_edges(arena)
    fresh(arena)
    monkeypatch.setattr(sp_module, "_CHUNK", 97)  # many small chunks, odd sizes
    iu, ju, w = sp_module._corner_edges(sp_module._entry(arena))
    np.testing.assert_array_equal(iu, expected[0])
    np.testing.assert_array_equal(ju, expected[1])
    V = sp_module._entry(arena)["V"]
    np.testing.assert_array_equal(w, np.linalg.norm(V[iu] - V[ju], axis=1))
    fresh(arena)


def test_aligned_warehouse_has_long_collinear_edges():
    # the axis-chain shortcut is exercised: in an aligned warehouse many visible pairs pass
    # through other corners (along the cross-aisle edges) and are derived, not tested
    arena = fresh(warehouse(9, pattern="cross", robot_radius=0.2, n_shelf_columns=2, seed=4))
    e = sp_module._entry(arena)
    V = e["V"]
    pairs = sp_module._tangent_pairs(V, e["A"], e["B"], e["pinch"])
    chains = sp_module._axis_chains(V, pairs[:, 0], pairs[:, 1])
    assert (chains[0][4] | chains[1][4]).sum() > 100
    fresh(arena)


def test_windowed_visibility_matches_whole_blocked():
    arena = warehouse(12, pattern="cross", robot_radius=0.1, seed=2)
    rng = np.random.default_rng(0)
    V = corner_vertices(arena)
    lo, hi = np.array(arena.bounds[:2]), np.array(arena.bounds[2:])
    p = np.concatenate([V[rng.integers(len(V), size=3000)], rng.uniform(lo, hi, (2000, 2))])
    q = np.concatenate([V[rng.integers(len(V), size=3000)], rng.uniform(lo, hi, (2000, 2))])
    q[:500, 0] = p[:500, 0]  # vertical and horizontal segments, along edges and cell lines
    q[500:1000, 1] = p[500:1000, 1]
    keep = np.any(p != q, axis=1)
    p, q = p[keep], q[keep]
    windows = sp_module._Windows(arena.blocked, arena.bounds)
    expected = visible(arena.blocked, p, q)
    assert 100 < expected.sum() < len(p) - 100  # both answers are well represented
    np.testing.assert_array_equal(windows.visible(p, q), expected)
    np.testing.assert_array_equal(sp_module._visible_many(sp_module._entry(arena), p, q), expected)


def test_crowded_warehouse_paths_match_brute_force():
    arena = warehouse(5, pattern="cross", robot_radius=0.2, n_shelf_columns=2)
    bends = 0
    for i in range(arena.n_robots):
        length, path = shortest_path(arena, i)
        bends += len(path) > 2
        assert length == pytest.approx(brute_force(arena, i), abs=1e-9)
    assert bends >= 2  # the dock robots change aisle around the shelves


def test_straight_paths_do_not_build_the_corner_graph():
    arena = fresh(warehouse(40, robot_radius=0.3))
    for i in range(arena.n_robots):
        assert len(shortest_path(arena, i)[1]) == 2
    assert sp_module._entry(arena)["edges"] is None  # lazily built, never needed here
    fresh(arena)
