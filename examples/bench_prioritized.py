"""Prioritized planning alone on crowded arenas: solved, time, memory, length gap, makespan.

Run: ``python examples/bench_prioritized.py`` (about a minute on two cores).

Per instance: whether the plan is collision-free (exact check), planning seconds, the peak
resident memory of the process so far (``resource.getrusage``, so it only grows down the
table), the total length over the sum of the exact single-robot lengths, and the makespan over
the longest single shortest path.
"""

from __future__ import annotations

import resource
import time

from problems import MultiRobotPathProblem, load_arena
from problems.prioritized import prioritized_plan

N_WAYPOINTS = 6


def instances():
    yield "crossing10", lambda: load_arena("crossing10")
    yield "case2_four", lambda: load_arena("case2_four")
    try:
        from problems.generators import warehouse
    except ImportError:  # the generator is not there yet
        return
    yield "warehouse(20)", lambda: warehouse(20)
    yield "warehouse(50, r=0.3)", lambda: warehouse(50, robot_radius=0.3)
    yield "warehouse(100)", lambda: warehouse(100)


def main() -> None:
    head = (
        f"{'instance':22} {'robots':>6} {'solved':>6} {'s':>6} {'MB':>6} {'gap %':>7} {'ms/L':>6}"
    )
    print(head)
    print("-" * len(head))
    for name, make in instances():
        arena = make()
        problem = MultiRobotPathProblem(arena, N_WAYPOINTS, ("length", "makespan"), timing="waits")
        reference = problem.reference_lengths()  # exact single-robot lengths (cached)
        t0 = time.perf_counter()
        plan = prioritized_plan(arena, N_WAYPOINTS)
        seconds = time.perf_counter() - t0
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        gap = 100 * (plan.length / reference.sum() - 1)
        ratio = plan.makespan / reference.max()
        solved = "yes" if plan.feasible else f"no({len(plan.conflicts)})"
        print(
            f"{name:22} {arena.n_robots:6d} {solved:>6} {seconds:6.1f} {peak:6.0f} {gap:7.3f} "
            f"{ratio:6.3f}"
        )


if __name__ == "__main__":
    main()
