"""Detours that step around the planned robots: tents of the shortest path, the corridor path.

*Tent detours* (:func:`tent_paths`) of a robot's (corner-merged) shortest path replace the
part between arc lengths ``s - h`` and ``s + h`` by two legs to an apex offset by ``a`` along
the path's normal at ``s``, for ``s`` on a grid along the whole path (not only at the meeting:
a robot can step into a side aisle), ``|a|`` a few separations (:data:`TENT_AMPLITUDES`) and
``h`` 1-8 separations (:data:`TENT_HALF_WIDTHS`). Tents entering the inflated obstacles
(:func:`problems.geometry.interior_length`) or leaving the bounds are dropped. They are tried
first without waiting, then (timing allowed) with a delay or a wait *at the apex*
(:func:`tent_stage`), so a robot can step aside and let another pass.

The *corridor path* (:func:`corridor_path`) is the robot's shortest path around the swept
corridors of the robots it meets, tried when waiting and tents cost more than
:data:`CORRIDOR_TRIGGER` separations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from ..geometry import interior_length
from ..sampling import merge_corners, reference_waypoints
from ..shortest_path import shortest_path
from ..trajectory import arc_lengths, polyline_lengths
from .state import Choice, PlanState
from .timing import quadratic_grid, refine

__all__ = [
    "CORRIDOR_TRIGGER",
    "MAX_TENT_CENTRES",
    "MAX_TIMED_TENTS",
    "TENT_AMPLITUDES",
    "TENT_HALF_WIDTHS",
    "corridor_path",
    "robot_tents",
    "tent_paths",
    "tent_stage",
]

#: Tent amplitudes (multiples of the separation, both signs) and half-widths.
TENT_AMPLITUDES = (1.02, 1.25, 1.5, 2.0, 3.0, 4.0)
TENT_HALF_WIDTHS = (1.0, 2.0, 4.0, 8.0)
#: Most tent centres along one path.
MAX_TENT_CENTRES = 48
#: Most (tent, wait) candidates of one timed tent search.
MAX_TIMED_TENTS = 20000
#: The corridor path is tried when waiting and tents cost more than this many separations.
CORRIDOR_TRIGGER = 2.0


def tent_paths(
    base: np.ndarray, centres: np.ndarray, amplitudes: np.ndarray, half_widths: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tent detours of a polyline, all of one fixed size.

    Candidate ``c`` replaces the part of ``base`` between arc lengths ``centres[c] -
    half_widths[c]`` and ``centres[c] + half_widths[c]`` (clipped to the path) by two straight
    legs to an apex offset by ``amplitudes[c]`` along the left normal of the segment at
    ``centres[c]``. Removed points are replaced by copies of the tent's end, so every
    candidate has ``K + 3`` points (some repeated: zero-length segments).

    Parameters
    ----------
    base : ndarray, shape (K, 2)
    centres, amplitudes, half_widths : ndarray, shape (C,)
        Centres strictly inside ``(0, length)``; half-widths ``> 0``.

    Returns
    -------
    paths : ndarray, shape (C, K + 3, 2)
    apex : ndarray, shape (C,)
        Index of the apex point in each candidate.
    corners : ndarray, shape (C,)
        Number of distinct interior corners of each candidate.

    Examples
    --------
    >>> p, apex, corners = tent_paths(np.array([[0.0, 0.0], [4.0, 0.0]]), np.array([2.0]),
    ...                               np.array([1.0]), np.array([1.0]))
    >>> p[0].tolist(), int(apex[0]), int(corners[0])
    ([[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [3.0, 0.0], [4.0, 0.0]], 2, 3)
    """
    base = np.asarray(base, dtype=float)
    k = len(base)
    cum = arc_lengths(base)
    total = cum[-1]
    s = np.asarray(centres, dtype=float)
    lo = np.maximum(s - half_widths, 0.0)
    hi = np.minimum(s + half_widths, total)
    p = np.searchsorted(cum, lo, side="left")  # base points kept before the tent: [0, p)
    q = np.searchsorted(cum, hi, side="right")  # base points kept after it: [q, K)
    p = np.where(lo <= 0.0, 0, p)
    q = np.where(hi >= total, k, q)

    def at(u: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(u, cum, base[:, 0]), np.interp(u, cum, base[:, 1])])

    seg = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, k - 2)
    d = base[seg + 1] - base[seg]
    d /= np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)[:, None]
    apex_pt = at(s) + amplitudes[:, None] * np.column_stack([-d[:, 1], d[:, 0]])
    t1, t2 = at(lo), at(hi)
    j = np.arange(k + 3)[None, :]
    pp, qq = p[:, None], q[:, None]
    src = np.clip(np.where(j < pp, j, j - 3), 0, k - 1)
    out = base[src]
    sel1, sel_a = j == pp, j == pp + 1
    sel2 = (j >= pp + 2) & (j < qq + 3)
    out = np.where(sel1[..., None], t1[:, None], out)
    out = np.where(sel_a[..., None], apex_pt[:, None], out)
    out = np.where(sel2[..., None], t2[:, None], out)
    kept = np.maximum(p - 1, 0) + np.maximum(k - 1 - q, 0)
    corners = kept + 1 + (lo > 0) + (hi < total)
    return out, p + 1, corners.astype(int)


