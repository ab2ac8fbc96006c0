"""Preparation of boundary edges for :func:`problems.geometry.interior_length`.

The edges are split into *groups*: maximal chains of consecutive edges (``edges[k, 1] ==
edges[k + 1, 0]``); a chain that ends where it starts is a closed ring, which a segment that
misses its bounding box may skip.  Chains are cut into padded rows of at most 48 consecutive
edges for the dense crossing pass.  Done once per edge set (the problem caches it).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["PreparedEdges", "prepare_edges"]

#: Edges per padded row of the dense pass.
ROW = 48


class PreparedEdges(NamedTuple):
    """Edges regrouped for :func:`problems.geometry.interior_length` (see :func:`prepare_edges`).

    Attributes
    ----------
    bbox : ndarray, shape (n_groups, 4)
        ``xmin, ymin, xmax, ymax`` of each group.
    cullable : ndarray of bool, shape (n_groups,)
        Closed rings may be skipped for segments that miss their box; open chains never are.
    vx, vy : ndarray, shape (n_rows, width + 1)
        Row ``j`` holds the edges ``(v[j, k], v[j, k + 1])`` (``width = min(48, longest
        chain)``); padding repeats the row's last vertex (degenerate edges).
    vc : ndarray of complex, shape (n_rows, width + 1)
        ``vx + 1j * vy``.
    row_group : ndarray of int, shape (n_rows,)
        Group of each row (non-decreasing).
    scale : float
        Largest absolute edge coordinate.
    n_edges : int
        Number of non-degenerate input edges.
    ends : ndarray, shape (n_rows * (width + 1), 6)
        Row ``g``: ``(x, y)`` of flat vertex ``g`` (of ``vx.ravel()``, ``vy.ravel()``), of
        vertex ``g + 1``, and their difference (one ``take`` per edge).
    lines : ndarray, shape (n_rows, 3, width + 1)
        ``(vy, -vx, -1)`` per row: ``(nx, ny, nc) @ lines[j]`` is ``nx vy - ny vx - nc`` for
        every vertex of row ``j`` (one matrix product per row in the dense pass).
    """

    bbox: np.ndarray
    cullable: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    vc: np.ndarray
    row_group: np.ndarray
    scale: float
    n_edges: int
    ends: np.ndarray
    lines: np.ndarray


def prepare_edges(edges: np.ndarray) -> PreparedEdges:
    """Group boundary edges into rings for :func:`problems.geometry.interior_length`.

    Parameters
    ----------
    edges : array_like, shape (n_edges, 2, 2)
        ``edges[k, 0] -> edges[k, 1]``.  Together they must form closed curves (the boundary
        of a region: exteriors and holes, any orientation).  Edges listed ring after ring, in
        order, let whole rings be skipped; any other order is still correct, only slower.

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
        z = np.zeros((0, 2))
        return PreparedEdges(
            np.zeros((0, 4)),
            np.zeros(0, bool),
            z,
            z,
            z.astype(complex),
            np.zeros(0, np.intp),
            0.0,
            0,
            np.zeros((0, 6)),
            np.zeros((0, 3, 2)),
        )
    brk = np.any(e[1:, 0] != e[:-1, 1], axis=1)
    starts = np.flatnonzero(np.concatenate(([True], brk)))
    ends = np.append(starts[1:], n)
    closed = np.all(e[starts, 0] == e[ends - 1, 1], axis=1)
    group = np.repeat(np.arange(len(starts)), ends - starts)
    pts = e.reshape(n, 4)
    bbox = np.column_stack(
        [
            np.minimum.reduceat(np.minimum(pts[:, 0], pts[:, 2]), starts),
            np.minimum.reduceat(np.minimum(pts[:, 1], pts[:, 3]), starts),
            np.maximum.reduceat(np.maximum(pts[:, 0], pts[:, 2]), starts),
            np.maximum.reduceat(np.maximum(pts[:, 1], pts[:, 3]), starts),
        ]
    )
    vx, vy, row_group = _rows(e, group)
    vc = vx + 1j * vy
    lines = np.stack([vy, -vx, np.full_like(vx, -1.0)], axis=1)
    scale = float(np.abs(e).max())
    return PreparedEdges(bbox, closed, vx, vy, vc, row_group, scale, n, _ends(vx, vy), lines)


def _ends(vx: np.ndarray, vy: np.ndarray) -> np.ndarray:
    """:attr:`PreparedEdges.ends` of the padded rows ``vx``, ``vy``."""
    pvx, pvy = vx.ravel(), vy.ravel()
    ends = np.empty((len(pvx), 6))
    ends[:, 0] = pvx
    ends[:, 1] = pvy
    ends[:-1, 2] = pvx[1:]
    ends[:-1, 3] = pvy[1:]
    ends[-1, 2:4] = ends[-1, :2]
    np.subtract(ends[:, 2:4], ends[:, :2], out=ends[:, 4:])
    return ends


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
