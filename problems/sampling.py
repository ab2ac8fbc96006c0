"""A pymoo ``Sampling`` that starts a population from the robots' exact shortest paths.

Each robot's shortest path (:func:`problems.shortest_path.shortest_path`) is converted to the
problem's ``n_waypoints`` interior waypoints by :func:`reference_waypoints`:

* if ``n_waypoints`` is at least the number of corners of the shortest path, every corner is a
  waypoint and the remaining waypoints are spread over the segments, each extra one going to the
  segment whose pieces are currently longest (evenly spaced within a segment). The polyline is
  then the shortest path itself (same length, same feasibility);
* otherwise the path is first simplified by :func:`merge_corners`: with inflated obstacles a
  shortest path wraps each obstacle corner in a run of short chords (one per side of the
  32-gon), and two neighbouring corners can be replaced by the intersection of the incoming and
  the outgoing line, which is slightly longer but stays collision-free (each merge is checked);
  if that leaves at most ``n_waypoints`` corners they become waypoints as above;
* if there are still more corners than ``n_waypoints``, the path is resampled at
  ``n_waypoints`` points equally spaced by arc length (the resulting polyline cuts corners and
  may be infeasible; the optimiser repairs it).

The first ``n_exact = max(1, round(fraction_exact * N))`` individuals are these reference
polylines (robots are planned independently, so they may conflict with each other); every
other individual perturbs each interior waypoint with Gaussian noise of standard deviation
``sigma * size`` (``size = max(xmax - xmin, ymax - ymin)`` of the arena), clipped to the bounds.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.sampling import Sampling

from .arena import Arena
from .shortest_path import shortest_path, visible
from .trajectory import resample_polyline
from .validation import check_int, check_number

__all__ = ["ReferencePathSampling", "reference_waypoints", "merge_corners"]


def _merge_candidates(pts: np.ndarray, nudge: float) -> tuple[np.ndarray, np.ndarray]:
    """For every pair of neighbouring corners j, j+1: the merged point and the length increase."""
    a, b, c, d = pts[:-3], pts[1:-2], pts[2:-1], pts[3:]
    u, v, w = b - a, c - d, c - b
    den = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    scale = np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)
    good = np.abs(den) > 1e-12 * scale
    den = np.where(good, den, 1.0)
    s = (w[:, 0] * v[:, 1] - w[:, 1] * v[:, 0]) / den
    t = (w[:, 0] * u[:, 1] - w[:, 1] * u[:, 0]) / den
    x = b + s[:, None] * u
    good &= (s >= 0) & (t >= 0)
    # nudge x a hair away from the chord b-c: the new segments pass through (or graze) b and c
    # in exact arithmetic, and rounding must not put them inside the obstacle
    out = x - 0.5 * (b + c)
    norm = np.linalg.norm(out, axis=1)
    x = x + nudge * out / np.where(norm > 0, norm, 1.0)[:, None]
    old = np.linalg.norm(b - a, axis=1) + np.linalg.norm(w, axis=1) + np.linalg.norm(d - c, axis=1)
    new = np.linalg.norm(x - a, axis=1) + np.linalg.norm(d - x, axis=1)
    return x, np.where(good, new - old, np.inf)


def merge_corners(arena: Arena, path: np.ndarray, max_corners: int) -> np.ndarray:
    """Reduce the corners of a collision-free polyline, keeping it collision-free.

    Repeatedly replaces two neighbouring corners ``c[j], c[j+1]`` by the intersection ``x`` of
    the lines ``c[j-1] c[j]`` and ``c[j+2] c[j+1]`` (beyond both corners: a wider turn), choosing
    the pair whose merge lengthens the path least among those where ``x`` is in the bounds and
    the two new segments avoid the open interior of ``arena.blocked`` (``x`` is moved outwards
    by ``1e-9`` of the map size against rounding). Stops when at most
    ``max_corners`` corners remain or no pair can merge.

    Parameters
    ----------
    arena : Arena
    path : numpy.ndarray
        Shape ``(k, 2)``: start, corners, target.
    max_corners : int
        Wanted number of corners (``>= 0``).

    Returns
    -------
    numpy.ndarray
        Shape ``(k', 2)`` with ``k' <= k``, same start and target, never shorter than ``path``.
    """
    max_corners = check_int("max_corners", max_corners, low=0)
    pts = np.asarray(path, dtype=float)
    xmin, ymin, xmax, ymax = arena.bounds
    while len(pts) - 2 > max_corners and len(pts) >= 4:
        x, cost = _merge_candidates(pts, 1e-9 * max(xmax - xmin, ymax - ymin))
        inside = (x[:, 0] >= xmin) & (x[:, 0] <= xmax) & (x[:, 1] >= ymin) & (x[:, 1] <= ymax)
        cost = np.where(inside, cost, np.inf)
        order = np.argsort(cost, kind="stable")
        order = order[np.isfinite(cost[order])]
        ok = visible(arena.blocked, pts[order], x[order]) & visible(
            arena.blocked, x[order], pts[order + 3]
        )
        if not ok.any():
            break
        j = int(order[np.argmax(ok)])
        pts = np.concatenate([pts[: j + 1], x[j][None], pts[j + 3 :]])
    return pts


def reference_waypoints(path: np.ndarray, n_waypoints: int) -> np.ndarray:
    """Interior waypoints representing a polyline ``path``.

    Parameters
    ----------
    path : numpy.ndarray
        Shape ``(k, 2)``, ``k >= 2``: start, corners, target.
    n_waypoints : int
        Number of interior waypoints wanted (``>= 0``).

    Returns
    -------
    numpy.ndarray
        Shape ``(n_waypoints, 2)``: the interior points of
        :func:`problems.trajectory.resample_polyline` ``(path, n_waypoints + 2)``. When
        ``n_waypoints >= k - 2`` every corner appears, in order, and the polyline
        start-waypoints-target equals ``path`` geometrically; otherwise the waypoints are
        equally spaced by arc length along ``path``.

    Raises
    ------
    ValueError
        For a malformed ``path`` or a negative ``n_waypoints``.
    """
    n_waypoints = check_int("n_waypoints", n_waypoints, low=0)
    return resample_polyline(path, n_waypoints + 2)[1:-1]


class ReferencePathSampling(Sampling):
    """Initial population from the exact single-robot shortest paths and perturbations of them.

    Works with any problem exposing ``arena`` (an :class:`problems.arena.Arena`),
    ``n_waypoints`` and ``encode(paths)`` for polylines of shape
    ``(N, n_robots, n_waypoints + 2, 2)``, such as :class:`problems.problem.MultiRobotPathProblem`.

    Parameters
    ----------
    sigma : float, default 0.05
        Standard deviation of the waypoint noise relative to the arena size
        ``max(xmax - xmin, ymax - ymin)``; ``>= 0``.
    fraction_exact : float, default 0.1
        Fraction of the population that is the unperturbed reference (rounded; at least one
        individual, at most all), in ``[0, 1]``.

    Raises
    ------
    ValueError
        For a negative or non-finite ``sigma``, or ``fraction_exact`` outside ``[0, 1]``; when
        sampling, if a robot has no collision-free path.

    Notes
    -----
    Robots are planned independently, so the reference may violate the inter-robot separation
    constraint. See the module docstring for how paths become waypoints. All randomness comes
    from the ``random_state`` that pymoo passes to ``do``.

    Examples
    --------
    >>> from pymoo.optimize import minimize  # doctest: +SKIP
    >>> algorithm = NSGA2(pop_size=50, sampling=ReferencePathSampling(sigma=0.02))  # doctest: +SKIP
    """

    def __init__(self, sigma: float = 0.05, fraction_exact: float = 0.1) -> None:
        super().__init__()
        self.sigma = check_number("sigma", sigma, low=0)
        self.fraction_exact = check_number("fraction_exact", fraction_exact, low=0, high=1)

    def reference(self, problem: Any) -> np.ndarray:
        """Reference polylines of all robots, shape ``(n_robots, n_waypoints + 2, 2)``.

        Parameters
        ----------
        problem : object
            Exposes ``arena`` and ``n_waypoints``.

        Returns
        -------
        numpy.ndarray
        """
        arena = problem.arena
        n_wp = int(problem.n_waypoints)
        out = np.empty((arena.n_robots, n_wp + 2, 2))
        for i in range(arena.n_robots):
            _, path = shortest_path(arena, i)
            if len(path) - 2 > n_wp:
                path = merge_corners(arena, path, n_wp)
            out[i, 0] = arena.starts[i]
            out[i, -1] = arena.targets[i]
            out[i, 1:-1] = reference_waypoints(path, n_wp)
        return out

    def _do(
        self,
        problem: Any,
        n_samples: int,
        *args: Any,
        random_state: np.random.Generator | int | None = None,
        **kwargs: Any,
    ) -> np.ndarray:
        # a Generator is used as is; an int seeds one; None (only when called outside pymoo's
        # Sampling.do, which always supplies one) falls back to fresh entropy
        random_state = np.random.default_rng(random_state)
        n_samples = int(n_samples)
        ref = self.reference(problem)
        paths = np.broadcast_to(ref, (n_samples, *ref.shape)).copy()
        n_exact = min(n_samples, max(1, round(self.fraction_exact * n_samples)))
        n_pert = n_samples - n_exact
        if n_pert > 0:
            xmin, ymin, xmax, ymax = problem.arena.bounds
            scale = self.sigma * max(xmax - xmin, ymax - ymin)
            inner = paths[n_exact:, :, 1:-1]
            inner += random_state.normal(0.0, scale, size=inner.shape)
            np.clip(inner[..., 0], xmin, xmax, out=inner[..., 0])
            np.clip(inner[..., 1], ymin, ymax, out=inner[..., 1])
        return np.asarray(problem.encode(paths), dtype=float)
