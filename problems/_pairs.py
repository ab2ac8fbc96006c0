"""Robot-pair kernels behind :mod:`problems.geometry`: the exact closest approach of two timed
trajectories, and a space-time broad phase that finds the pairs that can come close at all.

Trajectories are flat: ``times`` ``(B, M)`` non-decreasing from ``times[:, 0] == 0``, ``points``
``(B, M, 2)`` (see :mod:`problems.trajectory`). After its last breakpoint a robot waits at its
last point.

Exact kernel (:func:`pair_closest`)
    For a pair, the two robots' breakpoint times are merged (a stable sort of ``2M`` keys); on
    each merged interval both move linearly, so their difference is linear in time and its
    minimum norm has a closed form (clamped projection of the origin onto a segment).

Broad phase (:func:`candidate_pairs`)
    The time axis is cut into windows of length ``h`` (at least four times the reach, at most
    16 windows). A robot moves at most ``h`` per window at unit speed, so its space-time box over a
    window (its positions at the window's ends and at its breakpoints inside) is small. Two
    robots can come within ``reach`` of each other only if their boxes of one window, each grown
    by ``reach / 2``, overlap. The boxes of every (individual, window) are swept along the axis
    on which they are thinnest (sort-and-sweep, vectorised with one ``argsort`` and one
    ``searchsorted`` over all groups at once, the groups laid end to end), the other axis is
    tested, and the surviving pairs are deduplicated. Pairs whose boxes never overlap cost
    nothing beyond the sort.
"""

from __future__ import annotations

import functools

import numpy as np

from ._interior import even_blocks
from .trajectory import positions_at

_ONE = np.uint64(1)
#: Element budget per block of pair rows times merged breakpoints in :func:`pair_closest`
#: (temporaries of at most 64 kB: larger ones cost fresh pages from the allocator each time).
_DBLOCK = 1 << 13
#: Boxes per block of individuals in :func:`candidate_pairs` (bounds its memory).
_BOX_BLOCK = 1 << 16
#: Up to this many robot pairs per individual every pair is computed exactly (no broad phase).
ALL_PAIRS_UP_TO = 28
#: Most time windows of the broad phase.
MAX_WINDOWS = 16


class Legs:
    """Flat per-leg tables of trajectories (contiguous real arrays, one entry per leg).

    Leg ``M - 1`` of each trajectory is the wait at its last point (velocity 0), so the leg a
    robot is on at a time is "its breakpoints passed - 1". On leg ``l`` the position at time
    ``t`` is ``(ox[l] + t * vx[l], oy[l] + t * vy[l])``. ``key_a`` / ``key_b`` are the
    breakpoint times as sort keys for a pair's first / second robot (IEEE bits shifted left by
    one, the free low bit telling the two apart; valid because times are ``>= 0``).
    """

    def __init__(self, times: np.ndarray, points: np.ndarray) -> None:
        b, m = times.shape
        times = times + 0.0  # no -0.0: the bit patterns of the keys must sort like the values
        dt = np.subtract(times[:, 1:], times[:, :-1])
        still = dt <= 0
        any_still = bool(still.any())
        if any_still:
            dt[still] = 1.0  # velocity 0 on legs of zero duration
        table = np.empty((4, b, m))  # vx, vy, ox, oy
        table[:2, :, -1] = 0.0  # the wait at the last point
        for k in (0, 1):
            vel = table[k, :, :-1]
            # seg / dt, not seg * (1 / dt): a wait of subnormal duration has 1 / dt = inf
            np.subtract(points[:, 1:, k], points[:, :-1, k], out=vel)
            vel /= dt
            if any_still:
                vel[still] = 0.0
            np.multiply(times, table[k], out=table[k + 2])
            np.subtract(points[..., k], table[k + 2], out=table[k + 2])
        self.m = m
        self.table = table.reshape(4, b * m)  # one take gathers all four
        self.vx, self.vy, self.ox, self.oy = self.table
        self.key_a = times.view(np.uint64) << _ONE
        self.key_b = self.key_a | _ONE


