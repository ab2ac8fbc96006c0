"""Vectorised geometry kernels of the path-planning evaluator (pure numpy).

Two kernels, array in, array out, no Python loop over segments, individuals or edges:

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

Cost: rings (closed chains of edges) whose bounding box misses a segment's bounding box are
skipped (a ring the segment does not meet adds an even number of crossings on each side of
it); the rest is dense numpy over ``(segment, ring-chunk)`` pairs, linear in segments x edges
in the worst case and usually far less.  Memory is bounded by working in chunks.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["PreparedEdges", "interior_length", "min_sync_distance", "prepare_edges"]

#: Relative tolerance: a vertex closer than ``_RTOL * scale`` to a segment's line is on it
#: (``scale`` = largest absolute coordinate of the input); results below it are 0.
_RTOL = 1e-10
#: Vertices per padded row (long rings are split into rows of at most this many edges).
_ROW = 48
#: Element budget per dense block (keeps the temporaries in cache and memory bounded).
_BLOCK = 1 << 15
#: Element budget per block of (individual, pair, breakpoint) in :func:`min_sync_distance`.
_DBLOCK = 1 << 15


class PreparedEdges(NamedTuple):
    """Edges regrouped for :func:`interior_length` (build with :func:`prepare_edges`).

    Attributes
    ----------
    vx, vy : ndarray, shape (n_rows, width + 1)
        Vertex coordinates of each row (a run of at most ``width = min(48, longest ring)``
        consecutive edges); row ``j`` holds edges
        ``(v[j, k], v[j, k + 1])``; padding repeats the last vertex (degenerate edges).
    row_group : ndarray of int, shape (n_rows,)
        Group (ring) of each row.
    bbox : ndarray, shape (n_groups, 4)
        ``xmin, ymin, xmax, ymax`` of each group.
    cullable : ndarray of bool, shape (n_groups,)
        Closed rings may be skipped for segments outside their box; open chains never are.
    scale : float
        Largest absolute edge coordinate.
    n_edges : int
        Number of input edges.
    """

    vx: np.ndarray
    vy: np.ndarray
    row_group: np.ndarray
    bbox: np.ndarray
    cullable: np.ndarray
    scale: float
    n_edges: int


def prepare_edges(edges: np.ndarray) -> PreparedEdges:
    """Group boundary edges into rings for :func:`interior_length`.

    Parameters
    ----------
    edges : array_like, shape (n_edges, 2, 2)
        ``edges[k, 0] -> edges[k, 1]``.  Together they must form closed curves (the boundary
        of a region: exteriors and holes, any orientation).  Edges listed ring after ring, in
        order, allow culling by ring; any other order is still correct, only slower.

    Returns
    -------
    PreparedEdges

    Raises
    ------
    ValueError
        If ``edges`` is not ``(n, 2, 2)`` or holds NaN or inf.
    """
    e = np.asarray(edges, dtype=float)
    if e.ndim != 3 or e.shape[1:] != (2, 2):
        raise ValueError(f"edges must have shape (n_edges, 2, 2), got {e.shape}")
    if not np.isfinite(e).all():
        raise ValueError("edges contain NaN or inf")
    n = len(e)
    if n == 0:
        z = np.zeros((0, _ROW + 1))
        return PreparedEdges(z, z, np.zeros(0, int), np.zeros((0, 4)), np.zeros(0, bool), 0.0, 0)
    # chains: maximal runs with edges[k, 1] == edges[k + 1, 0]
    brk = np.any(e[1:, 0] != e[:-1, 1], axis=1)
    starts = np.flatnonzero(np.concatenate(([True], brk)))
    ends = np.append(starts[1:], n)  # exclusive
    closed = np.all(e[starts, 0] == e[ends - 1, 1], axis=1)
    lengths = ends - starts
    chain = np.repeat(np.arange(len(starts)), lengths)
    # split every chain into rows of at most `width` edges
    width = int(min(_ROW, lengths.max()))
    pos = np.arange(n) - starts[chain]
    row_in_chain = pos // width
    rows_per_chain = (lengths + width - 1) // width
    row_offset = np.concatenate(([0], np.cumsum(rows_per_chain)[:-1]))
    row = row_offset[chain] + row_in_chain
    col = pos % width
    n_rows = int(rows_per_chain.sum())
    vx = np.empty((n_rows, width + 1))
    vy = np.empty((n_rows, width + 1))
    # fill with each row's last end point so padding edges are degenerate
    last = np.zeros(n_rows, dtype=int)
    np.maximum.at(last, row, np.arange(n))
    vx[:] = e[last, 1, 0][:, None]
    vy[:] = e[last, 1, 1][:, None]
    vx[row, col] = e[:, 0, 0]
    vy[row, col] = e[:, 0, 1]
    vx[row, col + 1] = e[:, 1, 0]  # inside a chain, an edge's end is the next one's start
    vy[row, col + 1] = e[:, 1, 1]
    row_group = np.repeat(np.arange(len(starts)), rows_per_chain)
    pts = e.reshape(n, 4)
    bbox = np.column_stack(
        [
            np.minimum.reduceat(np.minimum(pts[:, 0], pts[:, 2]), starts),
            np.minimum.reduceat(np.minimum(pts[:, 1], pts[:, 3]), starts),
            np.maximum.reduceat(np.maximum(pts[:, 0], pts[:, 2]), starts),
            np.maximum.reduceat(np.maximum(pts[:, 1], pts[:, 3]), starts),
        ]
    )
    scale = float(np.abs(e).max())
    return PreparedEdges(vx, vy, row_group, bbox, closed, scale, n)


def _as_segments(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"p must have shape (n_segments, 2), got {p.shape}")
    if q.shape != p.shape:
        raise ValueError(f"q must have the shape of p {p.shape}, got {q.shape}")
    if not (np.isfinite(p).all() and np.isfinite(q).all()):
        raise ValueError("segment end points contain NaN or inf")
    return p, q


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
        rounding (vertices within ``1e-10 * scale`` of a segment's line are treated as on it,
        and results below that are reported as 0).

    Raises
    ------
    ValueError
        On shape mismatch or non-finite input.
    """
    p, q = _as_segments(p, q)
    pe = edges if isinstance(edges, PreparedEdges) else prepare_edges(edges)
    n_seg = len(p)
    out = np.zeros(n_seg)
    if n_seg == 0 or pe.n_edges == 0:
        return out
    scale = max(pe.scale, float(np.abs(p).max()), float(np.abs(q).max()))
    eps = _RTOL * scale
    seg = _Segments(p, q, eps)
    n_groups = len(pe.bbox)
    box = pe.bbox
    step = max(1, (_BLOCK * 16) // max(n_groups, 1))
    pairs_s: list[np.ndarray] = []
    pairs_g: list[np.ndarray] = []
    for s0 in range(0, n_seg, step):
        sl = slice(s0, min(n_seg, s0 + step))
        hit = (
            (seg.lo_x[sl, None] <= box[None, :, 2])
            & (seg.hi_x[sl, None] >= box[None, :, 0])
            & (seg.lo_y[sl, None] <= box[None, :, 3])
            & (seg.hi_y[sl, None] >= box[None, :, 1])
            & seg.live[sl, None]
        )
        sg, gg = np.divmod(np.flatnonzero(hit), n_groups)
        sg += s0
        keep = _segment_meets_box(seg, sg, box.take(gg, axis=0), eps) | ~pe.cullable[gg]
        pairs_s.append(sg[keep])
        pairs_g.append(gg[keep])
    sg = np.concatenate(pairs_s)
    gg = np.concatenate(pairs_g)
    if not pe.cullable.all():  # open chains are never culled
        so, go = np.nonzero(seg.live[:, None] & ~pe.cullable[None, :])
        sg, gg = np.unique(np.stack([np.concatenate([sg, so]), np.concatenate([gg, go])]), axis=1)
    if len(sg) == 0:
        return out
    if len(pe.vx) != n_groups:  # expand (segment, group) pairs to (segment, row) pairs
        first = np.searchsorted(pe.row_group, np.arange(n_groups))
        count = np.bincount(pe.row_group, minlength=n_groups)[gg]
        rp = np.repeat(first[gg] - np.cumsum(count) + count, count) + np.arange(count.sum())
        sg = np.repeat(sg, count)
    else:
        rp = gg
    out = _pairs_length(sg, rp, seg, pe, n_seg) * seg.length
    out[out <= eps] = 0.0
    return out


class _Segments:
    """Per-segment quantities used by :func:`interior_length` (structure of arrays)."""

    def __init__(self, p: np.ndarray, q: np.ndarray, eps: float) -> None:
        self.px, self.py = p[:, 0].copy(), p[:, 1].copy()
        self.dx, self.dy = q[:, 0] - p[:, 0], q[:, 1] - p[:, 1]
        dd = self.dx * self.dx + self.dy * self.dy
        self.length = np.sqrt(dd)
        self.live = self.length > eps
        with np.errstate(divide="ignore"):
            self.inv_dd = np.where(self.live, 1.0 / dd, 0.0)
        self.c0 = self.dx * self.py - self.dy * self.px
        self.tol = eps * self.length
        self.lo_x = np.minimum(p[:, 0], q[:, 0]) - eps
        self.hi_x = np.maximum(p[:, 0], q[:, 0]) + eps
        self.lo_y = np.minimum(p[:, 1], q[:, 1]) - eps
        self.hi_y = np.maximum(p[:, 1], q[:, 1]) + eps

    def param(self, s: np.ndarray, vx: np.ndarray, vy: np.ndarray) -> np.ndarray:
        """Parameter ``t`` of the projection of points ``v`` onto lines ``s``."""
        return (
            (vx - self.px.take(s)) * self.dx.take(s) + (vy - self.py.take(s)) * self.dy.take(s)
        ) * self.inv_dd.take(s)


def _segment_meets_box(seg: _Segments, s: np.ndarray, box: np.ndarray, eps: float) -> np.ndarray:
    """Whether segments ``s`` (t in [0, 1]) meet boxes grown by ``eps`` (slab test)."""
    t_in = np.zeros(len(s))
    t_out = np.ones(len(s))
    for pa, da, k in ((seg.px, seg.dx, 0), (seg.py, seg.dy, 1)):
        pk = pa.take(s)
        dk = da.take(s)
        # a zero direction component gives +-huge (or 0 on the slab edge): never NaN
        inv = 1.0 / np.where(dk == 0, 1e-300, dk)
        with np.errstate(over="ignore"):
            t0 = (box[:, k] - eps - pk) * inv
            t1 = (box[:, k + 2] + eps - pk) * inv
        np.maximum(t_in, np.minimum(t0, t1), out=t_in)
        np.minimum(t_out, np.maximum(t0, t1), out=t_out)
    return t_in <= t_out


def _pairs_length(
    sp: np.ndarray, rp: np.ndarray, seg: _Segments, pe: PreparedEdges, n_seg: int
) -> np.ndarray:
    """Fraction of each segment inside the region, from its (segment, row) pairs.

    ``sp`` must be non-decreasing (pairs grouped by segment).
    """
    width = pe.vx.shape[1]
    per = max(1, _BLOCK // width)
    found_s: list[np.ndarray] = []
    found_t: list[np.ndarray] = []
    found_l: list[np.ndarray | None] = []
    found_r: list[np.ndarray | None] = []
    overlap = np.zeros(n_seg)
    any_on = False
    for k0 in range(0, len(sp), per):
        s = sp[k0 : k0 + per]
        r = rp[k0 : k0 + per]
        vx = pe.vx.take(r, axis=0)
        vy = pe.vy.take(r, axis=0)
        # |d| * signed distance of each vertex to the segment's line
        c = vy * seg.dx.take(s)[:, None]
        c -= vx * seg.dy.take(s)[:, None]
        c -= seg.c0.take(s)[:, None]
        tol = seg.tol.take(s)[:, None]
        above_l = c > tol  # on-line vertices count as below: the line shifted to its left
        above_r = c >= -tol  # on-line vertices count as above: shifted to its right
        on = above_r ^ above_l
        chunk_on = bool(on.any())
        if chunk_on:
            any_on = True
            x_l = above_l[:, 1:] != above_l[:, :-1]
            x_r = above_r[:, 1:] != above_r[:, :-1]
            f = np.flatnonzero(x_l | x_r)
            col = np.flatnonzero(on[:, 1:] & on[:, :-1])  # edges lying on the line
            if len(col):
                ic = col // (width - 1)
                va = col + ic
                sc = s.take(ic)
                ta = seg.param(sc, vx.ravel().take(va), vy.ravel().take(va))
                tb = seg.param(sc, vx.ravel().take(va + 1), vy.ravel().take(va + 1))
                ov = np.clip(np.maximum(ta, tb), 0, 1) - np.clip(np.minimum(ta, tb), 0, 1)
                overlap += np.bincount(sc, weights=ov, minlength=n_seg)
        else:
            f = np.flatnonzero(above_l[:, 1:] != above_l[:, :-1])
        if len(f) == 0:
            continue
        i = f // (width - 1)
        va = f + i  # flat index of the edge's first vertex in the (pairs, width) block
        si = s.take(i)
        cf = c.ravel()
        ca = cf.take(va)
        cb = cf.take(va + 1)
        ta = seg.param(si, vx.ravel().take(va), vy.ravel().take(va))
        tb = seg.param(si, vx.ravel().take(va + 1), vy.ravel().take(va + 1))
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ca * tb - cb * ta) / (ca - cb)
        if chunk_on:  # snap on-line vertices: use their own parameter
            onf = on.ravel()
            t = np.where(onf.take(va), ta, np.where(onf.take(va + 1), tb, t))
            found_l.append(x_l.ravel().take(f))
            found_r.append(x_r.ravel().take(f))
        else:
            found_l.append(None)
            found_r.append(None)
        found_s.append(si)
        found_t.append(t)
    if not found_s:
        return np.zeros(n_seg)
    s = np.concatenate(found_s)
    c = np.clip(np.concatenate(found_t), 0.0, 1.0)
    order = np.argsort(s + 1j * c)  # lexicographic: by segment, then parameter
    s = s[order]
    c = c[order]
    if not any_on:  # both shifted lines see the same crossings and there is no overlap
        return _alternating_sum(s, c, None, n_seg)
    total = -overlap
    for flags in (found_l, found_r):
        f = np.concatenate(
            [np.ones(len(t), bool) if x is None else x for x, t in zip(flags, found_t, strict=True)]
        )[order]
        total += _alternating_sum(s, c, f, n_seg)
    return np.maximum(total, 0.0) * 0.5


def _alternating_sum(
    s: np.ndarray, c: np.ndarray, flag: np.ndarray | None, n_seg: int
) -> np.ndarray:
    """``-c1 + c2 - c3 + c4 ...`` per segment over sorted entries (those with ``flag``)."""
    if flag is not None:
        s = s[flag]
        c = c[flag]
    count = np.bincount(s, minlength=n_seg)
    first = np.cumsum(count) - count
    odd = (np.arange(len(s)) - first.take(s)) & 1
    return np.maximum(np.bincount(s, weights=np.where(odd, c, -c), minlength=n_seg), 0.0)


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
    seg_len = np.hypot(seg[..., 0], seg[..., 1])
    times = np.concatenate([np.zeros((n, n_rob, 1)), np.cumsum(seg_len, axis=2)], axis=2)
    ia, ib = np.triu_indices(n_rob, 1)
    out = np.empty(n)
    per = max(1, _DBLOCK // (len(ia) * 2 * k))
    for n0 in range(0, n, per):
        sl = slice(n0, n0 + per)
        out[sl] = _pair_min(x[sl], seg[sl], seg_len[sl], times[sl], ia, ib)
    return out


def _pair_min(x, seg, seg_len, times, ia, ib) -> np.ndarray:
    """Minimum distance for one block of individuals (see :func:`min_sync_distance`)."""
    n, n_rob, k = times.shape
    # per robot and leg: start point, start time and velocity; leg k - 1 is the wait at
    # the target (velocity 0), so the leg index at any time is "breakpoints passed - 1"
    vel = np.zeros((n, n_rob, k, 2))
    np.divide(seg, seg_len[..., None], out=vel[:, :, :-1], where=seg_len[..., None] > 0)
    sx, sy = x[..., 0].ravel(), x[..., 1].ravel()
    vx, vy = vel[..., 0].ravel(), vel[..., 1].ravel()
    t0 = times.ravel()
    both = np.concatenate([times[:, ia], times[:, ib]], axis=2)  # (n, P, 2K)
    order = np.argsort(both, axis=2, kind="stable")
    tau = np.take_along_axis(both, order, axis=2)
    from_a = order < k
    row = np.arange(n)[:, None] * n_rob
    leg_a = np.cumsum(from_a, axis=2)
    leg_a += ((row + ia) * k - 1)[..., None]
    leg_b = np.cumsum(~from_a, axis=2)
    np.maximum(leg_b, 1, out=leg_b)
    leg_b += ((row + ib) * k - 1)[..., None]
    dt = tau - t0.take(leg_a)
    ex = sx.take(leg_a) + dt * vx.take(leg_a)
    ey = sy.take(leg_a) + dt * vy.take(leg_a)
    dt = tau - t0.take(leg_b)
    ex -= sx.take(leg_b) + dt * vx.take(leg_b)
    ey -= sy.take(leg_b) + dt * vy.take(leg_b)
    # relative position is linear on each interval: closest point of segment e0 -> e1
    x0, y0 = ex[..., :-1], ey[..., :-1]
    ux, uy = ex[..., 1:] - x0, ey[..., 1:] - y0
    uu = ux * ux + uy * uy
    s = -(x0 * ux + y0 * uy)
    np.divide(s, uu, out=s, where=uu > 0)
    s[uu <= 0] = 0.0
    np.clip(s, 0.0, 1.0, out=s)
    x0 = x0 + s * ux
    y0 = y0 + s * uy
    d2 = x0 * x0 + y0 * y0
    return np.sqrt(d2.reshape(n, -1).min(axis=1))
