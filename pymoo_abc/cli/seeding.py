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
normal, amplitude ``U(1, 3) * min_separation`` with a random sign, half-width
``U(1, 10) * min_separation`` of arc length. Every conflict of the reference gets one such detour
in each detour individual. The population is then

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


class DetourSampling(ReferencePathSampling):
    """Reference paths, detours around the robots' meetings, and perturbations.

    Parameters
    ----------
    sigma : float
        Noise of the plain perturbations, relative to the arena size (see
        :class:`problems.ReferencePathSampling`).
    detour_fraction : float
        Share of the non-exact individuals that are detours (when there are meetings).
    """

    def __init__(self, sigma: float = 0.05, detour_fraction: float = 0.5) -> None:
        super().__init__(sigma=sigma, fraction_exact=0.0)
        if not 0.0 <= detour_fraction <= 1.0:
            raise ValueError(f"detour_fraction must lie in [0, 1], got {detour_fraction!r}")
        self.detour_fraction = float(detour_fraction)

    def _do(self, problem, n_samples, random_state=None, **kwargs):
        rng = random_state
        ref = self.reference(problem)  # (R, K, 2)
        sep = float(problem.arena.min_separation)
        found = meetings(ref, sep)
        n_detour = int(round(self.detour_fraction * (n_samples - 1))) if found else 0
        n_plain = n_samples - 1 - n_detour
        parts = [problem.encode(ref[None])]
        if n_detour:
            P = np.repeat(ref[None], n_detour, axis=0)
            cum = arc_lengths(ref)
            nrm = np.stack([normals(p) for p in ref])
            rows = np.arange(n_detour)
            for a, b, t in found:
                robot = np.where(rng.random(n_detour) < 0.5, a, b)
                amp = rng.uniform(1.0, 3.0, n_detour) * sep * rng.choice([-1.0, 1.0], n_detour)
                half = rng.uniform(1.0, 10.0, n_detour) * sep
                s = cum[robot]  # (n, K)
                s_star = np.minimum(t, s[:, -1])
                w = np.clip(1.0 - np.abs(s - s_star[:, None]) / half[:, None], 0.0, 1.0)
                w[:, 0] = w[:, -1] = 0.0  # starts and targets stay
                P[rows, robot] += (amp[:, None] * w)[..., None] * nrm[robot]
            xmin, ymin, xmax, ymax = problem.arena.bounds
            P[..., 0] = np.clip(P[..., 0], xmin, xmax)
            P[..., 1] = np.clip(P[..., 1], ymin, ymax)
            parts.append(problem.encode(P))
        if n_plain:
            parts.append(super()._do(problem, n_plain + 1, random_state=rng, **kwargs)[1:])
        return np.vstack(parts)
