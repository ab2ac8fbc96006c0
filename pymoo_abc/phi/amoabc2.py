"""AMOABC2: the classic coefficient scaled by the progress of the run.

Eq. 11 of the paper:

.. math:: \\phi_{ij} = \\phi^0_{ij} \\cdot
   \\frac{\\mathrm{iteration}}{\\mathrm{maximum\\ iteration}}, \\quad \\phi^0_{ij} \\sim U[-1, 1]

Read (as NOTES.md does) as a fresh ``U[-1, 1]`` draw scaled by the run's progress: the steps start
near zero and grow to the classic range, the opposite of annealing. The iteration is the
algorithm's cycle counter ``n_iter``; the maximum iteration comes from the run's termination:
``n_max_gen`` of a generation-based criterion, or, for an evaluation-based one, the number of
cycles the budget allows, ``1 + ceil((n_max_evals - n_sources) / (2 n_sources))`` (each cycle
spends one employed and one onlooker batch). With both, the smaller; with neither (e.g. a pure
time-based termination) :meth:`setup` raises ``ValueError``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pymoo_abc.budget import max_evaluations, max_generations
from pymoo_abc.phi.base import PhiRule


class AMOABC2Phi(PhiRule):
    """``phi_ij = U[-1, 1] * iteration / max_iteration``: steps that grow over the run.

    The rule of Eq. 11 of the paper.
    """

    name = "amoabc2"

    def __init__(self) -> None:
        self.max_iteration: float | None = None

    def setup(self, algorithm: Any) -> None:
        term = algorithm.termination
        n_gen = max_generations(term)
        n_eval = max_evaluations(term)
        candidates = [n_gen]
        if math.isfinite(n_eval):
            n = algorithm.n_sources
            n0 = getattr(algorithm, "n_initial_", n)  # the initial sample (AMOABC.n_initial)
            candidates.append(1 + math.ceil(max(n_eval - n0, 0) / (2 * n)))
        max_iteration = min(candidates)
        if not math.isfinite(max_iteration):
            raise ValueError(
                "phi='amoabc2' needs the run's maximum iteration, but the termination "
                f"{type(term).__name__} has neither an n_gen nor an n_eval limit; use e.g. "
                "termination=('n_eval', 10000) or ('n_gen', 200)"
            )
        self.max_iteration = max(float(max_iteration), 1.0)

    def __call__(self, algorithm: Any, shape: tuple[int, int]) -> np.ndarray:
        if self.max_iteration is None:
            self.setup(algorithm)
        ratio = min(algorithm.n_iter / self.max_iteration, 1.0)
        return algorithm.random_state.uniform(-1.0, 1.0, size=shape) * ratio
