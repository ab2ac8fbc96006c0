"""Tests for problems/geometry.py: interior_length against shapely, min_sync_distance against
dense time sampling."""

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon, box

import problems._edges as edges_mod
from problems._interior import RTOL
from problems.geometry import (
    close_pairs,
    interior_length,
    min_sync_distance,
    prepare_edges,
    separation_shortfall,
)
from problems.trajectory import schedule


def edges_of(geom) -> np.ndarray:
    parts = getattr(geom, "geoms", [geom])
    out = []
    for poly in parts:
        for ring in (poly.exterior, *poly.interiors):
            c = np.asarray(ring.coords)
            out.append(np.stack([c[:-1], c[1:]], axis=1))
    return np.concatenate(out)


def shapely_interior(p, q, geom) -> np.ndarray:
    """Length of each segment inside the open interior, by shapely."""
    lines = shapely.linestrings(np.stack([p, q], axis=1))
    inside = shapely.length(shapely.intersection(lines, geom))
    on_boundary = shapely.length(shapely.intersection(lines, geom.boundary))
    return inside - on_boundary


SQUARE_WITH_HOLE = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 3), (3, 3), (3, 1)]])


@pytest.mark.parametrize(
    ("p", "q", "expected"),
    [
        ((-1, 2), (5, 2), 2.0),  # crosses the ring on both sides of the hole
        ((-1, 0), (5, 0), 0.0),  # runs along the bottom edge
        ((0, -1), (0, 5), 0.0),  # runs along the left edge
        ((1, 0), (1, 4), 2.0),  # along the hole's edge between the ring parts
        ((-1, 0.5), (5, 0.5), 4.0),  # inside the lower band
        ((-1, -1), (5, 5), 2 * np.sqrt(2)),  # diagonal through four vertices
        ((-1, 5), (5, -1), 2 * np.sqrt(2)),
        ((-1, 1), (1, -1), 0.0),  # touches the corner (0, 0) only
        ((2, 2), (2.5, 2.5), 0.0),  # inside the hole
        ((0.5, 0.5), (3.5, 0.5), 3.0),  # fully inside
        ((2, -1), (2, -1), 0.0),  # zero length
        ((1, 1), (3, 3), 0.0),  # hole diagonal, from vertex to vertex
    ],
)
def test_hand_cases(p, q, expected):
    e = edges_of(SQUARE_WITH_HOLE)
    got = interior_length(np.array([p], float), np.array([q], float), e)
    assert got[0] == pytest.approx(expected, abs=1e-12)
    ref = shapely_interior(np.array([p], float), np.array([q], float), SQUARE_WITH_HOLE)
    assert got[0] == pytest.approx(ref[0], abs=1e-12)


def test_touching_gives_exact_zero():
    e = edges_of(SQUARE_WITH_HOLE)
    p = np.array([[-1.0, 0.0], [-1.0, 1.0], [0.0, 0.0], [4.0, 0.0], [1.0, 3.0]])
    q = np.array([[5.0, 0.0], [1.0, -1.0], [4.0, 0.0], [4.0, 4.0], [3.0, 3.0]])
    assert np.all(interior_length(p, q, e) == 0.0)


def test_edge_order_orientation_and_row_splitting_do_not_matter(monkeypatch):
    rng = np.random.default_rng(3)
    e = edges_of(SQUARE_WITH_HOLE.union(box(5, 5, 7, 6)))
    p = rng.uniform(-1, 8, (300, 2))
    q = rng.uniform(-1, 8, (300, 2))
    base = interior_length(p, q, e)
    shuffled = e[rng.permutation(len(e))]
    reversed_ = e[::-1, ::-1]
    np.testing.assert_allclose(interior_length(p, q, shuffled), base, atol=1e-12)
    np.testing.assert_allclose(interior_length(p, q, reversed_), base, atol=1e-12)
    monkeypatch.setattr(edges_mod, "ROW", 3)
    split = prepare_edges(e)
    assert len(split.vx) > len(split.bbox)  # rings really are cut into several rows
    np.testing.assert_allclose(interior_length(p, q, split), base, atol=1e-12)


