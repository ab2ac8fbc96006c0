"""`MultiRobotPathProblem`: multi-robot path planning as a vectorised pymoo Problem.

Decision vector: for each robot, ``n_waypoints`` interior waypoints ``(x, y)`` between its
fixed start and target, i.e. ``X.reshape(N, n_robots, n_waypoints, 2)``; ``xl``/``xu`` come from
the arena's bounds.  Objectives (all minimised) are chosen by name from
:data:`problems.objectives.OBJECTIVES`.  Constraints (``G <= 0`` feasible), in order:

* one column per robot: the length of its polyline inside the open interior of
  ``arena.blocked`` (touching, running along an edge, passing a vertex is 0);
* one column ``max(0, arena.min_separation - d_min)`` with ``d_min`` the exact minimum centre
  distance of any two robots moving synchronously at unit speed, each waiting at its target
  (:func:`problems.geometry.min_sync_distance`).

The whole population is evaluated with numpy, no Python loop over individuals.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from .arena import Arena
from .geometry import interior_length, min_sync_distance, prepare_edges
from .objectives import OBJECTIVES
from .objectives import evaluate as _objectives

__all__ = ["MultiRobotPathProblem"]


class MultiRobotPathProblem(Problem):
    """Collision-free paths for several robots among polygon obstacles.

    Parameters
    ----------
    arena : Arena
        Bounds, obstacles, robots, robot radius and clearance.
    n_waypoints : int, default 6
        Interior waypoints per robot (``>= 1``).
    objectives : sequence of str, default ("length", "smoothness")
        Names from :data:`problems.objectives.OBJECTIVES`: ``"length"``, ``"smoothness"``,
        ``"separation"``, ``"makespan"``.

    Attributes
    ----------
    arena : Arena
    n_waypoints : int
    objectives : tuple of str

    Raises
    ------
    ValueError
        If ``arena`` is not an Arena, ``n_waypoints < 1``, ``objectives`` is empty, repeats a
        name or names an unknown objective.

    Examples
    --------
    >>> from problems import load_arena, MultiRobotPathProblem
    >>> problem = MultiRobotPathProblem(load_arena("case1"), n_waypoints=4,
    ...                                 objectives=("length", "separation"))
    >>> problem.n_var, problem.n_obj, problem.n_ieq_constr
    (16, 2, 3)
    """

    def __init__(
        self,
        arena: Arena,
        n_waypoints: int = 6,
        objectives: Sequence[str] = ("length", "smoothness"),
    ) -> None:
        if not isinstance(arena, Arena):
            raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
        if isinstance(n_waypoints, bool) or not isinstance(n_waypoints, (int, np.integer)):
            raise ValueError(f"n_waypoints must be an integer >= 1, got {n_waypoints!r}")
        if n_waypoints < 1:
            raise ValueError(f"n_waypoints must be >= 1, got {n_waypoints}")
        names = (objectives,) if isinstance(objectives, str) else tuple(objectives)
        if not names:
            raise ValueError("objectives must name at least one objective")
        unknown = [o for o in names if o not in OBJECTIVES]
        if unknown:
            raise ValueError(f"unknown objective(s) {unknown}; choose from {sorted(OBJECTIVES)}")
        if len(set(names)) != len(names):
            raise ValueError(f"objectives repeat a name: {list(names)}")
        self.arena = arena
        self.n_waypoints = int(n_waypoints)
        self.objectives = names
        self._edges = prepare_edges(arena.edges)
        self._reference: np.ndarray | None = None
        n_rob = arena.n_robots
        xmin, ymin, xmax, ymax = arena.bounds
        xl = np.tile([xmin, ymin], n_rob * self.n_waypoints)
        xu = np.tile([xmax, ymax], n_rob * self.n_waypoints)
        super().__init__(
            n_var=n_rob * self.n_waypoints * 2,
            n_obj=len(names),
            n_ieq_constr=n_rob + 1,
            xl=xl,
            xu=xu,
            vtype=float,
        )

    # --- decision vector <-> polylines ------------------------------------------------------
    def decode(self, X: np.ndarray) -> np.ndarray:
        """Full polylines (start, waypoints, target) of each individual.

        Parameters
        ----------
        X : array_like, shape (N, n_var) or (n_var,)

        Returns
        -------
        ndarray, shape (N, n_robots, n_waypoints + 2, 2)
            Always 4-D (a single ``x`` gives ``N = 1``).

        Raises
        ------
        ValueError
            If the last axis is not ``n_var`` long.
        """
        x = np.asarray(X, dtype=float)
        if x.ndim == 1:
            x = x[None]
        if x.ndim != 2 or x.shape[1] != self.n_var:
            raise ValueError(
                f"X must have shape (N, {self.n_var}) or ({self.n_var},), got {x.shape}"
            )
        n, n_rob, n_wp = len(x), self.arena.n_robots, self.n_waypoints
        out = np.empty((n, n_rob, n_wp + 2, 2))
        out[:, :, 0] = self.arena.starts
        out[:, :, -1] = self.arena.targets
        out[:, :, 1:-1] = x.reshape(n, n_rob, n_wp, 2)
        return out

    def encode(self, paths: np.ndarray) -> np.ndarray:
        """Decision vectors of full polylines (the inverse of :meth:`decode`).

        Parameters
        ----------
        paths : array_like, shape (N, n_robots, n_waypoints + 2, 2)
            A single individual of shape ``(n_robots, n_waypoints + 2, 2)`` is accepted too.
            Each robot's polyline must begin at its start and end at its target.

        Returns
        -------
        ndarray, shape (N, n_var)

        Raises
        ------
        ValueError
            On a wrong shape, or naming the robot whose polyline does not begin at its start or
            end at its target.
        """
        p = np.asarray(paths, dtype=float)
        shape = (self.arena.n_robots, self.n_waypoints + 2, 2)
        if p.ndim == 3:
            p = p[None]
        if p.ndim != 4 or p.shape[1:] != shape:
            raise ValueError(f"paths must have shape (N, {shape[0]}, {shape[1]}, 2), got {p.shape}")
        ends = (
            (0, "begin at its start", self.arena.starts),
            (-1, "end at its target", self.arena.targets),
        )
        for end, what, ref in ends:
            bad = ~np.all(np.isclose(p[:, :, end], ref[None], rtol=0, atol=1e-9), axis=(0, 2))
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                raise ValueError(f"robot {i}: polyline does not {what} {tuple(ref[i].tolist())}")
        return p[:, :, 1:-1].reshape(len(p), self.n_var).copy()

    # --- evaluation -------------------------------------------------------------------------
    def constraints(self, paths: np.ndarray) -> np.ndarray:
        """Constraint columns ``G`` of decoded polylines (see the module docstring).

        Parameters
        ----------
        paths : ndarray, shape (N, n_robots, K, 2)

        Returns
        -------
        ndarray, shape (N, n_robots + 1)
        """
        n, n_rob, k = paths.shape[:3]
        p = paths[:, :, :-1].reshape(-1, 2)
        q = paths[:, :, 1:].reshape(-1, 2)
        inside = interior_length(p, q, self._edges).reshape(n, n_rob, k - 1).sum(axis=2)
        sep = self.arena.min_separation
        if n_rob > 1 and sep > 0:
            gap = np.maximum(0.0, sep - min_sync_distance(paths))
        else:
            gap = np.zeros(n)
        return np.column_stack([inside, gap])

    def _evaluate(self, x: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        paths = self.decode(x)
        out["F"] = _objectives(paths, self.objectives)
        out["G"] = self.constraints(paths)

    # --- reference ----------------------------------------------------------------------------
    def reference_lengths(self) -> np.ndarray:
        """Exact shortest collision-free length of each robot alone (cached).

        Returns
        -------
        ndarray, shape (n_robots,)

        Raises
        ------
        ValueError
            Naming the robot that has no collision-free path at the arena's inflation.
        """
        if self._reference is None:
            from .shortest_path import shortest_path

            self._reference = np.array(
                [shortest_path(self.arena, i)[0] for i in range(self.arena.n_robots)]
            )
        out = self._reference.copy()
        return out
