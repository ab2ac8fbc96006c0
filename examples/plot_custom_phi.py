"""
A coefficient rule of your own
==============================

The ABC search equation moves a source by :math:`\\phi_{ij} (x_{ij} - x_{kj})`; the paper's
three AMOABC variants differ only in how :math:`\\phi` is drawn. ``AMOABC(phi=...)`` takes a rule
name, a plain function ``func(algorithm, shape) -> array``, or a :class:`~pymoo_abc.PhiRule`
subclass. Here we write an *annealed* rule -- wide steps early, narrow steps late, the opposite
of the paper's Eq. 11 -- and compare it with the built-in rules on ZDT1 and DTLZ2, following the
hypervolume during the run.
"""

# %%
# Two ways to write a rule
# ------------------------
# A function is enough when the rule needs no preparation. It must draw its random numbers from
# ``algorithm.random_state`` so that runs stay reproducible from their seed.
import matplotlib.pyplot as plt
import numpy as np
from pymoo.core.callback import Callback
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC, PhiRule
from pymoo_abc.budget import max_evaluations


def gaussian_phi(algorithm, shape):
    """phi ~ N(0, 0.5^2): most steps small, a few large."""
    return algorithm.random_state.normal(0.0, 0.5, size=shape)


# %%
# A :class:`~pymoo_abc.PhiRule` can prepare itself once per run in ``setup`` -- here it reads the
# evaluation budget from the termination, to know how far the run has progressed.
class AnnealedPhi(PhiRule):
    """``phi ~ U[-w, w]`` with ``w`` shrinking linearly from ``start`` to ``end`` over the run."""

    name = "annealed"

    def __init__(self, start=1.0, end=0.1):
        self.start, self.end = float(start), float(end)
        self.budget = None

    def setup(self, algorithm):
        budget = max_evaluations(algorithm.termination)
        if not np.isfinite(budget):
            raise ValueError("phi: AnnealedPhi needs an evaluation budget, e.g. ('n_eval', 5000)")
        self.budget = budget

    def __call__(self, algorithm, shape):
        progress = min(algorithm.evaluator.n_eval / self.budget, 1.0)
        width = self.start + (self.end - self.start) * progress
        return algorithm.random_state.uniform(-width, width, size=shape)


# %%
# Compare the rules
# -----------------
# The same budget and seed for every rule; a callback records the hypervolume of the archive
# (``algorithm.opt``) after every cycle. ``minimize`` runs a copy of the algorithm, so the
# recorded history is read from ``res.algorithm.callback``. Two problems: ZDT1, whose optimal
# ``x_2 .. x_n`` lie *on* the lower bound 0, and DTLZ2, whose optimal ``x_M`` lie inside the box
# at 0.5.
class HVHistory(Callback):
    def __init__(self, hv):
        super().__init__()
        self.hv, self.rows = hv, []

    def notify(self, algorithm):
        self.rows.append((algorithm.evaluator.n_eval, self.hv(algorithm.opt.get("F"))))


rules = {
    "abc (U[-1, 1])": "abc",
    "amoabc1 (Eq. 10)": "amoabc1",
    "amoabc2 (Eq. 11)": "amoabc2",
    "amoabc3 (Eqs. 12-13)": "amoabc3",
    "gaussian (function)": gaussian_phi,
    "annealed (PhiRule)": AnnealedPhi(),
}
histories = {}
for name, n_eval in [("zdt1", 4000), ("dtlz2", 3000)]:
    problem = get_problem(name)
    hv = HV(ref_point=np.full(problem.n_obj, 1.1))
    for label, phi in rules.items():
        res = minimize(problem, AMOABC(n_sources=20, phi=phi), ("n_eval", n_eval), seed=1,
                       callback=HVHistory(hv))
        histories[name, label] = np.array(res.algorithm.callback.rows)
        print(f"{name.upper():5s} {label:22s} final HV {hv(res.F):.4f}")

# %%
# Hypervolume during the run
# --------------------------
# On ZDT1 the paper's rule 3 races ahead. As written it has no random term: with a colony of 20
# its coefficient is close to -1 for every bee, so a move copies the partner's coordinate (plus
# the pull toward an archive member) -- which happens to pay off on ZDT1, whose optimum lies on
# a bound. On DTLZ2, with the optimum inside the box, all six rules end within about 1 % of each
# other. One seed only: the :doc:`../benchmarks` page compares the rules over many seeds.
fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained")
for ax, (name, low, high) in zip(axes, [("zdt1", 0.5, 0.9), ("dtlz2", 0.4, 0.8)], strict=True):
    for label in rules:
        rows = histories[name, label]
        ax.plot(rows[:, 0], rows[:, 1], label=label)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("hypervolume (reference 1.1 per objective)")
    ax.set_title(f"{name.upper()}, seed 1")
    ax.set_ylim(low, high)
    ax.grid(True, alpha=0.3)
axes[1].legend(loc="lower right")
plt.show()