def test_bad_input():
    e = edges_of(SQUARE_WITH_HOLE)
    with pytest.raises(ValueError, match="p must have shape"):
        interior_length(np.zeros(3), np.zeros(3), e)
    with pytest.raises(ValueError, match="q must have the shape"):
        interior_length(np.zeros((2, 2)), np.zeros((3, 2)), e)
    with pytest.raises(ValueError, match="edges must have shape"):
        interior_length(np.zeros((2, 2)), np.ones((2, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="NaN"):
        interior_length(np.full((1, 2), np.nan), np.ones((1, 2)), e)
    assert interior_length(np.zeros((0, 2)), np.zeros((0, 2)), e).shape == (0,)
    assert np.all(interior_length(np.zeros((2, 2)), np.ones((2, 2)), np.zeros((0, 2, 2))) == 0)


# --- property-based: random polygons on an integer grid (degenerate contacts are common) ---


@st.composite
def grid_polygons(draw):
    """A valid polygon (possibly with holes or several parts) with integer vertices."""
    geoms = []
    for _ in range(draw(st.integers(1, 3))):
        n = draw(st.integers(3, 8))
        cx, cy = draw(st.integers(3, 17)), draw(st.integers(3, 17))
        angles = np.sort(draw(st.lists(st.floats(0, 2 * np.pi), min_size=n, max_size=n)))
        radii = np.array(draw(st.lists(st.integers(1, 6), min_size=n, max_size=n)), float)
        pts = np.round(np.column_stack([cx + radii * np.cos(angles), cy + radii * np.sin(angles)]))
        poly = shapely.make_valid(Polygon(pts))
        if draw(st.booleans()):  # cut a hole or a notch
            hx, hy = draw(st.integers(2, 18)), draw(st.integers(2, 18))
            poly = poly.difference(box(hx, hy, hx + draw(st.integers(1, 3)), hy + 1))
        geoms.append(poly)
    # snapped to the integer grid: every vertex integral, so contacts are exact in floats
    geom = shapely.set_precision(shapely.union_all(geoms), 1.0)
    polys = [g for g in getattr(geom, "geoms", [geom]) if isinstance(g, Polygon) and g.area > 0]
    if not polys:
        return box(5, 5, 9, 8)
    return shapely.MultiPolygon(polys)


@st.composite
def segments_for(draw, geom):
    """Integer segments, segments along edges (extended) and through vertices, float ones."""
    e = edges_of(geom)
    ps, qs = [], []
    for _ in range(draw(st.integers(1, 12))):
        kind = draw(st.sampled_from(["grid", "edge", "vertex", "float"]))
        if kind == "grid":
            p = draw(st.tuples(st.integers(-1, 21), st.integers(-1, 21)))
            q = draw(st.tuples(st.integers(-1, 21), st.integers(-1, 21)))
        elif kind == "edge":
            a, b = e[draw(st.integers(0, len(e) - 1))]
            k, m = draw(st.integers(-1, 2)), draw(st.integers(-1, 2))
            p, q = a - k * (b - a), b + m * (b - a)
        elif kind == "vertex":
            v = e[draw(st.integers(0, len(e) - 1)), 0]
            w = np.array(draw(st.tuples(st.integers(-4, 4), st.integers(-4, 4))), float)
            p, q = v + w, v - draw(st.integers(0, 2)) * w
        else:
            p = draw(st.tuples(st.floats(-1, 21), st.floats(-1, 21)))
            q = draw(st.tuples(st.floats(-1, 21), st.floats(-1, 21)))
        ps.append(p)
        qs.append(q)
    return np.array(ps, float), np.array(qs, float)


def shifted(p, q, delta):
    """The segments moved sideways by ``delta`` (along their left normal)."""
    d = q - p
    n = np.column_stack([-d[:, 1], d[:, 0]])
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    return p + delta * n, q + delta * n


@settings(
    max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(data=st.data())
def test_interior_length_matches_shapely(data):
    """Equal to shapely's length up to the documented tolerance: a boundary vertex within
    ``RTOL * scale`` of a segment's line counts as on it, so a segment that close to an edge may
    take the value shapely gives for the segment moved off that line by a few ``RTOL * scale``."""
    geom = data.draw(grid_polygons())
    p, q = data.draw(segments_for(geom))
    got = interior_length(p, q, edges_of(geom))
    assert np.all(got >= 0)
    ref = shapely_interior(p, q, geom)
    scale = max(float(np.abs(np.concatenate([p, q])).max()), 21.0)
    close = np.isclose(got, ref, atol=1e-9, rtol=1e-9)
    for delta in (4 * RTOL * scale, -4 * RTOL * scale):
        pp, qq = shifted(p, q, delta)
        close |= np.isclose(got, shapely_interior(pp, qq, geom), atol=1e-8, rtol=1e-8)
    assert close.all(), (p[~close], q[~close], got[~close], ref[~close])


def test_many_rings_take_the_sorted_sweep_and_agree_with_shapely(monkeypatch):
    """Past DENSE_PAIRS the (segment, ring) boxes are matched by sorting: same lengths."""
    import problems._interior as interior_mod

    rng = np.random.default_rng(5)
    shelves = shapely.union_all([box(x, y, x + 2, y + 0.6) for x in range(0, 20, 3) for y in
                                 range(0, 20, 2)])  # fmt: skip
    p = rng.uniform(-1, 21, (3000, 2))
    q = p + rng.normal(0, 2, (3000, 2))
    e = edges_of(shelves)
    dense = interior_length(p, q, e)
    monkeypatch.setattr(interior_mod, "DENSE_PAIRS", 0)
    np.testing.assert_array_equal(interior_length(p, q, e), dense)
    np.testing.assert_allclose(dense, shapely_interior(p, q, shelves), atol=1e-9)


def test_segment_a_hair_off_an_edge_follows_the_documented_tolerance():
    """The example hypothesis once found: 1e-12 inside a square's edge counts as on it."""
    square = box(0, 0, 2, 2)
    p, q = np.array([[-1.0, 1e-12]]), np.array([[3.0, 1e-12]])
    assert interior_length(p, q, edges_of(square))[0] == 0.0
    assert shapely_interior(p, q, square)[0] == pytest.approx(2.0)  # shapely: inside


def test_many_random_segments_case_like():
    rng = np.random.default_rng(0)
    geom = shapely.union_all(
        [Polygon(rng.uniform(0, 10, (3, 2))).buffer(0.3, quad_segs=4) for _ in range(6)]
    )
    p = rng.uniform(-1, 11, (2000, 2))
    q = rng.uniform(-1, 11, (2000, 2))
    np.testing.assert_allclose(
        interior_length(p, q, edges_of(geom)), shapely_interior(p, q, geom), atol=1e-9
    )


# --- min_sync_distance ------------------------------------------------------------------------


def dense_min_distance(paths, n_samples=4001):
    """Minimum over uniformly sampled times (the only approximation: sampling)."""
    paths = np.asarray(paths, float)
    n, r, _, _ = paths.shape
    seg = np.linalg.norm(np.diff(paths, axis=2), axis=-1)
    times = np.concatenate([np.zeros((n, r, 1)), np.cumsum(seg, axis=2)], axis=2)
    out = np.full(n, np.inf)
    steps = np.zeros(n)
    for i in range(n):
        ts = np.linspace(0, times[i, :, -1].max(), n_samples)
        steps[i] = ts[1] - ts[0]
        pos = np.stack(
            [
                np.column_stack(
                    [
                        np.interp(ts, times[i, k], paths[i, k, :, 0]),
                        np.interp(ts, times[i, k], paths[i, k, :, 1]),
                    ]
                )
                for k in range(r)
            ]
        )
        for a in range(r):
            for b in range(a + 1, r):
                out[i] = min(out[i], np.linalg.norm(pos[a] - pos[b], axis=1).min())
    return out, steps


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    pts=st.lists(
        st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=2 * 2 * 1, max_size=3 * 3 * 5
    ),
    r=st.integers(2, 3),
)
def test_min_sync_distance_against_dense_sampling(pts, r):
    k = len(pts) // r
    if k < 1:
        return
    paths = np.array(pts[: r * k], float).reshape(1, r, k, 2) * 0.5
    exact = min_sync_distance(paths)
    dense, step = dense_min_distance(paths)
    assert np.all(exact <= dense + 1e-9)  # never above any sampled distance
    assert np.all(dense - exact <= step + 1e-9)  # relative speed <= 2: sampling error <= step


def test_min_sync_distance_hand_cases():
    head_on = [[[0, 0], [10, 0]], [[10, 0], [0, 0]]]
    parallel = [[[0, 0], [10, 0]], [[0, 3], [10, 3]]]
    # robot 1 arrives at (2, 0) at t = 2 and waits; robot 0 passes there at t = 4
    through_target = [[[0, 2], [0, 0], [4, 0]], [[0, -2], [2, -2], [2, 0]]]
    paths = np.array([head_on, parallel], float)
    np.testing.assert_allclose(min_sync_distance(paths), [0.0, 3.0], atol=1e-12)
    assert min_sync_distance(np.array([through_target], float))[0] == pytest.approx(0.0, abs=1e-12)
    # zero-length segments and a robot that never moves
    still = [[[1, 1], [1, 1], [1, 1]], [[4, 1], [4, 1], [0, 1]]]
    assert min_sync_distance(np.array([still], float))[0] == pytest.approx(0.0, abs=1e-12)
    assert np.isinf(min_sync_distance(np.zeros((3, 1, 4, 2)))).all()


def test_min_sync_distance_bad_input():
    with pytest.raises(ValueError, match="paths must have shape"):
        min_sync_distance(np.zeros((2, 3, 2)))
    with pytest.raises(ValueError, match="NaN"):
        min_sync_distance(np.full((1, 2, 2, 2), np.nan))


def test_min_sync_distance_vectorised_matches_one_by_one():
    rng = np.random.default_rng(1)
    paths = rng.uniform(0, 5, (7, 4, 5, 2))
    together = min_sync_distance(paths)
    alone = np.array([min_sync_distance(paths[i : i + 1])[0] for i in range(7)])
    np.testing.assert_allclose(together, alone)
    line = LineString(paths[0, 0])  # sanity: the kernel is not a path-to-path distance
    assert together[0] >= line.distance(LineString(paths[0, 1])) - 1e-12


# --- timed trajectories, conflicts ------------------------------------------------------------


def dense_timed_min_distance(times, points, n_samples=6001):
    """Per pair, the minimum over densely sampled times, with np.interp on each robot."""
    t_end = times[..., -1].max()
    ts = np.linspace(0.0, t_end, n_samples)
    r = times.shape[0]
    pos = np.stack(
        [
            np.column_stack(
                [np.interp(ts, times[k], points[k, :, 0]), np.interp(ts, times[k], points[k, :, 1])]
            )
            for k in range(r)
        ]
    )
    d = {(a, b): np.linalg.norm(pos[a] - pos[b], axis=1).min() for a in range(r) for b in range(a)}
    return d, ts[1] - ts[0]


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    pts=st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=12, max_size=12),
    delays=st.lists(st.floats(0, 3), min_size=3, max_size=3),
    waits=st.lists(st.floats(0, 2), min_size=6, max_size=6),
)
def test_timed_distance_against_dense_sampling(pts, delays, waits):
    paths = np.array(pts, float).reshape(1, 3, 4, 2) * 0.5
    t, x = schedule(paths, np.array([delays]), np.array(waits).reshape(1, 3, 2))
    exact = min_sync_distance(x, t)[0]
    dense, step = dense_timed_min_distance(t[0], x[0])
    assert exact <= min(dense.values()) + 1e-9
    assert min(dense.values()) - exact <= step + 1e-9  # relative speed <= 2
    sep = 1.0
    pairs = close_pairs(x, sep, t)
    for a, b, d in zip(pairs.a, pairs.b, pairs.distance, strict=True):
        assert d <= dense[(b, a)] + 1e-9 and dense[(b, a)] - d <= step + 1e-9
    found = {(int(b), int(a)) for a, b in zip(pairs.a, pairs.b, strict=True)}
    assert {k for k, v in dense.items() if v < sep - step - 1e-9} <= found


