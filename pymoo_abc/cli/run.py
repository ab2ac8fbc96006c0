"""One optimisation run: (problem, algorithm, seed, budget) -> front, indicators, convergence.

:func:`run_task` takes and returns plain picklable data, so the same function runs in-process, in
a local process pool or on a Dask worker.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field

import numpy as np
from pymoo.core.callback import Callback

from .fronts import front_of, hypervolume, igd_plus

#: Number of evenly spaced evaluation checkpoints at which the convergence history records HV.
N_CHECKPOINTS = 20


@dataclass
class Task:
    """What to run; plain data (picklable).

    Parameters
    ----------
    problem, algorithm : str
        Names understood by :mod:`pymoo_abc.cli.registry`.
    seed, n_eval : int
        pymoo seed and evaluation budget (``("n_eval", n_eval)`` termination).
    ref_point : list of float or None
        Hypervolume reference point (None: no HV, e.g. in ``solve``).
    hv_scale : float
        Divisor of every HV (the true front's ideal-nadir volume of a normalised HV, see
        :func:`~pymoo_abc.cli.reference.hv_scale`; 1: raw HV).
    objectives : list of str or None
        Arena objectives override.
    n_waypoints : int or None
        Arena waypoints override.
    checkpoints : int
        Number of HV checkpoints for the convergence history (0: none).
    name : str or None
        Problem name in result files when ``problem`` is a file path.
    sampling : str
        Initial population of arena problems (:data:`~pymoo_abc.cli.registry.SAMPLINGS`).
    n_gen : int or None
        Terminate after ``n_gen`` pymoo generations instead of ``n_eval`` evaluations (for
        AMOABC, generation 1 is the initial sampling and every further one a full cycle).
    options : dict
        Keyword arguments for the algorithm, overriding the registry's defaults; a
        ``"sampling"`` entry (a pymoo ``Sampling``) replaces ``sampling``'s.
    plans : list
        Prioritized plans made by the caller, ``(key, plan)`` pairs of
        :meth:`problems.PrioritizedSampling.plan_entries`, stored in this process's plan
        cache before the run (empty: the run plans for itself).
    """

    problem: str
    algorithm: str
    seed: int
    n_eval: int
    ref_point: list[float] | None = None
    objectives: list[str] | None = None
    n_waypoints: int | None = None
    checkpoints: int = N_CHECKPOINTS
    name: str | None = None
    sampling: str = "prioritized"
    n_gen: int | None = None
    options: dict = field(default_factory=dict)
    hv_scale: float = 1.0
    plans: list = field(default_factory=list)

    @property
    def label(self) -> str:
        """The problem's name in result files (``name``, else ``problem``)."""
        return self.name or self.problem

    @property
    def key(self) -> str:
        """File-name key ``<problem>__<algorithm>__<seed>``."""
        return f"{self.label}__{self.algorithm}__{self.seed}"


@dataclass
class Outcome:
    """What a run produced; plain data (picklable)."""

    task: Task
    n_eval: int
    seconds: float
    hv: float
    igd_plus: float
    F: list = field(default_factory=list)
    X: list = field(default_factory=list)
    history: list = field(default_factory=list)  # [(checkpoint, n_eval, hv), ...]
    objectives: list = field(default_factory=list)

    def row(self) -> dict:
        """The ``runs.csv`` row."""
        return {
            "problem": self.task.label,
            "algorithm": self.task.algorithm,
            "seed": self.task.seed,
            "n_eval": self.n_eval,
            "hv": self.hv,
            "igd_plus": self.igd_plus,
            "seconds": self.seconds,
        }

    def to_dict(self) -> dict:
        """Everything as plain Python containers."""
        return asdict(self)


