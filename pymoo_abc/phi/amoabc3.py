"""AMOABC3: one coefficient for the whole colony, from its total fitness.

Eqs. 12-13 of the paper, exactly as written:

.. math::
   G = \\exp\\Big(-\\sum_{i=1}^{n} \\mathrm{fitness}(i)\\Big), \\qquad \\phi_{ij} = 2G - 1

The sum runs over the fitness (Eq. 5, as used for the onlooker roulette; see
:mod:`pymoo_abc.fitness`) of the colony's food sources at the time of the move. There is no random
term: every bee of a batch gets the same coefficient. With fitness in (0, 1] and ``n`` sources,
``phi`` lies in ``[2 exp(-n) - 1, 1)``; for any sizeable colony it is close to ``-1``, which turns
the move into "copy the partner's coordinate".
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pymoo_abc.phi.base import PhiRule


class AMOABC3Phi(PhiRule):
    """``phi_ij = 2 exp(-sum_i fitness_i) - 1`` for every bee and dimension.

    The rule of Eqs. 12-13 of the paper.
    """

    name = "amoabc3"
    needs_fitness = True

    def __call__(self, algorithm: Any, shape: tuple[int, int]) -> np.ndarray:
        g = np.exp(-float(np.sum(algorithm.fitness)))
        return np.full(shape, 2.0 * g - 1.0)
