"""Prioritized planning: a constructive, collision-free start for many robots in continuous space.

Robots are planned one at a time in a priority order; each keeps clear of every robot planned
before it (their timed trajectories are fixed) and ignores the robots planned after it.

Default order
    Longest exact single-robot shortest path first (ties: lower robot index). A long robot has
    the least room to wait, and the robots planned late are the ones that wait or detour.

One robot
    Every choice is a *candidate*: a polyline and a dwell (departure delay and waits). All
    candidates of a stage are checked at once, exactly, against the planned robots that can
    come near (:func:`problems._pairs.pair_closest`, closest approach of two timed trajectories;
    a robot waits at its start before leaving and at its target after arriving). A candidate
    is *clear* when every such distance is at least ``min_separation * (1 + 1e-6)``. Stages:

    1. the exact shortest path, as ``n_waypoints`` waypoints (like
       :class:`problems.sampling.ReferencePathSampling`), with a departure delay, a wait at one
       waypoint, or both, on quadratic time grids up to ``max_wait`` (the earliest-arrival
       search); the clear candidate that arrives first is then refined (each nonzero delay or
       wait is lowered to the smallest clear value, to ``1/1024`` of its grid value);
    2. if that needs any wait: *tent detours* of the (corner-merged) shortest path: the part
       between arc lengths ``s - h`` and ``s + h`` is replaced by two legs to an apex offset by
       ``a`` along the path's normal at ``s``, for ``s`` on a grid along the whole path (not
       only at the meeting: a robot can step into a side aisle), ``|a|`` a few separations and
       ``h`` 1-8 separations; tents entering the inflated obstacles
       (:func:`problems.geometry.interior_length`) or leaving the bounds are dropped; first
       without waiting, then (timing allowed) with a delay or a wait *at the apex*, so a robot
       can step aside and let another pass;
    3. the candidate that arrives first (length plus waits) wins; detours needing more corners
       than ``n_waypoints`` are used only when nothing else is clear (the robot is then listed
       in :attr:`Plan.over_corners`: its polyline is simplified by
       :func:`problems.sampling.merge_corners`, and may conflict).

    With ``timing="none"`` (the paper's model) only stage 1 without waits and untimed tents
    are available; with ``"departure"`` only delays.

Lanes (keep right; option ``lanes``, default on)
    In an aisle at least two separations wide but too narrow to pass a robot on its centre
    line, the first planned robot of a head-on pair takes the centre line and its partner can
    only wait in a side opening, or outside, until it has passed.
    So when a robot's best candidate costs more than :data:`LANE_TRIGGER` separations, a
    planned robot ``j`` it meets head-on (:data:`HEAD_ON_ANGLE`) is moved to a *lane*
    (:func:`lane_paths`: its path, or one long segment of it, shifted right by just over
    ``min_separation / 2``; obstacle-free, inside the bounds, within ``n_waypoints`` corners)
    that is clear of every other planned robot (also those planned after ``j``: the plan
    stays pairwise clear), and the robot is planned beside it, on its shortest path or its
    own lane. This replaces its candidate when the two together cost less (waits plus
    ``detour_cost`` times extra length). Lanes are tried after the detours, and only then:
    trying them first whenever the wait is long was faster and shortened warehouse_swap20/50
    but lengthened ring_swap6's plan (1.15 % -> 1.65 % over the shortest paths).

Speed
    Before the exact kernel, a space-time broad phase (:func:`problems._pairs.window_boxes`)
    drops the (candidate, robot) pairs whose boxes never come within the separation;
    trajectories lose repeated breakpoints (zero waits) and points passed straight through;
    a wait at a waypoint is only tried when the trajectory without it has no conflict before
    that waypoint (a wait cannot change what happens before it), likewise at a tent's apex.

Restarts
    If no candidate is clear, the robot that blocks the best candidate most is found and the
    failed robot is moved to just before it in the order; planning resumes from there (the
    plans of the robots before it are kept). At most ``max_restarts`` times; after that a
    robot that cannot be cleared takes its least-conflicting candidate.

The result (:class:`Plan`) is checked at the end, independently of the search: every pair with
:func:`problems.geometry.close_pairs` on the timed trajectories, every path with
:func:`problems.geometry.interior_length`.

:class:`PrioritizedSampling` offers the plan to any pymoo algorithm, with perturbations of it.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
import shapely.ops
from pymoo.core.sampling import Sampling

from ._pairs import MAX_WINDOWS, Legs, pair_closest, window_boxes
from .arena import Arena
from .geometry import close_pairs, interior_length, prepare_edges
from .problem import TIMINGS, resolve_max_wait
from .sampling import merge_corners, reference_waypoints
from .shortest_path import shortest_path
from .trajectory import arc_lengths, polyline_lengths, positions_at, schedule

__all__ = [
    "Plan",
    "PrioritizedSampling",
    "check_plan",
    "lane_paths",
    "prioritized_plan",
    "tent_paths",
]

#: Relative safety margin on ``min_separation`` used while planning.
MARGIN = 1e-6
#: Tent amplitudes (multiples of the separation, both signs) and half-widths.
TENT_AMPLITUDES = (1.02, 1.25, 1.5, 2.0, 3.0, 4.0)
TENT_HALF_WIDTHS = (1.0, 2.0, 4.0, 8.0)
#: Most tent centres along one path.
MAX_TENT_CENTRES = 48
#: Most (tent, wait) candidates of one timed tent search.
MAX_TIMED_TENTS = 20000
#: The corridor path is tried when waiting and tents cost more than this many separations.
CORRIDOR_TRIGGER = 2.0
#: Lanes: a robot whose best plan costs more than ``LANE_TRIGGER`` separations tries lanes.
LANE_TRIGGER = 2.0
#: Lane ramp lengths (multiples of the separation): run from the path onto its lane.
LANE_RAMPS = (8.0, 4.0, 2.0)
#: Two robots meet head-on when their velocities point more than this many degrees apart.
HEAD_ON_ANGLE = 135.0
#: Most lanes kept per robot, and most planned robots moved to a lane for one robot.
MAX_LANES = 4
LANE_PARTNERS = 2
#: Tries of :class:`PrioritizedSampling` (noise halved each time) to keep a perturbed path
#: out of the obstacles before it falls back to the plan's path.
FREE_TRIES = 4
#: Pair rows per exact check block (bounds the memory of one check).
_PAIR_BLOCK = 1 << 16
#: Boxes per block of the space-time broad phase of one check.
_BOX_BLOCK = 1 << 18
#: Velocity difference below which a waypoint is passed straight through (unit speed).
_STRAIGHT = 1e-12


@dataclass(frozen=True)
class Plan:
    """A prioritized plan: polylines and timing of every robot, and its exact check.

    Attributes
    ----------
    paths : ndarray, shape (R, n_waypoints + 2, 2)
        Start, interior waypoints, target of each robot.
    delays : ndarray, shape (R,)
        Departure delays (0 with ``timing="none"``).
    waits : ndarray, shape (R, n_waypoints)
        Waits at the waypoints (0 unless ``timing="waits"``).
    order : ndarray, shape (R,)
        The priority order finally used (first planned first).
    feasible : bool
        True when no pair is closer than ``min_separation`` and no path enters an obstacle.
    conflicts : ndarray, shape (n, 2)
        Robot pairs ``a < b`` closer than ``min_separation`` (exact).
    in_obstacles : ndarray
        Robots whose polyline has length inside the inflated obstacles.
    over_corners : tuple of int
        Robots whose chosen detour needed more corners than ``n_waypoints``.
    restarts : int
        How often the order was changed.
    lanes : int
        How often a planned robot was moved to a lane (see :func:`prioritized_plan`).
    alternatives : tuple
        ``(robot, path, delay, waits)``: for robots that waited, their best clear detour;
        for robots that detoured, their best clear wait on the shortest path (each clear of
        the robots planned before it). Used for the variants of :class:`PrioritizedSampling`.
    """

    paths: np.ndarray
    delays: np.ndarray
    waits: np.ndarray
    order: np.ndarray
    feasible: bool
    conflicts: np.ndarray
    in_obstacles: np.ndarray
    over_corners: tuple[int, ...] = ()
    restarts: int = 0
    alternatives: tuple = field(default=(), repr=False)
    lanes: int = 0

    @property
    def length(self) -> float:
        """Total length of all polylines."""
        return float(polyline_lengths(self.paths).sum())

    @property
    def arrivals(self) -> np.ndarray:
        """Arrival time of each robot (length plus delay and waits)."""
        return polyline_lengths(self.paths) + self.delays + self.waits.sum(axis=1)

    @property
    def makespan(self) -> float:
        """Latest arrival."""
        return float(self.arrivals.max())


def check_plan(
    arena: Arena, paths: np.ndarray, delays: np.ndarray, waits: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Exact check of one plan: conflicting robot pairs and robots inside obstacles.

    Parameters
    ----------
    arena : Arena
    paths : ndarray, shape (R, K, 2)
    delays : ndarray, shape (R,)
    waits : ndarray, shape (R, K - 2)

    Returns
    -------
    conflicts : ndarray, shape (n, 2)
        Pairs ``a < b`` whose exact closest approach is below ``arena.min_separation``.
    in_obstacles : ndarray
        Robots with a positive length inside ``arena.blocked``.
    """
    paths = np.asarray(paths, dtype=float)
    times, points = schedule(paths, delays, waits)
    pairs = close_pairs(points[None], arena.min_separation, times[None])
    conflicts = np.column_stack([pairs.a, pairs.b]).astype(int)
    inside = interior_length(paths[:, :-1].reshape(-1, 2), paths[:, 1:].reshape(-1, 2), arena.edges)
    inside = inside.reshape(len(paths), -1).sum(axis=1)
    return conflicts, np.flatnonzero(inside > 0)


