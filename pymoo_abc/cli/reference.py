"""Hypervolume reference points, fixed from the problem alone (never from the runs).

Rules, in order:

1. ZDT and DTLZ problems: 1.1 in every objective (as in the algorithm benchmark of issue 2;
   their Pareto fronts lie inside ``[0, 1]`` per objective, ZDT3's second objective dips below 0).
2. Other pymoo problems with an analytic Pareto front: ``nadir + 0.1 * (nadir - ideal)`` of that
   front.
3. Arena (path) problems: evaluate the *reference solution* — every robot on its exact shortest
   path (:func:`problems.shortest_path`), the path's corners kept as waypoints and the spare
   waypoints spread evenly along its segments in proportion to their lengths — on the problem's
   own objectives, giving ``F*``. The reference point is ``F*_j + max(0.5 * |F*_j|, floor_j)``
   per objective ``j``: half the reference solution's value as a margin, but never less than a
   floor on the objective's range (:data:`RANGE_FLOORS`; a value within :data:`ZERO_ATOL` of 0
   counts as 0). Smoothness, for instance, is about ``1e-15`` (not exactly 0) when every
   shortest path is straight; without the floor the box would be ``1e-15`` wide and every
   algorithm would score an HV of about 0. For ``length`` that is 1.5 times the sum of the
   exact shortest lengths, for ``makespan`` 1.5 times the longest exact shortest length. The
   shortest end of any front is near ``F*``, so solutions longer than 1.5 times the optimum do
   not count towards the hypervolume.
"""

from __future__ import annotations

import numpy as np

from .errors import CliError

ARENA_RULE = (
    "F* + max(0.5 |F*|, floor) (floor: pi/4 for smoothness, 1 for another objective that is 0), "
    "F* = objectives of the exact shortest paths"
)

#: Values of ``|F*_j|`` up to this are 0 (float rounding of an exactly zero objective).
ZERO_ATOL = 1e-9

#: Smallest margin ``ref_j - F*_j`` per objective name: smoothness (total turning, radians)
#: leaves room for one 45-degree turn. It binds only when ``F*`` turns by less than pi/2 in all;
#: every catalogue arena turns by more, so their points are those of the plain 1.5 rule.
RANGE_FLOORS = {"smoothness": np.pi / 4}

#: Margin of any other objective whose ``F*_j`` is 0 (within :data:`ZERO_ATOL`).
ZERO_FLOOR = 1.0

UNIT_RULE = "1.1 per objective (ZDT/DTLZ)"
PF_RULE = "nadir + 0.1 * (nadir - ideal) of the analytic Pareto front"


def reference_paths(problem) -> np.ndarray:
    """Every robot's exact shortest path on the problem's waypoint grid, shape ``(R, W + 2, 2)``."""
    from problems import shortest_path
    from problems.trajectory import resample_polyline

    arena = problem.arena
    try:
        return np.stack(
            [
                resample_polyline(
                    shortest_path(arena, i)[1], problem.n_waypoints + 2, spread="proportional"
                )
                for i in range(arena.n_robots)
            ]
        )
    except ValueError as exc:
        raise CliError(f"arena {arena.name or ''}: {exc}".replace("arena : ", "arena: ")) from None


def reference_point(spec) -> tuple[np.ndarray, str]:
    """The reference point of a :class:`~pymoo_abc.cli.registry.ProblemSpec` and its rule.

    Returns
    -------
    point : ndarray, shape (n_obj,)
    rule : str
        One line naming the rule used (see the module docstring).
    """
    problem = spec.build()
    if not spec.is_arena:
        if spec.name.startswith(("zdt", "dtlz")):
            return np.full(problem.n_obj, 1.1), UNIT_RULE
        pf = spec.pareto_front()
        if pf is None:
            raise CliError(f"problem {spec.name}: no Pareto front to derive a reference point")
        ideal, nadir = pf.min(axis=0), pf.max(axis=0)
        return nadir + 0.1 * (nadir - ideal), PF_RULE
    X = problem.encode(reference_paths(problem)[None])
    F = np.asarray(problem.evaluate(X, return_values_of=["F"]), dtype=float)[0]
    names = list(getattr(problem, "objectives", [""] * len(F)))
    return arena_reference(F, names), ARENA_RULE


def arena_reference(F: np.ndarray, names) -> np.ndarray:
    """The arena rule: ``F + max(0.5 |F|, floor)`` per objective (see the module docstring).

    Parameters
    ----------
    F : ndarray, shape (n_obj,)
        Objectives of the reference solution.
    names : sequence of str
        The objectives' names (for :data:`RANGE_FLOORS`).

    Returns
    -------
    ndarray, shape (n_obj,)

    Raises
    ------
    CliError
        When a value of ``F`` is not finite.
    """
    F = np.asarray(F, dtype=float)
    if not np.all(np.isfinite(F)):
        raise CliError(f"the exact shortest paths give non-finite objectives {F.tolist()}")
    zero = np.abs(F) <= ZERO_ATOL
    F = np.where(zero, 0.0, F)
    floor = np.array([RANGE_FLOORS.get(n, 0.0) for n in names], dtype=float)
    floor = np.where(zero & (floor == 0.0), ZERO_FLOOR, floor)
    return F + np.maximum(0.5 * np.abs(F), floor)
