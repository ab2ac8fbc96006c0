"""Length of segments inside the open interior of a polygonal region (even-odd rule).

See the module docstring of :mod:`problems.geometry` for the method: rings whose bounding box
a segment misses are skipped; for the others, a dense pass classifies every vertex by the side
of the segment's line, and the sorted crossing parameters give the length by an alternating
sum.
"""

from __future__ import annotations

import contextlib
import functools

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
#: A block of the crossing pass spanning fewer rows of edges takes one matrix product per row;
#: one spanning more gathers the rows (a product per row would cost more calls than it saves).
PRODUCT_ROWS = 16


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


def interior_length(
    p: np.ndarray, q: np.ndarray, edges: np.ndarray | PreparedEdges, scale: float | None = None
) -> np.ndarray:
    """Length of each segment inside the open interior (see :func:`problems.geometry`)."""
    p, q, largest = _as_segments(p, q)
    scale = largest if scale is None else float(scale)
    return interior_of(p[:, 0], p[:, 1], q[:, 0], q[:, 1], edges, scale)


def interior_of(px, py, qx, qy, edges, scale: float, steps=None) -> np.ndarray:
    """:func:`interior_length` of checked segments given by coordinate arrays of one shape
    (any; the result is flat, ``(n,)`` in C order), views of the problem's polylines need no
    copy.

    ``scale`` is their largest absolute coordinate; ``steps``, if given, their ``(dx, dy,
    length)`` (``q - p`` and ``sqrt(dx^2 + dy^2)``), as the problem shares them.
    """
    pe = edges if isinstance(edges, PreparedEdges) else prepare_edges(edges)
    n_seg = np.size(px)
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
    cols = [np.ravel(c) for c in cols]
    out = np.empty(n_seg)
    for s0 in range(0, n_seg, step):
        out[s0 : s0 + step] = _chunk_length([c[s0 : s0 + step] for c in cols], pe, eps)
    return out


def _chunk_length(cols, pe: PreparedEdges, eps: float) -> np.ndarray:
    seg = _Segments(*cols, eps=eps)
    n_seg = len(seg.length)
    sg, gg = _candidate_pairs(seg, pe)
    seg.lo_x = seg.hi_x = seg.lo_y = seg.hi_y = None  # boxes no longer needed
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
        by_row = _stable_order(rp, len(pe.vx))  # (group, segment, row) -> (row, segment)
        sp, rp = sp.take(by_row), rp.take(by_row)
    out = _pairs_length(sp, rp, seg, pe, n_seg)
    out *= seg.length
    out[out <= eps] = 0.0
    return out


def _stable_order(key: np.ndarray, bound: int) -> np.ndarray:
    """``np.argsort(key, kind="stable")`` of integers in ``[0, bound)``, by a radix sort when
    they fit in 16 bits."""
    if bound <= 1 << 16:
        key = key.astype(np.uint16)
    return np.argsort(key, kind="stable")


