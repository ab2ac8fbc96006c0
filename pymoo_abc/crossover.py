"""The partner crossover: a candidate takes one contiguous run of variables from another source.

The ABC move changes a few variables by a difference between sources, so it never copies what
one source found into another: on a separable or block-structured problem the colony cannot
combine two sources' good blocks of variables, which a genetic algorithm's crossover does. With
``partner_crossover`` a share of the candidates of each batch (after the move, before the
mutation) takes the values of one contiguous run of variables from the move's partner source
(:func:`partner_crossover`, the two cut points of a two-point crossover,
:func:`~pymoo_abc.search.segment_mask`). A contiguous run keeps a block of neighbouring
variables together: one robot's consecutive waypoints, or WFG's distance variables.

How large the share is, the colony measures (:class:`CrossoverShare`): each candidate is
credited with 1 if it would enter the archive (:func:`~pymoo_abc.credit.credit_of`), and the
share follows the crossover's *excess* mean credit over the other candidates',
``(m1 - m0) / (m1 + m0)``, kept within ``[SHARE_MIN, SHARE_MAX]``: where the crossed
candidates enter the archive no more often than the others, the share falls to
:data:`SHARE_MIN` and the run is nearly the one without it. Probability matching (the rule of
``vanish_rate="adaptive"``, :mod:`pymoo_abc.credit`) would give every problem a share near 0.5
here, since crossed and plain candidates enter the archive at similar rates. While nothing
feasible has been archived no candidate is crossed: the restarting scouts and the boundary
search handle that phase. By default (``"auto"``, :func:`auto_crossover`) the share adapts
up to 100 variables and there is no crossover beyond. See :ref:`defaults-partner-crossover`
for the measurements.
"""

from __future__ import annotations

import numpy as np

from pymoo_abc.credit import OperatorCredit
from pymoo_abc.search import segment_mask

#: ``partner_crossover="auto"``: adapt the share up to this many variables, none beyond
AUTO_CROSSOVER_VARS = 100
#: share of crossed candidates before anything is measured
SHARE_START = 0.2
#: least share, so that the crossover keeps being measured
SHARE_MIN = 0.05
#: largest share
SHARE_MAX = 0.5


def auto_crossover(n_var: int) -> float | str:
    """The ``partner_crossover="auto"`` rule: ``"adaptive"`` up to 100 variables, else ``0.0``.

    Its gains were measured on the standard suite (at most 30 variables); on the path instances
    beyond 100 variables (crowded arenas and warehouses, whose fronts are a prioritized plan
    polished) it gained nothing, and the warehouses' medians all fell a little, none
    significantly; see :ref:`defaults-partner-crossover`.
    """
    n_var = int(n_var)
    if n_var < 1:
        raise ValueError(f"n_var: expected a positive integer, got {n_var}")
    return "adaptive" if n_var <= AUTO_CROSSOVER_VARS else 0.0


def partner_crossover(
    V: np.ndarray, partner: np.ndarray, random_state: np.random.Generator
) -> np.ndarray:
    """Rows of ``V`` with one contiguous run of variables each taken from ``partner``.

    The run of each row is :func:`~pymoo_abc.search.segment_mask`'s (never the whole vector
    for more than one variable).

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> out = partner_crossover(np.zeros((1, 6)), np.ones((1, 6)), rng)
    >>> bool(0 < out.sum() < 6), bool(np.all(np.diff(np.flatnonzero(out[0])) == 1))
    (True, True)
    """
    mask = segment_mask(len(V), V.shape[1], random_state)
    return np.where(mask, partner, V)


class CrossoverShare:
    """The share of crossed candidates, fixed or adapted to their excess archive entries.

    Parameters
    ----------
    rate : float or "adaptive"
        A fixed share in ``(0, 1]``, or ``"adaptive"``: start at :data:`SHARE_START` and follow
        ``(m1 - m0) / (m1 + m0)`` of the decayed mean credits of the crossed (``m1``) and the
        other candidates (``m0``), within ``[SHARE_MIN, SHARE_MAX]``.

    Attributes
    ----------
    p : float
        The current share.
    credit : OperatorCredit or None
        The decayed sums (arm 1: crossed); ``None`` for a fixed share.

    Examples
    --------
    >>> s = CrossoverShare("adaptive")
    >>> s.update(np.array([True, True, False, False]), np.array([1.0, 1.0, 1.0, 0.0]))
    >>> round(s.p, 4)  # means 1 and 0.5: (1 - 0.5) / 1.5
    0.3333
    """

    def __init__(self, rate: float | str) -> None:
        self.adaptive = rate == "adaptive"
        self.p = SHARE_START if self.adaptive else float(rate)
        self.credit = OperatorCredit() if self.adaptive else None

    def choose(self, n: int, random_state: np.random.Generator) -> np.ndarray:
        """``n`` draws: ``True`` for a candidate to cross, with probability ``p``."""
        return random_state.random(n) < self.p

    def update(self, crossed: np.ndarray, credit: np.ndarray) -> None:
        """Credit a batch (``crossed``: which candidates were crossed) and adapt ``p``.

        ``p`` is left as it is for a fixed share, while either kind has no use yet, or while
        nothing has earned credit.
        """
        if self.credit is None:
            return
        self.credit.update(crossed, credit)
        means = self.credit.means()
        if means is not None:
            m0, m1 = means
            self.p = min(max(float((m1 - m0) / (m1 + m0)), SHARE_MIN), SHARE_MAX)

    def decay(self) -> None:
        """Age the sums (once per cycle; see :meth:`~pymoo_abc.credit.OperatorCredit.decay`)."""
        if self.credit is not None:
            self.credit.decay()
