"""Exact shortest collision-free path of one robot alone: visibility graph + Dijkstra.

The free space is the closed bounds box minus the OPEN interior of ``arena.blocked`` (touching
the inflated obstacles is allowed, only their open interior is forbidden). This is not shapely's
regularised ``box.difference(blocked)``, which drops zero-width parts such as an obstacle edge
lying on the map edge; the problem's constraint allows those, so we do too. A shortest path in
a polygonal domain is a polyline that bends only at reflex vertices of the free space, i.e. at
the convex corners of :attr:`Arena.blocked` (found from the turn direction along its rings,
which ``shapely.orient_polygons`` makes counter-clockwise for exteriors and clockwise for holes).
Pinch vertices, where the blocked region touches itself, are also convex corners and are kept.

Graph nodes are those corners (inside the closed bounds box) plus the start and the target.
A pair is joined when the segment does not meet the open interior of ``blocked``:
``shapely.relate_pattern(blocked, lines, "FF*******")`` (interior and end points of the segment
outside the interior of ``blocked``); both end points lie in the box, hence so does the segment.
Before that test, pairs that cannot be on a shortest path are dropped: a path bending at a
convex corner ``v`` wraps around it, so the segment's line must not separate ``v``'s two ring
neighbours (a "tangent" edge). Dijkstra runs on the result via
:func:`scipy.sparse.csgraph.dijkstra`.

Scaling (a 100-robot warehouse has ~5,000 corners, ~12 million pairs): the corner pairs are
never all materialised. They are processed in row chunks of about ``_CHUNK`` pairs, the tangent
test at the first corner culling before the test at the second (:func:`_tangent_pairs`). The
survivors go through three exact steps, none of which changes the answer:

* a sound cull: a segment with one of ``_SAMPLES`` sample points inside ``blocked`` shrunk by
  ``_ERODE`` times the map size (far more than the rounding of the samples) certainly meets its
  open interior;
* an axis-parallel pair that passes through other corners of its line, all of whose
  consecutive pairs are candidates, is visible exactly when they all are (:func:`_axis_chains`;
  in aligned warehouses most edges are of this kind);
* the DE-9IM test runs against the parts of ``blocked`` near the segment only
  (:class:`_Windows`), which gives the same answer as against all of ``blocked``.

The graph is identical to the one built from all pairs at once (the tests check it). It is
built only when a robot's straight line is blocked, once per arena, and cached (weakly, keyed
by the arena) as a canonical CSR matrix; each robot's answer is cached as well.
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
import shapely
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import Polygon, box

from .arena import Arena
from .trajectory import polyline_lengths
from .validation import check_int, format_point

__all__ = ["shortest_path", "corner_vertices", "visible"]

_CACHE: weakref.WeakKeyDictionary[Arena, dict[str, Any]] = weakref.WeakKeyDictionary()
#: Pairs (or sample points) handled per vectorised step: bounds the working memory.
_CHUNK = 1 << 20
#: Sample points per segment for the cheap "certainly blocked" cull.
_SAMPLES = 8
_FRACTIONS = (np.arange(_SAMPLES) + 0.5) / _SAMPLES
#: The eroded region is ``blocked`` shrunk by this fraction of the map's size.
_ERODE = 1e-9


def corner_vertices(arena: Arena) -> np.ndarray:
    """Convex corners of ``arena.blocked`` inside the bounds: the reflex vertices of the free space.

    Parameters
    ----------
    arena : Arena

    Returns
    -------
    numpy.ndarray
        Shape ``(n_corners, 2)``, unique points.
    """
    return _entry(arena)["V"].copy()


def _corners(arena: Arena, bbox: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Return unique convex corners V, their ring neighbours A, B and a 'skip tangent test' mask."""
    geom = arena.blocked
    parts = [] if geom.is_empty else list(getattr(geom, "geoms", [geom]))
    pts, prev, nxt = [], [], []
    for part in parts:
        for ring in (part.exterior, *part.interiors):
            c = np.asarray(ring.coords, dtype=float)[:-1]
            # drop repeated consecutive points
            keep = np.any(c != np.roll(c, 1, axis=0), axis=1)
            c = c[keep]
            if len(c) < 3:
                continue
            a = np.roll(c, 1, axis=0)
            b = np.roll(c, -1, axis=0)
            e1 = c - a
            e2 = b - c
            cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
            scale = np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
            convex = cross > 1e-12 * scale  # left turn: blocked interior is on the left
            pts.append(c[convex])
            prev.append(a[convex])
            nxt.append(b[convex])
    if not pts:
        z = np.zeros((0, 2))
        return z, z, z, np.zeros(0, dtype=bool)
    P = np.concatenate(pts)
    A = np.concatenate(prev)
    B = np.concatenate(nxt)
    inside = shapely.covers(bbox, shapely.points(P))
    P, A, B = P[inside], A[inside], B[inside]
    V, first, counts = np.unique(P, axis=0, return_index=True, return_counts=True)
    # pinch vertices (several ring occurrences): no tangent pruning there
    return V, A[first], B[first], counts > 1


