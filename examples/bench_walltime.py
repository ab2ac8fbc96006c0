"""
Wall time: AMOABC against NSGA-II at equal evaluations, side by side
====================================================================

For every problem (the whole standard suite by default, see ``pymoo-abc list``), both algorithms
as ``pymoo-abc bench`` builds them, the same seed and budget, run alternately in one process so
that both see the same machine; the best of ``--repeat`` rounds of each is kept. Prints the two
times and their ratio per problem, and the problems where AMOABC is slower.

Run ``python examples/bench_walltime.py`` (about two minutes; ``--problems NAME ...``,
``--n-eval``, ``--repeat``, ``--seed``).
"""

from __future__ import annotations

import argparse
import time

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


def seconds(problem_name: str, algorithm: str, n_eval: int, seed: int) -> float:
    """Wall time of one run (building the algorithm included, the problem excluded)."""
    spec = get_problem_spec(problem_name)
    problem = spec.build()
    t0 = time.perf_counter()
    algo = get_algorithm_spec(algorithm).build(problem.n_obj, spec.sampling())
    minimize(problem, algo, ("n_eval", n_eval), seed=seed, verbose=False)
    return time.perf_counter() - t0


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
    print(f"{'problem':12s} {'amoabc s':>9s} {'nsga2 s':>9s} {'ratio':>6s}")
    slower = []
    for name in args.problems:
        best = {"amoabc": float("inf"), "nsga2": float("inf")}
        for _ in range(args.repeat):
            for algorithm in best:
                t = seconds(name, algorithm, args.n_eval, args.seed)
                best[algorithm] = min(best[algorithm], t)
        ratio = best["amoabc"] / best["nsga2"]
        print(f"{name:12s} {best['amoabc']:9.3f} {best['nsga2']:9.3f} {ratio:6.2f}")
        if ratio > 1:
            slower.append(f"{name} ({ratio:.2f})")
    print(f"AMOABC slower on {len(slower)} of {len(args.problems)}: {', '.join(slower) or '-'}")


if __name__ == "__main__":
    main()
