"""Constraints as a penalty on every objective, for algorithms without constraint handling.

pymoo 0.6.2's :class:`pymoo.constraints.as_penalty.ConstraintsAsPenalty` computes the total
constraint violation ``CV`` (one column) and then reshapes it to the shape of ``F``, which only
works for a single objective: with two or more objectives ``np.reshape`` raises. The subclass here
changes exactly that line: the penalty ``penalty * CV`` is broadcast and added to *every* objective
(and it drops ``G``/``H`` with ``pop`` rather than ``del``, so evaluating without asking for ``H``
works). Everything else (the ``__F__``/``__G__``/``__H__`` back-ups, removing ``G`` and ``H``, no
constraints left on the wrapped problem) is pymoo's.
"""

from __future__ import annotations

import numpy as np
from pymoo.constraints.as_penalty import ConstraintsAsPenalty
from pymoo.core.individual import calc_cv
from pymoo.util.misc import from_dict


class PenaltyOnAllObjectives(ConstraintsAsPenalty):
    """pymoo's ``ConstraintsAsPenalty`` for any number of objectives.

    Parameters
    ----------
    problem : pymoo.core.problem.Problem
        The constrained problem to wrap.
    penalty : float
        Multiplier of the total constraint violation added to each objective.
    """

    def do(self, X, return_values_of, *args, **kwargs):  # noqa: D102 (pymoo's signature)
        out = self.__object__.do(X, return_values_of, *args, **kwargs)
        F, G, H = from_dict(out, "F", "G", "H")
        out["__F__"], out["__G__"], out["__H__"] = F, G, H
        CV = calc_cv(G=G, H=H)
        # the one change: (N,) -> (N, 1), broadcast over all n_obj columns
        out["F"] = F + self.penalty * np.reshape(CV, (len(F), 1))
        out.pop("G", None)  # pymoo's `del` fails when H (or G) was not asked for
        out.pop("H", None)
        return out
