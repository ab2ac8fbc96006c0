"""AMOABC1: the classic coefficient at half the step, ``U[-0.5, 0.5]``.

Eq. 10 of the paper:

.. math:: \\phi_{ij} = (b - a)\\,\\mathrm{rand}(0, 1) + a, \\quad a = -0.5,\\ b = 0.5

i.e. ``phi_ij ~ U[-0.5, 0.5]``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pymoo_abc.phi.base import PhiRule


class AMOABC1Phi(PhiRule):
    """``phi_ij = (b - a) * U(0, 1) + a`` with ``a = -0.5`` and ``b = 0.5``.

    The rule of Eq. 10 of the paper.

    Parameters
    ----------
    a, b : float
        The interval; the paper's values are the defaults.
    """

    name = "amoabc1"

    def __init__(self, a: float = -0.5, b: float = 0.5) -> None:
        if not (np.isfinite(a) and np.isfinite(b) and a < b):
            raise ValueError(f"phi: AMOABC1 needs finite a < b, got a={a}, b={b}")
        self.a, self.b = float(a), float(b)

    def __call__(self, algorithm: Any, shape: tuple[int, int]) -> np.ndarray:
        return (self.b - self.a) * algorithm.random_state.random(shape) + self.a

    def __repr__(self) -> str:
        return f"AMOABC1Phi(a={self.a}, b={self.b})"
