"""Timed trajectories: the one home of polyline lengths, schedules and positions over time.

A robot moves at unit speed along a polyline of ``K`` points (start, waypoints, target). In the
timed model it may also *wait*: a departure delay at its start and a wait at each interior
waypoint. A trajectory is then a pair ``(times, points)`` of breakpoints: the robot is at
``points[m]`` at time ``times[m]``, moves linearly between consecutive breakpoints, stays at
``points[0]`` before ``times[0]`` and at ``points[-1]`` (its target) after ``times[-1]``.

:func:`schedule` builds these breakpoints from polylines, delays and waits: every point ``j`` is
visited over ``[times[2j], times[2j + 1]]`` (arrival, departure), so ``M = 2K``. Without delays
and waits it returns the ``K`` points themselves with their arc lengths as times (the paper's
model: everyone leaves at ``t = 0``). Both forms are accepted by every function here and by
:func:`problems.geometry.min_sync_distance`.

Every function is vectorised over leading axes (individuals, robots), except
:func:`resample_polyline`, which puts a given number of points on one polyline.
"""

from __future__ import annotations

import numpy as np

from .validation import check_choice, check_int

__all__ = [
    "SPREADS",
    "arc_lengths",
    "arrival_times",
    "polyline_lengths",
    "positions_at",
    "resample_polyline",
    "schedule",
    "segment_lengths",
]

#: Rules of :func:`resample_polyline` for sharing spare points out over the segments.
SPREADS = ("longest", "proportional")


def segment_lengths(paths: np.ndarray) -> np.ndarray:
    """Lengths of the segments of polylines, ``(..., K, 2) -> (..., K - 1)``.

    Examples
    --------
    >>> segment_lengths(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 4.0]]))
    array([5., 0.])
    """
    x = np.asarray(paths, dtype=float)
    return _lengths(x[..., 1:, 0] - x[..., :-1, 0], x[..., 1:, 1] - x[..., :-1, 1])


def _lengths(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """``sqrt(dx^2 + dy^2)`` (not ``hypot``: the same bits as the objectives' and the interior
    kernel's squared lengths, and cheaper)."""
    out = dx * dx
    out += dy * dy
    return np.sqrt(out, out=out)


def polyline_lengths(paths: np.ndarray) -> np.ndarray:
    """Total lengths of polylines, ``(..., K, 2) -> (...)``.

    Examples
    --------
    >>> float(polyline_lengths(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 0.0]])))
    9.0
    """
    return segment_lengths(paths).sum(axis=-1)


def arc_lengths(paths: np.ndarray) -> np.ndarray:
    """Cumulative arc length at every point, ``(..., K, 2) -> (..., K)`` (0 at the first point).

    Examples
    --------
    >>> arc_lengths(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 0.0]]))
    array([0., 5., 9.])
    """
    return _cumulative(segment_lengths(paths))


def _cumulative(seg: np.ndarray) -> np.ndarray:
    """Arc lengths from segment lengths ``(..., K - 1) -> (..., K)``."""
    out = np.zeros(seg.shape[:-1] + (seg.shape[-1] + 1,))
    np.cumsum(seg, axis=-1, out=out[..., 1:])
    return out


def schedule(
    paths: np.ndarray, delays: np.ndarray | None = None, waits: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints ``(times, points)`` of robots that move at unit speed and may wait.

    Parameters
    ----------
    paths : array_like, shape (..., K, 2)
        Polylines: start, interior waypoints, target.
    delays : array_like, shape (...), optional
        Departure delay of each robot at its start (``>= 0``).
    waits : array_like, shape (..., K - 2), optional
        Wait of each robot at each interior waypoint (``>= 0``).

    Returns
    -------
    times : ndarray
        ``(..., K)`` arc lengths when neither ``delays`` nor ``waits`` is given, else
        ``(..., 2K)``: arrival and departure at each point, non-decreasing.
    points : ndarray
        ``(..., K, 2)`` (``paths``) or ``(..., 2K, 2)``: each point twice.

    Raises
    ------
    ValueError
        On a bad shape, or a negative or non-finite delay or wait.

    Examples
    --------
    >>> t, p = schedule(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]), delays=0.5, waits=[1.0])
    >>> t
    array([0. , 0.5, 1.5, 2.5, 4.5, 4.5])
    """
    x = np.asarray(paths, dtype=float)
    if x.ndim < 2 or x.shape[-1] != 2 or x.shape[-2] < 2:
        raise ValueError(f"paths must have shape (..., K, 2) with K >= 2, got {x.shape}")
    return _schedule(x, delays, waits, segment_lengths(x))


def _schedule(
    x: np.ndarray, delays: np.ndarray | None, waits: np.ndarray | None, seg: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`schedule` of checked polylines ``x`` with their segment lengths ``seg``."""
    lead, k = x.shape[:-2], x.shape[-2]
    if delays is None and waits is None:
        return _cumulative(seg), x
    dwell = np.zeros(lead + (k,))
    for name, value, where in (("delays", delays, 0), ("waits", waits, slice(1, -1))):
        if value is None:
            continue
        v = np.asarray(value, dtype=float)
        want = lead if name == "delays" else lead + (k - 2,)
        try:
            dwell[..., where] = np.broadcast_to(v, want)
        except ValueError:
            raise ValueError(f"{name} must have shape {want}, got {v.shape}") from None
        if not np.all(np.isfinite(v)) or np.any(v < 0):
            raise ValueError(f"{name} must be finite and >= 0")
    step = seg + dwell[..., :-1]  # arrival at j-1 -> arrival at j
    arrive = np.zeros(lead + (k,))
    np.cumsum(step, axis=-1, out=arrive[..., 1:])
    times = np.empty(lead + (2 * k,))
    times[..., 0::2] = arrive
    times[..., 1::2] = arrive + dwell
    return times, np.repeat(x, 2, axis=-2)


