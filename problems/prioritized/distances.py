"""Exact closest approaches of candidate trajectories to planned ones, in bounded memory.

A trajectory is a row of timed breakpoints (``times (M,)``, ``points (M, 2)``, as made by
:func:`problems.trajectory.schedule`). :func:`closest_approaches` measures every candidate
against every planned robot near it: a space-time broad phase
(:func:`problems._pairs.window_boxes`) drops the pairs that never come close, and the exact
kernel (:func:`problems._pairs.pair_closest`) measures the rest. :func:`compress` drops the
breakpoints that change nothing (zero waits, points passed straight through), which makes the
exact kernel cheaper.
"""

from __future__ import annotations

import numpy as np

from .._pairs import MAX_WINDOWS, Legs, pair_closest, window_boxes

__all__ = ["closest_approaches", "compress", "pad"]

#: Pair rows per exact check block (bounds the memory of one check).
_PAIR_BLOCK = 1 << 16
#: Boxes per block of the space-time broad phase of one check.
_BOX_BLOCK = 1 << 18
#: Velocity difference below which a waypoint is passed straight through (unit speed).
_STRAIGHT = 1e-12


def pad(times: np.ndarray, points: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Trajectories padded to ``m`` breakpoints by repeating the last one.

    Examples
    --------
    >>> t, p = pad(np.array([[0.0, 1.0]]), np.array([[[0.0, 0.0], [1.0, 0.0]]]), 3)
    >>> t.tolist(), p[0, -1].tolist()
    ([[0.0, 1.0, 1.0]], [1.0, 0.0])
    """
    extra = m - times.shape[1]
    if extra <= 0:
        return times, points
    t = np.concatenate([times, np.repeat(times[:, -1:], extra, axis=1)], axis=1)
    p = np.concatenate([points, np.repeat(points[:, -1:], extra, axis=1)], axis=1)
    return t, p


def closest_approaches(
    cand_t: np.ndarray, cand_p: np.ndarray, near_t: np.ndarray, near_p: np.ndarray, reach: float
) -> tuple[np.ndarray, np.ndarray]:
    """Closest approach of every candidate to every near robot and its time, both ``(C, P)``.

    Exact for every pair that comes within ``reach``; a pair whose space-time boxes never come
    within ``reach`` is not computed and gets distance ``inf`` (time ``inf``).

    Parameters
    ----------
    cand_t, cand_p : ndarray, shapes (C, M) and (C, M, 2)
        Candidate trajectories (compressed here, see :func:`compress`).
    near_t, near_p : ndarray, shapes (P, M') and (P, M', 2)
        Planned trajectories, already compressed.
    reach : float
        Distances at least this large need not be exact.

    Returns
    -------
    distance, time : ndarray, shape (C, P)

    Examples
    --------
    Two robots drive past a parked one, 1 and 4 away (the second beyond ``reach``):

    >>> t = np.array([[0.0, 4.0], [0.0, 4.0]])
    >>> p = np.array([[[0.0, 0.0], [4.0, 0.0]], [[0.0, 5.0], [4.0, 5.0]]])
    >>> d, when = closest_approaches(t, p, np.array([[0.0, 4.0]]),
    ...                              np.array([[[2.0, 1.0], [2.0, 1.0]]]), 1.5)
    >>> d.ravel().tolist(), when.ravel().tolist()
    ([1.0, inf], [2.0, inf])
    """
    c, n = len(cand_t), len(near_t)
    d_out = np.full((c, n), np.inf)
    t_out = np.full((c, n), np.inf)
    if n == 0 or c == 0:
        return d_out, t_out
    cand_t, cand_p = compress(cand_t, cand_p)
    m = max(cand_t.shape[1], near_t.shape[1])
    cand_t, cand_p = pad(cand_t, cand_p, m)
    near_t, near_p = pad(near_t, near_p, m)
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


def _compact(
    times: np.ndarray, points: np.ndarray, keep: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Rows reduced to their kept breakpoints, padded by repeating the last one."""
    counts = keep.sum(axis=1)
    k = int(counts.max())
    if k == times.shape[1]:
        return times, points
    order = np.argsort(~keep, axis=1, kind="stable")[:, :k]  # kept points first, in order
    rows = np.arange(len(times))[:, None]
    t, p = times[rows, order], points[rows, order]
    fill = np.arange(k)[None, :] >= counts[:, None]
    t = np.where(fill, times[:, -1:], t)
    p = np.where(fill[..., None], points[:, -1:], p)
    return t, p


def compress(times: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same trajectories with fewer breakpoints (cheaper exact checks).

    Dropped: a breakpoint that repeats its predecessor (same time and point: a zero wait), then
    one between two legs of the same velocity (a waypoint passed straight through). The last
    breakpoint always stays; rows are padded to a common size.

    Examples
    --------
    >>> t = np.array([[0.0, 0.0, 1.0, 2.0]])
    >>> p = np.array([[[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]])
    >>> t_c, p_c = compress(t, p)
    >>> t_c.tolist(), p_c.tolist()
    ([[0.0, 2.0]], [[[0.0, 0.0], [2.0, 0.0]]])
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
