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
bounding box a segment misses (bounding-box test, then an exact segment-box slab test) is
skipped -- a ring the segment does not meet adds an even number of crossings on each side of
it, which cannot change the alternating sum.  The remaining (segment, ring) pairs are processed
densely over the ring's vertices: linear in segments x edges in the worst case, in practice
segments x (edges of the rings each segment actually approaches).  Everything runs in chunks
of a few thousand elements, so memory stays bounded and the temporaries stay in cache.

How :func:`min_sync_distance` works
-----------------------------------
For every robot pair (all pairs: cost ``O(R^2 K)`` per individual), the two robots'
breakpoint times are merged (a stable sort of ``2K`` values); on each merged interval both
move linearly, so their difference ``e(t)`` is linear and ``min |e|`` over the interval is
the distance from the origin to a segment (closed form, clamped projection).  A robot past
its last point waits there (velocity 0), so a robot crossing another's target after its
arrival is seen.
"""

from __future__ import annotations

import functools

import numpy as np

from ._edges import PreparedEdges, prepare_edges
from ._interior import interior_length as _interior_length

__all__ = ["PreparedEdges", "interior_length", "min_sync_distance", "prepare_edges"]

#: Element budget per block of (individual, pair) rows times merged breakpoints in
#: :func:`min_sync_distance` (keeps the temporaries cache-sized and memory bounded).
_DBLOCK = 1 << 15
_ONE = np.uint64(1)


def interior_length(p: np.ndarray, q: np.ndarray, edges: np.ndarray | PreparedEdges) -> np.ndarray:
    """Length of each segment inside the open interior of a polygonal region.

    Parameters
    ----------
    p, q : array_like, shape (n_segments, 2)
        Segment ``s`` runs from ``p[s]`` to ``q[s]``.
    edges : array_like, shape (n_edges, 2, 2), or PreparedEdges
        Boundary edges of the region (exteriors and holes, closed curves, any orientation),
        interpreted with the even-odd rule; or the result of :func:`prepare_edges` for reuse.

    Returns
    -------
    ndarray, shape (n_segments,)
        Length inside the open interior.  Touching the boundary, running along an edge and
        passing through a vertex without entering give exactly 0; otherwise exact up to
        rounding (vertices within ``RTOL * scale`` of a segment's line, ``RTOL = 1e-10`` and
        ``scale`` the largest absolute coordinate, are treated as on it, and results below
        that are reported as 0).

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
    return _interior_length(p, q, edges)