def arrival_times(times: np.ndarray) -> np.ndarray:
    """Arrival time at the target of each trajectory, ``(..., M) -> (...)``."""
    return np.asarray(times, dtype=float)[..., -1]


def positions_at(times: np.ndarray, points: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Positions of trajectories at the times ``t``.

    Parameters
    ----------
    times : array_like, shape (..., M)
        Non-decreasing breakpoint times (see :func:`schedule`).
    points : array_like, shape (..., M, 2)
        Breakpoint positions.
    t : array_like, shape (T,)
        Query times, in any order; before ``times[..., 0]`` a robot is at its first point,
        after ``times[..., -1]`` at its last.

    Returns
    -------
    ndarray, shape (..., T, 2)

    Examples
    --------
    >>> t, p = schedule(np.array([[0.0, 0.0], [2.0, 0.0]]), delays=1.0)
    >>> positions_at(t, p, np.array([0.0, 1.0, 2.0, 9.0]))[:, 0]
    array([0., 0., 1., 2.])
    """
    tb = np.asarray(times, dtype=float)
    pb = np.asarray(points, dtype=float)
    tq = np.asarray(t, dtype=float).ravel()
    lead, m = tb.shape[:-1], tb.shape[-1]
    tb2 = tb.reshape(-1, m)
    pb2 = pb.reshape(-1, m, 2)
    b, n_q = len(tb2), len(tq)
    order = np.argsort(tq, kind="stable")
    sq = tq[order]
    # breakpoints at or before each (sorted) query: each breakpoint counts from the first query
    # not before it on; one searchsorted over all rows, a histogram and a cumulative sum
    first = np.searchsorted(sq, tb2, side="left")  # (B, M)
    hist = np.zeros((b, n_q + 1), dtype=np.int64)
    np.add.at(hist, (np.repeat(np.arange(b), m), first.ravel()), 1)
    leg = np.cumsum(hist[:, :n_q], axis=1) - 1  # last breakpoint at or before each query
    np.clip(leg, 0, max(m - 2, 0), out=leg)
    rows = np.arange(b)[:, None]
    nxt = np.minimum(leg + 1, m - 1)
    t0, t1 = tb2[rows, leg], tb2[rows, nxt]
    dt = t1 - t0
    frac = np.where(dt > 0, (sq[None] - t0) / np.where(dt > 0, dt, 1.0), 0.0)
    np.clip(frac, 0.0, 1.0, out=frac)
    p0 = pb2[rows, leg]
    pos = p0 + frac[..., None] * (pb2[rows, nxt] - p0)
    out = np.empty_like(pos)
    out[:, order] = pos
    return out.reshape(lead + (n_q, 2))


def resample_polyline(path: np.ndarray, n_points: int, *, spread: str = "longest") -> np.ndarray:
    """A polyline of exactly ``n_points`` points that traces ``path`` from its start to its end.

    With ``n_points >= len(path)`` every vertex of ``path`` is kept, in order, so the result is
    ``path`` itself geometrically (same length, same feasibility). The ``n_points - len(path)``
    spare points are shared out over the segments and spaced evenly inside each one. With fewer
    points, they are equally spaced by arc length, start and end included (corners are cut).

    Parameters
    ----------
    path : array_like, shape (k, 2)
        The polyline, ``k >= 2``.
    n_points : int
        Number of points wanted, ``>= 2``.
    spread : {"longest", "proportional"}, default "longest"
        How spare points are shared out: ``"longest"`` gives each one in turn to the segment
        whose pieces are currently longest (the first on ties); ``"proportional"`` shares them
        in proportion to the segment lengths (largest remainder, the first on ties).

    Returns
    -------
    ndarray, shape (n_points, 2)

    Raises
    ------
    ValueError
        For a malformed ``path``, ``n_points`` or ``spread``.

    Examples
    --------
    >>> path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0]])
    >>> resample_polyline(path, 5)
    array([[0., 0.],
           [1., 0.],
           [2., 0.],
           [3., 0.],
           [3., 1.]])
    >>> resample_polyline(path, 3, spread="proportional")
    array([[0., 0.],
           [3., 0.],
           [3., 1.]])
    >>> resample_polyline(path, 2)  # fewer points than vertices: the corner is cut
    array([[0., 0.],
           [3., 1.]])
    """
    x = np.asarray(path, dtype=float)
    if x.ndim != 2 or x.shape[1] != 2 or len(x) < 2:
        raise ValueError(f"path must have shape (k >= 2, 2), got {x.shape}")
    if not np.isfinite(x).all():
        bad = int(np.flatnonzero(~np.isfinite(x).all(axis=1))[0])
        raise ValueError(f"path holds NaN or inf (point {bad}: {x[bad].tolist()})")
    n_points = check_int("n_points", n_points, low=2)
    check_choice("spread", spread, SPREADS)
    d = np.diff(x, axis=0)
    seg = _lengths(d[:, 0], d[:, 1])
    spare = n_points - len(x)
    if spare < 0:
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = cum[-1] * np.arange(1, n_points - 1) / (n_points - 1)
        inner = np.column_stack([np.interp(s, cum, x[:, 0]), np.interp(s, cum, x[:, 1])])
        return np.concatenate([x[:1], inner, x[-1:]])
    extra = _share(seg, spare, spread)
    owner = np.repeat(np.arange(len(seg)), extra + 1)  # segment of every point but the last
    first = np.cumsum(extra + 1) - (extra + 1)  # where each segment's start vertex goes
    frac = (np.arange(len(owner)) - first[owner]) / (extra[owner] + 1)
    out = np.empty((n_points, 2))
    out[:-1] = x[owner] + frac[:, None] * d[owner]
    out[first] = x[:-1]  # the vertices themselves, exactly
    out[-1] = x[-1]
    return out


def _share(seg: np.ndarray, spare: int, spread: str) -> np.ndarray:
    """How many of ``spare`` points each segment of lengths ``seg`` gets (see ``spread``)."""
    if spread == "longest":
        extra = np.zeros(len(seg), dtype=int)
        for _ in range(spare):
            extra[np.argmax(seg / (extra + 1))] += 1
        return extra
    total = seg.sum()
    share = seg / total * spare if total > 0 else np.full(len(seg), spare / len(seg))
    extra = np.floor(share).astype(int)
    left = spare - int(extra.sum())
    if left > 0:
        extra[np.argsort(-(share - extra), kind="stable")[:left]] += 1
    return extra
