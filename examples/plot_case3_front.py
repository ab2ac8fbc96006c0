"""
The front of case 3, and three chosen solutions
===============================================

Case study 3 of the paper: five robots cross a 10 x 10 map among five quadrilaterals, with three
objectives -- total length, smoothness (total turning angle) and makespan (arrival time of the
last robot). A multi-objective run returns a *front* of trade-offs; here we look at it and at
the paths of three solutions chosen from it with :func:`~problems.plot_front`.
"""

# %%
# The shipped arena: the front is a single point
# -----------------------------------------------
# Start from the exact shortest paths (:class:`~problems.ReferencePathSampling`). For the
# shipped robots (radius 0.1) these paths are already free of collisions with each other, and
# they are at once the shortest (length and makespan can do no better) and, because each one is
# a taut string around the obstacle corners, the ones that turn the least around the same
# obstacles. So they dominate every other solution near them, and the front collapses to them.
import matplotlib.pyplot as plt
import numpy as np
from pymoo.optimize import minimize

from problems import (
    MultiRobotPathProblem,
    ReferencePathSampling,
    load_arena,
    plot_front,
    shortest_path,
)
from problems.sampling import reference_waypoints
from pymoo_abc import AMOABC

OBJECTIVES = ("length", "smoothness", "makespan")


def solve(arena, n_eval=8000, seed=1):
    """AMOABC on the arena, started from its exact shortest paths."""
    exact = [shortest_path(arena, i)[1] for i in range(arena.n_robots)]
    n_waypoints = max(6, max(len(p) - 2 for p in exact) + 2)
    problem = MultiRobotPathProblem(arena, n_waypoints=n_waypoints, objectives=OBJECTIVES)
    algorithm = AMOABC(n_sources=20, sampling=ReferencePathSampling(),
                       dim_rate=2 / problem.n_var, return_least_infeasible=True)
    res = minimize(problem, algorithm, ("n_eval", n_eval), seed=seed)
    # the joint "everyone on their own shortest path" solution, for comparison
    reference = np.stack([np.vstack([arena.starts[i], reference_waypoints(p, n_waypoints),
                                     arena.targets[i]]) for i, p in enumerate(exact)])
    ref = problem.evaluate(problem.encode(reference[None]), return_as_dictionary=True)
    return problem, res, ref


arena = load_arena("case3")
problem, res, ref = solve(arena)
print(f"robot radius {arena.robot_radius}: {len(res.F)} solution(s) on the front")
print("  front     :", np.round(res.F, 3).tolist())
print("  reference :", np.round(ref["F"][0], 3).tolist(),
      "collision-free" if np.all(ref["G"] <= 0) else "collides")

# %%
# Bigger robots: a real trade-off
# -------------------------------
# With robots of radius 0.4 (``arena.with_(robot_radius=0.4)``: obstacles inflated by 0.4,
# robots must stay 0.8 apart), the robots' shortest paths collide with each other, so some
# robots must give way -- by a detour (longer), by extra turns (less smooth) or by arriving
# later. Now the objectives conflict and the front has several points.
big = arena.with_(robot_radius=0.4)
problem, res, ref = solve(big)
print(f"robot radius {big.robot_radius}: {len(res.F)} solutions on the front, all feasible: "
      f"{bool(np.all(res.CV <= 0))}")
print("  reference (everyone on their own shortest path):",
      np.round(ref["F"][0], 3).tolist(),
      "collision-free" if np.all(ref["G"] <= 0) else
      f"collides (closest approach {ref['G'][0, -1]:.3f} short of {big.min_separation:g})")
for j, name in enumerate(OBJECTIVES):
    print(f"  {name:10s} from {res.F[:, j].min():7.3f} to {res.F[:, j].max():7.3f}")

# %%
# Three chosen solutions
# ----------------------
# :func:`~problems.plot_front` shows every pair of objectives (left) and the paths of the chosen
# solutions (right). By default it chooses the best solution of each objective: ``A`` the
# shortest, ``B`` the smoothest, ``C`` the one whose last robot arrives first (when one solution
# is best in two objectives, we add the next shortest so that three are shown). The paths are
# far from smooth at this small budget. Short spikes, out and back, are how a robot *waits*:
# robots move at unit speed, so the only way to let another one pass first is to travel further.
extremes = [int(np.argmin(res.F[:, j])) for j in range(len(OBJECTIVES))]
chosen = list(dict.fromkeys(extremes))
for i in np.argsort(res.F[:, 0]):
    if len(chosen) >= min(3, len(res.F)):
        break
    if int(i) not in chosen:
        chosen.append(int(i))
out = plot_front(problem, res.F, res.X, chosen=chosen)
print("chosen rows:", out.chosen.tolist())
for letter, i in zip("ABC", out.chosen, strict=False):
    print(f"  {letter}: " + ", ".join(f"{n} {v:.3f}" for n, v in zip(OBJECTIVES, res.F[i],
                                                                       strict=True)))
plt.show()

# %%
# Any rows can be chosen; for instance the three shortest solutions:
out = plot_front(problem, res.F, res.X, chosen=np.argsort(res.F[:, 0])[:3])
plt.show()