# --- candidates -------------------------------------------------------------------------------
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


def lane_paths(base: np.ndarray, offset: float, ramps: Sequence[float]) -> list[np.ndarray]:
    """Lane variants of a polyline: parts of it shifted to its right by ``offset``.

    For every ramp length ``r`` (longest useful first): the whole path between arc lengths
    ``r`` and ``length - r`` shifted right (mitred corners), joined straight to the start and
    the target; and, for every segment longer than ``4 r`` (when the path has several), that
    segment alone shifted right between ``r`` from its ends. Two robots going opposite ways
    on the same line, each on its lane, pass ``2 offset`` apart. Obstacles are not checked.

    Parameters
    ----------
    base : ndarray, shape (K, 2)
    offset : float
        Shift to the right of the direction of travel, ``> 0``.
    ramps : sequence of float
        Ramp lengths ``> 0``.

    Returns
    -------
    list of ndarray
        Polylines ``(K', 2)`` from ``base[0]`` to ``base[-1]`` (no repeated points).

    Examples
    --------
    >>> lane = lane_paths(np.array([[0.0, 0.0], [10.0, 0.0]]), 0.5, [2.0])[0]
    >>> lane.tolist()
    [[0.0, 0.0], [2.0, -0.5], [8.0, -0.5], [10.0, 0.0]]
    """
    base = np.asarray(base, dtype=float)
    keep = np.ones(len(base), dtype=bool)
    keep[1:] = np.any(np.diff(base, axis=0) != 0, axis=1)
    base = base[keep]
    if len(base) < 2:
        return []
    line = shapely.LineString(base)
    total = line.length
    cum = arc_lengths(base)
    seg = np.diff(base, axis=0) / np.diff(cum)[:, None]
    right = np.column_stack([seg[:, 1], -seg[:, 0]])
    out = []
    for r in ramps:
        if total > 3.0 * r:
            mid = shapely.ops.substring(line, r, total - r)
            off = shapely.offset_curve(mid, -offset, join_style="mitre", mitre_limit=4.0)
            if off.geom_type == "LineString" and not off.is_empty:
                out.append(np.vstack([base[:1], np.asarray(off.coords)[:, :2], base[-1:]]))
        if len(base) > 2:
            for k in np.flatnonzero(np.diff(cum) > 4.0 * r):
                a = base[k] + r * seg[k] + offset * right[k]
                b = base[k + 1] - r * seg[k] + offset * right[k]
                out.append(np.vstack([base[: k + 1], a, b, base[k + 1 :]]))
    return out


def _quadratic_grid(top: float, n: int) -> np.ndarray:
    """``n`` values in ``(0, top]``, quadratically spaced (fine near 0)."""
    return top * (np.arange(1, n + 1) / n) ** 2


