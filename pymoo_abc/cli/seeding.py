"""The command's initial population for path problems: reference paths plus conflict detours.

:class:`problems.ReferencePathSampling` starts every robot on its exact shortest path. Robots are
planned alone, so two of them may meet (closer than ``arena.min_separation``) — in ``case2_four``
robots 2 and 4 meet head-on and robots 1 and 3 brush past each other at a corner. Random noise on
all waypoints (that sampling's perturbations) almost never resolves such a meeting without
pushing waypoints into obstacles, and in the measurements behind the ``solve`` defaults neither
AMOABC nor NSGA-II found a collision-free solution within 1 % of the optimum from it.

:class:`DetourSampling` adds *conflict detours*: it finds every pair of robots that meet on the
reference paths (positions sampled densely in synchronised time, unit speed, waiting at the
target) and the time they are closest, and displaces one robot of each pair (chosen at random)
sideways near the point it has reached at that time: a tent-shaped offset along the path's
normal (:func:`detour_candidates`). Of a small grid of amplitudes, signs and widths, only the
detours that keep the robot out of the inflated obstacles and away from every other robot are
kept — checked with the arena's geometry kernels, as the shortest paths are computed, never by
evaluating the problem — and the cheapest few of each meeting form a pool. Each detour
individual takes one detour from every meeting's pool at random. The population is then

* one exact reference individual,
* half of the rest: detour individuals (when the reference has conflicts),
* the rest: :class:`problems.ReferencePathSampling` perturbations (``sigma``).

Nothing is evaluated here: every individual is evaluated (and counted) by the algorithm.
"""

from __future__ import annotations

import numpy as np

from problems import ReferencePathSampling

#: Time samples per unit of the longest reference path used to locate meetings.
TIME_SAMPLES_PER_UNIT = 200


def arc_lengths(paths: np.ndarray) -> np.ndarray:
    """Cumulative arc length at every point, ``(R, K, 2) -> (R, K)``."""
    seg = np.diff(paths, axis=1)
    return np.concatenate(
        [np.zeros((len(paths), 1)), np.cumsum(np.hypot(seg[..., 0], seg[..., 1]), axis=1)], axis=1
    )


