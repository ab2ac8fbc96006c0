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
    The time until the last robot arrives: at unit speed without waiting, ``max over robots of
    path length``; in the timed model (delays and waits) the latest arrival time.
``flowtime``
    The sum over robots of their arrival times (total path length when nobody waits).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .trajectory import _lengths

__all__ = [
    "OBJECTIVES",
    "evaluate",
    "flowtime",
    "length",
    "makespan",
    "separation",
    "smoothness",
]


def _check(paths: np.ndarray) -> np.ndarray:
    x = np.asarray(paths, dtype=float)
    if x.ndim != 4 or x.shape[-1] != 2 or x.shape[2] < 2:
        raise ValueError(f"paths must have shape (N, R, K, 2) with K >= 2, got {x.shape}")
    return x


class _Segments:
    """Segment components of polylines ``x`` (N, R, K, 2), computed once and shared.

    ``sx, sy`` (N, R, K - 1) are the segments' components, ``length`` their lengths
    ``sqrt(sx^2 + sy^2)`` and ``scale`` the largest absolute coordinate; pass them when they
    are known already (the problem shares them with its constraints).
    """

    def __init__(
        self,
        x: np.ndarray,
        arrival: np.ndarray | None = None,
        steps: tuple[np.ndarray, np.ndarray, np.ndarray, float] | None = None,
    ) -> None:
        self.x = x
        self._arrival = arrival
        if steps is None:
            sx = x[:, :, 1:, 0] - x[:, :, :-1, 0]
            sy = x[:, :, 1:, 1] - x[:, :, :-1, 1]
            steps = sx, sy, _lengths(sx, sy), float(np.abs(x).max()) if x.size else 0.0
        self.sx, self.sy, self.length, self.scale = steps
        self._robot_lengths: np.ndarray | None = None

    @property
    def robot_lengths(self) -> np.ndarray:
        """Path length of every robot, shape (N, R)."""
        if self._robot_lengths is None:
            self._robot_lengths = self.length.sum(axis=2)
        return self._robot_lengths

    @property
    def arrival(self) -> np.ndarray:
        """Arrival time of every robot, shape (N, R): its length unless waits were given."""
        return self.robot_lengths if self._arrival is None else self._arrival


def length(paths: np.ndarray) -> np.ndarray:
    """Total path length, summed over robots.

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    return _length(_Segments(_check(paths)))


def makespan(paths: np.ndarray) -> np.ndarray:
    """Arrival time of the last robot at unit speed (the longest robot path).

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    return _makespan(_Segments(_check(paths)))


def flowtime(paths: np.ndarray) -> np.ndarray:
    """Sum of the robots' arrival times at unit speed without waiting (their total length).

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)

    Returns
    -------
    ndarray, shape (N,)
    """
    return _flowtime(_Segments(_check(paths)))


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
    return _smoothness(_Segments(_check(paths)))


def _length(seg: _Segments) -> np.ndarray:
    return seg.robot_lengths.sum(axis=1)


def _makespan(seg: _Segments) -> np.ndarray:
    return seg.arrival.max(axis=1)


def _flowtime(seg: _Segments) -> np.ndarray:
    return seg.arrival.sum(axis=1)


def _smoothness(seg: _Segments) -> np.ndarray:
    sx, sy = seg.sx, seg.sy
    good = seg.length > 1e-12 * max(seg.scale, 1e-150)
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


def evaluate(
    paths: np.ndarray, names: tuple[str, ...] | list[str], arrival: np.ndarray | None = None
) -> np.ndarray:
    """Several objectives at once, sharing the segment computations.

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)
    names : sequence of str
        Keys of :data:`OBJECTIVES`.
    arrival : array_like, shape (N, R), optional
        Arrival times of the robots in the timed model (``makespan`` and ``flowtime`` use
        them); default: unit speed without waiting.

    Returns
    -------
    ndarray, shape (N, len(names))
        Column ``j`` equals ``OBJECTIVES[names[j]](paths)``.

    Raises
    ------
    ValueError
        On a bad shape or an unknown name.
    """
    x = _check(paths)
    unknown = [n for n in names if n not in OBJECTIVES]
    if unknown:
        raise ValueError(f"unknown objective(s) {unknown}; choose from {sorted(OBJECTIVES)}")
    if arrival is not None:
        arrival = np.asarray(arrival, dtype=float)
        if arrival.shape != x.shape[:2]:
            raise ValueError(f"arrival must have shape {x.shape[:2]}, got {arrival.shape}")
    return _evaluate(_Segments(x, arrival), names)


def _evaluate(seg: _Segments, names: tuple[str, ...] | list[str]) -> np.ndarray:
    """:func:`evaluate` of checked segments (known names)."""
    shared = {
        "length": _length,
        "makespan": _makespan,
        "flowtime": _flowtime,
        "smoothness": _smoothness,
    }
    out = np.empty((len(seg.x), len(names)))
    for j, name in enumerate(names):
        out[:, j] = shared[name](seg) if name in shared else OBJECTIVES[name](seg.x)
    return out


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
    "flowtime": flowtime,
}