def min_sync_distance(paths: np.ndarray) -> np.ndarray:
    """Exact minimum centre distance between robots moving synchronously.

    Every robot starts at ``t = 0`` at its first point, moves at unit speed along its
    polyline and waits at its last point after arrival.  Between consecutive breakpoints (the
    arrival times at vertices of either robot of a pair) both move linearly, so their
    difference is linear in time and its minimum norm has a closed form.

    Parameters
    ----------
    paths : array_like, shape (N, R, K, 2)
        ``N`` individuals, ``R`` robots, ``K >= 1`` points each.  Zero-length segments are
        allowed (the robot simply passes that vertex without waiting).

    Returns
    -------
    ndarray, shape (N,)
        ``min over t, robot pairs of |P_a(t) - P_b(t)|``; ``inf`` when ``R < 2``.

    Raises
    ------
    ValueError
        If ``paths`` is not 4-D with a last axis of 2, or holds NaN or inf.
    """
    x = np.asarray(paths, dtype=float)
    if x.ndim != 4 or x.shape[-1] != 2 or x.shape[2] < 1:
        raise ValueError(f"paths must have shape (N, R, K, 2) with K >= 1, got {x.shape}")
    if not np.isfinite(x).all():
        raise ValueError("paths contain NaN or inf")
    n, n_rob, k = x.shape[:3]
    if n_rob < 2 or n == 0:
        return np.full(n, np.inf)
    if k == 1:
        x = np.concatenate([x, x], axis=2)
        k = 2
    seg = np.diff(x, axis=2)  # (N, R, K-1, 2)
    seg_len = np.sqrt(seg[..., 0] ** 2 + seg[..., 1] ** 2)
    times = np.zeros((n, n_rob, k))
    np.cumsum(seg_len, axis=2, out=times[:, :, 1:])
    legs = _Legs(x, seg, seg_len, times)
    ia, ib = _pairs(n_rob)
    n_pair = len(ia)
    base = np.arange(n)[:, None] * n_rob
    ra = (base + ia).ravel()  # flat robot indices of every (individual, pair) row
    rb = (base + ib).ravel()
    # rows processed in blocks of bounded size (cache-sized temporaries)
    per = max(1, _DBLOCK // (2 * k))
    best = np.empty(n * n_pair)
    for r0 in range(0, n * n_pair, per):
        best[r0 : r0 + per] = _pair_min(legs, ra[r0 : r0 + per], rb[r0 : r0 + per])
    return np.sqrt(best.reshape(n, n_pair).min(axis=1))


@functools.lru_cache(maxsize=16)
def _pairs(n_rob: int) -> tuple[np.ndarray, np.ndarray]:
    """``np.triu_indices(n_rob, 1)``, cached and read-only (it is slow for what it does)."""
    ia, ib = np.triu_indices(n_rob, 1)
    ia.flags.writeable = False
    ib.flags.writeable = False
    return ia, ib


class _Legs:
    """Flat per-leg tables of every robot's legs, as complex numbers ``x + iy``.

    Leg ``K - 1`` of each robot is the wait at its target (velocity 0), so a robot's leg at a
    time is "its breakpoints passed - 1".  On leg ``l`` the position at time ``t`` is
    ``start[l] + (t - t0[l]) * vel[l]``, stored as ``origin[l] + t * vel[l]``.  ``key_a`` /
    ``key_b`` (``(N * R, K)`` uint64) are the breakpoint times as sort keys for a pair's first
    / second robot.
    """

    def __init__(self, x, seg, seg_len, times) -> None:
        n, n_rob, k = times.shape
        vel = np.zeros((n, n_rob, k), dtype=complex)
        inv = 1.0 / np.where(seg_len > 0, seg_len, 1.0)  # velocity 0 on 0-length segments
        vel.real[:, :, :-1] = seg[..., 0] * inv
        vel.imag[:, :, :-1] = seg[..., 1] * inv
        self.k = k
        self.t0 = times.ravel()
        self.vel = vel.ravel()
        origin = np.empty((n, n_rob, k), dtype=complex)
        origin.real = x[..., 0]
        origin.imag = x[..., 1]
        origin -= times * vel
        self.origin = origin.ravel()
        # times >= 0 (never -0.0): their IEEE bit patterns sort like the values; shifted left
        # by one, the free low bit tells a pair's robot a (0) from robot b (1)
        key = times.reshape(n * n_rob, k).view(np.uint64) << _ONE
        self.key_a = key
        self.key_b = key | _ONE


def _pair_min(legs: _Legs, ra: np.ndarray, rb: np.ndarray) -> np.ndarray:
    """Squared minimum distance of robot pairs ``(ra[j], rb[j])`` (flat robot indices)."""
    k = legs.k
    width = 2 * k
    # merged breakpoints of each pair: sort keys that carry which robot a time belongs to
    # (a's first on ties), see :class:`_Legs`
    key = np.empty((len(ra), width), dtype=np.uint64)
    legs.key_a.take(ra, axis=0, out=key[:, :k], mode="clip")
    legs.key_b.take(rb, axis=0, out=key[:, k:], mode="clip")
    key.sort(axis=1, kind="stable")  # two sorted runs: a linear merge
    from_a = (key & _ONE) == 0
    key >>= _ONE
    tau = key.view(np.float64)
    passed_a = np.cumsum(from_a, axis=1)  # >= 1: a's breakpoint 0 comes first
    lb = np.arange(width) - passed_a
    np.maximum(lb, 0, out=lb)
    lb += (rb * k)[:, None]
    la = passed_a
    la += (ra * k - 1)[:, None]
    # relative position a - b at every merged breakpoint
    e = legs.vel.take(la)
    e -= legs.vel.take(lb)
    e *= tau
    e += legs.origin.take(la)
    e -= legs.origin.take(lb)
    # the relative position is linear between merged breakpoints: closest point to 0
    e0 = e[:, :-1]
    u = e[:, 1:] - e0
    x0, y0, ux, uy = e0.real, e0.imag, u.real, u.imag
    uu = ux * ux + uy * uy
    s = x0 * ux
    s += y0 * uy
    np.negative(s, out=s)
    s /= np.maximum(uu, 1e-300)  # uu == 0 only with s == 0
    np.clip(s, 0.0, 1.0, out=s)
    u *= s
    u += e0
    d = u.real * u.real
    d += u.imag * u.imag
    return d.min(axis=1)
