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
outside the interior of ``blocked``) over an array of LineStrings, in one vectorised call; both
end points lie in the box, hence so does the segment. Before that test,
pairs that cannot be on a shortest path are dropped: a path bending at a convex corner ``v``
wraps around it, so the segment's line must not separate ``v``'s two ring neighbours (a
"tangent" edge). Dijkstra runs on the result via :func:`scipy.sparse.csgraph.dijkstra`.

The corner-to-corner graph is built once per arena and cached (weakly, keyed by the arena);
each robot's answer is cached as well.
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import box

from .arena import Arena

__all__ = ["shortest_path", "corner_vertices", "visible"]

_CACHE: weakref.WeakKeyDictionary[Arena, dict[str, Any]] = weakref.WeakKeyDictionary()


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


def _entry(arena: Arena) -> dict[str, Any]:
    if not isinstance(arena, Arena):
        raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
    entry = _CACHE.get(arena)
    if entry is not None:
        return entry
    bbox = box(*arena.bounds)
    blocked = arena.blocked
    shapely.prepare(blocked)
    V, A, B, pinch = _corners(arena, bbox)
    n = len(V)
    iu, ju = np.triu_indices(n, k=1)
    ok = (pinch[iu] | _tangent(V[iu], A[iu], B[iu], V[ju])) & (
        pinch[ju] | _tangent(V[ju], A[ju], B[ju], V[iu])
    )
    iu, ju = iu[ok], ju[ok]
    vis = visible(blocked, V[iu], V[ju])
    iu, ju = iu[vis], ju[vis]
    w = np.linalg.norm(V[iu] - V[ju], axis=1)
    entry = {
        "blocked": blocked,
        "V": V,
        "A": A,
        "B": B,
        "pinch": pinch,
        "edges": (iu, ju, w),
        "paths": {},
    }
    _CACHE[arena] = entry
    return entry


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
    if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
        raise ValueError(f"robot index must be an integer, got {i!r}")
    entry = _entry(arena)
    if not 0 <= int(i) < arena.n_robots:
        raise ValueError(f"robot {i} does not exist: the arena has {arena.n_robots} robot(s)")
    i = int(i)
    cached = entry["paths"].get(i)
    if cached is None:
        cached = _solve(arena, entry, i)
        entry["paths"][i] = cached
    length, path = cached
    return length, path.copy()


def _solve(arena: Arena, entry: dict[str, Any], i: int) -> tuple[float, np.ndarray]:
    blocked = entry["blocked"]
    s, t = arena.starts[i].astype(float), arena.targets[i].astype(float)
    if visible(blocked, s[None], t[None])[0]:
        return float(np.linalg.norm(t - s)), np.array([s, t])
    V, A, B, pinch = entry["V"], entry["A"], entry["B"], entry["pinch"]
    # corners equal to the start or target would give zero-weight edges: drop them
    keep = ~(np.all(V == s, axis=1) | np.all(V == t, axis=1))
    idx = np.flatnonzero(keep)
    n = len(V)
    src, dst, w = [], [], []
    iu, ju, wv = entry["edges"]
    ok = keep[iu] & keep[ju]
    src.append(iu[ok] + 2)
    dst.append(ju[ok] + 2)
    w.append(wv[ok])
    for node, p in ((0, s), (1, t)):
        Vk = V[idx]
        P = np.broadcast_to(p, Vk.shape)
        tang = pinch[idx] | _tangent(Vk, A[idx], B[idx], P)
        cand = idx[tang]
        vis = visible(blocked, V[cand], p)
        cand = cand[vis]
        src.append(np.full(len(cand), node))
        dst.append(cand + 2)
        w.append(np.linalg.norm(V[cand] - p, axis=1))
    src_a, dst_a, w_a = np.concatenate(src), np.concatenate(dst), np.concatenate(w)
    graph = coo_matrix((w_a, (src_a, dst_a)), shape=(n + 2, n + 2)).tocsr()
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        raise ValueError(
            f"robot {i}: no collision-free path from start {_fmt(s)} to target {_fmt(t)} "
            f"at inflation {arena.inflation:g} (robot_radius {arena.robot_radius:g} + "
            f"clearance {arena.clearance:g})"
        )
    nodes = [1]
    while nodes[-1] != 0:
        nodes.append(int(pred[nodes[-1]]))
    nodes.reverse()
    coords = np.array([s if k == 0 else t if k == 1 else V[k - 2] for k in nodes])
    length = float(np.sum(np.linalg.norm(np.diff(coords, axis=0), axis=1)))
    return length, coords


def _fmt(p: np.ndarray) -> str:
    return f"({p[0]:g}, {p[1]:g})"
