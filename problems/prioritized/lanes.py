"""Keep right: lanes of a path, head-on meetings, and moving a planned robot to its lane.

In an aisle at least two separations wide but too narrow to pass a robot on its centre line,
the first planned robot of a head-on pair takes the centre line and its partner can only wait
in a side opening, or outside, until it has passed. So when a robot's best candidate costs more
than :data:`LANE_TRIGGER` separations, a planned robot ``j`` it meets head-on
(:data:`HEAD_ON_ANGLE`, :func:`head_on`) is moved to a *lane* (:func:`lane_paths`: its path, or
one long segment of it, shifted right by just over ``min_separation / 2``; obstacle-free, inside
the bounds, within ``n_waypoints`` corners, :func:`robot_lanes`) that is clear of every other
planned robot (also those planned after ``j``: the plan stays pairwise clear), and the robot is
planned beside it, on its shortest path or its own lane (:func:`lane_replan`). This replaces
its candidate when the two together cost less (waits plus ``detour_cost`` times extra length).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely
import shapely.ops

from ..geometry import interior_length
from ..trajectory import arc_lengths, polyline_lengths, positions_at, schedule
from .state import Choice, PlanState
from .timing import timed

__all__ = [
    "HEAD_ON_ANGLE",
    "LANE_PARTNERS",
    "LANE_RAMPS",
    "LANE_TRIGGER",
    "MAX_LANES",
    "head_on",
    "lane_paths",
    "lane_replan",
    "robot_lanes",
]

#: Lanes: a robot whose best plan costs more than ``LANE_TRIGGER`` separations tries lanes.
LANE_TRIGGER = 2.0
#: Lane ramp lengths (multiples of the separation): run from the path onto its lane.
LANE_RAMPS = (8.0, 4.0, 2.0)
#: Two robots meet head-on when their velocities point more than this many degrees apart.
HEAD_ON_ANGLE = 135.0
#: Most lanes kept per robot, and most planned robots moved to a lane for one robot.
MAX_LANES = 4
LANE_PARTNERS = 2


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


def robot_lanes(state: PlanState, i: int) -> list[np.ndarray]:
    """Robot ``i``'s lanes (:func:`lane_paths` of its base path), shortest first.

    Only lanes inside the bounds, outside the inflated obstacles and within ``n_waypoints``
    corners; at most :data:`MAX_LANES`, made once per run.
    """
    if i not in state.lane_cache:
        ramps = state.sep * np.array(LANE_RAMPS)
        paths = lane_paths(state.base[i], state.lane_offset, ramps)
        xmin, ymin, xmax, ymax = state.arena.bounds
        keep = []
        for p in paths:
            inside = (p[:, 0] >= xmin) & (p[:, 0] <= xmax) & (p[:, 1] >= ymin)
            if len(p) - 2 > state.n_wp or not np.all(inside & (p[:, 1] <= ymax)):
                continue
            if interior_length(p[:-1], p[1:], state.edges).sum() <= 0.0:
                keep.append(p)
        keep.sort(key=lambda p: float(polyline_lengths(p)))
        state.lane_cache[i] = keep[:MAX_LANES]
    return state.lane_cache[i]


def head_on(state: PlanState, path: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Robots of ``near`` that ``path`` (no waiting) meets head-on, nearest first.

    A meeting is a closest approach below the separation; head-on when the two velocities
    there point more than :data:`HEAD_ON_ANGLE` degrees apart (moving robots only).
    """
    zero = np.zeros((1, len(path)))
    d, when = state.check(path[None], zero, near, True)
    d, when = d[0], when[0]
    hit = np.flatnonzero(d < state.need)
    if not len(hit):
        return hit
    t_i, p_i = schedule(path[None], zero[:, 0], zero[:, 1:-1])
    step = 1e-6 * state.size
    keep = []
    for c in hit[np.argsort(d[hit])]:
        j = int(near[c])
        ts = np.array([when[c] - step, when[c] + step])
        vi = np.diff(positions_at(t_i[0], p_i[0], ts), axis=0)[0]
        vj = np.diff(positions_at(state.times[j], state.points[j], ts), axis=0)[0]
        norm = np.hypot(*vi) * np.hypot(*vj)
        if norm > 0 and vi @ vj < math.cos(math.radians(HEAD_ON_ANGLE)) * norm:
            keep.append(j)
    return np.asarray(keep, dtype=int)


def lane_replan(
    state: PlanState, i: int, planned: Sequence[int], blockers: np.ndarray, best: float
) -> tuple[Choice, tuple[int, Choice]] | None:
    """Move a planned robot ``j`` that robot ``i`` meets to a lane, and robot ``i`` beside it.

    For each blocker ``j`` (met head-on, nearest first, at most :data:`LANE_PARTNERS`)
    and each lane of ``j`` (shortest first) that is clear, with ``j``'s departure delay
    and no waits, of every other planned robot (also those planned after ``j``, so the
    plan stays pairwise clear), robot ``i`` is planned on its shortest path and its own
    lanes without waiting, else (beside the first such lane of ``j`` only) on its own lanes
    with the waits of :func:`.timing.wait_stage`. The first such pair whose extra cost
    (``i``'s cost plus the rise of ``j``'s) is below ``best`` is returned as
    ``(choice of i, (j, choice of j))``, ``j``'s trajectory already stored; None (nothing
    changed) otherwise.
    """
    own = [state.ref[i], *robot_lanes(state, i)]
    if len(own) == 1 or not len(blockers):
        return None
    for j in (int(r) for r in blockers[:LANE_PARTNERS]):
        old = state.chosen[j]
        old_cost = float(state.cost(j, polyline_lengths(old.path), old.dwell.sum()))
        others = [r for r in planned if r != j]
        first = True  # with waits only beside the first lane of j that is clear
        for lane in robot_lanes(state, j):
            dwell = np.zeros(len(lane))
            dwell[0] = old.dwell[0]
            cj, cost_j = timed(state, j, lane, others, dwell, False)
            if cj is None or cost_j - old_cost >= best:
                continue
            saved = state.snapshot(j)
            state.finish(j, cj)
            ci = _beside(state, i, own, planned, cost_j - old_cost, best, first)
            if ci is not None:
                return ci, (j, cj)
            state.restore(j, saved)
            first = False
    return None


def _beside(
    state: PlanState,
    i: int,
    own: list[np.ndarray],
    planned: Sequence[int],
    rise: float,
    best: float,
    with_waits: bool,
) -> Choice | None:
    """Robot ``i``'s cheapest clear choice on its paths ``own`` (shortest path, then lanes).

    Without waiting first; if nothing is clear and ``with_waits``, on its lanes with waits.
    Only choices whose cost plus ``rise`` is below ``best`` count.
    """
    found = None
    for full in (False, True) if with_waits else (False,):
        for path in own[1:] if full else own:  # waits: on its own lanes only
            top = best if found is None else found[0]
            if state.cost(i, polyline_lengths(path), 0.0) + rise >= top:
                continue
            ci, cost_i = timed(state, i, path, planned, np.zeros(len(path)), full)
            if ci is not None and cost_i + rise < top:
                found = (cost_i + rise, ci)
        if found is not None:
            return found[1]
    return None
