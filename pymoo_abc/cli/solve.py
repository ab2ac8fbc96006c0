"""``pymoo-abc solve ARENA``: one run on an arena, a front table, JSON, plot and GIF.

The defaults (``amoabc``, :data:`DEFAULT_N_EVAL` evaluations, waypoints from
:func:`~pymoo_abc.cli.registry.default_waypoints`, every algorithm started from
:class:`problems.ReferencePathSampling`) were chosen so that on each of the paper's four arenas
the command takes under 10 s on a 2-core machine and its shortest solution is collision-free and
within 1 % of the sum of the exact per-robot shortest lengths.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from .errors import CliError
from .fronts import evaluate_original, feasible_front

DEFAULT_ALGORITHM = "amoabc"
DEFAULT_N_EVAL = 3000
DEFAULT_SEED = 1
GIF_FRAMES = 40
GIF_FPS = 8


def robot_lengths(paths: np.ndarray) -> np.ndarray:
    """Per-robot polyline lengths, ``(N, R, K, 2) -> (N, R)``."""
    seg = np.diff(paths, axis=2)
    return np.hypot(seg[..., 0], seg[..., 1]).sum(axis=2)


def _check_output(path: str | None, suffix: str, option: str) -> Path | None:
    if path is None:
        return None
    p = Path(path)
    if p.suffix.lower() != suffix:
        raise CliError(f"{option} {path}: the file name must end in {suffix}")
    if not p.parent.is_dir():
        raise CliError(f"{option} {path}: directory {p.parent} does not exist")
    return p


def _pick_rows(n: int, rows: int) -> np.ndarray:
    if rows <= 0 or n <= rows:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, rows)).astype(int))


def front_table(problem, F: np.ndarray, paths: np.ndarray, rows: int) -> str:
    """A plain-text table of the front, sorted by the first objective."""
    ref = problem.reference_lengths()
    lengths = robot_lengths(paths)
    gap = (lengths.sum(axis=1) - ref.sum()) / ref.sum() * 100.0
    names = list(problem.objectives)
    head = ["#"] + names + [f"L{i + 1}" for i in range(problem.arena.n_robots)] + ["gap %"]
    body = []
    for i in _pick_rows(len(F), rows):
        cells = [str(i)] + [f"{v:.4f}" for v in F[i]] + [f"{v:.3f}" for v in lengths[i]]
        body.append(cells + [f"{gap[i]:.2f}"])
    body.append(["exact"] + ["" for _ in names] + [f"{v:.3f}" for v in ref] + ["0.00"])
    widths = [max(len(r[c]) for r in [head] + body) for c in range(len(head))]
    fmt = "  ".join(f"{{:>{w}}}" for w in widths)
    return "\n".join(fmt.format(*r) for r in [head] + body)


def solve(
    arena: str,
    algorithm: str = DEFAULT_ALGORITHM,
    objectives: list[str] | None = None,
    n_eval: int = DEFAULT_N_EVAL,
    seed: int = DEFAULT_SEED,
    n_waypoints: int | None = None,
    json_path: str | None = None,
    plot_path: str | None = None,
    gif_path: str | None = None,
    rows: int = 10,
    stream=None,
    sampling: str = "detour",
) -> int:
    """Solve an arena and report the front.

    Parameters
    ----------
    arena : str
        Catalogue name or arena file.
    algorithm : str
        Algorithm name (:data:`pymoo_abc.cli.registry.ALGORITHMS`).
    objectives : list of str, optional
        Objectives (default: the arena's metadata).
    n_eval, seed : int
        Evaluation budget and seed.
    n_waypoints : int, optional
        Interior waypoints per robot.
    json_path, plot_path, gif_path : str, optional
        Outputs (``.json``, ``.png``, ``.gif``).
    rows : int
        Front rows printed (0: all).
    stream : file-like, optional
        Where the table goes (default stdout).
    sampling : {"detour", "reference", "random"}
        Initial population (:meth:`~pymoo_abc.cli.registry.ProblemSpec.sampling`).

    Returns
    -------
    int
        0, or 1 when no collision-free solution was found.
    """
    from .registry import get_algorithm_spec, load_arena_cli
    from .run import Task, build

    stream = sys.stdout if stream is None else stream
    jpath = _check_output(json_path, ".json", "--json")
    ppath = _check_output(plot_path, ".png", "--plot")
    gpath = _check_output(gif_path, ".gif", "--gif")
    get_algorithm_spec(algorithm)
    arena_obj = load_arena_cli(arena)  # a clean error before anything else
    name = arena_obj.name or Path(arena).stem
    task = Task(arena, algorithm, seed, n_eval, None, objectives, n_waypoints, checkpoints=0)
    task.sampling = sampling
    from pymoo.optimize import minimize

    t0 = time.perf_counter()
    problem, seen, algo, _, penalised = build(task)
    try:
        ref = problem.reference_lengths()
    except ValueError as exc:
        raise CliError(f"arena {name}: {exc}") from None
    res = minimize(seen, algo, ("n_eval", n_eval), seed=seed, copy_algorithm=False)
    seconds = time.perf_counter() - t0

    # candidates: the final archive/opt, plus the population for penalised runs
    parts = [res.opt.get("X")] if res.opt is not None and len(res.opt) else []
    if penalised and res.pop is not None:
        parts.append(res.pop.get("X"))
    X = np.vstack(parts)
    F, CV = evaluate_original(problem, X)
    keep = feasible_front(F, CV)
    feasible = len(keep) > 0
    if not feasible:  # report the least infeasible solution, as pymoo does
        keep = np.array([int(np.argmin(CV))])
    X, F, CV = X[keep], F[keep], CV[keep]
    paths = problem.decode(X)
    lengths = robot_lengths(paths)
    order = np.argsort(lengths.sum(axis=1), kind="stable")  # shortest first
    X, F, CV, paths, lengths = X[order], F[order], CV[order], paths[order], lengths[order]

    gap = (lengths[0].sum() - ref.sum()) / ref.sum() * 100.0
    print(
        f"{name}: {algorithm}, seed {seed}, {int(res.algorithm.evaluator.n_eval)} evaluations, "
        f"{seconds:.1f} s, {problem.arena.n_robots} robots x {problem.n_waypoints} waypoints; "
        f"{len(F)} {'solutions on the front' if feasible else 'solution, NOT collision-free'}",
        file=stream,
    )
    print(front_table(problem, F, paths, rows), file=stream)
    print(
        f"shortest solution: total length {lengths[0].sum():.4f}, exact {ref.sum():.4f}, "
        f"gap {gap:.2f} %, {'collision-free' if feasible else f'CV {CV[0]:.4g}'}",
        file=stream,
    )
    if jpath is not None:
        doc = {
            "arena": name,
            "algorithm": algorithm,
            "seed": seed,
            "n_eval": int(res.algorithm.evaluator.n_eval),
            "objectives": list(problem.objectives),
            "robot_radius": float(problem.arena.robot_radius),
            "clearance": float(problem.arena.clearance),
            "n_waypoints": int(problem.n_waypoints),
            "sampling": sampling,
            "reference_lengths": [float(v) for v in ref],
            "seconds": seconds,
            "solutions": [
                {
                    "F": [float(v) for v in F[i]],
                    "CV": float(CV[i]),
                    "lengths": [float(v) for v in lengths[i]],
                    "paths": paths[i].tolist(),
                }
                for i in range(len(F))
            ],
        }
        jpath.write_text(json.dumps(doc, indent=1) + "\n")
    if ppath is not None or gpath is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from problems import animate, plot_arena, plot_front

        if ppath is not None:
            if problem.n_obj >= 2 and len(F) >= 2:
                fig = plot_front(problem, F, X).figure
            else:
                ax = plot_arena(problem.arena, paths=list(paths[0]))
                ax.set_title(f"{name}: shortest solution")
                fig = ax.figure
            fig.savefig(ppath, dpi=110, bbox_inches="tight")
            plt.close(fig)
        if gpath is not None:
            # GIF_FRAMES frames over the makespan whatever its length: a few seconds to write
            animate(problem.arena, list(paths[0]), gpath, fps=GIF_FPS, n_frames=GIF_FRAMES)
            plt.close("all")
    return 0 if feasible else 1
