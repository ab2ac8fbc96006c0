"""A straight-line start: waypoints on each robot's start-target line, plus Gaussian noise.

The start that papers on waypoint path planning most plausibly used: every robot's interior
waypoints evenly spaced on the straight segment from its start to its target, each coordinate
moved by Gaussian noise of standard deviation ``sigma`` (arena units) and clipped to the arena's
bounds. Nothing here knows the obstacles. ``pymoo-abc reproduce`` uses it as the start that the
paper most plausibly used.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.sampling import Sampling

from .validation import check_number

__all__ = ["StraightLineSampling", "straight_paths"]


def straight_paths(starts: np.ndarray, targets: np.ndarray, n_waypoints: int) -> np.ndarray:
    """Each robot's straight polyline with ``n_waypoints`` evenly spaced interior points.

    Examples
    --------
    >>> straight_paths(np.array([[0.0, 0.0]]), np.array([[3.0, 0.0]]), 2)[0].tolist()
    [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
    """
    t = np.linspace(0.0, 1.0, n_waypoints + 2)[None, :, None]
    starts, targets = np.asarray(starts, dtype=float), np.asarray(targets, dtype=float)
    return starts[:, None, :] + t * (targets - starts)[:, None, :]


class StraightLineSampling(Sampling):
    """Initial population on the straight start-target lines with Gaussian noise.

    Works with any problem exposing ``arena`` (starts, targets, bounds), ``n_waypoints`` and
    ``encode(paths)``, such as :class:`problems.MultiRobotPathProblem`.

    Parameters
    ----------
    sigma : float
        Standard deviation of the noise on every interior waypoint coordinate, in arena units
        (``>= 0``; 0 puts every individual on the straight lines).

    Notes
    -----
    All randomness comes from the ``random_state`` that pymoo passes to ``do`` (the algorithm's
    seeded generator).
    """

    def __init__(self, sigma: float) -> None:
        super().__init__()
        self.sigma = check_number("sigma", sigma, low=0)

    def _do(
        self,
        problem: Any,
        n_samples: int,
        *args: Any,
        random_state: np.random.Generator | int | None = None,
        **kwargs: Any,
    ) -> np.ndarray:
        rng = np.random.default_rng(random_state)
        arena = problem.arena
        line = straight_paths(arena.starts, arena.targets, int(problem.n_waypoints))
        paths = np.broadcast_to(line, (int(n_samples), *line.shape)).copy()
        inner = paths[:, :, 1:-1]
        inner += rng.normal(0.0, self.sigma, size=inner.shape)
        xmin, ymin, xmax, ymax = arena.bounds
        np.clip(inner[..., 0], xmin, xmax, out=inner[..., 0])
        np.clip(inner[..., 1], ymin, ymax, out=inner[..., 1])
        return np.asarray(problem.encode(paths), dtype=float)
