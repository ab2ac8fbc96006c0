"""Prioritized planning alone on crowded arenas: solved, time, memory, length gap, makespan.

Run: ``python examples/bench_prioritized.py`` (under a minute on two cores).

Per instance: whether the plan is collision-free (exact check), planning seconds, the peak
resident memory of the process so far (``resource.getrusage``, so it only grows down the
table), the total length over the sum of the exact single-robot lengths, the makespan over
the longest single shortest path, and how many robots were moved to a lane. Generated
instances use 6 waypoints and waits; catalogue arenas use their own timing and the waypoints
of ``pymoo-abc solve`` (``max(6, most corners of an exact shortest path + 2)``).
"""

from __future__ import annotations

import resource
import time

from problems import MultiRobotPathProblem, load_arena
from problems.prioritized import prioritized_plan
from problems.shortest_path import shortest_path

N_WAYPOINTS = 6


def _catalogue(name: str):
    arena = load_arena(name)
    corners = max(len(shortest_path(arena, i)[1]) - 2 for i in range(arena.n_robots))
    return arena, max(N_WAYPOINTS, corners + 2), arena.metadata.get("timing", "none")


def instances():
    yield "crossing10", lambda: (load_arena("crossing10"), N_WAYPOINTS, "waits")
    yield "case2_four", lambda: (load_arena("case2_four"), N_WAYPOINTS, "waits")
    try:
        from problems.generators import warehouse
    except ImportError:  # the generator is not there yet
        return
    yield "warehouse(20)", lambda: (warehouse(20), N_WAYPOINTS, "waits")
    yield "warehouse(50, r=0.3)", lambda: (warehouse(50, robot_radius=0.3), N_WAYPOINTS, "waits")
    yield "warehouse(100)", lambda: (warehouse(100), N_WAYPOINTS, "waits")
    for name in ("warehouse_swap100", "warehouse_cross50"):
        yield name, lambda name=name: _catalogue(name)


def main() -> None:
    head = (
        f"{'instance':22} {'robots':>6} {'wp':>3} {'solved':>6} {'s':>6} {'MB':>6} {'gap %':>7} "
        f"{'ms/L':>6} {'lanes':>5}"
    )
    print(head)
    print("-" * len(head))
    for name, make in instances():
        arena, n_wp, timing = make()
        problem = MultiRobotPathProblem(arena, n_wp, ("length", "makespan"), timing=timing)
        reference = problem.reference_lengths()  # exact single-robot lengths (cached)
        t0 = time.perf_counter()
        plan = prioritized_plan(arena, n_wp, timing=timing)
        seconds = time.perf_counter() - t0
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        gap = 100 * (plan.length / reference.sum() - 1)
        ratio = plan.makespan / reference.max()
        solved = "yes" if plan.feasible else f"no({len(plan.conflicts)})"
        print(
            f"{name:22} {arena.n_robots:6d} {n_wp:3d} {solved:>6} {seconds:6.1f} {peak:6.0f} "
            f"{gap:7.3f} {ratio:6.3f} {getattr(plan, 'lanes', 0):5d}",
            flush=True,
        )


if __name__ == "__main__":
    main()