def positions(paths: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Robot centres at times ``t`` (unit speed from t=0, waiting at the target): ``(T, R, 2)``."""
    cum = arc_lengths(paths)
    out = np.empty((len(t), len(paths), 2))
    for r in range(len(paths)):  # robots, not individuals: a handful of interpolations
        tt = np.minimum(t, cum[r, -1])
        out[:, r, 0] = np.interp(tt, cum[r], paths[r, :, 0])
        out[:, r, 1] = np.interp(tt, cum[r], paths[r, :, 1])
    return out


def meetings(paths: np.ndarray, min_separation: float) -> list[tuple[int, int, float]]:
    """Pairs ``(a, b, t)`` of robots closer than ``min_separation``, at their closest time ``t``."""
    if min_separation <= 0 or len(paths) < 2:
        return []
    horizon = float(arc_lengths(paths)[:, -1].max())
    t = np.linspace(0.0, horizon, max(2, int(horizon * TIME_SAMPLES_PER_UNIT)))
    pos = positions(paths, t)
    a, b = np.triu_indices(len(paths), k=1)
    d = np.hypot(*(pos[:, a] - pos[:, b]).transpose(2, 0, 1))  # (T, pairs)
    i = np.argmin(d, axis=0)
    close = d[i, np.arange(len(a))] < min_separation
    return [(int(a[k]), int(b[k]), float(t[i[k]])) for k in np.flatnonzero(close)]


def normals(path: np.ndarray) -> np.ndarray:
    """Unit normals (left of the direction of travel) at every point of a polyline ``(K, 2)``."""
    tang = np.gradient(path, axis=0)
    tang /= np.maximum(np.hypot(tang[:, 0], tang[:, 1]), 1e-12)[:, None]
    return np.column_stack([-tang[:, 1], tang[:, 0]])


def detour_candidates(ref, robot, t, sep, edges, n_best):
    """Obstacle-free tent detours of ``robot`` that resolve its meeting, cheapest first.

    A grid of amplitudes ``{0.5, 0.75, 1, 1.5, 2, 3, 4} * sep`` (both signs) and half-widths
    ``{1, 1.5, 2.5, 4, 6, 10} * sep`` of arc length; a candidate is kept when the displaced
    polyline has no length inside the inflated obstacles (:func:`problems.geometry.interior_length`)
    and its closest approach to every other robot is at least ``sep`` in synchronised time
    (:func:`problems.geometry.min_sync_distance`). Returns up to ``n_best`` displacement
    arrays ``(K, 2)``, sorted by the length they add.
    """
    from problems.geometry import interior_length, min_sync_distance

    path = ref[robot]
    cum = arc_lengths(ref)[robot]
    s_star = min(t, cum[-1])
    nrm = normals(path)
    amps = np.array([0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0]) * sep
    amps = np.concatenate([amps, -amps])
    halves = np.array([1.0, 1.5, 2.5, 4.0, 6.0, 10.0]) * sep
    A, H = np.meshgrid(amps, halves, indexing="ij")
    A, H = A.ravel(), H.ravel()
    w = np.clip(1.0 - np.abs(cum[None, :] - s_star) / H[:, None], 0.0, 1.0)
    w[:, 0] = w[:, -1] = 0.0
    D = (A[:, None] * w)[..., None] * nrm[None]  # (C, K, 2)
    Q = path[None] + D
    p, q = Q[:, :-1].reshape(-1, 2), Q[:, 1:].reshape(-1, 2)
    inside = interior_length(p, q, edges).reshape(len(Q), -1).sum(axis=1)
    ok = inside <= 0.0
    if not ok.any():
        return []
    D, Q = D[ok], Q[ok]
    others = np.delete(np.arange(len(ref)), robot)
    if len(others):
        allp = np.repeat(ref[None], len(Q), axis=0)
        allp[:, robot] = Q
        # pairwise with every other robot: the detour must not create a new meeting
        dmin = np.full(len(Q), np.inf)
        for o in others:  # robots, not individuals
            dmin = np.minimum(dmin, min_sync_distance(allp[:, [robot, o]]))
        keep = dmin >= sep
        D, Q = D[keep], Q[keep]
    if not len(Q):
        return []
    seg = np.diff(Q, axis=1)
    extra = np.hypot(seg[..., 0], seg[..., 1]).sum(axis=1)
    order = np.argsort(extra, kind="stable")[:n_best]
    return [D[i] for i in order]


class DetourSampling(ReferencePathSampling):
    """Reference paths, detours around the robots' meetings, and perturbations.

    Parameters
    ----------
    sigma : float
        Noise of the plain perturbations, relative to the arena size (see
        :class:`problems.ReferencePathSampling`).
    detour_fraction : float
        Share of the non-exact individuals that are detours (when there are meetings).
    n_best : int
        Each detour individual picks, per meeting, one of the ``n_best`` cheapest valid detours.
    """

    def __init__(self, sigma: float = 0.05, detour_fraction: float = 0.5, n_best: int = 8) -> None:
        super().__init__(sigma=sigma, fraction_exact=0.0)
        if not 0.0 <= detour_fraction <= 1.0:
            raise ValueError(f"detour_fraction must lie in [0, 1], got {detour_fraction!r}")
        if int(n_best) < 1:
            raise ValueError(f"n_best must be at least 1, got {n_best!r}")
        self.detour_fraction = float(detour_fraction)
        self.n_best = int(n_best)

    def _do(self, problem, n_samples, random_state=None, **kwargs):
        rng = random_state
        ref = self.reference(problem)  # (R, K, 2)
        arena = problem.arena
        sep = float(arena.min_separation)
        found = meetings(ref, sep)
        pools = []
        for a, b, t in found:
            pool = [(a, d) for d in detour_candidates(ref, a, t, sep, arena.edges, self.n_best)]
            pool += [(b, d) for d in detour_candidates(ref, b, t, sep, arena.edges, self.n_best)]
            if pool:
                pools.append(pool)
        n_detour = int(round(self.detour_fraction * (n_samples - 1))) if pools else 0
        n_plain = n_samples - 1 - n_detour
        parts = [problem.encode(ref[None])]
        if n_detour:
            P = np.repeat(ref[None], n_detour, axis=0)
            for pool in pools:
                pick = rng.integers(0, len(pool), n_detour)
                for i, j in enumerate(pick):  # one small array add per detour individual
                    robot, d = pool[j]
                    P[i, robot] += d
            xmin, ymin, xmax, ymax = arena.bounds
            P[..., 0] = np.clip(P[..., 0], xmin, xmax)
            P[..., 1] = np.clip(P[..., 1], ymin, ymax)
            parts.append(problem.encode(P))
        if n_plain:
            parts.append(super()._do(problem, n_plain + 1, random_state=rng, **kwargs)[1:])
        return np.vstack(parts)
