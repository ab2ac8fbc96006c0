"""
A crowded warehouse: waiting against detouring
==============================================

Twelve robots cross a warehouse: ten go from one dock to the other but to a different aisle, two
go up and down the cross-aisles. Alone, every robot would take its exact shortest path; together
they meet at the aisle crossings. In the timed model (``timing="waits"``) a robot may leave later
or stop at a waypoint, so it can *yield* instead of detouring, and the objectives ``length`` and
``makespan`` (latest arrival) form a front of detour against wait.

:class:`~problems.PrioritizedSampling` plans the robots one at a time (longest first): each
takes its shortest path with the smallest waits that keep it clear of the robots planned before
it, or a short detour where waiting cannot help. AMOABC then starts from that plan and
perturbations of it.
"""

# %%
# The arena and the exact single-robot paths
# ------------------------------------------
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from pymoo.optimize import minimize

from problems import (
    MultiRobotPathProblem,
    PrioritizedSampling,
    ReferencePathSampling,
    animate,
    plot_arena,
    plot_front,
    prioritized_plan,
    shortest_path,
)
from problems.generators import warehouse
from problems.geometry import close_pairs
from pymoo_abc import AMOABC

arena = warehouse(12, pattern="cross", robot_radius=0.2)
alone = [shortest_path(arena, i)[1] for i in range(arena.n_robots)]
problem = MultiRobotPathProblem(
    arena, n_waypoints=6, objectives=("length", "makespan"), timing="waits"
)
ref = problem.reference_lengths()
print(f"{arena.n_robots} robots, {arena.n_obstacles} shelves, min_separation "
      f"{arena.min_separation:g}; exact lengths sum {ref.sum():.3f}, longest {ref.max():.3f}")

# each robot on its own shortest path, all leaving at t = 0: which pairs would meet?
t0, p0 = problem.trajectories(problem.encode(ReferencePathSampling().reference(problem)[None]))
meet = close_pairs(p0, arena.min_separation, t0)
pairs = zip(meet.a, meet.b, meet.time, strict=True)
print("meetings on the exact paths:", [(int(a), int(b), round(float(t), 2)) for a, b, t in pairs])
ax = plot_arena(arena, alone)
ax.set_title("exact single-robot shortest paths")
plt.show()

# %%
# The prioritized plan
# --------------------
# The plan is collision-free: some robots wait (at their start or at a waypoint) for others to
# pass.
plan = prioritized_plan(arena, 6)
x_plan = problem.encode(plan.paths[None], plan.delays[None], plan.waits[None])
F_plan, G_plan = problem.evaluate(x_plan, return_values_of=["F", "G"])
print(f"plan: feasible {plan.feasible}, order {[int(r) for r in plan.order]}")
print(f"      length {F_plan[0, 0]:.3f} (gap {(F_plan[0, 0] - ref.sum()) / ref.sum():.2%}), "
      f"makespan {F_plan[0, 1]:.3f} ({F_plan[0, 1] / ref.max():.3f} x the longest path)")
for r in range(arena.n_robots):
    wait = plan.delays[r] + plan.waits[r].sum()
    if wait > 0:
        print(f"      robot {r} waits {wait:.2f} in all (delay {plan.delays[r]:.2f})")

# %%
# AMOABC from the plan: the front of length against makespan
# ----------------------------------------------------------
res = minimize(problem, AMOABC(sampling=PrioritizedSampling()), ("n_eval", 3000), seed=1)
order = np.argsort(res.F[:, 0])
F, X = res.F[order], res.X[order]
print(f"{len(F)} collision-free solutions on the front:")
for f in F:
    print(f"  length {f[0]:.3f} (gap {(f[0] - ref.sum()) / ref.sum():.2%}), "
          f"makespan {f[1]:.3f} ({f[1] / ref.max():.3f} x)")
dominated = np.any(np.all(F <= F_plan[0], axis=1))
print("some front solution dominates or equals the plan:", bool(dominated))
plot_front(problem, F, X)
plt.show()

# %%
# Robots waiting and yielding
# ---------------------------
# The animation follows the timed trajectories of the front's shortest solution, the one that
# waits most: a robot that waits stands still at its start or at a waypoint while another one
# passes.
times, points = problem.trajectories(X[0])
gif = animate(arena, list(points[0]), Path(tempfile.mkdtemp()) / "warehouse.gif",
              times=list(times[0]), fps=8, n_frames=48, dpi=60)
print(f"wrote {gif.name}")

# sphinx_gallery_thumbnail_number = 2
