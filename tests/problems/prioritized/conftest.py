"""Shared arenas and an independent dense check for the tests of problems/prioritized/."""

import numpy as np
import pytest

from problems import Arena, load_arena
from problems.generators import ring_swap


@pytest.fixture(scope="session")
def aisle_swap():
    """Two robots swap through one aisle: they pass only if neither keeps to the centre line."""
    walls = [[(2, 0), (10, 0), (10, 1), (2, 1)], [(2, 2), (10, 2), (10, 3), (2, 3)]]
    return Arena(
        bounds=(0, 0, 12, 3),
        obstacles=walls,
        robots=[((0.5, 1.5), (11, 1.5)), ((11.5, 1.5), (1, 1.5))],
        robot_radius=0.2,
    )


@pytest.fixture(scope="session")
def crossing():
    """Four robots crossing the centre of an empty square."""
    return Arena(
        bounds=(0, 0, 10, 10),
        obstacles=[],
        robots=[
            ((1, 5), (9, 5)),
            ((5, 1), (5, 9)),
            ((8.5, 8.5), (1.5, 1.5)),
            ((1.5, 8.5), (8.5, 1.5)),
        ],
        robot_radius=0.3,
    )


@pytest.fixture(scope="session")
def rooms():
    """Two rooms joined by one door; robots cross in both directions."""
    wall = [
        [(4.8, 0), (5.2, 0), (5.2, 2.5), (4.8, 2.5)],
        [(4.8, 3.5), (5.2, 3.5), (5.2, 6), (4.8, 6)],
    ]
    return Arena(
        bounds=(0, 0, 10, 6),
        obstacles=wall,
        robots=[((1, 1), (9, 5)), ((1, 5), (9, 1)), ((9, 3), (1, 3)), ((8.5, 5.2), (1.5, 0.8))],
        robot_radius=0.2,
    )


@pytest.fixture(scope="session")
def trap():
    """Robot 1 starts in a side opening right next to robot 0's corridor: it must go first."""
    obstacles = [
        [(-1, -1), (12, -1), (12, -0.6), (-1, -0.6)],
        [(-1, 0.6), (0.2, 0.6), (0.2, 4), (-1, 4)],
        [(1.0, 0.6), (12, 0.6), (12, 4), (1.0, 4)],
    ]
    return Arena(
        bounds=(-1, -1, 12, 4),
        obstacles=obstacles,
        robots=[((0, 0), (10, 0)), ((0.6, 0), (0.6, 3))],
        robot_radius=0.25,
    )


@pytest.fixture(scope="session")
def narrow_aisle():
    """Two robots swap head-on through one 10-long aisle just over two separations wide."""
    r, length = 0.25, 10.0
    width = 4 * r * 1.01  # two separations and 1 %
    y0, y1 = 1.5 - width / 2, 1.5 + width / 2
    walls = [[(2, 0), (2 + length, 0), (2 + length, y0), (2, y0)]]
    walls.append([(2, y1), (2 + length, y1), (2 + length, 3), (2, 3)])
    return Arena(
        bounds=(0, 0, 4 + length, 3),
        obstacles=walls,
        robots=[((0.5, 1.5), (3.5 + length, 1.5)), ((3.5 + length, 1.5), (0.5, 1.5))],
        robot_radius=r,
    )


@pytest.fixture(scope="session")
def ring6():
    return ring_swap(6)


@pytest.fixture(scope="session")
def crossing10():
    return load_arena("crossing10")


def _dense_min_distance(plan, dt=0.002):
    """Independent check: positions from np.interp on hand-made timelines, all pairs."""
    n = len(plan.paths)
    ts, xs, ys = [], [], []
    for r in range(n):
        p = plan.paths[r]
        seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
        dwell = np.concatenate([[plan.delays[r]], plan.waits[r], [0.0]])
        t, now = [], 0.0
        for j in range(len(p)):
            t += [now, now + dwell[j]]
            now += dwell[j] + (seg[j] if j < len(seg) else 0.0)
        ts.append(np.array(t))
        xs.append(np.repeat(p[:, 0], 2))
        ys.append(np.repeat(p[:, 1], 2))
    grid = np.arange(0.0, max(t[-1] for t in ts) + dt, dt)
    pos = np.stack(
        [
            np.column_stack([np.interp(grid, ts[r], xs[r]), np.interp(grid, ts[r], ys[r])])
            for r in range(n)
        ]
    )
    best = np.inf
    for a in range(n):  # robots, not individuals
        d = np.linalg.norm(pos[a + 1 :] - pos[a], axis=2)
        if d.size:
            best = min(best, float(d.min()))
    return best


@pytest.fixture(scope="session")
def dense_min_distance():
    """``f(plan, dt=0.002)``: smallest distance of any two robots, sampled every ``dt``."""
    return _dense_min_distance
