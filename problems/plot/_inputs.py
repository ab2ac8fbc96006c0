"""The checks of what the plot functions are given: paths, labels and colours, one per robot."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ._style import robot_colors

__all__ = ["as_polylines", "per_robot_colors", "robot_labels"]


def _stacked(arr: np.ndarray, name: str) -> list[np.ndarray]:
    """The polylines of an ``(n_robots, K, 2)`` (or ``(1, n_robots, K, 2)``) array."""
    if arr.ndim == 4:
        if arr.shape[0] != 1:
            raise ValueError(
                f"{name} has shape {arr.shape}: give one solution, shape (n_robots, K, 2) "
                "(index the decoded population, e.g. problem.decode(X)[0])"
            )
        arr = arr[0]
    if arr.ndim != 3 or arr.shape[-1] != 2:
        raise ValueError(
            f"{name} must have shape (n_robots, K, 2) or be a list of (K_i, 2) polylines, "
            f"got shape {arr.shape}"
        )
    return list(arr)


def as_polylines(paths: Any, n_robots: int, name: str = "paths") -> list[np.ndarray]:
    """Normalise ``paths`` to a list of ``(K_i, 2)`` finite float arrays, one per robot."""
    if isinstance(paths, np.ndarray) or not isinstance(paths, Sequence):
        lines = _stacked(np.asarray(paths, dtype=float), name)
    else:
        lines = [np.asarray(p, dtype=float) for p in paths]
    if len(lines) != n_robots:
        raise ValueError(f"{name} has {len(lines)} polylines but the arena has {n_robots} robots")
    for i, line in enumerate(lines):
        if line.ndim != 2 or line.shape[1] != 2 or line.shape[0] < 1:
            raise ValueError(f"{name}: robot {i} polyline must have shape (K, 2), got {line.shape}")
        if not np.all(np.isfinite(line)):
            raise ValueError(f"{name}: robot {i} polyline contains NaN or inf")
    return lines


def robot_labels(labels: Sequence[str] | None, n_robots: int) -> list[str]:
    """``labels`` as strings, one per robot; default ``"robot 0"``, ``"robot 1"``, ..."""
    if labels is None:
        return [f"robot {i}" for i in range(n_robots)]
    labels = [str(s) for s in labels]
    if len(labels) != n_robots:
        raise ValueError(f"labels has {len(labels)} entries but the arena has {n_robots} robots")
    return labels


def per_robot_colors(colors: Sequence[Any] | None, n_robots: int) -> list[Any]:
    """``colors`` as a list, one per robot; default :func:`~problems.plot.robot_colors`."""
    if colors is None:
        return robot_colors(n_robots)
    cols = list(colors)
    if len(cols) != n_robots:
        raise ValueError(f"colors has {len(cols)} entries but the arena has {n_robots} robots")
    return cols
