"""Tests for problems/arena.py."""

import math
import pickle

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon

from problems.arena import INFLATION_FACTOR, Arena, inflate

SQUARE = [(4, 4), (6, 4), (6, 6), (4, 6)]
ROBOTS = [((1, 1), (9, 9)), ((1, 9), (9, 1))]


def make(**kw):
    args = {"bounds": (0, 0, 10, 10), "obstacles": [SQUARE], "robots": ROBOTS}
    args.update(kw)
    return Arena(**args)


def test_attributes():
    a = make(robot_radius=0.1, clearance=0.05, name="demo", metadata={"k": [1, 2]})
    assert a.bounds == (0.0, 0.0, 10.0, 10.0)
    assert a.n_robots == 2 and a.n_obstacles == 1
    assert a.robots.shape == (2, 2, 2)
    np.testing.assert_array_equal(a.starts, [[1, 1], [1, 9]])
    np.testing.assert_array_equal(a.targets, [[9, 9], [9, 1]])
    assert a.inflation == pytest.approx(0.15)
    assert a.min_separation == pytest.approx(0.25)
    assert a.name == "demo" and a.metadata == {"k": [1, 2]}
    assert isinstance(a.obstacles[0], Polygon)
    assert len(a.inflated) == 1 and a.blocked.equals(a.inflated[0])
    assert a.edges.shape[1:] == (2, 2)
    assert "demo" in repr(a)


def test_immutable_and_read_only():
    a = make()
    with pytest.raises(AttributeError):
        a.clearance = 1.0
    with pytest.raises(ValueError):
        a.robots[0, 0, 0] = 3.0
    with pytest.raises(ValueError):
        a.edges[0, 0, 0] = 3.0
    # the caller's input is copied
    robots = np.array(ROBOTS, dtype=float)
    b = make(robots=robots)
    robots[0, 0] = (5, 5)
    assert tuple(b.starts[0]) == (1.0, 1.0)


def test_orientation_and_closing_vertex():
    cw = [(4, 4), (4, 6), (6, 6), (6, 4), (4, 4)]
    a = make(obstacles=[cw, Polygon(SQUARE)])
    for p in a.obstacles:
        assert p.exterior.is_ccw
        assert len(p.exterior.coords) == 5  # 4 vertices + closing one
    assert a.obstacles[0].equals(Polygon(SQUARE))


def test_no_inflation_keeps_obstacles():
    a = make()
    assert a.inflated[0].equals(a.obstacles[0])
    assert a.edges.shape == (4, 2, 2)
    assert {tuple(e) for e in a.edges[:, 0]} == {(4, 4), (6, 4), (6, 6), (4, 6)}


@pytest.mark.parametrize("r", [0.1, 0.5, 1.3])
@pytest.mark.parametrize(
    "poly",
    [SQUARE, [(1, 1), (5, 2), (2, 4)], [(2, 2), (8, 2), (8, 4), (4, 4), (4, 8), (2, 8)]],
)
def test_inflation_contains_exact_buffer(poly, r):
    a = Arena((-5, -5, 15, 15), [poly], [((-4, -4), (-4, 14))], robot_radius=r)
    inflated = a.inflated[0]
    exact = Polygon(poly).buffer(r, quad_segs=512)  # vertices on the exact offset curve
    assert inflated.buffer(1e-12).covers(exact)
    assert inflated.is_valid and inflated.exterior.is_ccw
    # every boundary point is between r and r / cos(pi / 32) from the obstacle
    ring = inflated.exterior
    samples = shapely.line_interpolate_point(ring, np.linspace(0, ring.length, 4001))
    d = shapely.distance(Polygon(poly), samples)
    assert d.min() >= r * (1 - 1e-9)
    assert d.max() <= r * INFLATION_FACTOR * (1 + 1e-9)
    assert d.max() >= r * (1 + 0.004)  # the bound is attained at the corners
    assert INFLATION_FACTOR - 1 == pytest.approx(0.00484, rel=1e-2)


def test_plain_buffer_would_not_be_conservative():
    # documents why arena.inflate does not use polygon.buffer(r / cos(pi / 32), quad_segs=8)
    tri = Polygon([(1, 1), (5, 2), (2, 4)])
    buffered = tri.buffer(0.1 * INFLATION_FACTOR, quad_segs=8)
    assert not buffered.covers(tri.buffer(0.1, quad_segs=512))
    assert inflate(tri, 0.1).covers(tri.buffer(0.1, quad_segs=512))


def test_clearance_adds_to_inflation():
    a = make(robot_radius=0.2, clearance=0.3)
    b = make(robot_radius=0.5)
    assert a.inflated[0].equals(b.inflated[0])