def _pad(times: np.ndarray, points: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Trajectories padded to ``m`` breakpoints by repeating the last one."""
    extra = m - times.shape[1]
    if extra <= 0:
        return times, points
    t = np.concatenate([times, np.repeat(times[:, -1:], extra, axis=1)], axis=1)
    p = np.concatenate([points, np.repeat(points[:, -1:], extra, axis=1)], axis=1)
    return t, p


def _distances(
    cand_t: np.ndarray, cand_p: np.ndarray, near_t: np.ndarray, near_p: np.ndarray, reach: float
) -> tuple[np.ndarray, np.ndarray]:
    """Closest approach of every candidate to every near robot and its time, both ``(C, P)``.

    The candidates are compressed here (:func:`_compress`); the near robots come compressed.

    Exact for every pair that comes within ``reach``; a pair whose space-time boxes (see
    :func:`problems._pairs.window_boxes`) never come within ``reach`` is not computed and gets
    distance ``inf`` (time ``inf``).
    """
    c, n = len(cand_t), len(near_t)
    d_out = np.full((c, n), np.inf)
    t_out = np.full((c, n), np.inf)
    if n == 0 or c == 0:
        return d_out, t_out
    cand_t, cand_p = _compress(cand_t, cand_p)
    m = max(cand_t.shape[1], near_t.shape[1])
    cand_t, cand_p = _pad(cand_t, cand_p, m)
    near_t, near_p = _pad(near_t, near_p, m)
    horizon = float(max(cand_t[:, -1].max(), near_t[:, -1].max()))
    h = max(4.0 * reach, horizon / MAX_WINDOWS, 1e-12)
    n_win = max(1, int(np.ceil(horizon / h)))
    nlo, nhi = window_boxes(near_t, near_p, h, n_win)  # (P, W, 2)
    nlo, nhi = nlo - reach, nhi + reach
    per = max(1, _BOX_BLOCK // (n * n_win))
    rows, cols = [], []
    for c0 in range(0, c, per):  # blocks of candidates: bounded memory
        clo, chi = window_boxes(cand_t[c0 : c0 + per], cand_p[c0 : c0 + per], h, n_win)
        hit = (clo[:, None] <= nhi[None]) & (nlo[None] <= chi[:, None])  # (c, P, W, 2)
        r, q = np.nonzero(np.all(hit, axis=3).any(axis=2))
        rows.append(r + c0)
        cols.append(q)
    ra, rb = np.concatenate(rows), np.concatenate(cols)
    for r0 in range(0, len(ra), _PAIR_BLOCK):  # blocks of pairs: bounded memory
        a, b = ra[r0 : r0 + _PAIR_BLOCK], rb[r0 : r0 + _PAIR_BLOCK]
        used, inv = np.unique(a, return_inverse=True)
        legs = Legs(np.concatenate([near_t, cand_t[used]]), np.concatenate([near_p, cand_p[used]]))
        d, t = pair_closest(legs, n + inv, b)
        d_out[a, b], t_out[a, b] = d, t
    return d_out, t_out


def _compact(times: np.ndarray, points: np.ndarray, keep: np.ndarray):
    """Rows reduced to their kept breakpoints, padded by repeating the last one."""
    counts = keep.sum(axis=1)
    k = int(counts.max())
    if k == times.shape[1]:
        return times, points
    order = np.argsort(~keep, axis=1, kind="stable")[:, :k]  # kept points first, in order
    rows = np.arange(len(times))[:, None]
    t, p = times[rows, order], points[rows, order]
    pad = np.arange(k)[None, :] >= counts[:, None]
    t = np.where(pad, times[:, -1:], t)
    p = np.where(pad[..., None], points[:, -1:], p)
    return t, p


def _compress(times: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same trajectories with fewer breakpoints (cheaper exact checks).

    Dropped: a breakpoint that repeats its predecessor (same time and point: a zero wait), then
    one between two legs of the same velocity (a waypoint passed straight through). The last
    breakpoint always stays; rows are padded to a common size.
    """
    if times.shape[1] <= 2:
        return times, points
    keep = np.ones(times.shape, dtype=bool)
    keep[:, 1:] = (np.diff(times, axis=1) > 0) | np.any(np.diff(points, axis=1) != 0, axis=2)
    keep[:, -1] = True
    times, points = _compact(times, points, keep)
    if times.shape[1] <= 2:
        return times, points
    dt = np.diff(times, axis=1)
    vel = np.diff(points, axis=1) / np.where(dt > 0, dt, 1.0)[..., None]
    straight = (dt[:, 1:] > 0) & (dt[:, :-1] > 0)
    straight &= np.all(np.abs(vel[:, 1:] - vel[:, :-1]) <= _STRAIGHT, axis=2)
    keep = np.ones(times.shape, dtype=bool)
    keep[:, 1:-1] = ~straight
    return _compact(times, points, keep)


@dataclass
class _Choice:
    """One robot's chosen candidate: polyline (any number of points) and dwell per point."""

    path: np.ndarray
    dwell: np.ndarray
    clear: bool
    detour: bool
    over: bool = False
    blocker: int = -1  # near robot (position in `near`) that blocks most, when not clear

    @property
    def arrival(self) -> float:
        return float(polyline_lengths(self.path) + self.dwell.sum())


class _Planner:
    """State of one planning run: the arena, the robots' references, the planned trajectories."""

    def __init__(
        self,
        arena: Arena,
        n_waypoints: int,
        timing: str,
        max_wait: float,
        detour_cost: float,
        lanes: bool = True,
    ) -> None:
        self.arena = arena
        # two robots on opposite lanes are just over min_separation apart
        self.lane_offset = 0.5 * arena.min_separation * (1.0 + 10 * MARGIN) if lanes else 0.0
        self._lanes: dict[int, list[np.ndarray]] = {}
        self.chosen: dict[int, _Choice] = {}
        #: planned trajectories with fewer breakpoints (:func:`_compress`), ``(1, M_i)`` each
        self.packed: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.detour_cost = detour_cost
        xmin, ymin, xmax, ymax = arena.bounds
        self._size = max(xmax - xmin, ymax - ymin)
        self.n_wp = n_waypoints
        self.timing = timing
        self.max_wait = max_wait
        self.sep = arena.min_separation
        self.need = self.sep * (1.0 + MARGIN)
        self.edges = prepare_edges(arena.edges)
        n = arena.n_robots
        self.base: list[np.ndarray] = []
        self.ref = np.empty((n, n_waypoints + 2, 2))
        for i in range(n):
            _, path = shortest_path(arena, i)
            if len(path) - 2 > n_waypoints:
                path = merge_corners(arena, path, n_waypoints)
            self.base.append(path)
            self.ref[i, 0], self.ref[i, -1] = arena.starts[i], arena.targets[i]
            self.ref[i, 1:-1] = reference_waypoints(path, n_waypoints)
        self.ref_len = polyline_lengths(self.ref)
        m = 2 * (n_waypoints + 2)
        self.times = np.zeros((n, m))
        self.points = np.zeros((n, m, 2))
        self.lines = np.empty(n, dtype=object)

    # -- near robots -------------------------------------------------------------------------
    def near(self, planned: Sequence[int], path: np.ndarray, reach: float) -> np.ndarray:
        """Planned robots whose polyline comes within ``reach`` of ``path``."""
        if not len(planned):
            return np.zeros(0, dtype=int)
        idx = np.asarray(planned, dtype=int)
        hit = shapely.dwithin(self.lines[idx], shapely.linestrings(path), reach)
        return idx[hit]

    def check(
        self, paths: np.ndarray, dwell: np.ndarray, near: np.ndarray, with_times: bool = False
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Distances ``(C, P)`` of candidates (polylines ``(C, K, 2)``, dwell ``(C, K)``).

        ``inf`` for a pair that cannot come within ``min_separation``; with ``with_times`` also
        the time of each closest approach.
        """
        t, p = schedule(paths, dwell[:, 0], dwell[:, 1:-1])
        rows = [self.packed[int(j)] for j in near]
        m = max((r[0].shape[1] for r in rows), default=2)
        padded = [_pad(*r, m) for r in rows]
        near_t = np.concatenate([r[0] for r in padded]) if rows else np.zeros((0, m))
        near_p = np.concatenate([r[1] for r in padded]) if rows else np.zeros((0, m, 2))
        d, when = _distances(t, p, near_t, near_p, self.need)
        return (d, when) if with_times else d

    # -- timing grids --------------------------------------------------------------------------
    def dwell_grid(self, path: np.ndarray, near: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Dwell candidates ``(C, K)`` of one polyline and their distances ``(C, P)``.

        None, a delay, a wait at one waypoint, or a (coarser) delay and a wait. A wait at
        waypoint ``j`` leaves the trajectory unchanged until the robot reaches ``j``, so it is
        tried only when the same trajectory without it (delay alone, or nothing) has its first
        conflict no earlier than that (bounded by its earliest closest approach below the
        separation): the others cannot be clear and are not checked.
        """
        k = len(path)
        first = np.zeros((1, k))
        if self.timing != "none":
            fine = _quadratic_grid(self.max_wait, 32)
            delays = np.zeros((len(fine), k))
            delays[:, 0] = fine
            first = np.concatenate([first, delays])
        d, when = self.check(np.broadcast_to(path, (len(first), k, 2)), first, near, True)
        if self.timing != "waits" or k < 3:
            return first, d
        bound = np.where(d < self.need, when, np.inf).min(axis=1)  # first conflict, at most
        if not np.isfinite(bound[0]):  # clear without waiting
            return first, d
        reach = arc_lengths(path)[1:-1] + 1e-9 * self._size  # time of reaching each waypoint
        rows = []
        for j in np.flatnonzero(reach <= bound[0]) + 1:  # a wait alone at waypoint j
            w = np.zeros((len(fine), k))
            w[:, j] = fine
            rows.append(w)
        coarse = np.arange(3, len(fine), 4)  # every fourth delay
        for c in coarse:
            if not np.isfinite(bound[1 + c]):
                continue
            for j in np.flatnonzero(fine[c] + reach <= bound[1 + c]) + 1:
                both = np.zeros((len(coarse), k))
                both[:, 0] = fine[c]
                both[:, j] = fine[coarse]
                rows.append(both)
        if not rows:
            return first, d
        more = np.concatenate(rows)
        d2 = self.check(np.broadcast_to(path, (len(more), k, 2)), more, near)
        return np.concatenate([first, more]), np.concatenate([d, d2])

    def refine(self, path: np.ndarray, dwell: np.ndarray, near: np.ndarray) -> np.ndarray:
        """Lower each nonzero entry of a clear dwell to its smallest clear value."""
        dwell = dwell.copy()
        for j in np.flatnonzero(dwell > 0):
            lo, hi = 0.0, dwell[j]
            for _ in range(2):  # two passes of 32 steps: resolution hi / 1024
                vals = np.linspace(lo, hi, 33)
                cand = np.repeat(dwell[None], len(vals), axis=0)
                cand[:, j] = vals
                paths = np.broadcast_to(path, (len(vals), *path.shape))
                ok = self.check(paths, cand, near).min(axis=1, initial=np.inf) >= self.need
                first = int(np.argmax(ok))  # ok[-1] holds: hi is clear
                if first == 0:
                    hi = vals[0]
                    break
                lo, hi = vals[first - 1], vals[first]
            dwell[j] = hi
        return dwell

    # -- one robot -------------------------------------------------------------------------------
    def tents(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Obstacle-free tent detours of robot ``i``'s base path: paths, apex index, corners."""
        base = self.base[i]
        total = float(polyline_lengths(base))
        k = len(base)
        if total <= 0:
            return np.zeros((0, k + 3, 2)), np.zeros(0, int), np.zeros(0, int)
        n_c = int(min(MAX_TENT_CENTRES, max(1, total / (0.5 * self.sep))))
        centres = total * (np.arange(n_c) + 0.5) / n_c
        amps = self.need * np.array(TENT_AMPLITUDES)
        amps = np.concatenate([amps, -amps])
        halves = self.sep * np.array(TENT_HALF_WIDTHS)
        s, a, h = (g.ravel() for g in np.meshgrid(centres, amps, halves, indexing="ij"))
        paths, apex, corners = tent_paths(base, s, a, h)
        xmin, ymin, xmax, ymax = self.arena.bounds
        top = paths[np.arange(len(paths)), apex]
        ok = (top[:, 0] >= xmin) & (top[:, 0] <= xmax) & (top[:, 1] >= ymin) & (top[:, 1] <= ymax)
        paths, apex, corners = paths[ok], apex[ok], corners[ok]
        # only the two legs to the apex are new: the rest lies on the (obstacle-free) base path
        rows = np.arange(len(paths))
        ends = np.stack([paths[rows, apex - 1], paths[rows, apex + 1]], axis=1)  # (C, 2, 2)
        tops = np.repeat(paths[rows, apex][:, None], 2, axis=1)
        inside = interior_length(ends.reshape(-1, 2), tops.reshape(-1, 2), self.edges)
        free = inside.reshape(len(paths), 2).sum(axis=1) <= 0.0
        return paths[free], apex[free], corners[free]

    def cost(self, i: int, length: np.ndarray, waited: np.ndarray) -> np.ndarray:
        """Cost of candidates of robot ``i``: waits plus ``detour_cost`` times the extra length."""
        return waited + self.detour_cost * np.maximum(length - self.ref_len[i], 0.0)

    def wait_stage(self, i: int, path: np.ndarray, near: np.ndarray, detour: bool):
        """Best clear timing of one polyline ``(K, 2)``: (choice or None, its cost, fallback)."""
        dwell, d = self.dwell_grid(path, near)
        short = np.maximum(self.sep - d, 0.0).sum(axis=1)
        j = int(np.argmin(short))
        fallback = (float(short[j]), int(near[int(np.argmax(self.sep - d[j]))]), path, dwell[j])
        clear = d.min(axis=1) >= self.need
        if not clear.any():
            return None, np.inf, fallback
        best = int(np.argmin(np.where(clear, dwell.sum(axis=1), np.inf)))
        dw = self.refine(path, dwell[best], near) if dwell[best].any() else dwell[best]
        cost = float(self.cost(i, polyline_lengths(path), dw.sum()))
        return _Choice(path, dw, True, detour), cost, fallback

    def plan_robot(
        self, i: int, planned: Sequence[int]
    ) -> tuple[_Choice, _Choice | None, tuple[int, _Choice] | None]:
        """Robot ``i``'s chosen candidate, an alternative of the other kind (or None), and the
        lane replan ``(j, choice of j)`` of a planned robot it relies on (or None)."""
        ref = self.ref[i]
        near = self.near(planned, ref, self.need)
        if not len(near):
            return _Choice(ref, np.zeros(len(ref)), True, False), None, None
        wait, wait_cost, fallback = self.wait_stage(i, ref, near, False)
        if wait is not None and wait_cost == 0:
            return wait, None, None
        chosen, best, other = self.options(i, planned, near, wait, wait_cost, fallback)
        if self.lane_offset > 0 and best > LANE_TRIGGER * self.sep:
            heads = self.head_on(ref, near)
            lane = self.lane_replan(i, planned, heads, best)
            if lane is not None:
                return lane[0], None, lane[1]
        return chosen, other, None

    def head_on(self, path: np.ndarray, near: np.ndarray) -> np.ndarray:
        """Robots of ``near`` that the shortest path (no waiting) meets head-on, nearest first.

        A meeting is a closest approach below the separation; head-on when the two velocities
        there point more than :data:`HEAD_ON_ANGLE` degrees apart (moving robots only).
        """
        zero = np.zeros((1, len(path)))
        d, when = self.check(path[None], zero, near, True)
        d, when = d[0], when[0]
        hit = np.flatnonzero(d < self.need)
        if not len(hit):
            return hit
        t_i, p_i = schedule(path[None], zero[:, 0], zero[:, 1:-1])
        step = 1e-6 * self._size
        keep = []
        for c in hit[np.argsort(d[hit])]:
            j = int(near[c])
            ts = np.array([when[c] - step, when[c] + step])
            vi = np.diff(positions_at(t_i[0], p_i[0], ts), axis=0)[0]
            vj = np.diff(positions_at(self.times[j], self.points[j], ts), axis=0)[0]
            norm = np.hypot(*vi) * np.hypot(*vj)
            if norm > 0 and vi @ vj < math.cos(math.radians(HEAD_ON_ANGLE)) * norm:
                keep.append(j)
        return np.asarray(keep, dtype=int)

    def options(self, i, planned, near, wait, wait_cost, fallback):
        """Best candidate of robot ``i`` (waits, corridor path, tents): choice, cost, other."""
        ref = self.ref[i]
        options = [] if wait is None else [(wait_cost, wait)]
        fallbacks = [fallback]
        # tent detours of the shortest path
        bound = min((c for c, _ in options), default=np.inf)
        near_t = self.near(planned, self.base[i], self.need * (1.0 + max(TENT_AMPLITUDES)))
        if len(near_t):
            tent, cost, fb = self.tent_stage(i, near_t, bound)
            if fb is not None:
                fallbacks.append(fb)
            if tent is not None:
                options.append((cost, tent))
        # the shortest path around the swept corridors of the robots it meets (costly: only
        # when waiting and tents cost more than CORRIDOR_TRIGGER separations)
        best = min((c for c, o in options if not o.over), default=np.inf)
        if best > CORRIDOR_TRIGGER * self.sep:
            d0 = self.check(ref[None], np.zeros((1, len(ref))), near)[0]
            around = self.corridor_path(i, near[d0 < self.need])
            if around is not None:
                near_c = self.near(planned, around, self.need)
                if len(near_c):
                    choice, cost, fb = self.wait_stage(i, around, near_c, True)
                    fallbacks.append(fb)
                else:
                    choice = _Choice(around, np.zeros(len(around)), True, True)
                    cost = float(self.cost(i, polyline_lengths(around), 0.0))
                if choice is not None:
                    options.append((cost, choice))
        if not options:
            short, blocker, path, dwell = min(fallbacks, key=lambda f: f[0])
            return _Choice(path, dwell, False, path is not ref, blocker=blocker), np.inf, None
        options.sort(key=lambda o: (o[1].over, o[0]))
        cost, chosen = options[0]
        other = [c for _, c in options[1:] if c.detour != chosen.detour and not c.over]
        return chosen, (np.inf if chosen.over else cost), (other[0] if other else None)

    def corridor_path(self, i: int, others: np.ndarray) -> np.ndarray | None:
        """Robot ``i``'s shortest path avoiding the swept corridors of ``others`` (waypoints).

        Each corridor is the other robot's polyline grown to ``min_separation`` (as an
        obstacle, before the arena's inflation), with discs around robot ``i``'s start and
        target cut out (it must be able to leave and arrive). None when there is no such path.
        """
        if not len(others):
            return None
        grow = max(self.need - self.arena.inflation, 1e-9 * self._size)
        keep = 1.2 * (self.need + self.arena.inflation)
        ends = shapely.points(np.stack([self.arena.starts[i], self.arena.targets[i]]))
        cut = shapely.union_all(shapely.buffer(ends, keep, quad_segs=4))
        polys = []
        for j in others:  # the few robots it meets
            band = shapely.buffer(self.lines[j], grow, quad_segs=2).difference(cut)
            for part in getattr(band, "geoms", [band]):
                if part.geom_type == "Polygon" and not part.is_empty and part.area > 0:
                    polys.append(shapely.Polygon(part.exterior))
        if not polys:
            return None
        # a window around the shortest path: a path in it avoids every obstacle left out
        base = self.base[i]
        margin = max(8.0 * self.sep, 0.2 * float(polyline_lengths(base)))
        xmin, ymin, xmax, ymax = self.arena.bounds
        lo = np.maximum(base.min(axis=0) - margin, (xmin, ymin))
        hi = np.minimum(base.max(axis=0) + margin, (xmax, ymax))
        window = shapely.box(*lo, *hi)
        inflated = np.array(self.arena.inflated, dtype=object)
        hit = shapely.intersects(inflated, window) if len(inflated) else np.zeros(0, bool)
        obstacles = [self.arena.obstacles[j] for j in np.flatnonzero(hit)]
        polys = [p for p in polys if p.intersects(window)]
        try:
            sub = self.arena.with_(
                bounds=(*lo, *hi),
                obstacles=[*obstacles, *polys],
                robots=[(self.arena.starts[i], self.arena.targets[i])],
                name=None,
                metadata={},
            )
            _, path = shortest_path(sub, 0)
        except ValueError:
            return None
        if len(path) - 2 > self.n_wp:
            path = merge_corners(sub, path, self.n_wp)
        out = np.empty((self.n_wp + 2, 2))
        out[0], out[-1] = path[0], path[-1]
        out[1:-1] = reference_waypoints(path, self.n_wp)
        p, q = out[:-1], out[1:]
        if interior_length(p, q, self.edges).sum() > 0:
            return None
        return out

    def tent_stage(self, i: int, near: np.ndarray, bound: float):
        """Best clear tent of robot ``i`` cheaper than ``bound``: (choice, cost, fallback)."""
        paths, apex, corners = self.tents(i)
        if not len(paths):
            return None, np.inf, None
        k = paths.shape[1]
        length = polyline_lengths(paths)
        base_cost = self.cost(i, length, 0.0)
        fallback = None
        within = corners <= self.n_wp
        # a tent leaves the base path at arc length `leave`: until then it is the base path, so
        # it cannot clear a conflict that the base path (with the same delay) meets before
        grid = _quadratic_grid(self.max_wait, 24)
        base, eps = self.base[i], 1e-9 * self._size
        lead = np.zeros((1 if self.timing == "none" else 1 + len(grid), len(base)))
        lead[1:, 0] = grid[: len(lead) - 1]
        db, wb = self.check(np.broadcast_to(base, (len(lead), *base.shape)), lead, near, True)
        met = np.where(db < self.need, wb, np.inf).min(axis=1) + eps  # (1 + delays,)
        leave = arc_lengths(paths)[np.arange(len(paths)), apex - 1]
        for over, budget in enumerate((within, ~within)):
            if not budget.any():
                continue
            P, A, C, L = paths[budget], apex[budget], base_cost[budget], leave[budget]
            zero = np.zeros((len(P), k))
            live = L <= met[0]
            d = np.zeros((len(P), len(near)))  # not live: surely in conflict
            when = np.full((len(P), len(near)), -np.inf)
            if live.any():
                d[live], when[live] = self.check(P[live], zero[live], near, True)
            # a wait at the apex cannot clear a conflict met before the apex (dwell_grid)
            first = np.where(d < self.need, when, np.inf).min(axis=1)
            at_apex = arc_lengths(P)[np.arange(len(P)), A] + 1e-9 * self._size
            short = np.maximum(self.sep - d, 0.0).sum(axis=1)
            j = int(np.argmin(short))
            if fallback is None or short[j] < fallback[0]:
                blocker = int(near[int(np.argmax(self.sep - d[j]))])
                fallback = (float(short[j]), blocker, P[j], zero[j])
            clear = d.min(axis=1) >= self.need
            options = []
            if clear.any():
                c = int(np.argmin(np.where(clear, C, np.inf)))
                options.append((C[c], P[c], zero[c]))
            limit = min(bound, options[0][0] if options else np.inf)
            cheap = np.flatnonzero(C < limit)
            if self.timing != "none" and len(cheap):
                g = len(grid)
                for slot in [0] + ([1] if self.timing == "waits" else []):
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
                    ok = self.check(P[reps], dw, near).min(axis=1) >= self.need
                    if ok.any():
                        c = int(np.argmin(np.where(ok, cost, np.inf)))
                        options.append((cost[c], P[reps[c]], dw[c]))
                        limit = min(limit, cost[c])
            if options:
                _, path, dwell = min(options, key=lambda o: o[0])
                if dwell.any():
                    dwell = self.refine(path, dwell, near)
                cost = float(self.cost(i, polyline_lengths(path), dwell.sum()))
                return _Choice(path, dwell, True, True, over=bool(over)), cost, fallback
        return None, np.inf, fallback

    # -- lanes -----------------------------------------------------------------------------------
    def lanes(self, i: int) -> list[np.ndarray]:
        """Robot ``i``'s obstacle-free lane paths (:func:`lane_paths`), shortest first."""
        if i not in self._lanes:
            ramps = self.sep * np.array(LANE_RAMPS)
            paths = lane_paths(self.base[i], self.lane_offset, ramps)
            xmin, ymin, xmax, ymax = self.arena.bounds
            keep = []
            for p in paths:
                inside = (p[:, 0] >= xmin) & (p[:, 0] <= xmax) & (p[:, 1] >= ymin)
                if len(p) - 2 > self.n_wp or not np.all(inside & (p[:, 1] <= ymax)):
                    continue
                if interior_length(p[:-1], p[1:], self.edges).sum() <= 0.0:
                    keep.append(p)
            keep.sort(key=lambda p: float(polyline_lengths(p)))
            self._lanes[i] = keep[:MAX_LANES]
        return self._lanes[i]

    def _timed(
        self, i: int, path: np.ndarray, planned: Sequence[int], dwell: np.ndarray, full: bool
    ):
        """Robot ``i`` on ``path`` clear of ``planned``: (choice or None, cost).

        First with ``dwell`` (``(K,)``); if that is not clear and ``full``, the best clear timing
        of :meth:`wait_stage`.
        """
        near = self.near(planned, path, self.need)
        d = self.check(path[None], dwell[None], near)[0]
        if d.min(initial=np.inf) >= self.need:
            cost = float(self.cost(i, polyline_lengths(path), dwell.sum()))
            return _Choice(path, dwell, True, True), cost
        if not full:
            return None, np.inf
        choice, cost, _ = self.wait_stage(i, path, near, True)
        return choice, cost

    def lane_replan(self, i: int, planned: Sequence[int], blockers: np.ndarray, best: float):
        """Move a planned robot ``j`` it meets to a lane and robot ``i`` beside it.

        For each blocker ``j`` (met head-on, nearest first, at most :data:`LANE_PARTNERS`)
        and each lane of ``j`` (shortest first) that is clear, with ``j``'s departure delay
        and no waits, of every other planned robot (also those planned after ``j``, so the
        plan stays pairwise clear), robot ``i`` is planned on its shortest path and its own
        lanes without waiting, else (beside the first such lane of ``j`` only) on its own lanes
        with the waits of :meth:`wait_stage`. The first such
        pair whose extra cost (``i``'s cost plus the rise of ``j``'s) is below ``best`` is
        returned as ``(choice of i, (j, choice of j))``, ``j``'s trajectory already stored;
        None (nothing changed) otherwise.
        """
        own = [self.ref[i], *self.lanes(i)]
        if len(own) == 1 or not len(blockers):
            return None
        for j in (int(r) for r in blockers[:LANE_PARTNERS]):
            old = self.chosen[j]
            old_cost = float(self.cost(j, polyline_lengths(old.path), old.dwell.sum()))
            others = [r for r in planned if r != j]
            first = True  # with waits only beside the first lane of j that is clear
            for lane in self.lanes(j):
                dwell = np.zeros(len(lane))
                dwell[0] = old.dwell[0]
                cj, cost_j = self._timed(j, lane, others, dwell, False)
                if cj is None or cost_j - old_cost >= best:
                    continue
                rise = cost_j - old_cost
                state = (
                    self.times[j][None].copy(),
                    self.points[j][None].copy(),
                    self.lines[j],
                    old,
                )
                self.finish(j, cj)
                found = None
                for full in (False, True) if first else (False,):
                    for path in own[1:] if full else own:  # waits: on its own lanes only
                        top = best if found is None else found[0]
                        if self.cost(i, polyline_lengths(path), 0.0) + rise >= top:
                            continue
                        ci, cost_i = self._timed(i, path, planned, np.zeros(len(path)), full)
                        if ci is not None and cost_i + rise < top:
                            found = (cost_i + rise, ci)
                    if found is not None:
                        return found[1], (j, cj)
                self.times[j], self.points[j], self.lines[j], self.chosen[j] = (
                    state[0][0],
                    state[1][0],
                    *state[2:],
                )
                self.packed[j] = _compress(*state[:2])
                first = False
        return None

    # -- storing -----------------------------------------------------------------------------
    def finish(self, i: int, choice: _Choice) -> tuple[np.ndarray, float, np.ndarray, bool]:
        """Robot ``i``'s choice as ``n_waypoints`` waypoints: path, delay, waits, over budget."""
        self.chosen[i] = choice
        path, dwell = choice.path, choice.dwell
        keep = np.ones(len(path), dtype=bool)
        keep[1:] = np.any(path[1:] != path[:-1], axis=1)
        # dwell of a removed duplicate goes to the point it repeats
        owner = np.maximum.accumulate(np.where(keep, np.arange(len(path)), 0))
        dw = np.zeros(len(path))
        np.add.at(dw, owner, dwell)
        path, dw = path[keep], dw[keep]
        over = len(path) - 2 > self.n_wp
        if over:
            merged = merge_corners(self.arena, path, self.n_wp)
            same = np.all(merged[:, None] == path[None], axis=2)  # (k', k): surviving points
            dw = np.where(same.any(axis=1), dw[np.argmax(same, axis=1)], 0.0)
            path = merged
        full = np.empty((self.n_wp + 2, 2))
        full[0], full[-1] = path[0], path[-1]
        full[1:-1] = reference_waypoints(path, self.n_wp)
        waits = np.zeros(self.n_wp)
        pos = 1
        for j in range(1, len(path) - 1):  # corners of one robot: at most n_waypoints
            hits = np.flatnonzero(np.all(full[pos:-1] == path[j], axis=1))
            if len(hits):
                pos += int(hits[0])
                waits[pos - 1] += dw[j]
                pos += 1
        t, p = schedule(full, dw[0], waits)
        self.times[i], self.points[i] = t, p
        self.packed[i] = _compress(t[None], p[None])
        self.lines[i] = shapely.linestrings(full)
        return full, float(dw[0]), waits, over or choice.over


def _default_order(planner: _Planner) -> np.ndarray:
    return np.lexsort((np.arange(len(planner.ref_len)), -planner.ref_len))


def prioritized_plan(
    arena: Arena,
    n_waypoints: int,
    *,
    timing: str = "waits",
    order: Sequence[int] | str | None = None,
    max_wait: float | None = None,
    max_restarts: int = 20,
    detour_cost: float = 2.0,
    lanes: bool = True,
    rng: np.random.Generator | None = None,
) -> Plan:
    """Plan robots one at a time, each clear of those planned before it (see the module doc).

    Parameters
    ----------
    arena : Arena
    n_waypoints : int
        Interior waypoints per robot, ``>= 1``.
    timing : {"none", "departure", "waits"}, default "waits"
        What a robot may do besides detouring: nothing (the paper's model), a departure delay,
        or a delay and waits at its waypoints.
    order : sequence of int, "random" or None, default None
        Priority order (a permutation of the robots); ``"random"`` draws one from ``rng``;
        None: longest shortest path first.
    max_wait : float, optional
        Largest delay or wait; default ``max(xmax - xmin, ymax - ymin)`` (as
        :class:`problems.problem.MultiRobotPathProblem`).
    max_restarts : int, default 20
        Most order changes after a robot could not be cleared, ``>= 0``.
    detour_cost : float, default 2.0
        A robot's candidates are ranked by ``waits + detour_cost * extra length`` (extra over
        its shortest path), ``>= 0``: 1 is the earliest arrival; larger values prefer waiting
        (less length, later arrivals).
    lanes : bool, default True
        Keep right: when a robot's best candidate costs more than :data:`LANE_TRIGGER`
        separations (a long wait or detour, as in a head-on meeting in a narrow aisle), a
        planned robot it meets head-on may move to a *lane* (:func:`lane_paths`: its path shifted
        right by just over ``min_separation / 2``, obstacle-free, ramps of
        :data:`LANE_RAMPS` separations) if it stays clear of every other planned robot, and
        the robot is planned beside it (on its shortest path or its own lane). Used when the
        two together cost less (waits plus ``detour_cost`` times extra length) than the best
        candidate. False: plain prioritized planning.
    rng : numpy.random.Generator, optional
        Only for ``order="random"``.

    Returns
    -------
    Plan

    Raises
    ------
    ValueError
        Naming the bad parameter (``arena``, ``n_waypoints``, ``timing``, ``order``,
        ``max_wait``, ``max_restarts``, ``detour_cost``, ``rng``).

    Examples
    --------
    >>> from problems import load_arena
    >>> plan = prioritized_plan(load_arena("crossing10"), 4)
    >>> plan.feasible, plan.paths.shape
    (True, (10, 6, 2))
    """
    if not isinstance(arena, Arena):
        raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
    if isinstance(n_waypoints, bool) or not isinstance(n_waypoints, (int, np.integer)):
        raise ValueError(f"n_waypoints must be an integer >= 1, got {n_waypoints!r}")
    if n_waypoints < 1:
        raise ValueError(f"n_waypoints must be >= 1, got {n_waypoints}")
    if timing not in TIMINGS:
        raise ValueError(f"timing must be one of {TIMINGS}, got {timing!r}")
    if isinstance(max_restarts, bool) or not isinstance(max_restarts, (int, np.integer)):
        raise ValueError(f"max_restarts must be an integer >= 0, got {max_restarts!r}")
    if max_restarts < 0:
        raise ValueError(f"max_restarts must be >= 0, got {max_restarts}")
    max_wait = resolve_max_wait(arena, max_wait)
    if isinstance(detour_cost, bool) or not isinstance(detour_cost, (int, float, np.number)):
        raise ValueError(f"detour_cost must be a number >= 0, got {detour_cost!r}")
    if not (math.isfinite(detour_cost) and detour_cost >= 0):
        raise ValueError(f"detour_cost must be finite and >= 0, got {detour_cost!r}")
    if not isinstance(lanes, (bool, np.bool_)):
        raise ValueError(f"lanes must be True or False, got {lanes!r}")
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
    n = arena.n_robots
    planner = _Planner(
        arena, int(n_waypoints), timing, float(max_wait), float(detour_cost), bool(lanes)
    )
    if order is None:
        seq = [int(r) for r in _default_order(planner)]
    elif isinstance(order, str):
        if order != "random":
            raise ValueError(f"order must be a permutation, 'random' or None, got {order!r}")
        if rng is None:
            raise ValueError("rng: order='random' needs a numpy.random.Generator")
        seq = [int(r) for r in rng.permutation(n)]
    else:
        seq = [int(r) for r in np.asarray(order).ravel()]
        if sorted(seq) != list(range(n)):
            raise ValueError(f"order must be a permutation of range({n}), got {list(order)!r}")
    return _run(planner, seq, max_restarts)


def _run(planner: _Planner, seq: list[int], max_restarts: int) -> Plan:
    n, n_wp = planner.arena.n_robots, planner.n_wp
    paths = np.empty((n, n_wp + 2, 2))
    delays = np.zeros(n)
    waits = np.zeros((n, n_wp))
    over: dict[int, bool] = {}
    alts: dict[int, tuple] = {}
    restarts, start, moves, lanes = 0, 0, set(), 0
    while True:
        failed = None
        for pos in range(start, n):
            i = seq[pos]
            choice, alt, moved = planner.plan_robot(i, seq[:pos])
            if moved is not None:  # a planned robot moved to a lane (clear of all planned)
                j, cj = moved
                paths[j], delays[j], waits[j], over[j] = planner.finish(j, cj)
                alts.pop(j, None)
                lanes += 1
            if not choice.clear and choice.blocker >= 0 and restarts < max_restarts:
                target = seq.index(choice.blocker)
                if target < pos and (i, choice.blocker) not in moves:
                    failed = (pos, i, target)
                    break
            paths[i], delays[i], waits[i], over[i] = planner.finish(i, choice)
            alts.pop(i, None)
            if alt is not None:
                alts[i] = alt
        if failed is None:
            break
        pos, i, target = failed
        moves.add((i, seq[target]))
        seq = seq[:target] + [i] + [r for r in seq[target:] if r != i]
        restarts += 1
        start = target
    alternatives = []
    for i, alt in sorted(alts.items()):
        state = (planner.times[i].copy(), planner.points[i].copy(), planner.lines[i])
        kept = (planner.packed[i], planner.chosen[i])
        full, d0, w, _ = planner.finish(i, alt)
        alternatives.append((i, full, d0, w))
        planner.times[i], planner.points[i], planner.lines[i] = state
        planner.packed[i], planner.chosen[i] = kept
    conflicts, inside = check_plan(planner.arena, paths, delays, waits)
    return Plan(
        paths=paths,
        delays=delays,
        waits=waits,
        order=np.asarray(seq),
        feasible=not len(conflicts) and not len(inside),
        conflicts=conflicts,
        in_obstacles=inside,
        over_corners=tuple(sorted(i for i, o in over.items() if o)),
        restarts=restarts,
        alternatives=tuple(alternatives),
        lanes=lanes,
    )


# --- sampling -----------------------------------------------------------------------------------
#: Plans kept by :class:`PrioritizedSampling`, keyed by the arena and the planning options.
_PLANS: OrderedDict[tuple, Plan] = OrderedDict()
_PLANS_KEPT = 8


def _cached_plan(key: tuple, make: Any) -> Plan:
    plan = _PLANS.get(key)
    if plan is None:
        plan = make()
        _PLANS[key] = plan
        while len(_PLANS) > _PLANS_KEPT:
            _PLANS.popitem(last=False)
    _PLANS.move_to_end(key)
    return plan


def _fraction(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
        raise ValueError(f"{what} must be a number in [0, 1], got {value!r}")
    if not 0.0 <= float(value) <= 1.0:
        raise ValueError(f"{what} must lie in [0, 1], got {value!r}")
    return float(value)


class PrioritizedSampling(Sampling):
    """Initial population: a prioritized plan (:func:`prioritized_plan`) and perturbations of it.

    Works with any problem exposing ``arena``, ``n_waypoints``, ``timing``, ``max_wait`` and
    ``encode(paths, delays, waits)``, such as :class:`problems.problem.MultiRobotPathProblem`.
    The plan is made with the problem's timing model and ``max_wait`` and cached (by arena,
    ``n_waypoints``, timing and options; the last few plans are kept), so sampling twice, or
    from a deep copy of the algorithm, does not plan again.

    Population of ``N``:

    * ``max(1, round(fraction_exact * N))`` exact copies of the plan; in a timed model the first
      is followed by one plan per value of ``trade_offs`` (the same planner with another
      ``detour_cost``: high values prefer waits, so robots take shorter paths and arrive later),
      when collision-free and different from the plan, so the population spans a front of
      length against time from the start;
    * ``round(fraction_variants * N)`` *variants* (when the plan has alternatives): robots
      that detoured take their best clear wait instead, and robots that waited their best
      clear detour, each robot with probability 1/2 (the first variant swaps them all); they
      trade time for length and may conflict with robots planned after them;
    * the rest: the plan with ``robots_changed`` random robots perturbed: Gaussian noise of
      standard deviation ``sigma * size`` (``size = max(xmax - xmin, ymax - ymin)``) on their
      waypoints and, in a timed model, on their delay and waits (clipped to
      ``[0, max_wait]``); waypoints are clipped to the bounds. The other robots keep the plan,
      so these individuals stay nearly conflict-free.

    Parameters
    ----------
    sigma : float, default 0.01
        Noise relative to the arena size, ``>= 0``.
    fraction_exact : float, default 0.1
        In ``[0, 1]``.
    fraction_variants : float, default 0.1
        In ``[0, 1]``; ``fraction_exact + fraction_variants <= 1``.
    robots_changed : int, default 2
        Robots perturbed per perturbed individual, ``>= 1`` (at most all robots).
    order, max_restarts, detour_cost, lanes
        Passed to :func:`prioritized_plan` (``order`` a permutation or None).
    trade_offs : sequence of float, default (1.0, 8.0, 32.0)
        ``detour_cost`` of the extra plans in a timed model (each one more planning run);
        ``()`` for none. Higher costs trade time for length: on crossing10 the costs 2, 8 and
        32 give (length, makespan) (166.09, 17.61), (164.83, 21.20) and (163.82, 23.08).
    keep_free : bool, default False
        A perturbed robot whose polyline enters an (inflated) obstacle gets its waypoint noise
        halved, up to :data:`FREE_TRIES` tries, then keeps the plan's path (its timing noise
        stays). Shortest paths touch the obstacles, so without this almost every perturbed
        individual is infeasible (case2_four, 40 individuals: 4 feasible, with it 40); off by
        default because AMOABC's ``solve`` results did not improve with it (case1, case2_three,
        case2_four, case3, crossing10, ring_swap6: equal gaps and makespans within 0.01 %).

    Raises
    ------
    ValueError
        Naming the bad parameter.

    Notes
    -----
    All randomness comes from the ``random_state`` that pymoo passes to ``do``; nothing is
    evaluated here.

    Examples
    --------
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2  # doctest: +SKIP
    >>> algorithm = NSGA2(pop_size=40, sampling=PrioritizedSampling())  # doctest: +SKIP
    """

    def __init__(
        self,
        sigma: float = 0.01,
        fraction_exact: float = 0.1,
        fraction_variants: float = 0.1,
        robots_changed: int = 2,
        *,
        order: Sequence[int] | None = None,
        max_restarts: int = 20,
        detour_cost: float = 2.0,
        lanes: bool = True,
        keep_free: bool = False,
        trade_offs: Sequence[float] = (1.0, 8.0, 32.0),
    ) -> None:
        super().__init__()
        try:
            costs = tuple(float(c) for c in trade_offs)
        except (TypeError, ValueError):
            msg = f"trade_offs must be a sequence of numbers, got {trade_offs!r}"
            raise ValueError(msg) from None
        if any(isinstance(c, bool) for c in trade_offs) or not all(
            math.isfinite(c) and c >= 0 for c in costs
        ):
            raise ValueError(f"trade_offs must be finite numbers >= 0, got {trade_offs!r}")
        self.trade_offs = costs
        if not isinstance(keep_free, (bool, np.bool_)):
            raise ValueError(f"keep_free must be True or False, got {keep_free!r}")
        self.keep_free = bool(keep_free)
        if not isinstance(lanes, (bool, np.bool_)):
            raise ValueError(f"lanes must be True or False, got {lanes!r}")
        self.lanes = bool(lanes)
        if isinstance(sigma, bool) or not isinstance(sigma, (int, float, np.number)):
            raise ValueError(f"sigma must be a finite number >= 0, got {sigma!r}")
        if not (math.isfinite(sigma) and sigma >= 0):
            raise ValueError(f"sigma must be a finite number >= 0, got {sigma!r}")
        self.sigma = float(sigma)
        self.fraction_exact = _fraction(fraction_exact, "fraction_exact")
        self.fraction_variants = _fraction(fraction_variants, "fraction_variants")
        if self.fraction_exact + self.fraction_variants > 1.0:
            raise ValueError(
                f"fraction_exact + fraction_variants must be <= 1, got "
                f"{self.fraction_exact} + {self.fraction_variants}"
            )
        if isinstance(robots_changed, bool) or not isinstance(robots_changed, (int, np.integer)):
            raise ValueError(f"robots_changed must be an integer >= 1, got {robots_changed!r}")
        if robots_changed < 1:
            raise ValueError(f"robots_changed must be >= 1, got {robots_changed}")
        if isinstance(order, str):
            raise ValueError(f"order must be a permutation or None, got {order!r}")
        self.robots_changed = int(robots_changed)
        self.order = None if order is None else tuple(int(r) for r in np.asarray(order).ravel())
        self.max_restarts = max_restarts
        self.detour_cost = detour_cost

    def plan(self, problem: Any, detour_cost: float | None = None) -> Plan:
        """The (cached) prioritized plan for ``problem``.

        Parameters
        ----------
        problem : object
            Exposes ``arena``, ``n_waypoints``, ``timing`` and ``max_wait``.
        detour_cost : float, optional
            Instead of the sampling's own ``detour_cost``.

        Returns
        -------
        Plan
        """
        cost = self.detour_cost if detour_cost is None else detour_cost
        arena, n_wp = problem.arena, int(problem.n_waypoints)
        timing = getattr(problem, "timing", "none")
        max_wait = getattr(problem, "max_wait", None)
        key = (
            arena,
            n_wp,
            timing,
            max_wait,
            self.order,
            self.max_restarts,
            cost,
            self.lanes,
        )
        return _cached_plan(
            key,
            lambda: prioritized_plan(
                arena,
                n_wp,
                timing=timing,
                order=self.order,
                max_wait=max_wait,
                max_restarts=self.max_restarts,
                detour_cost=cost,
                lanes=self.lanes,
            ),
        )

    def trade_off_plans(self, problem: Any) -> list[Plan]:
        """Collision-free plans at the ``trade_offs`` detour costs that differ from the plan."""
        if getattr(problem, "timing", "none") == "none" or not self.trade_offs:
            return []
        main = self.plan(problem)
        out: list[Plan] = []
        for cost in self.trade_offs:
            other = self.plan(problem, cost)
            seen = [main, *out]
            if other.feasible and not any(_same_plan(other, p) for p in seen):
                out.append(other)
        return out

    def _do(
        self,
        problem: Any,
        n_samples: int,
        *args: Any,
        random_state: np.random.Generator | int | None = None,
        **kwargs: Any,
    ) -> np.ndarray:
        rng = np.random.default_rng(random_state)
        n = int(n_samples)
        plan = self.plan(problem)
        timing = getattr(problem, "timing", "none")
        n_rob = len(plan.paths)
        paths = np.repeat(plan.paths[None], n, axis=0)
        delays = np.repeat(plan.delays[None], n, axis=0)
        waits = np.repeat(plan.waits[None], n, axis=0)
        others = self.trade_off_plans(problem)[: n - 1]
        n_exact = min(n, max(1 + len(others), round(self.fraction_exact * n)))
        for j, other in enumerate(others):
            paths[1 + j], delays[1 + j], waits[1 + j] = other.paths, other.delays, other.waits
        n_var = min(n - n_exact, round(self.fraction_variants * n)) if plan.alternatives else 0
        if n_var:
            robots = np.array([a[0] for a in plan.alternatives])
            swap = rng.random((n_var, len(robots))) < 0.5
            swap[0] = True
            sl = slice(n_exact, n_exact + n_var)
            alt_paths = np.stack([a[1] for a in plan.alternatives])
            alt_delays = np.array([a[2] for a in plan.alternatives])
            alt_waits = np.stack([a[3] for a in plan.alternatives])
            paths[sl, robots] = np.where(swap[..., None, None], alt_paths, paths[sl, robots])
            delays[sl, robots] = np.where(swap, alt_delays, delays[sl, robots])
            waits[sl, robots] = np.where(swap[..., None], alt_waits, waits[sl, robots])
        rest = slice(n_exact + n_var, n)
        n_pert = n - n_exact - n_var
        if n_pert:
            xmin, ymin, xmax, ymax = problem.arena.bounds
            scale = self.sigma * max(xmax - xmin, ymax - ymin)
            k = min(self.robots_changed, n_rob)
            pick = np.argsort(rng.random((n_pert, n_rob)), axis=1)[:, :k]
            mask = np.zeros((n_pert, n_rob), dtype=bool)
            np.put_along_axis(mask, pick, True, axis=1)
            noise = mask[..., None, None] * rng.normal(0.0, scale, size=paths[rest, :, 1:-1].shape)
            base = paths[rest].copy()
            todo = mask.copy()
            for _ in range(FREE_TRIES if self.keep_free else 1):
                trial = base.copy()
                trial[..., 1:-1, :] += noise
                np.clip(trial[..., 0], xmin, xmax, out=trial[..., 0])
                np.clip(trial[..., 1], ymin, ymax, out=trial[..., 1])
                paths[rest] = np.where(todo[..., None, None], trial, paths[rest])
                if not self.keep_free:
                    break
                # robots now inside an obstacle: noise halved, finally the plan's path
                seg = paths[rest][todo]
                inside = (
                    interior_length(
                        seg[:, :-1].reshape(-1, 2), seg[:, 1:].reshape(-1, 2), problem.arena.edges
                    )
                    .reshape(len(seg), -1)
                    .sum(axis=1)
                )
                bad = np.zeros_like(todo)
                bad[todo] = inside > 0
                if not bad.any():
                    break
                paths[rest] = np.where(bad[..., None, None], base, paths[rest])
                todo, noise = bad, 0.5 * noise
            top = float(getattr(problem, "max_wait", np.inf))
            if timing != "none":
                delays[rest] += mask * rng.normal(0.0, scale, size=(n_pert, n_rob))
                np.clip(delays[rest], 0.0, top, out=delays[rest])
            if timing == "waits":
                noise = rng.normal(0.0, scale, size=waits[rest].shape)
                waits[rest] += mask[..., None] * noise
                np.clip(waits[rest], 0.0, top, out=waits[rest])
        if timing == "none":
            x = problem.encode(paths)
        elif timing == "departure":
            x = problem.encode(paths, delays)
        else:
            x = problem.encode(paths, delays, waits)
        return np.asarray(x, dtype=float)


def _same_plan(a: Plan, b: Plan) -> bool:
    """Whether two plans give the same paths, delays and waits."""
    return (
        np.array_equal(a.paths, b.paths)
        and np.array_equal(a.delays, b.delays)
        and np.array_equal(a.waits, b.waits)
    )