def test_a_delay_resolves_a_crossing():
    """Robot 0 goes right along y = 5, robot 1 up along x = 5: both reach (5, 5) at t = 5."""
    cross = np.array([[[(0.0, 5.0), (10.0, 5.0)], [(5.0, 0.0), (5.0, 10.0)]]])
    assert min_sync_distance(cross)[0] == pytest.approx(0.0, abs=1e-12)
    t, x = schedule(cross, np.array([[0.0, 3.0]]))
    # r0 = (t, 5), r1 = (5, t - 3): closest at t = 6.5, 3 / sqrt(2) apart
    assert min_sync_distance(x, t)[0] == pytest.approx(3 / np.sqrt(2), abs=1e-12)
    pairs = close_pairs(x, 2.5, t)
    assert pairs.time[0] == pytest.approx(6.5, abs=1e-9)
    assert len(close_pairs(x, 2.0, t).a) == 0


def lanes(n):
    """n robots in separate horizontal lanes 2 apart, all going right: no conflict."""
    y = 2.0 * np.arange(n)
    return np.stack(
        [np.column_stack([np.zeros(n), y]), np.column_stack([np.full(n, 10.0), y])], axis=1
    )


@pytest.mark.parametrize("n_conflicts", [2, 3, 7])
def test_shortfall_counts_every_conflict(n_conflicts):
    """Each head-on pair adds its shortfall to both robots; resolving one lowers the total."""
    base = lanes(2 * n_conflicts)  # robots 2k, 2k+1 will meet head-on in lane 2k
    paths = base.copy()
    for k in range(n_conflicts):
        paths[2 * k + 1] = base[2 * k][::-1] + [0.0, 0.2]  # 0.2 off the lane, other way
    sep = 0.5
    short = separation_shortfall(paths[None], sep)[0]
    np.testing.assert_allclose(short, np.full(2 * n_conflicts, sep - 0.2), atol=1e-12)
    totals = [short.sum()]
    for k in range(n_conflicts):  # resolve the conflicts one at a time
        paths[2 * k + 1] = base[2 * k + 1]
        totals.append(separation_shortfall(paths[None], sep)[0].sum())
    assert all(a > b for a, b in zip(totals, totals[1:], strict=False))
    assert totals[-1] == 0.0


