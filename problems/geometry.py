"""Vectorised geometry kernels of the path-planning evaluator (pure numpy).

Two kernels, array in, array out; Python loops only over fixed-size blocks of work, never
over single segments, individuals or edges:

* :func:`interior_length` -- how much of each segment lies in the *open* interior of a
  polygonal region given by its boundary edges (even-odd rule);
* :func:`min_sync_distance` -- the exact minimum centre distance between robots moving
  synchronously at unit speed along polylines.

How :func:`interior_length` works
---------------------------------
For a segment ``p + t d`` (``t`` in ``[0, 1]``) every boundary vertex ``v`` is classified by
the side of the segment's *line* it lies on, ``c = cross(d, v - p)``.  With a half-open rule
("above" means ``c > tol``; a vertex within ``tol`` of the line counts as "below") an edge crosses
the line iff its two endpoints are classified differently, and the crossing-number theorem
says that, walking along the line from ``-inf``, the even-odd status flips at every such
crossing.  So the part of the line inside the region is ``[t1, t2] u [t3, t4] u ...`` for the
sorted crossing parameters, and the length inside ``[0, 1]`` is the alternating sum of the
sorted crossing parameters clipped to ``[0, 1]`` -- no point-in-polygon test per sub-interval.
A vertex within ``tol`` of the line is snapped onto it (its own parameter is used), so a
segment through a vertex or touching a corner produces coincident parameters and adds exactly 0.

The half-open rule measures the line displaced infinitesimally to its left (``L_left``);
classifying on-line vertices as "above" instead measures it displaced to its right
(``L_right``).  Off the boundary both agree with the true status; on a piece of boundary edge
the segment runs along, exactly one side is interior.  Hence::

    interior = (L_left + L_right - overlap) / 2

with ``overlap`` the length the segment shares with collinear edges.  This is what makes
"running along an edge" count 0 without knowing any edge orientation.

Cost: the edges are grouped into rings (closed chains, :func:`prepare_edges`); a ring whose
bounding box a segment misses (bounding-box test, then a test that the segment's line passes
the box: its four corners not all on one side) is skipped -- a ring the segment does not meet
adds an even number of crossings on each side of it, which cannot change the alternating sum.
The remaining (segment, ring) pairs are processed densely over the ring's vertices: linear in
segments x edges in the worst case, in practice segments x (edges of the rings each segment
actually approaches).  Everything runs in chunks of a few thousand elements, so memory stays
bounded and the temporaries stay in cache.

Robot pairs (:func:`min_sync_distance`, :func:`separation_shortfall`, :func:`close_pairs`)
-----------------------------------------------------------------------------------------------
Robots follow timed trajectories (:mod:`problems.trajectory`): untimed polylines are travelled
at unit speed from ``t = 0``; with ``times`` each robot may also wait. The exact closest approach
of a pair merges the two robots' breakpoint times; on each merged interval both move linearly,
so their difference is linear and its minimum norm has a closed form. A robot past its last
point waits there, so a robot crossing another's target after its arrival is seen.
:func:`min_sync_distance` does this for all pairs (``O(R^2 M)`` per individual).
:func:`separation_shortfall` and :func:`close_pairs` only need the pairs closer than
``min_separation``: a space-time broad phase (boxes per time window, sort-and-sweep, see
:mod:`problems._pairs`) finds the pairs that can come that close, and only those are computed
exactly, so robots that stay apart cost almost nothing.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._edges import PreparedEdges, prepare_edges
from ._interior import interior_length as _interior_length
from ._pairs import Legs, candidate_pairs, pair_closest, triu
from .trajectory import arc_lengths

__all__ = [
    "ClosePairs",
    "PreparedEdges",
    "close_pairs",
    "interior_length",
    "min_sync_distance",
    "prepare_edges",
    "separation_shortfall",
]


def interior_length(
    p: np.ndarray,
    q: np.ndarray,
    edges: np.ndarray | PreparedEdges,
    *,
    scale: float | None = None,
) -> np.ndarray:
    """Length of each segment inside the open interior of a polygonal region.

    Parameters
    ----------
    p, q : array_like, shape (n_segments, 2)
        Segment ``s`` runs from ``p[s]`` to ``q[s]``.
    edges : array_like, shape (n_edges, 2, 2), or PreparedEdges
        Boundary edges of the region (exteriors and holes, closed curves, any orientation),
        interpreted with the even-odd rule; or the result of :func:`prepare_edges` for reuse.
    scale : float, optional
        The coordinate scale of the rounding tolerance below; default the largest absolute
        coordinate of ``p`` and ``q``. With the default a segment's result can depend, within
        the tolerance, on the other segments of the call; pass a fixed scale (the problem
        passes its bounds') to make every segment's result independent of the others.

    Returns
    -------
    ndarray, shape (n_segments,)
        Length inside the open interior.  Touching the boundary, running along an edge and
        passing through a vertex without entering give exactly 0; otherwise exact up to
        rounding (vertices within ``RTOL * max(scale, s)`` of a segment's line, ``RTOL =
        1e-10`` and ``s`` the edges' largest absolute coordinate, are treated as on it, and
        results below that are reported as 0).

    Raises
    ------
    ValueError
        On shape mismatch or non-finite input.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[(0, 0), (2, 0)], [(2, 0), (2, 2)], [(2, 2), (0, 2)], [(0, 2), (0, 0)]])
    >>> interior_length(np.array([[-1.0, 1.0], [-1.0, 0.0]]), np.array([[3.0, 1.0], [3.0, 0.0]]),
    ...                 square)
    array([2., 0.])
    """
    return _interior_length(p, q, edges, scale)


def _flat(paths: np.ndarray, times: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Validated flat trajectories ``times (N * R, M)``, ``points (N * R, M, 2)``."""
    x = np.asarray(paths, dtype=float)
    if x.ndim != 4 or x.shape[-1] != 2 or x.shape[2] < 1:
        raise ValueError(f"paths must have shape (N, R, K, 2) with K >= 1, got {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError("paths contain NaN or inf")
    if times is None:
        if x.shape[2] == 1:
            x = np.concatenate([x, x], axis=2)
        t = arc_lengths(x)
    else:
        t = np.asarray(times, dtype=float)
        if t.shape != x.shape[:3]:
            raise ValueError(f"times must have shape {x.shape[:3]} (paths without the last axis)")
        if not np.isfinite(t).all():
            raise ValueError("times contain NaN or inf")
        t2 = t.reshape(-1, t.shape[2])
        if t.shape[2] and (t2[:, 0].any() or (t2[:, 1:] < t2[:, :-1]).any()):
            raise ValueError("times must start at 0 and be non-decreasing along each trajectory")
        if x.shape[2] == 1:
            x, t = np.concatenate([x, x], axis=2), np.concatenate([t, t], axis=2)
    n, r, m = t.shape
    return t.reshape(n * r, m), x.reshape(n * r, m, 2)


def min_sync_distance(paths: np.ndarray, times: np.ndarray | None = None) -> np.ndarray:
    """Exact minimum centre distance between robots moving along timed trajectories.

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)
        ``N`` individuals, ``R`` robots, ``K >= 1`` points each.
    times : array_like, shape (N, R, K), optional
        Time of each point (from 0, non-decreasing, e.g. from
        :func:`problems.trajectory.schedule`); by default the robots leave together at
        ``t = 0`` and move at unit speed. Zero-length segments and waits are allowed.

    Returns
    -------
    ndarray, shape (N,)
        ``min over t, robot pairs of |P_a(t) - P_b(t)|``; ``inf`` when ``R < 2``.

    Raises
    ------
    ValueError
        On a bad shape, NaN or inf, or times that do not start at 0 or decrease.

    Examples
    --------
    >>> paths = np.array([[[(0.0, 0.0), (4.0, 0.0)], [(4.0, 0.0), (0.0, 0.0)]]])
    >>> min_sync_distance(paths)
    array([0.])
    >>> min_sync_distance(paths[:, :, ::-1])  # both robots at each other's start
    array([0.])
    """
    n, n_rob = np.shape(paths)[:2] if np.ndim(paths) == 4 else (0, 0)
    t, x = _flat(paths, times)
    if n_rob < 2 or n == 0:
        return np.full(n, np.inf)
    ia, ib = triu(n_rob)
    base = np.arange(n)[:, None] * n_rob
    d, _ = pair_closest(Legs(t, x), (base + ia).ravel(), (base + ib).ravel())
    return d.reshape(n, len(ia)).min(axis=1)


class ClosePairs(NamedTuple):
    """Robot pairs closer than a separation: one entry per (individual, pair), ``a < b``."""

    individual: np.ndarray
    a: np.ndarray
    b: np.ndarray
    distance: np.ndarray
    time: np.ndarray


def close_pairs(
    paths: np.ndarray, min_separation: float, times: np.ndarray | None = None
) -> ClosePairs:
    """Every robot pair whose closest approach is below ``min_separation``.

    Parameters
    ----------
    paths, times
        As for :func:`min_sync_distance`.
    min_separation : float
        Wanted centre distance, ``>= 0``.

    Returns
    -------
    ClosePairs
        Integer arrays ``individual``, ``a``, ``b`` and float arrays ``distance`` (the exact
        closest approach) and ``time`` (when it happens), sorted by individual, then pair.

    Examples
    --------
    >>> paths = np.array([[[(0.0, 0.0), (4.0, 0.0)], [(4.0, 0.0), (0.0, 0.0)]]])
    >>> close_pairs(paths, 0.5).time
    array([2.])
    """
    return _close(paths, min_separation, times, with_time=True)


def _close(paths, min_separation: float, times, with_time: bool) -> ClosePairs:
    """:func:`close_pairs` (the times as NaN without ``with_time``)."""
    sep = float(min_separation)
    if not np.isfinite(sep) or sep < 0:
        raise ValueError(f"min_separation must be finite and >= 0, got {min_separation!r}")
    n_rob = np.shape(paths)[1] if np.ndim(paths) == 4 else 0
    t, x = _flat(paths, times)
    return _close_flat(t, x, n_rob, sep, with_time)


def _close_flat(t, x, n_rob: int, sep: float, with_time: bool) -> ClosePairs:
    """:func:`_close` of checked flat trajectories ``t (N * R, M)``, ``x (N * R, M, 2)``."""
    ra, rb = candidate_pairs(t, x, max(n_rob, 1), sep) if sep > 0 else (np.zeros(0, int),) * 2
    if len(ra):
        d, tm = pair_closest(Legs(t, x), ra, rb, with_time)
    else:
        d, tm = np.zeros(0), np.zeros(0)
    close = d < sep
    ra, rb = ra[close], rb[close]
    tm = tm[close] if tm is not None else np.full(len(ra), np.nan)
    return ClosePairs(ra // n_rob, ra % n_rob, rb % n_rob, d[close], tm)


def separation_shortfall(
    paths: np.ndarray, min_separation: float, times: np.ndarray | None = None
) -> np.ndarray:
    """Per robot, the summed shortfall ``sum_j max(0, min_separation - d(i, j))``.

    Every conflict counts: resolving one pair lowers the two robots' entries by its
    shortfall, whatever the other pairs do.

    Parameters
    ----------
    paths, times
        As for :func:`min_sync_distance`.
    min_separation : float
        Wanted centre distance, ``>= 0``.

    Returns
    -------
    ndarray, shape (N, R)
        0 for a robot clear of all others.

    Examples
    --------
    >>> paths = np.array([[[(0.0, 0.0), (4.0, 0.0)], [(4.0, 0.0), (0.0, 0.0)],
    ...                    [(0.0, 5.0), (4.0, 5.0)]]])
    >>> separation_shortfall(paths, 0.5)
    array([[0.5, 0.5, 0. ]])
    """
    n, n_rob = np.shape(paths)[:2] if np.ndim(paths) == 4 else (0, 0)
    pairs = _close(paths, min_separation, times, with_time=False)
    return _shortfall(pairs, n, n_rob, float(min_separation))


def _shortfall(pairs: ClosePairs, n: int, n_rob: int, sep: float) -> np.ndarray:
    """:func:`separation_shortfall` ``(N, R)`` from the pairs closer than ``sep``."""
    out = np.zeros(n * n_rob)
    gap = sep - pairs.distance
    base = pairs.individual * n_rob
    # one pass in the order of two np.add.at calls (a's, then b's): the same sums
    idx = np.concatenate([base + pairs.a, base + pairs.b])
    out += np.bincount(idx, weights=np.concatenate([gap, gap]), minlength=n * n_rob)
    return out.reshape(n, n_rob)
