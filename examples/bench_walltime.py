"""
Wall time: AMOABC against NSGA-II at equal evaluations, side by side
====================================================================

For every problem (the whole standard suite by default, see ``pymoo-abc list``), both algorithms
as ``pymoo-abc bench`` builds them, the same seed and budget, run alternately in one process so
that both see the same machine; the best of ``--repeat`` rounds of each is kept. Prints the two
times and their ratio per problem, the share of each run spent in pymoo's evaluator (the
problem's evaluation and its bookkeeping, the same work per solution for both), and the
problems where AMOABC is slower.

Run ``python examples/bench_walltime.py`` (about two minutes; ``--problems NAME ...``,
``--n-eval``, ``--repeat``, ``--seed``).
"""

from __future__ import annotations

import argparse
import time

from pymoo.core.evaluator import Evaluator
from pymoo.optimize import minimize

from pymoo_abc.cli.parser import int_between
from pymoo_abc.cli.registry import (
    get_algorithm_spec,
    get_problem_spec,
    known_problems,
    suite_problems,
)

#: argparse type of the counts: an integer >= 1
POSITIVE = int_between(1)


class TimedEvaluator(Evaluator):
    """pymoo's evaluator, adding up the time spent in it."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.seconds = 0.0

    def eval(self, problem, pop, **kwargs):
        t0 = time.perf_counter()
        try:
            return super().eval(problem, pop, **kwargs)
        finally:
            self.seconds += time.perf_counter() - t0


def seconds(problem_name: str, algorithm: str, n_eval: int, seed: int) -> tuple[float, float]:
    """Wall time of one run and the part of it spent in the evaluator.

    Building the algorithm is timed, building the problem is not.
    """
    spec = get_problem_spec(problem_name)
    problem = spec.build()
    t0 = time.perf_counter()
    algo = get_algorithm_spec(algorithm).build(problem.n_obj, spec.sampling())
    res = minimize(
        problem, algo, ("n_eval", n_eval), seed=seed, verbose=False, evaluator=TimedEvaluator()
    )
    return time.perf_counter() - t0, res.algorithm.evaluator.seconds


def main() -> None:
    parser = argparse.ArgumentParser(description="AMOABC against NSGA-II: wall time")
    parser.add_argument("--problems", nargs="+", default=list(suite_problems("standard")))
    parser.add_argument("--n-eval", type=POSITIVE, default=10000)
    parser.add_argument("--repeat", type=POSITIVE, default=3)
    parser.add_argument("--seed", type=POSITIVE, default=1)
    args = parser.parse_args()
    unknown = [p for p in args.problems if p not in known_problems()]
    if unknown:
        parser.error(f"unknown problem(s): {', '.join(unknown)} (see pymoo-abc list)")
    for algorithm in ("amoabc", "nsga2"):  # warm-up: imports and first-call costs
        seconds(args.problems[0], algorithm, 500, args.seed)
    print(
        f"{'problem':12s} {'amoabc s':>9s} {'nsga2 s':>9s} {'ratio':>6s}"
        f" {'amoabc eval':>12s} {'nsga2 eval':>11s}"
    )
    slower = []
    for name in args.problems:
        best = {"amoabc": (float("inf"), 0.0), "nsga2": (float("inf"), 0.0)}
        for _ in range(args.repeat):
            for algorithm in best:
                run = seconds(name, algorithm, args.n_eval, args.seed)
                best[algorithm] = min(best[algorithm], run)
        (a, a_eval), (n, n_eval) = best["amoabc"], best["nsga2"]
        ratio = a / n
        print(f"{name:12s} {a:9.3f} {n:9.3f} {ratio:6.2f} {a_eval / a:12.0%} {n_eval / n:11.0%}")
        if ratio > 1:
            slower.append(f"{name} ({ratio:.2f})")
    print(f"AMOABC slower on {len(slower)} of {len(args.problems)}: {', '.join(slower) or '-'}")


if __name__ == "__main__":
    main()
