"""
Your own arena, from a file
===========================

Arenas are small TOML files: bounds, robots (start and target), polygon obstacles, the robot
radius and a clearance. This example writes one, loads it with :func:`~problems.load_arena`,
solves it with AMOABC and plots the result. :func:`~problems.save_arena` writes any
:class:`~problems.Arena` back to a file.
"""

# %%
# Write an arena file
# -------------------
# Three robots swap sides of a room with a pillar and two walls. Any text editor will do; here
# the file goes to a temporary directory.
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from pymoo.optimize import minimize

from problems import (
    MultiRobotPathProblem,
    ReferencePathSampling,
    load_arena,
    plot_arena,
    save_arena,
    shortest_path,
)
from pymoo_abc import AMOABC

TOML = """\
# A room with a pillar and two walls; three robots swap sides.
name = "room"
bounds = [0, 0, 12, 8]      # xmin, ymin, xmax, ymax
robot_radius = 0.2
clearance = 0.1              # obstacles count as inflated by 0.2 + 0.1

[[robots]]
start = [0.5, 4]
target = [11.5, 4]

[[robots]]
start = [11.5, 1]
target = [0.5, 7]

[[robots]]
start = [6, 0.5]
target = [6, 7.5]

[[obstacles]]                # the pillar
vertices = [[5, 3], [7, 3], [7, 5], [5, 5]]

[[obstacles]]                # a wall from the bottom
vertices = [[3, 0], [3.5, 0], [3.5, 3.5], [3, 3.5]]

[[obstacles]]                # a wall from the top, slanted
vertices = [[8.5, 8], [9, 8], [9.6, 4.5], [9.1, 4.5]]

[metadata]
source = "the pymoo-abc gallery"
"""
folder = Path(tempfile.mkdtemp())
path = folder / "room.toml"
path.write_text(TOML)

arena = load_arena(path)
print(arena)
print(f"inflation {arena.inflation:g}, robots conflict closer than {arena.min_separation:g}")

# %%
# The arena and the exact shortest paths
# --------------------------------------
# Each robot's exact shortest path, alone, avoiding the inflated obstacles: a lower bound for
# every feasible solution.
exact = [shortest_path(arena, i) for i in range(arena.n_robots)]
for i, (length, corners) in enumerate(exact):
    print(f"robot {i}: shortest length {length:.3f} with {len(corners) - 2} corners")
ax = plot_arena(arena, [p for _, p in exact], annotate_obstacles=True)
ax.set_title("room: exact shortest paths (each robot alone)")
plt.show()

# %%
# Solve it
# --------
# Length and smoothness, the case-2 objectives of the paper. Robots 0 and 2 cross in the middle
# of the room, so the joint solution must also keep them apart in time. As in the other arena
# examples, a move changes about two coordinates (``dim_rate``), and ``return_least_infeasible``
# (a pymoo option) keeps the least infeasible solution in ``res`` should none be feasible.
n_waypoints = max(6, max(len(p) - 2 for _, p in exact) + 2)
problem = MultiRobotPathProblem(arena, n_waypoints=n_waypoints,
                                objectives=("length", "smoothness"))
algorithm = AMOABC(n_sources=20, sampling=ReferencePathSampling(), dim_rate=2 / problem.n_var,
                   return_least_infeasible=True)
res = minimize(problem, algorithm, ("n_eval", 4000), seed=1)
best = int(np.argmin(res.F[:, 0]))
print(f"{len(res.F)} solutions, all feasible: {bool(np.all(res.CV <= 0))}")
print(f"shortest: length {res.F[best, 0]:.3f} (exact optimum "
      f"{sum(length for length, _ in exact):.3f}), smoothness {res.F[best, 1]:.3f} rad")
ax = plot_arena(arena, problem.decode(res.X[best])[0])
ax.set_title("room: the shortest solution found")
plt.show()

# %%
# Save an arena
# -------------
# :meth:`Arena.with_ <problems.Arena.with_>` gives a validated copy with some fields changed;
# :func:`~problems.save_arena` writes it in the same format, and loading it back gives an equal
# arena.
tight = arena.with_(clearance=0.3, name="room_tight")
saved = save_arena(tight, folder / "room_tight.toml")
print(saved.read_text())
print("round trip equal:", load_arena(saved) == tight)
