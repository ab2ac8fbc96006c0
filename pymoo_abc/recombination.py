"""The recombination of vanishing moves: a candidate that barely moved is mixed with its guide.

Beyond 100 variables a move changes about two of them (``dim_rate="auto"``), and once the
colony has gathered, its steps (differences between sources) become far smaller than anything
that could matter: in a probe on ``warehouse_swap100``, whose sources all start as
perturbations of one prioritized plan, half of the candidates differed from their source by
less than 0.2 % of a variable's range. Such a move *vanishes* (:func:`vanishing_rows`): its
candidate is instead recombined with its guide (:func:`recombine`: each variable from the guide
with probability ``guide_crossover``, a uniform crossover; while nothing feasible has been
archived, every guide is the one least infeasible solution, so the move's partner source takes
the guide's place: recombined with that one point, the colony gathered onto it, and MW1 was
feasible in 6 of 30 seeds instead of 16) and mutated (``vanish_mutation``,
pymoo's polynomial mutation with index 20 by default). The recombination gathers into one
candidate the improvements that different sources made to different variables, which the move
cannot do; the mutation takes steps scaled by the bounds, which do not shrink. How many of the
vanishing moves are recombined is ``vanish_rate``: by default (:func:`auto_vanish_rate`) all of
them beyond 300 variables, and up to 300 a share that the colony adapts to what each way
brings into the archive (:mod:`pymoo_abc.credit`). See :class:`~pymoo_abc.AMOABC`
(``min_step``, ``vanish_rate``) and :ref:`defaults-min-step` for the measurements.
"""

from __future__ import annotations

import numpy as np

#: ``vanish_rate="auto"``: always recombine beyond this many variables, adapt up to it
AUTO_VANISH_VARS = 300


def auto_vanish_rate(n_var: int) -> float | str:
    """The ``vanish_rate="auto"`` rule: ``1.0`` if ``n_var > 300`` else ``"adaptive"``.

    Beyond 300 variables (the warehouses, whose sources all start from one prioritized plan)
    recombining every vanishing move won; up to 300 it won ZDT4 and C1-DTLZ1 and lost
    ``ring_swap6``, ``crossing10`` and TNK, so there the colony measures it during the run
    (:mod:`pymoo_abc.credit`); see :ref:`defaults-min-step`.
    """
    n_var = int(n_var)
    if n_var < 1:
        raise ValueError(f"n_var: expected a positive integer, got {n_var}")
    return 1.0 if n_var > AUTO_VANISH_VARS else "adaptive"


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
