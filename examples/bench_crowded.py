"""
Crowded arenas: prioritized planning alone, and AMOABC and NSGA-II started from it
==================================================================================

For every instance (the crowded catalogue and ``crossing10`` by default) and three methods:

* ``pp``: :class:`problems.PrioritizedSampling`'s plans alone: the plan and, in the timed
  model, its trade-off plans (other weights of detour against wait);
* ``amoabc`` and ``nsga2``: ``pymoo-abc solve``'s set-up (the arena's own objectives and
  timing, default waypoints, :data:`~pymoo_abc.cli.solve.DEFAULT_N_EVAL` evaluations), both
  started from that same sampling.

Each run happens in a fresh process, so its time and peak memory (``ru_maxrss``) are its own.
Printed per run: collision-free or not, wall seconds (planning included), peak memory, the
smallest total-length gap to the sum of the exact single-robot shortest paths on the feasible
front, the smallest makespan on it as a multiple of the longest single shortest path, and, for
the algorithms, how the front improves on the plan: the largest length saving among solutions
no slower than the plan, and the largest makespan saving among solutions no longer than it.

Run ``python examples/bench_crowded.py`` (several minutes; ``--instances NAME ...``,
``--methods pp amoabc nsga2``, ``--n-eval``, ``--seed``).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np

from problems.trajectory import polyline_lengths

DEFAULT_INSTANCES = (
    "crossing10",
    "ring_swap6",
    "warehouse_swap20",
    "warehouse_cross50",
    "warehouse_swap50",
    "warehouse_swap100",
)
METHODS = ("pp", "amoabc", "nsga2")


def _front_figures(problem, X: np.ndarray) -> dict:
    """Feasible front of ``X`` on ``problem``: (length, makespan) of each point, and the gaps."""
    from pymoo_abc.cli.fronts import evaluate_original

    ref = problem.reference_lengths()
    F, CV = evaluate_original(problem, X)
    ok = CV <= 0
    times, points = problem.trajectories(X)
    length = polyline_lengths(problem.decode(X)).sum(axis=1)
    makespan = times[..., -1].max(axis=1)
    out = {
        "feasible": bool(ok.any()),
        "cv": float(CV.min()) if len(CV) else float("nan"),
        "ref_length": float(ref.sum()),
        "ref_makespan": float(ref.max()),
        "points": np.column_stack([length[ok], makespan[ok]]).tolist(),
    }
    if ok.any():
        out["gap"] = float((length[ok].min() - ref.sum()) / ref.sum() * 100.0)
        out["makespan_ratio"] = float(makespan[ok].min() / ref.max())
    return out


def run_one(instance: str, method: str, n_eval: int, seed: int) -> dict:
    """One (instance, method) run in this process; figures as a dict."""
    from pymoo.optimize import minimize

    from pymoo_abc.cli.run import Task, build

    t0 = time.perf_counter()
    algo_name = "amoabc" if method == "pp" else method
    task = Task(instance, algo_name, seed, n_eval, None, None, None, checkpoints=0)
    problem, seen, algorithm, spec, penalised = build(task)
    sampling = spec.sampling()
    plans = [sampling.plan(problem), *sampling.trade_off_plans(problem)]
    timed = problem.timing != "none"
    X_plans = np.vstack(
        [problem.encode(p.paths[None], *((p.delays[None], p.waits[None]) if timed else ()))
         for p in plans]
    )  # fmt: skip
    plan = X_plans[:1]
    if method == "pp":
        X = X_plans
    else:
        res = minimize(seen, algorithm, ("n_eval", n_eval), seed=seed, copy_algorithm=False)
        parts = [p.get("X") for p in (res.opt, res.pop) if p is not None and len(p)]
        X = np.vstack(parts)
    seconds = time.perf_counter() - t0
    out = _front_figures(problem, X)
    out.update(
        instance=instance,
        method=method,
        robots=int(problem.arena.n_robots),
        seconds=seconds,
        peak_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        plan=_front_figures(problem, plan)["points"],
    )
    return out


def _improvement(row: dict) -> str:
    """Largest savings of the front over the plan, in length and in makespan (percent)."""
    if not row["plan"] or not row["points"] or row["method"] == "pp":
        return ""
    pl, pm = row["plan"][0]
    P = np.array(row["points"])
    no_slower = P[P[:, 1] <= pm + 1e-9]
    no_longer = P[P[:, 0] <= pl + 1e-9]
    dl = (pl - no_slower[:, 0].min()) / pl * 100.0 if len(no_slower) else float("nan")
    dm = (pm - no_longer[:, 1].min()) / pm * 100.0 if len(no_longer) else float("nan")
    return f"-{dl:.2f} % L, -{dm:.2f} % T"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("--instances", nargs="+", default=list(DEFAULT_INSTANCES))
    parser.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS)
    parser.add_argument("--n-eval", type=int, default=None)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--child", nargs=2, metavar=("INSTANCE", "METHOD"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    from pymoo_abc.cli.solve import DEFAULT_N_EVAL

    n_eval = args.n_eval or DEFAULT_N_EVAL
    if args.child:
        print(json.dumps(run_one(*args.child, n_eval, args.seed)))
        return
    head = (
        f"{'instance':<18} {'robots':>6} {'method':<7} {'solved':>6} {'s':>7} {'MB':>6} "
        f"{'gap %':>7} {'T/T*':>6}  improves on the plan by"
    )
    print(head)
    for name in args.instances:
        for method in args.methods:
            cmd = [sys.executable, __file__, "--child", name, method, "--n-eval", str(n_eval),
                   "--seed", str(args.seed)]  # fmt: skip
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode != 0:
                last = (proc.stderr.strip().splitlines() or ["?"])[-1]
                print(f"{name:<18} {'':>6} {method:<7} failed: {last}")
                continue
            row = json.loads(proc.stdout.strip().splitlines()[-1])
            gap = f"{row['gap']:.2f}" if row["feasible"] else "-"
            ratio = f"{row['makespan_ratio']:.3f}" if row["feasible"] else "-"
            solved = "yes" if row["feasible"] else "NO"
            print(
                f"{name:<18} {row['robots']:>6} {method:<7} {solved:>6} "
                f"{row['seconds']:7.1f} {row['peak_mb']:6.0f} {gap:>7} {ratio:>6}  "
                f"{_improvement(row)}",
                flush=True,
            )


if __name__ == "__main__":
    main()
