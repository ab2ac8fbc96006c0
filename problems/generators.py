"""Deterministic, parametrised generators of crowded arenas (robots that must coordinate).

* :func:`warehouse`: rows of axis-aligned rectangular shelves separated by horizontal aisles,
  the shelves of a row separated by vertical cross-aisles, a dock left and right of the shelf
  block and a margin above and below it. ``pattern="swap"`` puts one head-on swap pair in each
  aisle; ``pattern="cross"`` sends every dock robot to a different aisle on the other side and
  a few robots bottom-to-top (and top-to-bottom) through the cross-aisles.
* :func:`ring_swap`: robots on a circle, each going to the antipodal point.

Every generated arena is checked: its free space is connected and every robot has a
collision-free path (:func:`problems.shortest_path.shortest_path`, whose cache then holds the
answers). The generator parameters are recorded in ``metadata["generator"]``, with
``metadata["objectives"] = ["length", "makespan"]`` and ``metadata["timing"] = "waits"``:
crowded arenas are meant to be solved with waiting allowed, length against makespan.

Examples
--------
>>> from problems.generators import warehouse
>>> arena = warehouse(6, robot_radius=0.2)
>>> arena.name, arena.n_robots, arena.n_obstacles
('warehouse_swap6', 6, 12)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from shapely.geometry import box

from .arena import Arena
from .shortest_path import shortest_path
from .validation import check_choice, check_int, check_number

__all__ = ["warehouse", "ring_swap", "PATTERNS", "CROWDED_METADATA"]

#: Robot patterns of :func:`warehouse`.
PATTERNS = ("swap", "cross")
#: Metadata shared by every crowded arena: how it is meant to be solved.
CROWDED_METADATA = {"objectives": ["length", "makespan"], "timing": "waits"}
_DECIMALS = 9  # generated coordinates are rounded to this many decimals


def check_arena(arena: Arena) -> Arena:
    """Raise RuntimeError unless the free space is connected and every robot has a path.

    Parameters
    ----------
    arena : Arena

    Returns
    -------
    Arena
        ``arena`` itself.
    """
    free = box(*arena.bounds).difference(arena.blocked)
    if free.geom_type != "Polygon":
        raise RuntimeError(f"{arena.name}: free space is not connected")
    for i in range(arena.n_robots):
        shortest_path(arena, i)  # raises if robot i has no path
    return arena


def _derangement(rng: np.random.Generator, n: int) -> np.ndarray:
    """A random permutation of ``range(n)`` without fixed points (identity for ``n == 1``)."""
    if n < 2:
        return np.arange(n)
    while True:
        perm = rng.permutation(n)
        if np.all(perm != np.arange(n)):
            return perm


def _round(points: Any) -> list:
    return np.round(np.asarray(points, dtype=float), _DECIMALS).tolist()


def warehouse(
    n_robots: int,
    *,
    pattern: str = "swap",
    robot_radius: float = 0.1,
    n_shelf_columns: int = 3,
    shelf_length: float = 5.0,
    shelf_depth: float = 1.0,
    aisle: float = 1.5,
    cross_aisle: float = 2.0,
    seed: int = 0,
    name: str | None = None,
) -> Arena:
    """A warehouse of shelf rows with one aisle per robot pair.

    Layout (``g = max(1, 4 * robot_radius)``, ``ceil(n_aisles)`` aisles): the shelf block starts
    at ``x = 3 g``; it has ``n_aisles + 1`` rows of ``n_shelf_columns`` shelves
    (``shelf_length`` wide, ``shelf_depth`` high), rows separated by aisles ``aisle`` high and
    shelves in a row by cross-aisles ``cross_aisle`` wide. A dock ``3 g`` wide lies on either
    side and a margin ``aisle`` high above and below. Aisle ``k`` is centred at ``y_k``.
    Left dock points are at ``x = g`` (starts) and ``x = 2 g`` (targets), right dock points at
    ``W - g`` (starts) and ``W - 2 g`` (targets), so no two starts and no two targets are
    closer than ``g >= 2 min_separation``.

    Parameters
    ----------
    n_robots : int
        Number of robots, ``>= 1``.
    pattern : {"swap", "cross"}, default "swap"
        ``"swap"``: ``n_aisles = ceil(n_robots / 2)``; robot ``2k`` goes along aisle ``k`` from
        the left dock to the right one, robot ``2k + 1`` the other way (head-on); with an odd
        count the last robot has no partner. Every shortest path is a straight line along its
        aisle, and robots in different aisles never meet, so the work grows linearly.
        ``"cross"``: ``n_v = min(2 (n_shelf_columns - 1), n_robots // 5)`` robots move
        vertically through the cross-aisles (in cross-aisle ``c``: one bottom-to-top on its
        left half, one top-to-bottom on its right half); the ``n_h = n_robots - n_v`` others
        use ``ceil(n_h / 2)`` aisles: robot ``2k`` starts at the left dock in aisle ``k`` and
        goes to the right dock in aisle ``perm[k]``, robot ``2k + 1`` starts at the right dock
        in aisle ``k`` and goes to the left dock in aisle ``perm2[k]``, where ``perm`` and
        ``perm2`` are permutations without fixed points drawn from ``seed``. So the paths
        cross each other.
    robot_radius : float, default 0.1
        Robot radius, ``> 0``.
    n_shelf_columns : int, default 3
        Shelves per row, ``>= 1``.
    shelf_length, shelf_depth : float, default 5.0, 1.0
        Shelf width (along x) and height (along y), ``> 0``.
    aisle : float, default 1.5
        Height of the aisles between shelf rows, ``>= 4 * robot_radius`` (two robots can pass).
    cross_aisle : float, default 2.0
        Width of the cross-aisles between shelves, ``>= 4 * robot_radius``.
    seed : int, default 0
        Seed of :func:`numpy.random.default_rng` for the ``"cross"`` permutations (ignored by
        ``"swap"``, which is fully regular).
    name : str or None, default None
        Arena name; default ``f"warehouse_{pattern}{n_robots}"``.

    Returns
    -------
    Arena
        ``clearance = 0``; metadata ``source``, ``generator`` (every parameter above but
        ``name``), ``objectives = ["length", "makespan"]`` and ``timing = "waits"``.

    Raises
    ------
    ValueError
        For a bad parameter; the message names it.
    """
    params = _warehouse_params(
        n_robots, pattern, robot_radius, n_shelf_columns, shelf_length, shelf_depth, aisle,
        cross_aisle, seed,
    )
    _check_name(name)
    n, r, n_cols = params["n_robots"], params["robot_radius"], params["n_shelf_columns"]
    length, depth = params["shelf_length"], params["shelf_depth"]
    aisle, cross = params["aisle"], params["cross_aisle"]
    n_v = min(2 * (n_cols - 1), n // 5) if pattern == "cross" else 0
    n_aisles = max(1, math.ceil((n - n_v) / 2))
    g = max(1.0, 4 * r)
    x0 = 3 * g  # left edge of the shelf block
    width = 2 * x0 + (n_cols * length + (n_cols - 1) * cross)  # dock, shelf block, dock
    height = 2 * aisle + (n_aisles + 1) * depth + n_aisles * aisle
    shelves = [
        _round([(x, y), (x + length, y), (x + length, y + depth), (x, y + depth)])
        for y in aisle + np.arange(n_aisles + 1) * (depth + aisle)
        for x in x0 + np.arange(n_cols) * (length + cross)
    ]
    y_k = aisle + depth + np.arange(n_aisles) * (depth + aisle) + aisle / 2
    docks = (g, 2 * g, width - 2 * g, width - g)  # left start, left target, right target/start
    if pattern == "swap":
        robots = _swap_robots(n, y_k, docks)
    else:
        robots = _aisle_cross_robots(n - n_v, y_k, docks, np.random.default_rng(params["seed"]))
        lanes = x0 + (np.arange(n_v) // 2) * (length + cross) + length + cross / 2
        robots += _vertical_robots(lanes, cross, aisle / 2, height - aisle / 2)
    arena = Arena(
        bounds=_round([0.0, 0.0, width, height]),
        obstacles=shelves,
        robots=[_round(rb) for rb in robots],
        robot_radius=r,
        clearance=0.0,
        name=name if name is not None else f"warehouse_{pattern}{n}",
        metadata={
            "source": f"generated by problems.generators.warehouse ({pattern}, "
            f"{n} robots, {len(shelves)} shelves)",
            "generator": params,
            **CROWDED_METADATA,
        },
    )
    return check_arena(arena)


def _check_name(name: Any) -> None:
    """Raise unless ``name`` is a string or None."""
    if name is not None and not isinstance(name, str):
        raise ValueError(f"name must be a string or None, got {type(name).__name__}")


def _warehouse_params(
    n_robots: Any,
    pattern: Any,
    robot_radius: Any,
    n_shelf_columns: Any,
    shelf_length: Any,
    shelf_depth: Any,
    aisle: Any,
    cross_aisle: Any,
    seed: Any,
) -> dict[str, Any]:
    """The checked parameters of :func:`warehouse`, as recorded in ``metadata["generator"]``."""
    params = {
        "family": "warehouse",
        "n_robots": check_int("n_robots", n_robots, low=1),
        "pattern": check_choice("pattern", pattern, PATTERNS),
        "robot_radius": check_number("robot_radius", robot_radius, low=0, low_open=True),
        "n_shelf_columns": check_int("n_shelf_columns", n_shelf_columns, low=1),
        "shelf_length": check_number("shelf_length", shelf_length, low=0, low_open=True),
        "shelf_depth": check_number("shelf_depth", shelf_depth, low=0, low_open=True),
        "aisle": check_number("aisle", aisle, low=0, low_open=True),
        "cross_aisle": check_number("cross_aisle", cross_aisle, low=0, low_open=True),
        "seed": check_int("seed", seed, low=0),
    }
    r = params["robot_radius"]
    for what in ("aisle", "cross_aisle"):
        if params[what] < 4 * r:
            raise ValueError(
                f"{what} ({params[what]:g}) must be at least 4 * robot_radius ({4 * r:g}) so "
                "that two robots can pass each other"
            )
    return params


def _swap_robots(n: int, y_k: np.ndarray, docks: tuple[float, ...]) -> list:
    """Robot ``2k`` left to right along aisle ``k``, robot ``2k + 1`` right to left."""
    left_start, left_target, right_target, right_start = docks
    robots = []
    for i in range(n):
        y = y_k[i // 2]
        if i % 2 == 0:
            robots.append(((left_start, y), (right_target, y)))
        else:
            robots.append(((right_start, y), (left_target, y)))
    return robots


def _vertical_robots(xc: np.ndarray, cross: float, bottom: float, top: float) -> list:
    """Robot ``v`` up the left half (even ``v``) or down the right half of cross-aisle ``xc[v]``."""
    robots = []
    for v, x in enumerate(xc):
        if v % 2 == 0:
            robots.append(((x - cross / 4, bottom), (x - cross / 4, top)))
        else:
            robots.append(((x + cross / 4, top), (x + cross / 4, bottom)))
    return robots


def _aisle_cross_robots(
    n_h: int, y_k: np.ndarray, docks: tuple[float, ...], rng: np.random.Generator
) -> list:
    """Dock-to-dock robots that change aisle: into ``perm[k]`` (left start), ``perm2[k]``."""
    left_start, left_target, right_target, right_start = docks
    n_aisles = len(y_k)
    n_left, n_right = n_aisles, n_h - n_aisles  # robots starting left / right
    to_right = _derangement(rng, n_aisles)
    to_left = _derangement(rng, n_aisles)[:n_right]
    robots = []
    for k in range(n_left):
        robots.append(((left_start, y_k[k]), (right_target, y_k[to_right[k]])))
        if k < n_right:
            robots.append(((right_start, y_k[k]), (left_target, y_k[to_left[k]])))
    return robots


def ring_swap(
    n_robots: int,
    *,
    radius: float | None = None,
    robot_radius: float = 0.25,
    center_obstacle: float = 0.0,
    name: str | None = None,
) -> Arena:
    """Robots evenly spaced on a circle, each going to the antipodal point.

    All straight lines meet at the centre. Robot ``i`` starts at angle
    ``2 pi i / n + pi / (2 n)`` (the offset keeps robots off the axes) on a circle of
    ``radius`` around the centre ``(c, c)`` of a square map ``[0, 2 c]^2`` with
    ``c = radius + 1 + robot_radius``.

    Parameters
    ----------
    n_robots : int
        Number of robots, ``>= 1``.
    radius : float or None, default None
        Circle radius, ``> 0``; default ``max(4, 4 * robot_radius / sin(pi / n_robots))``
        (neighbours at least two separations apart). Must leave neighbouring starts at least
        ``2 * robot_radius`` apart.
    robot_radius : float, default 0.25
        Robot radius, ``> 0``.
    center_obstacle : float, default 0.0
        Circumradius of a regular octagon at the centre, ``>= 0`` (0: no obstacle). Must be
        smaller than ``radius - robot_radius``.
    name : str or None, default None
        Arena name; default ``f"ring_swap{n_robots}"``.

    Returns
    -------
    Arena
        ``clearance = 0``; metadata ``source``, ``generator``, ``objectives = ["length",
        "makespan"]`` and ``timing = "waits"``.

    Raises
    ------
    ValueError
        For a bad parameter; the message names it.
    """
    n = check_int("n_robots", n_robots, low=1)
    r = check_number("robot_radius", robot_radius, low=0, low_open=True)
    if radius is None:
        radius = max(4.0, 4 * r / math.sin(math.pi / n)) if n > 1 else 4.0
    radius = check_number("radius", radius, low=0, low_open=True)
    hole = check_number("center_obstacle", center_obstacle, low=0)
    if n > 1 and 2 * radius * math.sin(math.pi / n) < 2 * r:
        raise ValueError(
            f"radius ({radius:g}) is too small for {n} robots of radius {r:g}: neighbouring "
            "starts would overlap"
        )
    if hole >= radius - r:
        raise ValueError(
            f"center_obstacle ({hole:g}) must be smaller than radius - robot_radius "
            f"({radius - r:g})"
        )
    _check_name(name)
    c = radius + 1.0 + r
    ang = 2 * np.pi * np.arange(n) / n + np.pi / n / 2
    starts = np.column_stack([c + radius * np.cos(ang), c + radius * np.sin(ang)])
    targets = 2 * c - starts
    obstacles = []
    if hole > 0:
        k = np.arange(8)
        a = np.pi * (2 * k + 1) / 8
        obstacles.append(_round(np.column_stack([c + hole * np.cos(a), c + hole * np.sin(a)])))
    arena = Arena(
        bounds=_round([0.0, 0.0, 2 * c, 2 * c]),
        obstacles=obstacles,
        robots=[(s, t) for s, t in zip(_round(starts), _round(targets), strict=True)],
        robot_radius=r,
        clearance=0.0,
        name=name if name is not None else f"ring_swap{n}",
        metadata={
            "source": f"generated by problems.generators.ring_swap ({n} robots)",
            "generator": {
                "family": "ring_swap",
                "n_robots": n,
                "radius": radius,
                "robot_radius": r,
                "center_obstacle": hole,
            },
            **CROWDED_METADATA,
        },
    )
    return check_arena(arena)