def _tangent(v: np.ndarray, a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """True where the line v->w does not separate a and b (both on one closed side)."""
    d = w - v
    ca = d[:, 0] * (a[:, 1] - v[:, 1]) - d[:, 1] * (a[:, 0] - v[:, 0])
    cb = d[:, 0] * (b[:, 1] - v[:, 1]) - d[:, 1] * (b[:, 0] - v[:, 0])
    scale = np.linalg.norm(d, axis=1) * (
        np.linalg.norm(a - v, axis=1) + np.linalg.norm(b - v, axis=1)
    )
    return ca * cb >= -1e-12 * scale * scale


def _tangent_pairs(V: np.ndarray, A: np.ndarray, B: np.ndarray, pinch: np.ndarray) -> np.ndarray:
    """All pairs ``i < j`` passing the tangent test at both ends, row-major (as ``triu_indices``).

    Rows are processed in chunks of about ``_CHUNK`` pairs, so memory stays bounded; within a
    chunk the test at ``i`` runs on every pair and the test at ``j`` only on the survivors. The
    arithmetic is exactly that of :func:`_tangent` (same operations in the same order), so the
    pairs are identical to testing all pairs at once.
    """
    n = len(V)
    out = [np.zeros((0, 2), dtype=np.intp)]
    if n < 2:
        return out[0]
    da, db = A - V, B - V  # per-vertex a - v, b - v
    spread = np.linalg.norm(da, axis=1) + np.linalg.norm(db, axis=1)
    rows = max(1, _CHUNK // n)
    for r0 in range(0, n - 1, rows):
        r1 = min(n - 1, r0 + rows)
        i = np.arange(r0, r1)[:, None]
        j = np.arange(r0 + 1, n)[None, :]
        dx = V[r0 + 1 :, 0][None, :] - V[r0:r1, 0][:, None]
        dy = V[r0 + 1 :, 1][None, :] - V[r0:r1, 1][:, None]
        ca = dx * da[r0:r1, 1, None] - dy * da[r0:r1, 0, None]
        cb = dx * db[r0:r1, 1, None] - dy * db[r0:r1, 0, None]
        scale = np.sqrt(dx * dx + dy * dy) * spread[r0:r1, None]
        keep = (j > i) & (pinch[r0:r1, None] | (ca * cb >= -1e-12 * scale * scale))
        ii, jj = np.nonzero(keep)
        ii += r0
        jj += r0 + 1
        far = ~pinch[jj]
        if far.any():
            f_i, f_j = ii[far], jj[far]
            ok = _tangent(V[f_j], A[f_j], B[f_j], V[f_i])
            drop = np.flatnonzero(far)[~ok]
            ii, jj = np.delete(ii, drop), np.delete(jj, drop)
        out.append(np.column_stack([ii, jj]))
    return np.concatenate(out)


def visible(blocked: Any, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Which segments ``p[s] -> q[s]`` avoid the open interior of ``blocked``.

    Parameters
    ----------
    blocked : shapely geometry
        Polygon or MultiPolygon (may be empty).
    p, q : numpy.ndarray
        Shape ``(S, 2)`` end points.

    Returns
    -------
    numpy.ndarray
        Boolean ``(S,)``; touching, running along the boundary and passing through a vertex
        count as visible.
    """
    p = np.asarray(p, dtype=float)
    if len(p) == 0:
        return np.zeros(0, dtype=bool)
    if blocked.is_empty:
        return np.ones(len(p), dtype=bool)
    lines = shapely.linestrings(np.stack([p, np.broadcast_to(q, p.shape)], axis=1))
    return shapely.relate_pattern(blocked, lines, "FF*******")


class _Windows:
    """Exact :func:`visible` against local pieces of ``blocked``, chosen by a window hierarchy.

    The bounds are cut into a grid of about one part of ``blocked`` per cell. Along each axis,
    level ``k`` has windows ``2**k`` cells long, starting every ``2**(k-1)`` cells, so a segment
    whose bounding box spans at most ``2**(k-1)`` cells along that axis fits in a level-``k``
    window; the levels of the two axes are chosen independently (a long horizontal segment
    gets a wide and low window). Each segment is tested (DE-9IM, as :func:`visible`) against
    the parts of ``blocked`` whose bounding boxes meet its smallest window. The other parts
    cannot touch the segment, and the interiors of the parts of a valid (Multi)Polygon are
    disjoint, so the answer is that of the whole ``blocked`` while the work per segment follows
    the obstacles near it, not all of them.
    """

    def __init__(self, blocked: Any, bounds: tuple[float, float, float, float]) -> None:
        parts = [] if blocked.is_empty else list(getattr(blocked, "geoms", [blocked]))
        self.parts = np.array(parts, dtype=object)
        self.tree = shapely.STRtree(self.parts)
        xmin, ymin, xmax, ymax = bounds
        size = np.array([xmax - xmin, ymax - ymin])
        cell = float(np.sqrt(size.prod() / max(1, len(parts))))
        self.origin = np.array([xmin, ymin])
        self.n_cells = np.maximum(1, np.ceil(size / cell)).astype(np.intp)
        self.cell = size / self.n_cells
        self.levels = [int(np.ceil(np.log2(n))) if n > 1 else 0 for n in self.n_cells]
        self.pad = 1e-9 * max(float(np.max(np.abs(bounds))), float(size.max()))
        self.geoms: dict[tuple[int, ...], Any] = {}

    def _window(self, key: tuple[int, ...]) -> Any:
        geom = self.geoms.get(key)
        if geom is None:
            lo, hi = np.empty(2), np.empty(2)
            for axis, (level, a) in enumerate((key[:2], key[2:])):
                m, step = 1 << level, max(1, (1 << level) // 2)
                lo[axis] = self.origin[axis] + a * step * self.cell[axis] - self.pad
                hi[axis] = self.origin[axis] + (a * step + m) * self.cell[axis] + self.pad
            idx = self.tree.query(box(lo[0], lo[1], hi[0], hi[1]))
            geom = shapely.multipolygons(self.parts[np.sort(idx)]) if len(idx) else Polygon()
            shapely.prepare(geom)
            self.geoms[key] = geom
        return geom

    def _keys(self, c0: np.ndarray, c1: np.ndarray, levels: int) -> np.ndarray:
        """(level, window index) along one axis for cell ranges ``[c0, c1]``."""
        key = np.full((len(c0), 2), -1, dtype=np.intp)
        for level in range(levels + 1):
            m, step = 1 << level, max(1, (1 << level) // 2)
            a = c0 // step
            fit = (c1 < a * step + m) & (key[:, 0] < 0)
            key[fit, 0] = level
            key[fit, 1] = a[fit]
        return key

    def visible(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Which segments ``p[s] -> q[s]`` avoid the open interior of ``blocked``."""
        if len(p) == 0 or len(self.parts) == 0:
            return np.ones(len(p), dtype=bool)
        last = self.n_cells - 1
        c0 = np.clip(np.floor((np.minimum(p, q) - self.origin) / self.cell), 0, last)
        c1 = np.clip(np.floor((np.maximum(p, q) - self.origin) / self.cell), 0, last)
        c0, c1 = c0.astype(np.intp), c1.astype(np.intp)
        key = np.concatenate(
            [self._keys(c0[:, k], c1[:, k], self.levels[k]) for k in range(2)], axis=1
        )
        keys, inv = np.unique(key, axis=0, return_inverse=True)
        windows = np.array([self._window(tuple(int(v) for v in k)) for k in keys], dtype=object)
        lines = shapely.linestrings(np.stack([p, q], axis=1))
        return shapely.relate_pattern(windows[inv.ravel()], lines, "FF*******")


def _visible_many(entry: dict[str, Any], p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """:func:`visible` for many segments, memory-bounded and with a cheap sound cull first.

    A segment with a sample point strictly inside ``entry["eroded"]`` (``blocked`` shrunk by
    ``entry["eps"]``, far more than the rounding of the sample points) certainly meets the open
    interior of ``blocked``; only the other segments go to the exact test of :class:`_Windows`.
    """
    p = np.asarray(p, dtype=float)
    q = np.broadcast_to(np.asarray(q, dtype=float), p.shape)
    out = np.zeros(len(p), dtype=bool)
    eroded, windows = entry["eroded"], entry["windows"]
    step = max(1, _CHUNK // _SAMPLES)
    for c0 in range(0, len(p), step):
        pc, qc = p[c0 : c0 + step], q[c0 : c0 + step]
        if eroded.is_empty:
            rest = np.ones(len(pc), dtype=bool)
        else:
            pts = pc[:, None, :] * (1 - _FRACTIONS[:, None]) + qc[:, None, :] * _FRACTIONS[:, None]
            pts = pts.reshape(-1, 2)
            inside = shapely.contains_xy(eroded, pts[:, 0], pts[:, 1])
            rest = ~inside.reshape(len(pc), _SAMPLES).any(axis=1)
        out[c0 : c0 + step][rest] = windows.visible(pc[rest], qc[rest])
    return out


def _entry(arena: Arena) -> dict[str, Any]:
    """The per-arena cache: corners, their neighbours, the eroded region (edges built lazily)."""
    if not isinstance(arena, Arena):
        raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
    entry = _CACHE.get(arena)
    if entry is not None:
        return entry
    bbox = box(*arena.bounds)
    blocked = arena.blocked
    shapely.prepare(blocked)
    V, A, B, pinch = _corners(arena, bbox)
    size = max(float(np.max(np.abs(arena.bounds))), bbox.length)
    eps = _ERODE * size
    eroded = blocked.buffer(-eps) if not blocked.is_empty else blocked
    shapely.prepare(eroded)
    entry = {
        "blocked": blocked,
        "eroded": eroded,
        "eps": eps,
        "windows": _Windows(blocked, arena.bounds),
        "V": V,
        "A": A,
        "B": B,
        "pinch": pinch,
        "edges": None,
        "paths": {},
    }
    _CACHE[arena] = entry
    return entry


def _axis_chains(V: np.ndarray, iu: np.ndarray, ju: np.ndarray) -> list[tuple[np.ndarray, ...]]:
    """Axis-parallel candidate pairs that are unions of shorter candidate pairs.

    Along each axis direction (equal x, then equal y) the corners on one line are ranked; a
    pair ``(i, j)`` whose ranks differ by more than one passes through the corners in between.
    Its segment is the union of the consecutive segments, and those corners lie on the
    boundary of ``blocked``, so it is visible exactly when every consecutive segment is. When
    all those consecutive pairs are candidates too, the pair's visibility is derived from
    theirs instead of being tested (in an aligned warehouse these long collinear pairs are
    most of the graph, and the costliest to test). Returns, per axis, ``(rank, lo, hi, same,
    derive)`` with ``derive`` marking such pairs.
    """
    n = len(V)
    out = []
    for axis in (0, 1):
        order = np.lexsort((V[:, 1 - axis], V[:, axis]))  # by the fixed coordinate, then along
        rank = np.empty(n, dtype=np.intp)
        rank[order] = np.arange(n)
        lo, hi = np.minimum(rank[iu], rank[ju]), np.maximum(rank[iu], rank[ju])
        same = V[iu, axis] == V[ju, axis]
        cand = np.zeros(n + 1, dtype=bool)  # cand[r]: (rank r, rank r + 1) is a candidate
        cand[lo[same & (hi - lo == 1)]] = True
        prefix = np.concatenate([[0], np.cumsum(cand)])
        derive = same & (hi - lo > 1) & (prefix[hi] - prefix[lo] == hi - lo)
        out.append((rank, lo, hi, same, derive))
    return out


def _corner_edges(entry: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The corner-to-corner visibility edges ``(iu, ju, w)``, built on first use and cached."""
    if entry["edges"] is None:
        V = entry["V"]
        pairs = _tangent_pairs(V, entry["A"], entry["B"], entry["pinch"])
        iu, ju = pairs[:, 0], pairs[:, 1]
        chains = _axis_chains(V, iu, ju)
        derived = chains[0][4] | chains[1][4]
        vis = np.zeros(len(iu), dtype=bool)
        vis[~derived] = _visible_many(entry, V[iu[~derived]], V[ju[~derived]])
        for _, lo, hi, same, derive in chains:
            good = np.zeros(len(V) + 1, dtype=bool)
            good[lo[same & (hi - lo == 1) & vis]] = True
            prefix = np.concatenate([[0], np.cumsum(good)])
            vis[derive] = (prefix[hi] - prefix[lo] == hi - lo)[derive]
        iu, ju = iu[vis], ju[vis]
        w = np.linalg.norm(V[iu] - V[ju], axis=1)
        entry["edges"] = (iu, ju, w)
    return entry["edges"]


def shortest_path(arena: Arena, i: int) -> tuple[float, np.ndarray]:
    """Exact shortest collision-free path of robot ``i`` alone.

    Collision-free means: inside the closed bounds box and never in the open interior of
    :attr:`Arena.blocked` (touching and running along its boundary is allowed). Other robots are
    ignored.

    Parameters
    ----------
    arena : Arena
    i : int
        Robot index, ``0 <= i < arena.n_robots`` (negative indices are not accepted).

    Returns
    -------
    length : float
        Euclidean length of the path.
    path : numpy.ndarray
        Shape ``(k, 2)``, ``k >= 2``: start, the corners where the path bends, target.

    Raises
    ------
    ValueError
        If ``i`` is not a valid robot index, or if no collision-free path exists for robot ``i``
        (e.g. a clearance that closes a passage); the message names the robot.

    Notes
    -----
    See the module docstring for the method. Results are cached per arena; the returned array
    is a fresh copy.
    """
    i = check_int("robot index", i)
    entry = _entry(arena)
    if not 0 <= i < arena.n_robots:
        raise ValueError(f"robot {i} does not exist: the arena has {arena.n_robots} robot(s)")
    cached = entry["paths"].get(i)
    if cached is None:
        cached = _solve(arena, entry, i)
        entry["paths"][i] = cached
    length, path = cached
    return length, path.copy()


def _corner_graph(entry: dict[str, Any], keep: np.ndarray) -> csr_matrix:
    """Canonical CSR ``(n + 2, n + 2)`` of the corner edges (corner ``k`` is node ``k + 2``).

    Cached when every corner is kept; built afresh (rare) when a corner equals a start or
    target and its edges are dropped.
    """
    iu, ju, w = _corner_edges(entry)
    n = len(entry["V"])
    if keep.all() and entry.get("graph") is not None:
        return entry["graph"]
    ok = keep[iu] & keep[ju]
    graph = coo_matrix((w[ok], (iu[ok] + 2, ju[ok] + 2)), shape=(n + 2, n + 2)).tocsr()
    graph.sum_duplicates()  # canonical: sorted column indices per row
    if keep.all():
        entry["graph"] = graph
    return graph


def _solve(arena: Arena, entry: dict[str, Any], i: int) -> tuple[float, np.ndarray]:
    s, t = arena.starts[i].astype(float), arena.targets[i].astype(float)
    if _visible_many(entry, s[None], t)[0]:
        return float(np.linalg.norm(t - s)), np.array([s, t])
    V, A, B, pinch = entry["V"], entry["A"], entry["B"], entry["pinch"]
    # corners equal to the start or target would give zero-weight edges: drop them
    keep = ~(np.all(V == s, axis=1) | np.all(V == t, axis=1))
    idx = np.flatnonzero(keep)
    n = len(V)
    rows = []  # (columns, weights) of node 0 (start) and node 1 (target), columns ascending
    for p in (s, t):
        Vk = V[idx]
        P = np.broadcast_to(p, Vk.shape)
        tang = pinch[idx] | _tangent(Vk, A[idx], B[idx], P)
        cand = idx[tang]
        vis = _visible_many(entry, V[cand], p)
        cand = cand[vis]
        rows.append((cand + 2, np.linalg.norm(V[cand] - p, axis=1)))
    base = _corner_graph(entry, keep)
    # rows 0 and 1 of ``base`` are empty: prepend the start's and the target's edges (the
    # canonical CSR of all edges, as ``coo_matrix(...).tocsr()`` of them would give)
    n_s, n_t = len(rows[0][0]), len(rows[1][0])
    graph = csr_matrix(
        (
            np.concatenate([rows[0][1], rows[1][1], base.data]),
            np.concatenate([rows[0][0], rows[1][0], base.indices]),
            np.concatenate([[0, n_s, n_s + n_t], base.indptr[3:] + n_s + n_t]),
        ),
        shape=(n + 2, n + 2),
    )
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        raise ValueError(
            f"robot {i}: no collision-free path from start {format_point(s)} to target "
            f"{format_point(t)} at inflation {arena.inflation:g} (robot_radius "
            f"{arena.robot_radius:g} + clearance {arena.clearance:g})"
        )
    nodes = [1]
    while nodes[-1] != 0:
        nodes.append(int(pred[nodes[-1]]))
    nodes.reverse()
    coords = np.array([s if k == 0 else t if k == 1 else V[k - 2] for k in nodes])
    return float(polyline_lengths(coords)), coords
