"""What ``verbose=True`` prints: pymoo's multi-objective columns plus two colony columns."""

from __future__ import annotations

from typing import Any

from pymoo.util.display.column import Column
from pymoo.util.display.multi import MultiObjectiveOutput


class AMOABCOutput(MultiObjectiveOutput):
    """pymoo's :class:`MultiObjectiveOutput` plus ``n_arch`` (size of the external Pareto
    archive) and ``n_aband`` (food sources abandoned to scouts in this cycle)."""

    def __init__(self) -> None:
        super().__init__()
        self.n_arch = Column("n_arch", width=7)
        self.n_aband = Column("n_aband", width=7)

    def initialize(self, algorithm: Any) -> None:
        super().initialize(algorithm)
        self.columns += [self.n_arch, self.n_aband]

    def update(self, algorithm: Any) -> None:
        super().update(algorithm)
        arch = getattr(algorithm, "pareto_archive", None)
        self.n_arch.set(0 if arch is None else len(arch))
        self.n_aband.set(getattr(algorithm, "n_abandoned", 0))
