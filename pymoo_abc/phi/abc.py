"""The classic ABC coefficient of Karaboga (2005), drawn uniformly from ``[-1, 1]``.

It is the coefficient of Eq. 6 of the paper:

.. math:: \\phi_{ij} \\sim U[-1, 1]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pymoo_abc.phi.base import PhiRule


class ClassicPhi(PhiRule):
    """``phi_ij ~ U[-1, 1]``, drawn independently for every move and dimension.

    The classic coefficient of the search equation, Eq. 6 of the paper.
    """

    name = "abc"

    def __call__(self, algorithm: Any, shape: tuple[int, int]) -> np.ndarray:
        return algorithm.random_state.uniform(-1.0, 1.0, size=shape)
