"""Tests for problems/generators.py and the crowded catalogue instances."""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from scipy.spatial.distance import pdist
from shapely.geometry import LineString, box

from problems.arena import Arena
from problems.catalogue import load_arena
from problems.generators import check_arena, ring_swap, warehouse
from problems.shortest_path import shortest_path

# the maintenance script that writes the catalogue files, loaded by path (it is not installed)
_SCRIPT = Path(__file__).resolve().parents[2] / "docs" / "scripts" / "generate_arenas.py"
_SPEC = importlib.util.spec_from_file_location("generate_arenas", _SCRIPT)
generate_arenas = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(generate_arenas)

CROWDED = {
    # name: (n_robots, robot_radius, pattern)
    "warehouse_swap20": (20, 0.1, "swap"),
    "warehouse_swap50": (50, 0.2, "swap"),
    "warehouse_cross50": (50, 0.1, "cross"),
    "warehouse_swap100": (100, 0.3, "swap"),
}


def assert_well_separated(arena):
    for pts in (arena.starts, arena.targets):
        assert pdist(pts).min(initial=np.inf) >= arena.min_separation
    for pts in (arena.starts, arena.targets):
        assert not np.any(shapely.contains_properly(arena.blocked, shapely.points(pts)))
    free = box(*arena.bounds).difference(arena.blocked)
    assert free.geom_type == "Polygon"


def assert_crowded_metadata(arena, family):
    assert arena.metadata["objectives"] == ["length", "makespan"]
    assert arena.metadata["timing"] == "waits"
    assert arena.metadata["generator"]["family"] == family
    assert arena.metadata["generator"]["n_robots"] == arena.n_robots
    assert isinstance(arena.metadata["source"], str)


