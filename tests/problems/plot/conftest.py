"""Fixtures of the tests of problems/plot/ (Agg backend, every figure closed after each test)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from problems.arena import Arena  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture
def arena() -> Arena:
    """Three robots, two obstacles, robot radius 0.25 and clearance 0.05."""
    return Arena(
        bounds=(0, 0, 10, 8),
        obstacles=[[(4, 3), (6, 3), (6, 5), (4, 5)], [(1, 5), (3, 5), (2, 7)]],
        robots=[((1, 1), (9, 7)), ((1, 7), (9, 1)), ((5, 0.5), (5, 7.5))],
        robot_radius=0.25,
        clearance=0.05,
        name="demo",
    )


@pytest.fixture
def bare_arena() -> Arena:
    """Radius 0 and clearance 0: nothing inflated."""
    return Arena(
        bounds=(0, 0, 4, 4),
        obstacles=[[(1, 1), (2, 1), (2, 2), (1, 2)]],
        robots=[((0, 0), (4, 4)), ((0, 4), (4, 0))],
    )


@pytest.fixture
def straight():
    """``straight(arena, k)``: straight-line paths with k points per robot, shape (R, k, 2)."""

    def paths(arena: Arena, k: int = 4) -> np.ndarray:
        s = np.linspace(0.0, 1.0, k)[None, :, None]
        return arena.starts[:, None, :] * (1 - s) + arena.targets[:, None, :] * s

    return paths
