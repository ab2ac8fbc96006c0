"""The state of one planning run: the robots' references, what is planned, checks against it.

:class:`PlanState` holds, for one arena and one set of options, every robot's exact shortest
path (as ``n_waypoints`` waypoints, like :class:`problems.sampling.ReferencePathSampling`) and the
timed trajectories of the robots planned so far. The stages (:mod:`.timing`, :mod:`.detours`,
:mod:`.lanes`) propose :class:`Choice` objects and measure them with :meth:`PlanState.check`;
:meth:`PlanState.finish` stores a robot's choice.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from ..arena import Arena
from ..geometry import prepare_edges
from ..sampling import merge_corners, reference_waypoints
from ..shortest_path import shortest_path
from ..trajectory import polyline_lengths, schedule
from .distances import closest_approaches, compress, pad

__all__ = ["MARGIN", "Choice", "PlanState"]

#: Relative safety margin on ``min_separation`` used while planning.
MARGIN = 1e-6


@dataclass
class Choice:
    """One robot's candidate: polyline (any number of points) and dwell per point.

    Attributes
    ----------
    path : ndarray, shape (K, 2)
    dwell : ndarray, shape (K,)
        Departure delay, then the wait at each point (the last is unused).
    clear : bool
        Whether it keeps clear of the robots planned before it.
    detour : bool
        Whether it leaves the shortest path.
    over : bool
        Whether it needs more corners than ``n_waypoints``.
    blocker : int
        When not clear: the planned robot that blocks it most (-1: none).
    """

    path: np.ndarray
    dwell: np.ndarray
    clear: bool
    detour: bool
    over: bool = False
    blocker: int = -1

    @property
    def arrival(self) -> float:
        """Arrival time: length plus dwell."""
        return float(polyline_lengths(self.path) + self.dwell.sum())


class PlanState:
    """One planning run: the arena, the robots' references, the planned trajectories.

    Parameters
    ----------
    arena : Arena
    n_waypoints : int
        Interior waypoints per robot.
    timing : {"none", "departure", "waits"}
    max_wait : float
        Largest delay or wait.
    detour_cost : float
        Weight of extra length against waiting (:meth:`cost`).
    lanes : bool, default True
        Whether lanes are used (:attr:`lane_offset` is 0 otherwise).
    """

    def __init__(
        self,
        arena: Arena,
        n_waypoints: int,
        timing: str,
        max_wait: float,
        detour_cost: float,
        lanes: bool = True,
    ) -> None:
        self.arena = arena
        # two robots on opposite lanes are just over min_separation apart
        self.lane_offset = 0.5 * arena.min_separation * (1.0 + 10 * MARGIN) if lanes else 0.0
        #: obstacle-free lanes of each robot, made on first use (:func:`.lanes.robot_lanes`)
        self.lane_cache: dict[int, list[np.ndarray]] = {}
        self.chosen: dict[int, Choice] = {}
        #: planned trajectories with fewer breakpoints (:func:`.distances.compress`), ``(1, M_i)``
        self.packed: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.detour_cost = detour_cost
        xmin, ymin, xmax, ymax = arena.bounds
        self.size = max(xmax - xmin, ymax - ymin)
        self.n_wp = n_waypoints
        self.timing = timing
        self.max_wait = max_wait
        self.sep = arena.min_separation
        self.need = self.sep * (1.0 + MARGIN)
        self.edges = prepare_edges(arena.edges)
        n = arena.n_robots
        self.base: list[np.ndarray] = []
        self.ref = np.empty((n, n_waypoints + 2, 2))
        for i in range(n):
            _, path = shortest_path(arena, i)
            if len(path) - 2 > n_waypoints:
                path = merge_corners(arena, path, n_waypoints)
            self.base.append(path)
            self.ref[i, 0], self.ref[i, -1] = arena.starts[i], arena.targets[i]
            self.ref[i, 1:-1] = reference_waypoints(path, n_waypoints)
        self.ref_len = polyline_lengths(self.ref)
        m = 2 * (n_waypoints + 2)
        self.times = np.zeros((n, m))
        self.points = np.zeros((n, m, 2))
        self.lines = np.empty(n, dtype=object)

    def near(self, planned: Sequence[int], path: np.ndarray, reach: float) -> np.ndarray:
        """Planned robots whose polyline comes within ``reach`` of ``path``."""
        if not len(planned):
            return np.zeros(0, dtype=int)
        idx = np.asarray(planned, dtype=int)
        hit = shapely.dwithin(self.lines[idx], shapely.linestrings(path), reach)
        return idx[hit]

    def check(
        self, paths: np.ndarray, dwell: np.ndarray, near: np.ndarray, with_times: bool = False
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Distances ``(C, P)`` of candidates (polylines ``(C, K, 2)``, dwell ``(C, K)``).

        ``inf`` for a pair that cannot come within ``min_separation``; with ``with_times`` also
        the time of each closest approach.
        """
        t, p = schedule(paths, dwell[:, 0], dwell[:, 1:-1])
        rows = [self.packed[int(j)] for j in near]
        m = max((r[0].shape[1] for r in rows), default=2)
        padded = [pad(*r, m) for r in rows]
        near_t = np.concatenate([r[0] for r in padded]) if rows else np.zeros((0, m))
        near_p = np.concatenate([r[1] for r in padded]) if rows else np.zeros((0, m, 2))
        d, when = closest_approaches(t, p, near_t, near_p, self.need)
        return (d, when) if with_times else d

    def cost(self, i: int, length: np.ndarray, waited: np.ndarray) -> np.ndarray:
        """Cost of candidates of robot ``i``: waits plus ``detour_cost`` times the extra length."""
        return waited + self.detour_cost * np.maximum(length - self.ref_len[i], 0.0)

    def waypoints(self, choice: Choice) -> tuple[np.ndarray, float, np.ndarray, bool]:
        """A choice as ``n_waypoints`` waypoints: path, delay, waits, whether over budget.

        Repeated points are merged (their dwell goes to the point they repeat); a path with
        more corners than ``n_waypoints`` is simplified by :func:`problems.sampling.merge_corners`
        (the dwell of a removed corner is lost). Each corner's wait goes to the waypoint placed
        on it.
        """
        path, dwell = choice.path, choice.dwell
        keep = np.ones(len(path), dtype=bool)
        keep[1:] = np.any(path[1:] != path[:-1], axis=1)
        owner = np.maximum.accumulate(np.where(keep, np.arange(len(path)), 0))
        dw = np.zeros(len(path))
        np.add.at(dw, owner, dwell)
        path, dw = path[keep], dw[keep]
        over = len(path) - 2 > self.n_wp
        if over:
            merged = merge_corners(self.arena, path, self.n_wp)
            same = np.all(merged[:, None] == path[None], axis=2)  # (k', k): surviving points
            dw = np.where(same.any(axis=1), dw[np.argmax(same, axis=1)], 0.0)
            path = merged
        full = np.empty((self.n_wp + 2, 2))
        full[0], full[-1] = path[0], path[-1]
        full[1:-1] = reference_waypoints(path, self.n_wp)
        waits = np.zeros(self.n_wp)
        pos = 1
        for j in range(1, len(path) - 1):  # corners of one robot: at most n_waypoints
            hits = np.flatnonzero(np.all(full[pos:-1] == path[j], axis=1))
            if len(hits):
                pos += int(hits[0])
                waits[pos - 1] += dw[j]
                pos += 1
        return full, float(dw[0]), waits, over or choice.over

    def finish(self, i: int, choice: Choice) -> tuple[np.ndarray, float, np.ndarray, bool]:
        """Store robot ``i``'s choice as planned; return :meth:`waypoints` of it."""
        self.chosen[i] = choice
        full, delay, waits, over = self.waypoints(choice)
        t, p = schedule(full, delay, waits)
        self.times[i], self.points[i] = t, p
        self.packed[i] = compress(t[None], p[None])
        self.lines[i] = shapely.linestrings(full)
        return full, delay, waits, over

    def snapshot(self, i: int) -> tuple:
        """What :meth:`finish` changes for robot ``i``, for :meth:`restore`."""
        return self.times[i].copy(), self.points[i].copy(), self.lines[i], self.chosen[i]

    def restore(self, i: int, saved: tuple) -> None:
        """Undo :meth:`finish` of robot ``i`` back to a :meth:`snapshot`."""
        times, points, self.lines[i], self.chosen[i] = saved
        self.times[i], self.points[i] = times, points
        self.packed[i] = compress(times[None], points[None])