@pytest.mark.parametrize("n", [1, 2, 7, 12])
@pytest.mark.parametrize("radius", [0.1, 0.3])
def test_warehouse_swap_layout(n, radius):
    a = warehouse(n, robot_radius=radius)
    n_aisles = math.ceil(n / 2)
    assert a.name == f"warehouse_swap{n}"
    assert (a.n_robots, a.n_obstacles) == (n, 3 * (n_aisles + 1))
    assert a.robot_radius == radius and a.clearance == 0
    assert_crowded_metadata(a, "warehouse")
    assert_well_separated(a)
    # robot 2k and 2k + 1 swap head-on along one aisle; aisles differ between pairs
    y = a.starts[:, 1]
    np.testing.assert_array_equal(a.targets[:, 1], y)
    assert len(np.unique(y)) == n_aisles
    for k in range(n // 2):
        assert y[2 * k] == y[2 * k + 1]
        assert a.targets[2 * k, 0] > a.starts[2 * k, 0]  # left to right
        assert a.targets[2 * k + 1, 0] < a.starts[2 * k + 1, 0]  # right to left
    if n % 2:
        assert np.sum(y == y[-1]) == 1  # the last robot has no partner
    # every shortest path is the straight line along the aisle
    for i in range(n):
        length, path = shortest_path(a, i)
        assert len(path) == 2
        assert length == pytest.approx(np.linalg.norm(a.targets[i] - a.starts[i]))
    # starts and targets are at least one inflation away from every shelf
    shelves = shapely.union_all(a.obstacles)
    for pts in (a.starts, a.targets):
        assert shapely.distance(shelves, shapely.points(pts)).min() >= radius


def test_warehouse_shelf_geometry():
    a = warehouse(4, shelf_length=4.0, shelf_depth=0.5, aisle=2.0, cross_aisle=3.0)
    x0 = np.array([p.bounds for p in a.obstacles])
    np.testing.assert_allclose(x0[:, 2] - x0[:, 0], 4.0)
    np.testing.assert_allclose(x0[:, 3] - x0[:, 1], 0.5)
    ys = np.unique(x0[:, 1])
    np.testing.assert_allclose(np.diff(ys), 2.5)  # depth + aisle
    xs = np.unique(x0[:, 0])
    np.testing.assert_allclose(np.diff(xs), 7.0)  # length + cross-aisle
    # aisle centres lie midway between shelf rows
    y = np.unique(a.starts[:, 1])
    np.testing.assert_allclose(y, ys[:-1] + 0.5 + 1.0)


def test_warehouse_cross_pattern():
    a = warehouse(50, pattern="cross", robot_radius=0.1, seed=0)
    assert a.name == "warehouse_cross50" and a.n_robots == 50
    assert_crowded_metadata(a, "warehouse")
    assert_well_separated(a)
    n_v = min(2 * (3 - 1), 50 // 5)
    horizontal = slice(0, 50 - n_v)
    # every dock robot changes aisle and side
    s, t = a.starts[horizontal], a.targets[horizontal]
    assert np.all(s[:, 1] != t[:, 1])
    assert np.all(np.sign(s[:, 0] - a.bounds[2] / 2) != np.sign(t[:, 0] - a.bounds[2] / 2))
    # the last n_v robots move vertically through the cross-aisles, both ways
    v = slice(50 - n_v, 50)
    np.testing.assert_array_equal(a.starts[v, 0], a.targets[v, 0])
    assert set(np.sign(a.targets[v, 1] - a.starts[v, 1])) == {-1.0, 1.0}
    # the straight lines cross each other many times
    lines = [LineString(r) for r in a.robots]
    crossings = sum(lines[i].crosses(lines[j]) for i in range(50) for j in range(i))
    assert crossings > 50
    for i in range(a.n_robots):
        shortest_path(a, i)  # every robot has a path (raises otherwise)


def test_warehouse_cross_seed():
    a = warehouse(20, pattern="cross", seed=0)
    assert warehouse(20, pattern="cross", seed=0) == a  # deterministic
    b = warehouse(20, pattern="cross", seed=1)
    np.testing.assert_array_equal(b.starts, a.starts)
    assert not np.array_equal(b.targets, a.targets)
    np.testing.assert_array_equal(np.sort(b.targets, axis=0), np.sort(a.targets, axis=0))
    assert warehouse(20) == warehouse(20, seed=5).with_(metadata=warehouse(20).metadata)


@pytest.mark.parametrize(
    ("kw", "error", "match"),
    [
        ({"n_robots": 0}, ValueError, r"^n_robots must be an integer >= 1, got 0$"),
        ({"n_robots": 2.5}, ValueError, r"^n_robots must be an integer >= 1, got 2.5$"),
        ({"n_robots": 4.0}, ValueError, r"^n_robots must be an integer >= 1, got 4.0$"),
        ({"n_robots": True}, ValueError, r"^n_robots must be an integer >= 1, got True$"),
        ({"robot_radius": 0}, ValueError, r"^robot_radius must be a finite number > 0, got 0.0$"),
        ({"robot_radius": math.nan}, ValueError, "robot_radius must be a finite number > 0"),
        ({"robot_radius": "0.1"}, ValueError, "robot_radius must be a finite number > 0, got '"),
        ({"robot_radius": 0.4}, ValueError, r"aisle \(1.5\) must be at least 4 \* robot_radius"),
        ({"aisle": 0.3}, ValueError, r"aisle \(0.3\) must be at least"),
        ({"cross_aisle": 0.3}, ValueError, r"cross_aisle \(0.3\) must be at least"),
        ({"pattern": "zigzag"}, ValueError, "^pattern must be one of 'swap', 'cross', got 'zig"),
        ({"n_shelf_columns": 0}, ValueError, "n_shelf_columns must be an integer >= 1, got 0"),
        ({"shelf_length": -1}, ValueError, "shelf_length must be a finite number > 0, got -1"),
        ({"shelf_depth": math.inf}, ValueError, "shelf_depth must be a finite number > 0"),
        ({"seed": -1}, ValueError, "seed must be an integer >= 0, got -1"),
        ({"seed": 1.0}, ValueError, "seed must be an integer >= 0, got 1.0"),
        ({"name": 3}, ValueError, "name must be a string"),
        ({"shelves": 3}, TypeError, "shelves"),
    ],
)
def test_warehouse_validation(kw, error, match):
    args = {"n_robots": 4, **kw}
    with pytest.raises(error, match=match):
        warehouse(**args)


@pytest.mark.parametrize("n", [1, 6, 11])
def test_ring_swap(n):
    a = ring_swap(n)
    assert a.name == f"ring_swap{n}" and a.n_robots == n and a.n_obstacles == 0
    assert_crowded_metadata(a, "ring_swap")
    c = a.bounds[2] / 2
    assert a.bounds == (0, 0, 2 * c, 2 * c)
    np.testing.assert_allclose(a.starts + a.targets, 2 * c, atol=1e-8)  # antipodal
    radius = a.metadata["generator"]["radius"]
    np.testing.assert_allclose(np.linalg.norm(a.starts - c, axis=1), radius, atol=1e-8)
    if n > 1:
        assert pdist(a.starts).min() >= 2 * a.min_separation - 1e-8
    for i in range(n):
        assert len(shortest_path(a, i)[1]) == 2  # straight through the centre


def test_ring_swap_center_obstacle_and_errors():
    a = ring_swap(6, radius=5.0, robot_radius=0.2, center_obstacle=1.0)
    assert a.n_obstacles == 1
    c = a.bounds[2] / 2
    np.testing.assert_allclose(a.obstacles[0].centroid.coords[0], (c, c), atol=1e-6)
    for i in range(6):
        length, path = shortest_path(a, i)
        assert len(path) > 2 and length > 10.0  # goes around the octagon
    with pytest.raises(ValueError, match=r"radius \(0.5\) is too small for 6 robots"):
        ring_swap(6, radius=0.5, robot_radius=0.3)
    with pytest.raises(ValueError, match="center_obstacle .* must be smaller than"):
        ring_swap(6, radius=3.0, center_obstacle=3.0)
    with pytest.raises(ValueError, match="center_obstacle must be a finite number >= 0, got"):
        ring_swap(6, center_obstacle=-1.0)
    with pytest.raises(TypeError):
        ring_swap(6, seed=1)


def test_check_arena_rejects_disconnected_free_space():
    wall = [(4.9, -1), (5.1, -1), (5.1, 11), (4.9, 11)]
    a = Arena((0, 0, 10, 10), [wall], [((1, 1), (2, 2))], name="split")
    with pytest.raises(RuntimeError, match="split: free space is not connected"):
        check_arena(a)


@pytest.mark.parametrize("name", sorted(CROWDED))
def test_crowded_catalogue_instances(name):
    n_robots, radius, pattern = CROWDED[name]
    a = load_arena(name)
    assert (a.n_robots, a.robot_radius) == (n_robots, radius)
    assert a.metadata["generator"]["pattern"] == pattern
    assert_crowded_metadata(a, "warehouse")
    # aisles at least 4 radii wide, as the solve targets require
    assert a.metadata["generator"]["aisle"] >= 4 * radius
    assert a == generate_arenas.GENERATED[name]()


def test_ring_swap6_and_crossing10_metadata():
    a = load_arena("ring_swap6")
    assert a.n_robots == 6
    assert_crowded_metadata(a, "ring_swap")
    c = load_arena("crossing10")
    assert c.metadata["objectives"] == ["length", "makespan"]
    assert c.metadata["timing"] == "waits"
