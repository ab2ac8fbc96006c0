"""Hypervolume reference points, fixed from the problem alone (never from the runs).

Rules, in order:

1. The problems of the standard suite (:data:`~pymoo_abc.cli.registry.SUITES`, issue 10): the
   hypervolume of ``F`` normalised by the true front's ideal and nadir, ``(F - ideal) / (nadir -
   ideal)``, against 1.1 in every objective. It is computed as the HV of the raw ``F`` against
   ``ideal + 1.1 (nadir - ideal)`` (the point in ``reference.json``) divided by
   ``prod(nadir - ideal)`` (:func:`hv_scale`), so a front is judged in its own units everywhere
   else. Ideal and nadir come from pymoo's analytic front where pymoo computes it offline, else
   from the stated values of :data:`STATED_BOUNDS`, each with its source. Where the front spans
   ``[0, 1]`` in every objective (ZDT1, ZDT2, ZDT4, DTLZ2-4, MW2, MW3, C2-DTLZ2) this is the
   earlier rule of 1.1 per objective, number for number.
2. Other pymoo problems with an analytic Pareto front: ``nadir + 0.1 * (nadir - ideal)`` of that
   front (the HV is not normalised).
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

PF_RULE = "nadir + 0.1 * (nadir - ideal) of the analytic Pareto front"
NORMALISED_RULE = (
    "HV of F normalised by the true front's ideal and nadir against 1.1 per objective "
    "(raw point ideal + 1.1 (nadir - ideal), HV divided by prod(nadir - ideal)); "
    "ideal and nadir {source}"
)
PYMOO_FRONT_SOURCE = "from pymoo's analytic Pareto front"

_WFG = (
    "stated: WFG with M = 2, f_m = x_M + 2m h_m, h_m in [0, 1], x_M = 0 on the front, both "
    "ends reached (Huband et al. 2006, IEEE TEVC 10(5); S_m = 2m, D = 1)"
)
_DTLZ56 = (
    "stated: the DTLZ5/DTLZ6 front with 3 objectives is the curve (cos t / sqrt 2, cos t / sqrt 2, "
    "sin t), t in [0, pi/2] (Deb et al. 2005, Scalable test problems for evolutionary "
    "multiobjective optimization)"
)
_TNK_LOW, _TNK_HIGH = 0.04166412690372695, 1.0384498374343494
_DTLZ7_F, _DTLZ7_LOW = 0.8594008565950879, 2.614008731003155

#: Ideal and nadir of the true fronts that pymoo does not compute offline (it downloads those of
#: DTLZ5-7, TNK, OSY and MW7, and samples WFG1-8's at random): ``name -> (ideal, nadir,
#: source)``. The numbers of TNK and DTLZ7 are roots and maxima computed to machine precision
#: (tests/cli/test_suite.py recomputes every entry from pymoo's own problem).
STATED_BOUNDS: dict[str, tuple[tuple[float, ...], tuple[float, ...], str]] = {
    **{f"wfg{i}": ((0.0, 0.0), (2.0, 4.0), _WFG) for i in range(1, 9)},
    "dtlz5": ((0.0, 0.0, 0.0), (0.5**0.5, 0.5**0.5, 1.0), _DTLZ56),
    "dtlz6": ((0.0, 0.0, 0.0), (0.5**0.5, 0.5**0.5, 1.0), _DTLZ56),
    "dtlz7": (
        (0.0, 0.0, _DTLZ7_LOW),
        (_DTLZ7_F, _DTLZ7_F, 6.0),
        "stated: DTLZ7 with 3 objectives and g = 1 on the front, f3 = 6 - sum f_i (1 + sin(3 pi "
        f"f_i)); f1, f2 end at {_DTLZ7_F:.10f}, the maximum of f (1 + sin(3 pi f)) in their last "
        "region, which gives f3's minimum; f3 = 6 at f1 = f2 = 0 (Deb et al. 2005)",
    ),
    "tnk": (
        (_TNK_LOW, _TNK_LOW),
        (_TNK_HIGH, _TNK_HIGH),
        f"stated: TNK's front ends where its two constraint boundaries meet, x = ({_TNK_LOW:.10f}, "
        f"{_TNK_HIGH:.10f}) and its mirror image (Tanaka et al. 1995; root of the constraints)",
    ),
    "osy": (
        (-274.0, 4.0),
        (-42.0, 76.0),
        "stated: OSY's front ends at x = (5, 1, 5, 0, 5, 0), F = (-274, 76), and x = (1, 1, 1, 0, "
        "1, 0), F = (-42, 4) (Osyczka and Kundu 1995; Deb 2001, Multi-Objective Optimization "
        "using Evolutionary Algorithms)",
    ),
    "mw7": (
        (0.0, 0.0),
        (1.15, 1.15),
        "stated: MW7's front ends at angles 0 and pi/2 on the circle of radius 1.15, where its "
        "second constraint r >= 1.15 - 0.2 sin(4 theta)^8 binds (Ma and Wang 2019, IEEE TEVC "
        "23(6))",
    ),
}


def front_bounds(spec) -> tuple[np.ndarray, np.ndarray, str] | None:
    """``(ideal, nadir, source)`` of a suite problem's true front; None for other problems.

    From :data:`STATED_BOUNDS` if listed there, else from pymoo's analytic front (computed
    offline; :meth:`~pymoo_abc.cli.registry.ProblemSpec.pareto_front` never downloads).

    Raises
    ------
    CliError
        When a suite problem has neither (a registry without its entry).
    """
    from .registry import SUITES

    if spec.is_arena or spec.name not in SUITES["standard"]:
        return None
    if spec.name in STATED_BOUNDS:
        ideal, nadir, source = STATED_BOUNDS[spec.name]
        return np.array(ideal, dtype=float), np.array(nadir, dtype=float), source
    pf = spec.pareto_front()
    if pf is None:
        raise CliError(f"problem {spec.name}: no analytic front and no stated ideal and nadir")
    return pf.min(axis=0), pf.max(axis=0), PYMOO_FRONT_SOURCE


def hv_scale(entry: dict) -> float:
    """The divisor of the HV of a ``reference.json`` entry: ``prod(nadir - ideal)``, else 1."""
    if entry.get("ideal") is None or entry.get("nadir") is None:
        return 1.0
    return float(np.prod(np.subtract(entry["nadir"], entry["ideal"])))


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
        bounds = front_bounds(spec)
        if bounds is not None:
            ideal, nadir, source = bounds
            return ideal + 1.1 * (nadir - ideal), NORMALISED_RULE.format(source=source)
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
