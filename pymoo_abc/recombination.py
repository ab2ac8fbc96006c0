"""The recombination of vanishing moves: a candidate that barely moved is mixed with its guide.

Beyond 100 variables a move changes about two of them (``dim_rate="auto"``), and once the
colony has gathered, its steps (differences between sources) become far smaller than anything
that could matter: in a probe on ``warehouse_swap100``, whose sources all start as
perturbations of one prioritized plan, half of the candidates differed from their source by
less than 0.2 % of a variable's range. Such a move *vanishes* (:func:`vanishing_rows`): its
candidate is instead recombined with its guide (:func:`recombine`: each variable from the guide
with probability ``guide_crossover``, a uniform crossover) and mutated (``vanish_mutation``,
pymoo's polynomial mutation with index 20 by default). The recombination gathers into one
candidate the improvements that different sources made to different variables, which the move
cannot do; the mutation takes steps scaled by the bounds, which do not shrink. By default this
happens beyond 300 variables only (:func:`auto_min_step`). See :class:`~pymoo_abc.AMOABC`
(``min_step``) and :ref:`defaults-min-step` for the measurements.
"""

from __future__ import annotations

import numpy as np

#: ``min_step="auto"``: this floor beyond ``AUTO_MIN_STEP_VARS`` variables, none up to it
AUTO_MIN_STEP = 0.02
AUTO_MIN_STEP_VARS = 300


def auto_min_step(n_var: int) -> float:
    """The ``min_step="auto"`` rule: ``0.02`` if ``n_var > 300`` else ``0`` (off).

    At 0.01 on the standard suite (at most 30 variables) it won ZDT4 and C1-DTLZ1 but cost
    DTLZ2, DTLZ5, WFG7 and TNK, and on ``crossing10`` (250 variables) and ``ring_swap6`` (114)
    it lost; it won the warehouse swaps (380 to 1,900 variables), where 0.02 won more; see
    :ref:`defaults-min-step`.
    """
    n_var = int(n_var)
    if n_var < 1:
        raise ValueError(f"n_var: expected a positive integer, got {n_var}")
    return AUTO_MIN_STEP if n_var > AUTO_MIN_STEP_VARS else 0.0


def vanishing_rows(
    V: np.ndarray, X: np.ndarray, xl: np.ndarray, xu: np.ndarray, min_step: float
) -> np.ndarray:
    """Indices of the rows of ``V`` that moved no variable by ``min_step`` of its range.

    A variable counts as moved when ``0 < |v_j - x_j|`` and ``|v_j - x_j| >= min_step *
    (xu_j - xl_j)``, so a variable with ``xl_j == xu_j`` never does, and ``min_step = 0``
    gives the rows that did not move at all.

    Examples
    --------
    >>> X = np.zeros((3, 2))
    >>> V = np.array([[0.001, 0.0], [0.5, 0.0], [0.0, 0.0]])
    >>> vanishing_rows(V, X, np.zeros(2), np.ones(2), 0.01).tolist()
    [0, 2]
    """
    d = np.abs(V - X)
    moved = (d > 0) & (d >= min_step * (xu - xl))
    return np.flatnonzero(~moved.any(axis=1))


def recombine(
    V: np.ndarray, guide: np.ndarray, rate: float, random_state: np.random.Generator
) -> np.ndarray:
    """Uniform crossover: each entry from ``guide`` with probability ``rate``, else from ``V``.

    Draws one uniform number per entry (``V.shape``), whatever ``rate`` is.
    """
    take = random_state.random(V.shape) < rate
    return np.where(take, guide, V)
