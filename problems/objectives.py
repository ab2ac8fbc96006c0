"""Objectives of the multi-robot path-planning problem, vectorised over a population.

Every function takes polylines ``paths`` of shape ``(N, R, K, 2)`` (``N`` individuals,
``R`` robots, ``K`` points per robot, start and target included) and returns ``(N,)`` values,
all to be minimised.

Readings of the paper's objectives
----------------------------------
``length`` (Eq. 1)
    Eq. 1 is the distance from the current point to the goal; summed along a path of waypoints
    it is the path length.  Here: the total Euclidean length, summed over robots.
``smoothness`` (Eq. 3)
    Eq. 3 is garbled; read as intended it is the angle between successive headings.  Here: the
    total absolute turning angle in radians, ``sum over robots and interior waypoints of
    angle(u_prev, u_next)`` in ``[0, pi]``, with ``angle = atan2(|u_prev x u_next|,
    u_prev . u_next)``.  Zero-length segments (length ``<= 1e-12 * scale``) have no heading and
    are skipped: the turn is measured between the neighbouring non-degenerate segments.
``separation`` (Eq. 2, case 1)
    The paper's ``1 / sum_{j=2..k} (sqrt(Rx1 + Ry1) + sqrt(Rx2 + Ry2))`` with
    ``Rx1 = (X_R1(t) - X_R2(t-1))^2`` etc.: the reciprocal of a sum of "cross-step" distances
    between the two robots' waypoints.  Read with ``t`` the waypoint index (start ``t = 0`` to
    target ``t = K - 1``) and generalised to ``R`` robots over all pairs::

        separation = 1 / sum_{a < b} sum_{t=1}^{K-1} (|P_a[t] - P_b[t-1]| + |P_b[t] - P_a[t-1]|)

    so robots whose waypoints are further apart score lower.  With fewer than two robots
    there is nothing to separate and the value is 0.
``makespan`` (the paper's "time")
    The time until the last robot arrives at unit speed: ``max over robots of path length``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["OBJECTIVES", "length", "makespan", "separation", "smoothness"]


def _check(paths: np.ndarray) -> np.ndarray:
    x = np.asarray(paths, dtype=float)
    if x.ndim != 4 or x.shape[-1] != 2 or x.shape[2] < 2:
        raise ValueError(f"paths must have shape (N, R, K, 2) with K >= 2, got {x.shape}")
    return x


def _segment_lengths(x: np.ndarray) -> np.ndarray:
    sx = np.diff(x[..., 0], axis=2)
    sy = np.diff(x[..., 1], axis=2)
    sx *= sx
    sy *= sy
    sx += sy
    return np.sqrt(sx, out=sx)


def length(paths: np.ndarray) -> np.ndarray:
    """Total path length, summed over robots.

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    return _segment_lengths(_check(paths)).sum(axis=(1, 2))


def makespan(paths: np.ndarray) -> np.ndarray:
    """Arrival time of the last robot at unit speed (the longest robot path).

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    return _segment_lengths(_check(paths)).sum(axis=2).max(axis=1)


def smoothness(paths: np.ndarray) -> np.ndarray:
    """Total absolute turning angle (radians) over all interior waypoints of all robots.

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
        Zero-length segments are skipped; a robot with fewer than two non-degenerate
        segments contributes 0.
    """
    x = _check(paths)
    sx = np.diff(x[..., 0], axis=2)  # (N, R, K-1)
    sy = np.diff(x[..., 1], axis=2)
    scale = float(np.abs(x).max()) if x.size else 0.0
    good = sx * sx + sy * sy > (1e-12 * max(scale, 1e-150)) ** 2
    if good.all():  # no zero-length segment: turns between consecutive segments
        ux, uy, vx, vy = sx[..., :-1], sy[..., :-1], sx[..., 1:], sy[..., 1:]
        return np.arctan2(np.abs(ux * vy - uy * vx), ux * vx + uy * vy).sum(axis=(1, 2))
    m = sx.shape[2]
    # flat index of the latest non-degenerate segment strictly before each position
    last = np.maximum.accumulate(np.where(good, np.arange(m), -1), axis=2)
    prev = np.empty_like(last)
    prev[..., 0] = -1
    prev[..., 1:] = last[..., :-1]
    use = good & (prev >= 0)
    rows = np.arange(sx.shape[0] * sx.shape[1]).reshape(sx.shape[:2] + (1,))
    flat = np.maximum(prev, 0) + rows * m
    ux = sx.ravel().take(flat)
    uy = sy.ravel().take(flat)
    angle = np.arctan2(np.abs(ux * sy - uy * sx), ux * sx + uy * sy)
    return np.where(use, angle, 0.0).sum(axis=(1, 2))


def separation(paths: np.ndarray) -> np.ndarray:
    """The paper's Eq. 2 over all robot pairs: smaller when robots are further apart.

    ``1 / sum_{a<b} sum_{t=1}^{K-1} (|P_a[t] - P_b[t-1]| + |P_b[t] - P_a[t-1]|)``, ``t`` the
    waypoint index; 0 with fewer than two robots (see the module docstring).

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    x = _check(paths)
    n, n_rob = x.shape[:2]
    if n_rob < 2:
        return np.zeros(n)
    ia, ib = np.triu_indices(n_rob, 1)
    a, b = x[:, ia], x[:, ib]  # (N, P, K, 2)
    d1 = a[:, :, 1:] - b[:, :, :-1]
    d2 = b[:, :, 1:] - a[:, :, :-1]
    total = np.sqrt(d1[..., 0] ** 2 + d1[..., 1] ** 2).sum(axis=(1, 2))
    total += np.sqrt(d2[..., 0] ** 2 + d2[..., 1] ** 2).sum(axis=(1, 2))
    with np.errstate(divide="ignore"):
        return 1.0 / total


#: Objective name -> function ``(N, R, K, 2) -> (N,)``.
OBJECTIVES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "length": length,
    "smoothness": smoothness,
    "separation": separation,
    "makespan": makespan,
}
