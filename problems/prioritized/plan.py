"""The result of prioritized planning, :class:`Plan`, and its exact check, :func:`check_plan`."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..arena import Arena
from ..geometry import close_pairs, interior_length
from ..trajectory import polyline_lengths, schedule

__all__ = ["Plan", "check_plan"]


@dataclass(frozen=True)
class Plan:
    """A prioritized plan: polylines and timing of every robot, and its exact check.

    Attributes
    ----------
    paths : ndarray, shape (R, n_waypoints + 2, 2)
        Start, interior waypoints, target of each robot.
    delays : ndarray, shape (R,)
        Departure delays (0 with ``timing="none"``).
    waits : ndarray, shape (R, n_waypoints)
        Waits at the waypoints (0 unless ``timing="waits"``).
    order : ndarray, shape (R,)
        The priority order finally used (first planned first).
    feasible : bool
        True when no pair is closer than ``min_separation`` and no path enters an obstacle.
    conflicts : ndarray, shape (n, 2)
        Robot pairs ``a < b`` closer than ``min_separation`` (exact).
    in_obstacles : ndarray
        Robots whose polyline has length inside the inflated obstacles.
    over_corners : tuple of int
        Robots whose chosen detour needed more corners than ``n_waypoints``.
    restarts : int
        How often the order was changed.
    lanes : int
        How often a planned robot was moved to a lane (see
        :func:`~problems.prioritized.prioritized_plan`).
    alternatives : tuple
        ``(robot, path, delay, waits)``: for robots that waited, their best clear detour;
        for robots that detoured, their best clear wait on the shortest path (each clear of
        the robots planned before it). Used for the variants of
        :class:`~problems.prioritized.PrioritizedSampling`.
    """

    paths: np.ndarray
    delays: np.ndarray
    waits: np.ndarray
    order: np.ndarray
    feasible: bool
    conflicts: np.ndarray
    in_obstacles: np.ndarray
    over_corners: tuple[int, ...] = ()
    restarts: int = 0
    alternatives: tuple = field(default=(), repr=False)
    lanes: int = 0

    @property
    def length(self) -> float:
        """Total length of all polylines."""
        return float(polyline_lengths(self.paths).sum())

    @property
    def arrivals(self) -> np.ndarray:
        """Arrival time of each robot (length plus delay and waits)."""
        return polyline_lengths(self.paths) + self.delays + self.waits.sum(axis=1)

    @property
    def makespan(self) -> float:
        """Latest arrival."""
        return float(self.arrivals.max())


def check_plan(
    arena: Arena, paths: np.ndarray, delays: np.ndarray, waits: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Exact check of one plan: conflicting robot pairs and robots inside obstacles.

    Independent of the search: every pair goes through
    :func:`problems.geometry.close_pairs` on the timed trajectories, every path through
    :func:`problems.geometry.interior_length`.

    Parameters
    ----------
    arena : Arena
    paths : ndarray, shape (R, K, 2)
    delays : ndarray, shape (R,)
    waits : ndarray, shape (R, K - 2)

    Returns
    -------
    conflicts : ndarray, shape (n, 2)
        Pairs ``a < b`` whose exact closest approach is below ``arena.min_separation``.
    in_obstacles : ndarray
        Robots with a positive length inside ``arena.blocked``.

    Examples
    --------
    Two robots crossing an empty square at the same time, then one of them a little later:

    >>> arena = Arena(bounds=(0, 0, 4, 4), obstacles=[], robot_radius=0.3,
    ...               robots=[((0, 2), (4, 2)), ((2, 0), (2, 4))])
    >>> paths = np.array([[[0, 2], [2, 2], [4, 2]], [[2, 0], [2, 2], [2, 4]]], dtype=float)
    >>> conflicts, inside = check_plan(arena, paths, np.zeros(2), np.zeros((2, 1)))
    >>> conflicts.tolist(), inside.tolist()
    ([[0, 1]], [])
    >>> check_plan(arena, paths, np.array([0.0, 1.0]), np.zeros((2, 1)))[0].shape
    (0, 2)
    """
    paths = np.asarray(paths, dtype=float)
    times, points = schedule(paths, delays, waits)
    pairs = close_pairs(points[None], arena.min_separation, times[None])
    conflicts = np.column_stack([pairs.a, pairs.b]).astype(int)
    inside = interior_length(paths[:, :-1].reshape(-1, 2), paths[:, 1:].reshape(-1, 2), arena.edges)
    inside = inside.reshape(len(paths), -1).sum(axis=1)
    return conflicts, np.flatnonzero(inside > 0)
