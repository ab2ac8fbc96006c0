"""
Evaluator benchmark: vectorised numpy vs a naive shapely loop
=============================================================

Evaluations per second of :class:`problems.MultiRobotPathProblem` (numpy over the whole
population) against a naive per-individual loop, side by side in one run, on the paper's
case 3 (5 robots, 5 obstacles, ``robot_radius = 0.1``) with a population of 100 and 8 waypoints
per robot, then how the vectorised evaluator's time grows with population, waypoints, robots
and obstacle edges.

The naive loop, per individual and robot: a shapely ``LineString`` of the polyline; for each
part of ``arena.blocked`` (the inflated obstacles) ``line.intersection(part).length -
line.intersection(part.boundary).length`` (the length in the *open* interior, the quantity the
constraint is defined with; the second call is what makes touching and running along an edge
count 0).  The inter-robot distance is sampled: positions of all robots at ``N_T = 1000``
uniform times over ``[0, makespan]`` (``np.interp``), minimum per robot pair, summed into each
robot's separation shortfall; that over-estimates each exact pair minimum by at most the sample
spacing (relative speed <= 2).  The
objectives are computed per individual with numpy.  A cheaper variant with the closed
intersection only (``line.intersection(part).length``, wrong on edge-hugging paths) is timed
too.

Run ``python examples/bench_evaluator.py`` (about a minute; add ``--quick`` for a smoke run).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from shapely.geometry import LineString

from problems import MultiRobotPathProblem, ReferencePathSampling, load_arena

N_T = 1000  # time samples of the naive inter-robot distance


def naive_evaluate(problem: MultiRobotPathProblem, X: np.ndarray, closed_only: bool = False):
    """Per-individual loop with shapely and sampled distances (see the module docstring)."""
    arena = problem.arena
    parts = list(getattr(arena.blocked, "geoms", [arena.blocked]))
    boundaries = [part.boundary for part in parts]
    n_rob = arena.n_robots
    F = np.empty((len(X), len(problem.objectives)))
    G = np.zeros((len(X), problem.n_ieq_constr))
    for n, x in enumerate(X):
        paths = problem.decode(x)[0]
        seg = np.linalg.norm(np.diff(paths, axis=1), axis=2)
        for i in range(n_rob):
            line = LineString(paths[i])
            inside = 0.0
            for part, rim in zip(parts, boundaries, strict=True):
                inside += line.intersection(part).length
                if not closed_only:
                    inside -= line.intersection(rim).length
            G[n, i] = inside
        times = np.concatenate([np.zeros((n_rob, 1)), np.cumsum(seg, axis=1)], axis=1)
        ts = np.linspace(0.0, times[:, -1].max(), N_T)
        pos = np.stack(
            [
                np.column_stack(
                    [
                        np.interp(ts, times[i], paths[i, :, 0]),
                        np.interp(ts, times[i], paths[i, :, 1]),
                    ]
                )
                for i in range(n_rob)
            ]
        )
        for a in range(n_rob):  # per robot: summed shortfall against every other robot
            for b in range(a + 1, n_rob):
                d = float(np.hypot(*(pos[a] - pos[b]).T).min())
                short = max(0.0, arena.min_separation - d)
                G[n, n_rob + a] += short
                G[n, n_rob + b] += short
        values = {"length": seg.sum(), "makespan": seg.sum(axis=1).max()}
        turn = 0.0
        for i in range(n_rob):
            u = np.diff(paths[i], axis=0)
            u = u[np.linalg.norm(u, axis=1) > 1e-12]
            cross = u[:-1, 0] * u[1:, 1] - u[:-1, 1] * u[1:, 0]
            turn += np.arctan2(np.abs(cross), np.einsum("ij,ij->i", u[:-1], u[1:])).sum()
        values["smoothness"] = turn
        F[n] = [values[name] for name in problem.objectives]
    return F, G


def vector_evaluate(problem: MultiRobotPathProblem, X: np.ndarray):
    out: dict = {}
    problem._evaluate(X, out)
    return out["F"], out["G"]


def best_time(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def population(problem: MultiRobotPathProblem, kind: str, n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if kind == "uniform":
        return rng.uniform(problem.xl, problem.xu, (n, problem.n_var))
    return ReferencePathSampling(sigma=0.05, fraction_exact=0.1)._do(problem, n, random_state=rng)


def side_by_side(quick: bool) -> None:
    arena = load_arena("case3")
    problem = MultiRobotPathProblem(
        arena, n_waypoints=8, objectives=("length", "smoothness", "makespan")
    )
    print(
        f"case3: {arena.n_robots} robots, {len(arena.edges)} obstacle edges, "
        f"robot_radius {arena.robot_radius}, population 100, 8 waypoints"
    )
    header = (
        f"{'population':>10} {'evaluator':>28} {'s / 100 evals':>14} {'evals / s':>10} "
        f"{'speed-up':>9}"
    )
    print(header)
    for kind in ("uniform", "reference"):
        X = population(problem, kind, 100)
        # interleaved, best of several rounds each: the machine may be shared
        t_vec = t_naive = t_closed = np.inf
        for _ in range(1 if quick else 4):
            t_vec = min(t_vec, best_time(lambda X=X: vector_evaluate(problem, X), 5))
            t_naive = min(t_naive, best_time(lambda X=X: naive_evaluate(problem, X), 1))
            t_closed = min(t_closed, best_time(lambda X=X: naive_evaluate(problem, X, True), 1))
        for name, t in (
            ("vectorised numpy", t_vec),
            ("naive shapely (open interior)", t_naive),
            ("naive shapely (closed only)", t_closed),
        ):
            print(f"{kind:>10} {name:>28} {t:14.5f} {100 / t:10.0f} {t / t_vec:8.1f}x")
        # agreement
        Fv, Gv = vector_evaluate(problem, X)
        Fn, Gn = naive_evaluate(problem, X)
        spacing = problem.objectives.index("makespan")
        n_rob = problem.arena.n_robots
        h = Fv[:, spacing] / (N_T - 1) * (n_rob - 1)  # per robot: one spacing per other robot
        gap = (Gv[:, n_rob:] - Gn[:, n_rob:]).min(axis=1)  # exact d <= sampled d => gap >= 0
        gap_max = (Gv[:, n_rob:] - Gn[:, n_rob:]).max(axis=1)
        g_diff = np.abs(Gv[:, :n_rob] - Gn[:, :n_rob]).max()
        print(
            f"{'':>10} agreement: max |G obstacle columns diff| = {g_diff:.2e}, "
            f"max |F diff| = {np.abs(Fv - Fn).max():.2e}; separation column G_vec - G_naive "
            f"in [{gap.min():.2e}, {gap_max.max():.2e}] (sampling bound [0, {h.max():.2e}]); "
            f"infeasible (obstacles) {int((Gv[:, :n_rob] > 0).any(axis=1).sum())}/100, "
            f"(robots) {int((Gv[:, n_rob:] > 0).any(axis=1).sum())}/100"
        )
        if g_diff > 1e-9 or np.abs(Fv - Fn).max() > 1e-9 or gap.min() < -1e-12:
            raise SystemExit("the vectorised and the naive evaluator disagree")
        if gap_max.max() > h.max() + 1e-12:
            raise SystemExit("the sampled distance is off by more than its sampling bound")


def scaling(quick: bool) -> None:
    rep = 3 if quick else 7
    base = load_arena("case3")

    def timed(problem, n, kind="uniform"):
        X = population(problem, kind, n)
        return best_time(lambda: vector_evaluate(problem, X), rep)

    print("\nvectorised evaluator, case3, uniform random population: time per call")
    print(f"{'population':>10} {'ms':>8} {'us / individual':>16}")
    problem = MultiRobotPathProblem(base, n_waypoints=8)
    for n in (50, 100, 200, 400, 800) if not quick else (50, 100):
        t = timed(problem, n)
        print(f"{n:>10} {1e3 * t:8.2f} {1e6 * t / n:16.1f}")
    print(f"{'waypoints':>10} {'ms':>8} {'us / segment':>16}   (population 100)")
    for w in (2, 4, 8, 16, 32) if not quick else (2, 8):
        problem = MultiRobotPathProblem(base, n_waypoints=w)
        t = timed(problem, 100)
        print(f"{w:>10} {1e3 * t:8.2f} {1e6 * t / (100 * base.n_robots * (w + 1)):16.3f}")
    names = [n for n in ("crossing10", "warehouse20") if n in _arena_names()]
    if "warehouse20" in names:
        big = load_arena("warehouse20")
        print("\nwarehouse20 subsets, population 100, 8 waypoints, reference-path population")
        print(f"{'robots':>10} {'ms':>8} {'us / robot':>16} {'us / robot pair':>16}")
        for r in (2, 5, 10, 20) if not quick else (2, 20):
            sub = big.with_(robots=big.robots[:r])
            t = timed(MultiRobotPathProblem(sub, n_waypoints=8), 100, "reference")
            print(f"{r:>10} {1e3 * t:8.2f} {1e6 * t / r:16.1f} {1e6 * t / (r * (r - 1) / 2):16.1f}")
        print(f"{'obstacles':>10} {'edges':>8} {'ms':>8} {'us / edge':>10}   (all 20 robots)")
        for m in (5, 10, 20, 30) if not quick else (5, 30):
            sub = big.with_(obstacles=big.obstacles[:m])
            t = timed(MultiRobotPathProblem(sub, n_waypoints=8), 100)
            print(f"{m:>10} {len(sub.edges):>8} {1e3 * t:8.2f} {1e6 * t / len(sub.edges):10.2f}")
    for name in names:
        arena = load_arena(name)
        problem = MultiRobotPathProblem(arena, n_waypoints=8)
        for kind in ("uniform", "reference"):
            t = timed(problem, 100, kind)
            print(
                f"{name}: {arena.n_robots} robots, {len(arena.edges)} edges, {kind} population "
                f"100 x 8 waypoints: {1e3 * t:.2f} ms ({100 / t:.0f} evals / s)"
            )


def _arena_names() -> list[str]:
    from problems import list_arenas

    return list(list_arenas())


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    side_by_side(quick)
    scaling(quick)
