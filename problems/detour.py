"""Reference paths plus conflict detours: an initial population for the paper's timing model.

:class:`problems.sampling.ReferencePathSampling` starts every robot on its exact shortest path.
Robots are planned alone, so two of them may meet (closer than ``arena.min_separation``) — in
``case2_four`` robots 2 and 4 meet head-on and robots 1 and 3 brush past each other at a
corner. Random noise on all waypoints almost never resolves such a meeting without pushing
waypoints into obstacles.

:class:`DetourSampling` adds *conflict detours*. :func:`meetings` finds every pair of robots that
meet on the reference paths (unit speed from ``t = 0``, waiting at the target) and the time
they are closest, exactly, with :func:`problems.geometry.close_pairs` (a space-time broad
phase, then the closed-form closest approach: memory grows with the pairs that come close, not
with all pairs). :func:`detour_candidates` displaces one robot of a pair sideways near the
point it has reached at that time: a tent-shaped offset along the path's normal. Of a small
grid of amplitudes, signs and widths, only the detours that keep the robot out of the inflated
obstacles (:func:`problems.geometry.interior_length`) and away from every other robot (all the
candidates at once, with :func:`problems.geometry.close_pairs`) are kept, and the cheapest few
of each meeting form a pool. Each detour individual takes one detour from every meeting's pool
at random. The population is then

* one exact reference individual,
* ``detour_fraction`` of the rest: detour individuals (when the reference has conflicts),
* the rest: :class:`problems.sampling.ReferencePathSampling` perturbations (``sigma``).

Nothing is evaluated here: every individual is evaluated (and counted) by the algorithm. For
timed models, :class:`problems.prioritized.PrioritizedSampling` is the stronger start.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .geometry import close_pairs, interior_length, prepare_edges
from .sampling import ReferencePathSampling
from .trajectory import arc_lengths, polyline_lengths
from .validation import check_int, check_number

__all__ = ["DetourSampling", "detour_candidates", "meetings", "normals"]

#: Tent amplitudes and half-widths of :func:`detour_candidates`, in separations.
AMPLITUDES = (0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0)
HALF_WIDTHS = (1.0, 1.5, 2.5, 4.0, 6.0, 10.0)


def meetings(paths: np.ndarray, min_separation: float) -> list[tuple[int, int, float]]:
    """Pairs ``(a, b, t)`` of robots closer than ``min_separation``, at their closest time ``t``.

    Parameters
    ----------
    paths : ndarray, shape (R, K, 2)
        Polylines travelled at unit speed from ``t = 0`` (waiting at the target).
    min_separation : float

    Returns
    -------
    list of (int, int, float)
        ``a < b``, sorted by pair.

    Examples
    --------
    >>> meetings(np.array([[(0.0, 0.0), (4.0, 0.0)], [(4.0, 0.0), (0.0, 0.0)]]), 0.5)
    [(0, 1, 2.0)]
    """
    paths = np.asarray(paths, dtype=float)
    if min_separation <= 0 or len(paths) < 2:
        return []
    pairs = close_pairs(paths[None], float(min_separation))
    return [
        (int(a), int(b), float(t)) for a, b, t in zip(pairs.a, pairs.b, pairs.time, strict=True)
    ]


def normals(path: np.ndarray) -> np.ndarray:
    """Unit normals (left of the direction of travel) at every point of a polyline ``(K, 2)``."""
    tang = np.gradient(np.asarray(path, dtype=float), axis=0)
    tang /= np.maximum(np.hypot(tang[:, 0], tang[:, 1]), 1e-12)[:, None]
    return np.column_stack([-tang[:, 1], tang[:, 0]])


def detour_candidates(
    ref: np.ndarray, robot: int, t: float, sep: float, edges: Any, n_best: int
) -> list[np.ndarray]:
    """Obstacle-free tent detours of ``robot`` that resolve its meeting, cheapest first.

    A grid of amplitudes ``{0.5, 0.75, 1, 1.5, 2, 3, 4} * sep`` (both signs) and half-widths
    ``{1, 1.5, 2.5, 4, 6, 10} * sep`` of arc length around the point the robot reaches at time
    ``t``; a candidate is kept when the displaced polyline has no length inside the inflated
    obstacles and its closest approach to every other robot (unit speed from ``t = 0``) is at
    least ``sep``.

    Parameters
    ----------
    ref : ndarray, shape (R, K, 2)
        Reference polylines of all robots.
    robot : int
        The robot to displace.
    t : float
        Time of the meeting.
    sep : float
        Minimum separation.
    edges : ndarray or PreparedEdges
        Boundary edges of the inflated obstacles (``arena.edges``).
    n_best : int
        How many detours to return at most.

    Returns
    -------
    list of ndarray
        Displacements ``(K, 2)`` of the robot's points, sorted by the length they add.
    """
    ref = np.asarray(ref, dtype=float)
    path = ref[robot]
    cum = arc_lengths(path)
    s_star = min(t, cum[-1])
    nrm = normals(path)
    amps = np.array(AMPLITUDES) * sep
    amps = np.concatenate([amps, -amps])
    halves = np.array(HALF_WIDTHS) * sep
    A, H = (g.ravel() for g in np.meshgrid(amps, halves, indexing="ij"))
    w = np.clip(1.0 - np.abs(cum[None, :] - s_star) / H[:, None], 0.0, 1.0)
    w[:, 0] = w[:, -1] = 0.0
    D = (A[:, None] * w)[..., None] * nrm[None]  # (C, K, 2)
    Q = path[None] + D
    p, q = Q[:, :-1].reshape(-1, 2), Q[:, 1:].reshape(-1, 2)
    inside = interior_length(p, q, edges).reshape(len(Q), -1).sum(axis=1)
    ok = inside <= 0.0
    D, Q = D[ok], Q[ok]
    if not len(Q):
        return []
    if len(ref) > 1:
        allp = np.repeat(ref[None], len(Q), axis=0)  # (C, R, K, 2): candidates as individuals
        allp[:, robot] = Q
        pairs = close_pairs(allp, sep)
        mine = (pairs.a == robot) | (pairs.b == robot)
        keep = np.ones(len(Q), dtype=bool)
        keep[pairs.individual[mine]] = False  # the detour must not create a new meeting
        D, Q = D[keep], Q[keep]
    if not len(Q):
        return []
    order = np.argsort(polyline_lengths(Q), kind="stable")[:n_best]
    return [D[i] for i in order]


class DetourSampling(ReferencePathSampling):
    """Reference paths, detours around the robots' meetings, and perturbations.

    Works with any problem exposing ``arena``, ``n_waypoints`` and ``encode(paths)`` (see
    :class:`problems.sampling.ReferencePathSampling`). In a timed model the individuals have
    no waits (every robot leaves at ``t = 0``).

    Parameters
    ----------
    sigma : float, default 0.05
        Noise of the plain perturbations, relative to the arena size.
    detour_fraction : float, default 0.5
        Share of the non-exact individuals that are detours (when there are meetings), in
        ``[0, 1]``.
    n_best : int, default 8
        Each detour individual picks, per meeting, one of the ``n_best`` cheapest valid
        detours; ``>= 1``.

    Raises
    ------
    ValueError
        Naming the bad parameter.

    Examples
    --------
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2  # doctest: +SKIP
    >>> algorithm = NSGA2(pop_size=40, sampling=DetourSampling())  # doctest: +SKIP
    """

    def __init__(self, sigma: float = 0.05, detour_fraction: float = 0.5, n_best: int = 8) -> None:
        super().__init__(sigma=sigma, fraction_exact=0.0)
        self.detour_fraction = check_number("detour_fraction", detour_fraction, low=0, high=1)
        self.n_best = check_int("n_best", n_best, low=1)

    def pools(self, problem: Any, ref: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per meeting with valid detours: robots ``(P,)`` and displacements ``(P, K, 2)``."""
        arena = problem.arena
        sep = float(arena.min_separation)
        edges = prepare_edges(arena.edges)
        out = []
        for a, b, t in meetings(ref, sep):  # meetings, not individuals
            found = [
                (r, d)
                for r in (a, b)
                for d in detour_candidates(ref, r, t, sep, edges, self.n_best)
            ]
            if found:
                out.append((np.array([r for r, _ in found]), np.stack([d for _, d in found])))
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
        n_samples = int(n_samples)
        ref = self.reference(problem)  # (R, K, 2)
        pools = self.pools(problem, ref)
        n_detour = int(round(self.detour_fraction * (n_samples - 1))) if pools else 0
        n_plain = n_samples - 1 - n_detour
        parts = [problem.encode(ref[None])]
        if n_detour:
            P = np.repeat(ref[None], n_detour, axis=0)
            rows = np.arange(n_detour)
            for robots, disp in pools:
                pick = rng.integers(0, len(robots), n_detour)
                P[rows, robots[pick]] += disp[pick]  # one robot per individual and meeting
            xmin, ymin, xmax, ymax = problem.arena.bounds
            np.clip(P[..., 0], xmin, xmax, out=P[..., 0])
            np.clip(P[..., 1], ymin, ymax, out=P[..., 1])
            parts.append(problem.encode(P))
        if n_plain > 0:
            parts.append(super()._do(problem, n_plain + 1, random_state=rng)[1:])
        return np.vstack(parts)[:n_samples]
