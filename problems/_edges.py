"""Preparation of boundary edges for :func:`problems.geometry.interior_length`.

The edges are split into *groups*: maximal chains of consecutive edges (``edges[k, 1] ==
edges[k + 1, 0]``); a chain that ends where it starts is a closed ring.  Two layouts are built:

* convex rings that are isolated (no other ring inside them, not inside another ring) get a
  counter-clockwise vertex list and their cumulative edge angles, so that a segment's line can
  be clipped against them by binary search (``O(log n)`` per ring);
* all other groups are cut into padded rows of at most 48 consecutive edges for the dense
  even-odd crossing pass.

Everything is numpy; the preparation is done once per edge set (the problem caches it).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["PreparedEdges", "prepare_edges"]

#: Edges per padded row of the dense pass.
ROW = 48
#: Spacing of the per-ring angle keys in :attr:`PreparedEdges.ang` (any value > 2 pi).
ANGLE_STRIDE = 8.0


class PreparedEdges(NamedTuple):
    """Edges regrouped for :func:`problems.geometry.interior_length` (see :func:`prepare_edges`).

    Attributes
    ----------
    bbox : ndarray, shape (n_groups, 4)
        ``xmin, ymin, xmax, ymax`` of each group.
    cullable : ndarray of bool, shape (n_groups,)
        Closed rings may be skipped for segments that miss their box; open chains never are.
    convex : ndarray of int, shape (n_groups,)
        Index of the group among the convex rings (``cx``, ``cy``...), or -1.
    vx, vy : ndarray, shape (n_rows, width + 1)
        Rows of the dense pass (non-convex groups): row ``j`` holds the edges
        ``(v[j, k], v[j, k + 1])``; padding repeats the row's last vertex (degenerate edges).
    row_group : ndarray of int, shape (n_rows,)
        Group of each row (non-decreasing).
    cx, cy : ndarray, shape (n_convex, max_vertices)
        Counter-clockwise vertices of each convex ring (edge ``k`` runs from vertex ``k`` to
        ``k + 1`` modulo ``nv``).
    nv : ndarray of int, shape (n_convex,)
        Vertex count of each convex ring.
    ang : ndarray, shape (sum(nv),)
        Sorted keys ``ANGLE_STRIDE * ring + angle of edge k relative to edge 0`` (in
        ``[0, 2 pi)``, non-decreasing along a convex ring).
    ang_start : ndarray of int, shape (n_convex,)
        Offset of each ring in ``ang``.
    theta0 : ndarray, shape (n_convex,)
        Absolute angle of edge 0 of each convex ring.
    scale : float
        Largest absolute edge coordinate.
    n_edges : int
        Number of input edges.
    """

    bbox: np.ndarray
    cullable: np.ndarray
    convex: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    row_group: np.ndarray
    cx: np.ndarray
    cy: np.ndarray
    nv: np.ndarray
    ang: np.ndarray
    ang_start: np.ndarray
    theta0: np.ndarray
    scale: float
    n_edges: int


def prepare_edges(edges: np.ndarray) -> PreparedEdges:
    """Group boundary edges into rings for :func:`problems.geometry.interior_length`.

    Parameters
    ----------
    edges : array_like, shape (n_edges, 2, 2)
        ``edges[k, 0] -> edges[k, 1]``.  Together they must form closed curves (the boundary
        of a region: exteriors and holes, any orientation).  Edges listed ring after ring, in
        order, enable culling and the convex fast path; any other order is still correct,
        only slower.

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
    e = e[np.any(e[:, 0] != e[:, 1], axis=1)]  # zero-length edges change nothing
    n = len(e)
    if n == 0:
        zf, zi = np.zeros((0, 2)), np.zeros(0, dtype=np.intp)
        return PreparedEdges(np.zeros((0, 4)), np.zeros(0, bool), zi, zf, zf, zi, zf, zf,
                             zi, zf, zi, np.zeros(0), 0.0, 0)
    brk = np.any(e[1:, 0] != e[:-1, 1], axis=1)
    starts = np.flatnonzero(np.concatenate(([True], brk)))
    ends = np.append(starts[1:], n)
    lengths = ends - starts
    closed = np.all(e[starts, 0] == e[ends - 1, 1], axis=1) & (lengths >= 3)
    group = np.repeat(np.arange(len(starts)), lengths)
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
    fast, orient = _isolated_convex(e, starts, ends, group, closed)
    convex = np.full(len(starts), -1, dtype=np.intp)
    convex[fast] = np.arange(fast.sum())
    slow_edges = ~fast[group]
    vx, vy, row_group = _rows(e[slow_edges], group[slow_edges])
    cx, cy, nv, ang, ang_start, theta0 = _convex_tables(e, starts, lengths, fast, orient)
    return PreparedEdges(bbox, closed, convex, vx, vy, row_group, cx, cy, nv, ang, ang_start,
                         theta0, scale, n)


