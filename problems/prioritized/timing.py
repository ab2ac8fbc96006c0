"""Earliest departure delays and waits that keep one polyline clear of the planned robots.

The delays and waits come from quadratic grids up to ``max_wait`` (fine near 0,
:func:`quadratic_grid`). The clear candidate that arrives first is refined: each nonzero
delay or wait is lowered to the smallest clear value (:func:`refine`, to ``1/1024`` of its grid
value). A wait at a waypoint cannot change what happens before it, so it is only tried when
the trajectory without it has no conflict before that waypoint.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..trajectory import arc_lengths, polyline_lengths
from .state import Choice, PlanState

__all__ = ["dwell_grid", "quadratic_grid", "refine", "timed", "wait_stage"]


def quadratic_grid(top: float, n: int) -> np.ndarray:
    """``n`` values in ``(0, top]``, quadratically spaced (fine near 0).

    Examples
    --------
    >>> quadratic_grid(16.0, 4).tolist()
    [1.0, 4.0, 9.0, 16.0]
    """
    return top * (np.arange(1, n + 1) / n) ** 2


def dwell_grid(
    state: PlanState, path: np.ndarray, near: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Dwell candidates ``(C, K)`` of one polyline and their distances ``(C, P)``.

    None, a delay, a wait at one waypoint, or a (coarser) delay and a wait. A wait at
    waypoint ``j`` leaves the trajectory unchanged until the robot reaches ``j``, so it is
    tried only when the same trajectory without it (delay alone, or nothing) has its first
    conflict no earlier than that (bounded by its earliest closest approach below the
    separation): the others cannot be clear and are not checked.
    """
    k = len(path)
    first = np.zeros((1, k))
    if state.timing != "none":
        fine = quadratic_grid(state.max_wait, 32)
        delays = np.zeros((len(fine), k))
        delays[:, 0] = fine
        first = np.concatenate([first, delays])
    d, when = state.check(np.broadcast_to(path, (len(first), k, 2)), first, near, True)
    if state.timing != "waits" or k < 3:
        return first, d
    bound = np.where(d < state.need, when, np.inf).min(axis=1)  # first conflict, at most
    if not np.isfinite(bound[0]):  # clear without waiting
        return first, d
    reach = arc_lengths(path)[1:-1] + 1e-9 * state.size  # time of reaching each waypoint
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
    d2 = state.check(np.broadcast_to(path, (len(more), k, 2)), more, near)
    return np.concatenate([first, more]), np.concatenate([d, d2])


def refine(state: PlanState, path: np.ndarray, dwell: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Lower each nonzero entry of a clear dwell to its smallest clear value."""
    dwell = dwell.copy()
    for j in np.flatnonzero(dwell > 0):
        lo, hi = 0.0, dwell[j]
        for _ in range(2):  # two passes of 32 steps: resolution hi / 1024
            vals = np.linspace(lo, hi, 33)
            cand = np.repeat(dwell[None], len(vals), axis=0)
            cand[:, j] = vals
            paths = np.broadcast_to(path, (len(vals), *path.shape))
            ok = state.check(paths, cand, near).min(axis=1, initial=np.inf) >= state.need
            first = int(np.argmax(ok))  # ok[-1] holds: hi is clear
            if first == 0:
                hi = vals[0]
                break
            lo, hi = vals[first - 1], vals[first]
        dwell[j] = hi
    return dwell


def wait_stage(state: PlanState, i: int, path: np.ndarray, near: np.ndarray, detour: bool):
    """Best clear timing of robot ``i`` on one polyline ``(K, 2)``.

    Returns
    -------
    choice : Choice or None
        The clear dwell of :func:`dwell_grid` with the least waiting, refined; None if none.
    cost : float
        Its :meth:`PlanState.cost` (``inf`` without a choice).
    fallback : tuple
        ``(shortfall, blocker, path, dwell)`` of the dwell that misses the separation least
        (summed over the near robots), and the near robot it misses most.
    """
    dwell, d = dwell_grid(state, path, near)
    short = np.maximum(state.sep - d, 0.0).sum(axis=1)
    j = int(np.argmin(short))
    fallback = (float(short[j]), int(near[int(np.argmax(state.sep - d[j]))]), path, dwell[j])
    clear = d.min(axis=1) >= state.need
    if not clear.any():
        return None, np.inf, fallback
    best = int(np.argmin(np.where(clear, dwell.sum(axis=1), np.inf)))
    dw = refine(state, path, dwell[best], near) if dwell[best].any() else dwell[best]
    cost = float(state.cost(i, polyline_lengths(path), dw.sum()))
    return Choice(path, dw, True, detour), cost, fallback


def timed(
    state: PlanState,
    i: int,
    path: np.ndarray,
    planned: Sequence[int],
    dwell: np.ndarray,
    full: bool,
) -> tuple[Choice | None, float]:
    """Robot ``i`` on ``path`` clear of ``planned``: (choice or None, cost).

    First with ``dwell`` (``(K,)``); if that is not clear and ``full``, the best clear timing
    of :func:`wait_stage`.
    """
    near = state.near(planned, path, state.need)
    d = state.check(path[None], dwell[None], near)[0]
    if d.min(initial=np.inf) >= state.need:
        cost = float(state.cost(i, polyline_lengths(path), dwell.sum()))
        return Choice(path, dwell, True, True), cost
    if not full:
        return None, np.inf
    choice, cost, _ = wait_stage(state, i, path, near, True)
    return choice, cost