class HVHistory(Callback):
    """Records the hypervolume of the current feasible front at evaluation checkpoints.

    Parameters
    ----------
    problem : pymoo.core.problem.Problem
        The original problem (fronts of penalised runs are re-evaluated on it).
    ref_point : ndarray
        Hypervolume reference point.
    checkpoints : ndarray
        Increasing evaluation counts; each is recorded once the run has passed it.
    penalised : bool
        Whether the algorithm sees a penalised version of ``problem``.
    scale : float
        Divisor of the HV (see :attr:`Task.hv_scale`).
    """

    def __init__(self, problem, ref_point, checkpoints, penalised: bool, scale=1.0) -> None:
        super().__init__()
        self.problem = problem
        self.ref_point = np.asarray(ref_point, dtype=float)
        self.checkpoints = np.asarray(checkpoints)
        self.penalised = penalised
        self.scale = scale
        self.next = 0
        self.data = {"history": []}

    def notify(self, algorithm) -> None:  # noqa: D102
        n = algorithm.evaluator.n_eval
        if self.next < len(self.checkpoints) and n >= self.checkpoints[self.next]:
            _, F = front_of(algorithm, self.problem, self.penalised)
            hv = hypervolume(F, self.ref_point, self.scale)
            # one record per checkpoint passed (a generation may pass several)
            while self.next < len(self.checkpoints) and n >= self.checkpoints[self.next]:
                self.data["history"].append([int(self.checkpoints[self.next]), int(n), hv])
                self.next += 1


def build(task: Task):
    """The (original problem, problem the algorithm sees, algorithm, spec, penalised) of a task."""
    from .penalty import PenaltyOnAllObjectives
    from .registry import get_algorithm_spec, get_problem_spec

    objectives = tuple(task.objectives) if task.objectives else None
    pspec = get_problem_spec(
        task.problem, objectives=objectives, n_waypoints=task.n_waypoints, sampling=task.sampling
    )
    aspec = get_algorithm_spec(task.algorithm)
    problem = pspec.build()
    penalised = aspec.penalty and problem.has_constraints()
    seen = PenaltyOnAllObjectives(problem, penalty=PENALTY) if penalised else problem
    options = dict(task.options)
    if task.plans:
        from problems.prioritized.cache import store_plans

        store_plans(task.plans)
    sampling = options.pop("sampling") if "sampling" in options else pspec.sampling()
    algorithm = aspec.build(problem.n_obj, sampling, **options)
    return problem, seen, algorithm, pspec, penalised


#: Penalty multiplier of the total constraint violation (see :mod:`pymoo_abc.cli.penalty`).
#: Path constraints are lengths inside obstacles and separation deficits: with 100 per unit
#: cutting a corner never pays, in length or in turning angle.
PENALTY = 100.0


def run_task(task: Task) -> Outcome:
    """Run one task to its budget and judge its front on the original problem.

    Returns
    -------
    Outcome
        Front (feasible, non-dominated), HV and IGD+ against the task's reference point and the
        problem's analytic front, evaluations used, wall seconds and the HV history.
    """
    from pymoo.optimize import minimize

    t0 = time.perf_counter()
    problem, seen, algorithm, pspec, penalised = build(task)
    callback = None
    if task.ref_point is not None and task.checkpoints > 0:
        cps = np.unique(np.linspace(task.n_eval / task.checkpoints, task.n_eval, task.checkpoints))
        cps = np.ceil(cps).astype(int)
        callback = HVHistory(problem, task.ref_point, cps, penalised, task.hv_scale)
    termination = ("n_gen", task.n_gen) if task.n_gen else ("n_eval", task.n_eval)
    extra = {} if callback is None else {"callback": callback}  # None would replace pymoo's
    res = minimize(
        seen, algorithm, termination, seed=task.seed, verbose=False, copy_algorithm=False, **extra
    )
    X, F = front_of(res, problem, penalised)
    seconds = time.perf_counter() - t0
    n_eval = int(res.algorithm.evaluator.n_eval)
    hv = float("nan")
    history: list = []
    if task.ref_point is not None:
        hv = hypervolume(F, np.asarray(task.ref_point), task.hv_scale)
        if callback is not None:
            # the last checkpoint is the budget itself and holds the final front's HV
            history = [h for h in callback.data["history"] if h[0] < task.n_eval]
            history.append([int(task.n_eval), n_eval, hv])
    names = list(getattr(problem, "objectives", [f"f{j + 1}" for j in range(problem.n_obj)]))
    return Outcome(
        task=task,
        n_eval=n_eval,
        seconds=seconds,
        hv=hv,
        igd_plus=igd_plus(F, pspec.pareto_front()),
        F=F.tolist(),
        X=X.tolist(),
        history=history,
        objectives=names,
    )
