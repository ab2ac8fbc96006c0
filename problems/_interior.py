"""Length of segments inside the open interior of a polygonal region (even-odd rule).

See the module docstring of :mod:`problems.geometry` for the method: rings whose bounding box
a segment misses are skipped; for the others, a dense pass classifies every vertex by the side
of the segment's line, and the sorted crossing parameters give the length by an alternating
sum.
"""

from __future__ import annotations

import numpy as np

from ._edges import PreparedEdges, prepare_edges

__all__ = ["interior_length"]

#: Relative tolerance: a vertex closer than ``RTOL * scale`` to a segment's line is on it
#: (``scale`` = largest absolute coordinate of the input); results below it are 0.
RTOL = 1e-10
#: Element budget per dense block (keeps the temporaries small and memory bounded).
BLOCK = 1 << 15
#: Segments per chunk.
SEGMENTS = 8192
#: Up to this many (segment, ring) box tests per chunk are done densely; beyond, by sorting.
DENSE_PAIRS = 1 << 18


def _as_segments(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Checked end points and their largest absolute coordinate (0 without segments)."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"p must have shape (n_segments, 2), got {p.shape}")
    if q.shape != p.shape:
        raise ValueError(f"q must have the shape of p {p.shape}, got {q.shape}")
    scale = max(float(np.abs(p).max()), float(np.abs(q).max())) if len(p) else 0.0
    if not np.isfinite(scale):  # the maximum propagates NaN and inf
        raise ValueError("segment end points contain NaN or inf")
    return p, q, scale


def interior_length(p: np.ndarray, q: np.ndarray, edges: np.ndarray | PreparedEdges) -> np.ndarray:
    """Length of each segment inside the open interior (see :func:`problems.geometry`)."""
    p, q, scale = _as_segments(p, q)
    return interior_of(p[:, 0], p[:, 1], q[:, 0], q[:, 1], edges, scale)


def interior_of(px, py, qx, qy, edges, scale: float, steps=None) -> np.ndarray:
    """:func:`interior_length` of checked segments given by coordinate arrays ``(n,)``.

    ``scale`` is their largest absolute coordinate; ``steps``, if given, their ``(dx, dy,
    length)`` (``q - p`` and ``sqrt(dx^2 + dy^2)``), as the problem shares them.
    """
    pe = edges if isinstance(edges, PreparedEdges) else prepare_edges(edges)
    n_seg = len(px)
    if n_seg == 0 or pe.n_edges == 0:
        return np.zeros(n_seg)
    eps = RTOL * max(pe.scale, scale)
    cols = (px, py, qx, qy) + (() if steps is None else tuple(steps))
    # chunks of segments keep every temporary small (cache-resident, no fresh mmap pages)
    n_groups = max(len(pe.bbox), 1)
    step = SEGMENTS if SEGMENTS * n_groups > DENSE_PAIRS else max(1, BLOCK * 4 // n_groups)
    step = min(step, 1 << 16)  # chunk-local segment numbers fit in uint16 (see _pairs_length)
    if n_seg <= step:
        return _chunk_length(cols, pe, eps)
    out = np.empty(n_seg)
    for s0 in range(0, n_seg, step):
        out[s0 : s0 + step] = _chunk_length([c[s0 : s0 + step] for c in cols], pe, eps)
    return out


def _chunk_length(cols, pe: PreparedEdges, eps: float) -> np.ndarray:
    seg = _Segments(*cols, eps=eps)
    n_seg = len(seg.px)
    sg, gg = _candidate_pairs(seg, pe)
    if len(sg) == 0:
        return np.zeros(n_seg)
    n_groups = len(pe.bbox)
    if len(pe.row_group) == n_groups:  # one row per group
        sp, rp = sg, gg
    else:  # expand (segment, group) pairs to (segment, row) pairs
        first = np.searchsorted(pe.row_group, np.arange(n_groups))
        count = np.bincount(pe.row_group, minlength=n_groups).take(gg)
        rp = np.repeat(first.take(gg) - np.cumsum(count) + count, count) + np.arange(count.sum())
        sp = np.repeat(sg, count)
    out = _pairs_length(sp, rp, seg, pe, n_seg)
    out *= seg.length
    out[out <= eps] = 0.0
    return out


def _dense_pairs(seg: _Segments, box: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(segment, group) pairs whose bounding boxes overlap, by one dense comparison (ordered
    by group)."""
    side = np.ascontiguousarray(box.T)[:, :, None]  # xmin, ymin, xmax, ymax: (G, 1) each
    hit = seg.lo_x <= side[2]
    hit &= seg.hi_x >= side[0]
    hit &= seg.lo_y <= side[3]
    hit &= seg.hi_y >= side[1]
    hit &= seg.live
    gg, sg = np.divmod(np.flatnonzero(hit), len(seg.lo_x))
    return sg, gg


def _line_meets_box(nx, ny, nc, x0, y0, x1, y1) -> np.ndarray:
    """Whether the lines ``nx y - ny x = nc`` (:class:`_Segments`) pass within ``2 eps`` of the
    boxes ``[x0, x1] x [y0, y1]``: not all four corners beyond that on one side.

    A ring whose box a segment's bounding box overlaps but its line misses has every vertex on
    one side of the line: no crossing.
    """
    a0 = nx * y0
    a1 = nx * y1
    b0 = ny * x0
    b1 = ny * x1
    hi = np.maximum(a0, a1)
    hi -= np.minimum(b0, b1)
    hi -= nc
    lo = np.minimum(a0, a1, out=a0)
    lo -= np.maximum(b0, b1, out=b0)
    lo -= nc
    out = lo <= 2.0
    out &= hi >= -2.0
    return out


def _box_pairs(seg: _Segments, box: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(segment, group) pairs whose bounding boxes overlap (closed boxes), by sorting.

    Per axis, the rings sorted by their low side; a segment's candidates on that axis are one
    contiguous run of that order (low side within [segment low - widest ring, segment high]);
    each segment takes the axis with the shorter run, so rings far from a segment cost nothing
    (a warehouse of shelves).
    """
    live = seg.live
    runs = []
    for k, (low, high) in enumerate(((seg.lo_x, seg.hi_x), (seg.lo_y, seg.hi_y))):
        order = np.argsort(box[:, k], kind="stable")
        key = box[order, k]
        widest = float((box[:, k + 2] - box[:, k]).max())
        start = np.searchsorted(key, low - widest, side="left")
        end = np.searchsorted(key, high, side="right")
        runs.append((order, start, np.where(live, end - start, 0)))
    (order_x, start_x, count_x), (order_y, start_y, count_y) = runs
    use_y = count_y < count_x
    start = np.where(use_y, start_y, start_x)
    count = np.where(use_y, count_y, count_x)
    sg = np.repeat(np.arange(len(count)), count)
    pos = np.arange(len(sg)) - np.repeat(np.cumsum(count) - count, count) + start.take(sg)
    gg = np.where(use_y.take(sg), order_y.take(pos), order_x.take(pos))
    hit = (
        (seg.lo_x.take(sg) <= box[gg, 2])
        & (seg.hi_x.take(sg) >= box[gg, 0])
        & (seg.lo_y.take(sg) <= box[gg, 3])
        & (seg.hi_y.take(sg) >= box[gg, 1])
    )
    return sg[hit], gg[hit]


def _candidate_pairs(seg: _Segments, pe: PreparedEdges) -> tuple[np.ndarray, np.ndarray]:
    """(segment, group) pairs whose segment's box and line meet the group's box (or open
    chains, never culled)."""
    box = pe.bbox
    if len(seg.lo_x) * len(box) <= DENSE_PAIRS:  # few: one dense comparison
        sg, gg = _dense_pairs(seg, box)
    else:
        sg, gg = _box_pairs(seg, box)
    corners = box.take(gg, axis=0).T
    keep = _line_meets_box(seg.nx.take(sg), seg.ny.take(sg), seg.nc.take(sg), *corners)
    keep |= ~pe.cullable.take(gg)
    sg, gg = sg[keep], gg[keep]
    if not pe.cullable.all():  # open chains are never culled
        so, go = np.nonzero(seg.live[:, None] & ~pe.cullable[None, :])
        sg, gg = np.unique(np.stack([np.concatenate([sg, so]), np.concatenate([gg, go])]), axis=1)
    return sg, gg


class _Segments:
    """Per-segment quantities used by :func:`interior_length` (structure of arrays), from the
    end point coordinates and, when known, ``dx, dy, length``.

    ``nx, ny, nc`` are the segment's direction and ``cross(d, p)`` divided by ``tol = |d| eps``:
    ``nx vy - ny vx - nc`` is a vertex's signed distance to the line in units of ``eps``, so the
    dense pass compares it with the scalars ``+-1``. ``table`` holds the columns that pass
    gathers, so one row ``take`` fetches them all: ``px, py, dx, dy, inv_dd, nx, ny, nc``.
    """

    def __init__(self, px, py, qx, qy, dx=None, dy=None, length=None, *, eps: float) -> None:
        self.px, self.py = px, py
        if dx is None:
            dx, dy = qx - px, qy - py
            length = np.sqrt(dx * dx + dy * dy)
        self.dx, self.dy, self.length = dx, dy, length
        self.live = length > eps
        with np.errstate(divide="ignore"):
            self.inv_dd = np.where(self.live, 1.0 / (length * length), 0.0)
            scale = np.where(self.live, 1.0 / (length * eps), 0.0)
        self.nx = self.dx * scale
        self.ny = self.dy * scale
        self.nc = self.nx * self.py
        self.nc -= self.ny * self.px
        cols = (self.px, self.py, self.dx, self.dy, self.inv_dd, self.nx, self.ny, self.nc)
        self.table = np.empty((len(px), len(cols)))
        for k, col in enumerate(cols):
            self.table[:, k] = col
        self.lo_x = np.minimum(px, qx) - eps
        self.hi_x = np.maximum(px, qx) + eps
        self.lo_y = np.minimum(py, qy) - eps
        self.hi_y = np.maximum(py, qy) + eps


def _params(rows: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Parameters ``t`` of the projections of both end points of edges ``ends`` (rows ``(ax, ay,
    bx, by)``) onto the lines of segments ``rows`` (rows of :attr:`_Segments.table`)."""
    px, py, dx, dy, inv = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 4]
    ta = ((ends[:, 0] - px) * dx + (ends[:, 1] - py) * dy) * inv
    tb = ((ends[:, 2] - px) * dx + (ends[:, 3] - py) * dy) * inv
    return ta, tb


def _pairs_length(
    sp: np.ndarray, rp: np.ndarray, seg: _Segments, pe: PreparedEdges, n_seg: int
) -> np.ndarray:
    """Fraction of each segment inside the region, from its (segment, row) pairs."""
    width = pe.vx.shape[1]
    per = max(1, BLOCK // width)
    found: list[tuple] = []  # per block: segments, parameters, left / right flags (or None)
    overlap = np.zeros(n_seg)
    ends = _edge_ends(pe)
    # flat index j of a block is an edge (j, j + 1) unless j ends a row
    edge = np.ones((min(per, len(sp)), width), bool)
    edge[:, -1] = False
    edge = edge.ravel()
    for k0 in range(0, len(sp), per):
        block = _block_crossings(sp[k0 : k0 + per], rp[k0 : k0 + per], seg, pe, ends, overlap, edge)
        if block is not None:
            found.append(block)
    if not found:
        return np.zeros(n_seg)
    s = np.concatenate([b[0] for b in found])
    c = np.concatenate([b[1] for b in found])
    np.minimum(np.maximum(c, 0.0, out=c), 1.0, out=c)  # clip to the segment
    # by segment, then parameter: by parameter, then a stable radix sort of the segment numbers
    # (chunk-local, < 2 ** 16); the order of equal parameters changes no sum
    order = np.argsort(c)
    order = order.take(np.argsort(s.take(order).astype(np.uint16), kind="stable"))
    s = s.take(order)
    c = c.take(order)
    # closed rings cross each shifted line an even number of times: every segment's run of
    # crossings then starts at an even position
    even = bool(pe.cullable.all())
    if all(b[2] is None for b in found):  # no on-line vertex: both shifted lines agree
        return _alternating_sum(s, c, None, n_seg, even)
    total = -overlap
    for k in (2, 3):  # the line shifted to the left, then to the right
        f = np.concatenate([np.ones(len(b[1]), bool) if b[k] is None else b[k] for b in found])
        total += _alternating_sum(s, c, f.take(order), n_seg, even)
    return np.maximum(total, 0.0) * 0.5


def _edge_ends(pe: PreparedEdges) -> np.ndarray:
    """Row ``g``: ``(x, y)`` of flat vertex ``g`` and of vertex ``g + 1``, and their difference
    (one take per edge)."""
    pvx, pvy = pe.vx.ravel(), pe.vy.ravel()
    ends = np.empty((len(pvx), 6))
    ends[:, 0] = pvx
    ends[:, 1] = pvy
    ends[:-1, 2] = pvx[1:]
    ends[:-1, 3] = pvy[1:]
    ends[-1, 2:4] = ends[-1, :2]
    np.subtract(ends[:, 2:4], ends[:, :2], out=ends[:, 4:])
    return ends


def _block_crossings(s, r, seg: _Segments, pe: PreparedEdges, ends: np.ndarray, overlap, edge):
    """Crossings of one block of (segment, row) pairs: ``(segments, t, left, right)`` or None.

    ``left`` / ``right`` flag which crossings each shifted line sees (None: all, no vertex on
    a line in this block). The length shared with collinear edges is added to ``overlap``.
    The block's vertices are compared flat, neighbour to neighbour; ``edge`` masks the pairs
    that straddle two rows.
    """
    width = pe.vx.shape[1]
    rows = seg.table.take(s, axis=0)
    # signed distance of each vertex to the segment's line, in units of eps: nx vy - ny vx - nc
    c = pe.vy.take(r, axis=0)
    c *= rows[:, 5:6]
    w = pe.vx.take(r, axis=0)
    w *= rows[:, 6:7]
    c -= w
    c -= rows[:, 7:8]
    al = (c > 1.0).ravel()  # above the line; on-line vertices count as below
    np.abs(c, out=w)
    chunk_on = bool(w.min() <= 1.0)  # some vertex within eps of its segment's line
    edge = edge[: len(al) - 1]
    if chunk_on:
        onf = (w <= 1.0).ravel()
        ar = al | onf  # ... or as above
        x_l = al[1:] != al[:-1]
        x_r = ar[1:] != ar[:-1]
        x = x_l | x_r
        x &= edge
        f = np.flatnonzero(x)
        _add_overlap(onf, edge, s, r, rows, ends, width, overlap)
    else:
        x = al[1:] != al[:-1]
        x &= edge
        f = np.flatnonzero(x)
    if len(f) == 0:
        return None
    i = f // width  # f: flat index of the edge's first vertex in the (pairs, width) block
    gv = r.take(i) * width + (f - i * width)  # ... and in pe.vx
    rc = rows.take(i, axis=0)
    ec = ends.take(gv, axis=0)
    if not chunk_on:  # every crossing edge has an end point at least eps on either side
        return s.take(i), _crossing(rc, ec), None, None
    with np.errstate(divide="ignore", invalid="ignore"):  # an edge ending on the line
        t = _crossing(rc, ec)
    # snap on-line vertices: use their own parameter
    ta, tb = _params(rc, ec)
    t = np.where(onf.take(f), ta, np.where(onf.take(f + 1), tb, t))
    return s.take(i), t, x_l.take(f), x_r.take(f)


def _crossing(rows: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Parameter ``t`` where the lines of segments ``rows`` meet edges ``ends`` (rows of
    :attr:`_Segments.table` and :func:`_edge_ends`): ``cross(a - p, e) / cross(d, e)``."""
    ax = ends[:, 0] - rows[:, 0]
    ay = ends[:, 1] - rows[:, 1]
    ex, ey = ends[:, 4], ends[:, 5]
    ax *= ey
    ay *= ex
    ax -= ay
    den = rows[:, 2] * ey
    den -= rows[:, 3] * ex
    ax /= den
    return ax


def _add_overlap(onf, edge, s, r, rows, ends, width, overlap) -> None:
    """Add to ``overlap`` the length each segment shares with edges lying on its line."""
    x = onf[1:] & onf[:-1]
    x &= edge
    col = np.flatnonzero(x)
    if len(col):
        ic = col // width
        gv = r.take(ic) * width + (col - ic * width)  # vertex index in pe.vx
        ta, tb = _params(rows.take(ic, axis=0), ends.take(gv, axis=0))
        ov = np.clip(np.maximum(ta, tb), 0, 1) - np.clip(np.minimum(ta, tb), 0, 1)
        overlap += np.bincount(s.take(ic), weights=ov, minlength=len(overlap))


def _alternating_sum(
    s: np.ndarray, c: np.ndarray, flag: np.ndarray | None, n_seg: int, even: bool = False
) -> np.ndarray:
    """``-c1 + c2 - c3 + c4 ...`` per segment over sorted entries (those with ``flag``).

    ``even``: every segment has an even number of entries, so the rank parity is the position's.
    """
    if flag is not None:
        s = s[flag]
        c = c[flag]
    if even:
        w = c.copy()
        np.negative(w[0::2], out=w[0::2])
    else:
        count = np.bincount(s, minlength=n_seg)
        first = np.cumsum(count) - count
        odd = (np.arange(len(s)) - first.take(s)) & 1
        w = np.where(odd, c, -c)
    return np.maximum(np.bincount(s, weights=w, minlength=n_seg), 0.0)
