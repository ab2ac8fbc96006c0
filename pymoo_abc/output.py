"""What ``verbose=True`` prints: pymoo's columns for the problem, plus one colony column."""

from __future__ import annotations

from typing import Any

from pymoo.util.display.column import Column
from pymoo.util.display.multi import MultiObjectiveOutput
from pymoo.util.display.output import Output
from pymoo.util.display.single import SingleObjectiveOutput


class _SingleObjectiveOutput(SingleObjectiveOutput):
    """pymoo's single-objective columns, with ``f_min`` empty while the archive is empty."""

    def update(self, algorithm: Any) -> None:
        if len(algorithm.opt):
            super().update(algorithm)
            return
        Output.update(self, algorithm)
        f, feas = algorithm.pop.get("f", "feas")
        self.f_avg.set(f[feas].mean() if feas.any() else None)
        self.f_min.set(None)
        self.f_gap.set(None)


class AMOABCOutput(Output):
    """pymoo's columns for the problem plus ``n_aband``, the sources abandoned in the cycle.

    With two or more objectives the columns are those of pymoo's
    :class:`~pymoo.util.display.multi.MultiObjectiveOutput`, where ``n_nds`` is the size of the
    external Pareto archive. With one objective they are those of pymoo's
    :class:`~pymoo.util.display.single.SingleObjectiveOutput`: ``f_avg`` over the feasible
    food sources and ``f_min`` of the archived best.
    """

    def __init__(self) -> None:
        super().__init__()
        self.n_aband = Column("n_aband", width=7)
        self.problem_output: Output | None = None

    def initialize(self, algorithm: Any) -> None:
        single = algorithm.problem.n_obj == 1
        self.problem_output = _SingleObjectiveOutput() if single else MultiObjectiveOutput()
        self.problem_output.initialize(algorithm)
        self.columns = [*self.problem_output.columns, self.n_aband]

    def update(self, algorithm: Any) -> None:
        self.problem_output.update(algorithm)
        self.n_aband.set(getattr(algorithm, "n_abandoned", 0))
