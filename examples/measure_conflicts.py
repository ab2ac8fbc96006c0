"""
The separation constraint: per-robot summed shortfall against the single worst-pair column
==========================================================================================

Same arena, start (the exact single-robot paths), budget and seeds for both forms
(``conflicts="per_robot"``, the default, and ``conflicts="worst"``), with and without timing:
how many runs end collision-free, the median length gap of those that do, and how many robot
pairs are still in conflict in each run's best solution.

Run ``python examples/measure_conflicts.py ARENA N_EVAL``, e.g. ``crossing10 10000``.
"""

import sys
import time

import numpy as np
from pymoo.optimize import minimize

from problems import MultiRobotPathProblem, ReferencePathSampling, load_arena
from problems.geometry import close_pairs
from pymoo_abc import AMOABC

name, n_eval = sys.argv[1], int(sys.argv[2])
arena = load_arena(name)
for conflicts in ("per_robot", "worst"):
    for timing in ("none", "waits"):
        rows = []
        for seed in range(1, 6):
            p = MultiRobotPathProblem(
                arena, 8, ("length", "makespan"), timing=timing, conflicts=conflicts
            )
            t0 = time.perf_counter()
            algo = AMOABC(sampling=ReferencePathSampling())
            res = minimize(p, algo, ("n_eval", n_eval), seed=seed)
            ok = res.opt is not None and len(res.opt) and float(res.opt.get("CV").min()) <= 0
            if ok:
                ref = p.reference_lengths().sum()
                gap = (res.F[:, 0].min() - ref) / ref * 100
            # pairs still in conflict in the least infeasible / best solution
            X = res.opt.get("X") if res.opt is not None and len(res.opt) else res.pop.get("X")
            t, x = p.trajectories(X[:1])
            n_pairs = len(close_pairs(x, arena.min_separation, t).a)
            rows.append((seed, ok, gap if ok else float("nan"), n_pairs, time.perf_counter() - t0))
        feas = sum(r[1] for r in rows)
        gaps = [r[2] for r in rows if r[1]]
        print(f"{name} {conflicts:>9} timing={timing:<5} feasible {feas}/5, median gap "
              f"{np.median(gaps) if gaps else float('nan'):.2f} %, pairs left "
              f"{[r[3] for r in rows]}, {np.mean([r[4] for r in rows]):.1f} s/run", flush=True)
