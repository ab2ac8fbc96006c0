"""The epsilon-constraint schedule: a violation below a shrinking level counts as feasible.

Takahama and Sakai's epsilon level comparison (2006, IEEE CEC, "Constrained optimization by
the epsilon constrained differential evolution with gradient-based mutation and feasible
elites"): during the first part of a run, a solution whose constraint violation is at most
``eps`` is compared with the others as if it were feasible, by its objectives. ``eps`` starts
at the violation of the best :data:`THETA` share of the initial sample and shrinks to 0:

``eps(t) = eps0 (1 - t / T_c) ** POWER`` for ``t < T_c``, 0 afterwards,

with ``t`` the evaluations used and ``T_c`` a share of the evaluation budget. Only the
colony's comparisons (greedy selection, the onlookers' roulette, the initial ranking) see the
relaxed violation; the external archive takes truly feasible solutions only, so what a run
reports is never infeasible.

On a problem whose violation has local minima that its objectives do not have (MW1's
``sin ** 8`` term), the objectives then pull the colony past them. AMOABC's default,
``epsilon_until="auto"`` (:func:`auto_epsilon_until`), runs the schedule over the first
:data:`AUTO_EPSILON_UNTIL` of the budget up to :data:`AUTO_EPSILON_VARS` variables; see
:ref:`defaults-epsilon` for the measurements.
"""

from __future__ import annotations

import math

import numpy as np

#: ``epsilon_until="auto"``: the schedule runs up to this many variables, not beyond
AUTO_EPSILON_VARS = 100
#: ``epsilon_until="auto"``: the share of the evaluation budget over which the level shrinks
AUTO_EPSILON_UNTIL = 0.7

#: share of the initial sample whose violation sets the starting level (Takahama and Sakai)
THETA = 0.2
#: exponent of the level's decay (Takahama and Sakai's ``cp``)
POWER = 5


def auto_epsilon_until(n_var: int) -> float:
    """The ``epsilon_until="auto"`` rule: :data:`AUTO_EPSILON_UNTIL` up to 100 variables, else 0.

    Examples
    --------
    >>> auto_epsilon_until(15), auto_epsilon_until(101)
    (0.7, 0.0)
    """
    return AUTO_EPSILON_UNTIL if n_var <= AUTO_EPSILON_VARS else 0.0


def initial_level(CV: np.ndarray, theta: float = THETA) -> float:
    """The starting level: the ``ceil(theta * n)``-th smallest finite violation of ``CV``.

    Parameters
    ----------
    CV : ndarray, shape (n,)
        Constraint violations of the initial sample (``0`` where feasible; NaN or ``inf`` where
        invalid, ignored).
    theta : float
        Share of the sample, in ``(0, 1]``.

    Returns
    -------
    float
        ``0.0`` when nothing is finite, or when at least that share is already feasible.

    Examples
    --------
    >>> initial_level(np.array([0.0, 3.0, 1.0, 2.0, 4.0]), theta=0.6)
    2.0
    """
    CV = np.asarray(CV, dtype=float)
    CV = np.sort(CV[np.isfinite(CV)])
    if len(CV) == 0:
        return 0.0
    return float(CV[max(math.ceil(theta * len(CV)), 1) - 1])


def level(eps0: float, used: float, until: float) -> float:
    """``eps0 (1 - used / until) ** POWER`` while ``used < until``, else 0.

    Parameters
    ----------
    eps0 : float
        Starting level (:func:`initial_level`).
    used : float
        Evaluations used so far.
    until : float
        Evaluations after which the level is 0 (``0``: always 0).
    """
    if eps0 <= 0 or used >= until:
        return 0.0
    return float(eps0 * (1.0 - used / until) ** POWER)


def relax(CV: np.ndarray, eps: float) -> np.ndarray:
    """``CV`` with every violation ``<= eps`` set to 0 (NaN and ``inf`` stay as they are).

    Examples
    --------
    >>> relax(np.array([0.0, 0.5, 2.0, np.inf]), 1.0).tolist()
    [0.0, 0.0, 2.0, inf]
    """
    CV = np.asarray(CV, dtype=float)
    if eps <= 0:
        return CV
    return np.where(CV <= eps, 0.0, CV)