def test_overlapping_obstacles_union_edges():
    other = [(5, 5), (7, 5), (7, 7), (5, 7)]
    a = make(obstacles=[SQUARE, other])
    assert a.blocked.geom_type == "Polygon"
    seg_len = np.linalg.norm(a.edges[:, 1] - a.edges[:, 0], axis=1)
    assert seg_len.sum() == pytest.approx(a.blocked.boundary.length)
    assert seg_len.sum() == pytest.approx(12.0)


def test_edges_include_holes():
    ring = [(2, 2), (8, 2), (8, 8), (2, 8)]
    parts = [
        [(2, 2), (8, 2), (8, 3), (2, 3)],
        [(2, 7), (8, 7), (8, 8), (2, 8)],
        [(2, 3), (3, 3), (3, 7), (2, 7)],
        [(7, 3), (8, 3), (8, 7), (7, 7)],
    ]
    a = Arena((0, 0, 10, 10), parts, [((1, 1), (5, 5))])
    assert len(a.blocked.interiors) == 1
    seg_len = np.linalg.norm(a.edges[:, 1] - a.edges[:, 0], axis=1)
    assert seg_len.sum() == pytest.approx(Polygon(ring).length + 16.0)


def test_touching_is_allowed():
    # start on an edge, target on a vertex, second robot starts on the map edge
    a = make(robots=[((4, 5), (6, 6)), ((0, 5), (10, 0))])
    assert a.n_robots == 2
    # with inflation: a point on the inflated boundary is allowed (axis-aligned edges are
    # offset by exactly the inflation), a point just inside is not
    r = 0.25
    b = make(robots=[((5, 4 - r), (9, 9))], robot_radius=r)
    assert b.inflated[0].boundary.distance(Point(5, 4 - r)) == 0.0
    with pytest.raises(ValueError, match="robot 0 start"):
        make(robots=[((5, 4 - r + 1e-9), (9, 9))], robot_radius=r)


BAD = [
    ({"bounds": (0, 0, math.nan, 10)}, "bounds must be finite"),
    ({"bounds": (0, 0, 10)}, "bounds must be 4 numbers"),
    ({"bounds": (10, 0, 0, 10)}, r"bounds: xmin \(10\) must be smaller than xmax \(0\)"),
    ({"bounds": (0, 5, 10, 5)}, r"bounds: ymin \(5\) must be smaller than ymax \(5\)"),
    ({"robots": []}, "at least one robot"),
    ({"robots": [((1, 1), (2, 2)), ((3, 3), (3, 3))]}, r"robot 1: start equals target \(3, 3\)"),
    ({"robots": [((1, math.inf), (2, 2))]}, "robot 0: start or target has a NaN"),
    ({"robots": [((1, 1), (2, math.nan))]}, "robot 0: start or target has a NaN"),
    ({"robots": [(1, 1, 2, 2)]}, "robots must be a sequence"),
    ({"robots": [((1, 1), (9, 9)), ((-1, 1), (2, 2))]}, r"robot 1 start \(-1, 1\) lies outside"),
    ({"robots": [((1, 1), (9, 10.5))]}, r"robot 0 target \(9, 10.5\) lies outside"),
    ({"robots": [((5, 5), (9, 9))]}, r"robot 0 start \(5, 5\) lies inside obstacle 0$"),
    (
        {"robots": [((1, 1), (5, 3.8))], "clearance": 0.3},
        r"robot 0 target \(5, 3.8\) lies inside obstacle 0 inflated by 0.3",
    ),
    (
        {"obstacles": [SQUARE, SQUARE, [(0, 0), (1, 1), (1, 0), (0, 1)]]},
        r"obstacle 2 is not a valid polygon: Self-intersection\[",
    ),
    ({"obstacles": [[(0, 0), (1, 1)]]}, "obstacle 0 has 2 vertices; a polygon needs at least 3"),
    ({"obstacles": [[(0, 0), (1, 1), (0, 0)]]}, "obstacle 0 has 2 vertices"),
    ({"obstacles": [SQUARE, [(0, 0), (1, math.nan), (1, 0)]]}, "obstacle 1 has a NaN or infinite"),
    ({"obstacles": [[(0, 0, 0), (1, 1, 1), (1, 0, 0)]]}, "obstacle 0 must be a sequence of"),
    (
        {"obstacles": [[(0, 0), (1, 1), (2, 2)]]},
        "obstacle 0 (is not a valid polygon|has zero area)",
    ),
    (
        {"obstacles": [Polygon([(0, 0), (3, 0), (3, 3)], [[(1, 0.5), (2, 0.5), (2, 1)]])]},
        "obstacle 0 has holes",
    ),
    ({"obstacles": [shapely.MultiPolygon([Polygon(SQUARE)])]}, "obstacle 0 is a MultiPolygon"),
    ({"robot_radius": -0.1}, r"^robot_radius must be a finite number >= 0, got -0.1$"),
    ({"clearance": -1}, r"^clearance must be a finite number >= 0, got -1"),
    ({"clearance": math.nan}, "clearance must be a finite number >= 0, got nan"),
    ({"robot_radius": "big"}, "robot_radius must be a finite number >= 0, got 'big'"),
    ({"name": 3}, "name must be a string"),
    ({"metadata": [1]}, "metadata must be a mapping"),
]


