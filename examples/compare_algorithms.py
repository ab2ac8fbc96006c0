"""Compare AMOABC (every phi rule, Pareto and weighted-sum mode) with pymoo's NSGA-II, MOEA/D and
MOPSO-CD at a fixed evaluation budget.

For each problem and seed every algorithm runs to exactly ``--n-eval`` evaluations; the script
prints the median hypervolume (pymoo ``HV``, reference point 1.1 in every objective) over the
seeds and the median wall time per run, measured side by side in the same process.

AMOABC-W is the weighted-sum mode with equal weights (its archive still collects the
non-dominated solutions it evaluates, but it searches for one point). Besides ZDT1, ZDT2, ZDT3
and DTLZ2 (whose Pareto sets lie on the lower bound of x2..xn for ZDT,
which rewards clipping to the bounds), two checks are available: ``zdt1s``/``zdt3s``, ZDT1/ZDT3
with the Pareto set moved into the interior (``x_i -> |x_i - c_i|`` with ``c_i`` in
[0.25, 0.75]; same front), and ``zdt4`` (multimodal, optimum in the interior of [-5, 5]).
The ``dim_rate=...`` entries compare the move-size rule: the default ``"auto"`` is 0.1 on all of
these problems (at most 30 variables); ``1/n`` and ``2/n`` are ``min(0.1, k / n_var)``.
The ``guide=``/``reseed_after=``/``on_tie=crowding`` entries switch one diversity mechanism
(see :class:`~pymoo_abc.AMOABC`); "previous defaults" has neither crowding guides nor re-seeding.

Example::

    python examples/compare_algorithms.py --seeds 5 --n-eval 10000
    python examples/compare_algorithms.py --problems zdt1 dtlz2 --algorithms AMOABC NSGA-II
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from pymoo.algorithms.moo.moead import MOEAD
from pymoo.algorithms.moo.mopso_cd import MOPSO_CD
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem
from pymoo.util.ref_dirs import get_reference_directions

from pymoo_abc import AMOABC


class InteriorShift(Problem):
    """``base`` evaluated at ``x_1, |x_2 - c_2|, ..., |x_n - c_n|``: the same front, but the
    Pareto set ``x_i = c_i`` (i >= 2) lies inside the box instead of on its lower bound."""

    def __init__(self, base: Problem) -> None:
        super().__init__(n_var=base.n_var, n_obj=base.n_obj, xl=base.xl, xu=base.xu, vtype=float)
        self.base = base
        self.c = np.concatenate([[0.0], np.linspace(0.25, 0.75, base.n_var - 1)])

    def _evaluate(self, x, out, *args, **kwargs):
        z = x.copy()
        z[:, 1:] = np.abs(x[:, 1:] - self.c[1:])
        out["F"] = self.base.evaluate(z, return_values_of=["F"])

    def _calc_pareto_front(self, *args, **kwargs):
        return self.base.pareto_front(*args, **kwargs)


PROBLEMS: dict[str, Callable[[], Problem]] = {
    "zdt1": lambda: get_problem("zdt1"),
    "zdt2": lambda: get_problem("zdt2"),
    "zdt3": lambda: get_problem("zdt3"),
    "dtlz2": lambda: get_problem("dtlz2"),
    "zdt1s": lambda: InteriorShift(get_problem("zdt1")),
    "zdt3s": lambda: InteriorShift(get_problem("zdt3")),
    "zdt4": lambda: get_problem("zdt4"),
}
DEFAULT_PROBLEMS = ["zdt1", "zdt2", "zdt3", "dtlz2", "zdt1s", "zdt3s", "zdt4"]


def _weights(problem: Problem) -> list[float]:
    return [1.0 / problem.n_obj] * problem.n_obj


def _moead(problem: Problem) -> MOEAD:
    n_partitions = 99 if problem.n_obj == 2 else 12
    ref_dirs = get_reference_directions("uniform", problem.n_obj, n_partitions=n_partitions)
    return MOEAD(ref_dirs, n_neighbors=15, prob_neighbor_mating=0.7)


ALGORITHMS: dict[str, Callable[[Problem], object]] = {
    "AMOABC amoabc1 [default]": lambda p: AMOABC(),
    "AMOABC abc": lambda p: AMOABC(phi="abc"),
    "AMOABC amoabc2": lambda p: AMOABC(phi="amoabc2"),
    "AMOABC amoabc3": lambda p: AMOABC(phi="amoabc3"),
    # the paper's MOABC move: one dimension, random partner, no archive pull
    "AMOABC plain abc": lambda p: AMOABC(phi="abc", dim_rate=0.0, guidance=0.0),
    # the move-size rule: a fixed rate vs an expected number of moved dimensions
    "AMOABC dim_rate=0.1": lambda p: AMOABC(dim_rate=0.1),
    "AMOABC dim_rate=1/n": lambda p: AMOABC(dim_rate=min(0.1, 1 / p.n_var)),
    "AMOABC dim_rate=2/n": lambda p: AMOABC(dim_rate=min(0.1, 2 / p.n_var)),
    # diversity mechanisms (defaults: guide="crowding", reseed_after=10, on_tie="keep")
    "AMOABC previous defaults": lambda p: AMOABC(guide="uniform", reseed_after=None),
    "AMOABC guide=uniform": lambda p: AMOABC(guide="uniform"),
    "AMOABC reseed_after=None": lambda p: AMOABC(reseed_after=None),
    "AMOABC reseed_after=3": lambda p: AMOABC(reseed_after=3),
    "AMOABC reseed_after=5": lambda p: AMOABC(reseed_after=5),
    "AMOABC reseed_after=20": lambda p: AMOABC(reseed_after=20),
    "AMOABC on_tie=crowding": lambda p: AMOABC(on_tie="crowding"),
    "AMOABC guidance=2.0": lambda p: AMOABC(guidance=2.0),
    "AMOABC-W abc": lambda p: AMOABC(phi="abc", weights=_weights(p)),
    "AMOABC-W amoabc1": lambda p: AMOABC(phi="amoabc1", weights=_weights(p)),
    "AMOABC-W amoabc2": lambda p: AMOABC(phi="amoabc2", weights=_weights(p)),
    "AMOABC-W amoabc3": lambda p: AMOABC(phi="amoabc3", weights=_weights(p)),
    "NSGA-II": lambda p: NSGA2(),
    "MOEA/D": _moead,
    # archive bounded like NSGA-II's population and AMOABC's archive (its default is 200)
    "MOPSO-CD": lambda p: MOPSO_CD(archive_size=100),
}


def run_one(problem: Problem, algorithm: object, n_eval: int, seed: int) -> tuple[float, float]:
    """Hypervolume (reference 1.1 per objective) and wall time of one run."""
    t0 = time.perf_counter()
    res = minimize(problem, algorithm, ("n_eval", n_eval), seed=seed)
    wall = time.perf_counter() - t0
    n_done = res.algorithm.evaluator.n_eval
    if isinstance(algorithm, AMOABC) and n_done > n_eval:  # pymoo's own may overshoot a little
        raise RuntimeError(f"AMOABC spent {n_done} > {n_eval} evaluations")
    F = res.F if res.F is not None else np.empty((0, problem.n_obj))
    F = np.atleast_2d(F)
    hv = HV(ref_point=np.full(problem.n_obj, 1.1))(F) if len(F) else 0.0
    return float(hv), wall


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=5, help="seeds 1..N (default 5)")
    parser.add_argument("--n-eval", type=int, default=10_000, help="evaluations per run")
    parser.add_argument(
        "--problems", nargs="+", default=DEFAULT_PROBLEMS, choices=sorted(PROBLEMS),
        help=f"problems (default {' '.join(DEFAULT_PROBLEMS)})",
    )
    parser.add_argument(
        "--algorithms", nargs="+", default=list(ALGORITHMS), choices=list(ALGORITHMS),
        metavar="NAME", help=f"algorithms (default all: {', '.join(ALGORITHMS)})",
    )
    args = parser.parse_args(argv)
    seeds = list(range(1, args.seeds + 1))

    hv = {a: {} for a in args.algorithms}
    wall = {a: {} for a in args.algorithms}
    for pname in args.problems:
        for seed in seeds:
            # side by side: every algorithm on the same problem and seed before the next seed
            for aname in args.algorithms:
                problem = PROBLEMS[pname]()
                h, t = run_one(problem, ALGORITHMS[aname](problem), args.n_eval, seed)
                hv[aname].setdefault(pname, []).append(h)
                wall[aname].setdefault(pname, []).append(t)
        print(f"# done {pname}", flush=True)

    width = max(len(a) for a in args.algorithms) + 2
    print(f"\nMedian HV over seeds {seeds[0]}..{seeds[-1]} at {args.n_eval} evaluations "
          "(reference point 1.1 per objective)")
    print("algorithm".ljust(width) + "".join(p.rjust(9) for p in args.problems))
    for a in args.algorithms:
        print(a.ljust(width) + "".join(f"{np.median(hv[a][p]):9.4f}" for p in args.problems))
    print("\nMedian wall time per run [s]")
    print("algorithm".ljust(width) + "".join(p.rjust(9) for p in args.problems))
    for a in args.algorithms:
        print(a.ljust(width) + "".join(f"{np.median(wall[a][p]):9.2f}" for p in args.problems))


if __name__ == "__main__":
    main()
