"""
The paper's four arenas, solved
===============================

The AMOABC paper has three case studies on four arenas: two robots and two squares
(``case1``), a 20 x 20 maze with three and with four robots (``case2_three``,
``case2_four``), and five robots among five quadrilaterals (``case3``). Each is shipped as an
arena file with the objectives the paper optimised. Here AMOABC solves each one with a small
budget, starting from the exact shortest paths, and we compare the lengths it finds with the
exact optimum and with the lengths the paper reports.
"""

# %%
# Solve each arena
# ----------------
# Every robot gets enough waypoints for the corners of its exact shortest path plus two, so the
# optimum is representable. :class:`~problems.ReferencePathSampling` starts the colony from the
# shortest paths and perturbations of them; AMOABC then has to resolve the conflicts *between*
# robots (the inter-robot constraint) and trade length against the second objective.
import matplotlib.pyplot as plt
import numpy as np
from pymoo.optimize import minimize

from problems import (
    MultiRobotPathProblem,
    ReferencePathSampling,
    load_arena,
    plot_arena,
    shortest_path,
)
from pymoo_abc import AMOABC

ARENAS = ["case1", "case2_three", "case2_four", "case3"]
solved = {}
for name in ARENAS:
    arena = load_arena(name)
    exact = [shortest_path(arena, i) for i in range(arena.n_robots)]
    n_waypoints = max(6, max(len(path) - 2 for _, path in exact) + 2)
    problem = MultiRobotPathProblem(arena, n_waypoints=n_waypoints,
                                    objectives=arena.metadata["objectives"])
    # About two coordinates per move: a move that shifts many waypoints at once nearly always
    # cuts an obstacle corner of these tight, corner-hugging paths. return_least_infeasible
    # (a pymoo option) keeps the least infeasible solution in ``res`` if none is feasible.
    algorithm = AMOABC(n_sources=20, sampling=ReferencePathSampling(),
                       dim_rate=2 / problem.n_var, return_least_infeasible=True)
    res = minimize(problem, algorithm, ("n_eval", 4000), seed=1)
    feasible = bool(np.all(res.CV <= 0))
    best = int(np.argmin(res.F[:, 0]))  # the shortest solution of the front
    solved[name] = (arena, problem, res, best, exact)
    print(f"{name:12s} {arena.n_robots} robots, {n_waypoints} waypoints each, objectives "
          f"{', '.join(problem.objectives)}: {len(res.F)} solutions on the front, "
          f"all feasible: {feasible}")

# %%
# Lengths per robot
# -----------------
# ``exact`` is the shortest collision-free length of the robot alone in the shipped arena
# (:func:`~problems.shortest_path`, a lower bound for every feasible path), ``points`` the same
# for a point robot among the tabled polygons (radius 0), ``paper`` the length the paper reports
# (Tables 9, 10, 12, 14, kept in the arena's metadata) and ``ours`` the robot's length in the
# shortest solution AMOABC found, with its gap to ``exact``.
print(f"{'arena':12s} {'robot':>5s} {'straight':>9s} {'exact':>9s} {'points':>9s} {'paper':>9s}"
      f" {'ours':>9s} {'gap %':>6s}")
for name, (arena, problem, res, best, exact) in solved.items():
    paths = problem.decode(res.X[best])[0]
    ours = np.linalg.norm(np.diff(paths, axis=1), axis=2).sum(axis=1)
    points = arena.with_(robot_radius=0.0, clearance=0.0)
    for i in range(arena.n_robots):
        straight = np.linalg.norm(arena.targets[i] - arena.starts[i])
        point_optimum = shortest_path(points, i)[0]
        paper = arena.metadata["paper_lengths"][i]
        gap = max(0.0, 100 * (ours[i] / exact[i][0] - 1))
        # the paper prints 3-4 decimals: allow half a unit of its last digit
        flag = "  <- paper below the point optimum" if paper < point_optimum - 5e-4 else ""
        print(f"{name:12s} {i:5d} {straight:9.4f} {exact[i][0]:9.4f} {point_optimum:9.4f} "
              f"{paper:9.4f} {ours[i]:9.4f} {gap:6.2f}{flag}")

# %%
# Several paper lengths are a little below the optimum for robots of radius 0.1 (the paper gives
# no robot size, the shipped arenas use 0.1), which a point robot could achieve. But two of the
# paper's case-3 lengths, its robots 4 and 5 (our robots 3 and 4: 10.889 and 12.571), are below
# even the point-robot optimum around the tabled obstacles: those paths must clip obstacle
# corners, or the coordinates were rounded. ``python docs/scripts/reference_table.py`` prints the
# same comparison.
#
# The paths
# ---------
# The shortest solution of each front, one figure per arena. The light grey dashed outlines are
# the obstacles inflated by the robot radius: the robot centres must stay out of them.
for name, (arena, problem, res, best, exact) in solved.items():
    ax = plot_arena(arena, problem.decode(res.X[best])[0])
    optimum = sum(length for length, _ in exact)
    ax.set_title(f"{name}: total length {res.F[best, 0]:.3f} (exact optimum {optimum:.3f})")
plt.show()