@pytest.mark.parametrize(("kw", "match"), BAD)
def test_validation_errors(kw, match):
    with pytest.raises(ValueError, match=match):
        make(**kw)


def test_paper_example_message():
    obstacles = [[(4, 2), (16, 2), (16, 4), (10, 4), (10, 6), (4, 6)]]
    robots = [((10.5, 4.5), (4.5, 15.5)), ((14.5, 13.25), (7, 1)), ((13.25, 1.75), (9, 9.5))]
    with pytest.raises(ValueError) as info:
        Arena((0, 0, 20, 20), obstacles, robots, clearance=0.3)
    assert str(info.value) == "robot 2 start (13.25, 1.75) lies inside obstacle 0 inflated by 0.3"


def test_seam_between_overlapping_obstacles_is_inside():
    left = [(0, 0), (2, 0), (2, 2), (0, 2)]
    right = [(2, 0), (4, 0), (4, 2), (2, 2)]
    with pytest.raises(ValueError, match="union of the inflated obstacles"):
        Arena((-1, -1, 5, 5), [left, right], [((2, 1), (4.5, 4.5))])


def test_with_():
    a = make(robot_radius=0.1, name="x")
    b = a.with_(clearance=0.2)
    assert b.clearance == 0.2 and b.robot_radius == 0.1 and b.name == "x"
    assert a.clearance == 0.0
    with pytest.raises(TypeError, match="unknown field"):
        a.with_(radius=1)
    with pytest.raises(ValueError, match="robot 0 target"):
        make(robots=[((1, 1), (5, 3.8))]).with_(clearance=0.3)


def test_pickle_round_trip():
    a = make(robot_radius=0.1, name="x")
    hash(a)
    b = pickle.loads(pickle.dumps(a))
    assert b == a and hash(b) == hash(a)
    assert not b.robots.flags.writeable and not b.edges.flags.writeable
    with pytest.raises(AttributeError):
        b.name = "y"


def test_dict_round_trip_and_equality():
    a = make(robot_radius=0.1, name="x", metadata={"paper_lengths": [1.5, 2.5]})
    d = a.to_dict()
    assert d["robots"][0] == {"start": [1.0, 1.0], "target": [9.0, 9.0]}
    b = Arena.from_dict(d)
    assert b == a and hash(b) == hash(a)
    assert b != a.with_(clearance=0.1)
    pairs = dict(d, robots=[[[1, 1], [9, 9]], [[1, 9], [9, 1]]])
    assert Arena.from_dict(pairs) == a


@pytest.mark.parametrize(
    ("d", "match"),
    [
        ({"robots": ROBOTS}, "missing the required key 'bounds'"),
        ({"bounds": (0, 0, 10, 10)}, "missing the required key 'robots'"),
        ({"bounds": (0, 0, 10, 10), "robots": ROBOTS, "colour": 1}, "unknown arena key"),
        ({"bounds": (0, 0, 10, 10), "robots": [{"start": (1, 1)}]}, "robot 0: needs both"),
        ({"bounds": (0, 0, 10, 10), "robots": [{"start": 1, "end": 2}]}, "robot 0: unknown"),
    ],
)
def test_from_dict_errors(d, match):
    with pytest.raises(ValueError, match=match):
        Arena.from_dict(d)


# --- arenas that can never be feasible, and loose input (issues 8 and 9) ----------------------
def test_close_starts_rejected_naming_both_robots():
    robots = [((1, 1), (9, 9)), ((1, 2), (8, 9)), ((5, 1), (9, 5)), ((1, 2.1), (9, 7))]
    with pytest.raises(ValueError) as info:
        make(robots=robots, robot_radius=0.1)
    assert str(info.value) == (
        "robots 1 and 3: starts (1, 2) and (1, 2.1) are 0.1 apart, closer than min_separation 0.2"
    )
    # exactly min_separation apart is allowed (conflict means strictly closer)
    make(robots=robots, robot_radius=0.05)


def test_close_targets_rejected_and_clearance_counts():
    robots = [((1, 1), (9, 9)), ((1, 3), (9, 8.7))]
    make(robots=robots, robot_radius=0.1)
    with pytest.raises(
        ValueError, match=r"robots 0 and 1: targets \(9, 9\) and \(9, 8.7\) are 0.3"
    ):
        make(robots=robots, robot_radius=0.1, clearance=0.2)  # min_separation 0.4