def _isolated_convex(e, starts, ends, group, closed) -> tuple[np.ndarray, np.ndarray]:
    """Closed rings that are convex and neither contain nor lie inside another ring."""
    n_groups = len(starts)
    a, b = e[:, 0], e[:, 1]
    u = b - a
    nxt = np.arange(len(e)) + 1
    nxt[ends - 1] = starts
    area = np.add.reduceat(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], starts)
    orient = np.where(area >= 0, 1.0, -1.0)
    cross = (u[:, 0] * u[nxt, 1] - u[:, 1] * u[nxt, 0]) * orient[group]
    dot = np.einsum("ij,ij->i", u, u[nxt])
    turn = np.arctan2(cross, dot)
    norm = np.hypot(u[:, 0], u[:, 1]) * np.hypot(u[nxt, 0], u[nxt, 1])
    ok_turn = cross >= -1e-12 * norm
    total = np.add.reduceat(np.maximum(turn, 0.0), starts)
    convex = (
        closed
        & (np.minimum.reduceat(ok_turn.astype(np.int8), starts) == 1)
        & (np.abs(total - 2 * np.pi) < 1e-6)
        & (area != 0)
    )
    if not convex.any() or n_groups == 1:
        return convex, orient
    # nesting: a point inside each group (vertex mean; interior for convex rings)
    cnt = np.bincount(group, minlength=n_groups)
    mx = np.bincount(group, weights=a[:, 0], minlength=n_groups) / cnt
    my = np.bincount(group, weights=a[:, 1], minlength=n_groups) / cnt
    cand = np.flatnonzero(convex)
    # candidate points against all rings, and all points against candidate rings
    inside_of = _inside_groups(mx[cand], my[cand], e, starts, n_groups)  # (n_cand, n_groups)
    inside_of[np.arange(len(cand)), cand] = False
    cand_edges = np.isin(group, cand)
    contains = _inside_groups(mx, my, e[cand_edges], None, None, group[cand_edges])
    contains = contains[:, cand]  # (n_groups, n_cand)
    contains[cand, np.arange(len(cand))] = False
    keep = ~inside_of.any(axis=1) & ~contains.any(axis=0)
    convex[cand[~keep]] = False
    return convex, orient


def _inside_groups(px, py, e, starts, n_groups, group=None) -> np.ndarray:
    """Even-odd inside test of points against each group of edges: (n_points, n_groups)."""
    a, b = e[:, 0], e[:, 1]
    straddle = (a[None, :, 1] > py[:, None]) != (b[None, :, 1] > py[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = a[None, :, 0] + (py[:, None] - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / (
            b[None, :, 1] - a[None, :, 1]
        )
    hits = (straddle & (xc > px[:, None])).astype(np.int64)
    if group is None:
        counts = np.add.reduceat(hits, starts, axis=1)
    else:
        n_groups = int(group.max()) + 1
        counts = np.zeros((len(px), n_groups), dtype=np.int64)
        np.add.at(counts.T, group, hits.T)
    return (counts % 2) == 1


def _rows(e: np.ndarray, group: np.ndarray):
    """Padded rows of at most ``ROW`` consecutive edges (never spanning a chain break)."""
    n = len(e)
    if n == 0:
        return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0, dtype=np.intp)
    brk = np.any(e[1:, 0] != e[:-1, 1], axis=1) | (group[1:] != group[:-1])
    starts = np.flatnonzero(np.concatenate(([True], brk)))
    lengths = np.diff(np.append(starts, n))
    chain = np.repeat(np.arange(len(starts)), lengths)
    width = int(min(ROW, lengths.max()))
    pos = np.arange(n) - starts[chain]
    rows_per_chain = (lengths + width - 1) // width
    row_offset = np.concatenate(([0], np.cumsum(rows_per_chain)[:-1]))
    row = row_offset[chain] + pos // width
    col = pos % width
    n_rows = int(rows_per_chain.sum())
    last = np.zeros(n_rows, dtype=np.intp)
    np.maximum.at(last, row, np.arange(n))
    vx = np.repeat(e[last, 1, 0][:, None], width + 1, axis=1)
    vy = np.repeat(e[last, 1, 1][:, None], width + 1, axis=1)
    vx[row, col] = e[:, 0, 0]
    vy[row, col] = e[:, 0, 1]
    vx[row, col + 1] = e[:, 1, 0]  # inside a chain an edge's end is the next edge's start
    vy[row, col + 1] = e[:, 1, 1]
    row_group = group[starts][np.repeat(np.arange(len(starts)), rows_per_chain)]
    return vx, vy, row_group


def _convex_tables(e, starts, lengths, fast, orient):
    """Counter-clockwise vertices and cumulative edge angles of the fast convex rings."""
    idx = np.flatnonzero(fast)
    nv = lengths[idx]
    n_f = len(idx)
    if n_f == 0:
        zf, zi = np.zeros((0, 1)), np.zeros(0, dtype=np.intp)
        return zf, zf, zi, np.zeros(0), zi, np.zeros(0)
    wmax = int(nv.max())
    ring = np.repeat(np.arange(n_f), nv)
    ang_start = np.concatenate(([0], np.cumsum(nv)[:-1]))
    pos = np.arange(nv.sum()) - ang_start[ring]
    src_pos = np.where(orient[idx][ring] > 0, pos, nv[ring] - 1 - pos)
    # counter-clockwise vertex k: edge start (CCW ring) or, reversed, an edge end
    src = starts[idx][ring] + src_pos
    vtx = np.where((orient[idx][ring] > 0)[:, None], e[src, 0], e[src, 1])
    cx = np.zeros((n_f, wmax))
    cy = np.zeros((n_f, wmax))
    cx[ring, pos] = vtx[:, 0]
    cy[ring, pos] = vtx[:, 1]
    nxt = np.where(pos + 1 < nv[ring], np.arange(len(pos)) + 1, ang_start[ring])
    ux = vtx[nxt, 0] - vtx[:, 0]
    uy = vtx[nxt, 1] - vtx[:, 1]
    theta = np.arctan2(uy, ux)
    turn = np.mod(theta[nxt] - theta, 2 * np.pi)
    turn = np.where(turn > 1.5 * np.pi, 0.0, turn)  # tiny negative turns (collinear) -> 0
    rel = np.cumsum(turn) - turn  # exclusive cumulative sum ...
    rel -= rel[ang_start][ring]  # ... restarted at every ring
    rel = np.minimum(rel, np.nextafter(2 * np.pi, 0))
    ang = ANGLE_STRIDE * ring + rel
    theta0 = theta[ang_start]
    return cx, cy, nv, ang, ang_start, theta0
