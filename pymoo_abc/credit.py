"""Operator credit: which of two ways to make a candidate pays more, measured during the run.

A vanishing move (:mod:`pymoo_abc.recombination`) can be kept as it is, a tiny step, or
recombined with its guide and mutated, a jump. Which pays depends on the problem: on ZDT4 and
DTLZ4 the jumps escape local fronts and spread the front, on ``ring_swap6`` and TNK the tiny
steps pay. With ``vanish_rate="adaptive"`` the colony measures it: each vanishing candidate is
recombined with probability ``p`` (arm 1) and kept otherwise (arm 0), and each candidate is
credited to its arm with what it brought to the run (:func:`credit_of`): 1 if it would enter
the archive, else 0; while nothing feasible has been archived, the share of its parent's
constraint violation that it removed. ``p`` follows the arms' mean credit per evaluation
(probability matching, as in Thierens 2005, GECCO, "An adaptive pursuit strategy for
allocating operator probabilities"; crediting an operator with its archive entries is Borg
MOEA's rule, Hadka and Reed 2013), kept within ``[P_MIN, 1 - P_MIN]`` so that neither arm
stops being measured; the sums decay by :data:`DECAY` per cycle so that ``p`` follows the run.

The boundary search (:mod:`pymoo_abc.boundary`) uses the same measurement with the moves'
candidates as arm 0 and the boundary candidates as arm 1, and sizes its phase by the ratio of
their mean credits, ``p / (1 - p)``.
"""

from __future__ import annotations

import numpy as np

#: least probability of either arm, so that both keep being measured
P_MIN = 0.05
#: factor applied to the credits and counts once per cycle (a memory of about ten cycles)
DECAY = 0.9


def violation_decrease(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """Share of ``before`` (positive violations) that ``after`` removed, in ``[0, 1]``.

    A NaN or infinite ``after`` (an invalid evaluation) removed nothing.

    Examples
    --------
    >>> violation_decrease(np.array([2.0, 2.0, 2.0, 2.0]), np.array([1.0, 0.0, 3.0, np.nan]))
    array([0.5, 1. , 0. , 0. ])
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.clip((before - after) / before, 0.0, 1.0)
    return np.where(np.isfinite(share), share, 0.0)


def credit_of(archive, F: np.ndarray, CV: np.ndarray, CV_parent: np.ndarray) -> np.ndarray:
    """The credit of candidates ``(F, CV)`` whose parents have violation ``CV_parent``.

    Parameters
    ----------
    archive : ParetoArchive
        The run's archive (:class:`~pymoo_abc.archive.ParetoArchive`), before the candidates
        are offered to it.
    F : ndarray, shape (n, n_obj)
        The candidates' objectives.
    CV, CV_parent : ndarray, shape (n,)
        The candidates' and their parents' constraint violations (0 where feasible).

    Returns
    -------
    ndarray, shape (n,)
        1.0 where the candidate would enter the archive, else 0.0
        (:meth:`~pymoo_abc.archive.ParetoArchive.would_enter`); while the archive holds no
        feasible solution, the :func:`violation_decrease` from the parent instead.
    """
    if len(archive) and not archive.feasible:
        return violation_decrease(np.asarray(CV_parent, dtype=float), np.asarray(CV, dtype=float))
    return archive.would_enter(F, CV).astype(float)


class OperatorCredit:
    """Probability matching between two arms, ``False`` (arm 0) and ``True`` (arm 1).

    Parameters
    ----------
    p : float
        Starting probability of arm 1.

    Attributes
    ----------
    p : float
        Current probability of arm 1, in ``[P_MIN, 1 - P_MIN]`` once both arms have credit.
    credit, count : ndarray, shape (2,)
        Decayed sums of each arm's credits and uses.

    Examples
    --------
    >>> c = OperatorCredit()
    >>> c.update(np.array([True, True, False, False]), np.array([1.0, 1.0, 1.0, 0.0]))
    >>> round(c.p, 4)  # arm 1 averaged 1, arm 0 averaged 0.5
    0.6667
    """

    def __init__(self, p: float = 0.5) -> None:
        self.p = float(p)
        self.credit = np.zeros(2)
        self.count = np.zeros(2)

    def choose(self, n: int, random_state: np.random.Generator) -> np.ndarray:
        """``n`` draws of the arm (``True``: arm 1, with probability ``p``)."""
        return random_state.random(n) < self.p

    def update(self, arm: np.ndarray, credit: np.ndarray) -> None:
        """Add ``credit[i]`` to arm ``arm[i]`` and set ``p`` to arm 1's share of the means.

        ``p`` is left as it is while an arm has no use or both means are 0.
        """
        arm = np.asarray(arm, dtype=bool)
        n1 = int(np.count_nonzero(arm))
        sums, counts = self.credit, self.count  # scalar updates: this runs once per batch
        sums[0] += credit[~arm].sum()
        sums[1] += credit[arm].sum()
        counts[0] += len(arm) - n1
        counts[1] += n1
        means = self.means()
        if means is not None:
            mean0, mean1 = means
            self.p = min(max(float(mean1 / (mean0 + mean1)), P_MIN), 1 - P_MIN)

    def means(self) -> tuple[float, float] | None:
        """The arms' mean credits ``(arm 0, arm 1)``, or ``None``.

        ``None`` while an arm has no use yet or both means are 0.
        """
        counts = self.count
        if counts[0] <= 0 or counts[1] <= 0:
            return None
        mean0, mean1 = self.credit[0] / counts[0], self.credit[1] / counts[1]
        return (mean0, mean1) if mean0 + mean1 > 0 else None

    def decay(self) -> None:
        """Age the sums by :data:`DECAY` (once per cycle)."""
        self.credit *= DECAY
        self.count *= DECAY