def test_shared_start_rejected_even_for_point_robots():
    robots = [((1, 1), (9, 9)), ((1, 1), (8, 9))]
    with pytest.raises(ValueError, match=r"robots 0 and 1: starts \(1, 1\) and \(1, 1\)"):
        make(robots=robots)
    with pytest.raises(ValueError, match=r"\(1, 1\) are 0 apart, closer than min_separation 0.2"):
        make(robots=robots, robot_radius=0.1)
    with pytest.raises(ValueError, match="robots 0 and 1: targets .* the same point"):
        make(robots=[((1, 1), (9, 9)), ((2, 1), (9, 9))])


def test_separation_check_scales_and_names_the_first_pair():
    # 2000 robots on a grid 0.25 apart: fine at radius 0.1, the first pair named at 0.15
    g = np.stack(np.meshgrid(np.arange(50) * 0.25, np.arange(40) * 0.25), -1).reshape(-1, 2)
    robots = np.stack([g + 0.5, g[::-1] + 0.5 + 0.125], axis=1)
    a = Arena((0, 0, 14, 11), [], robots, robot_radius=0.1)
    assert a.n_robots == 2000
    with pytest.raises(ValueError, match=r"^robots 0 and 1: starts \(0.5, 0.5\) and \(0.75, 0.5\)"):
        Arena((0, 0, 14, 11), [], robots, robot_radius=0.15)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"robot_radius": True}, "robot_radius must be a finite number >= 0, got True"),
        ({"robot_radius": "0.1"}, "robot_radius must be a finite number >= 0, got '0.1'"),
        ({"clearance": np.bool_(False)}, "clearance must be a finite number >= 0, got "),
        ({"bounds": ["0", "0", "10", "10"]}, r"bounds must be 4 numbers .*got str '0'"),
        ({"bounds": np.array(["0", "0", "10", "10"])}, r"bounds must be 4 numbers .*got str"),
        ({"bounds": (0, 0, True, 10)}, r"bounds must be 4 numbers .*got bool True"),
        ({"robots": [((1, 1), (9, 9)), (("1", 9), (9, 1))]}, "robot 1: start and target must be"),
        ({"robots": np.array([[["1", "1"], ["9", "9"]]])}, "robots must hold numbers"),
        ({"obstacles": [[(4, 4), (6, True), (6, 6)]]}, "obstacle 0: vertices must be numbers"),
        ({"metadata": {"objectives": "length"}}, "metadata.objectives must be a list of str"),
        ({"metadata": {"objectives": ["length", 1]}}, "metadata.objectives must be a list"),
        ({"metadata": {"timing": True}}, "metadata.timing must be a string, got bool True"),
    ],
)
def test_non_numbers_rejected_naming_key_and_type(kw, match):
    with pytest.raises(ValueError, match=match):
        make(**kw)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"robot_radius": 1e308}, r"^robot_radius must be at most the diagonal of the bounds"),
        ({"clearance": 1e308}, r"^clearance must be at most the diagonal of the bounds"),
        ({"robot_radius": 15.0}, r"robot_radius .* \(14.1421\), got 15$"),
        ({"bounds": (0, 0, 1e300, 1e300)}, r"^bounds must lie within \+-1e\+12"),
        ({"bounds": (-1e13, 0, 10, 10)}, r"^bounds must lie within"),
        ({"obstacles": [[(4, 4), (1e300, 4), (6, 6)]]}, r"^obstacle 0 has a coordinate beyond"),
    ],
)
def test_huge_values_give_one_line_errors(kw, match):
    with pytest.raises(ValueError, match=match) as info:
        make(**kw)
    assert "\n" not in str(info.value)


def test_numpy_numbers_are_accepted():
    a = make(
        bounds=np.array([0, 0, 10, 10], dtype=np.int32),
        robots=np.array(ROBOTS, dtype=np.float32),
        robot_radius=np.float64(0.1),
        clearance=np.int64(0),
    )
    assert a.robot_radius == 0.1 and a.bounds == (0, 0, 10, 10)


def test_inside_names_lowest_obstacle_among_many():
    # the point lies inside obstacles 3 and 5 (overlapping); obstacle 3 is named
    squares = [[(x, 0), (x + 1, 0), (x + 1, 1), (x, 1)] for x in range(0, 10, 2)]
    big = [(7.5, 0.2), (9.5, 0.2), (9.5, 0.8), (7.5, 0.8)]
    robots = [((9, 9), (1, 9)), ((8.9, 5), (6.5, 0.5))]
    with pytest.raises(ValueError, match=r"^robot 1 target \(6.5, 0.5\) lies inside obstacle 3$"):
        Arena((0, 0, 10, 10), [*squares, big, squares[3]], robots)