def test_shortfall_three_robots_one_point():
    """Three robots through one point at one time: three pairs, each robot in two."""
    ang = np.array([0.0, 2 * np.pi / 3, 4 * np.pi / 3])
    s = np.column_stack([np.cos(ang), np.sin(ang)]) * 5
    paths = np.stack([s, -s], axis=1)[None]
    short = separation_shortfall(paths, 1.0)
    np.testing.assert_allclose(short, [[2.0, 2.0, 2.0]], atol=1e-9)
    assert len(close_pairs(paths, 1.0).a) == 3


@settings(max_examples=30, deadline=None, derandomize=True)
@given(seed=st.integers(0, 10_000), timed=st.booleans())
def test_broad_phase_misses_nothing(seed, timed):
    """separation_shortfall (broad phase + exact pairs) equals the all-pairs computation."""
    import problems._pairs as pairs_mod

    old, pairs_mod.ALL_PAIRS_UP_TO = pairs_mod.ALL_PAIRS_UP_TO, 0  # force the broad phase
    try:
        _check_against_all_pairs(seed, timed)
    finally:
        pairs_mod.ALL_PAIRS_UP_TO = old


def test_broad_phase_culls_robots_that_stay_apart():
    """Robots in separate lanes: the broad phase hands no pair to the exact kernel."""
    from problems._pairs import candidate_pairs
    from problems.geometry import _flat

    paths = lanes(40)[None].repeat(3, axis=0)
    t, x = _flat(paths, None)
    ra, rb = candidate_pairs(t, x, 40, 0.5)
    assert len(ra) == 0
    paths[1, 7] = paths[1, 8][::-1]  # individual 1: robot 7 now drives head-on into robot 8
    t, x = _flat(paths, None)
    ra, rb = candidate_pairs(t, x, 40, 0.5)
    assert list(zip(ra // 40, ra % 40, rb % 40, strict=True)) == [(1, 7, 8)]


def _check_against_all_pairs(seed, timed):
    rng = np.random.default_rng(seed)
    n, r, k = 3, int(rng.integers(2, 9)), int(rng.integers(2, 6))
    paths = rng.uniform(0, 10, (n, r, k, 2))
    sep = float(rng.uniform(0.1, 3.0))
    t, x = (None, paths)
    if timed:
        t, x = schedule(paths, rng.uniform(0, 3, (n, r)), rng.uniform(0, 2, (n, r, k - 2)))
    want = np.zeros((n, r))
    for a in range(r):
        for b in range(a + 1, r):
            d = min_sync_distance(x[:, [a, b]], None if t is None else t[:, [a, b]])
            want[:, a] += np.maximum(0.0, sep - d)
            want[:, b] += np.maximum(0.0, sep - d)
    np.testing.assert_allclose(separation_shortfall(x, sep, t), want, atol=1e-9)


def test_timed_bad_input():
    paths = np.zeros((1, 2, 3, 2))
    with pytest.raises(ValueError, match="times must have shape"):
        min_sync_distance(paths, np.zeros((1, 2, 2)))
    with pytest.raises(ValueError, match="start at 0"):
        min_sync_distance(paths, np.ones((1, 2, 3)))
    with pytest.raises(ValueError, match="non-decreasing"):
        min_sync_distance(paths, np.array([[[0.0, 2.0, 1.0]] * 2]))
    with pytest.raises(ValueError, match="min_separation"):
        separation_shortfall(paths, -1.0)


def test_one_pair_alone_and_in_a_batch_give_the_same_closest_approach():
    """The exact kernel on a single pair (a block of one column) agrees with the same pair
    among others, distance and time."""
    rng = np.random.default_rng(11)
    x = rng.uniform(0, 5, (6, 3, 4, 2))
    t, p = schedule(x, rng.uniform(0, 1, (6, 3)), rng.uniform(0, 1, (6, 3, 2)))
    batch = close_pairs(p, 10.0, t)  # every pair
    for n in range(6):
        one = close_pairs(p[n : n + 1, :2], 10.0, t[n : n + 1, :2])  # one pair only
        k = np.flatnonzero((batch.individual == n) & (batch.a == 0) & (batch.b == 1))[0]
        assert one.distance[0] == batch.distance[k]
        assert one.time[0] == batch.time[k]


def test_a_fixed_scale_makes_each_segment_independent_of_the_others():
    # a segment 3e-10 inside the square, along its top edge: within the rounding tolerance
    # of a large scale, outside that of a small one
    square = np.array([[(0, 0), (2, 0)], [(2, 0), (2, 2)], [(2, 2), (0, 2)], [(0, 2), (0, 0)]],
                      dtype=float)
    p, q = np.array([[0.5, 2 - 3e-10]]), np.array([[1.5, 2 - 3e-10]])
    far_p, far_q = np.vstack([p, [[100.0, 100.0]]]), np.vstack([q, [[101.0, 100.0]]])
    # the default scale is the call's largest coordinate: the far segment changes the answer
    assert interior_length(p, q, square)[0] == pytest.approx(1.0)
    assert interior_length(far_p, far_q, square)[0] == 0.0
    for scale in (10.0, 1.0):
        alone = interior_length(p, q, square, scale=scale)[0]
        assert interior_length(far_p, far_q, square, scale=scale)[0] == alone