def robot_tents(state: PlanState, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Obstacle-free tent detours of robot ``i``'s base path: paths, apex index, corners."""
    base = state.base[i]
    total = float(polyline_lengths(base))
    k = len(base)
    if total <= 0:
        return np.zeros((0, k + 3, 2)), np.zeros(0, int), np.zeros(0, int)
    n_c = int(min(MAX_TENT_CENTRES, max(1, total / (0.5 * state.sep))))
    centres = total * (np.arange(n_c) + 0.5) / n_c
    amps = state.need * np.array(TENT_AMPLITUDES)
    amps = np.concatenate([amps, -amps])
    halves = state.sep * np.array(TENT_HALF_WIDTHS)
    s, a, h = (g.ravel() for g in np.meshgrid(centres, amps, halves, indexing="ij"))
    paths, apex, corners = tent_paths(base, s, a, h)
    xmin, ymin, xmax, ymax = state.arena.bounds
    top = paths[np.arange(len(paths)), apex]
    ok = (top[:, 0] >= xmin) & (top[:, 0] <= xmax) & (top[:, 1] >= ymin) & (top[:, 1] <= ymax)
    paths, apex, corners = paths[ok], apex[ok], corners[ok]
    # only the two legs to the apex are new: the rest lies on the (obstacle-free) base path
    rows = np.arange(len(paths))
    ends = np.stack([paths[rows, apex - 1], paths[rows, apex + 1]], axis=1)  # (C, 2, 2)
    tops = np.repeat(paths[rows, apex][:, None], 2, axis=1)
    inside = interior_length(ends.reshape(-1, 2), tops.reshape(-1, 2), state.edges)
    free = inside.reshape(len(paths), 2).sum(axis=1) <= 0.0
    return paths[free], apex[free], corners[free]


@dataclass
class _Tents:
    """Tents of one corner budget: paths ``(C, K, 2)``, apex index, cost without waiting, and
    the arc length at which each leaves the base path."""

    paths: np.ndarray
    apex: np.ndarray
    cost: np.ndarray
    leave: np.ndarray


def tent_stage(state: PlanState, i: int, near: np.ndarray, bound: float):
    """Best clear tent of robot ``i`` cheaper than ``bound``: (choice, cost, fallback).

    Tents within ``n_waypoints`` corners first; only when none of them is clear, those with
    more (the choice is then marked ``over``). Without a clear tent the choice is None and the
    cost ``inf``; the fallback is ``(shortfall, blocker, path, dwell)`` of the untimed tent
    that misses the separation least (None without tents).
    """
    paths, apex, corners = robot_tents(state, i)
    if not len(paths):
        return None, np.inf, None
    cost = state.cost(i, polyline_lengths(paths), 0.0)
    leave = arc_lengths(paths)[np.arange(len(paths)), apex - 1]
    grid = quadratic_grid(state.max_wait, 24)
    met = _base_meetings(state, i, near, grid)
    within = corners <= state.n_wp
    fallback = None
    for over, budget in enumerate((within, ~within)):
        if not budget.any():
            continue
        tents = _Tents(paths[budget], apex[budget], cost[budget], leave[budget])
        zero = np.zeros(tents.paths.shape[:2])
        d, first = _untimed(state, tents, near, met[0])
        short = np.maximum(state.sep - d, 0.0).sum(axis=1)
        j = int(np.argmin(short))
        if fallback is None or short[j] < fallback[0]:
            blocker = int(near[int(np.argmax(state.sep - d[j]))])
            fallback = (float(short[j]), blocker, tents.paths[j], zero[j])
        clear = d.min(axis=1) >= state.need
        options = []
        if clear.any():
            c = int(np.argmin(np.where(clear, tents.cost, np.inf)))
            options.append((tents.cost[c], tents.paths[c], zero[c]))
        limit = min(bound, options[0][0] if options else np.inf)
        if state.timing != "none":
            options += _timed(state, tents, near, grid, met, first, limit)
        if options:
            _, path, dwell = min(options, key=lambda o: o[0])
            if dwell.any():
                dwell = refine(state, path, dwell, near)
            total = float(state.cost(i, polyline_lengths(path), dwell.sum()))
            return Choice(path, dwell, True, True, over=bool(over)), total, fallback
    return None, np.inf, fallback


def _base_meetings(state: PlanState, i: int, near: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """When robot ``i``'s base path first meets a near robot, with each delay (0, then ``grid``).

    A tent is the base path until it leaves it, so it cannot clear a conflict that the base
    path (with the same delay) meets before that.
    """
    base = state.base[i]
    lead = np.zeros((1 if state.timing == "none" else 1 + len(grid), len(base)))
    lead[1:, 0] = grid[: len(lead) - 1]
    db, wb = state.check(np.broadcast_to(base, (len(lead), *base.shape)), lead, near, True)
    return np.where(db < state.need, wb, np.inf).min(axis=1) + 1e-9 * state.size


def _untimed(
    state: PlanState, tents: _Tents, near: np.ndarray, met: float
) -> tuple[np.ndarray, np.ndarray]:
    """Distances ``(C, P)`` of the tents without waiting, and each one's first conflict.

    A tent leaving the base path after the base path's first meeting (``met``) is surely in
    conflict: it gets distance 0 and is not checked.
    """
    P = tents.paths
    zero = np.zeros(P.shape[:2])
    live = tents.leave <= met
    d = np.zeros((len(P), len(near)))
    when = np.full((len(P), len(near)), -np.inf)
    if live.any():
        d[live], when[live] = state.check(P[live], zero[live], near, True)
    return d, np.where(d < state.need, when, np.inf).min(axis=1)


def _timed(
    state: PlanState,
    tents: _Tents,
    near: np.ndarray,
    grid: np.ndarray,
    met: np.ndarray,
    first: np.ndarray,
    limit: float,
) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Clear tents with a delay, then (``timing="waits"``) with a wait at the apex.

    Each ``(cost, path, dwell)`` found is cheaper than ``limit`` and than the one before. A
    delayed tent is tried only when the base path with that delay meets no one before the
    tent leaves it (``met``); a wait at the apex only when the tent without it meets no one
    before the apex (``first``). At most :data:`MAX_TIMED_TENTS` candidates per kind.
    """
    P, A, C, L = tents.paths, tents.apex, tents.cost, tents.leave
    cheap = np.flatnonzero(C < limit)
    if not len(cheap):
        return []
    k, g = P.shape[1], len(grid)
    at_apex = arc_lengths(P)[np.arange(len(P)), A] + 1e-9 * state.size
    out = []
    for slot in [0] + ([1] if state.timing == "waits" else []):
        pool = cheap if slot == 0 else cheap[at_apex[cheap] <= first[cheap]]
        if len(pool) * g > MAX_TIMED_TENTS:  # spread a subset over the path
            pool = pool[:: int(np.ceil(len(pool) * g / MAX_TIMED_TENTS))]
        reps = np.repeat(pool, g)
        step = np.tile(np.arange(g), len(pool))
        use = C[reps] + grid[step] < limit
        if slot == 0:  # delayed: the base path with that delay meets no one first
            use &= grid[step] + L[reps] <= met[1 + step]
        reps, step = reps[use], step[use]
        if not len(reps):
            continue
        dw = np.zeros((len(reps), k))
        col = np.zeros(len(reps), dtype=int) if slot == 0 else A[reps]
        dw[np.arange(len(reps)), col] = grid[step]
        cost = C[reps] + grid[step]
        ok = state.check(P[reps], dw, near).min(axis=1) >= state.need
        if ok.any():
            c = int(np.argmin(np.where(ok, cost, np.inf)))
            out.append((cost[c], P[reps[c]], dw[c]))
            limit = min(limit, cost[c])
    return out


def corridor_path(state: PlanState, i: int, others: np.ndarray) -> np.ndarray | None:
    """Robot ``i``'s shortest path avoiding the swept corridors of ``others`` (waypoints).

    Each corridor is the other robot's polyline grown to ``min_separation`` (as an
    obstacle, before the arena's inflation), with discs around robot ``i``'s start and
    target cut out (it must be able to leave and arrive). The path is searched in a window
    around robot ``i``'s shortest path and returned as ``n_waypoints`` waypoints; None when
    there is no such path or its waypoints enter an obstacle.
    """
    if not len(others):
        return None
    arena = state.arena
    grow = max(state.need - arena.inflation, 1e-9 * state.size)
    keep = 1.2 * (state.need + arena.inflation)
    ends = shapely.points(np.stack([arena.starts[i], arena.targets[i]]))
    cut = shapely.union_all(shapely.buffer(ends, keep, quad_segs=4))
    polys = []
    for j in others:  # the few robots it meets
        band = shapely.buffer(state.lines[j], grow, quad_segs=2).difference(cut)
        for part in getattr(band, "geoms", [band]):
            if part.geom_type == "Polygon" and not part.is_empty and part.area > 0:
                polys.append(shapely.Polygon(part.exterior))
    if not polys:
        return None
    # a window around the shortest path: a path in it avoids every obstacle left out
    base = state.base[i]
    margin = max(8.0 * state.sep, 0.2 * float(polyline_lengths(base)))
    xmin, ymin, xmax, ymax = arena.bounds
    lo = np.maximum(base.min(axis=0) - margin, (xmin, ymin))
    hi = np.minimum(base.max(axis=0) + margin, (xmax, ymax))
    window = shapely.box(*lo, *hi)
    inflated = np.array(arena.inflated, dtype=object)
    hit = shapely.intersects(inflated, window) if len(inflated) else np.zeros(0, bool)
    obstacles = [arena.obstacles[j] for j in np.flatnonzero(hit)]
    polys = [p for p in polys if p.intersects(window)]
    try:
        sub = arena.with_(
            bounds=(*lo, *hi),
            obstacles=[*obstacles, *polys],
            robots=[(arena.starts[i], arena.targets[i])],
            name=None,
            metadata={},
        )
        _, path = shortest_path(sub, 0)
    except ValueError:
        return None
    if len(path) - 2 > state.n_wp:
        path = merge_corners(sub, path, state.n_wp)
    out = np.empty((state.n_wp + 2, 2))
    out[0], out[-1] = path[0], path[-1]
    out[1:-1] = reference_waypoints(path, state.n_wp)
    if interior_length(out[:-1], out[1:], state.edges).sum() > 0:
        return None
    return out
