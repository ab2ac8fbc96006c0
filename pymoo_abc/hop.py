"""Hops: a stuck source replays, on one variable, the length of a recent successful large step.

On a multimodal problem whose basins repeat at a regular spacing (the Rastrigin-like distance
functions of ZDT4, DTLZ1 and DTLZ3) the colony settles into one basin per variable, and its
moves, differences between sources in the same basins, stay inside them. A polynomial mutation
jumps a random distance and lands somewhere in another basin, almost always higher up its wall
than the bottom it left, so greedy selection rejects it: on DTLZ1 a jump of one basin succeeds
only if it lands within 0.2 % of the range of the next bottom. A step that did succeed already
carries the spacing: replayed from a basin bottom, on any variable with the same spacing, it
lands on the next bottom. So the colony keeps the lengths of its successful steps of at least
``min_step`` of the range (:class:`StepMemory`: the last :data:`HOP_MEMORY`, usable for
:data:`HOP_WINDOW` cycles), and a share ``hop_rate`` of the candidates of stuck sources, which
would otherwise be mutated, *hop* instead (:func:`hop`): the source with one variable moved by
a remembered length, up or down; while nothing feasible is archived all of them do
(:data:`INFEASIBLE_HOP_RATE`: the colony then minimises the violation alone, which on
C1-DTLZ1 is DTLZ1's multimodal distance function). Where large steps stop succeeding (a
unimodal problem once it has converged) the memory empties within the window and the stuck
sources are all mutated again. See :ref:`defaults-hop` for the measurements.
"""

from __future__ import annotations

import numpy as np

#: ``hop_rate="auto"``: hop up to this many variables, not beyond
AUTO_HOP_VARS = 100
#: ``hop_rate="auto"``: the share of the stuck sources' candidates that hop
AUTO_HOP_RATE = 0.25
#: while nothing feasible is archived, the share of the stuck sources' candidates that hop
#: (every one: C1-DTLZ1 feasible in 59 of seeds 1-60 instead of 46 at 0.25, MW1 in 59 instead
#: of 60)
INFEASIBLE_HOP_RATE = 1.0
#: most step lengths remembered (the latest)
HOP_MEMORY = 50
#: cycles for which a remembered step length stays usable
HOP_WINDOW = 10


def auto_hop_rate(n_var: int) -> float:
    """The ``hop_rate="auto"`` rule: :data:`AUTO_HOP_RATE` up to 100 variables, else 0.

    Examples
    --------
    >>> auto_hop_rate(30), auto_hop_rate(101)
    (0.25, 0.0)
    """
    return AUTO_HOP_RATE if n_var <= AUTO_HOP_VARS else 0.0


class StepMemory:
    """The lengths of the latest successful large steps, each usable for a few cycles.

    Parameters
    ----------
    threshold : float
        Least length kept (AMOABC's ``min_step``); a length of 0 is never kept.
    size : int
        Most lengths kept (the latest ones).
    window : int
        A length recorded in cycle ``c`` is usable up to cycle ``c + window``.

    Examples
    --------
    >>> m = StepMemory(threshold=0.02, size=3, window=2)
    >>> m.record(np.array([[0.5, 0.01], [0.0, 0.2]]), cycle=1)
    >>> m.recent(3).tolist(), m.recent(4).tolist()
    ([0.5, 0.2], [])
    """

    def __init__(
        self, threshold: float = 0.0, size: int = HOP_MEMORY, window: int = HOP_WINDOW
    ) -> None:
        self.threshold = float(threshold)
        self.size = int(size)
        self.window = int(window)
        self.lengths = np.zeros(0)
        self.cycles = np.zeros(0, dtype=int)

    def __len__(self) -> int:
        return len(self.lengths)

    def record(self, steps: np.ndarray, cycle: int) -> None:
        """Keep the entries of ``steps`` (relative lengths ``|dx| / range``) of at least
        ``threshold`` (and above 0), in row-major order, as steps of cycle ``cycle``."""
        steps = np.asarray(steps, dtype=float).ravel()
        big = steps[(steps >= self.threshold) & (steps > 0)]
        if len(big) == 0:
            return
        self.lengths = np.concatenate([self.lengths, big])[-self.size :]
        self.cycles = np.concatenate([self.cycles, np.full(len(big), cycle)])[-self.size :]

    def recent(self, cycle: int) -> np.ndarray:
        """The lengths still usable in cycle ``cycle`` (oldest first)."""
        return self.lengths[self.cycles >= cycle - self.window]


def range_of(xl: np.ndarray, xu: np.ndarray) -> np.ndarray:
    """``xu - xl``, with 1 where a variable is fixed (``xl == xu``: its steps are all 0)."""
    span = np.asarray(xu, dtype=float) - np.asarray(xl, dtype=float)
    return np.where(span > 0, span, 1.0)


def relative_steps(X: np.ndarray, Y: np.ndarray, span: np.ndarray) -> np.ndarray:
    """``|Y - X|`` per variable as a share of its range ``span`` (:func:`range_of`)."""
    return np.abs(Y - X) / span


def hop(
    X: np.ndarray,
    lengths: np.ndarray,
    xl: np.ndarray,
    xu: np.ndarray,
    random_state: np.random.Generator,
) -> np.ndarray:
    """Each row of ``X`` with one variable moved up or down by a length drawn from ``lengths``.

    The variable, the length (a share of that variable's range) and the direction are drawn
    uniformly for each row; the result is clipped into ``[xl, xu]``.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> out = hop(np.full((2, 3), 0.5), np.array([0.1]), np.zeros(3), np.ones(3), rng)
    >>> np.round(np.abs(out - 0.5).sum(axis=1), 12).tolist()
    [0.1, 0.1]
    """
    n, n_var = X.shape
    j = random_state.integers(0, n_var, size=n)
    step = lengths[random_state.integers(0, len(lengths), size=n)]
    step = step * np.where(random_state.random(n) < 0.5, -1.0, 1.0)
    out = X.copy()
    out[np.arange(n), j] += step * (xu - xl)[j]
    return np.clip(out, xl, xu)
