"""`MultiRobotPathProblem`: multi-robot path planning as a vectorised pymoo Problem.

Decision vector, in order:

* for each robot, ``n_waypoints`` interior waypoints ``(x, y)`` between its fixed start and
  target (``R * n_waypoints * 2`` values, bounds from the arena);
* with ``timing="departure"`` or ``"waits"``: a departure delay per robot (``R`` values in
  ``[0, max_wait]``);
* with ``timing="waits"``: a wait at each interior waypoint (``R * n_waypoints`` values in
  ``[0, max_wait]``).

Robots move at unit speed. Without timing (the paper's model) they all leave at ``t = 0`` and
never stop before their target; with it, robot ``r`` leaves after its delay and stays at each
waypoint for its wait (:func:`problems.trajectory.schedule`), so it can *yield* to another
robot instead of detouring. Objectives (all minimised) are chosen by name from
:data:`problems.objectives.OBJECTIVES`; ``makespan`` (latest arrival) and ``flowtime`` (sum of
arrivals) count the waits. Constraints (``G <= 0`` feasible), in order:

* one column per robot: the length of its polyline inside the open interior of
  ``arena.blocked`` (touching, running along an edge, passing a vertex is 0);
* with ``conflicts="per_robot"`` (default), one column per robot: the summed shortfall
  ``sum_j max(0, min_separation - d(r, j))`` of its exact closest approach ``d`` to every other
  robot along the timed trajectories (:func:`problems.geometry.separation_shortfall`), so the
  violation falls with every conflict resolved; with ``conflicts="worst"``, one column
  ``max(0, min_separation - d_min)`` of the closest pair only.

The whole population is evaluated with numpy, no Python loop over individuals.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from ._interior import interior_of
from .arena import Arena
from .geometry import _close_flat, _shortfall, interior_length, prepare_edges, separation_shortfall
from .objectives import OBJECTIVES
from .objectives import _evaluate as _objective_values
from .objectives import _Segments as _ObjectiveSegments
from .trajectory import _lengths, _schedule, arrival_times, schedule
from .validation import check_choice, check_int, check_number

__all__ = ["MultiRobotPathProblem", "TIMINGS", "CONFLICTS", "resolve_max_wait"]

#: Timing models: the paper's (``"none"``), a departure delay per robot, delays and waits.
TIMINGS = ("none", "departure", "waits")
#: Separation constraint forms.
CONFLICTS = ("per_robot", "worst")


def resolve_max_wait(arena: Arena, max_wait: float | None) -> float:
    """The bound of every delay and wait: ``max_wait``, checked, or the time to cross the map.

    Raises
    ------
    ValueError
        If ``max_wait`` is not a finite number > 0.
    """
    if max_wait is None:
        xmin, ymin, xmax, ymax = arena.bounds
        return float(max(xmax - xmin, ymax - ymin))
    return check_number("max_wait", max_wait, low=0, low_open=True)


def _objective_names(objectives: str | Sequence[str]) -> tuple[str, ...]:
    """The objective names as a tuple: at least one, all known, none repeated."""
    names = (objectives,) if isinstance(objectives, str) else tuple(objectives)
    if not names:
        raise ValueError("objectives must name at least one objective")
    unknown = [o for o in names if o not in OBJECTIVES]
    if unknown:
        raise ValueError(f"unknown objective(s) {unknown}; choose from {sorted(OBJECTIVES)}")
    if len(set(names)) != len(names):
        raise ValueError(f"objectives repeat a name: {list(names)}")
    return names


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
        ``"separation"``, ``"makespan"``, ``"flowtime"``.
    timing : {"none", "departure", "waits"}, default "none"
        Timing variables (see the module docstring); ``"none"`` is the paper's model.
    max_wait : float, optional
        Upper bound of every delay and wait; default the time to cross the map,
        ``max(xmax - xmin, ymax - ymin)``.
    conflicts : {"per_robot", "worst"}, default "per_robot"
        Form of the separation constraint (see the module docstring); the per-robot form falls
        with every conflict resolved (measured in the docs, "How the defaults were chosen").

    Attributes
    ----------
    arena : Arena
    n_waypoints : int
    objectives : tuple of str
    timing : str
    max_wait : float
    conflicts : str

    Raises
    ------
    ValueError
        If ``arena`` is not an Arena, ``n_waypoints < 1``, ``objectives`` is empty, repeats a
        name or names an unknown objective, or ``timing``, ``max_wait`` or ``conflicts`` is
        not one of the allowed values.

    Examples
    --------
    >>> from problems import load_arena, MultiRobotPathProblem
    >>> problem = MultiRobotPathProblem(load_arena("case1"), n_waypoints=4,
    ...                                 objectives=("length", "separation"))
    >>> problem.n_var, problem.n_obj, problem.n_ieq_constr
    (16, 2, 4)
    >>> timed = MultiRobotPathProblem(load_arena("case1"), n_waypoints=4,
    ...                               objectives=("length", "makespan"), timing="waits")
    >>> timed.n_var  # 16 waypoint coordinates, 2 delays, 8 waits
    26
    """

    def __init__(
        self,
        arena: Arena,
        n_waypoints: int = 6,
        objectives: Sequence[str] = ("length", "smoothness"),
        *,
        timing: str = "none",
        max_wait: float | None = None,
        conflicts: str = "per_robot",
    ) -> None:
        if not isinstance(arena, Arena):
            raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
        self.arena = arena
        self.n_waypoints = check_int("n_waypoints", n_waypoints, low=1)
        self.objectives = _objective_names(objectives)
        self.timing = check_choice("timing", timing, TIMINGS)
        self.conflicts = check_choice("conflicts", conflicts, CONFLICTS)
        self.max_wait = resolve_max_wait(arena, max_wait)
        self._edges = prepare_edges(arena.edges)
        # the rounding scale of the geometry, fixed per problem (the bounds' largest coordinate)
        # so that a solution's F and G never depend on the other solutions of its batch
        self._scale = float(np.abs(np.asarray(arena.bounds, dtype=float)).max())
        self._reference: np.ndarray | None = None
        n_rob = arena.n_robots
        self.n_path_var = n_rob * self.n_waypoints * 2
        n_time = {"none": 0, "departure": n_rob, "waits": n_rob * (1 + self.n_waypoints)}[timing]
        xmin, ymin, xmax, ymax = arena.bounds
        xl = np.concatenate([np.tile([xmin, ymin], n_rob * self.n_waypoints), np.zeros(n_time)])
        xu = np.concatenate(
            [np.tile([xmax, ymax], n_rob * self.n_waypoints), np.full(n_time, self.max_wait)]
        )
        n_sep = n_rob if self.conflicts == "per_robot" else 1
        super().__init__(
            n_var=self.n_path_var + n_time,
            n_obj=len(self.objectives),
            n_ieq_constr=n_rob + (n_sep if n_rob > 1 else 0),
            xl=xl,
            xu=xu,
            vtype=float,
        )

    # --- decision vector <-> polylines and timing -----------------------------------------------
    def _rows(self, X: np.ndarray) -> np.ndarray:
        x = np.asarray(X, dtype=float)
        if x.ndim == 1:
            x = x[None]
        if x.ndim != 2 or x.shape[1] != self.n_var:
            raise ValueError(
                f"X must have shape (N, {self.n_var}) or ({self.n_var},), got {x.shape}"
            )
        return x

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
        x = self._rows(X)
        n, n_rob, n_wp = len(x), self.arena.n_robots, self.n_waypoints
        out = np.empty((n, n_rob, n_wp + 2, 2))
        out[:, :, 0] = self.arena.starts
        out[:, :, -1] = self.arena.targets
        out[:, :, 1:-1] = x[:, : self.n_path_var].reshape(n, n_rob, n_wp, 2)
        return out

    def decode_timing(self, X: np.ndarray) -> tuple[np.ndarray | None, np.ndarray | None]:
        """Departure delays ``(N, n_robots)`` and waypoint waits ``(N, n_robots, n_waypoints)``.

        Each is None when the timing model has no such variables. Values are clipped at 0 (a
        negative wait is no wait).
        """
        x = self._rows(X)
        n, n_rob = len(x), self.arena.n_robots
        if self.timing == "none":
            return None, None
        p = self.n_path_var
        delays = np.maximum(x[:, p : p + n_rob], 0.0)
        if self.timing == "departure":
            return delays, None
        return delays, np.maximum(x[:, p + n_rob :].reshape(n, n_rob, self.n_waypoints), 0.0)

    def trajectories(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Timed trajectories ``(times, points)`` of each individual's robots.

        See :func:`problems.trajectory.schedule`: ``times`` ``(N, R, M)``, ``points``
        ``(N, R, M, 2)``, with ``M = n_waypoints + 2`` without timing and twice that with it.
        """
        return schedule(self.decode(X), *self.decode_timing(X))

    def encode(
        self,
        paths: np.ndarray,
        delays: np.ndarray | None = None,
        waits: np.ndarray | None = None,
    ) -> np.ndarray:
        """Decision vectors of full polylines and timing (the inverse of :meth:`decode`).

        Parameters
        ----------
        paths : array_like, shape (N, n_robots, n_waypoints + 2, 2)
            A single individual of shape ``(n_robots, n_waypoints + 2, 2)`` is accepted too.
            Each robot's polyline must begin at its start and end at its target.
        delays : array_like, shape (N, n_robots), optional
            Departure delays (timing ``"departure"`` or ``"waits"``; default 0).
        waits : array_like, shape (N, n_robots, n_waypoints), optional
            Waits at the waypoints (timing ``"waits"``; default 0).

        Returns
        -------
        ndarray, shape (N, n_var)

        Raises
        ------
        ValueError
            On a wrong shape, timing values the model has no variables for, or naming the
            robot whose polyline does not begin at its start or end at its target.
        """
        p = np.asarray(paths, dtype=float)
        n_rob = self.arena.n_robots
        shape = (n_rob, self.n_waypoints + 2, 2)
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
        n = len(p)
        parts = [p[:, :, 1:-1].reshape(n, self.n_path_var)]
        if delays is not None and self.timing == "none":
            raise ValueError("delays given, but the problem has timing='none'")
        if waits is not None and self.timing != "waits":
            raise ValueError(f"waits given, but the problem has timing={self.timing!r}")
        if self.timing != "none":
            d = np.zeros((n, n_rob)) if delays is None else np.asarray(delays, dtype=float)
            parts.append(np.broadcast_to(d, (n, n_rob)))
        if self.timing == "waits":
            w = np.zeros((n, n_rob, self.n_waypoints)) if waits is None else np.asarray(waits)
            parts.append(np.broadcast_to(w, (n, n_rob, self.n_waypoints)).reshape(n, -1))
        return np.concatenate(parts, axis=1).astype(float)

    # --- evaluation -------------------------------------------------------------------------
    def constraints(
        self, paths: np.ndarray, times: np.ndarray | None = None, points: np.ndarray | None = None
    ) -> np.ndarray:
        """Constraint columns ``G`` of decoded polylines (see the module docstring).

        Parameters
        ----------
        paths : ndarray, shape (N, n_robots, K, 2)
        times, points : ndarray, optional
            Timed trajectories of ``paths`` (:meth:`trajectories`); default unit speed from
            ``t = 0``.

        Returns
        -------
        ndarray, shape (N, n_ieq_constr)
        """
        n, n_rob, k = paths.shape[:3]
        p = paths[:, :, :-1].reshape(-1, 2)
        q = paths[:, :, 1:].reshape(-1, 2)
        inside = interior_length(p, q, self._edges, scale=self._scale)
        inside = inside.reshape(n, n_rob, k - 1).sum(axis=2)
        return self._columns(inside, times, paths if points is None else points)

    def _columns(
        self,
        inside: np.ndarray,
        times: np.ndarray | None,
        points: np.ndarray,
        checked: bool = False,
    ) -> np.ndarray:
        """``G`` from the robots' interior lengths ``(N, R)`` and their trajectories
        (``checked``: ``times`` and ``points`` come from :func:`_schedule` of finite paths)."""
        n, n_rob = points.shape[:2]
        if n_rob < 2:
            return inside
        sep = self.arena.min_separation
        if self.conflicts == "worst":
            short = _worst_pair(points, sep, times)
        elif checked and times is not None and points.shape[2] > 1:
            m = times.shape[2]
            pairs = _close_flat(times.reshape(-1, m), points.reshape(-1, m, 2), n_rob, sep, False)
            short = _shortfall(pairs, n, n_rob, sep)
        else:
            short = separation_shortfall(points, sep, times)
        out = np.empty((n, n_rob + short.shape[1]))
        out[:, :n_rob] = inside
        out[:, n_rob:] = short
        return out

    def _evaluate(self, x: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        paths = self.decode(x)
        # segments once, shared by the schedule, the objectives and the interior kernel
        sx = paths[:, :, 1:, 0] - paths[:, :, :-1, 0]
        sy = paths[:, :, 1:, 1] - paths[:, :, :-1, 1]
        length = _lengths(sx, sy)
        times, points = _schedule(paths, *self.decode_timing(x), length)
        if not np.isfinite(paths).all():
            raise ValueError("segment end points contain NaN or inf")
        scale = self._scale
        seg = _ObjectiveSegments(paths, arrival_times(times), (sx, sy, length, scale))
        out["F"] = _objective_values(seg, self.objectives)
        inside = interior_of(
            paths[:, :, :-1, 0],
            paths[:, :, :-1, 1],
            paths[:, :, 1:, 0],
            paths[:, :, 1:, 1],
            self._edges,
            scale,
            (sx, sy, length),
        ).reshape(length.shape)
        inside = inside.sum(axis=2)
        del seg, sx, sy, length  # not needed by the pair kernel: less memory at its peak
        out["G"] = self._columns(inside, times, points, True)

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


def _worst_pair(points: np.ndarray, sep: float, times: np.ndarray | None) -> np.ndarray:
    """``max(0, sep - d_min)`` over robot pairs, ``(N, 1)``."""
    from .geometry import close_pairs

    pairs = close_pairs(points, sep, times)
    out = np.zeros(len(points))  # 0 where no pair is closer than sep
    np.maximum.at(out, pairs.individual, sep - pairs.distance)
    return out[:, None]
