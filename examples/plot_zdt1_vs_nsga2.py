"""
AMOABC against NSGA-II on ZDT1
==============================

Both algorithms get the same budget of 6,000 evaluations on the 30-variable ZDT1 problem, with
the same seed. We compare the final fronts with the true Pareto front and measure their
hypervolume (reference point 1.1 in both objectives) and their IGD.
"""

# %%
# Run both algorithms
# -------------------
# :class:`~pymoo_abc.AMOABC` is a pymoo algorithm like any other: it goes straight into
# :func:`pymoo.optimize.minimize`. ``res.F`` is its external Pareto archive.
import time

import matplotlib.pyplot as plt
import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.indicators.igd import IGD
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC

problem = get_problem("zdt1")
budget = ("n_eval", 6000)
results = {}
for name, algorithm in [("AMOABC", AMOABC(n_sources=20)), ("NSGA-II", NSGA2(pop_size=100))]:
    start = time.perf_counter()
    res = minimize(problem, algorithm, budget, seed=1)
    results[name] = (res, time.perf_counter() - start)

# %%
# Indicators
# ----------
# Higher hypervolume and lower IGD are better.
pf = problem.pareto_front()
hv, igd = HV(ref_point=np.array([1.1, 1.1])), IGD(pf)
print(f"{'algorithm':10s} {'front':>6s} {'HV':>7s} {'IGD':>8s} {'seconds':>8s}")
for name, (res, seconds) in results.items():
    print(f"{name:10s} {len(res.F):6d} {hv(res.F):7.4f} {igd(res.F):8.5f} {seconds:8.2f}")
print(f"{'true front':10s} {'':6s} {hv(pf):7.4f}")

# %%
# The fronts
# ----------
fig, ax = plt.subplots(figsize=(6, 4.5), layout="constrained")
ax.plot(pf[:, 0], pf[:, 1], color="k", linewidth=1, label="true Pareto front")
for (name, (res, _)), marker in zip(results.items(), ["o", "s"], strict=True):
    ax.scatter(res.F[:, 0], res.F[:, 1], s=14, marker=marker, alpha=0.8,
               label=f"{name} ({len(res.F)} points)")
ax.set_xlabel("$f_1$")
ax.set_ylabel("$f_2$")
ax.set_title("ZDT1, 6,000 evaluations, seed 1")
ax.legend()
ax.grid(True, alpha=0.3)
plt.show()
