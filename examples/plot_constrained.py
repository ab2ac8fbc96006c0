"""
Constrained problems: BNH and TNK
=================================

AMOABC handles inequality constraints (``G <= 0``) by constraint domination: a feasible source
beats an infeasible one, a smaller violation beats a larger one, and between feasible sources
Pareto dominance decides. The external archive keeps only feasible solutions. Two classic
constrained test problems:

- **BNH** (Binh and Korn): two constraints that cut off part of the objective space;
- **TNK** (Tanaka): a wavy constraint makes the feasible region, and the front, disconnected.
"""

# %%
# The true fronts
# ---------------
# pymoo computes BNH's front analytically but downloads TNK's; we compute TNK's from a dense
# grid instead (its objectives are its variables, so the front is the non-dominated part of the
# feasible grid points).
import matplotlib.pyplot as plt
import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC


def grid_front(problem, n=1200, upper=1.1):
    """Non-dominated feasible points of a dense grid (for problems with F = X)."""
    g = np.linspace(1e-6, upper, n)
    X = np.column_stack([a.ravel() for a in np.meshgrid(g, g)])
    out = problem.evaluate(X, return_as_dictionary=True)
    F = out["F"][np.all(out["G"] <= 0, axis=1)]
    F = F[np.lexsort((F[:, 1], F[:, 0]))]
    keep = F[:, 1] < np.minimum.accumulate(np.concatenate([[np.inf], F[:-1, 1]]))
    return F[keep]


fronts = {"bnh": get_problem("bnh").pareto_front(), "tnk": grid_front(get_problem("tnk"))}
for name, pf in fronts.items():
    print(f"{name.upper()}: {len(pf)} points on the true front")

# %%
# Solve both with AMOABC and NSGA-II
# ----------------------------------
# Same budget (5,000 evaluations) and seed for both algorithms. Hypervolume is measured with the
# reference point ``nadir + 0.1 (nadir - ideal)`` of the true front.
runs = {}
for name, pf in fronts.items():
    problem = get_problem(name)
    ideal, nadir = pf.min(axis=0), pf.max(axis=0)
    hv = HV(ref_point=nadir + 0.1 * (nadir - ideal))
    for label, algorithm in [("AMOABC", AMOABC(n_sources=20)), ("NSGA-II", NSGA2(pop_size=100))]:
        res = minimize(problem, algorithm, ("n_eval", 5000), seed=1)
        feasible = bool(np.all(res.CV <= 0))
        runs[name, label] = res
        print(f"{name.upper():4s} {label:8s} {len(res.F):4d} solutions, all feasible: {feasible},"
              f" HV {hv(res.F):8.4f} (true front {hv(pf):8.4f})")

# %%
# The fronts
# ----------
fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), layout="constrained")
for ax, name in zip(axes, ["bnh", "tnk"], strict=True):
    pf = fronts[name]
    ax.scatter(pf[:, 0], pf[:, 1], s=3, color="0.6", label="true Pareto front")
    for label, marker in [("AMOABC", "o"), ("NSGA-II", "x")]:
        F = runs[name, label].F
        ax.scatter(F[:, 0], F[:, 1], s=16, marker=marker, label=f"{label} ({len(F)})")
    ax.set_title(name.upper())
    ax.set_xlabel("$f_1$")
    ax.set_ylabel("$f_2$")
    ax.grid(True, alpha=0.3)
    ax.legend()
plt.show()