def _dense_pairs(seg: _Segments, box: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(segment, group) pairs whose bounding boxes overlap, by one dense comparison (ordered
    by group)."""
    side = np.ascontiguousarray(box.T)[:, :, None]  # xmin, ymin, xmax, ymax: (G, 1) each
    hit = seg.lo_x <= side[2]
    hit &= seg.hi_x >= side[0]
    hit &= seg.lo_y <= side[3]
    hit &= seg.hi_y >= side[1]
    hit &= seg.live
    f = np.flatnonzero(hit)
    gg = f // len(seg.lo_x)  # by a scalar: cheaper than divmod or a 2-D nonzero
    return f - gg * len(seg.lo_x), gg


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
    chains, never culled), ordered by group, then segment, whichever way they were found."""
    box = pe.bbox
    if len(seg.lo_x) * len(box) <= DENSE_PAIRS:  # few: one dense comparison
        sg, gg = _dense_pairs(seg, box)
    else:
        sg, gg = _box_pairs(seg, box)  # by segment
        by_group = _stable_order(gg, len(box))
        sg, gg = sg.take(by_group), gg.take(by_group)
    corners = box.take(gg, axis=0).T
    keep = _line_meets_box(seg.nx.take(sg), seg.ny.take(sg), seg.nc.take(sg), *corners)
    keep |= ~pe.cullable.take(gg)
    sg, gg = sg[keep], gg[keep]
    if not pe.cullable.all():  # open chains are never culled
        so, go = np.nonzero(seg.live[:, None] & ~pe.cullable[None, :])
        gg, sg = np.unique(np.stack([np.concatenate([gg, go]), np.concatenate([sg, so])]), axis=1)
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
        if dx is None:
            dx, dy = qx - px, qy - py
            length = np.sqrt(dx * dx + dy * dy)
        self.length = length = np.ravel(length)
        self.live = length > eps
        dead = ~self.live
        self.table = t = np.empty((len(length), 8))  # written in place: no column kept twice
        for k, col in enumerate((px, py, dx, dy)):
            t[:, k].reshape(np.shape(col))[...] = col  # splitting one axis: a view
        box = np.empty((4, len(length)))  # lo_x, hi_x, lo_y, hi_y (dropped once pairs are found)
        for k, (a, b) in enumerate(((px, qx), (py, qy))):
            lo, hi = box[2 * k].reshape(np.shape(a)), box[2 * k + 1].reshape(np.shape(a))
            np.minimum(a, b, out=lo)
            lo -= eps
            np.maximum(a, b, out=hi)
            hi += eps
        self.lo_x, self.hi_x, self.lo_y, self.hi_y = box
        px, py, dx, dy = t[:, 0], t[:, 1], t[:, 2], t[:, 3]
        tmp = np.multiply(length, length)
        any_dead = bool(dead.any())  # zero-length segments: a division by zero, masked below
        with np.errstate(divide="ignore") if any_dead else contextlib.nullcontext():
            np.divide(1.0, tmp, out=t[:, 4])  # inv_dd
            np.multiply(length, eps, out=tmp)
            np.divide(1.0, tmp, out=tmp)  # 1 / (|d| eps)
        if any_dead:
            t[dead, 4] = 0.0
            tmp[dead] = 0.0
        self.nx = np.multiply(dx, tmp, out=t[:, 5])
        self.ny = np.multiply(dy, tmp, out=t[:, 6])
        self.nc = np.multiply(self.nx, py, out=t[:, 7])
        self.nc -= np.multiply(self.ny, px, out=tmp)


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
    """Fraction of each segment inside the region, from its (segment, row) pairs (ordered by
    row)."""
    width = pe.vx.shape[1]
    most = max(1, BLOCK // width)
    edge = _edge_mask(most, width)
    per = even_blocks(len(sp), most)
    found: list[tuple] = []  # per block: segments, parameters, left / right flags (or None)
    overlap = np.zeros(n_seg)
    run = np.zeros(len(pe.vx) + 1, np.intp)  # the pairs of row j are run[j]:run[j + 1]
    np.cumsum(np.bincount(rp, minlength=len(pe.vx)), out=run[1:])
    for k0 in range(0, len(sp), per):
        block = _block_crossings(sp[k0 : k0 + per], rp, k0, run, seg, pe, overlap, edge)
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


def even_blocks(n: int, most: int) -> int:
    """Block length for ``n`` items in as few blocks of at most ``most`` as possible, all about
    equal (the same number of blocks, smaller temporaries)."""
    return -(-n // max(1, -(-n // most)))


@functools.lru_cache(maxsize=8)
def _edge_mask(n_pairs: int, width: int) -> np.ndarray:
    """Flat ``(n_pairs, width)`` mask: index ``j`` of a block is an edge ``(j, j + 1)`` unless
    ``j`` ends a row (read-only, cached)."""
    edge = np.ones((n_pairs, width), bool)
    edge[:, -1] = False
    edge = edge.ravel()
    edge.flags.writeable = False
    return edge


def _line_distances(s, rp, k0: int, run, seg: _Segments, pe: PreparedEdges):
    """Rows of :attr:`_Segments.table` of the block's pairs ``(s, rp[k0:k0 + len(s)])`` and the
    signed distance ``nx vy - ny vx - nc`` of every vertex of each pair's row to the segment's
    line, in units of eps: ``(n_pairs, width)``, one matrix product per row (or, when the
    block spans more than :data:`PRODUCT_ROWS` rows, the rows gathered)."""
    rows = seg.table.take(s, axis=0)
    k1 = k0 + len(s)
    if int(rp[k1 - 1]) - int(rp[k0]) >= PRODUCT_ROWS:  # many rows, few pairs each
        r = rp[k0:k1]
        c = pe.vy.take(r, axis=0)
        c *= rows[:, 5:6]
        w = pe.vx.take(r, axis=0)
        w *= rows[:, 6:7]
        c -= w
        c -= rows[:, 7:8]
        return rows, c
    coef = rows[:, 5:8]  # nx, ny, nc
    c = np.empty((len(s), pe.vx.shape[1]))
    for j in range(int(rp[k0]), int(rp[k1 - 1]) + 1):
        a, b = max(int(run[j]), k0) - k0, min(int(run[j + 1]), k1) - k0
        if b > a:
            np.matmul(coef[a:b], pe.lines[j], out=c[a:b])
    return rows, c


def _block_crossings(s, rp, k0: int, run, seg: _Segments, pe: PreparedEdges, overlap, edge):
    """Crossings of one block of (segment, row) pairs: ``(segments, t, left, right)`` or None.

    ``left`` / ``right`` flag which crossings each shifted line sees (None: all, no vertex on
    a line in this block). The length shared with collinear edges is added to ``overlap``.
    The block's vertices are compared flat, neighbour to neighbour; ``edge`` masks the pairs
    that straddle two rows. Only the few edges with an end point on its segment's line
    (within eps) need both shifted lines; every other edge crosses both or neither.
    """
    width = pe.vx.shape[1]
    r = rp[k0 : k0 + len(s)]
    rows, c = _line_distances(s, rp, k0, run, seg, pe)
    al = (c > 1.0).ravel()  # above the line; on-line vertices count as below
    onm = (np.abs(c, out=c) <= 1.0).ravel()  # within eps of their segment's line
    del c
    on = np.flatnonzero(onm)
    x = al[1:] != al[:-1]
    x &= edge[: len(x)]
    near = None
    if len(on):  # edges with an on-line end: handled apart, by _near_crossings
        near = np.concatenate([on - 1, on])
        near.sort()
        keep = edge.take(near, mode="clip")  # the last vertex is no edge (clip: within edge)
        keep[1:] &= near[1:] != near[:-1]  # each edge once
        keep[0] &= near[0] >= 0
        near = near[keep]
        x[near] = False
    f = np.flatnonzero(x)
    i = f // width  # f: flat index of the edge's first vertex in the (pairs, width) block
    gv = r.take(i) * width + (f - i * width)  # ... and in pe.vx
    # every such edge has an end point at least eps on either side of the line
    out = [s.take(i), _crossing(rows.take(i, axis=0), pe.ends.take(gv, axis=0))]
    if near is not None and len(near):
        sn, tn, left, right = _near_crossings(near, al, onm, s, r, rows, pe, overlap)
        if len(sn):
            ones = np.ones(len(f), bool)
            return (
                np.concatenate([out[0], sn]),
                np.concatenate([out[1], tn]),
                np.concatenate([ones, left]),
                np.concatenate([ones, right]),
            )
    return (out[0], out[1], None, None) if len(f) else None


def _near_crossings(near, al, onm, s, r, rows, pe: PreparedEdges, overlap):
    """Crossings of the edges ``near`` (flat block indices) with an end point on the line:
    ``(segments, t, left, right)``; an on-line vertex counts as below the line shifted to the
    left, above the one shifted to the right, and gives its own parameter. The length each
    segment shares with the edges lying on its line (both ends on it) is added to ``overlap``.
    """
    width = pe.vx.shape[1]
    nb = near + 1
    oa = onm.take(near)
    ob = onm.take(nb)
    la = al.take(near)
    lb = al.take(nb)
    i = near // width
    gv = r.take(i) * width + (near - i * width)
    rc = rows.take(i, axis=0)
    ec = pe.ends.take(gv, axis=0)
    ta, tb = _params(rc, ec)
    lying = np.flatnonzero(oa & ob)
    if len(lying):
        ta_l, tb_l = ta.take(lying), tb.take(lying)
        hi = np.minimum(np.maximum(np.maximum(ta_l, tb_l), 0.0), 1.0)
        hi -= np.minimum(np.maximum(np.minimum(ta_l, tb_l), 0.0), 1.0)
        overlap += np.bincount(s.take(i.take(lying)), weights=hi, minlength=len(overlap))
    t = np.where(oa, ta, tb)  # snapped: an on-line end point gives its own parameter
    x_l = la != lb
    x_r = (la | oa) != (lb | ob)
    keep = np.flatnonzero(x_l | x_r)
    return s.take(i.take(keep)), t.take(keep), x_l.take(keep), x_r.take(keep)


def _crossing(rows: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Parameter ``t`` where the lines of segments ``rows`` meet edges ``ends`` (rows of
    :attr:`_Segments.table` and :attr:`PreparedEdges.ends`): ``cross(a - p, e) / cross(d, e)``."""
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
