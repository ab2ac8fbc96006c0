"""``pymoo-abc solve ARENA``: one run on an arena, a front table, JSON, plot and GIF.

Defaults: ``amoabc``, :data:`DEFAULT_N_EVAL` evaluations, waypoints from
:func:`~pymoo_abc.cli.registry.default_waypoints`, every algorithm started from
:class:`problems.PrioritizedSampling`; chosen to be quick (seconds) and collision-free within
1 % of the exact optimum on the paper's arenas (measured: :ref:`defaults-cli`). Arenas
whose metadata asks for ``timing = "waits"`` are solved in the timed model.

When nothing found is collision-free the command still reports: the least infeasible solution,
the robot pairs that still conflict and when, its JSON (``"feasible": false``) and its plot, and
exit status 1.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np

from problems.trajectory import polyline_lengths

from .errors import CliError
from .fronts import evaluate_original, feasible_front
from .options import DEFAULT_ALGORITHM, DEFAULT_N_EVAL, DEFAULT_SAMPLING, DEFAULT_SEED, SolveOptions
from .store import atomic_write_text

__all__ = ["DEFAULT_ALGORITHM", "DEFAULT_N_EVAL", "DEFAULT_SEED", "run_solve", "solve"]

GIF_FRAMES = 40
GIF_FPS = 8
#: Conflicting pairs listed when nothing is collision-free.
MAX_CONFLICTS_SHOWN = 10


def _check_output(path: str | None, suffix: str, option: str) -> Path | None:
    """The output path, checked before any work: suffix, folder exists and is writable."""
    if path is None:
        return None
    p = Path(path)
    if p.is_dir():
        raise CliError(f"{option} {path}: is a directory")
    if p.suffix.lower() != suffix:
        raise CliError(f"{option} {path}: the file name must end in {suffix}")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise CliError(f"{option} {path}: directory {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise CliError(f"{option} {path}: not writable")
    return p


def _pick_rows(n: int, rows: int) -> np.ndarray:
    if rows <= 0 or n <= rows:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, rows)).astype(int))


def front_table(problem, F: np.ndarray, paths: np.ndarray, rows: int) -> str:
    """A plain-text table of the front (per-robot lengths for up to 6 robots)."""
    ref = problem.reference_lengths()
    lengths = polyline_lengths(paths)
    gap = (lengths.sum(axis=1) - ref.sum()) / ref.sum() * 100.0
    names = list(problem.objectives)
    per_robot = problem.arena.n_robots <= 6
    extra = [f"L{i + 1}" for i in range(problem.arena.n_robots)] if per_robot else ["longest"]
    head = ["#"] + names + extra + ["gap %"]
    body = []
    for i in _pick_rows(len(F), rows):
        cols = lengths[i] if per_robot else lengths[i].max(keepdims=True)
        cells = [str(i)] + [f"{v:.4f}" for v in F[i]] + [f"{v:.3f}" for v in cols]
        body.append(cells + [f"{gap[i]:.2f}"])
    exact = ref if per_robot else ref.max(keepdims=True)
    body.append(["exact"] + ["" for _ in names] + [f"{v:.3f}" for v in exact] + ["0.00"])
    widths = [max(len(r[c]) for r in [head] + body) for c in range(len(head))]
    fmt = "  ".join(f"{{:>{w}}}" for w in widths)
    return "\n".join(fmt.format(*r) for r in [head] + body)


def conflicts(problem, x: np.ndarray) -> list[str]:
    """What keeps one solution from being collision-free, one line each."""
    from problems.geometry import close_pairs

    G = problem.evaluate(np.atleast_2d(x), return_values_of=["G"])[0]
    lines = [
        f"robot {r}: {G[r]:.4g} of its path inside obstacles"
        for r in np.flatnonzero(G[: problem.arena.n_robots] > 0)
    ]
    sep = problem.arena.min_separation
    if problem.arena.n_robots > 1 and sep > 0:
        times, points = problem.trajectories(x)
        pairs = close_pairs(points, sep, times)
        lines += [
            f"robots {a} and {b}: {d:.4g} apart at t = {t:.3f} (min_separation {sep:g})"
            for a, b, d, t in zip(pairs.a, pairs.b, pairs.distance, pairs.time, strict=True)
        ]
    return lines


def _candidates(res, penalised: bool, n_var: int) -> np.ndarray:
    """Decision vectors to judge: the result's optimum (and population when penalised or
    when the optimum is empty)."""
    parts = [res.opt.get("X")] if res.opt is not None and len(res.opt) else []
    if (penalised or not parts) and res.pop is not None and len(res.pop):
        parts.append(res.pop.get("X"))
    X = np.vstack(parts) if parts else np.empty((0, n_var))
    return X[np.all(np.isfinite(X), axis=1)]


def _document(name, algorithm, seed, n_eval, problem, sampling, ref, seconds, front) -> dict:
    """The JSON written by ``--json``."""
    X, F, CV, paths, lengths, feasible, notes = front
    delays, waits = problem.decode_timing(X)
    times, _ = problem.trajectories(X)
    out = []
    for i in range(len(F)):
        entry = {
            "F": [float(v) for v in F[i]],
            "CV": float(CV[i]),
            "lengths": [float(v) for v in lengths[i]],
            "arrival_times": [float(v) for v in times[i, :, -1]],
            "paths": paths[i].tolist(),
        }
        if delays is not None:
            entry["delays"] = delays[i].tolist()
        if waits is not None:
            entry["waits"] = waits[i].tolist()
        out.append(entry)
    return {
        "arena": name,
        "algorithm": algorithm,
        "seed": seed,
        "n_eval": n_eval,
        "objectives": list(problem.objectives),
        "timing": problem.timing,
        "robot_radius": float(problem.arena.robot_radius),
        "clearance": float(problem.arena.clearance),
        "n_waypoints": int(problem.n_waypoints),
        "sampling": sampling,
        "reference_lengths": [float(v) for v in ref],
        "seconds": seconds,
        "feasible": bool(feasible),
        "conflicts": notes,
        "solutions": out,
    }


def _figures(problem, name, front, ppath, gpath) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from problems import animate, plot_arena, plot_front

    X, F, _, paths, _, feasible, _ = front
    if ppath is not None:
        if problem.n_obj >= 2 and len(F) >= 2:
            fig = plot_front(problem, F, X).figure
        else:
            ax = plot_arena(problem.arena, paths=list(paths[0]))
            what = "shortest solution" if feasible else "least infeasible solution"
            ax.set_title(f"{name}: {what}")
            fig = ax.figure
        fig.savefig(ppath, dpi=110, bbox_inches="tight")
        plt.close(fig)
    if gpath is not None:
        times, points = problem.trajectories(X[0])
        # GIF_FRAMES frames over the makespan whatever its length: a few seconds to write
        animate(
            problem.arena, list(points[0]), gpath, fps=GIF_FPS, n_frames=GIF_FRAMES,
            times=list(times[0]),
        )  # fmt: skip
        plt.close("all")


class Front(NamedTuple):
    """What ``solve`` reports: the front (or the least infeasible solution), shortest first."""

    X: np.ndarray
    F: np.ndarray
    CV: np.ndarray
    paths: np.ndarray
    lengths: np.ndarray
    feasible: bool
    conflicts: list[str]


def select_front(problem, X: np.ndarray) -> Front:
    """The feasible front of candidates ``X`` on ``problem`` (else the least infeasible one),
    sorted by total length, shortest first."""
    F, CV = evaluate_original(problem, X)
    keep = feasible_front(F, CV)
    feasible = len(keep) > 0
    if not feasible:  # report the least infeasible solution, as pymoo does
        keep = np.array([int(np.nanargmin(np.where(np.isfinite(CV), CV, np.inf)))])
    X, F, CV = X[keep], F[keep], CV[keep]
    paths = problem.decode(X)
    lengths = polyline_lengths(paths)
    order = np.argsort(lengths.sum(axis=1), kind="stable")  # shortest first
    X, F, CV, paths, lengths = X[order], F[order], CV[order], paths[order], lengths[order]
    notes = [] if feasible else conflicts(problem, X[0])
    return Front(X, F, CV, paths, lengths, feasible, notes)


def _summary_lines(problem, front: Front, ref: np.ndarray) -> list[str]:
    """The lines after the table: the shortest solution, then the fastest or the conflicts."""
    lengths, CV = front.lengths, front.CV
    gap = (lengths[0].sum() - ref.sum()) / ref.sum() * 100.0
    arrival = problem.trajectories(front.X)[0][..., -1].max(axis=1)
    lines = [
        f"shortest solution: total length {lengths[0].sum():.4f}, exact {ref.sum():.4f}, "
        f"gap {gap:.2f} %, makespan {arrival[0]:.4f} (longest exact path {ref.max():.4f}), "
        f"{'collision-free' if front.feasible else f'CV {CV[0]:.4g}'}"
    ]
    if front.feasible:
        j = int(np.argmin(arrival))
        lines.append(
            f"fastest solution: makespan {arrival[j]:.4f} = {arrival[j] / ref.max():.3f} x the "
            f"longest exact path, total length gap "
            f"{(lengths[j].sum() - ref.sum()) / ref.sum() * 100.0:.2f} %"
        )
        return lines
    lines.append("still in conflict:")
    lines += [f"  {line}" for line in front.conflicts[:MAX_CONFLICTS_SHOWN]]
    if len(front.conflicts) > MAX_CONFLICTS_SHOWN:
        lines.append(f"  ... and {len(front.conflicts) - MAX_CONFLICTS_SHOWN} more")
    return lines


def _headline(name: str, opts: SolveOptions, problem, used: int, seconds: float, front) -> str:
    timing = "" if problem.timing == "none" else f", timing {problem.timing}"
    what = "solutions on the front" if front.feasible else "solution, NOT collision-free"
    return (
        f"{name}: {opts.algorithm}, seed {opts.seed}, {used} evaluations, {seconds:.1f} s, "
        f"{problem.arena.n_robots} robots x {problem.n_waypoints} waypoints{timing}; "
        f"{len(front.F)} {what}"
    )


def run_solve(options: SolveOptions, stream=None) -> int:
    """Solve an arena with ``options`` and report the front (see :func:`solve`).

    Returns
    -------
    int
        0, or 1 when no collision-free solution was found.
    """
    from pymoo.optimize import minimize

    from .registry import get_algorithm_spec, load_arena_cli
    from .run import Task, build

    opts = options
    stream = sys.stdout if stream is None else stream
    outputs = [
        _check_output(opts.json_path, ".json", "--json"),
        _check_output(opts.plot_path, ".png", "--plot"),
        _check_output(opts.gif_path, ".gif", "--gif"),
    ]
    get_algorithm_spec(opts.algorithm)
    name = load_arena_cli(opts.arena).name or Path(opts.arena).stem  # a clean error first
    objectives = list(opts.objectives) if opts.objectives is not None else None
    task = Task(opts.arena, opts.algorithm, opts.seed, opts.n_eval, None, objectives,
                opts.n_waypoints, checkpoints=0, sampling=opts.sampling)  # fmt: skip

    t0 = time.perf_counter()
    problem, seen, algo, _, penalised = build(task)
    try:
        ref = problem.reference_lengths()
    except ValueError as exc:
        raise CliError(f"arena {name}: {exc}") from None
    res = minimize(seen, algo, ("n_eval", opts.n_eval), seed=opts.seed, copy_algorithm=False)
    seconds = time.perf_counter() - t0
    used = int(res.algorithm.evaluator.n_eval)
    X = _candidates(res, penalised, problem.n_var)
    if len(X) == 0:
        raise CliError(f"arena {name}: the run produced no solution to report")
    front = select_front(problem, X)

    print(_headline(name, opts, problem, used, seconds, front), file=stream)
    print(front_table(problem, front.F, front.paths, opts.rows), file=stream)
    print("\n".join(_summary_lines(problem, front, ref)), file=stream)
    jpath, ppath, gpath = outputs
    if jpath is not None:
        doc = _document(name, opts.algorithm, opts.seed, used, problem, opts.sampling, ref,
                        seconds, front)  # fmt: skip
        atomic_write_text(jpath, json.dumps(doc, indent=1) + "\n")  # never a torn file
    if ppath is not None or gpath is not None:
        _figures(problem, name, front, ppath, gpath)
    written = [str(p) for p in outputs if p is not None]
    if written:
        print(f"wrote {', '.join(written)}", file=stream)
    return 0 if front.feasible else 1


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
    sampling: str = DEFAULT_SAMPLING,
) -> int:
    """Solve an arena and report the front: :class:`~pymoo_abc.cli.options.SolveOptions` in
    keyword form.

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
        Outputs (``.json``, ``.png``, ``.gif``), checked before the run.
    rows : int
        Front rows printed (0: all).
    stream : file-like, optional
        Where the table goes (default stdout).
    sampling : {"prioritized", "detour", "reference", "random"}
        Initial population (:meth:`~pymoo_abc.cli.registry.ProblemSpec.sampling`).

    Returns
    -------
    int
        0, or 1 when no collision-free solution was found.
    """
    options = SolveOptions(
        arena, algorithm, objectives, n_eval, seed, n_waypoints, json_path, plot_path, gif_path,
        rows, sampling,
    )  # fmt: skip
    return run_solve(options, stream)