def pair_closest(
    legs: Legs, ra: np.ndarray, rb: np.ndarray, with_time: bool = True
) -> tuple[np.ndarray, np.ndarray | None]:
    """Minimum distance and (``with_time``) its time for trajectory pairs ``(ra[j], rb[j])``.

    Returns
    -------
    d : ndarray, shape (len(ra),)
    t : ndarray, shape (len(ra),), or None without ``with_time``
    """
    d = np.empty(len(ra))
    t = np.empty(len(ra)) if with_time else None
    most = max(1, _DBLOCK // (2 * legs.m))
    per = even_blocks(len(ra), most)
    for r0 in range(0, len(ra), per):  # blocks of pairs: cache-sized temporaries
        sl = slice(r0, r0 + per)
        dd, tt = _block_closest(legs, ra[sl], rb[sl], with_time)
        d[sl] = dd
        if t is not None:
            t[sl] = tt
    return np.sqrt(d), t


def _merged(legs: Legs, ra: np.ndarray, rb: np.ndarray):
    """Merged breakpoint times ``tau`` and both robots' legs ``la``, ``lb`` at each, all
    ``(2M, len(ra))`` (column per pair: the reductions over the merged axis stay fast)."""
    m, n = legs.m, len(ra)
    key = np.empty((n, 2 * m), dtype=np.uint64)
    legs.key_a.take(ra, axis=0, out=key[:, :m], mode="clip")
    legs.key_b.take(rb, axis=0, out=key[:, m:], mode="clip")
    key.sort(axis=1)  # equal keys are equal times of one robot: any sort gives these keys
    tau = key.T.copy()  # a copy even for one pair: key is reused below
    # b's breakpoints passed: a cumulative sum of the low bits down the merged axis, as a
    # product with a triangle of ones (small integers: exact, as are the leg numbers below)
    low = np.bitwise_and(tau, _ONE, out=key.reshape(2 * m, n)).astype(np.float64)
    passed = np.matmul(_triangle(2 * m), low)
    tau >>= _ONE
    # leg of each robot at each merged breakpoint (every trajectory starts at t = 0, so a has
    # passed one from the first merged breakpoint on, b from the second)
    np.subtract(_steps(2 * m), passed, out=low)
    low += ra * m
    np.maximum(passed, 1.0, out=passed)
    passed += rb * m - 1
    return tau.view(np.float64), low.astype(np.intp), passed.astype(np.intp)


def _block_closest(
    legs: Legs, ra: np.ndarray, rb: np.ndarray, with_time: bool
) -> tuple[np.ndarray, np.ndarray | None]:
    tau, la, lb = _merged(legs, ra, rb)
    at_a = legs.table.take(la, axis=1)  # vx, vy, ox, oy of a's leg at each merged breakpoint
    del la
    at_b = legs.table.take(lb, axis=1)
    del lb
    for k in (0, 1):  # difference a - b of the positions at the merged breakpoints, x then y
        ek = np.subtract(at_a[k], at_b[k], out=at_a[k])
        ek *= tau
        ek += at_a[k + 2]
        ek -= at_b[k + 2]
    # closest point to the origin on each merged interval; the free planes hold the temporaries
    ex, ey = at_a[0], at_a[1]
    x0, y0 = ex[:-1], ey[:-1]
    ux = np.subtract(ex[1:], x0, out=at_b[0, :-1])
    uy = np.subtract(ey[1:], y0, out=at_b[1, :-1])
    uu = np.multiply(ux, ux, out=at_b[2, :-1])
    tmp = np.multiply(uy, uy, out=at_b[3, :-1])
    uu += tmp
    s = np.multiply(x0, ux, out=at_a[2, :-1])
    s += np.multiply(y0, uy, out=tmp)
    np.negative(s, out=s)
    np.maximum(uu, 1e-300, out=uu)  # uu == 0 only with s == 0
    s /= uu
    np.minimum(np.maximum(s, 0.0, out=s), 1.0, out=s)  # clip, without np.clip's overhead
    ux *= s
    ux += x0
    uy *= s
    uy += y0
    ux *= ux
    uy *= uy
    d = np.add(ux, uy, out=ux)
    if not with_time:
        return d.min(axis=0), None
    j = d.argmin(axis=0)
    cols = np.arange(len(ra))
    t0, t1 = tau[j, cols], tau[j + 1, cols]
    return d[j, cols], t0 + s[j, cols] * (t1 - t0)


@functools.lru_cache(maxsize=16)
def _steps(n: int) -> np.ndarray:
    """``[[0], [1], ..., [n - 1]]`` as floats, cached and read-only."""
    out = np.arange(float(n))[:, None]
    out.flags.writeable = False
    return out


@functools.lru_cache(maxsize=16)
def _triangle(n: int) -> np.ndarray:
    """``(n, n)`` lower triangle of ones (diagonal included), cached and read-only."""
    out = np.tril(np.ones((n, n)))
    out.flags.writeable = False
    return out


@functools.lru_cache(maxsize=16)
def triu(n_rob: int) -> tuple[np.ndarray, np.ndarray]:
    """``np.triu_indices(n_rob, 1)``, cached and read-only."""
    ia, ib = np.triu_indices(n_rob, 1)
    ia.flags.writeable = False
    ib.flags.writeable = False
    return ia, ib


def window_boxes(
    times: np.ndarray, points: np.ndarray, h: float, n_win: int
) -> tuple[np.ndarray, np.ndarray]:
    """Space boxes ``lo, hi`` ``(B, n_win, 2)`` of trajectories over windows ``[w h, (w+1) h]``."""
    b = len(times)
    pos = positions_at(times, points, h * np.arange(n_win + 1))  # (B, W + 1, 2)
    lo = np.minimum(pos[:, :-1], pos[:, 1:])
    hi = np.maximum(pos[:, :-1], pos[:, 1:])
    # breakpoints inside a window widen its box
    win = np.clip(np.floor(times / h), 0, n_win - 1).astype(np.int64)
    flat = (win + (np.arange(b) * n_win)[:, None]).ravel()
    lo2, hi2 = lo.reshape(-1, 2), hi.reshape(-1, 2)
    pts = points.reshape(-1, 2)
    np.minimum.at(lo2, flat, pts)
    np.maximum.at(hi2, flat, pts)
    return lo, hi


def candidate_pairs(
    times: np.ndarray, points: np.ndarray, n_rob: int, reach: float
) -> tuple[np.ndarray, np.ndarray]:
    """Flat trajectory pairs ``(ra < rb)`` of one individual that may come within ``reach``.

    ``times``/``points`` hold ``N * n_rob`` trajectories, individual by individual. Every pair
    whose closest approach is below ``reach`` is returned (conservative); others mostly not.
    """
    b = len(times)
    n_ind = b // n_rob
    if n_rob < 2 or b == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    if n_rob * (n_rob - 1) // 2 <= ALL_PAIRS_UP_TO:  # a handful of robots: all pairs is cheaper
        ia, ib = triu(n_rob)
        base = (np.arange(n_ind) * n_rob)[:, None]
        return (base + ia).ravel(), (base + ib).ravel()
    horizon = float(times[:, -1].max())
    h = max(4.0 * reach, horizon / MAX_WINDOWS, 1e-12)
    n_win = max(1, int(np.ceil(horizon / h)))
    per = max(1, _BOX_BLOCK // (n_rob * n_win))
    out_a, out_b = [], []
    for i0 in range(0, n_ind, per):  # blocks of individuals: bounded memory
        sl = slice(i0 * n_rob, min(n_ind, i0 + per) * n_rob)
        a, c = _sweep(times[sl], points[sl], n_rob, reach, h, n_win)
        out_a.append(a + sl.start)
        out_b.append(c + sl.start)
    return np.concatenate(out_a), np.concatenate(out_b)


def _sweep(times, points, n_rob, reach, h, n_win):
    lo, hi = window_boxes(times, points, h, n_win)
    pad = 0.5 * reach + 1e-9 * (1.0 + float(np.abs(points).max()))
    lo = lo.reshape(-1, 2) - pad
    hi = hi.reshape(-1, 2) + pad
    traj = np.repeat(np.arange(len(times)), n_win)  # trajectory of each box
    group = (traj // n_rob) * n_win + np.tile(np.arange(n_win), len(times))
    ax = int(np.argmin((hi - lo).sum(axis=0)))  # sweep along the thinner axis
    other = 1 - ax
    base = lo[:, ax].min()
    span = float(hi[:, ax].max() - base) + 1.0
    key_lo = (lo[:, ax] - base) + group * span
    key_hi = (hi[:, ax] - base) + group * span
    order = np.argsort(key_lo, kind="stable")
    klo = key_lo[order]
    end = np.searchsorted(klo, key_hi[order], side="right")
    count = np.maximum(end - np.arange(len(order)) - 1, 0)
    total = int(count.sum())
    if total == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    first = np.repeat(np.arange(len(order)), count)
    step = np.arange(total) - np.repeat(np.cumsum(count) - count, count)
    second = first + 1 + step
    i, j = order[first], order[second]
    ok = (lo[i, other] <= hi[j, other]) & (lo[j, other] <= hi[i, other])
    ta, tb = traj[i[ok]], traj[j[ok]]
    a, c = np.minimum(ta, tb), np.maximum(ta, tb)
    code = np.unique(a * len(times) + c)
    return code // len(times), code % len(times)
